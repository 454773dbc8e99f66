"""Hostile inputs to evaluate (issue 17's fuzzing campaign): arrays of any shape and dtype, ragged
lists, dicts and DataFrames with missing, extra, repeated or oddly typed names, awkward numbers.
Each call gives outputs of the right shape or one line of the error family, never another
exception; and whatever is named right gives exactly the positional array's outputs."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smds_cli import load_fis
from smds_cli.errors import SmdsError

PAPER = load_fis("paper")
NAMES = ["Ft_s", "Fn_s"]
AWKWARD = [np.nan, np.inf, -np.inf, 1e308, -1e308, 5e-324, -0.0, 0.0, 450.0, 1400.0, 3000.0, 2**63, -(2**63)]
VALUES = st.one_of(st.sampled_from(AWKWARD), st.floats(-1e4, 1e4), st.integers(-5, 5000))
CELLS = st.one_of(VALUES, st.sampled_from(["300", "heavy", "", None, True, b"1", complex(1, 1), [1.0]]))
KEYS = st.one_of(st.sampled_from([*NAMES, "ft_s", "Fn_s ", "Sm_s", 0, 1]), st.text(max_size=5))
DTYPES = ["float64", "float32", "int64", "bool", "object", "complex128", "datetime64[ns]", "U5"]


@st.composite
def arrays(draw):
    shape = draw(st.sampled_from([(), (0,), (1,), (2,), (3,), (0, 2), (1, 2), (5, 2), (4, 3), (2, 1), (2, 2, 2)]))
    dtype = draw(st.sampled_from(DTYPES))
    values = [draw(VALUES) for _ in range(int(np.prod(shape)))]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a cast numpy warns about is part of the hostility
        try:
            return np.array(values, dtype=object).reshape(shape).astype(dtype)
        except (ValueError, TypeError, OverflowError):
            return np.array(values, dtype=object).reshape(shape)


@st.composite
def mappings(draw):
    keys = draw(st.lists(KEYS, max_size=4, unique_by=repr) | st.permutations(NAMES).map(list))
    length = draw(st.integers(0, 4))
    values = {}
    for key in keys:
        if draw(st.booleans()):
            values[key] = draw(CELLS)
        else:
            values[key] = draw(st.lists(CELLS, min_size=length, max_size=length + draw(st.integers(0, 1))))
    return values


@st.composite
def frames(draw):
    columns = draw(st.lists(KEYS, max_size=4) | st.permutations(NAMES).map(list))
    rows = draw(st.integers(0, 4))
    data = [[draw(CELLS) for _ in columns] for _ in range(rows)]
    frame = pd.DataFrame(data, columns=pd.Index(columns, dtype=object))
    kind = draw(st.sampled_from(["as is", "numeric", "Int64", "category", "string"]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            if kind == "numeric":
                frame = frame.apply(pd.to_numeric, errors="coerce")
            elif kind != "as is":
                frame = frame.astype(kind)
        except (TypeError, ValueError, OverflowError):
            pass  # a frame pandas cannot convert is left as it is
    return frame


HOSTILE = st.one_of(
    arrays(),
    mappings(),
    frames(),
    frames().map(lambda f: f.iloc[0] if len(f) else pd.Series(dtype=float)),
    st.lists(st.lists(VALUES, max_size=3), max_size=3),  # ragged lists
    st.sampled_from([None, "Ft_s", 3.0, object(), [[300.0, 400.0]], ((300.0, 400.0),)]),
)


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow])
@given(HOSTILE, st.sampled_from(["matlab", "clip", "nan", "error"]), st.booleans())
def test_hostile_inputs_give_outputs_or_one_error_line(inputs, policy, detailed):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            call = PAPER.evaluate_detailed if detailed else PAPER.evaluate
            result = call(inputs, out_of_range=policy)
        except SmdsError as error:
            assert "\n" not in str(error) and len(str(error)) <= 1000, str(error)
            return
    outputs = result.outputs if detailed else result
    assert outputs.ndim == 2 and outputs.shape[1] == 1
    assert policy == "nan" or np.isfinite(outputs).all()


@settings(max_examples=100)
@given(
    st.lists(st.tuples(st.floats(-500, 1500), st.floats(-500, 4000)), min_size=1, max_size=20),
    st.permutations(NAMES),
    st.sampled_from(["frame", "dict", "series"]),
)
def test_inputs_named_right_equal_the_positional_array(rows, order, kind):
    array = np.array(rows)
    named = {"Ft_s": array[:, 0], "Fn_s": array[:, 1]}
    if kind == "frame":
        given_inputs = pd.DataFrame({name: named[name] for name in order})
    elif kind == "dict":
        given_inputs = {name: list(named[name]) for name in order}
    else:
        given_inputs, array = pd.Series({name: named[name][0] for name in order}), array[:1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        np.testing.assert_array_equal(PAPER.evaluate(given_inputs), PAPER.evaluate(array))


@pytest.mark.parametrize(
    "inputs",
    [
        pd.DataFrame([[300.0, 400.0]], columns=pd.MultiIndex.from_tuples([("Ft_s", "a"), ("Fn_s", "b")])),
        pd.DataFrame({"Ft_s": [300.0], "Fn_s": [pd.NA]}, dtype="Float64"),
        {"Ft_s": np.array([[300.0]]), "Fn_s": np.array([[400.0]])},
        {"Ft_s": {"nested": 1}, "Fn_s": 400.0},
        np.zeros((2**3, 0)),
    ],
    ids=["multi-index columns", "a missing value (pd.NA)", "2-D values per key", "a dict as a value", "no columns"],
)
def test_odd_containers_are_one_error_line(inputs):
    with pytest.raises(SmdsError) as error:
        PAPER.evaluate(inputs)
    assert "\n" not in str(error.value)
