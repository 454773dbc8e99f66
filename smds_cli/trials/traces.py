"""Grip-lift traces for ``smds synth``: how people's grip and load forces rise, as the grip-lift
literature describes them (Johansson & Westling 1984, the paper's ref. 19; Forssberg et al. 1991).

A ``bell`` trace: the object rests on the base; a digit touches (the index up to 15 ms after the
thumb) and the grip rises to a small preload; the load phase then starts, grip and load rising
together with bell-shaped rates (a beta-shaped rate, u^a (1 - u)^b with a and b drawn per trial,
so duration, skew and peak differ from trial to trial; the minimum-jerk profile is a = b = 2).
The grip's rise starts up to 40 ms before or after the load's. The load is aimed past the weight,
so lift-off comes while it still rises; the grip levels off after lift-off to its static hold;
optionally the object is then put down. A ``ramp`` trace rises in straight lines instead.

Every trace is built so that the grip at lift-off is exactly the planted F_nm = W / (2 mu) + Sm
(eq. 5) on both digits; slippery surfaces are loaded more slowly, as people do (ref. 19).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import betainc, betaincinv

from smds_cli.trials.defaults import TraceShape
from smds_cli.trials.margins import slip_grip_force_gf

PUTDOWN_S = 0.3  # the object goes back onto the base over this long


@dataclass(frozen=True)
class TraceTimes:
    """When things happen in one trace (s from the log's start)."""

    contact_s: float
    load_start_s: float
    liftoff_s: float
    end_s: float


def _bell(time_s: np.ndarray, start_s: float, duration_s: float, a: float, b: float) -> np.ndarray:
    """0 to 1 with a beta-shaped rate u^a (1 - u)^b over [start, start + duration]."""
    u = np.clip((time_s - start_s) / duration_s, 0.0, 1.0)
    return betainc(a + 1.0, b + 1.0, u)


def _smooth_step(time_s: np.ndarray, start_s: float, duration_s: float) -> np.ndarray:
    u = np.clip((time_s - start_s) / duration_s, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * u)


def _contact(time_s: np.ndarray, contact_s: float, rise_s: float) -> np.ndarray:
    """A digit's contact: from 0 with a finite rate (the touch) to 1, levelling off smoothly."""
    u = np.clip((time_s - contact_s) / rise_s, 0.0, 1.0)
    return np.sin(0.5 * np.pi * u)


def _times(rng: np.random.Generator, baseline_s: float, hold_s: float, cof: float, putdown: bool) -> TraceTimes:
    contact_s = baseline_s + rng.uniform(0.0, 0.1)
    load_start_s = contact_s + rng.uniform(0.06, 0.15)
    # People load more slowly on slippery surfaces (Johansson & Westling 1984, the paper's ref. 19).
    liftoff_s = load_start_s + rng.uniform(0.4, 0.8) * float(np.clip(np.sqrt(0.55 / cof), 1.0, 3.0))
    end_s = liftoff_s + hold_s + rng.uniform(0.0, 0.1) + (PUTDOWN_S + 0.3 if putdown else 0.0)
    return TraceTimes(contact_s, load_start_s, liftoff_s, end_s)


def _load_gf(rng, time_s, times: TraceTimes, weight_gf: float, shape: TraceShape) -> np.ndarray:
    """The load the fingers take up, aimed past the weight so lift-off comes while it rises."""
    loading_s = times.liftoff_s - times.load_start_s
    if shape == "ramp":
        return np.interp(time_s, [times.load_start_s, times.liftoff_s], [0.0, weight_gf], right=weight_gf)
    aim, a, b = rng.uniform(1.1, 1.5), rng.uniform(1.5, 3.0), rng.uniform(1.5, 3.0)
    u_liftoff = float(betaincinv(a + 1.0, b + 1.0, 1.0 / aim))
    return aim * weight_gf * _bell(time_s, times.load_start_s, loading_s / u_liftoff, a, b)


def grip_lift_trace(
    rng: np.random.Generator,
    weight_gf: float,
    cof: float,
    grip_gf: float,
    rate_hz: float,
    baseline_s: float = 0.3,
    hold_s: float = 0.7,
    shape: TraceShape = "bell",
    putdown: bool = False,
) -> tuple[np.ndarray, dict[str, np.ndarray], TraceTimes]:
    """Noise-free forces of one trial (time, {thumb, index, base} in gf, the event times): the
    grip on both digits reads ``grip_gf`` at lift-off, where the load reaches ``weight_gf``.

    1. Times: contact after the baseline, a 60-150 ms preload, loading for 0.4-0.8 s (up to
       3 times longer on slippery surfaces), a hold, optionally a put-down.
    2. The load: a bell (or ramp) from the load start through the weight at lift-off.
    3. The grip: a preload of 5-12 % of F_nm, then a bell from up to 40 ms before or after the
       load start, through F_nm at lift-off (scaled to hit it), levelling off 3-14 % higher (ramps: 3-12 %).
    """
    times = _times(rng, baseline_s, hold_s, cof, putdown)
    time_s = np.arange(int(times.end_s * rate_hz) + 1) / rate_hz
    load = _load_gf(rng, time_s, times, weight_gf, shape)
    preload_gf = rng.uniform(0.05, 0.12) * grip_gf
    delay_s = rng.uniform(0.0, 0.015)
    if shape == "ramp":
        rise = np.interp(time_s, [times.load_start_s, times.liftoff_s], [0.0, 1.0])
        after = time_s > times.liftoff_s
        rise[after] = 1.0 + rng.uniform(0.03, 0.12) * (1.0 - np.exp(-(time_s[after] - times.liftoff_s) / 0.08))
    else:
        lag_s, a, b = rng.uniform(-0.04, 0.04), rng.uniform(1.5, 3.0), rng.uniform(1.5, 3.0)
        start_s = times.load_start_s + lag_s
        through = rng.uniform(0.88, 0.97)  # how far through its rise the grip is at lift-off
        duration_s = (times.liftoff_s - start_s) / float(betaincinv(a + 1.0, b + 1.0, through))
        rise = _bell(time_s, start_s, duration_s, a, b) / through
    digits = []
    for delay in (0.0, delay_s):
        contact = _contact(time_s, times.contact_s + delay, times.load_start_s - times.contact_s)
        digits.append(preload_gf * contact + (grip_gf - preload_gf) * rise)
    base = weight_gf - np.minimum(load, weight_gf)
    if putdown:
        down = _smooth_step(time_s, times.end_s - PUTDOWN_S - 0.3, PUTDOWN_S)
        base = base + (weight_gf - base) * down
        digits = [d * (1.0 - 0.9 * down) for d in digits]
    return time_s, {"grip_thumb_gf": digits[0], "grip_index_gf": digits[1], "base_gf": base}, times


def planted_grip_gf(weight_gf: float, cof: float, margin_gf: float) -> float:
    """F_nm at lift-off for a planted margin: the slip grip W / (2 mu) plus Sm (eq. 5)."""
    return float(slip_grip_force_gf(weight_gf, cof)) + margin_gf
