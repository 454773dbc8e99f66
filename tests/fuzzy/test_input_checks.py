"""The inputs: matched by name from a DataFrame or dict, by position from an array; the out-of-range
policies: MATLAB's (evaluate as it is), clip, NaN, or refuse."""

import numpy as np
import pandas as pd
import pytest

from smds_cli.errors import InputDataError, InputRangeWarning, NoRuleFiredWarning
from smds_cli.fuzzy.inference import aggregated_membership, evaluate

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
    with pytest.raises(InputDataError, match="inputs: expected real numbers, but got text"):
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


# --- issue 17: inputs matched by name -----------------------------------------------------------
# Truth: tests/fuzzy/reference.py (written from MATLAB's documented algorithm) at Ft_s = 300 gf,
# Fn_s = 400 gf gives 57.3063 gf (README's `fis eval` example, 57.31); the same numbers the other
# way round, Ft_s = 400 and Fn_s = 300, give 44.7461 gf, which is what a DataFrame whose columns
# were taken by position returned.
FT_300_FN_400_GF = 57.3062645011601
FT_400_FN_300_GF = 44.74610244988864


def test_the_reference_gives_the_truth_used_below(paper_system):
    from tests.fuzzy.reference import evaluate_row

    assert evaluate_row(paper_system, [300.0, 400.0]) == pytest.approx([FT_300_FN_400_GF], abs=1e-12)
    assert evaluate_row(paper_system, [400.0, 300.0]) == pytest.approx([FT_400_FN_300_GF], abs=1e-12)


BY_NAME = {
    "dataframe, columns in the system's order": lambda: pd.DataFrame({"Ft_s": [300.0], "Fn_s": [400.0]}),
    "dataframe, columns swapped": lambda: pd.DataFrame({"Fn_s": [400.0], "Ft_s": [300.0]}),
    "dict of lists, keys swapped": lambda: {"Fn_s": [400.0], "Ft_s": [300.0]},
    "dict of numbers": lambda: {"Fn_s": 400.0, "Ft_s": 300.0},
    "series (one case)": lambda: pd.Series({"Fn_s": 400.0, "Ft_s": 300.0}),
}


@pytest.mark.parametrize("make", BY_NAME.values(), ids=BY_NAME.keys())
def test_named_inputs_are_matched_by_name(paper_system, make):
    assert paper_system.evaluate(make())[0, 0] == pytest.approx(FT_300_FN_400_GF, abs=1e-9)
    assert paper_system.evaluate_detailed(make()).outputs[0, 0] == pytest.approx(FT_300_FN_400_GF, abs=1e-9)
    assert paper_system.evaluate(make(), out_of_range="error")[0, 0] == pytest.approx(FT_300_FN_400_GF, abs=1e-9)


def test_a_batch_by_name_equals_the_reference_row_by_row(paper_system):
    from tests.fuzzy.reference import evaluate_row

    rng = np.random.default_rng(3)
    table = pd.DataFrame({"Fn_s": rng.uniform(0, 2800, 40), "Ft_s": rng.uniform(0, 900, 40)})
    expected = [evaluate_row(paper_system, [ft, fn])[0] for ft, fn in zip(table["Ft_s"], table["Fn_s"])]
    np.testing.assert_allclose(paper_system.evaluate(table)[:, 0], expected, rtol=1e-12, atol=1e-9)
    x, mu = aggregated_membership(paper_system, table.iloc[:1])
    _, by_position = aggregated_membership(paper_system, table[["Ft_s", "Fn_s"]].to_numpy()[:1])
    np.testing.assert_array_equal(mu, by_position)


def test_a_plain_array_is_taken_in_the_system_s_input_order(paper_system):
    assert paper_system.evaluate(np.array([[400.0, 300.0]]))[0, 0] == pytest.approx(FT_400_FN_300_GF, abs=1e-9)
    assert paper_system.evaluate([[300.0, 400.0]])[0, 0] == pytest.approx(FT_300_FN_400_GF, abs=1e-9)


NAMED_PROBLEMS = {
    "a missing column": (pd.DataFrame({"Fn_s": [400.0]}), "missing input column 'Ft_s'"),
    "an unknown column": (pd.DataFrame({"Fn_s": [4.0], "Ft_s": [3.0], "W": [1.0]}), "unknown input column 'W'"),
    "a misspelt key": ({"Fn_s": [4.0], "ft_s": [3.0]}, "missing input key 'Ft_s'"),
    "a column twice": (pd.DataFrame([[1.0, 2.0, 3.0]], columns=["Ft_s", "Fn_s", "Ft_s"]), "'Ft_s' is given more"),
    "lists of two lengths": ({"Fn_s": [4.0, 5.0], "Ft_s": [3.0]}, "one list of equal length per input"),
    "a word": ({"Fn_s": ["heavy"], "Ft_s": [3.0]}, "input key 'Fn_s': expected real numbers, but got text"),
    "an infinity": (pd.DataFrame({"Fn_s": [np.inf], "Ft_s": [3.0]}), "'Fn_s' in row 1 is not a finite number"),
}


# numpy would read each of these as a number: True as 1, 300+1j as 300, a date in nanoseconds,
# the text "300" as 300 (all gave 57.31 at "Ft_s = 300, Fn_s = 400").
NOT_REAL = {
    "true/false": (np.array([[True, False]]), "inputs: expected real numbers, but got true/false values"),
    "complex": (np.array([[300 + 1j, 400]]), "inputs: expected real numbers, but got complex numbers"),
    "dates": (np.array([[300, 400]], dtype="datetime64[ns]"), "inputs: expected real numbers, but got dates"),
    "text": (np.array([["300", "400"]]), "inputs: expected real numbers, but got text"),
    "a bool in a dict": ({"Ft_s": True, "Fn_s": 400.0}, "input key 'Ft_s': expected real numbers"),
    "a text column": (pd.DataFrame({"Ft_s": ["300"], "Fn_s": [400.0]}), "input column 'Ft_s': expected real"),
    "a category column": (pd.DataFrame({"Ft_s": pd.Categorical([300.0]), "Fn_s": [400.0]}), "dtype category"),
    "an integer past 1.8e308": ([[300.0, 10**400]], "inputs: expected numbers within"),
}
NAMED_PROBLEMS |= NOT_REAL


@pytest.mark.parametrize(("inputs", "message"), NAMED_PROBLEMS.values(), ids=NAMED_PROBLEMS.keys())
def test_a_named_input_problem_is_one_line_naming_the_column(paper_system, inputs, message):
    for call in (paper_system.evaluate, paper_system.evaluate_detailed):
        with pytest.raises(InputDataError, match=message) as error:
            call(inputs)
        assert "\n" not in str(error.value)
