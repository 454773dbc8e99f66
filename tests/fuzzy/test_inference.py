"""The evaluator: MATLAB's numbers on the paper's SMDS, every method against a plain reference,
scikit-fuzzy's aggregated sets, and the single-case path against the batch path."""

import warnings

import numpy as np
import pytest
import skfuzzy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smds_cli.errors import InputDataError, InputRangeWarning, NoRuleFiredWarning
from smds_cli.fuzzy.inference import aggregated_membership, evaluate
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from tests.fuzzy.reference import evaluate_row
from tests.strategies import inputs_for, mamdani_systems


def reference_evaluate(system: FuzzySystem, row: np.ndarray) -> list[float]:
    """The plain evaluator of tests/fuzzy/reference.py: MATLAB's documented algorithm written
    with the math module alone, sharing no code with smds (the membership functions and
    defuzzifiers included: a test that called smds's own would pass with a broken gbellmf)."""
    return evaluate_row(system, [float(x) for x in row])


def test_table7_centroid_at_900_gf_and_1607_gf(paper_system):
    # Table 7, 900 gf / 0.28: Fn = 900 / 0.56 = 1607 gf; MATLAB's discrete centroid gives 256.6,
    # printed 257 (trapezoidal integration would give 255.9).
    value = paper_system.evaluate([[900.0, 900.0 / 0.56]])[0, 0]
    assert value == pytest.approx(256.6477, abs=1e-4)
    assert round(value) == 257
    assert paper_system.evaluate([[900.0, 1607.0]])[0, 0] == pytest.approx(256.6493, abs=1e-4)


def test_centroid_is_the_discrete_sum_not_an_integral(paper_system):
    x, mu = aggregated_membership(paper_system, np.array([[900.0, 1607.0]]))
    discrete = float(np.sum(x * mu[0]) / np.sum(mu[0]))
    trapezoidal = float(np.trapezoid(x * mu[0], x) / np.trapezoid(mu[0], x))
    assert paper_system.evaluate([[900.0, 1607.0]])[0, 0] == pytest.approx(discrete, abs=1e-12)
    assert abs(trapezoidal - 255.9) < 0.05 and abs(discrete - 256.6) < 0.05
    assert x[0] == 0 and x[-1] == 300 and x.size == 101


def test_out_of_range_inputs_are_evaluated_as_they_are_and_flagged(paper_system):
    # Table 7, 900 gf / 0.07: Fn = 6429 gf, outside [0, 2800]; the VH shoulder still holds.
    with pytest.warns(InputRangeWarning, match="Fn_s"):
        result = evaluate(paper_system, np.array([[900.0, 900.0 / 0.14], [300.0, 300.0]]))
    assert result.out_of_range.tolist() == [[False, True], [False, False]]
    assert round(result.outputs[0, 0]) == 257


def test_no_rule_fired_gives_the_middle_of_the_range_and_says_so():
    variable = Variable("x", (0, 10), (Term("low", "trimf", (0, 1, 2)),))
    output = Variable("y", (0, 300), (Term("some", "trimf", (0, 50, 100)),))
    system = FuzzySystem("gap", "mamdani", (variable,), (output,), (Rule((1,), (1,)),))
    with pytest.warns(NoRuleFiredWarning):
        result = evaluate(system, np.array([[5.0], [1.0]]))
    assert result.outputs[0, 0] == 150.0
    assert result.no_rule_fired[:, 0].tolist() == [True, False]
    with pytest.warns(NoRuleFiredWarning):
        assert evaluate(system, np.array([[5.0]])).no_rule_fired.tolist() == [[True]]


def test_firing_strengths_are_exposed(paper_system):
    result = evaluate(paper_system, np.array([[300.0, 400.0]]), warn=False)
    # Ft_s = 300 is fully L (rule row 2), Fn_s = 400 fully L (column 2): rule 2 * 7 + 2 = 9.
    assert result.firing_strengths.shape == (1, 35)
    assert np.flatnonzero(result.firing_strengths[0]).tolist() == [8]
    assert result.firing_strengths[0, 8] == 1.0


def test_not_dont_care_or_and_weights():
    a = Variable("a", (0, 1), (Term("lo", "trimf", (0, 0, 1)), Term("hi", "trimf", (0, 1, 1))))
    b = Variable("b", (0, 1), (Term("lo", "trimf", (0, 0, 1)), Term("hi", "trimf", (0, 1, 1))))
    y = Variable("y", (0, 1), (Term("lo", "trimf", (0, 0, 0.5)), Term("hi", "trimf", (0.5, 1, 1))))
    rules = (Rule((-1, 0), (2,), 0.5), Rule((1, 2), (1,), 1.0, "or"))
    system = FuzzySystem("t", "mamdani", (a, b), (y,), rules)
    result = evaluate(system, np.array([[0.2, 0.7]]))
    # rule 1: NOT lo(0.2) = 1 - 0.8 = 0.2, don't care b, weight 0.5 -> 0.1
    # rule 2: lo(0.2) OR hi(0.7) = max(0.8, 0.7) = 0.8
    np.testing.assert_allclose(result.firing_strengths[0], [0.1, 0.8])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mamdani_systems(), st.integers(0, 2**32 - 1))
def test_batch_equals_plain_reference_for_every_method(system, seed):
    rows = inputs_for(system, np.random.default_rng(seed), 10)  # the reference is plain Python: slow
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = system.evaluate(rows)
    expected = np.array([reference_evaluate(system, row) for row in rows])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


def skfuzzy_aggregate(system: FuzzySystem, row: np.ndarray) -> np.ndarray:
    """The paper's min-max Mamdani aggregation written with scikit-fuzzy's own functions."""
    output = system.outputs[0]
    x = np.linspace(output.range[0], output.range[1], system.points)

    def degree(variable, term_index, value):
        term = variable.terms[term_index - 1]
        universe = np.array([value])
        if term.shape == "trimf":
            return float(skfuzzy.trimf(universe, list(term.params))[0])
        a, b, c, d = term.params
        big = 1e12  # scikit-fuzzy's trapmf wants finite feet; a far one is the same on this range
        return float(skfuzzy.trapmf(universe, [a, b, min(c, big), min(d, big)])[0])

    aggregated = np.zeros_like(x)
    for rule in system.rules:
        strength = min(degree(v, i, value) for v, i, value in zip(system.inputs, rule.antecedent, row))
        term = output.terms[rule.consequent[0] - 1]
        params = [min(p, 1e12) for p in term.params]
        mu = skfuzzy.trimf(x, params) if term.shape == "trimf" else skfuzzy.trapmf(x, params)
        aggregated = np.fmax(aggregated, np.fmin(strength, mu))
    return aggregated


@settings(max_examples=100, deadline=None)
@given(st.floats(0, 900), st.floats(0, 2800))
def test_paper_aggregated_set_agrees_with_scikit_fuzzy(paper_system, ft, fn):
    _, mu = aggregated_membership(paper_system, np.array([[ft, fn]]))
    np.testing.assert_allclose(mu[0], skfuzzy_aggregate(paper_system, np.array([ft, fn])), atol=1e-6)


def test_paper_centroid_agrees_with_scikit_fuzzy_on_the_matlab_grid(paper_system):
    rng = np.random.default_rng(7)
    rows = np.column_stack([rng.uniform(0, 900, 200), rng.uniform(0, 2800, 200)])
    x = np.linspace(0, 300, 101)
    expected = [np.sum(x * m) / np.sum(m) for m in (skfuzzy_aggregate(paper_system, r) for r in rows)]
    np.testing.assert_allclose(paper_system.evaluate(rows)[:, 0], expected, atol=1e-6)


def test_sugeno_weighted_average_and_sum():
    x = Variable("x", (0, 10), (Term("lo", "trimf", (0, 0, 10)), Term("hi", "trimf", (0, 10, 10))))
    y = Variable("y", (0, 100), (Term("c", "constant", (10.0,)), Term("l", "linear", (2.0, 1.0))))
    rules = (Rule((1,), (1,)), Rule((2,), (2,)))
    average = FuzzySystem("s", "sugeno", (x,), (y,), rules, defuzzification="wtaver")
    total = FuzzySystem("s", "sugeno", (x,), (y,), rules, defuzzification="wtsum")
    # x = 4: lo 0.6 -> 10, hi 0.4 -> 2 * 4 + 1 = 9
    assert average.evaluate([[4.0]])[0, 0] == pytest.approx((0.6 * 10 + 0.4 * 9) / 1.0)
    assert total.evaluate(np.array([[4.0], [4.0]]))[:, 0].tolist() == pytest.approx([9.6, 9.6])


def test_bad_inputs_are_errors_naming_the_variable(paper_system):
    with pytest.raises(InputDataError, match=r"shape \(n, 2\)"):
        paper_system.evaluate(np.zeros((3, 3)))
    with pytest.raises(InputDataError, match="'Fn_s' in row 2"):
        paper_system.evaluate(np.array([[1.0, 2.0], [1.0, np.nan]]))


def skfuzzy_membership(term, x):
    """A term's degrees from scikit-fuzzy's own function (its parameter order where it differs)."""
    p = term.params
    if term.shape == "trimf":
        return skfuzzy.trimf(x, list(p))
    if term.shape == "trapmf":
        return skfuzzy.trapmf(x, [max(min(v, 1e12), -1e12) for v in p])
    if term.shape == "gaussmf":
        return skfuzzy.gaussmf(x, p[1], p[0])
    if term.shape == "gbellmf":
        return skfuzzy.gbellmf(x, p[0], p[1], p[2])
    return skfuzzy.sigmf(x, p[1], p[0])


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    mamdani_systems(shapes=("trimf", "trapmf", "gaussmf", "gbellmf", "sigmf"), methods=False), st.integers(0, 2**32 - 1)
)
def test_random_systems_aggregate_as_scikit_fuzzy_does(system, seed):
    """min-max Mamdani aggregation written with scikit-fuzzy's memberships and fuzzy operators."""
    rows = inputs_for(system, np.random.default_rng(seed), 5)
    for o, output in enumerate(system.outputs):
        x, mu = aggregated_membership(system, rows, o)
        for row, got in zip(rows, mu):
            expected = np.zeros_like(x)
            for rule in system.rules:
                degrees = []
                for variable, index, value in zip(system.inputs, rule.antecedent, row):
                    if index == 0:
                        degrees.append(1.0 if rule.connective == "and" else 0.0)
                        continue
                    degree = float(skfuzzy_membership(variable.terms[abs(index) - 1], np.array([value]))[0])
                    degrees.append(1.0 - degree if index < 0 else degree)
                strength = (min(degrees) if rule.connective == "and" else max(degrees)) * rule.weight
                index = rule.consequent[o]
                if index == 0:
                    continue
                shape = skfuzzy_membership(output.terms[abs(index) - 1], x)
                expected = np.fmax(expected, np.fmin(strength, 1.0 - shape if index < 0 else shape))
            np.testing.assert_allclose(got, expected, atol=1e-6)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mamdani_systems(), st.integers(0, 2**32 - 1))
def test_outputs_lie_inside_their_ranges(system, seed):
    rows = inputs_for(system, np.random.default_rng(seed), 20)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        outputs = system.evaluate(rows)
    for o, variable in enumerate(system.outputs):
        low, high = variable.range
        assert np.all((outputs[:, o] >= low - 1e-9) & (outputs[:, o] <= high + 1e-9))


def test_sugeno_divides_every_output_by_every_rule_s_strength():
    # MATLAB's evalfis (fis.c: total_w sums all rules' strengths) for a rule whose consequent is
    # 0 for an output: it adds 0 to that output's sum and its strength to the denominator. At
    # x = 4, lo = 0.6 and hi = 0.4: y1 = 0.6 * 10 / 1.0 and y2 = 0.4 * 20 / 1.0.
    x = Variable("x", (0, 10), (Term("lo", "trimf", (0, 0, 10)), Term("hi", "trimf", (0, 10, 10))))
    y1 = Variable("y1", (0, 10), (Term("ten", "constant", (10.0,)),))
    y2 = Variable("y2", (0, 20), (Term("twenty", "constant", (20.0,)),))
    rules = (Rule((1,), (1, 0)), Rule((2,), (0, 1)))
    system = FuzzySystem("split", "sugeno", (x,), (y1, y2), rules, defuzzification="wtaver")
    assert system.evaluate([[4.0]])[0].tolist() == pytest.approx([6.0, 8.0])
    result = evaluate(system, np.array([[4.0], [0.0], [10.0]]))
    np.testing.assert_allclose(result.outputs, [[6.0, 8.0], [10.0, 0.0], [0.0, 20.0]])
    assert not result.no_rule_fired.any()  # at x = 0 a rule fired: y2 is 0 / 1, not the midpoint


def test_an_overflowing_consequent_is_an_error_not_no_rule_fired():
    x = Variable("x", (0, 1e10), (Term("all", "trapmf", (-np.inf, -np.inf, np.inf, np.inf)),))
    y = Variable("y", (0, 0), (Term("steep", "linear", (1e300, 0.0)),))
    system = FuzzySystem("o", "sugeno", (x,), (y,), (Rule((1,), (1,)),), defuzzification="wtaver")
    assert system.evaluate([[2.0]])[0, 0] == 2e300
    for rows in ([[1e10]], [[2.0], [1e10]]):
        with pytest.raises(InputDataError, match=f"output 'y' in row {len(rows)} is not a finite number"):
            system.evaluate(np.array(rows))


def test_a_tiny_sigma_gives_the_same_row_alone_and_in_a_batch():
    # Issue 10: gaussmf sigma 1e-320 passed the non-zero check, gave NaN, and the same row
    # scored 15.0 alone and 16.80 in a batch. It is a spike: 1 at its centre, 0 elsewhere.
    spike = Variable("x", (0, 10), (Term("spike", "gaussmf", (1e-320, 5.0)), Term("all", "trimf", (0, 5, 10))))
    y = Variable("y", (0, 30), (Term("low", "trimf", (0, 5, 10)), Term("mid", "trimf", (10, 15, 20))))
    system = FuzzySystem("spike", "mamdani", (spike,), (y,), (Rule((1,), (2,)), Rule((2,), (1,))))
    rows = np.array([[5.0], [4.0], [5.0]])
    batch = system.evaluate(rows)[:, 0]
    alone = [system.evaluate(row[None, :])[0, 0] for row in rows]
    np.testing.assert_allclose(alone, batch, rtol=1e-12)
    # at 4 the spike is 0: only "all" fires, as if the spike's rule were not there
    without = FuzzySystem("spike", "mamdani", (spike,), (y,), (Rule((2,), (1,)),))
    assert batch[1] == pytest.approx(without.evaluate([[4.0]])[0, 0], rel=1e-12)
