"""The human optimum table: one row per measurement point (weight x CoF), as Tables 3-4.

Columns ``weight_gf, cof, status, n_trials, n_used, sm_gf, sm_pct`` (or the forces in newtons,
``weight_N``, ``sm_N``: :mod:`smds_cli.trials.units`); ``status`` is ``ok``,
``OL`` (over the load cells' limit, no margin) or ``insufficient``. Optional columns
``ci_low_gf, ci_high_gf`` hold a 95 % interval of each optimum (``smds analyze --bootstrap``).
``smds analyze`` writes this table and ``datasets/paper/human_optimum.csv`` holds the paper's.
"""

from __future__ import annotations

import os

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.trials.margins import MAX_COF, MAX_WEIGHT_GF
from smds_cli.trials.units import in_grams_force
from smds_cli.user_tables import read_csv_table

HUMAN_COLUMNS = ["weight_gf", "cof", "status", "n_trials", "n_used", "sm_gf", "sm_pct"]
INTERVAL_COLUMNS = ["ci_low_gf", "ci_high_gf"]
NUMERIC_COLUMNS = ["weight_gf", "cof", "n_trials", "n_used", "sm_gf", "sm_pct"]
STATUSES = ("ok", "OL", "insufficient")
# What a human table's numbers may be. Weights and CoFs as the tools take them, from a milligram
# and a thousandth up (below, W / (2 mu) and eq. 7's 2 mu Sm / W leave the range the design's fits
# can square); margins up to ten times the heaviest weight, a hundred times the slip force as Sm%.
BOUNDS = {
    "weight_gf": (1e-3, MAX_WEIGHT_GF),
    "cof": (1e-3, MAX_COF),
    "sm_gf": (-10 * MAX_WEIGHT_GF, 10 * MAX_WEIGHT_GF),
    "sm_pct": (-1e4, 1e4),
    "ci_low_gf": (-10 * MAX_WEIGHT_GF, 10 * MAX_WEIGHT_GF),
    "ci_high_gf": (-10 * MAX_WEIGHT_GF, 10 * MAX_WEIGHT_GF),
    "n_trials": (0, 1e9),
    "n_used": (0, 1e9),
}
WHOLE = ("n_trials", "n_used")


def _numeric(table: pd.DataFrame, column: str, source: str) -> pd.Series:
    """A column as finite numbers or missing; an error names the first row that is neither."""
    numeric = pd.to_numeric(table[column], errors="coerce").astype(float)
    bad = (numeric.isna() & table[column].notna()) | np.isinf(numeric)
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        kind = "a finite number" if np.isinf(numeric.iloc[row]) else "a number"
        value = table[column].iloc[row]
        shown = repr(value) if isinstance(value, str) else f"{float(value):g}"
        raise InputDataError(f"{source}: row {row + 2}, column {column}: expected {kind}, but got {shown}")
    return numeric


def _check_row(record, row: int, source: str, intervals: bool) -> None:
    where = f"{source}: row {row}"
    for column, (lowest, highest) in BOUNDS.items():
        value = getattr(record, column, np.nan)
        if np.isnan(value) and column not in ("weight_gf", "cof"):
            continue  # an empty cell: whether it may be is checked below
        kind = "a whole number" if column in WHOLE else "a number"
        if not (lowest <= value <= highest) or (column in WHOLE and value != int(value)):
            raise InputDataError(
                f"{where}, column {column}: expected {kind} in [{lowest:g}, {highest:g}], but got {value:g}"
            )
    if record.status not in STATUSES:
        raise InputDataError(
            f"{where}, column status: expected one of {', '.join(STATUSES)}, but got {record.status!r}"
        )
    if record.status != "ok":
        return
    for column in ("sm_gf", "sm_pct"):
        if np.isnan(getattr(record, column)):
            raise InputDataError(f"{where}, column {column}: an 'ok' point needs a margin")
    if intervals:
        low, high = record.ci_low_gf, record.ci_high_gf
        if np.isnan(low) != np.isnan(high):
            raise InputDataError(f"{where}: expected both ci_low_gf and ci_high_gf or neither")
        if low > high:
            raise InputDataError(f"{where}: expected ci_low_gf <= ci_high_gf, but got {low:g} > {high:g}")


def validate_human_table(table: pd.DataFrame, source: str = "human table") -> pd.DataFrame:
    """Check a human table and return it with numeric columns, forces in gf (a table written in
    newtons, ``sm_N``, is converted); errors name the row (header = 1)."""
    table = in_grams_force(table, source, InputDataError)
    missing = [c for c in HUMAN_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(f"{source}: missing column(s) {', '.join(missing)} (expected {', '.join(HUMAN_COLUMNS)})")
    given = [c for c in INTERVAL_COLUMNS if c in table.columns]
    if len(given) == 1:
        raise InputDataError(f"{source}: column {given[0]} needs its partner ({', '.join(INTERVAL_COLUMNS)})")
    table = table.copy()
    for column in NUMERIC_COLUMNS + given:
        table[column] = _numeric(table, column, source)
    for row, record in enumerate(table.itertuples(index=False), start=2):
        _check_row(record, row, source, bool(given))
    duplicated = table.duplicated(["weight_gf", "cof"], keep="first")
    if duplicated.any():
        row = int(np.flatnonzero(duplicated)[0])
        point = table.iloc[row]
        raise InputDataError(f"{source}: row {row + 2}: duplicate point {point.weight_gf:g} gf / {point.cof:g}")
    return table


def read_human_table(path: str | os.PathLike) -> pd.DataFrame:
    """Read and check a human optimum table (``optimum.csv`` or the paper's)."""
    return validate_human_table(read_csv_table(path, InputDataError, ("status",)), str(path))


def usable_points(table: pd.DataFrame) -> pd.DataFrame:
    """The points with a margin (status ok), in the table's order."""
    return table[table["status"] == "ok"].reset_index(drop=True)


def has_intervals(table: pd.DataFrame) -> bool:
    """Whether the table carries a 95 % interval for at least one of its points."""
    return all(c in table.columns for c in INTERVAL_COLUMNS) and bool(table[INTERVAL_COLUMNS[0]].notna().any())
