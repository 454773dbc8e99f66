"""The out-of-range policies: MATLAB's (evaluate as it is), clip, NaN, or refuse."""

import numpy as np
import pytest

from smds_cli.errors import InputDataError, InputRangeWarning, NoRuleFiredWarning
from smds_cli.fuzzy.inference import evaluate

# Table 7's 900 gf / 0.07 cell: Fn_s = 900 / 0.14 = 6429 gf, past the 2800 gf range's end.
OUTSIDE = np.array([[900.0, 6429.0], [300.0, 400.0]])


def test_matlab_evaluates_as_it_is_and_warns(paper_system):
    with pytest.warns(InputRangeWarning, match="evaluated as they are"):
        result = evaluate(paper_system, OUTSIDE)
    assert result.out_of_range.tolist() == [[False, True], [False, False]]
    assert round(result.outputs[0, 0]) == 257  # the VH shoulder holds past the range (Table 7)


def test_clip_evaluates_the_nearest_end(paper_system):
    with pytest.warns(InputRangeWarning, match="clipped to the range"):
        clipped = evaluate(paper_system, OUTSIDE, out_of_range="clip")
    at_end = evaluate(paper_system, np.array([[900.0, 2800.0], [300.0, 400.0]]))
    np.testing.assert_array_equal(clipped.outputs, at_end.outputs)
    assert clipped.out_of_range[0, 1]
    with pytest.warns(InputRangeWarning):
        assert paper_system.evaluate(OUTSIDE[:1], "clip")[0, 0] == at_end.outputs[0, 0]


def test_nan_marks_only_the_cases_outside(paper_system):
    with pytest.warns(InputRangeWarning, match="outputs set to NaN"):
        outputs = paper_system.evaluate(OUTSIDE, out_of_range="nan")
    assert np.isnan(outputs[0, 0]) and outputs[1, 0] == pytest.approx(paper_system.evaluate(OUTSIDE[1:])[0, 0])
    with pytest.warns(InputRangeWarning):
        assert np.isnan(paper_system.evaluate(OUTSIDE[:1], out_of_range="nan")[0, 0])


@pytest.mark.parametrize("rows", [OUTSIDE, OUTSIDE[:1]])
def test_error_refuses_naming_the_value_and_the_range(paper_system, rows):
    with pytest.raises(InputDataError, match=r"input 'Fn_s' in row 1 is 6429, outside its range \[0.0, 2800.0\]"):
        paper_system.evaluate(rows, out_of_range="error")
    assert paper_system.evaluate(OUTSIDE[1:], out_of_range="error")[0, 0] > 0


def test_unknown_policy_and_non_numbers(paper_system):
    with pytest.raises(InputDataError, match="out-of-range policy must be one of matlab, clip, nan, error"):
        paper_system.evaluate(OUTSIDE, out_of_range="wrap")
    with pytest.raises(InputDataError, match="expected an array of numbers"):
        paper_system.evaluate([["a", 1.0]])


def _gap_system():
    """One rule, firing only on x in (0, 2): at x = 5 (inside the range) no rule fires; at
    x = -1 (outside it) neither."""
    from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

    x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (0, 1, 2)),))
    y = Variable("y", (0.0, 300.0), (Term("some", "trimf", (0, 50, 100)),))
    return FuzzySystem("gap", "mamdani", (x,), (y,), (Rule((1,), (1,)),))


@pytest.mark.parametrize("rows", [[[-1.0], [1.0]], [[-1.0]]], ids=["batch", "one row"])
def test_nan_rows_outside_are_nan_not_no_rule_fired(rows):
    # Before: "no rule fired for output 'y' in 1 case(s); output set to the middle of its range"
    # for the row whose output the nan policy had made NaN.
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        outputs = _gap_system().evaluate(np.array(rows), out_of_range="nan")
    assert np.isnan(outputs[0, 0])
    assert [str(w.message) for w in caught] == [
        "1 value(s) of input 'x' outside its range [0.0, 10.0] (first -1); outputs set to NaN"
    ]


def test_nan_still_warns_where_no_rule_fired_inside_the_range():
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        outputs = _gap_system().evaluate(np.array([[-1.0], [5.0], [1.0]]), out_of_range="nan")
    assert np.isnan(outputs[0, 0]) and outputs[1, 0] == 150.0  # the middle of [0, 300]
    assert [str(w.message) for w in caught] == [
        "1 value(s) of input 'x' outside its range [0.0, 10.0] (first -1); outputs set to NaN",
        "no rule fired for output 'y' in 1 case(s); output set to the middle of its range",
    ]
    with pytest.warns(NoRuleFiredWarning, match="in 1 case"):  # and under the default policy, both
        _gap_system().evaluate(np.array([[-1.0], [1.0]]))
