"""Lift-off detection: the instant the object leaves the base cell, to better than one sample.

While the fingers take up the load the base cell's reading falls from the object's weight (at
rest) to its in-air level, where it stays while the object is held up; lift-off is the instant it
gets there. The detector assumes nothing about how the load rises (ramps, power laws, bell-shaped
rates all pass), only that the fall is smooth over the last stretch before lift-off:

1. Rest level: median of the base over the baseline (the first ``baseline_s``); noise sigma:
   the baseline's :func:`~smds_cli.trials.baseline.noise_sd_gf`.
2. Spikes: a sample more than ``SPIKE_SD`` sigma (at least ``SPIKE_MIN_GF``) from the median of
   its five neighbours is replaced by that median and counted (:mod:`smds_cli.trials.despiking`).
3. A first in-air level: a low quantile of the base, half the samples the sparsest ``hold_s``
   stretch holds, so that it lies inside any plateau that long, wherever it is.
4. Lift-off sample: the first sample after the baseline at or below in-air + ``BAND_SD`` sigma
   (the band) that stays there for a dwell of ``DWELL_S`` (at least ``MIN_DWELL_SAMPLES``), so a
   glitch into the band cannot trigger it.
5. The in-air level: median of the base over the ``hold_s`` plateau after that sample (not the
   end of the log: the object may be put down again). The band becomes ``BAND_SD`` times the
   larger of the baseline's and the plateau's noise, and at least ``BAND_SPREAD`` times the
   deviation ``PLATEAU_SHARE`` of the plateau stays within; less of the plateau in the band than
   that is no hold (``no_liftoff``), and so is a fall with fewer than ``MIN_FALL_SAMPLES``
   samples between the rest and in-air bands (the base jumped into the air between samples).
   Step 4 is repeated with this level and band.

Every stretch of time (the baseline, the dwell, the hold, the fit's windows) is counted in
seconds on the time column (:mod:`smds_cli.trials.sampling`), never in samples at a mean rate,
so a log may change rate; gaps in it are judged by the trial (:mod:`smds_cli.trials.trial`).
6. Local fit: a polynomial (degree 1 to 3) in time through the samples just before the crossing;
   lift-off is where it meets the in-air level. Window and degree (:func:`_fit_choice`): a
   quartic over the fall's last part (below ``PILOT_SHARE`` of the drop, at most ``MAX_FIT_S``)
   estimates its derivatives d2-d4 (the part beyond ``SIGNIFICANT_SD`` of their noise, times
   ``BIAS_SAFETY``); a fit of degree k through n samples spanning h errs at its end by
   (k + 1) sigma / sqrt(n) from the noise plus what it cannot follow of the shape (for a line
   |d2| h^2 / 12 + |d3| h^3 / 20 + |d4| h^4 / 60, a quadratic |d3| h^3 / 120 + |d4| h^4 / 210,
   a cubic |d4| h^4 / 1680); the least predicted error wins, the lowest degree within
   ``PARSIMONY`` of it. Then a fit ``CHECK_DEGREES`` higher through the same samples must agree
   within ``CHECK_SD`` of their difference's noise, or the window shrinks (:func:`_checked_count`).
   The window ends at the crossing, so the fit is repeated from each new crossing until it
   settles (at most ``FIT_ROUNDS``).

Why the window follows the noise: a quiet base needs only a few samples (so the shape of the
load matters little); a noisy one averages over many, as far as the fall's shape allows. The
error in time is the fit's error in gf over the fall rate at lift-off; ``Liftoff.time_error_s``
is that estimate from the fit's own covariance.

Error budget (measured on analytic traces, README "The lift-off detector and its precision"):
without noise, lift-off within 0.02 ms at 500 Hz to 2 kHz for every shape family; with 0.5 gf of
noise at 1 kHz, a median error of 0.12-0.18 ms and at most 1-3.6 ms. A channel read at lift-off
(:func:`~smds_cli.trials.local_fit.value_at`) comes from a quadratic centred on the instant, so
the grip force's error is its own fit's plus the timing error times its rate; as the grip rises
1 / (2 mu) times faster than the load (eq. 3), slippery surfaces cost precision.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from smds_cli.errors import TrialRejected
from smds_cli.trials.baseline import MIN_BASELINE_SAMPLES, baseline_samples, median, noise_sd_gf
from smds_cli.trials.despiking import despiked
from smds_cli.trials.local_fit import polynomial_fit
from smds_cli.trials.sampling import (
    TimeBase,
    covers,
    dwell_stops,
    first_run,
    looks_like_milliseconds,
    median_period_s,
    time_base,
    window_end,
    window_ends,
)

BAND_SD = 5.0
BAND_SPREAD = 2.0
DWELL_S = 0.01
MIN_DWELL_SAMPLES = 3
PLATEAU_SHARE = 0.9
MIN_FIT_SAMPLES = 6
MAX_FIT_S = 0.5
PARSIMONY = 2.0
SIGNIFICANT_SD = 2.0
BIAS_SAFETY = 2.0
CHECK_SD = 2.0
CHECK_DEGREES = 2
NEWTON_STEPS = 30
PILOT_SHARE = 0.8
FIT_ROUNDS = 4
MIN_DROP_SD = 10.0
MIN_DROP_GF = 5.0
MIN_FALL_SAMPLES = 3


@dataclass(frozen=True)
class Liftoff:
    """Where the object left the base: the time (and its estimated error), the samples of the
    local fit, where the in-air plateau ends, the levels and the base's noise."""

    time_s: float
    time_error_s: float
    fit_start: int
    fit_stop: int
    plateau_stop: int
    rest_level_gf: float
    air_level_gf: float
    noise_gf: float
    spikes: int
    fit_duration_s: float
    hold_start: int = 0  # the in-air hold the level is the median of: samples [hold_start, hold_stop)
    hold_stop: int = 0

    @property
    def weight_measured_gf(self) -> float:
        """The object's weight as the base cell saw it: rest level minus in-air level."""
        return self.rest_level_gf - self.air_level_gf


def _fitter(time_s: np.ndarray, base: np.ndarray):
    """fit(start, stop, degree): :func:`polynomial_fit` through the samples [start, stop)
    centred on the last, each fit made once (step 6 asks for some twice)."""
    done: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]] = {}

    def fit(start: int, stop: int, degree: int) -> tuple[np.ndarray, np.ndarray]:
        key = (start, stop, degree)
        if key not in done:
            done[key] = polynomial_fit(time_s[start:stop], base[start:stop], float(time_s[stop - 1]), degree)
        return done[key]

    return fit


def _crossing(coefficients: np.ndarray, level: float, near: float) -> tuple[float, float]:
    """Where the fitted polynomial (in x, lowest coefficient first) meets ``level``: the root
    Newton's method finds from ``near``, and the slope there (NaN, NaN if it does not converge)."""
    c = [float(v) for v in coefficients]
    c[0] -= level
    root = near
    for _ in range(NEWTON_STEPS):
        value = slope = 0.0
        for k in range(len(c) - 1, -1, -1):
            slope = slope * root + value
            value = value * root + c[k]
        if slope == 0.0:
            break
        step = value / slope
        root -= step
        if abs(step) <= 1e-12 * (1.0 + abs(root)):
            slope = sum(k * c[k] * root ** (k - 1) for k in range(1, len(c)))
            return root, slope
    return float("nan"), float("nan")


_WINDOW_STEPS = np.linspace(0.0, 1.0, 16)


@functools.lru_cache(maxsize=4096)
def _window_counts(longest: int) -> np.ndarray:
    """Up to 16 window lengths from MIN_FIT_SAMPLES to ``longest``, evenly spaced in log (as
    numpy.geomspace, which costs twice as much, except that an exact power such as 24 of
    6 * 64^(1/3) is kept, not truncated to 23)."""
    counts = (MIN_FIT_SAMPLES * (longest / MIN_FIT_SAMPLES) ** _WINDOW_STEPS + 1e-9).astype(int)
    return counts[np.flatnonzero(np.diff(counts, prepend=-1))]  # counts never fall: drop repeats


_DERIVATIVE_SCALE = np.array([2.0, 6.0, 24.0]) * BIAS_SAFETY  # coefficients to |d2|, |d3|, |d4|
_H_POWERS = np.array([[2.0], [3.0], [4.0]])
# End-point errors per unit derivative (columns d2, d3, d4) of a line, a quadratic and a cubic,
# and each fit's noise factor squared (k sigma / sqrt(n)): see _fit_choice.
_SHAPE_ERROR = np.array([[1 / 12, 1 / 20, 1 / 60], [0.0, 1 / 120, 1 / 210], [0.0, 0.0, 1 / 1680]])
_NOISE_ERROR = np.array([[4.0], [9.0], [16.0]])


def _fit_choice(fit, time_s, base, stop, air, drop, noise) -> tuple[int, int]:
    """Step 6's window: the degree (1 to 3) and sample count whose predicted error is least.

    A quartic over up to ``MAX_FIT_S`` before the crossing (below ``PILOT_SHARE`` of the drop)
    estimates the fall's derivatives d2, d3, d4 there, each counted only as far as its square
    exceeds ``SIGNIFICANT_SD`` squared times its variance (noise alone must not shorten a straight
    fall's window), times ``BIAS_SAFETY``. A least-squares polynomial through n samples spanning
    h = n dt (dt the mean step over that stretch) errs at its end by the noise, k sigma / sqrt(n)
    (k = 2, 3, 4 for degrees 1, 2, 3), plus the shape it cannot follow: |d2| h^2 / 12 + |d3| h^3 / 20
    + |d4| h^4 / 60 for a line, |d3| h^3 / 120 + |d4| h^4 / 210 for a quadratic, |d4| h^4 / 1680
    for a cubic (the end-point errors of such fits to h^k, times k!). The lowest degree within
    ``PARSIMONY`` of the least predicted error wins, at its best window.
    """
    start = int(np.searchsorted(time_s, time_s[stop - 1] - MAX_FIT_S, side="left"))
    start += int(np.argmax(base[start:stop] <= air + PILOT_SHARE * drop))
    counts = _window_counts(max(MIN_FIT_SAMPLES, stop - start))
    if stop - start < 12:  # too few samples to estimate the shape: the shortest line
        return 1, int(counts[0])
    coefficients, covariance = fit(start, stop, 4)
    squared = coefficients[2:5] ** 2 - (SIGNIFICANT_SD * noise) ** 2 * covariance.diagonal()[2:5]
    derivatives = np.sqrt(np.maximum(squared, 0.0)) * _DERIVATIVE_SCALE  # |d2|, |d3|, |d4|
    h = counts * (float(time_s[stop - 1] - time_s[start]) / (stop - 1 - start))
    shape_error = _SHAPE_ERROR @ (derivatives[:, None] * h**_H_POWERS)
    predicted = _NOISE_ERROR * (noise**2 / counts) + shape_error**2  # rows: degrees 1, 2, 3
    least = predicted.min(axis=1)
    degree = int(np.argmax(least <= PARSIMONY * least.min()))
    return degree + 1, int(counts[np.argmin(predicted[degree])])


def _crossing_fit(fit, time_s, stop, count, degree, air, guess):
    """A fit through the ``count`` samples before ``stop`` and its crossing of the in-air level:
    a lower degree, then a longer window, if this one never crosses it falling nearby (noise)."""
    centre = float(time_s[stop - 1])
    for longer in (count, 2 * count, 4 * count):
        start = max(0, stop - longer)
        reach = 2.0 * (centre - time_s[start]) + 1e-9
        for order in range(degree, 0, -1):
            coefficients, covariance = fit(start, stop, order)
            root, slope = _crossing(coefficients, air, guess - centre)
            if np.isfinite(root) and slope < 0 and abs(root) < reach:
                return centre + root, start, covariance, slope
    raise TrialRejected("no_liftoff", "the base does not fall steadily into its in-air level")


def _checked_count(fit, stop, count, degree, noise) -> int:
    """Shorten the window while a fit ``CHECK_DEGREES`` degrees higher (at most 5) through the
    same samples ends more than ``CHECK_SD`` times their difference's noise away from it: the
    chosen fit does not follow the fall's shape over so long a window."""
    while count > MIN_FIT_SAMPLES:
        ends = []
        for order in (degree, min(degree + CHECK_DEGREES, 5)):
            coefficients, covariance = fit(max(0, stop - count), stop, order)
            ends.append((coefficients[0], covariance[0, 0]))
        spread = noise * np.sqrt(max(ends[1][1] - ends[0][1], 0.0))
        if abs(ends[1][0] - ends[0][0]) <= CHECK_SD * spread + 1e-12:
            break
        count = max(MIN_FIT_SAMPLES, int(count * 0.7))
    return count


def _local_fit(time_s, base, entry, air, drop, noise) -> tuple[float, float, int, int]:
    """Step 6: the crossing time, its error, and the fit's samples [start, stop)."""
    guess, fit = float(time_s[entry]), _fitter(time_s, base)
    degree, count = _fit_choice(fit, time_s, base, max(entry, MIN_FIT_SAMPLES), air, drop, noise)
    count = _checked_count(fit, max(entry, MIN_FIT_SAMPLES), count, degree, noise)
    for _ in range(FIT_ROUNDS):
        stop = max(int(np.searchsorted(time_s, guess, side="left")), count)
        guess, start, covariance, slope = _crossing_fit(fit, time_s, stop, count, degree, air, guess)
        if int(np.searchsorted(time_s, guess, side="left")) == stop:
            break
    basis = (guess - float(time_s[stop - 1])) ** np.arange(covariance.shape[0])
    error_gf = noise * float(np.sqrt(max(basis @ covariance @ basis, 0.0)))
    return guess, error_gf / abs(slope), start, stop


def _first_air_level(time_s: np.ndarray, base: np.ndarray, after: int, hold_s: float, timing: TimeBase) -> float:
    """Step 3: a low quantile of the base after the baseline, inside any stretch of ``hold_s``
    (half the samples the sparsest such stretch holds, counted on the time column)."""
    rest = base[after:]
    if timing.steady:
        fewest = window_end(time_s, after, hold_s, timing.period_s) - after
    else:
        ends = window_ends(time_s, hold_s, timing.period_s, after)
        inside = ends < time_s.size
        fewest = int(np.min(ends[inside] - np.arange(after, time_s.size)[inside])) if inside.any() else rest.size
    rank = min(rest.size - 1, int(0.5 * fewest))
    return float(np.partition(rest, rank)[rank])


def _held_samples(time_s, entry: int, hold_s: float, period_s: float, stops) -> int:
    """The end (exclusive) of the in-air hold from ``entry``: ``hold_s`` on the time column (and
    at least a dwell, ``stops`` as :func:`~smds_cli.trials.sampling.dwell_stops`); ``no_liftoff``
    if the log ends before it."""
    dwell_stop = entry + stops if np.ndim(stops) == 0 else int(stops[max(entry, 0)])
    if entry < 0 or not covers(time_s, entry, hold_s, period_s) or dwell_stop > time_s.size:
        raise TrialRejected("no_liftoff", f"the base does not stay at its lowest level for {hold_s:g} s")
    return max(window_end(time_s, entry, hold_s, period_s), dwell_stop)


def _plateau(time_s, base, first_air, noise, stops, after, hold_s, period_s) -> tuple[int, float, float, slice]:
    """Steps 4-5: the lift-off sample, the in-air level, the band (``BAND_SD`` times the larger of
    the baseline's and the plateau's noise, and at least ``BAND_SPREAD`` times the deviation from
    the level that ``PLATEAU_SHARE`` of the plateau stays within: noise estimates from a few
    samples, or quantised readings, can fall short of what the plateau does) and the hold's samples."""
    entry = first_run(base <= first_air + BAND_SD * noise, stops, after)
    hold = slice(entry, _held_samples(time_s, entry, hold_s, period_s, stops))
    held = base[hold]
    air = median(held)
    spread = np.abs(held - air)
    rank = min(spread.size - 1, int(PLATEAU_SHARE * spread.size))
    band = max(BAND_SD * max(noise, noise_sd_gf(held)), BAND_SPREAD * float(np.partition(spread, rank)[rank]))
    share = np.count_nonzero(spread <= band) / spread.size
    if share < PLATEAU_SHARE:
        raise TrialRejected(
            "no_liftoff",
            f"the base does not settle after {time_s[entry]:.3f} s: only {share:.0%} of the next "
            f"{hold_s:g} s lie within {band:.2g} gf of its level {air:.1f} gf (no hold)",
        )
    return max(first_run(base <= air + band, stops, after), 1), air, band, hold


def _check_fall_sampled(time_s, base, entry: int, rest: float, air: float, band: float) -> None:
    """A lift-off needs the fall itself: at least ``MIN_FALL_SAMPLES`` samples between the rest
    and in-air bands after the base last read its rest level, or it jumped into the air between
    samples and the lift-off cannot be timed."""
    at_rest = base[:entry][::-1] >= rest - band  # backwards: argmax finds the last sample at rest
    last_rest = entry - 1 - int(np.argmax(at_rest)) if at_rest.size and at_rest.any() else 0
    between = base[last_rest + 1 : entry]
    falling = np.count_nonzero((between > air + band) & (between < rest - band))
    if falling < MIN_FALL_SAMPLES:
        raise TrialRejected(
            "no_liftoff",
            f"the base falls from rest ({rest:.1f} gf) to its in-air level ({air:.1f} gf) with only {falling} "
            f"sample(s) between, after {time_s[last_rest]:.4g} s: the loading phase is not sampled, so the "
            "lift-off cannot be timed (a rate too low for the load's rise, or a gap)",
        )


def _baseline_problem(time_s: np.ndarray, after: int, baseline_s: float, hold_s: float) -> str:
    """Why the log cannot hold a baseline and a hold, or ''; a time column in milliseconds is named."""
    duration = float(time_s[-1] - time_s[0])
    if after >= MIN_BASELINE_SAMPLES and duration >= baseline_s + hold_s:
        return ""
    period = median_period_s(time_s)
    if after < MIN_BASELINE_SAMPLES and np.isfinite(period) and period > baseline_s / MIN_BASELINE_SAMPLES:
        problem = (
            f"the first {baseline_s:g} s hold {after} sample(s), fewer than the {MIN_BASELINE_SAMPLES} a "
            f"baseline needs: time_s steps by {period:.4g} s ({1.0 / period:.3g} Hz)"
        )
        if looks_like_milliseconds(period):
            problem += (
                f"; it looks like milliseconds (steps of {period:.4g} ms would be {1000.0 / period:.4g} Hz, "
                f"the log {duration / 1000.0:.3g} s long): give time_s in seconds"
            )
        return problem
    return f"the log lasts {duration:.3g} s: too short for a {baseline_s:g} s baseline and a {hold_s:g} s hold"


def detect_liftoff(
    time_s: np.ndarray,
    base_gf: np.ndarray,
    baseline_s: float = 0.2,
    hold_s: float = 0.2,
    despiked_already: bool = False,
    noise_gf: float | None = None,
    timing: TimeBase | None = None,
) -> Liftoff:
    """Find the lift-off (steps 1-6 of the module's docstring); raises TrialRejected if none.
    ``despiked_already``: step 2 was done by the caller (who then counts the spikes);
    ``noise_gf``, ``timing``: the baseline's noise and the time column's :class:`TimeBase`, if
    the caller has them already. Times must increase."""
    after = baseline_samples(time_s, baseline_s)  # the baseline: the first samples
    problem = _baseline_problem(time_s, after, baseline_s, hold_s)
    if problem:
        raise TrialRejected("no_baseline", problem)
    rest = median(base_gf[:after])
    noise = noise_sd_gf(base_gf[:after]) if noise_gf is None else noise_gf
    base, spikes = (base_gf, 0) if despiked_already else despiked(base_gf, noise)
    timing = time_base(time_s) if timing is None else timing
    period = timing.period_s
    stops = dwell_stops(time_s, timing, DWELL_S, MIN_DWELL_SAMPLES)
    first_air = _first_air_level(time_s, base, after, hold_s, timing)
    if rest - first_air <= max(MIN_DROP_SD * noise, MIN_DROP_GF):
        raise TrialRejected(
            "no_liftoff",
            f"the base never falls to an in-air level: it reads {rest:.1f} gf at rest and never "
            f"below {first_air:.1f} gf for {hold_s:g} s",
        )
    entry, air, band, hold = _plateau(time_s, base, first_air, noise, stops, after, hold_s, period)
    _check_fall_sampled(time_s, base, entry, rest, air, band)
    left = first_run(base > air + band, stops, entry)
    plateau_stop = left if left > 0 else base.size
    noise = band / BAND_SD
    time, error, start, stop = _local_fit(time_s, base, entry, air, rest - air, noise)
    span_s = float(time_s[stop - 1] - time_s[start])
    return Liftoff(time, error, start, stop, plateau_stop, rest, air, noise, spikes, span_s, hold.start, hold.stop)
