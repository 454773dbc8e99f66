"""MATLAB's ``evalfis`` on a table: a CSV whose header names the inputs, one row per case."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.fuzzy.input_checks import OutOfRangePolicy, check_policy, ranged
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.user_tables import read_csv_table


def read_inputs(system: FuzzySystem, path: str | os.PathLike) -> pd.DataFrame:
    """The input columns of a CSV, checked: every system input present, every cell a number."""
    names = [v.name for v in system.inputs]
    table = read_csv_table(path, InputDataError, text_columns=tuple(names))  # text: errors quote the cell
    missing = [n for n in names if n not in table.columns]
    if missing:
        raise InputDataError(
            f"{path}: missing input column(s) {', '.join(missing)} (the system's inputs are {', '.join(names)})"
        )
    inputs = table[names]
    numeric = inputs.apply(pd.to_numeric, errors="coerce").astype(float)
    bad = ~np.isfinite(numeric.to_numpy())
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise InputDataError(
            f"{path}: row {row + 2}, column {names[column]}: expected a finite number, "
            f"but got {inputs.iat[row, column]!r}"
        )
    return numeric


def evaluate_table(
    system: FuzzySystem, path: str | os.PathLike, out_of_range: OutOfRangePolicy = "matlab"
) -> pd.DataFrame:
    """The input columns of ``path`` and one column per system output.

    ``out_of_range`` is the evaluator's policy for inputs outside their ranges (see
    :mod:`smds_cli.fuzzy.input_checks`); under "error" the message names the file and its row.
    """
    inputs = read_inputs(system, Path(path))
    array = inputs.to_numpy()
    check_policy(out_of_range)
    if out_of_range == "error":
        try:
            ranged(system, array, out_of_range, first_row=2)
        except InputDataError as error:
            raise InputDataError(f"{path}: {error}") from None
    outputs = system.evaluate(array, out_of_range=out_of_range)
    result = inputs.copy()
    for k, variable in enumerate(system.outputs):
        result[variable.name] = outputs[:, k]
    return result
