"""The steps of the hold's fast path (hold.py): the state of the episodes still held, a control
step's grip in closed form, and the 1 ms sub-steps of a step where the object slides or may."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from smds_cli.control.episodes import Episodes
from smds_cli.control.loads import load_gf, slide_cause, static_cof
from smds_cli.control.ramps import ramp_crossing, ramp_integral, ramp_value
from smds_cli.control.scenarios import SENSOR_STEP_S, Scenario
from smds_cli.control.slip_sensor import WORD_BITS, shift_in
from smds_cli.control.transport import PEAK_PHASE, STANDARD_GRAVITY

GRAVITY_MM_S2 = STANDARD_GRAVITY * 1000.0
SLIP_TOLERANCE = 1e-9  # L must pass 2 mu_s Fn by this share to start a slide: a grip that just holds (the
# oracle's, reactive's at lift-off) must not slide from a rounding
CAUSE_AFTER_S = 1e-12  # a slide's cause is read this long after its onset: a bump or a friction loss that
# starts it is then on, however the onset's time rounds (not at the instant before, with only the carry left)
RESULTS = ("dropped", "drop_ms", "slide", "slip_ms", "cause", "impulse", "peak", "crush_s", "duration_s")


@dataclass
class HoldState:
    """The episodes still held (``index`` into the run's episodes) and, per episode of the run,
    the ``results`` of those that have left. Times in ms or s after lift-off."""

    index: np.ndarray
    grip: np.ndarray
    command: np.ndarray
    speed: np.ndarray
    slide: np.ndarray
    sliding: np.ndarray
    history: np.ndarray
    slip_ms: np.ndarray
    cause: np.ndarray
    impulse: np.ndarray
    peak: np.ndarray
    crush_s: np.ndarray
    duration_s: np.ndarray
    dropped_now: np.ndarray
    drop_ms: np.ndarray
    rate: np.ndarray
    growth: np.ndarray
    lag_ms: np.ndarray
    servo: np.ndarray
    floor: np.ndarray
    base: np.ndarray
    added: np.ndarray
    cof_estimate: np.ndarray
    policy: np.ndarray
    results: dict

    @classmethod
    def start(cls, episodes: Episodes, grip: np.ndarray, command: np.ndarray, history: np.ndarray,
              rate: np.ndarray, growth: np.ndarray, lag_ms: np.ndarray, plan) -> HoldState:  # fmt: skip
        """The state at lift-off: each row's grip and command, sensor history, actuator rate, the
        servo's growth per control step (1: open-loop), the sensor's latency in ms, and from the
        HoldPlan a load follower's floor (its lift-off command), CoF estimate and policy; its
        feed-forward starts at the floor, the servo's share at 0 (load_following.py)."""
        n = episodes.size
        zeros, nans = np.zeros(n), np.full(n, np.nan)
        crushed = np.where(grip > episodes.crush_gf, 0.0, np.nan)
        results = {name: np.full(n, np.nan) for name in RESULTS}
        results["dropped"], results["cause"] = np.zeros(n, bool), np.full(n, -1)
        return cls(np.arange(n), grip.astype(float), command.astype(float), zeros.copy(), zeros.copy(),
                   np.zeros(n, bool), history, nans.copy(), np.full(n, -1), zeros.copy(), grip.astype(float),
                   crushed, zeros.copy(), np.zeros(n, bool), nans.copy(), rate.astype(float), growth.astype(float),
                   lag_ms, growth != 1.0, command.astype(float), command.astype(float), zeros.copy(),
                   plan.cof_estimate.astype(float),
                   plan.policy.astype(int), results)  # fmt: skip

    def retire(self, leaving: np.ndarray) -> None:
        """Record the leaving episodes' results and keep the others."""
        where = self.index[leaving]
        r = self.results
        r["dropped"][where], r["drop_ms"][where] = self.dropped_now[leaving], self.drop_ms[leaving]
        r["slide"][where], r["slip_ms"][where], r["cause"][where] = (
            self.slide[leaving],
            self.slip_ms[leaving],
            self.cause[leaving],
        )
        r["impulse"][where], r["peak"][where] = self.impulse[leaving], self.peak[leaving]
        r["crush_s"][where], r["duration_s"][where] = self.crush_s[leaving], self.duration_s[leaving]
        keep = ~leaving
        for f in fields(self):
            if f.name != "results":
                setattr(self, f.name, getattr(self, f.name)[keep])


def _advance_grip(state: HoldState, episodes: Episodes, rows: np.ndarray, start_s: float, length_s):
    """The grip's ramp over ``length_s`` for ``rows`` of the state: its integral, peak, the first
    passing of the crush limit, the time held."""
    grip, command, rate = state.grip[rows], state.command[rows], state.rate[rows]
    end = ramp_value(grip, command, rate, length_s)
    crush = episodes.crush_gf[state.index[rows]]
    passed = start_s + ramp_crossing(grip, end, rate, crush)
    state.crush_s[rows] = np.where(np.isnan(state.crush_s[rows]), passed, state.crush_s[rows])
    state.impulse[rows] += ramp_integral(grip, command, rate, length_s)
    state.peak[rows] = np.maximum(state.peak[rows], end)
    state.duration_s[rows] += length_s
    state.grip[rows] = end


def step_grip(state: HoldState, episodes: Episodes, first_ms: int, length_ms: np.ndarray, quiet: np.ndarray):
    """One control step's grip for every episode held (to its drop in the episodes dropped in it);
    the ``quiet`` ones, not sub-stepped, get the step's clear sensor readings."""
    length = np.where(state.dropped_now, state.drop_ms - first_ms, length_ms) * SENSOR_STEP_S
    _advance_grip(state, episodes, np.arange(state.index.size), first_ms * SENSOR_STEP_S, length)
    if quiet.any():
        state.history[quiet] = shift_in(state.history[quiet], int(length_ms.max(initial=0)))


def finish_safe(state: HoldState, episodes: Episodes, safe: np.ndarray, now_s: float, left_s: np.ndarray):
    """The rest of the hold, in closed form, for episodes that can no longer slide."""
    rows = np.flatnonzero(safe)
    if rows.size:
        _advance_grip(state, episodes, rows, now_s, left_s[rows])


def _inputs(state: HoldState, episodes: Episodes, rows: np.ndarray, first_ms: int, count: int):
    """At the ms boundaries of the step (rows x count + 1): the load, the static and kinetic
    capacities 2 mu Fn and the grip."""
    chosen = episodes.take(state.index[rows])
    times = (first_ms + np.arange(count + 1)) * SENSOR_STEP_S
    after = times[None, :] - first_ms * SENSOR_STEP_S
    grip = ramp_value(state.grip[rows][:, None], state.command[rows][:, None], state.rate[rows][:, None], after)
    moments = np.broadcast_to(times, grip.shape)
    static = 2.0 * static_cof(chosen, moments) * grip
    return chosen, times, load_gf(chosen, moments), static, static * chosen.kinetic_ratio[:, None], grip


def _excess_at(state: HoldState, chosen: Episodes, rows: np.ndarray, start_s: float, inside, at):
    """L - 2 mu_s Fn (past rounding) at instants ``at`` of the rows ``inside``, the grip by its ramp."""
    part = chosen.take(inside)
    grip = ramp_value(state.grip[rows][inside], state.command[rows][inside], state.rate[rows][inside], at - start_s)
    return load_gf(part, at) - 2.0 * static_cof(part, at) * grip * (1.0 + SLIP_TOLERANCE)


def _onsets(state: HoldState, chosen: Episodes, rows: np.ndarray, first_ms: int, excess: np.ndarray):
    """Where in each ms a slide starts (rows x ms): the share of the ms before the first instant
    with L > 2 mu_s Fn; NaN in a ms with none. Between the ms's ends L - 2 mu_s Fn is taken as
    linear, but a bump's start or a friction loss inside the ms (or at its end) is a jump: the
    slide starts there; and the carry's peak inside the ms is looked at too."""
    before, after = excess[:, :-1], excess[:, 1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(before > 0, 0.0, np.where(after > 0, before / (before - after), np.nan))
    count, start_s = share.shape[1], first_ms * SENSOR_STEP_S
    for instant in (chosen.bump_time_s, chosen.friction_loss_time_s):
        offset = np.round((instant - start_s) / SENSOR_STEP_S, 9)
        inside = np.flatnonzero((offset > 0) & (offset <= count))
        if inside.size:
            ms = np.ceil(offset[inside]).astype(int) - 1
            over = _excess_at(state, chosen, rows, start_s, inside, instant[inside]) > 0
            late = over & ~(before[inside, ms] > 0)
            share[inside[late], ms[late]] = (offset[inside] - ms)[late]
    # The carry's peak, and the instant before a bump ends (the load's largest within the bump
    # when the carry is still rising): inside the ms, L may pass 2 mu_s Fn there alone.
    for instant in (PEAK_PHASE * chosen.move_duration_s, chosen.bump_time_s + chosen.bump_duration_s - 1e-9):
        offset = np.round((instant - start_s) / SENSOR_STEP_S, 9)
        inside = np.flatnonzero((offset >= 0) & (offset < count))
        if inside.size:
            ms = np.floor(offset[inside]).astype(int)
            over = _excess_at(state, chosen, rows, start_s, inside, instant[inside]) > 0
            share[inside[over], ms[over]] = np.fmin(share[inside[over], ms[over]], (offset[inside] - ms)[over])
    return share


def _loop(speed, slide, sliding, history, onset, ends, lengths, scenario: Scenario, first_ms: int):
    """The sub-steps one ms after the other (any row): speed, slide, sliding and history after the
    step, each row's drop ms (NaN) and the sub-steps its first and latest slide began in (-1)."""
    count, dt = onset.shape[1], SENSOR_STEP_S
    alive, drop_ms, began = np.ones(speed.size, bool), np.full(speed.size, np.nan), np.full(speed.size, -1)
    first = began.copy()
    readings = np.zeros(speed.size, np.uint64)  # the step's readings as bits, the newest lowest (up to 64 ms)
    short, wide = bool((lengths < count).any()), count > WORD_BITS
    for j in range(count):
        if short:
            alive &= j < lengths
        begin = alive & ~sliding & ~np.isnan(onset[:, j])
        a0, a1 = ends[:, j], ends[:, j + 1]
        a = (a0 + a1) / 2.0
        faster = speed + a * dt
        moved = (speed + faster) * (dt / 2.0)
        if begin.any():  # from rest at the onset, the acceleration linear to the ms's end
            began[begin], first[begin & (first < 0)], sliding = j, j, sliding | begin
            rest = 1.0 - np.where(begin, onset[:, j], 0.0)
            at_onset = a0 + (1.0 - rest) * (a1 - a0)
            faster = np.where(begin, (at_onset + a1) / 2.0 * rest * dt, faster)
            moved = np.where(begin, (rest * dt) ** 2 * (2.0 * at_onset + a1) / 6.0, moved)
        stop = sliding & (faster <= 0.0)
        moved = np.where(stop, speed**2 / (2.0 * np.maximum(-a, 1e-300)), moved)
        moving = sliding & alive
        slide = np.where(moving, slide + np.maximum(moved, 0.0), slide)
        speed = np.where(moving & ~stop, faster, np.where(alive, 0.0, speed))
        sliding &= ~stop
        dropped = alive & (slide > scenario.drop_slide_mm)
        if dropped.any():
            drop_ms[dropped], alive = first_ms + j + 1, alive & ~dropped
        if wide:  # a step longer than a word: every reading shifted in as it comes
            history = shift_in(history, 1, speed > scenario.slip_speed_mm_s)
        else:
            readings = (readings << np.uint64(1)) | (speed > scenario.slip_speed_mm_s).astype(np.uint64)
    if not wide:
        history = shift_in(history, count)
        history[:, 0] |= readings
    return speed, slide, sliding, history, drop_ms, first, began


def _cruise(speed, slide, ends, scenario: Scenario, first_ms: int):
    """The same as _loop for rows that slide through the whole step without stopping, all ms at
    once: the speeds and slides as running sums (in the loop's order, so to the same bits). Rows
    that stop inside the step are returned as not done."""
    count, dt = ends.shape[1] - 1, SENSOR_STEP_S
    steps = (ends[:, :-1] + ends[:, 1:]) / 2.0 * dt
    speeds = np.cumsum(np.concatenate([speed[:, None], steps], axis=1), axis=1)
    done = np.all(speeds[:, 1:] > 0.0, axis=1)
    moved = (speeds[:, :-1] + speeds[:, 1:]) * (dt / 2.0)
    slides = np.cumsum(np.concatenate([slide[:, None], moved], axis=1), axis=1)[:, 1:]
    over = slides > scenario.drop_slide_mm
    dropped = over.any(axis=1)
    last = np.where(dropped, np.argmax(over, axis=1), count - 1)
    rows = np.arange(speed.size)
    held = np.where(np.arange(count)[None, :] <= last[:, None], speeds[:, 1:], speeds[rows, last + 1][:, None])
    bits = (held > scenario.slip_speed_mm_s).astype(np.uint64) << np.arange(count - 1, -1, -1, dtype=np.uint64)
    drop_ms = np.where(dropped, first_ms + last + 1.0, np.nan)
    return done, speeds[rows, last + 1], slides[rows, last], drop_ms, np.bitwise_or.reduce(bits, axis=1)


def _integrate(
    state: HoldState, rows: np.ndarray, inputs: tuple, lengths: np.ndarray, scenario: Scenario, first_ms: int
):
    """The sub-steps of ``rows``, state updated; returns each row's drop ms (NaN) and the sub-steps
    its first and its latest slide of the step began in (-1: none). Rows that slide through the
    step go at once (_cruise), rows that cannot start a slide in it are left as they are, the
    others go ms by ms (_loop)."""
    onset, ends = inputs
    count = onset.shape[1]
    speed, slide, sliding, history = state.speed[rows], state.slide[rows], state.sliding[rows], state.history[rows]
    drop_ms, began = np.full(rows.size, np.nan), np.full(rows.size, -1)
    first = began.copy()
    whole = (lengths == count) & (count <= WORD_BITS)
    quiet = whole & ~sliding & np.isnan(onset).all(axis=1)
    history[quiet] = shift_in(history[quiet], count)
    slow = ~quiet
    cruising = np.flatnonzero(whole & sliding)
    if cruising.size:
        done, v, x, dropped, readings = _cruise(speed[cruising], slide[cruising], ends[cruising], scenario, first_ms)
        ok = cruising[done]
        speed[ok], slide[ok], drop_ms[ok] = v[done], x[done], dropped[done]
        history[ok] = shift_in(history[ok], count)
        history[ok, 0] |= readings[done]
        slow[ok] = False
    rest = np.flatnonzero(slow)
    if rest.size:
        out = _loop(speed[rest], slide[rest], sliding[rest], history[rest], onset[rest], ends[rest], lengths[rest],
                    scenario, first_ms)  # fmt: skip
        speed[rest], slide[rest], sliding[rest], history[rest], drop_ms[rest], first[rest], began[rest] = out
    state.speed[rows], state.slide[rows], state.sliding[rows], state.history[rows] = speed, slide, sliding, history
    return drop_ms, first, began


def slide_substeps(state: HoldState, episodes: Episodes, scenario: Scenario, rows: np.ndarray, first_ms: int,
                   length_ms: np.ndarray) -> None:  # fmt: skip
    """The 1 ms sub-steps of one control step for ``rows`` (module hold.py, step 2)."""
    state.dropped_now[:] = False
    if rows.size == 0:
        return
    lengths = length_ms[rows]
    count = int(lengths.max())
    chosen, times, load, static, kinetic, grip = _inputs(state, episodes, rows, first_ms, count)
    onset = _onsets(state, chosen, rows, first_ms, load - static * (1.0 + SLIP_TOLERANCE))
    acceleration = GRAVITY_MM_S2 * (load - kinetic) / chosen.weight_gf[:, None]
    drop_ms, first, began = _integrate(state, rows, (onset, acceleration), lengths, scenario, first_ms)
    new = np.flatnonzero(began >= 0)
    if new.size:
        # the cause at the onset (the grip there by the ramp)
        at = times[began[new]] + onset[new, began[new]] * SENSOR_STEP_S
        held = ramp_value(
            state.grip[rows[new]], state.command[rows[new]], state.rate[rows[new]], at - first_ms * SENSOR_STEP_S
        )
        state.cause[rows[new]] = slide_cause(chosen, new, at + CAUSE_AFTER_S, held)
        earlier = state.slip_ms[rows[new]]
        state.slip_ms[rows[new]] = np.where(np.isnan(earlier), first_ms + first[new] + onset[new, first[new]], earlier)
    state.dropped_now[rows], state.drop_ms[rows] = ~np.isnan(drop_ms), drop_ms
