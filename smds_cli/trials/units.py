"""Forces in newtons or grams-force in the tables smds writes and reads.

smds computes in gf (the paper's unit) and names every force column with its unit: ``sm_gf``, a
rate ``peak_grip_rate_gfs`` (gf/s). A table written in newtons names the same columns ``_N`` and
``_Ns`` (1 N = 101.9716 gf); every reader of smds's tables accepts either, converting to gf, and
refuses a table that gives one quantity in both.
"""

from __future__ import annotations

from typing import get_args

import numpy as np
import pandas as pd

from smds_cli.errors import SmdsError
from smds_cli.trials.defaults import ForceUnit
from smds_cli.trials.rig import GF_PER_NEWTON

FORCE_UNITS: tuple[str, ...] = get_args(ForceUnit)
SUFFIXES = {"gf": ("_gf", "_gfs"), "N": ("_N", "_Ns")}  # a force, a force rate


def _renamed(column: str, source: str, target: str) -> str | None:
    """``column`` with its unit suffix of ``source`` replaced by ``target``'s (None if it has none)."""
    for old, new in zip(SUFFIXES[source], SUFFIXES[target]):
        if column.endswith(old):
            return column[: -len(old)] + new
    return None


def in_unit(table: pd.DataFrame, unit: ForceUnit) -> pd.DataFrame:
    """A table of smds's (forces in gf) with every force column in ``unit``, renamed to match."""
    if unit == "gf":
        return table
    renames = {column: _renamed(column, "gf", unit) for column in table.columns}
    renames = {old: new for old, new in renames.items() if new is not None}
    converted = table.copy()
    for column in renames:
        converted[column] = pd.to_numeric(converted[column], errors="coerce") / GF_PER_NEWTON
    return converted.rename(columns=renames)


def force_value(value_gf: float, unit: ForceUnit) -> float:
    """One force (or force rate) in gf, in ``unit``."""
    return value_gf if unit == "gf" else value_gf / GF_PER_NEWTON


def _twelve_digits(values: pd.Series) -> pd.Series:
    """Values to 12 significant digits: 300 gf written in N and read back is 300 gf again, not
    300.00000000000006 (points are matched by their weights)."""
    finite = np.isfinite(values.to_numpy(dtype=float, na_value=np.nan))
    return values.where(~finite, values.map(lambda v: float(f"{v:.12g}") if np.isfinite(v) else v))


def in_grams_force(table: pd.DataFrame, source: str, error: type[SmdsError]) -> pd.DataFrame:
    """A table read from a user with its newton columns (``_N``, ``_Ns``) in gf, renamed; a
    quantity given in both units is one ``error`` line naming both columns."""
    renames = {column: _renamed(str(column), "N", "gf") for column in table.columns}
    renames = {old: new for old, new in renames.items() if new is not None}
    for old, new in renames.items():
        if new in table.columns:
            raise error(f"{source}: columns {new} and {old} both present: one quantity in two units, which is meant?")
    if not renames:
        return table
    converted = table.copy()
    for column in renames:
        numbers = pd.to_numeric(converted[column], errors="coerce")
        given = converted[column].notna() & numbers.isna()
        converted[column] = converted[column].where(given, _twelve_digits(numbers * GF_PER_NEWTON))
    return converted.rename(columns=renames)
