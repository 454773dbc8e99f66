"""The minimum-jerk move: its acceleration against the position profile differentiated
numerically, its peak, and the largest load factor on any interval against dense sampling."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smds_cli.control.transport import STANDARD_GRAVITY, acceleration_m_s2, peak_acceleration_g, peak_load_factor


def test_acceleration_is_the_second_derivative_of_the_position():
    # Truth: x(t) = D (10 s^3 - 15 s^4 + 6 s^5), s = t / T (Flash & Hogan 1985), differentiated by
    # central differences.
    distance, duration, h = 0.2, 1.0, 1e-4
    t = np.linspace(0.01, 0.99, 99)

    def position(time):
        s = time / duration
        return distance * (10 * s**3 - 15 * s**4 + 6 * s**5)

    numeric = (position(t + h) - 2 * position(t) + position(t - h)) / h**2
    np.testing.assert_allclose(acceleration_m_s2(t, distance, duration), numeric, atol=1e-5)
    assert acceleration_m_s2(np.array([-0.5, 1.5]), distance, duration).tolist() == [0.0, 0.0]


@pytest.mark.parametrize(
    ("distance", "duration", "peak_g"),
    [
        (0.3, 0.8, 0.2760),  # everyday's fastest move: its description's 0.28 g
        (0.05, 1.6, 0.0115),  # everyday's slowest: 0.01 g
        (0.2, 1.2, 0.0818),  # calm's fastest: "at most 0.08 g"
        (0.2, 1.0, 0.1177),  # rough's slowest: 0.12 g
        (0.4, 0.6, 0.6541),  # rough's fastest: 0.65 g
    ],
    ids=["everyday-fastest", "everyday-slowest", "calm-fastest", "rough-slowest", "rough-fastest"],
)
def test_peaks_of_the_named_scenarios(distance, duration, peak_g):
    # Hand-computed from the minimum-jerk closed form, peak 10 / sqrt(3) D / T^2 at s = 1/2 -
    # sqrt(3)/6, over g = 9.80665 m/s^2: the peaks the named scenarios' descriptions state.
    assert peak_acceleration_g(distance, duration) == pytest.approx(peak_g, abs=1e-4)
    dense = acceleration_m_s2(np.linspace(0, duration, 100001), distance, duration).max() / STANDARD_GRAVITY
    assert peak_acceleration_g(distance, duration) == pytest.approx(dense, rel=1e-8)


@settings(max_examples=60)
@given(
    st.floats(0.0, 0.5),
    st.floats(0.2, 2.0),
    st.floats(-0.5, 3.0),
    st.floats(0.0, 3.0),
)
def test_interval_maximum_matches_dense_sampling(distance, duration, start, length):
    end = start + length
    samples = np.linspace(start, end, 20001)
    dense = 1.0 + acceleration_m_s2(samples, distance, duration).max() / STANDARD_GRAVITY
    found = float(peak_load_factor(distance, duration, start, end))
    assert found >= dense - 1e-12  # never below a sampled value
    # The nearest sample misses the peak by at most half a spacing: a'' there is 208 D / T^4.
    spacing = (end - start) / 20000
    assert found - dense <= 0.5 * 208 * distance / duration**4 * (spacing / 2) ** 2 / STANDARD_GRAVITY + 1e-12
