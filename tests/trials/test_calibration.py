"""The stated standard errors mean what they say: over analytic traces with known truth (every
shape family of tests/trials/shapes.py, noise 0-2 gf, 200 Hz-2 kHz, CoF 0.28-1), the actual
lift-off and margin errors are within 2 stated errors in 93-97 % of trials (a normal error is
within 2 SD in 95.4 % of draws)."""

import numpy as np
import pytest

from smds_cli.trials.trial import analyse_log

from .instrumented import calibration_log, calibration_trace

TRACES = 400


def coverage(source: str, seed: int, count: int) -> tuple[float, float]:
    """The share of trials whose lift-off and margin errors are within 2 stated errors. Truth:
    the lift-off and margin planted in each formula trace."""
    rng = np.random.default_rng(seed)
    within = []
    for k in range(count):
        weight, cof, margin, trace = calibration_trace(rng)
        noise, rate = float(rng.choice([0.0, 0.5, 1.0, 2.0])), float(rng.choice([200.0, 500.0, 1000.0, 2000.0]))
        result = analyse_log(calibration_log(trace, source, rate, noise, k), weight, cof)
        assert result["status"] == "ok", result["reason"]
        within.append(
            (
                abs(result["liftoff_s"] - trace.liftoff_s) <= 2.0 * result["liftoff_error_s"],
                abs(result["sm_gf"] - margin) <= 2.0 * result["sm_error_gf"],
            )
        )
    return tuple(np.mean(within, axis=0))


@pytest.mark.parametrize("source", ["base", "load"])
def test_two_standard_errors_cover_93_to_97_percent(source):
    time_share, margin_share = coverage(source, 7, TRACES)
    assert 0.93 <= time_share <= 0.97, time_share
    assert 0.93 <= margin_share <= 0.97, margin_share


def test_the_positions_errors_are_conservative():
    """The height's onset (a hinge in (t - t0)^3) states more than it errs: 97-99 % within 2
    stated errors (docs/trials.md); never fewer than 93 %."""
    time_share, margin_share = coverage("position", 7, 150)
    assert time_share >= 0.93 and margin_share >= 0.93
