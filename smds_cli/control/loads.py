"""What the fingers must hold after lift-off: the load L(t) and the static friction mu_s(t) of one
episode, and the least grip that keeps the object from sliding over any stretch of the hold.

L(t) = W (1 + a(t) / g) + B(t): the weight, the carry's inertia (transport.py) and an external
bump B of ``bump_gf`` from ``bump_time_s`` for ``bump_duration_s`` (a tap or a pull, in gf,
whatever the object). mu_s(t) = mu_s (1 - f) from ``friction_loss_time_s`` on, mu_s before;
mu_k(t) = kinetic_ratio x mu_s(t). The object stays put while L <= 2 mu_s Fn (eq. 3).
"""

from __future__ import annotations

import numpy as np

from smds_cli.control.episodes import Episodes, hold_end_s
from smds_cli.control.transport import PEAK_PHASE, STANDARD_GRAVITY, acceleration_m_s2, peak_load_factor

# Why a slide began: the largest share of L - 2 mu_s Fn at its start (docs/benchmark.md).
CAUSES = ("never_lifted", "weight", "carry", "bump", "friction_loss", "crushed")
CAUSE_CODES = {name: code for code, name in enumerate(CAUSES)}


def _column(array: np.ndarray, like: np.ndarray) -> np.ndarray:
    """A per-episode array shaped to broadcast against ``like`` (per episode, or per episode and time)."""
    return array.reshape(array.shape + (1,) * (np.ndim(like) - 1)) if np.ndim(like) > 1 else array


def bump_gf(episodes: Episodes, time_s: np.ndarray) -> np.ndarray:
    """The external load at ``time_s`` after lift-off."""
    start = _column(episodes.bump_time_s, time_s)
    on = (time_s >= start) & (time_s < start + _column(episodes.bump_duration_s, time_s))
    return np.where(on, _column(episodes.bump_gf, time_s), 0.0)


def load_gf(episodes: Episodes, time_s: np.ndarray) -> np.ndarray:
    """L(t): the weight with the carry's inertia, plus the bump."""
    accel = acceleration_m_s2(
        time_s, _column(episodes.move_distance_m, time_s), _column(episodes.move_duration_s, time_s)
    )
    return _column(episodes.weight_gf, time_s) * (1.0 + accel / STANDARD_GRAVITY) + bump_gf(episodes, time_s)


def static_cof(episodes: Episodes, time_s: np.ndarray) -> np.ndarray:
    """mu_s(t): the object's CoF, times 1 - f once the friction is lost."""
    lost = time_s >= _column(episodes.friction_loss_time_s, time_s)
    return _column(episodes.cof, time_s) * np.where(lost, 1.0 - _column(episodes.friction_loss_fraction, time_s), 1.0)


def _segment_grip(episodes: Episodes, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """The least holding grip over segments [start, end] (episodes x segments) inside which the
    bump and the friction are constant (evaluated at the middle)."""
    middle = (start + end) / 2.0
    factor = peak_load_factor(episodes.move_distance_m[:, None], episodes.move_duration_s[:, None], start, end)
    load = episodes.weight_gf[:, None] * factor + bump_gf(episodes, middle)
    grip = load / (2.0 * static_cof(episodes, middle))
    return grip


def holding_grip_gf(episodes: Episodes, start_s: np.ndarray, end_s: np.ndarray) -> np.ndarray:
    """max over start <= t <= end of L(t) / (2 mu_s(t)), per episode (start and end: arrays of the
    episodes' length).

    The bump's edges and the friction loss cut [start, end] into at most four segments with a
    constant bump and CoF; on each the load's largest value is the carry's largest load factor
    there (transport.peak_load_factor, exact) times W plus the bump.
    """
    start = np.asarray(start_s, float).reshape(-1, 1)
    end = np.asarray(end_s, float).reshape(-1, 1)
    bump_end = episodes.bump_time_s + episodes.bump_duration_s
    edges = np.sort(np.stack([episodes.bump_time_s, bump_end, episodes.friction_loss_time_s], axis=1), axis=1)
    # Segments clipped to [start, end]; one that shrinks to a point is that point of the interval.
    low = np.clip(np.concatenate([start, edges], axis=1), start, end)
    high = np.clip(np.concatenate([edges, end], axis=1), start, end)
    return np.max(_segment_grip(episodes, low, high), axis=1)


def interval_bounds_gf(episodes: Episodes, starts_s: np.ndarray, step_s: float) -> np.ndarray:
    """An upper bound of the least holding grip over each [t_k, t_k + step] (episodes x times, the
    times evenly ``step_s`` apart): the largest load over the interval (the carry's exact peak
    there, plus the bump if it is on at any instant) over twice the lowest mu_s in it. The fast
    path sub-steps only where a grip is below it; being above it means no slide can start in the
    interval.

    The carry's load factor peaks at an end of an interval, or at the move's peak s* T inside it
    (transport.py); so the factor is taken at the interval ends once, and at s* T in the one
    interval that holds it.
    """
    start = np.asarray(starts_s, float)[None, :]
    end = start + step_s
    ends = np.concatenate([start, end[:, -1:]], axis=1)
    distance, duration = episodes.move_distance_m[:, None], episodes.move_duration_s[:, None]
    at_ends = 1.0 + acceleration_m_s2(ends, distance, duration) / STANDARD_GRAVITY
    factor = np.maximum(at_ends[:, :-1], at_ends[:, 1:])
    peak_s = PEAK_PHASE * episodes.move_duration_s
    holding = np.floor(np.round((peak_s - start[0, 0]) / step_s, 9)).astype(int)
    inside = np.flatnonzero((holding >= 0) & (holding < start.shape[1]))
    peak = peak_load_factor(
        episodes.move_distance_m[inside], episodes.move_duration_s[inside], peak_s[inside], peak_s[inside]
    )
    factor[inside, holding[inside]] = np.maximum(factor[inside, holding[inside]], peak)
    bump_end = episodes.bump_time_s + episodes.bump_duration_s
    bumped = (episodes.bump_time_s[:, None] <= end) & (bump_end[:, None] > start)
    load = episodes.weight_gf[:, None] * factor + np.where(bumped, episodes.bump_gf[:, None], 0.0)
    lost = episodes.friction_loss_time_s[:, None] <= end
    cof = episodes.cof[:, None] * np.where(lost, 1.0 - episodes.friction_loss_fraction[:, None], 1.0)
    return load / (2.0 * cof)


def slide_cause(episodes: Episodes, index: np.ndarray, time_s: np.ndarray, grip_gf: np.ndarray) -> np.ndarray:
    """The cause code of slides starting at ``time_s`` with ``grip_gf`` in episodes ``index``: the
    largest of the four shares of L - 2 mu_s Fn (the grip below the weight's slip grip, the
    carry's inertia, the bump, the friction lost)."""
    cof, weight = episodes.cof[index], episodes.weight_gf[index]
    accel = acceleration_m_s2(time_s, episodes.move_distance_m[index], episodes.move_duration_s[index])
    lost = time_s >= episodes.friction_loss_time_s[index]
    on = (time_s >= episodes.bump_time_s[index]) & (
        time_s < episodes.bump_time_s[index] + episodes.bump_duration_s[index]
    )
    shares = np.stack(
        [
            weight - 2.0 * cof * grip_gf,
            weight * accel / STANDARD_GRAVITY,
            np.where(on, episodes.bump_gf[index], 0.0),
            np.where(lost, 2.0 * cof * episodes.friction_loss_fraction[index] * grip_gf, 0.0),
        ]
    )
    return np.argmax(shares, axis=0) + CAUSE_CODES["weight"]


def required_grip_gf(episodes: Episodes, scenario) -> np.ndarray:
    """The least constant grip that never lets the object slide in the hold: the oracle's,
    max over the hold of L(t) / (2 mu_s(t)) (holding_grip_gf over [0, the hold's end])."""
    end = hold_end_s(episodes, scenario)
    return holding_grip_gf(episodes, np.zeros(episodes.size), end)


def feasible(episodes: Episodes, scenario, required: np.ndarray | None = None) -> np.ndarray:
    """Whether that grip is within the hand's limit and the object's crush limit: some constant
    grip holds the object without crushing it."""
    required = required_grip_gf(episodes, scenario) if required is None else required
    return required <= np.minimum(episodes.crush_gf, scenario.grip_limit_gf)
