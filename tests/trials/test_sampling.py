"""A log's time base: gaps found in seconds against the local sample period (not a rate change,
not two dropped rows), windows counted on the time column, and the events' uniform grid bounded."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st

from smds_cli.trials.sampling import (
    GAP_PERIODS,
    covers,
    first_run,
    gaps,
    is_uneven,
    looks_like_milliseconds,
    overlapping,
    uniform_grid,
    window_end,
)


def test_a_long_step_is_a_gap_with_its_times():
    # Truth: a 1 kHz column with samples 0.500-0.799 s removed, by construction: the step from
    # 0.499 s to 0.800 s spans 301 periods.
    time_s = np.arange(1000) / 1000.0
    time_s = time_s[(time_s < 0.4995) | (time_s > 0.7995)]
    (gap,) = gaps(time_s)
    assert (gap.start_s, gap.end_s) == (pytest.approx(0.499), pytest.approx(0.8))
    assert gap.periods == pytest.approx(301.0) and gap.duration_s == pytest.approx(0.301)
    assert "no samples from 0.499 s to 0.8 s (301 ms, 301 sample periods)" == gap.describe()
    assert overlapping([gap], 0.7, 0.9) == [gap] and overlapping([gap], 0.8, 0.9) == []


@pytest.mark.parametrize("factor", [0.1, 0.5, 2.0, 10.0, 100.0])
def test_a_rate_change_is_not_a_gap(factor):
    # Truth: 1 kHz, then from 1 s every step `factor` ms: no step is longer than its neighbours'.
    first = np.arange(1000) / 1000.0
    time_s = np.concatenate((first, first[-1] + factor * 1e-3 * np.arange(1, 400)))
    assert gaps(time_s) == [] and is_uneven(time_s)


def test_missing_rows_make_a_gap_only_from_three_on():
    # Truth: GAP_PERIODS = 3.5 local periods; removing k rows makes a step of k + 1 periods.
    for missing, is_gap in ((1, False), (2, False), (3, True), (10, True)):
        time_s = np.delete(np.arange(200) / 100.0, np.arange(100, 100 + missing))
        assert bool(gaps(time_s)) == is_gap, missing
    assert 3 < GAP_PERIODS < 4


def test_two_gaps_close_together_are_both_found():
    # Truth: steps of 1 ms except two of 50 ms, 3 samples apart (the neighbours' median stays 1 ms).
    steps = np.full(100, 0.001)
    steps[[40, 44]] = 0.05
    time_s = np.concatenate(([0.0], np.cumsum(steps)))
    assert [gap.index for gap in gaps(time_s)] == [40, 44]


def test_windows_are_counted_in_seconds():
    # Truth: at 100 Hz printed to two decimals, 0.2 s from sample 10 holds 20 samples whatever
    # the rounding of 0.1 + 0.2; after a rate change to 1 kHz the same 0.2 s holds 200.
    time_s = np.round(np.arange(100) / 100.0, 2)
    assert window_end(time_s, 10, 0.2, 0.01) == 30
    fast = np.concatenate((time_s, time_s[-1] + np.arange(1, 1001) / 1000.0))
    assert window_end(fast, 100, 0.2, 0.001) - 100 == 200
    # A log covers 0.2 s from a sample if its samples, each one period long, reach that far.
    assert covers(time_s, 79, 0.2, 0.01) and not covers(time_s, 81, 0.2, 0.01)


def test_the_events_grid_is_steady_and_bounded():
    # Truth: the median step; a burst of 1 us steps cannot blow the grid past 4 x the samples.
    time_s = np.concatenate((np.arange(500) / 1000.0, 0.5 + np.arange(1, 101) * 1e-6))
    grid = uniform_grid(time_s)
    assert grid.size <= 4 * time_s.size and grid[0] == 0.0 and grid[-1] <= time_s[-1]
    assert np.ptp(np.diff(grid)) < 1e-12
    assert np.diff(uniform_grid(np.arange(300) / 300.0))[0] == pytest.approx(1 / 300.0)


def test_milliseconds_are_recognised_by_their_step():
    # Truth: a 1 kHz log timed in ms steps by 1; one at 100 Hz by 10; a 1 Hz log in s by 1 too,
    # but its baseline check comes first (tests/trials/test_trial.py).
    assert looks_like_milliseconds(1.0) and looks_like_milliseconds(10.0)
    assert not looks_like_milliseconds(0.001) and not looks_like_milliseconds(1000.0)


def first_full_run(band: np.ndarray, dwell: int, start: int) -> int:
    """The definition: the first start from ``start`` whose next ``dwell`` samples are all in."""
    return next((i for i in range(start, band.size - dwell + 1) if band[i : i + dwell].all()), -1)


def test_dwelling_is_the_definition_on_every_short_band():
    # Truth: first_full_run, on every band of up to 9 samples, every dwell and start.
    for size in range(10):
        for bits in range(2**size):
            band = np.array([(bits >> k) & 1 for k in range(size)], dtype=bool)
            for dwell in range(1, size + 2):
                for start in range(size + 2):
                    assert first_run(band, dwell, start) == first_full_run(band, dwell, start)


@hypothesis_settings(max_examples=200)
@given(
    in_band=st.lists(st.booleans(), min_size=1, max_size=80),
    runs=st.lists(st.integers(0, 79), max_size=3),
    dwell=st.integers(1, 12),
    where=st.floats(0.0, 1.0),
)
def test_dwelling_finds_the_first_run_long_enough(in_band, runs, dwell, where):
    # Truth: the definition, every start tried in turn; long runs too, not only coin flips.
    band = np.array(in_band, dtype=bool)
    for at in runs:
        band[at : at + 2 * dwell] = True
    start = int(where * band.size)
    assert first_run(band, dwell, start) == first_full_run(band, dwell, start)


def test_dwelling_in_a_band_that_flickers_falls_back_to_one_scan():
    # Truth: the definition; 40 runs of two samples before the first of ten.
    band = np.array([True, True, False] * 40 + [True] * 10 + [False] * 5)
    assert first_run(band, 10, 0) == 120 and first_run(band, 11, 0) == -1
