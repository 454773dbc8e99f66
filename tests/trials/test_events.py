"""The grip-lift events on analytic traces whose onsets, rates and hold are known from their
formulas (tests/trials/shapes.py): contacts and load start within 10 ms, peak rates within 5 %."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st
from scipy.signal import savgol_filter

from smds_cli.errors import TrialRejected
from smds_cli.trials.baseline import noise_sd_gf
from smds_cli.trials.events import (
    MAX_RISES,
    ONSET_POWERS,
    _hinge_sse,
    _steady_hinge_sse,
    earliest_rise,
    force_rate,
    is_steady,
    peak_rate,
    rate_kernel,
    reference_index,
    sg_window,
    threshold_crossing,
)
from smds_cli.trials.logs import TrialLog
from smds_cli.trials.trial import AnalysisOptions, analyse_log

from .shapes import event_trace, onsets, preloaded_trace, sample, truths


@pytest.mark.parametrize(
    ("kind", "exponent"),
    [("linear", 1.0), ("power", 0.5), ("power", 1.5), ("power", 2.5), ("minjerk", 1.0)],
)
@pytest.mark.parametrize("rate_hz", [500, 1000])
def test_onsets_without_noise(kind, exponent, rate_hz):
    trace = event_trace(kind, exponent)
    result = analyse_log(sample(trace, rate_hz, trace.liftoff_s + 0.6), 300.0, 0.55)
    assert np.max(np.abs(onsets(result) - truths(trace))) < 0.010
    assert result["preload_s"] == pytest.approx(result["load_start_s"] - result["touch_thumb_s"])
    assert result["loading_s"] == pytest.approx(trace.liftoff_s - trace.load.onset_s, abs=0.010)


@pytest.mark.parametrize(("kind", "exponent"), [("linear", 1.0), ("power", 0.7), ("power", 1.3)])
def test_onsets_with_half_a_gf_of_noise(kind, exponent):
    """Forces that leave their baseline with a finite (or steep) rate, as a touch does: within
    10 ms with 0.5 gf of noise at 1 kHz, load and grip leading or lagging each other."""
    for seed, lag_s in enumerate([0.06, 0.1, 0.15]):
        trace = event_trace(kind, exponent, lag_s)
        result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=seed), 300.0, 0.55)
        assert np.max(np.abs(onsets(result) - truths(trace))) < 0.010


@pytest.mark.parametrize("kind", ["linear", "power", "minjerk"])
@pytest.mark.parametrize(
    ("rise_s", "gap_s", "level_gf"),
    [(0.08, 0.0, 30.0), (0.08, 0.04, 30.0), (0.15, 0.0, 30.0), (0.15, 0.04, 30.0), (0.08, 0.04, 6.0)],
)
def test_a_touch_with_a_preload_that_levels_off_is_found_at_the_contact(kind, rise_s, gap_s, level_gf):
    """The grip rises at contact to a preload, levels off (its rate dips under the threshold)
    and rises again with the load: the touch is the contact, not the loading phase's start (the
    published rule alone was 15 ms early to 90 ms late here), and a 6 gf preload, which never
    reaches 2 % of the peak, is fitted on its own rise (it came 100-160 ms early). Truth: the
    contact and load-start times written into the formulas."""
    trace = preloaded_trace(kind, rise_s, gap_s, level_gf)
    for noise_gf, seed in ((0.0, 0), (0.5, 1), (0.5, 2)):
        result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=seed), 300.0, 0.55)
        touches = np.array([result["touch_thumb_s"], result["touch_index_s"]])
        assert np.max(np.abs(touches - [trace.thumb.onset_s, trace.index.onset_s])) < 0.010
        if kind == "linear" or noise_gf == 0.0:  # t^1.5 and minimum-jerk loads start smoothly: below
            assert abs(result["load_start_s"] - trace.load.onset_s) < 0.010


@pytest.mark.parametrize(("kind", "exponent"), [("linear", 1.0), ("power", 0.7), ("power", 1.5), ("minjerk", 1.0)])
def test_an_onset_from_rest_is_the_published_rule(kind, exponent):
    """Forces that leave rest once (no preload): the step back through earlier rises never
    moves the published crossing, on any channel, with or without noise. Truth: the published
    rule alone (threshold_crossing)."""
    for seed, lag_s in enumerate([0.06, 0.1, 0.15]):
        trace = event_trace(kind, exponent, lag_s)
        for noise_gf in (0.0, 0.5, 1.0):
            log = sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=seed)
            baseline = int(np.searchsorted(log.time_s, log.time_s[0] + 0.2, side="right"))
            for force in (log.grip_thumb_gf, log.grip_index_gf, 300.0 - log.base_gf):
                reference, _ = reference_index(force, baseline, force.size)
                rate = force_rate(force[: reference + rate_kernel(1000.0).size], 1000.0)
                crossing, threshold = threshold_crossing(rate, reference, baseline, 1000.0)
                noise = noise_sd_gf(force[:baseline])
                assert earliest_rise(rate, force, crossing, baseline, threshold, noise) == crossing


def test_smooth_onsets_in_noise_are_only_known_to_tens_of_ms():
    # A minimum-jerk force (~ t^3 at first) stays below 0.5 gf of noise for tens of ms: no
    # detector sees its start, so the 10 ms bound does not hold there (README figures).
    trace = event_trace("minjerk")
    errors = []
    for seed in range(3):
        result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=seed), 300.0, 0.55)
        errors.append(onsets(result) - truths(trace))
    assert np.max(np.abs(errors)) < 0.060


@pytest.mark.parametrize("noise_gf", [0.0, 0.5])
@pytest.mark.parametrize(("kind", "exponent"), [("minjerk", 1.0), ("linear", 1.0), ("power", 1.5), ("power", 2.5)])
def test_peak_rates_within_5_percent(kind, exponent, noise_gf):
    """Bell-shaped (minimum-jerk) rates peaking well before lift-off, ramps that start with a kink
    (where an order-3 derivative overshoots by 6 %) and rates still rising at lift-off (t^1.5,
    t^2.5: the peak is the rate at lift-off); truth: the formulas' rates (for minimum-jerk
    30 A u^2 (1 - u)^2 / T) at their peak on a fine grid up to lift-off."""
    trace = event_trace(kind, exponent)
    result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=1), 300.0, 0.55)
    grid = np.linspace(0.3, trace.liftoff_s, 20001)
    grip_peak = float(np.max(0.5 * (trace.thumb.rate(grid) + trace.index.rate(grid))))
    load_peak = float(np.max(trace.load.rate(grid)))
    assert result["peak_grip_rate_gfs"] == pytest.approx(grip_peak, rel=0.05)
    assert result["peak_load_rate_gfs"] == pytest.approx(load_peak, rel=0.05)
    if noise_gf == 0 and kind != "linear":  # a ramp's rate has no one peak instant
        when = grid[np.argmax(trace.load.rate(grid))]
        assert result["peak_load_rate_time_s"] == pytest.approx(when, abs=0.005)
    thumb = analyse_log(
        sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=1), 300.0, 0.55, AnalysisOptions(grip="thumb")
    )
    assert thumb["peak_grip_rate_gfs"] == pytest.approx(float(np.max(trace.thumb.rate(grid))), rel=0.05)


def test_grip_load_ratio_and_static_hold():
    """The grip levels off at 520 gf before the hold (both digits): the hold grip is 520 gf and
    the hold margin 520 - W / (2 mu) (eq. 5 in the static phase); the ratio is F_nm / F_t, F_t the
    nominal weight eq. 5 uses on a base-cell rig."""
    trace = event_trace("minjerk")
    result = analyse_log(sample(trace, 1000, 1.8, 0.5, seed=2), 300.0, 0.55)
    assert result["hold_grip_gf"] == pytest.approx(520.0, abs=0.5)
    assert result["hold_sm_gf"] == pytest.approx(520.0 - 300.0 / 1.1, abs=0.5)
    assert result["grip_load_ratio"] == pytest.approx(result["fn_liftoff_gf"] / 300.0)
    assert result["grip_load_ratio"] == pytest.approx(np.mean(trace.grip_at(trace.liftoff_s)) / 300.0, abs=0.01)


def test_force_rate_is_exact_on_cubics():
    # A Savitzky-Golay derivative of order 3 reproduces a cubic's derivative (calculus).
    time_s = np.arange(0.0, 1.0, 0.002)
    values = 5.0 + 40.0 * time_s - 90.0 * time_s**2 + 60.0 * time_s**3
    rate = force_rate(values, 500.0)
    inner = slice(20, -20)
    assert np.allclose(rate[inner], (40.0 - 180.0 * time_s + 180.0 * time_s**2)[inner], atol=1e-6)


@pytest.mark.parametrize("rate_hz", [100.0, 500.0, 1000.0])
@pytest.mark.parametrize("samples", [3, 6, 7, 40, 61, 62, 63, 500])
def test_peak_rate_equals_scipys_savgol_filter_with_fitted_edges(rate_hz, samples):
    # Truth: another implementation, scipy.signal.savgol_filter(order 2, deriv 1, mode="interp"),
    # on the same samples (the window shrinks to the segment when it is shorter).
    rng = np.random.default_rng(samples)
    time_s = np.arange(samples) / rate_hz
    force = np.cumsum(rng.normal(1.0, 1.0, samples)) * 40.0
    window = min(sg_window(rate_hz), samples - (1 - samples % 2))
    rates = savgol_filter(force, window, 2, deriv=1, delta=1.0 / rate_hz, mode="interp")
    rate, when = peak_rate(force, time_s, rate_hz, -1.0, 1e9)
    assert rate == pytest.approx(rates.max(), rel=1e-10) and when == time_s[np.argmax(rates)]
    assert np.isnan(peak_rate(force, time_s, rate_hz, float("nan"), 1e9)).all()


def least_squares_sse(time_s, rise, onset_s, power):
    """The residual of rise ~ c (t - t0)^q by numpy's lstsq (no formula of the code under test)."""
    hinge = np.where(time_s > onset_s, np.abs(time_s - onset_s), 0.0) ** power
    residual = rise - hinge * np.linalg.lstsq(hinge[:, None], rise, rcond=None)[0][0]
    return float(residual @ residual)


@hypothesis_settings(max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), size=st.integers(3, 60), every=st.integers(1, 4), dt=st.floats(1e-4, 0.01))
def test_the_steady_coarse_grid_is_the_least_squares_hinge_fit(seed, size, every, dt):
    # Truth: one least-squares fit per (power, onset), by numpy.linalg.lstsq.
    rng = np.random.default_rng(seed)
    time_s = -0.1 + dt * np.arange(size)
    rise = np.abs(rng.normal(0.0, 5.0, size)) + np.maximum(time_s, 0.0) * 300.0
    onsets = time_s[:-1:every]
    expected = [[least_squares_sse(time_s, rise, t0, q) for t0 in onsets] for q in ONSET_POWERS]
    scale = float(rise @ rise)
    assert np.allclose(_steady_hinge_sse(rise, every, onsets.size), expected, rtol=1e-9, atol=1e-12 * scale)
    assert np.allclose(_hinge_sse(time_s, rise, onsets, ONSET_POWERS), expected, rtol=1e-9, atol=1e-12 * scale)
    assert is_steady(time_s) and not is_steady(np.array([0.0, 0.001, 0.0021, 0.003]))


def test_onsets_on_unevenly_spaced_samples():
    """Sample times jittered by up to a third of a step take the general (single precision)
    coarse grid: the onsets are as good as on a steady clock. Truth: the formulas' onsets."""
    trace = event_trace("linear", 1.0, 0.1)
    log = sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=3)
    jitter = np.random.default_rng(3).uniform(-0.33e-3, 0.33e-3, log.time_s.size)
    time_s = log.time_s + jitter  # still increasing: steps of 1 +- 0.66 ms
    forces = [
        trace.thumb.force(time_s),
        trace.index.force(time_s),
        trace.weight_gf - np.minimum(trace.load.force(time_s), 300.0),
    ]
    noise = np.random.default_rng(4).normal(0.0, 0.5, (3, time_s.size))
    uneven = TrialLog(time_s, *(forces + noise), 0)
    assert not is_steady(uneven.time_s)
    result = analyse_log(uneven, 300.0, 0.55)
    assert np.max(np.abs(onsets(result) - truths(trace))) < 0.010


def rise_case(segments):
    """A hand-made rate (gf/s) and tared force (gf): (samples, rate, force) per segment."""
    rate = np.concatenate([np.full(n, r, dtype=float) for n, r, _ in segments])
    force = np.concatenate([np.full(n, f, dtype=float) for n, _, f in segments])
    return rate, force


@pytest.mark.parametrize(
    ("segments", "crossing", "expected", "why"),
    [
        # baseline 10 samples; threshold 1 gf/s; noise 0.1 gf, so "above rest" is above 1 gf
        ([(10, 0, 0), (5, 5, 20), (10, 0, 20), (5, 5, 40)], 25, 10, "a preload: step back to its start"),
        ([(10, 0, 0), (5, 5, 20), (10, 0, 0.5), (1, 5, 0.5), (4, 5, 40)], 25, 25, "at rest at the crossing (re-grasp)"),
        ([(10, 0, 0), (5, 5, 0.5), (10, 0, 3), (5, 5, 40)], 25, 25, "the earlier run is at rest (a creep after it)"),
        ([(10, 0, 0)] + [(1, 5, 5), (1, 0, 5)] * 20 + [(5, 5, 40)], 50, 50 - 2 * MAX_RISES, "at most MAX_RISES steps"),
    ],
)
def test_earliest_rise_follows_its_rule(segments, crossing, expected, why):
    # Truth: the rule as the docstring states it, on arrays where each step is visible by eye.
    rate, force = rise_case(segments)
    assert earliest_rise(rate, force, crossing, 10, 1.0, 0.1) == expected, why


def test_peak_rates_at_a_high_rate_take_memory_in_proportion_to_the_window():
    # At 100 kHz the rate window is 6,201 samples; the one-sided ends once took a half window by
    # a window matrix (154 MB here, 15 GB at 1 MHz). Truth: a ramp of 750 gf/s, its rate.
    import tracemalloc

    time_s = np.arange(30_000) / 100_000.0
    force = 750.0 * time_s
    tracemalloc.start()
    try:
        rate, _ = peak_rate(force, time_s, 100_000.0, 0.0, time_s[-1])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert rate == pytest.approx(750.0, rel=1e-6) and peak < 20 * 2**20


def test_a_log_faster_than_100_khz_is_refused_before_any_work():
    # 1 us steps (a time column in microseconds read as seconds looks so): bad_time, its reason.
    time_s = np.arange(500_000) * 1e-6
    flat = np.zeros(time_s.size)
    with pytest.raises(TrialRejected) as rejected:
        analyse_log(TrialLog(time_s, flat, flat, flat + 300.0, 0), 300.0, 0.55)
    assert rejected.value.status == "bad_time"
    assert rejected.value.reason.startswith("time_s steps by a median of 1e-06 s (1e+06 Hz), faster than the 100000 Hz")


def test_the_reference_is_the_last_sample_below_a_quarter_of_the_peak():
    # The published rule's step 1 (WAY-EEG-GAL's event code), by hand: the peak 100 gf at index
    # 9; the last sample before it under 25 gf is index 5 (20 gf; 30 and 45 gf come after).
    force = np.array([0.0, 0.0, 0.0, 5.0, 30.0, 20.0, 30.0, 45.0, 80.0, 100.0, 90.0])
    assert reference_index(force, 3, force.size) == (5, 100.0)
    assert reference_index(np.zeros(8), 3, 8) == (-1, 0.0)  # a force that never rises


def numeric_rate(force, grid: np.ndarray) -> np.ndarray:
    """A formula force's rate on a fine grid by central differences (truth independent of smds)."""
    return np.gradient(force(grid), grid)


@pytest.mark.parametrize("kind", ["linear", "minjerk"])
def test_peak_rates_are_the_loading_phases_and_the_preloads_its_own(kind):
    """A fast preload (90 gf in 80 ms, a quarter sine: peak rate 90 pi / 2 / 0.08 = 1767 gf/s,
    faster than the loading phase's) before the loading phase: the peak grip and load rates are
    those between the load start and lift-off (the literature's loading-phase measure; the
    contact transient would win otherwise), the preload's peak its own column. Truth: the
    formulas' rates on a fine grid over each phase."""
    trace = preloaded_trace(kind, 0.08, 0.1, 90.0)
    result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, 0.0), 300.0, 0.55)

    def grip(t):
        return 0.5 * (trace.thumb.force(t) + trace.index.force(t))

    loading = np.linspace(trace.load.onset_s, trace.liftoff_s, 20001)
    preload = np.linspace(trace.thumb.onset_s, trace.load.onset_s, 20001)
    loading_peak = float(np.max(numeric_rate(grip, loading)))
    preload_peak = float(np.max(numeric_rate(grip, preload)))
    assert preload_peak > 1.2 * loading_peak  # the case: a contact transient faster than the loading
    assert result["peak_grip_rate_gfs"] == pytest.approx(loading_peak, rel=0.05)
    assert trace.load.onset_s - 0.01 <= result["peak_grip_rate_time_s"] <= trace.liftoff_s
    assert result["peak_load_rate_gfs"] == pytest.approx(float(np.max(trace.load.rate(loading))), rel=0.05)
    assert result["peak_preload_grip_rate_gfs"] == pytest.approx(preload_peak, rel=0.10)


def test_the_relative_margin_is_sm_over_the_grip_at_liftoff():
    """Sm / F_n beside Sm% (eq. 7 divides by the slip force instead). Truth: the formulas' grip
    at lift-off and W / (2 mu)."""
    trace = event_trace("minjerk")
    result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, 0.0), 300.0, 0.55)
    grip = float(np.mean(trace.grip_at(trace.liftoff_s)))
    slip = 300.0 / (2 * 0.55)
    assert result["relative_sm_pct"] == pytest.approx(100.0 * (grip - slip) / grip, abs=0.05)
    assert result["sm_pct"] == pytest.approx(100.0 * (grip - slip) / slip, abs=0.1)
