"""A channel read at an instant: exact on quadratics, the same for a list of channels as alone."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st

from smds_cli.trials.local_fit import value_at


@hypothesis_settings(max_examples=30)
@given(
    coefficients=st.lists(st.floats(-500.0, 500.0), min_size=3, max_size=3),
    at=st.floats(0.3, 0.7),
    half_width=st.floats(0.005, 0.05),
)
def test_value_at_is_exact_on_quadratics(coefficients, at, half_width):
    # Truth: a quadratic's value and slope, evaluated by numpy's polyval and calculus.
    time_s = np.arange(0.0, 1.0, 0.001)
    values = np.polyval(coefficients, time_s)
    value, rate, _ = value_at(time_s, values, at, half_width)
    assert value == pytest.approx(np.polyval(coefficients, at), abs=1e-6)
    assert rate == pytest.approx(2 * coefficients[0] * at + coefficients[1], abs=1e-4)


def test_value_at_reads_a_list_of_channels_as_rows():
    # Truth: the same call on a 2-D array and on each channel alone.
    time_s = np.arange(0.0, 1.0, 0.001)
    channels = [np.sin(7.0 * time_s), np.cos(3.0 * time_s) * 40.0]
    as_list = value_at(time_s, channels, 0.4321, 0.02)
    as_rows = value_at(time_s, np.vstack(channels), 0.4321, 0.02)
    alone = [value_at(time_s, channel, 0.4321, 0.02) for channel in channels]
    for k in range(2):
        assert as_list[k] == pytest.approx(as_rows[k], rel=1e-12)
        assert as_list[k] == pytest.approx([alone[0][k], alone[1][k]], rel=1e-9)
    assert as_list[2] == pytest.approx(alone[0][2])
