"""Analytic traces of an instrumented object (per-digit normal and tangential force sensors, a
height sensor, an accelerometer), written from formulas and Newton's second law, never with smds.

The digits' load L(t) rises as a :class:`~tests.trials.shapes.Profile`; the object leaves the
table when L reaches its weight W (at t0, the truth). After t0 the load comes back to W over a
transient (the person stops the lift and holds the object still): L = W + (P - W) (1 - u)^3,
u = (t - t0) / T for u in [0, 1], W after. The object then accelerates by a = g (L - W) / W
(its mass is W / g), and its height is z(t) = (g / W) * integral from t0 to t of (t - s) (L(s) - W)
ds, computed here by Gauss-Legendre quadrature on the smooth pieces (exact to rounding for
these functions). A base cell under the object would read W - min(L, W).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from smds_cli.trials.logs import TrialLog
from tests.trials.shapes import Profile, Trace

G = 9.80665
GAUSS_NODES, GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(40)


@dataclass(frozen=True)
class Lift:
    """An instrumented lift: ``trace`` (load profile, grips, weight), the transient back to W
    after lift-off (``transient_s``), the thumb's share of the load, and what the grips do
    after lift-off: ``level_off_s`` (flat from that long after lift-off) or ``limit_gf`` (a cell
    clipped at that reading)."""

    trace: Trace
    transient_s: float = 0.3
    thumb_share: float = 0.5
    level_off_s: float | None = None
    limit_gf: float | None = None
    extra: dict = field(default_factory=dict)

    @property
    def weight_gf(self) -> float:
        return self.trace.weight_gf

    @property
    def liftoff_s(self) -> float:
        return self.trace.liftoff_s

    def load(self, time_s: np.ndarray) -> np.ndarray:
        """L(t): the profile up to lift-off, then back to W over the transient."""
        time_s = np.asarray(time_s, dtype=float)
        raw = self.trace.load.force(time_s)
        u = np.clip((time_s - self.liftoff_s) / self.transient_s, 0.0, 1.0)
        after = self.weight_gf + (raw - self.weight_gf) * (1.0 - u) ** 3
        return np.where(time_s <= self.liftoff_s, raw, after)

    def acceleration(self, time_s: np.ndarray) -> np.ndarray:
        """a = g (L - W) / W in the air, 0 on the table (m/s^2)."""
        time_s = np.asarray(time_s, dtype=float)
        return np.where(time_s > self.liftoff_s, G * (self.load(time_s) - self.weight_gf) / self.weight_gf, 0.0)

    def _pieces(self) -> list[float]:
        """Where the excess load's formula changes (its integrand is smooth in between)."""
        load = self.trace.load
        ends = [self.liftoff_s, self.liftoff_s + self.transient_s]
        if load.kind == "minjerk":
            ends.append(load.onset_s + load.duration_s)
        return sorted(e for e in ends if e >= self.liftoff_s)

    def position(self, time_s: np.ndarray) -> np.ndarray:
        """z(t) (m above rest) by Gauss-Legendre on each smooth piece of [t0, t]."""
        time_s = np.asarray(time_s, dtype=float)
        pieces = self._pieces() + [np.inf]
        total = np.zeros_like(time_s)
        for a, b in zip(pieces[:-1], pieces[1:]):
            inside = time_s > a
            t = time_s[inside]
            upper = np.minimum(t, b)
            s = 0.5 * (upper - a)[:, None] * GAUSS_NODES + 0.5 * (upper + a)[:, None]
            excess = self.load(s) - self.weight_gf
            total[inside] += 0.5 * (upper - a) * (((t[:, None] - s) * excess) @ GAUSS_WEIGHTS)
        return G / self.weight_gf * total

    def grips(self, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each digit's grip: its profile, flat from ``level_off_s`` after lift-off, clipped at
        ``limit_gf``."""
        time_s = np.asarray(time_s, dtype=float)
        read = time_s if self.level_off_s is None else np.minimum(time_s, self.liftoff_s + self.level_off_s)
        thumb, index = self.trace.thumb.force(read), self.trace.index.force(read)
        if self.limit_gf is not None:
            thumb, index = np.minimum(thumb, self.limit_gf), np.minimum(index, self.limit_gf)
        return thumb, index


def sample_lift(
    lift: Lift,
    rate_hz: float,
    duration_s: float,
    noise_gf: float = 0.0,
    position_noise_m: float = 0.0,
    acceleration_noise: float = 0.0,
    seed: int = 0,
    phase: float = 0.37,
    channels: tuple[str, ...] = ("load", "position"),
) -> TrialLog:
    """The lift sampled at ``rate_hz`` with Gaussian noise per channel; ``channels`` chooses what
    the rig has beside the grips: load (the digits' total), position, acceleration, base."""
    time_s = (np.arange(int(duration_s * rate_hz)) + phase) / rate_hz
    rng = np.random.default_rng(seed)
    thumb, index = lift.grips(time_s)
    load = lift.load(time_s)

    def noisy(values, sd):
        return values + rng.normal(0.0, sd, values.size)

    extra = {}
    if "load" in channels:
        extra["load_gf"] = noisy(lift.thumb_share * load, noise_gf) + noisy((1 - lift.thumb_share) * load, noise_gf)
    if "position" in channels:
        extra["position_m"] = noisy(lift.position(time_s) + 0.05, position_noise_m)
    if "acceleration" in channels:
        extra["acceleration_ms2"] = noisy(lift.acceleration(time_s), acceleration_noise)
    base = noisy(lift.weight_gf - np.minimum(load, lift.weight_gf), noise_gf) if "base" in channels else None
    return TrialLog(time_s, noisy(thumb, noise_gf), noisy(index, noise_gf), base, 0, **extra)


def lift_from(trace: Trace, **choices) -> Lift:
    """A :class:`Lift` of a shapes.py trace (the load's profile, the grips, the weight)."""
    return Lift(trace, **choices)


def profile_at(kind: str, onset_s: float, duration_s: float, amplitude_gf: float) -> Profile:
    return Profile(kind, onset_s, duration_s, amplitude_gf)


CALIBRATION_CHANNELS = {"base": None, "load": ("load",), "position": ("load", "position")}


def calibration_trace(rng: np.random.Generator) -> tuple[float, float, float, Trace]:
    """One calibration trial's (weight_gf, cof, planted margin, trace): a random shape family
    (tests/trials/shapes.py) at 100-500 gf, CoF 0.28-1, 5-40 gf of margin."""
    from tests.trials.shapes import random_trace

    weight, cof = float(rng.choice([100.0, 300.0, 500.0])), float(rng.choice([0.28, 0.55, 1.0]))
    margin = float(rng.uniform(5.0, 40.0))
    return weight, cof, margin, random_trace(rng, weight, cof, margin)


def calibration_log(trace: Trace, source: str, rate_hz: float, noise_gf: float, seed: int) -> TrialLog:
    """The trace as ``source``'s rig records it (a base cell, or load sensors and a height sensor),
    0.8 s past lift-off, the height's noise 2e-5 m per gf of force noise."""
    from tests.trials.shapes import sample

    end_s = trace.liftoff_s + 0.8
    if CALIBRATION_CHANNELS[source] is None:
        return sample(trace, rate_hz, end_s, noise_gf, seed=seed)
    return sample_lift(Lift(trace), rate_hz, end_s, noise_gf, noise_gf * 2e-5, seed=seed,
                       channels=CALIBRATION_CHANNELS[source])  # fmt: skip
