"""Local polynomial fits: exact on polynomials of their degree, the cached even-step fit the same
numbers as the general one."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st

from smds_cli.trials.local_fit import polynomial_fit, steady_fit


@hypothesis_settings(max_examples=30)
@given(
    coefficients=st.lists(st.floats(-500.0, 500.0), min_size=3, max_size=3),
    centre=st.floats(0.3, 0.7),
    count=st.integers(6, 60),
)
def test_polynomial_fit_is_exact_on_quadratics(coefficients, centre, count):
    # Truth: a quadratic's value, slope and half its curvature at the centre, by calculus.
    time_s = centre - 0.001 * np.arange(count)[::-1]
    a, b, c = coefficients
    values = a * time_s**2 + b * time_s + c
    fitted, covariance = polynomial_fit(time_s, values, centre, 2)
    assert fitted[0] == pytest.approx(a * centre**2 + b * centre + c, abs=1e-6)
    assert fitted[1] == pytest.approx(2 * a * centre + b, abs=1e-3)
    assert covariance.shape == (3, 3)


def test_steady_fit_equals_the_general_fit_on_even_samples():
    # Truth: polynomial_fit on the same samples (the general path, no cached design).
    period_s = 0.002
    time_s = 1.0 + period_s * np.arange(40)
    values = np.sin(9.0 * time_s) * 300.0
    for degree in (1, 2, 3):
        general, general_covariance = polynomial_fit(time_s, values, float(time_s[-1]), degree)
        steady, steady_covariance = steady_fit(values, period_s, degree)
        assert steady == pytest.approx(general, rel=1e-8, abs=1e-8)
        assert steady_covariance == pytest.approx(general_covariance, rel=1e-8, abs=1e-12)
