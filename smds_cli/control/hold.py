"""The hold, fast path: every lifted episode from lift-off to the end of the hold at once.

The grip follows its command at the actuator's rate (ramps.py); a controller with the slip servo
updates the command every ``hold_step_s`` from the slip sensor's reading a latency old
(slip_sensor.py). The object stays put while L <= 2 mu_s Fn; once that fails it slides under
kinetic friction, relative acceleration g (L - 2 mu_k Fn) / W, until its speed is 0 again; it is
dropped once the slide passes ``drop_slide_mm`` (loads.py has L and mu).

1. Per control step, an upper bound of the least holding grip (loads.interval_bounds_gf): a step
   whose grip stays above it cannot start a slide and is passed in one move, the grip's ramp in
   closed form.
2. Steps where the object slides, or might start to, are integrated in 1 ms sub-steps (the slip
   sensor's period): L, mu and the grip at the sub-steps' ends; a slide starts in a sub-step
   with L > 2 mu_s Fn at either end, its speed changes by the sub-step's mean acceleration (the
   trapezoid of its ends), and a stop inside a sub-step is found exactly (v^2 / 2|a|).
3. An episode leaves the loop when it is dropped, when its hold ends, or when it is safe: not
   sliding, no reading its servo has yet to see, a grip (and command) at least the bound of
   every step left, and a command that no reading changes any more (not a load follower's); the
   rest of its grip's course is then closed-form.

A load follower (``hybrid:``, load_following.py) sets its command at every control step from
that step's load reading, before the servo's growth.

brute_force.py integrates one episode every ms instead, without step 1 and 3 and with the
acceleration at each ms's start; the tests hold the two to the same verdicts.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from smds_cli.control.episodes import Episodes, hold_end_ms, hold_reading_draws, hold_steps_ms, latency_ms
from smds_cli.control.hold_steps import HoldState, finish_safe, slide_substeps, step_grip
from smds_cli.control.load_following import follow_load
from smds_cli.control.loads import interval_bounds_gf
from smds_cli.control.ramps import ramp_value
from smds_cli.control.scenarios import SENSOR_STEP_S, Scenario
from smds_cli.control.slip_sensor import ALL_ONES, history_words, new_history, pending, reading_ago


@dataclass(frozen=True)
class HoldPlan:
    """How each lifted episode's hold starts (one entry per episode): the grip at lift-off and the
    first command (gf), the servo's gain (NaN: open-loop), whether the lift's slip is still
    sensed after lift-off (the reactive servo's), the actuator's rate (gf/s), and for a load
    follower the CoF estimated at lift-off and its margin policy (``policy`` indexes
    ``policies``; -1 and NaN: not a follower). ``of`` builds one from numbers; ``join`` puts
    several controllers' side by side, to run as one."""

    grip_gf: np.ndarray
    command_gf: np.ndarray
    gain_per_s: np.ndarray
    sensed_before: np.ndarray
    rate_gfs: np.ndarray
    cof_estimate: np.ndarray
    policy: np.ndarray
    policies: tuple = ()

    @classmethod
    def of(cls, grip_gf, command_gf=None, gain_per_s: float | None = None, sensed_before: bool = False,
           rate_gfs: float = 3000.0, cof_estimate=None, policy=None) -> HoldPlan:  # fmt: skip
        """One controller's plan; a load follower gives its ``policy`` (a margin policy) and each
        episode's ``cof_estimate``."""
        grip = np.atleast_1d(np.asarray(grip_gf, dtype=float))
        command = (
            grip.copy() if command_gf is None else np.broadcast_to(np.asarray(command_gf, float), grip.shape).copy()
        )
        gain = np.full(grip.shape, np.nan if gain_per_s is None else float(gain_per_s))
        follows = policy is not None
        estimate = np.broadcast_to(np.asarray(cof_estimate if follows else np.nan, float), grip.shape).copy()
        return cls(grip, command, gain, np.full(grip.shape, bool(sensed_before)), np.full(grip.shape, float(rate_gfs)),
                   estimate, np.full(grip.shape, 0 if follows else -1), (policy,) if follows else ())  # fmt: skip

    @classmethod
    def join(cls, plans: list[HoldPlan]) -> HoldPlan:
        arrays = [f.name for f in fields(cls) if f.name not in ("policy", "policies")]
        offsets = np.cumsum([0, *(len(p.policies) for p in plans)])
        policy = [np.where(p.policy >= 0, p.policy + offset, -1) for p, offset in zip(plans, offsets)]
        joined = {name: np.concatenate([getattr(p, name) for p in plans]) for name in arrays}
        return cls(**joined, policy=np.concatenate(policy), policies=tuple(q for p in plans for q in p.policies))


@dataclass(frozen=True)
class HoldOutcome:
    """What happened in each episode's hold (times in s after lift-off; NaN when it did not
    happen): ``dropped`` and when; the slide (mm) and when it first began; the cause code of the
    slide that dropped it (loads.CAUSES; -1 when none); the grip's mean over the hold (to its end
    or the drop), largest value and time integral; when it first passed the crush limit."""

    dropped: np.ndarray
    drop_s: np.ndarray
    slide_mm: np.ndarray
    slip_s: np.ndarray
    cause: np.ndarray
    mean_grip_gf: np.ndarray
    peak_grip_gf: np.ndarray
    impulse_gfs: np.ndarray
    crush_s: np.ndarray


@dataclass(frozen=True)
class HoldGrid:
    """The hold's control steps for a set of episodes: the step in ms, each episode's end (ms),
    the bound of step 1 per episode and step (0 past the hold's end), the largest bound from
    each step on (one column more: 0 after the last), and when a load follower runs, the normal
    draws of each step's load reading (episodes.hold_reading_draws). The same for every
    controller."""

    step_ms: int
    end_ms: np.ndarray
    bounds: np.ndarray
    ahead: np.ndarray
    readings: np.ndarray | None = None

    def take(self, index: np.ndarray) -> HoldGrid:
        readings = None if self.readings is None else self.readings[index]
        return HoldGrid(self.step_ms, self.end_ms[index], self.bounds[index], self.ahead[index], readings)


def hold_grid(episodes: Episodes, scenario: Scenario, readings: bool = False) -> HoldGrid:
    """The HoldGrid of ``episodes`` under ``scenario``, with the load readings' draws when asked."""
    step_ms, end_ms = hold_steps_ms(scenario), hold_end_ms(episodes, scenario)
    steps = int(-(-int(end_ms.max(initial=0)) // step_ms))
    starts = np.arange(steps) * step_ms * SENSOR_STEP_S
    bounds = interval_bounds_gf(episodes, starts, step_ms * SENSOR_STEP_S)
    bounds[np.arange(steps)[None, :] * step_ms >= end_ms[:, None]] = 0.0
    ahead = np.zeros((episodes.size, steps + 1))
    ahead[:, :steps] = np.maximum.accumulate(bounds[:, ::-1], axis=1)[:, ::-1]
    return HoldGrid(step_ms, end_ms, bounds, ahead, hold_reading_draws(episodes, steps) if readings else None)


def _outcome(state: HoldState) -> HoldOutcome:
    r = state.results
    held = np.where(r["duration_s"] > 0, r["impulse"] / np.where(r["duration_s"] > 0, r["duration_s"], 1.0), r["peak"])
    return HoldOutcome(
        dropped=r["dropped"],
        drop_s=np.where(r["dropped"], r["drop_ms"] * SENSOR_STEP_S, np.nan),
        slide_mm=r["slide"],
        slip_s=r["slip_ms"] * SENSOR_STEP_S,
        cause=np.where(r["dropped"], r["cause"], -1),
        mean_grip_gf=held,
        peak_grip_gf=r["peak"],
        impulse_gfs=r["impulse"],
        crush_s=r["crush_s"],
    )


def run_hold(
    episodes: Episodes,
    scenario: Scenario,
    plan: HoldPlan,
    grid: HoldGrid | None = None,
    origin: np.ndarray | None = None,
) -> HoldOutcome:
    """Every episode's hold from ``plan`` (see the module's steps). ``grid`` is hold_grid's, when
    already made, for the episodes ``origin`` picks each row from (the rows may repeat an episode,
    one per controller; by default the grid is these episodes' own)."""
    following = plan.policy >= 0
    if grid is None:
        grid, origin = hold_grid(episodes, scenario, bool(following.any())), None
    if following.any() and grid.readings is None:
        raise ValueError("a load follower's hold needs the grid's load readings (hold_grid(..., readings=True))")
    origin = np.arange(episodes.size) if origin is None else origin
    step_ms, end_ms = grid.step_ms, grid.end_ms[origin]
    words = history_words(int(round(scenario.slip_latency_s.high / SENSOR_STEP_S)))
    history = new_history(episodes.size, words, False)
    history[plan.sensed_before] = ALL_ONES
    growth = np.where(np.isnan(plan.gain_per_s), 1.0, np.exp(np.nan_to_num(plan.gain_per_s) * step_ms * SENSOR_STEP_S))
    state = HoldState.start(
        episodes, plan.grip_gf, plan.command_gf, history, plan.rate_gfs, growth, latency_ms(episodes), plan
    )
    steps, bounds, ahead = grid.bounds.shape[1], grid.bounds, grid.ahead
    for step in range(steps):
        live = state.index
        if live.size == 0:
            break
        servo = state.servo & reading_ago(state.history, state.lag_ms)
        follower = state.policy >= 0
        if follower.any():
            assert grid.readings is not None  # drawn whenever a controller follows the load
            draws = grid.readings[origin[live[follower]], step]
            follow_load(
                state, episodes, scenario, np.flatnonzero(follower), draws, servo, plan.policies, step * step_ms
            )
            servo &= ~follower
        state.command = np.where(servo, np.minimum(state.command * state.growth, scenario.grip_limit_gf), state.command)
        first_ms = step * step_ms
        length_ms = np.clip(end_ms[live] - first_ms, 0, step_ms)
        reached = ramp_value(state.grip, state.command, state.rate, length_ms * SENSOR_STEP_S)
        risk = state.sliding | (bounds[origin[live], step] > np.minimum(state.grip, reached))
        slide_substeps(state, episodes, scenario, np.flatnonzero(risk), first_ms, length_ms)
        step_grip(state, episodes, first_ms, length_ms, ~risk)
        ended = (first_ms + step_ms >= end_ms[live]) | state.dropped_now
        safe = ~ended & ~state.sliding & (np.minimum(state.grip, state.command) >= ahead[origin[live], step + 1])
        safe &= ~(state.servo & pending(state.history, state.lag_ms)) & (state.policy < 0)
        now_ms = first_ms + step_ms
        finish_safe(state, episodes, safe, now_ms * SENSOR_STEP_S, (end_ms[live] - now_ms) * SENSOR_STEP_S)
        state.retire(ended | safe)
    return _outcome(state)
