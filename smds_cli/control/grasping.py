"""The lift: from the first touch to lift-off, and the grip each controller commands for the hold.

Margin policies run the paper's loop (Figure 11) on every active episode at once and set the hold
grip at lift-off by the lifting derivation (Figure 14); ``reactive`` and ``oracle`` have closed
forms. The lift is the paper's discrete model: the object sits at its slip point, and the grip
reached at a step is held until the next.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smds_cli.control.controllers import MarginPolicy, Reactive
from smds_cli.control.episodes import Episodes, StepNoise, lift_steps, measured
from smds_cli.control.scenarios import Scenario
from smds_cli.trials.margins import tangential_force_gf

REACTIVE_TICK_S = 0.001  # the reactive loop's period (Romano et al.: 1 kHz); its steps count these


@dataclass(frozen=True)
class Liftoff:
    """How each episode's lift went: ``lifted``; ``liftoff_s`` (from the grasp's start) and
    ``steps`` (control steps to lift-off, or to giving up); the grip at lift-off and the hold's
    first command (gf); the largest grip of the lift, its time integral (gf s), when it first
    passed the crush limit (s from the grasp's start), when the lift ended (lift-off or giving
    up), and the CoF the hand estimated at the last slip point, Ft_read / (2 Fn_read) (eq. 6; a
    load follower's in the hold). Missing values are NaN."""

    lifted: np.ndarray
    liftoff_s: np.ndarray
    steps: np.ndarray
    liftoff_grip_gf: np.ndarray
    command_gf: np.ndarray
    peak_grip_gf: np.ndarray
    impulse_gfs: np.ndarray
    crush_s: np.ndarray
    end_s: np.ndarray
    cof_estimate: np.ndarray


@dataclass
class _Loop:
    """The paper's loop's state, one entry per episode."""

    grip: np.ndarray
    peak: np.ndarray
    impulse: np.ndarray
    crush_s: np.ndarray
    steps: np.ndarray
    lifted: np.ndarray
    end_s: np.ndarray
    last_ft: np.ndarray
    last_fn: np.ndarray


def _first_state(episodes: Episodes, scenario: Scenario) -> _Loop:
    n = episodes.size
    grip = np.full(n, scenario.initial_grip_gf)
    lifted = tangential_force_gf(grip, episodes.cof) >= episodes.weight_gf
    crushed = np.where(grip > episodes.crush_gf, 0.0, np.nan)
    nan = np.full((2, n), np.nan)
    return _Loop(grip, grip.copy(), np.zeros(n), crushed, np.zeros(n, int), lifted, np.zeros(n), *nan)


def run_loop(policy: MarginPolicy, episodes: Episodes, scenario: Scenario, trace: list | None = None) -> _Loop:
    """The paper's loop (Figure 11) for every episode until it lifts or gives up.

    1. The grip starts at ``initial_grip_gf``; an object it already holds lifts at t = 0.
    2. Step k (t = k step_s), for every episode still on the table: the object slips, so the
       fingers carry Ft = 2 mu Fn (eq. 6); the hand reads Ft and Fn with noise; the policy's
       margin at the readings is added to the grip, within [0, grip_limit_gf] and at most
       ``grip_rate_gfs`` x step_s from the last grip (the actuator's limit).
    3. The object lifts at the first step whose grip reaches W / (2 mu); an episode gives up
       when its grip is at the hand's limit without lifting, or at ``max_time_s``.
    """
    weight, cof = episodes.weight_gf, episodes.cof
    state = _first_state(episodes, scenario)
    active, noise, reach = ~state.lifted, StepNoise(episodes), scenario.grip_rate_gfs * scenario.step_s
    for step in range(1, lift_steps(scenario) + 1):
        index = np.flatnonzero(active)
        if index.size == 0:
            break
        draws, fn, time_s = noise.draw(index), state.grip[index], round(step * scenario.step_s, 10)
        ft_read = measured(tangential_force_gf(fn, cof[index]), draws[:, 0], scenario)
        fn_read = measured(fn, draws[:, 1], scenario)
        margin = policy.margin_gf(ft_read, fn_read)
        new = np.clip(np.clip(fn + margin, fn - reach, fn + reach), 0.0, scenario.grip_limit_gf)
        if trace is not None:
            trace.append((episodes.number[index], step, time_s, ft_read, fn_read, margin))
        state.impulse[index] += fn * scenario.step_s
        newly_crushed = (new > episodes.crush_gf[index]) & np.isnan(state.crush_s[index])
        state.crush_s[index[newly_crushed]] = time_s
        state.grip[index], state.peak[index] = new, np.maximum(state.peak[index], new)
        state.last_ft[index], state.last_fn[index], state.steps[index] = ft_read, fn_read, step
        state.end_s[index] = time_s
        up = tangential_force_gf(new, cof[index]) >= weight[index]
        state.lifted[index[up]] = True
        active[index[up | (new >= scenario.grip_limit_gf)]] = False
    return state


def margin_liftoff(policy: MarginPolicy, episodes: Episodes, scenario: Scenario) -> Liftoff:
    """The loop, then the hold's command: at lift-off the hand reads the weight it now carries
    (with the sensor's noise) and estimates the slip grip as that weight over twice the friction
    of the last slip point, W_read Fn_read / Ft_read (eq. 6); the policy's margin there (the
    lifting derivation of Figure 14) is added to the estimate. Without a slip point (lifted at
    once) the command is the grip it has."""
    state = run_loop(policy, episodes, scenario)
    weight_read = measured(episodes.weight_gf, episodes.weight_noise, scenario)
    seen = state.last_ft > 0
    slip_estimate = np.where(seen, weight_read * state.last_fn / np.where(seen, state.last_ft, 1.0), state.grip)
    margin = np.where(seen, policy.margin_gf(weight_read, slip_estimate), 0.0)
    command = np.where(state.lifted, np.clip(slip_estimate + margin, 0.0, scenario.grip_limit_gf), np.nan)
    liftoff_s = np.where(state.lifted, state.end_s, np.nan)
    grip = np.where(state.lifted, state.grip, np.nan)
    usable = state.lifted & seen & (state.last_fn > 0)
    estimate = np.where(usable, state.last_ft / (2.0 * np.where(usable, state.last_fn, 1.0)), np.nan)
    return Liftoff(
        state.lifted, liftoff_s, state.steps, grip, command, state.peak, state.impulse, state.crush_s, state.end_s,
        estimate,
    )  # fmt: skip


def _exp_then_linear(start: float, gain: float, rate: float):
    """The reactive grip's growth in the lift: start x exp(gain t) until its rate gain x grip
    reaches the actuator's ``rate``, then linear at ``rate``. Returns (time to reach a grip, grip
    at a time, integral to a time) as functions of arrays."""
    knee = max(rate / gain, start)
    knee_s = math.log(knee / start) / gain

    def time_to(grip):
        return np.where(grip <= knee, np.log(np.maximum(grip, start) / start) / gain, knee_s + (grip - knee) / rate)

    def grip_at(time):
        return np.where(time <= knee_s, start * np.exp(gain * np.minimum(time, knee_s)), knee + rate * (time - knee_s))

    def integral_to(time):
        early = (grip_at(np.minimum(time, knee_s)) - start) / gain
        late = np.maximum(time - knee_s, 0.0)
        return early + knee * late + rate * late**2 / 2.0

    return time_to, grip_at, integral_to


def reactive_liftoff(controller: Reactive, episodes: Episodes, scenario: Scenario) -> Liftoff:
    """The slip servo grows the grip while the object slips (_exp_then_linear) and the object lifts
    when the grip reaches the slip grip; it gives up at the hand's limit or at max_time_s. The
    hold starts from the slip grip, the servo still on (lift-off is sensed a latency late)."""
    start, limit = scenario.initial_grip_gf, scenario.grip_limit_gf
    time_to, grip_at, integral_to = _exp_then_linear(start, controller.gain_per_s, scenario.grip_rate_gfs)
    slip = episodes.slip_grip_gf
    liftoff_s = time_to(slip)
    lifted = (slip <= limit) & (liftoff_s <= scenario.max_time_s)
    given_up_s = min(scenario.max_time_s, float(time_to(np.asarray(limit))))
    end_s = np.where(lifted, liftoff_s, given_up_s)
    peak = np.maximum(np.where(lifted, slip, grip_at(np.asarray(given_up_s))), start)
    crush_s = np.where(peak > episodes.crush_gf, time_to(episodes.crush_gf), np.nan)
    steps = np.ceil(np.round(end_s / REACTIVE_TICK_S, 9)).astype(int)
    grip = np.where(lifted, np.maximum(slip, start), np.nan)
    return Liftoff(
        lifted, np.where(lifted, liftoff_s, np.nan), steps, grip, grip, peak, integral_to(end_s), crush_s, end_s,
        np.full(slip.shape, np.nan),
    )  # fmt: skip


def oracle_liftoff(episodes: Episodes, scenario: Scenario, required_gf: np.ndarray) -> Liftoff:
    """At the first step the grip becomes the least that holds through the hold (within the
    hand's limit), or at once when the first grip already lifts the object."""
    limit, start = scenario.grip_limit_gf, scenario.initial_grip_gf
    held = np.minimum(required_gf, limit)
    lifted = episodes.slip_grip_gf <= limit
    at_once = tangential_force_gf(start, episodes.cof) >= episodes.weight_gf
    end_s = np.where(at_once, 0.0, scenario.step_s)
    peak = np.maximum(start, np.where(lifted, held, limit))
    crush_s = np.where(peak > episodes.crush_gf, np.where(start > episodes.crush_gf, 0.0, end_s), np.nan)
    grip = np.where(lifted, held, np.nan)
    impulse = start * end_s
    steps = np.where(at_once, 0, 1)
    return Liftoff(
        lifted, np.where(lifted, end_s, np.nan), steps, grip, grip, peak, impulse, crush_s, end_s,
        np.full(lifted.shape, np.nan),
    )  # fmt: skip
