"""What the evaluator does with the inputs it is given: checks them, applies the out-of-range
policy, and warns about what it found (values outside a range, cases where no rule fired).

MATLAB's evalfis evaluates an input outside its variable's range as it is (a shoulder goes on
holding, a triangle gives 0); a robot controller may rather refuse such a case or have NaN
for it. The policies:

- ``matlab`` (the default): evaluate as it is, flag it and warn;
- ``clip``: evaluate the nearest end of the range instead, flag it and warn;
- ``nan``: evaluate nothing for that case: its outputs are NaN, flagged and warned (as outside
  its range only, never as a case where no rule fired);
- ``error``: raise :class:`~smds_cli.errors.InputDataError` naming the first such value.
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections import Counter
from collections.abc import Mapping
from typing import TYPE_CHECKING, get_args

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError, InputRangeWarning, NoRuleFiredWarning, brief_names, shown
from smds_cli.fuzzy.defaults import OutOfRangePolicy

if TYPE_CHECKING:
    from smds_cli.fuzzy.system import FuzzySystem

OUT_OF_RANGE_POLICIES: tuple[str, ...] = get_args(OutOfRangePolicy)
_DONE = {"matlab": "evaluated as they are", "clip": "clipped to the range", "nan": "outputs set to NaN"}


_NOT_REAL = {
    "b": "true/false values",
    "c": "complex numbers",
    "M": "dates",
    "m": "time spans",
    "U": "text",
    "S": "bytes",
    "V": "raw records",
}


def real_numbers(value: object, what: str) -> np.ndarray:
    """``value`` as a float array when it holds real numbers only, else one error saying what it
    holds: numpy would silently read True as 1, drop a complex number's imaginary part, count a
    date in nanoseconds or parse the text '300'."""
    if isinstance(value, pd.Series):
        if pd.api.types.is_bool_dtype(value.dtype) or not pd.api.types.is_numeric_dtype(value.dtype):
            raise InputDataError(f"{what}: expected real numbers, but got a column of dtype {value.dtype}")
        return value.to_numpy(dtype=float, na_value=np.nan)  # a missing value is then not finite
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as error:  # ragged lists
        reason = shown(str(error).splitlines()[0] if str(error) else type(error).__name__, 120)
        raise InputDataError(f"{what}: expected an array of numbers, but got {reason[1:-1]}") from None
    if array.dtype.kind in "fiu":
        return array.astype(float, copy=False)
    if array.dtype.kind != "O":
        found = _NOT_REAL.get(array.dtype.kind, f"values of dtype {array.dtype}")
        raise InputDataError(f"{what}: expected real numbers, but got {found}")
    for element in array.reshape(-1).tolist():
        if isinstance(element, (bool, np.bool_)) or not isinstance(element, numbers.Real):
            raise InputDataError(f"{what}: expected real numbers, but got {shown(element)}")
    try:
        return array.astype(float)
    except OverflowError:  # a Python int past 1.8e308
        raise InputDataError(f"{what}: expected numbers within +-1.8e308, but got a larger integer") from None


def _by_name(system: FuzzySystem, inputs: pd.DataFrame | pd.Series | Mapping) -> np.ndarray:
    """The columns of a DataFrame, the entries of a Series (one case) or the values of a dict
    (a number or a sequence per input) as an (n, inputs) float array in the system's input
    order, matched by name: a missing, unknown or repeated name is an error naming it (a column
    taken by position would silently feed one input's values to another)."""
    names = [v.name for v in system.inputs]
    if isinstance(inputs, pd.DataFrame):
        given, what = list(inputs.columns), "column"
    elif isinstance(inputs, pd.Series):
        given, what = list(inputs.index), "entry"
    else:
        given, what = list(inputs.keys()), "key"
    known = f"(the system's inputs are {brief_names(names)})"
    repeated = [n for n, count in Counter(given).items() if count > 1]
    if repeated:
        raise InputDataError(f"input {what} {shown(repeated[0])} is given more than once {known}")
    wanted, present = set(names), set(given)
    missing = [n for n in names if n not in present]
    if missing:
        raise InputDataError(f"missing input {what} {shown(missing[0])} {known}")
    unknown = [n for n in given if n not in wanted]
    if unknown:
        raise InputDataError(f"unknown input {what} {shown(unknown[0])} {known}")
    columns = []
    for name in names:
        value = inputs[name] if not isinstance(inputs, pd.Series) else [inputs[name]]
        column = real_numbers(value, f"input {what} {shown(name)}")
        columns.append(column.reshape(-1) if column.ndim == 0 else column)
    shapes = {column.shape for column in columns}
    if len(shapes) > 1 or any(column.ndim != 1 for column in columns):
        found = ", ".join(f"{n}: {c.shape}" for n, c in zip(names[:6], columns))
        raise InputDataError(f"expected one number or one list of equal length per input, but got shapes {found}")
    return np.column_stack(columns) if columns else np.empty((0, 0))


def check_inputs(system: FuzzySystem, inputs: np.ndarray | pd.DataFrame | Mapping) -> np.ndarray:
    """The inputs as a float array (n, number of inputs), every value finite.

    A DataFrame's columns, a dict's keys and a Series' entries (one case) are matched to the
    inputs by name; a plain array or list is taken in the system's input order.
    """
    if isinstance(inputs, (pd.DataFrame, pd.Series, Mapping)):
        array = _by_name(system, inputs)
    elif isinstance(inputs, np.ndarray) and inputs.dtype == np.float64:
        array = inputs  # the common case, checked no further
    else:
        array = real_numbers(inputs, "inputs")
    if array.ndim == 1 and array.size == len(system.inputs):
        array = array.reshape(1, -1)
    if array.ndim != 2 or array.shape[1] != len(system.inputs):
        names = ", ".join(v.name for v in system.inputs)
        raise InputDataError(
            f"expected inputs of shape (n, {len(system.inputs)}) for {names}, but got shape {array.shape}"
        )
    finite = all(map(math.isfinite, array[0].tolist())) if array.shape[0] == 1 else np.isfinite(array).all()
    if not finite:
        row, column = np.argwhere(~np.isfinite(array))[0]
        raise InputDataError(f"input {system.inputs[column].name!r} in row {row + 1} is not a finite number")
    return array


def check_policy(policy: str) -> None:
    """Refuse an unknown out-of-range policy, listing the known ones."""
    if policy not in OUT_OF_RANGE_POLICIES:
        raise InputDataError(
            f"out-of-range policy must be one of {', '.join(OUT_OF_RANGE_POLICIES)}, but got {policy!r}"
        )


def outside_error(
    system: FuzzySystem, array: np.ndarray, out_of_range: np.ndarray, first_row: int = 1
) -> InputDataError:
    """The error of policy ``error``: the first value outside its range, with the range; rows
    are numbered from ``first_row`` (2 for a CSV file's data under its header)."""
    row, column = np.argwhere(out_of_range)[0]
    variable = system.inputs[column]
    return InputDataError(
        f"input {variable.name!r} in row {row + first_row} is {array[row, column]:g}, outside its range "
        f"{list(variable.range)} ({int(out_of_range.sum())} value(s) outside in all; out-of-range policy 'error')"
    )


def ranged(system: FuzzySystem, array: np.ndarray, policy: str, first_row: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """The out-of-range flags (n, inputs) and the inputs to evaluate under ``policy``."""
    ranges = system.compiled.input_ranges
    out_of_range = (array < ranges[:, 0]) | (array > ranges[:, 1])
    if not out_of_range.any():
        return out_of_range, array
    if policy == "error":
        raise outside_error(system, array, out_of_range, first_row)
    if policy == "clip":
        return out_of_range, np.clip(array, ranges[:, 0], ranges[:, 1])
    return out_of_range, array


def overflow_error(system: FuzzySystem, output: int, row: int) -> InputDataError:
    """A Sugeno output that is not a finite number although rules fired."""
    return InputDataError(
        f"output {system.outputs[output].name!r} in row {row + 1} is not a finite number: "
        "its linear consequents overflow at these inputs"
    )


def warn_flags(
    system: FuzzySystem, out_of_range: np.ndarray, no_rule_fired: np.ndarray, inputs: np.ndarray, policy: str = "matlab"
) -> None:
    """One warning per input with values outside its range, one per output where no rule fired.

    Under policy "nan" a case with an input outside its range is NaN whatever fired, so it is
    not counted as "no rule fired ... set to the middle of its range": that is not its output.
    """
    if policy == "nan":
        no_rule_fired = no_rule_fired & ~out_of_range.any(axis=1, keepdims=True)
    for i in np.flatnonzero(out_of_range.any(axis=0)):
        variable = system.inputs[i]
        bad = inputs[out_of_range[:, i], i]
        warnings.warn(
            f"{bad.size} value(s) of input {variable.name!r} outside its range {list(variable.range)} "
            f"(first {bad[0]:g}); {_DONE[policy]}",
            InputRangeWarning,
            stacklevel=4,
        )
    for o in np.flatnonzero(no_rule_fired.any(axis=0)):
        warnings.warn(
            f"no rule fired for output {system.outputs[o].name!r} in {int(no_rule_fired[:, o].sum())} case(s); "
            "output set to the middle of its range",
            NoRuleFiredWarning,
            stacklevel=4,
        )
