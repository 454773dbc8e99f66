"""The trials.csv that ``smds analyze --out`` writes, read back and checked: the trials behind a
human table's optima, for a bootstrap over the subjects (``smds build-fis --trials``)."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.trials.units import in_grams_force
from smds_cli.user_tables import read_csv_table

TRIAL_TABLE_COLUMNS = ["subject", "weight_gf", "cof", "status", "sm_gf"]  # what the subject bootstrap reads


@dataclass(frozen=True)
class TrialTable:
    """A checked ``trials.csv`` as ``smds analyze --out`` writes it (columns TRIAL_TABLE_COLUMNS, others
    kept), and the name of its file for errors."""

    trials: pd.DataFrame
    source: str

    @property
    def ok(self) -> pd.DataFrame:
        """The trials with a margin (status ok)."""
        return self.trials[self.trials["status"] == "ok"]


def _shown(value) -> str:
    if pd.isna(value):
        return "an empty cell"
    return repr(value) if isinstance(value, str) else f"{float(value):g}"


def validate_trial_table(table: pd.DataFrame, source: str = "trials table") -> TrialTable:
    """Check a trials table: every weight and CoF given is a positive number, and an ok trial has
    them, a subject and a finite margin; errors name the row (header = 1) and column. Forces
    written in newtons (``weight_N``, ``sm_N``) are converted to gf."""
    table = in_grams_force(table, source, InputDataError)
    missing = [c for c in TRIAL_TABLE_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(
            f"{source}: missing column(s) {', '.join(missing)} (expected the trials.csv that smds analyze "
            f"--out writes, with {', '.join(TRIAL_TABLE_COLUMNS)})"
        )
    table = table.copy()
    ok = (table["status"] == "ok").to_numpy()
    if not ok.any():
        raise InputDataError(f"{source}: no trial has status ok, so there are no margins to resample")
    for column in ("weight_gf", "cof", "sm_gf"):
        numeric = pd.to_numeric(table[column], errors="coerce").astype(float).to_numpy()
        if column == "sm_gf":
            bad, kind = ok & ~np.isfinite(numeric), "a finite number (an ok trial's margin)"
        else:
            checked = ok | table[column].notna().to_numpy()
            bad, kind = checked & ~(np.isfinite(numeric) & (numeric > 0)), "a positive number"
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise InputDataError(
                f"{source}: row {row + 2}, column {column}: expected {kind}, but got {_shown(table[column].iloc[row])}"
            )
        table[column] = numeric
    unnamed = ok & (table["subject"].isna() | (table["subject"].astype(str).str.strip() == "")).to_numpy()
    if unnamed.any():
        raise InputDataError(
            f"{source}: row {int(np.flatnonzero(unnamed)[0]) + 2}, column subject: an ok trial needs a subject"
        )
    return TrialTable(table, source)


def read_trial_table(path: str | os.PathLike) -> TrialTable:
    """Read and check the ``trials.csv`` of an ``smds analyze --out`` folder."""
    return validate_trial_table(read_csv_table(path, InputDataError, ("trial_id", "subject", "status")), str(path))
