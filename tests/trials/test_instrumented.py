"""Lift-off without a base cell (the object's height, the digits' load reaching the weight) and
the state at lift-off read from the samples up to it, on analytic instrumented lifts
(tests/trials/instrumented.py: Newton's second law on formula loads, never smds)."""

import numpy as np
import pytest

from smds_cli.trials.trial import AnalysisOptions, analyse_log

from .instrumented import Lift, sample_lift
from .shapes import LOAD_KINDS, random_trace

SOURCES = {"position": ("load", "position"), "load": ("load",), "base": ("base",)}
SOURCES["acceleration"] = ("load", "acceleration")


def lifts(seed: int, count: int, **choices):
    """Random analytic lifts at the paper's weights and friction (truth: the trace's lift-off and
    the margin planted in it, Sm = F_n - W / (2 mu) of the mean grip)."""
    rng = np.random.default_rng(seed)
    for k in range(count):
        weight, cof = float(rng.choice([100.0, 300.0, 500.0])), float(rng.choice([0.3, 0.55, 1.0]))
        trace = random_trace(rng, weight, cof, float(rng.uniform(5.0, 40.0)), load=LOAD_KINDS[k % 4], **choices)
        yield trace, weight, cof


# Tolerances: the position's onset fit (a hinge in (t - t0)^3 and ^4) leaves a shape bias of up
# to 0.7 ms on these shapes without noise; the load's crossing follows a smooth rise to W.
NOISELESS = {"position": (1.0e-3, 0.5), "load": (1.0e-4, 0.05), "acceleration": (3.0e-4, 0.1)}


@pytest.mark.parametrize("rate_hz", [500.0, 1000.0, 2000.0])
@pytest.mark.parametrize("source", ["position", "load", "acceleration"])
def test_liftoff_without_a_base_cell_on_noiseless_lifts(source, rate_hz):
    within_s, within_gf = NOISELESS[source]
    for number, (trace, weight, cof) in enumerate(lifts(1, 8)):
        log = sample_lift(Lift(trace), rate_hz, trace.liftoff_s + 0.8, seed=number, channels=SOURCES[source])
        result = analyse_log(log, weight, cof)  # the source: the first the log has
        assert result["status"] == "ok", result["reason"]
        assert result["liftoff_source"] == source
        assert result["liftoff_s"] == pytest.approx(trace.liftoff_s, abs=within_s)
        assert result["sm_gf"] == pytest.approx(trace.extra["margin_gf"], abs=within_gf)
        # F_t at lift-off is W (the load reaches the weight there; read at the position's
        # lift-off, it is off by the load's rate times the timing error, 1 gf at most here).
        assert result["ft_liftoff_gf"] == pytest.approx(
            weight, abs={"position": 1.5, "acceleration": 0.5}.get(source, 0.05)
        )


@pytest.mark.parametrize("source", ["position", "load", "acceleration"])
def test_liftoff_without_a_base_cell_under_noise(source):
    """0.5 gf on every force, 20 um on the height, 0.02 m/s^2 on the acceleration, at 1 kHz:
    the lift-offs within a few ms, the margins' median error under 0.6 gf, and none more than
    4 gf (position) or 1.5 gf (load, acceleration) off: a height leaves its rest level as
    (t - t0)^3, so its onset is known to ms, and a timing error moves the margin by the grip's
    rate less the load's over 2 mu (large where mu is small)."""
    time_errors, margin_errors = [], []
    for number, (trace, weight, cof) in enumerate(lifts(2, 16)):
        log = sample_lift(
            Lift(trace),
            1000.0,
            trace.liftoff_s + 0.8,
            0.5,
            2e-5,
            seed=number,
            acceleration_noise=0.02,
            channels=SOURCES[source],
        )
        result = analyse_log(log, weight, cof)
        assert result["status"] == "ok", result["reason"]
        time_errors.append(abs(result["liftoff_s"] - trace.liftoff_s))
        margin_errors.append(abs(result["sm_gf"] - trace.extra["margin_gf"]))
    assert np.median(time_errors) < 2e-3 and max(time_errors) < 15e-3
    assert np.median(margin_errors) < 0.6 and max(margin_errors) < (4.0 if source == "position" else 1.5)


def test_the_source_may_be_chosen_and_one_the_log_lacks_is_refused():
    trace, weight, cof = next(lifts(3, 1))
    log = sample_lift(Lift(trace), 1000.0, trace.liftoff_s + 0.8, channels=("load", "position", "base"))
    chosen = {source: analyse_log(log, weight, cof, source=source) for source in ("base", "position", "load")}
    for source, result in chosen.items():
        assert result["liftoff_source"] == source
        assert result["liftoff_s"] == pytest.approx(trace.liftoff_s, abs=1e-3)
    bare = sample_lift(Lift(trace), 1000.0, trace.liftoff_s + 0.8, channels=("load",))
    with pytest.raises(Exception, match="the lift-off comes from the position channel, and the log has none"):
        analyse_log(bare, weight, cof, source="position")


AFTER_LIFTOFF = {
    "levels-off-10ms": {"level_off_s": 0.010},
    "levels-off-20ms": {"level_off_s": 0.020},
    "levels-off-30ms": {"level_off_s": 0.030},
    "keeps-rising": {},
    "cell-limit-20ms": "limit",
}


@pytest.mark.parametrize("source", ["base", "position", "load"])
@pytest.mark.parametrize("case", list(AFTER_LIFTOFF))
def test_the_grip_at_liftoff_is_not_moved_by_what_it_does_after(case, source):
    """Item 4: the grip levels off 10-30 ms after lift-off, a cell reaches its limit 20 ms after
    it, or the grip keeps rising; Sm is the state at lift-off (eq. 5), so the margin planted at
    lift-off is found within 0.3 gf without noise and within 1 gf with 0.5 gf of noise in every
    trial (a quadratic centred on the instant read up to 5.5 gf low here)."""
    for noise, within_gf in ((0.0, 0.3), (0.5, 1.0)):
        for number, (trace, weight, cof) in enumerate(lifts(4, 8, grip="linear")):
            options, choices = AnalysisOptions(), AFTER_LIFTOFF[case]
            if choices == "limit":  # the grips' reading 20 ms after lift-off is the cells' limit
                limit = float(max(trace.grip_at(trace.liftoff_s + 0.020)))
                choices, options = {"limit_gf": limit}, AnalysisOptions(limit_gf=limit + 3.0 * noise + 0.5)
            lift = Lift(trace, **choices)
            log = sample_lift(lift, 1000.0, trace.liftoff_s + 0.8, noise, 2e-5 * (noise > 0), seed=number,
                              channels=SOURCES[source])  # fmt: skip
            result = analyse_log(log, weight, cof, options)
            assert result["status"] == "ok", result["reason"]
            assert result["sm_gf"] == pytest.approx(trace.extra["margin_gf"], abs=within_gf), (noise, number)
