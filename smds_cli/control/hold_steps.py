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
from smds_cli.control.transport import STANDARD_GRAVITY

GRAVITY_MM_S2 = STANDARD_GRAVITY * 1000.0
SLIP_TOLERANCE = 1e-9  # L must pass 2 mu_s Fn by this share to start a slide: a grip that just holds (the
# oracle's, reactive's at lift-off) must not slide from a rounding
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
    results: dict

    @classmethod
    def start(cls, episodes: Episodes, grip: np.ndarray, command: np.ndarray, history: np.ndarray) -> HoldState:
        n = episodes.size
        zeros, nans = np.zeros(n), np.full(n, np.nan)
        crushed = np.where(grip > episodes.crush_gf, 0.0, np.nan)
        results = {name: np.full(n, np.nan) for name in RESULTS}
        results["dropped"], results["cause"] = np.zeros(n, bool), np.full(n, -1)
        return cls(np.arange(n), grip.astype(float), command.astype(float), zeros.copy(), zeros.copy(),
                   np.zeros(n, bool), history, nans.copy(), np.full(n, -1), zeros.copy(), grip.astype(float),
                   crushed, zeros.copy(), np.zeros(n, bool), nans.copy(), results)  # fmt: skip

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


def _advance_grip(state: HoldState, episodes: Episodes, rate: float, rows: np.ndarray, start_s: float, length_s):
    """The grip's ramp over ``length_s`` for ``rows`` of the state: its integral, peak, the first
    passing of the crush limit, the time held."""
    grip, command = state.grip[rows], state.command[rows]
    end = ramp_value(grip, command, rate, length_s)
    crush = episodes.crush_gf[state.index[rows]]
    passed = start_s + ramp_crossing(grip, end, rate, crush)
    state.crush_s[rows] = np.where(np.isnan(state.crush_s[rows]), passed, state.crush_s[rows])
    state.impulse[rows] += ramp_integral(grip, command, rate, length_s)
    state.peak[rows] = np.maximum(state.peak[rows], end)
    state.duration_s[rows] += length_s
    state.grip[rows] = end


def step_grip(
    state: HoldState, episodes: Episodes, rate: float, first_ms: int, length_ms: np.ndarray, quiet: np.ndarray
):
    """One control step's grip for every episode held (to its drop in the episodes dropped in it);
    the ``quiet`` ones, not sub-stepped, get the step's clear sensor readings."""
    length = np.where(state.dropped_now, state.drop_ms - first_ms, length_ms) * SENSOR_STEP_S
    _advance_grip(state, episodes, rate, np.arange(state.index.size), first_ms * SENSOR_STEP_S, length)
    if quiet.any():
        state.history[quiet] = shift_in(state.history[quiet], int(length_ms.max(initial=0)))


def finish_safe(state: HoldState, episodes: Episodes, rate: float, safe: np.ndarray, now_s: float, left_s: np.ndarray):
    """The rest of the hold, in closed form, for episodes that can no longer slide."""
    rows = np.flatnonzero(safe)
    if rows.size:
        _advance_grip(state, episodes, rate, rows, now_s, left_s[rows])


def _inputs(state: HoldState, episodes: Episodes, rows: np.ndarray, rate: float, first_ms: int, count: int):
    """At the ms boundaries of the step (rows x count + 1): the load, the static and kinetic
    capacities 2 mu Fn and the grip."""
    chosen = episodes.take(state.index[rows])
    times = (first_ms + np.arange(count + 1)) * SENSOR_STEP_S
    after = times[None, :] - first_ms * SENSOR_STEP_S
    grip = ramp_value(state.grip[rows][:, None], state.command[rows][:, None], rate, after)
    moments = np.broadcast_to(times, grip.shape)
    static = 2.0 * static_cof(chosen, moments) * grip
    return chosen, times, load_gf(chosen, moments), static, static * chosen.kinetic_ratio[:, None], grip


def _integrate(
    state: HoldState, rows: np.ndarray, inputs: tuple, lengths: np.ndarray, scenario: Scenario, first_ms: int
):
    """The sub-steps' loop over ``rows``, state updated; returns each row's drop ms (NaN) and the
    sub-steps its first and its latest slide of the step began in (-1: none)."""
    slips, acceleration = inputs
    count, dt = slips.shape[1], SENSOR_STEP_S
    speed, slide, sliding, history = state.speed[rows], state.slide[rows], state.sliding[rows], state.history[rows]
    alive, drop_ms, began = np.ones(rows.size, bool), np.full(rows.size, np.nan), np.full(rows.size, -1)
    first = began.copy()
    readings = np.zeros(rows.size, np.uint64)  # the step's readings as bits, the newest lowest (up to 64 ms)
    short, wide = bool((lengths < count).any()), count > WORD_BITS
    for j in range(count):
        if short:
            alive &= j < lengths
        begin = alive & ~sliding & slips[:, j]
        began[begin], sliding = j, sliding | begin
        first[begin & (first < 0)] = j
        a = acceleration[:, j]
        faster = speed + a * dt
        stop = sliding & (faster <= 0.0)
        moved = np.where(stop, speed**2 / (2.0 * np.maximum(-a, 1e-300)), (speed + faster) * (dt / 2.0))
        moving = sliding & alive
        slide = np.where(moving, slide + moved, slide)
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
    state.speed[rows], state.slide[rows], state.sliding[rows], state.history[rows] = speed, slide, sliding, history
    return drop_ms, first, began


def slide_substeps(state: HoldState, episodes: Episodes, scenario: Scenario, rate: float, rows: np.ndarray,
                   first_ms: int, length_ms: np.ndarray) -> None:  # fmt: skip
    """The 1 ms sub-steps of one control step for ``rows`` (module hold.py, step 2)."""
    state.dropped_now[:] = False
    if rows.size == 0:
        return
    lengths = length_ms[rows]
    count = int(lengths.max())
    chosen, times, load, static, kinetic, grip = _inputs(state, episodes, rows, rate, first_ms, count)
    # A slide starts in a ms whose start or end has L > 2 mu_s Fn; it moves with the ms's mean
    # acceleration (the trapezoid of its ends).
    slips = load > static * (1.0 + SLIP_TOLERANCE)
    acceleration = GRAVITY_MM_S2 * (load - kinetic) / chosen.weight_gf[:, None]
    inputs = (slips[:, :-1] | slips[:, 1:], (acceleration[:, :-1] + acceleration[:, 1:]) / 2.0)
    drop_ms, first, began = _integrate(state, rows, inputs, lengths, scenario, first_ms)
    new = np.flatnonzero(began >= 0)
    if new.size:
        # the cause where the slide showed: the sub-step's end, or its start if only there
        at = began[new] + slips[new, began[new] + 1]
        state.cause[rows[new]] = slide_cause(chosen, new, times[at], grip[new, at])
        earlier = state.slip_ms[rows[new]]
        state.slip_ms[rows[new]] = np.where(np.isnan(earlier), first_ms + first[new], earlier)
    state.dropped_now[rows], state.drop_ms[rows] = ~np.isnan(drop_ms), drop_ms
