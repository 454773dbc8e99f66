"""Despiking: the rule (a running median of five, a limit of 8 noise SDs and at least 5 gf) on
random and on every short log, against the rule computed by sorting each window."""

import numpy as np
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st

from smds_cli.trials.despiking import despiked


@hypothesis_settings(max_examples=100)
@given(
    seed=st.integers(0, 2**32 - 1),
    size=st.integers(1, 60),
    spikes=st.lists(st.tuples(st.integers(0, 59), st.floats(-400.0, 400.0)), max_size=4),
    noise=st.floats(0.0, 3.0),
)
def test_despiked_is_a_running_median_of_five_test(seed, size, spikes, noise):
    # Truth: median_of_five_cleaned (medians by sorting); whatever the shortcut for logs without
    # a step, the result must be this one.
    rng = np.random.default_rng(seed)
    values = np.cumsum(rng.normal(0.0, 2.0, size))
    for at, height in spikes:
        values[at % size] += height
    expected, expected_count = median_of_five_cleaned(values, max(8.0 * noise, 5.0))
    cleaned, count = despiked(values, noise)
    assert count == expected_count and np.array_equal(cleaned, expected)
    rows, counts = despiked(np.vstack([values, values[::-1]]), [noise, noise])
    assert counts.tolist() == [count, count] and np.array_equal(rows[0], cleaned)


def median_of_five_cleaned(values: np.ndarray, limit: float) -> tuple[np.ndarray, int]:
    """The despiking rule by sorting each window of five (edges repeated)."""
    padded = np.concatenate(([values[0]] * 2, values, [values[-1]] * 2))
    medians = np.array([np.sort(padded[i : i + 5])[2] for i in range(values.size)])
    flagged = np.abs(values - medians) > limit
    return np.where(flagged, medians, values), int(flagged.sum())


def test_despiked_on_every_short_log_around_the_limit():
    # Truth: median_of_five_cleaned, on every log of up to 5 samples over levels on either
    # side of the 5 gf limit (noise 0), where a shortcut that skips the ends would miss one.
    levels = (0.0, 4.0, 5.0, 8.0, 10.5)
    for size in range(1, 6):
        for combination in np.ndindex(*(len(levels),) * size):
            values = np.array([levels[k] for k in combination])
            expected, count = median_of_five_cleaned(values, 5.0)
            cleaned, spikes = despiked(values, 0.0)
            assert spikes == count and np.array_equal(cleaned, expected)
    assert despiked(np.array([0.0, 4.0, 8.0, 0.0]), 0.0)[1] == 1
