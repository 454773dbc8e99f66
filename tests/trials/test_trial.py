"""One trial's margin on analytic traces (tests/trials/shapes.py, never smds synth): exact
without noise, within the stated bounds with noise, and the statuses of lifts that are not."""

import re

import numpy as np
import pytest

from smds_cli.errors import TrialRejected
from smds_cli.trials.logs import TrialLog
from smds_cli.trials.trial import AnalysisOptions, analyse_log, measure_trial

from .shapes import LOAD_KINDS, Profile, Trace, grip_scaled, parallel_trace, random_trace, sample


def true_margin(trace: Trace, cof: float) -> float:
    """Eq. 5 on the formulas: the mean grip at the formula's lift-off minus W / (2 mu)."""
    return float(np.mean(trace.grip_at(trace.liftoff_s))) - trace.weight_gf / (2.0 * cof)


@pytest.mark.parametrize("rate_hz", [500, 1000, 2000])
def test_every_shape_family_without_noise(rate_hz):
    """Linear, power-law (0.5-2.5), minimum-jerk and Gaussian-rate loads, grips of their own
    shapes leading or lagging by up to 80 ms: lift-off within 1 ms, margin within 0.5 gf."""
    rng = np.random.default_rng(rate_hz)
    for kind in LOAD_KINDS:
        for cof in (0.75, 0.28, 0.14):
            trace = random_trace(rng, 500.0, cof, rng.uniform(20, 150), load=kind)
            log = sample(trace, rate_hz, trace.liftoff_s + 0.6, phase=rng.uniform())
            result = analyse_log(log, 500.0, cof)
            assert result["status"] == "ok"
            assert result["liftoff_s"] == pytest.approx(trace.liftoff_s, abs=1e-3)
            assert result["sm_gf"] == pytest.approx(true_margin(trace, cof), abs=0.5)


@pytest.mark.parametrize("draw", [parallel_trace, random_trace], ids=["parallel", "any"])
@pytest.mark.parametrize(("cof", "bound_gf"), [(0.75, 2.0), (0.55, 2.0), (0.28, 2.0), (0.14, 4.0)])
def test_noise_of_half_a_gf_at_1_khz(cof, bound_gf, draw):
    """0.5 gf of noise and offsets up to 10 gf on every channel: margins within 2 gf for
    CoF >= 0.28 and 4 gf at 0.14 (the base's error times 1 / (2 mu), eq. 3), for grips that rise
    at most twice as fast as the load at lift-off, each relative to its level (parallel, as
    people do), and for grips of any shape and lead or lag of their own."""
    rng = np.random.default_rng(int(100 * cof))
    for _ in range(24):
        weight = float(rng.choice([300.0, 500.0]))
        trace = draw(rng, weight, cof, rng.uniform(20, 150))
        offsets = tuple(rng.uniform(-10, 10, 3))
        trace = Trace(trace.load, trace.thumb, trace.index, weight, offsets_gf=offsets)
        log = sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=int(rng.integers(1 << 30)), phase=rng.uniform())
        result = analyse_log(log, weight, cof)
        assert result["status"] == "ok"
        assert abs(result["sm_gf"] - true_margin(trace, cof)) < bound_gf
        assert result["sm_error_gf"] < bound_gf


def minjerk_trace(weight: float, cof: float, margin: float, **extra) -> Trace:
    load = Profile("minjerk", 0.45, 0.8, 1.3 * weight)
    grip = Profile("minjerk", 0.4, 1.0, 1.0)
    liftoff_s = load.when(weight)
    scale = (weight / (2 * cof) + margin) / float(grip.force(liftoff_s))
    grip = Profile("minjerk", 0.4, 1.0, scale)
    return Trace(load, grip, grip, weight, **extra)


def test_put_down_after_the_hold_is_ok():
    # The object goes back down 0.3 s after a 0.2 s hold, long before the log ends.
    trace = minjerk_trace(300.0, 0.55, 45.0)
    down = Trace(trace.load, trace.thumb, trace.index, 300.0, putdown_s=trace.liftoff_s + 0.5)
    result = analyse_log(sample(down, 1000, trace.liftoff_s + 2.0, 0.5, seed=2), 300.0, 0.55)
    assert result["status"] == "ok" and result["sm_gf"] == pytest.approx(45.0, abs=2.0)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("share", [0.6, 0.9])
def test_a_partial_lift_is_no_liftoff_with_both_numbers(share, seed):
    # The fingers slip: the load rises to only 60 % (90 %: the tolerance itself, which noise must
    # not decide either way) of the weight and stays there; without noise and with 0.5 gf.
    load = Profile("minjerk", 0.45, 0.8, share * 300.0)
    grip = Profile("minjerk", 0.4, 0.9, 400.0)
    log = sample(Trace(load, grip, grip, 300.0), 1000, 2.0, 0.5 if seed else 0.0, seed=seed)
    with pytest.raises(TrialRejected) as rejected:
        analyse_log(log, 300.0, 0.55)
    assert rejected.value.status == "no_liftoff"
    fell = float(re.search(r"the base fell by ([0-9.]+) gf", rejected.value.reason).group(1))
    assert fell == pytest.approx(share * 300.0, abs=1.0)
    assert "10% or more short of the nominal weight 300 gf" in rejected.value.reason


def test_a_negative_margin_beyond_the_error_is_implausible():
    # A grip 30 gf under the slip force cannot hold the object: not ok, kept out of the optimum.
    result = analyse_log(sample(minjerk_trace(300.0, 0.55, -30.0), 1000, 2.0, 0.5, seed=4), 300.0, 0.55)
    assert result["status"] == "implausible" and result["sm_gf"] == pytest.approx(-30.0, abs=2.0)
    assert "below the slip force" in result["reason"]
    # A CoF typed as 1e-300 makes the slip force 1.5e302 gf: implausible too, not a silent margin.
    absurd = analyse_log(sample(minjerk_trace(300.0, 0.55, 40.0), 1000, 2.0, 0.5, seed=4), 300.0, 1e-300)
    assert absurd["status"] == "implausible"
    # A small negative margin within the measurement error stays ok.
    near = analyse_log(sample(minjerk_trace(300.0, 0.55, 0.0), 1000, 2.0, 0.5, seed=5), 300.0, 0.55)
    assert near["status"] == "ok"


def test_a_dropout_in_the_loading_phase_is_replaced_and_warned_of():
    trace = minjerk_trace(300.0, 0.55, 45.0)
    log = sample(trace, 1000, 2.0, 0.5, seed=6)
    base = log.base_gf.copy()
    base[np.searchsorted(log.time_s, 0.8)] = 0.0  # a dropout to 0 mid-loading
    result = analyse_log(TrialLog(log.time_s, log.grip_thumb_gf, log.grip_index_gf, base, 0), 300.0, 0.55)
    assert result["liftoff_s"] == pytest.approx(trace.liftoff_s, abs=0.002)
    assert result["sm_gf"] == pytest.approx(45.0, abs=2.0)
    assert "spikes: 1 sample(s) of the base" in result["warnings"]


def test_saturation_before_liftoff_and_near_it():
    trace = minjerk_trace(900.0, 0.14, 200.0)  # F_nm = 3414 gf, beyond the 3100 gf limit
    log = sample(trace, 500, 2.0, 0.2, seed=7)
    clipped = TrialLog(
        log.time_s, np.minimum(log.grip_thumb_gf, 3100), np.minimum(log.grip_index_gf, 3100), log.base_gf, 0
    )
    result = analyse_log(clipped, 900.0, 0.14)
    assert result["status"] == "saturated" and "at or above its limit of 3100 gf" in result["reason"]
    assert np.isnan(result["sm_gf"])
    # F_nm = 3020 gf, within 3 % of the limit, the grip levelling off just after lift-off.
    load = Profile("minjerk", 0.45, 0.8, 1.3 * 600.0)
    liftoff_s = load.when(600.0)
    grip = grip_scaled(Profile("minjerk", 0.4, (liftoff_s - 0.4) / 0.95, 1.0), liftoff_s, 3020.0)
    near = analyse_log(sample(Trace(load, grip, grip, 600.0), 500, 2.0, 0.2, seed=8), 600.0, 0.1)
    assert near["status"] == "ok" and near["sm_gf"] == pytest.approx(20.0, abs=1.0)
    assert "near saturation: the thumb cell read" in near["warnings"]


def test_grip_choice_and_measured_weight():
    trace = minjerk_trace(300.0, 0.55, 40.0)
    log = sample(trace, 500, 2.0)
    index = log.grip_index_gf + np.where(log.time_s > 0.35, 20.0, 0.0)  # the index reads 20 gf more
    log = TrialLog(log.time_s, log.grip_thumb_gf, index, log.base_gf, 0)
    mean = analyse_log(log, 300, 0.55)
    low = analyse_log(log, 300, 0.55, AnalysisOptions(grip="min"))
    assert mean["sm_gf"] == pytest.approx(50.0, abs=0.1) and low["sm_gf"] == pytest.approx(40.0, abs=0.1)
    heavy = analyse_log(log, 310, 0.55, AnalysisOptions(weight_source="measured"))
    assert heavy["sm_gf"] == pytest.approx(50.0, abs=0.1)
    assert "weight: the base measured 300.0 gf, 3.2% under the nominal 310 gf" in heavy["warnings"]


def test_no_baseline_when_the_fingers_are_already_on():
    trace = minjerk_trace(300.0, 0.55, 40.0)
    log = sample(trace, 200, 2.0, 0.5, seed=1)
    late = log.time_s >= 0.6
    moved = TrialLog(log.time_s[late] - 0.6, log.grip_thumb_gf[late], log.grip_index_gf[late], log.base_gf[late], 0)
    with pytest.raises(TrialRejected) as rejected:
        analyse_log(moved, 300, 0.55)
    assert rejected.value.status == "no_baseline"


def test_measures_keep_what_the_figure_needs():
    trace = minjerk_trace(300.0, 0.55, 40.0)
    measures = measure_trial(sample(trace, 1000, 2.0, 0.5, seed=9), 300.0, 0.55)
    assert measures.slip_gf == pytest.approx(300.0 / 1.1)
    assert measures.liftoff.time_s == pytest.approx(trace.liftoff_s, abs=0.002)
    assert measures.forces.grip_gf.shape == measures.forces.time_s.shape


def test_linear_load_with_a_square_root_grip():
    # The case: a linear load, a grip rising as sqrt(t). The old detector's long grip
    # line read the margin 11-99 gf high; truth: the formulas at lift-off.
    load = Profile("linear", 0.45, 0.84, 360.0)
    liftoff_s = load.when(300.0)
    grip = grip_scaled(Profile("power", 0.4, 1.0, 1.0, 0.5), liftoff_s, 300.0 / 1.1 + 40.0)
    result = analyse_log(sample(Trace(load, grip, grip, 300.0), 1000, 2.0, 0.5, seed=11), 300.0, 0.55)
    assert result["liftoff_s"] == pytest.approx(liftoff_s, abs=0.001)
    assert result["sm_gf"] == pytest.approx(40.0, abs=1.0)


def test_a_base_falling_3_percent_short_is_warned_of():
    # The base falls by 97 % of the nominal weight: lifted (within the 10 % tolerance), but said.
    trace = minjerk_trace(291.0, 0.55, 40.0)
    result = analyse_log(sample(trace, 1000, 2.0, 0.5, seed=12), 300.0, 0.55)
    assert (
        result["status"] == "ok"
        and "weight: the base measured 291.0 gf, 3.0% under the nominal 300 gf" in result["warnings"]
    )


def test_a_log_in_single_precision_or_integers_is_analysed_in_double():
    """Another reader may hand over float32 or integer arrays: the analysis converts them once,
    so the result is the float64 analysis of the same values (before, taring in place would
    have kept float32, and an integer log failed). Truth: the same values given as float64."""
    trace = parallel_trace(np.random.default_rng(8), 300.0, 0.55, 60.0)
    log = sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=8)
    for dtype in (np.float32, np.int64):
        arrays = [log.time_s] + [np.round(a).astype(dtype) for a in (log.grip_thumb_gf, log.grip_index_gf, log.base_gf)]
        narrow = TrialLog(log.time_s.astype(np.float32) if dtype == np.float32 else log.time_s, *arrays[1:], 0)
        wide = TrialLog(*(np.asarray(a, dtype=float) for a in (narrow.time_s, *arrays[1:])), 0)
        assert analyse_log(narrow, 300.0, 0.55) == analyse_log(wide, 300.0, 0.55)
