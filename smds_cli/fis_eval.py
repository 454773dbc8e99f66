"""MATLAB's ``evalfis`` on a table: a CSV whose header names the inputs, one row per case."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.system import FuzzySystem


def read_inputs(system: FuzzySystem, path: str | os.PathLike) -> pd.DataFrame:
    """The input columns of a CSV, checked: every system input present, every cell a number."""
    try:
        table = pd.read_csv(path, comment="#", skipinitialspace=True, encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputDataError(f"{path}: no such file") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        raise InputDataError(f"{path}: not a readable CSV table ({str(error).splitlines()[0]})") from None
    names = [v.name for v in system.inputs]
    missing = [n for n in names if n not in table.columns]
    if missing:
        raise InputDataError(
            f"{path}: missing input column(s) {', '.join(missing)} (the system's inputs are {', '.join(names)})"
        )
    inputs = table[names]
    numeric = inputs.apply(pd.to_numeric, errors="coerce")
    bad = numeric.isna().to_numpy()
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise InputDataError(
            f"{path}: row {row + 2}, column {names[column]}: expected a number, but got {inputs.iat[row, column]!r}"
        )
    return numeric.astype(float)


def evaluate_table(system: FuzzySystem, path: str | os.PathLike) -> pd.DataFrame:
    """The input columns of ``path`` and one column per system output."""
    inputs = read_inputs(system, Path(path))
    outputs = system.evaluate(inputs.to_numpy())
    result = inputs.copy()
    for k, variable in enumerate(system.outputs):
        result[variable.name] = outputs[:, k]
    return result
