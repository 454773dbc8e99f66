"""Membership functions: MATLAB's edge cases, the [0, 1] law, and agreement with scikit-fuzzy."""

import math

import numpy as np
import pytest
import skfuzzy
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.membership import membership, parameter_problems, trapmf, trimf
from tests.strategies import terms


def test_trimf_matches_matlab_at_breakpoints():
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    assert trimf(x, (1, 2, 3)).tolist() == [0.0, 0.0, 1.0, 0.0, 0.0]
    # a == b: MATLAB sets x == b to 1 after zeroing x <= a.
    assert trimf(x, (1, 1, 3)).tolist() == [0.0, 1.0, 0.5, 0.0, 0.0]
    assert trimf(x, (2, 2, 2)).tolist() == [0.0, 0.0, 1.0, 0.0, 0.0]


def test_trapmf_shoulders_and_infinite_feet():
    x = np.array([-1.0, 0.0, 100.0, 200.0, 300.0, 5000.0])
    # Ft_s "VL (very light): [0, 0, 100, 300]" of the paper: a left shoulder from 0.
    assert trapmf(x, (0, 0, 100, 300)).tolist() == [0.0, 1.0, 1.0, 0.5, 0.0, 0.0]
    # Fn_s "VH: [2500, 2800, +inf, +inf]": stays 1 past the range, as Table 7 needs at 6429 gf.
    assert trapmf(np.array([2500.0, 2650.0, 2800.0, 6429.0]), (2500, 2800, math.inf, math.inf)).tolist() == [
        0.0,
        0.5,
        1.0,
        1.0,
    ]
    assert trapmf(np.array([-1e9, 0.0, 5.0]), (-math.inf, -math.inf, 0, 10)).tolist() == [1.0, 1.0, 0.5]


def test_degenerate_splines_are_steps():
    x = np.array([0.0, 1.0, 2.0])
    assert membership("smf", x, (2, 0)).tolist() == [0.0, 1.0, 1.0]
    assert membership("zmf", x, (2, 0)).tolist() == [1.0, 1.0, 0.0]


@given(terms(), st.lists(st.floats(-50, 60, allow_nan=False), min_size=1, max_size=30))
def test_membership_lies_in_unit_interval(term, xs):
    degrees = term.membership(np.array(xs))
    assert np.all((degrees >= 0) & (degrees <= 1))


def _skfuzzy(shape, x, p):
    """scikit-fuzzy's function for a MATLAB shape; its argument order differs for some."""
    if shape == "gaussmf":
        return skfuzzy.gaussmf(x, p[1], p[0])
    if shape == "gauss2mf":
        return skfuzzy.gauss2mf(x, p[1], p[0], p[3], p[2])
    if shape == "gbellmf":
        return skfuzzy.gbellmf(x, p[0], p[1], p[2])
    if shape == "sigmf":
        return skfuzzy.sigmf(x, p[1], p[0])
    if shape == "dsigmf":
        return skfuzzy.dsigmf(x, p[1], p[0], p[3], p[2])
    if shape == "psigmf":
        return skfuzzy.psigmf(x, p[1], p[0], p[3], p[2])
    if shape in ("smf", "zmf"):
        return getattr(skfuzzy, shape)(x, p[0], p[1])
    if shape == "pimf":
        return skfuzzy.pimf(x, *p)
    return getattr(skfuzzy, shape)(x, list(p))


@settings(max_examples=200)
@given(terms(shapes=("trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "psigmf", "smf", "zmf", "pimf")))
def test_agrees_with_scikit_fuzzy_between_breakpoints(term):
    """scikit-fuzzy implements the same MATLAB formulas; compare off the breakpoints and feet,
    where the two libraries' tie-breaking (x exactly on a breakpoint) may differ."""
    assume(all(np.isfinite(term.params)))  # scikit-fuzzy's trapmf takes no infinite feet
    assume(not (term.shape == "trimf" and term.params[0] == term.params[1] == term.params[2]))  # a point
    x = np.linspace(-5, 15, 397) + 1e-7
    x = x[np.min(np.abs(x[:, None] - np.array(term.params)[None, :]), axis=1) > 1e-6]
    expected = _skfuzzy(term.shape, x, term.params)
    np.testing.assert_allclose(term.membership(x), expected, atol=1e-9)


def test_dsigmf_is_absolute_difference():
    x = np.linspace(-5, 5, 11)
    expected = np.abs(1 / (1 + np.exp(-2 * (x + 1))) - 1 / (1 + np.exp(-3 * (x - 2))))
    np.testing.assert_allclose(membership("dsigmf", x, (2, -1, 3, 2)), expected)


def test_parameter_problems_collects_reasons():
    assert parameter_problems("trimf", (3, 2, 1)) == ["trimf parameters must not decrease, but got [3, 2, 1]"]
    assert "takes 4 parameters" in parameter_problems("trapmf", (1, 2, 3))[0]
    assert "non-zero sigma" in parameter_problems("gaussmf", (0, 1))[0]
    assert parameter_problems("linear", (1, 2, 3), n_inputs=2) == []
    assert "expected a shape" in parameter_problems("wiggle", (1,))[0]


def test_unknown_shape_is_an_error():
    with pytest.raises(SystemDefinitionError, match="expected a membership function"):
        membership("wiggle", np.zeros(1), (1,))


@given(
    st.lists(terms(shapes=("trimf", "trapmf")), min_size=1, max_size=6),
    st.lists(st.floats(-50, 60, allow_nan=False), min_size=1, max_size=30),
)
def test_many_trapezoids_at_once_equal_one_at_a_time(term_list, xs):
    from smds_cli.fuzzy.membership import trapezoid_rows, trapezoids

    x = np.array(xs)
    rows, params = trapezoid_rows(term_list, 0)
    assert rows.tolist() == list(range(len(term_list)))
    np.testing.assert_array_equal(trapezoids(x, params), np.array([t.membership(x) for t in term_list]))


@pytest.mark.parametrize("sigma", [1e-320, 1e-200, 1e-151, 1e151, 1e200, 1e300])
def test_gaussians_of_extreme_width_are_numbers(sigma):
    # exp(-(x - c)^2 / (2 sigma^2)) in the limits: a spike (1 at c, 0 elsewhere) for a tiny
    # sigma, 1 over any finite distance for a huge one; MATLAB's expression gave NaN for both.
    x = np.array([-1e308, -3.0, 0.0, 1e-300, 2.0, 1e308])
    for degrees in (membership("gaussmf", x, (sigma, 0.0)), membership("gauss2mf", x, (sigma, 0.0, sigma, 0.0))):
        assert not np.isnan(degrees).any() and degrees[2] == 1.0
        if sigma < 1:
            assert degrees[[0, 1, 4, 5]].tolist() == [0.0, 0.0, 0.0, 0.0]
        else:
            assert degrees[1] == pytest.approx(1.0, abs=1e-12) and degrees[0] == 0.0


def test_gaussian_keeps_matlab_expression_for_ordinary_widths():
    x = np.linspace(-3, 3, 13)
    np.testing.assert_array_equal(membership("gaussmf", x, (1.5, 0.5)), np.exp(-((x - 0.5) ** 2) / (2 * 1.5**2)))


def test_flat_sigmoid_is_a_half_even_where_x_minus_c_overflows():
    assert membership("sigmf", np.array([-1.7e308, 0.0, 1.7e308]), (0.0, 1.7e308)).tolist() == [0.5, 0.5, 0.5]


@given(terms(), st.lists(st.sampled_from([-1.7e308, -1e300, -1e10, 0.0, 1e-300, 1e10, 1e300, 1.7e308]), min_size=1))
def test_no_set_gives_nan_however_far_out(term, xs):
    degrees = term.membership(np.array(xs))
    assert np.all((degrees >= 0) & (degrees <= 1))


def test_parameters_past_1e300_and_non_numbers_are_refused():
    assert "within +-1e+300" in parameter_problems("trapmf", (0, 1, 2, 1e308))[0]
    assert parameter_problems("trapmf", (-math.inf, -math.inf, 2, 3)) == []
    assert "must be numbers" in parameter_problems("trimf", (0, "1", 2))[0]
    assert "must be numbers" in parameter_problems("trimf", (0, True, 2))[0]
    assert "must be numbers" in parameter_problems("gaussmf", (10**400, 1))[0]


def test_a_set_that_gives_nan_is_an_error_not_a_degree(monkeypatch):
    from smds_cli.fuzzy import membership as module

    monkeypatch.setitem(module.MEMBERSHIP_FUNCTIONS, "gaussmf", lambda x, p: np.full_like(x, np.nan))
    with pytest.raises(SystemDefinitionError, match=r"gaussmf \[1, 2\] is not a number at x = 3.0"):
        membership("gaussmf", np.array([3.0]), (1, 2))
