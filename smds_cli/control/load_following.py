"""A load follower's command in the hold (``hybrid:POLICY``): grip coupled to the load, as people
couple it during a carry (Flanagan & Wing 1993), from the readings a hand has.

At every control step t_k of the hold (``hold_step_s``):

1. The fingers carry Ft = L(t_k) while the object is held still, and the kinetic friction
   2 mu_k Fn while it slides (a slipping object feels lighter); the hand reads Ft with the
   sensor's noise (episodes.measured, the step's own draw of episodes.hold_reading_draws).
2. The slip grip is estimated from the reading with the CoF estimated at lift-off (the last slip
   point's Ft / 2 Fn): Fn_s = Ft_read / (2 mu_est); the policy's margin at (Ft_read, Fn_s) is
   added (the SMDS at the current reading, eq. 6-7): the feed-forward.
3. While the servo's slip reading (a latency old) is set, the command grows by the servo's
   exp(gain x step) as every servo's does (pr2's x 1.002 per ms) and the feed-forward is not
   read; otherwise the command is the feed-forward, never below the lift-off command (a
   follower that let go as far as the load allows would release a sliding object, whose Ft
   reads low), plus what the servo has added so far (it never lets go). Within the hand's limit.
"""

from __future__ import annotations

import numpy as np

from smds_cli.control.episodes import Episodes, measured
from smds_cli.control.loads import load_gf, static_cof
from smds_cli.control.scenarios import SENSOR_STEP_S, Scenario


def load_reading_gf(episodes: Episodes, scenario: Scenario, time_s, grip_gf, sliding, draws: np.ndarray) -> np.ndarray:
    """Step 1: the tangential force the fingers carry at ``time_s`` (L, or 2 mu_k Fn while the
    object slides), as the hand reads it; never below 0."""
    mu_s = static_cof(episodes, time_s)
    carried = np.where(sliding, 2.0 * episodes.kinetic_ratio * mu_s * grip_gf, load_gf(episodes, time_s))
    return np.maximum(measured(carried, draws, scenario), 0.0)


def feed_forward_gf(policies, policy: np.ndarray, reading_gf: np.ndarray, cof_estimate: np.ndarray) -> np.ndarray:
    """Step 2: the slip grip estimated from the reading plus each row's policy margin there; NaN
    where there is no estimate (an object lifted without a slip point)."""
    estimate = reading_gf / (2.0 * cof_estimate)
    feed = np.full(reading_gf.shape, np.nan)
    known = np.isfinite(estimate) & (estimate > 0)
    for code in np.unique(policy[known]):
        rows = known & (policy == code)
        feed[rows] = estimate[rows] + policies[code].margin_gf(reading_gf[rows], estimate[rows])
    return feed


def follow_load(state, episodes: Episodes, scenario: Scenario, rows: np.ndarray, draws: np.ndarray,
                servo: np.ndarray, policies, now_ms: int) -> None:  # fmt: skip
    """Steps 1-3 for the follower ``rows`` of the hold's state (hold_steps.HoldState) at the
    control step starting ``now_ms`` after lift-off (``servo``: the slip reading the servo sees,
    per row of the state): their feed-forward, the servo's share and the command updated."""
    sensed = servo[rows]
    grown = np.minimum(state.command[rows] * state.growth[rows], scenario.grip_limit_gf)
    reading = rows[~sensed]
    if reading.size:
        chosen = episodes.take(state.index[reading])
        time_s = np.full(reading.size, now_ms * SENSOR_STEP_S)
        load = load_reading_gf(chosen, scenario, time_s, state.grip[reading], state.sliding[reading], draws[~sensed])
        feed = feed_forward_gf(policies, state.policy[reading], load, state.cof_estimate[reading])
        state.base[reading] = np.fmax(state.floor[reading], feed)
    followed = np.minimum(state.base[rows] + state.added[rows], scenario.grip_limit_gf)
    state.command[rows] = np.where(sensed, grown, followed)
    state.added[rows] = np.where(sensed, state.command[rows] - state.base[rows], state.added[rows])
