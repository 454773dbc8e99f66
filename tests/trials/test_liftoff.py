"""Lift-off detection on analytic traces (tests/trials/shapes.py): every shape family to within a
millisecond, spikes and dropouts ignored, put-downs allowed, refusal where there is none, and the
window of the local fit by its documented error model."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st

from smds_cli.errors import TrialRejected
from smds_cli.trials.crossing import fit_choice, fitter, window_counts
from smds_cli.trials.liftoff import detect_liftoff

from .shapes import LOAD_KINDS, Profile, Trace, random_trace, sample


def fall(rate_hz: float, liftoff_s: float = 1.0037, loading_s: float = 0.5, weight: float = 300.0):
    time_s = np.arange(int(2.0 * rate_hz)) / rate_hz
    load = np.interp(time_s, [liftoff_s - loading_s, liftoff_s], [0.0, weight])
    return time_s, weight - load


@pytest.mark.parametrize("rate_hz", [100, 250, 1000, 2000])
def test_clean_straight_fall_gives_the_liftoff_between_samples(rate_hz):
    # Truth: the ramp reaches the weight at 1.0037 s by construction.
    time_s, base = fall(rate_hz)
    liftoff = detect_liftoff(time_s, base)
    assert liftoff.time_s == pytest.approx(1.0037, abs=1e-6)
    assert liftoff.weight_measured_gf == pytest.approx(300.0)


@pytest.mark.parametrize("rate_hz", [500, 1000, 2000])
@pytest.mark.parametrize("kind", LOAD_KINDS)
def test_every_shape_family_without_noise_within_1_ms(rate_hz, kind):
    """Linear, power laws (exponents 0.5 to 2.5), minimum-jerk and Gaussian-rate loads aimed past
    the weight; truth: the instant the formula's load reaches W (closed form or scipy's brentq)."""
    rng = np.random.default_rng(rate_hz + len(kind))
    for _ in range(6):
        trace = random_trace(rng, 300.0, 0.28, 60.0, load=kind)
        log = sample(trace, rate_hz, trace.liftoff_s + 0.6, phase=rng.uniform())
        assert detect_liftoff(log.time_s, log.base_gf).time_s == pytest.approx(trace.liftoff_s, abs=1e-3)


@pytest.mark.parametrize(("rate_hz", "bound_s"), [(100, 0.006), (1000, 0.003)])
def test_noise_of_a_few_gf_moves_it_by_a_few_ms_at_most(rate_hz, bound_s):
    """3 gf of noise and a 7 gf offset on a straight fall: within 6 ms at 100 Hz, 3 ms at 1 kHz."""
    rng = np.random.default_rng(3)
    time_s, base = fall(rate_hz)
    moved = [abs(detect_liftoff(time_s, base + rng.normal(0, 3.0, base.size) + 7.0).time_s - 1.0037) for _ in range(30)]
    assert max(moved) < bound_s


@pytest.fixture(scope="module")
def loading_trace():
    """A minimum-jerk load (aimed 30 % past 300 gf) and its samples at 1 kHz with 0.5 gf of noise."""
    load = Profile("minjerk", 0.45, 0.8, 390.0)
    grip = Profile("minjerk", 0.42, 0.9, 900.0)
    trace = Trace(load, grip, grip, 300.0)
    return trace, sample(trace, 1000, trace.liftoff_s + 0.6, 0.5, seed=4)


@hypothesis_settings(max_examples=25)
@given(where=st.floats(0.0, 1.0), size=st.sampled_from([-300.0, -150.0, -40.0, 40.0, 250.0]))
def test_a_spike_or_dropout_in_the_loading_phase_moves_it_by_at_most_2_ms(loading_trace, where, size):
    # A one-sample glitch anywhere from the load's onset to lift-off; -300 gf is a dropout to 0.
    trace, log = loading_trace
    clean = detect_liftoff(log.time_s, log.base_gf).time_s
    inside = np.flatnonzero((log.time_s >= trace.load.onset_s) & (log.time_s <= trace.liftoff_s))
    glitched = log.base_gf.copy()
    glitched[inside[int(where * (inside.size - 1))]] += size
    liftoff = detect_liftoff(log.time_s, glitched)
    assert abs(liftoff.time_s - clean) <= 0.002
    assert abs(liftoff.time_s - trace.liftoff_s) <= 0.002


def test_a_dropout_to_zero_just_before_lift_off_moves_it_by_at_most_1_ms(loading_trace):
    # Every sample of the last 30 ms before lift-off in turn read as 0 gf, where a dropout lands
    # inside the local fit's window (the worst place: measured 0.83 ms); truth: the clean log.
    trace, log = loading_trace
    clean = detect_liftoff(log.time_s, log.base_gf).time_s
    moves = []
    for i in np.flatnonzero((log.time_s >= trace.liftoff_s - 0.030) & (log.time_s <= trace.liftoff_s)):
        glitched = log.base_gf.copy()
        glitched[i] = 0.0
        moves.append(abs(detect_liftoff(log.time_s, glitched).time_s - clean))
    assert len(moves) >= 29 and max(moves) <= 0.001


def test_a_put_down_after_the_hold_is_not_an_end_of_log_problem(loading_trace):
    # The object is put back 0.3 s after a 0.2 s hold; the old detector took the end of the log.
    trace, _ = loading_trace
    down = Trace(trace.load, trace.thumb, trace.index, 300.0, putdown_s=trace.liftoff_s + 0.5)
    log = sample(down, 1000, trace.liftoff_s + 1.5, 0.5, seed=5)
    liftoff = detect_liftoff(log.time_s, log.base_gf)
    assert liftoff.time_s == pytest.approx(trace.liftoff_s, abs=0.002)
    assert liftoff.weight_measured_gf == pytest.approx(300.0, abs=0.5)
    assert log.time_s[liftoff.plateau_stop] == pytest.approx(trace.liftoff_s + 0.5, abs=0.05)


def test_quantised_readings_at_100_hz_with_noise_underestimated():
    # Readings written to 0.01 gf with 0.02 gf of noise: a 0.3 s baseline at 100 Hz estimates
    # the noise low, so the in-air band must come from the plateau itself (found on the demo).
    rng = np.random.default_rng(8)
    for _ in range(10):
        trace = random_trace(rng, 700.0, 0.55, 200.0, load="minjerk")
        log = sample(trace, 100, trace.liftoff_s + 0.8, 0.02, seed=int(rng.integers(1000)))
        base = np.round(log.base_gf, 2)
        assert detect_liftoff(log.time_s, base).time_s == pytest.approx(trace.liftoff_s, abs=1e-3)


def test_no_liftoff_and_no_baseline():
    time_s = np.arange(200) / 100
    with pytest.raises(TrialRejected) as rejected:
        detect_liftoff(time_s, np.full(200, 300.0))
    assert rejected.value.status == "no_liftoff" and "never falls to an in-air level" in rejected.value.reason
    with pytest.raises(TrialRejected) as rejected:
        detect_liftoff(time_s[:30], np.full(30, 300.0))
    assert rejected.value.status == "no_baseline"
    # A base that keeps falling to the end of the log never holds an in-air level.
    with pytest.raises(TrialRejected) as rejected:
        detect_liftoff(time_s, np.where(time_s < 0.5, 300.0, 300.0 - 200.0 * (time_s - 0.5)))
    assert rejected.value.status == "no_liftoff"


def test_window_counts_are_the_exact_floors_of_the_log_spaced_lengths():
    # Truth: floor(6 (L / 6)^(k / 15)) in integers: the largest m with m^15 <= 6^(15 - k) L^k.
    for longest in (6, 7, 48, 162, 192, 384, 500, 750, 1296, 3072, 20000):
        exact = set()
        for k in range(16):
            target, m = 6 ** (15 - k) * longest**k, int(6 * (longest / 6) ** (k / 15))
            while m**15 > target:
                m -= 1
            while (m + 1) ** 15 <= target:
                m += 1
            exact.add(m)
        assert window_counts(longest).tolist() == sorted(exact)


def documented_choice(time_s, base, stop, noise):
    """The window and degree by the error model of liftoff's docstring, written out plainly: a
    quartic over the last 0.5 s (numpy's lstsq) estimates d2-d4, each kept as far as it exceeds
    2 standard errors, doubled; a degree-k fit through n samples spanning h = n dt errs by
    (k + 1)^2 sigma^2 / n plus its shape error squared (line |d2| h^2/12 + |d3| h^3/20 +
    |d4| h^4/60, quadratic |d3| h^3/120 + |d4| h^4/210, cubic |d4| h^4/1680); the lowest degree
    within a factor 2 of the least wins, at its best of the candidate windows."""
    start = int(np.searchsorted(time_s, time_s[stop - 1] - 0.5))
    x = time_s[start:stop] - time_s[stop - 1]
    design = np.vander(x, 5, increasing=True)
    coefficients = np.linalg.lstsq(design, base[start:stop], rcond=None)[0]
    variances = np.diag(np.linalg.inv(design.T @ design))
    factorials = np.array([2.0, 6.0, 24.0])
    d = [
        2.0 * factorials[k] * np.sqrt(max(coefficients[k + 2] ** 2 - (2.0 * noise) ** 2 * variances[k + 2], 0.0))
        for k in range(3)
    ]
    counts = window_counts(stop - start)
    dt = (time_s[stop - 1] - time_s[start]) / (stop - 1 - start)
    predicted = []
    for degree, shape in (
        (1, lambda h: d[0] * h**2 / 12 + d[1] * h**3 / 20 + d[2] * h**4 / 60),
        (2, lambda h: d[1] * h**3 / 120 + d[2] * h**4 / 210),
        (3, lambda h: d[2] * h**4 / 1680),
    ):
        predicted.append([(degree + 1) ** 2 * noise**2 / n + shape(n * dt) ** 2 for n in counts])
    least = [min(row) for row in predicted]
    degree = next(k for k in range(3) if least[k] <= 2.0 * min(least))
    return degree + 1, int(counts[int(np.argmin(predicted[degree]))])


@pytest.mark.parametrize(("noise", "curvature"), [(1.0, 100.0), (2.0, 200.0), (0.5, 20.0), (1.0, 2000.0)])
def test_the_window_follows_the_documented_error_model(noise, curvature):
    """A fall s u + a u^2 (u the time to the crossing, 600 gf/s, exact samples at 1 kHz) under a
    stated noise: the window and degree are those of the docstring's error model (written out
    independently above). The first two are cases where the noise term decides: with k sigma /
    sqrt(n) unsquared, or sigma unsquared, a quadratic over 0.5 s or a shorter line would win (the
    README's precision table moved from 3.9 to 10 ms with such a mutant and no test noticed)."""
    time_s = np.arange(1200) / 1000.0
    u = np.maximum(time_s[1000] - time_s, 0.0)
    base = 600.0 * u + curvature * u**2
    chosen = fit_choice(
        fitter(time_s, base), time_s, base, 1001, int(np.searchsorted(time_s, time_s[1000] - 0.5)), noise
    )
    assert chosen == documented_choice(time_s, base, 1001, noise)
    if curvature / noise == 100.0:
        assert chosen[0] == 1 and chosen[1] < 500  # a line over part of the window: the noise term decided
