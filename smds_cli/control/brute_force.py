"""The hold, brute force: one episode integrated every ms from lift-off to the end of the hold,
in plain Python from the model's equations, for checking the fast path (hold.py) and re-judging a
saved episode from its row of ``--episodes-out`` alone.

Each ms: the servo (at every control step) reads the slip sensor a latency old; the load, the
CoF and the grip are taken at the ms's start; a slide starts when L > 2 mu_s Fn, its speed grows
by g (L - 2 mu_k Fn) / W x 1 ms (a stop inside the ms at v^2 / 2|a|); the sensor reads the speed
at the ms's end; the grip moves toward the command by at most the actuator's rate x 1 ms.
``substeps`` divides each ms for the physics (the sensor still reads every ms), to show how the
verdicts depend on the step.

A load follower (``follows_load``) reads, at each control step, the tangential force (L, or
2 mu_k Fn while sliding) with the sensor's noise, 2 % + 2 gf of a standard normal draw: the draw
of its episode in its block's stream, ``SeedSequence(seed, spawn_key=(episode // 100, 2))``,
``standard_normal((steps, 100))[step, episode % 100]`` (as the benchmark draws them). While
the servo senses slip its command grows as any servo's; otherwise it is max(the lift-off
command, Ft_read / (2 cof_estimate) + margin) plus what the servo has added; ``margin(ft, fn)``
is its policy's, given by the caller (the brute force does not evaluate fuzzy systems).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

G_MM_S2 = 9806.65  # standard gravity in mm/s^2
MS = 0.001
BLOCK = 100  # episodes of one block of draws

# The row's columns the brute force reads (smds benchmark --episodes-out writes them all).
HOLD_COLUMNS = (
    "weight_gf", "cof", "kinetic_ratio", "crush_gf", "move_distance_m", "move_duration_s", "bump_gf",
    "bump_time_s", "bump_duration_s", "friction_loss_fraction", "friction_loss_time_s", "slip_latency_s",
    "hold_end_s", "hold_step_s", "grip_rate_gfs", "slip_speed_mm_s", "drop_slide_mm", "grip_limit_gf",
    "liftoff_grip_gf", "command_gf", "servo_gain_per_s", "sensed_before",
    "follows_load", "cof_estimate", "noise_relative", "noise_gf", "seed", "episode",
)  # fmt: skip


def _load(row: Mapping, t: float) -> float:
    """W (1 + a / g) + the bump, a from x = D (10 s^3 - 15 s^4 + 6 s^5), s = t / T."""
    distance, duration = row["move_distance_m"], row["move_duration_s"]
    s = t / duration
    a = distance / duration**2 * (60 * s - 180 * s**2 + 120 * s**3) if 0 <= s <= 1 else 0.0
    bump = row["bump_gf"] if row["bump_time_s"] <= t < row["bump_time_s"] + row["bump_duration_s"] else 0.0
    return row["weight_gf"] * (1 + a / (G_MM_S2 / 1000)) + bump


def _cof(row: Mapping, t: float) -> float:
    return row["cof"] * (1 - row["friction_loss_fraction"]) if t >= row["friction_loss_time_s"] else row["cof"]


def _physics(row: Mapping, state: dict, t: float, dt: float, grip: float) -> None:
    """One physics step of length ``dt`` from time ``t`` with ``grip`` (state updated in place)."""
    load, cof = _load(row, t), _cof(row, t)
    if not state["sliding"] and load > 2 * cof * grip * (1 + 1e-9):  # past rounding, as the fast path
        state["sliding"] = True
        if state["slip_s"] is None:
            state["slip_s"] = t
    if not state["sliding"]:
        return
    a = G_MM_S2 * (load - 2 * row["kinetic_ratio"] * cof * grip) / row["weight_gf"]
    faster = state["speed"] + a * dt
    if faster <= 0:
        state["slide"] += state["speed"] ** 2 / (2 * -a) if a < 0 else 0.0
        state["speed"], state["sliding"] = 0.0, False
    else:
        state["slide"] += (state["speed"] + faster) / 2 * dt
        state["speed"] = faster


def _reading_draws(row: Mapping, steps: int) -> list[float]:
    """The episode's standard normal draws of the load reading at each control step."""
    episode = int(row["episode"])
    sequence = np.random.SeedSequence(int(row["seed"]), spawn_key=(episode // BLOCK, 2))
    draws = np.random.Generator(np.random.PCG64(sequence)).standard_normal((steps, BLOCK))
    return [float(z) for z in draws[:, episode % BLOCK]]


def _followed(row: Mapping, t: float, grip: float, sliding: bool, z: float, margin: Callable, floor: float):
    """A load follower's feed-forward at ``t``: the tangential force read, the slip grip estimated
    from it, plus the margin there; never below ``floor``."""
    carried = 2 * row["kinetic_ratio"] * _cof(row, t) * grip if sliding else _load(row, t)
    read = max(carried + (row["noise_relative"] * carried + row["noise_gf"]) * z, 0.0)
    if not row["cof_estimate"] > 0:
        return floor
    estimate = read / (2 * row["cof_estimate"])
    if not estimate > 0:
        return floor
    return max(floor, estimate + float(margin(read, estimate)))


def judge_hold(row: Mapping, substeps: int = 1, margin: Callable | None = None) -> dict:
    """The hold of one episode from its row (HOLD_COLUMNS): dropped and when, the slide, when the
    first slide began, and the grip's peak (times in s after lift-off). A load follower's row
    needs its policy's ``margin(ft_gf, fn_gf)``."""
    step_ms = round(row["hold_step_s"] / MS)
    end_ms, lag_ms = math.ceil(round(row["hold_end_s"] / MS, 6)), round(row["slip_latency_s"] / MS)
    gain = row["servo_gain_per_s"]
    grip, command, peak = row["liftoff_grip_gf"], row["command_gf"], row["liftoff_grip_gf"]
    follows, floor, added = bool(row["follows_load"]), row["command_gf"], 0.0
    if follows and margin is None:
        raise ValueError("a load follower's row needs its policy's margin to be judged")
    draws, fed = (_reading_draws(row, -(-end_ms // step_ms)) if follows else []), floor
    state = {"sliding": False, "speed": 0.0, "slide": 0.0, "slip_s": None}
    readings = [bool(row["sensed_before"])]  # readings[m]: the reading at m ms; before lift-off, the lift's
    for m in range(end_ms):
        if m % step_ms == 0 and (gain == gain or follows):  # a servo (its gain is not NaN) or a follower
            sensed = gain == gain and (readings[m - lag_ms] if m - lag_ms >= 1 else bool(row["sensed_before"]))
            if sensed:
                command = min(command * math.exp(gain * step_ms * MS), row["grip_limit_gf"])
                added = command - fed if follows else added
            elif follows:
                assert margin is not None  # checked above for a follower
                fed = _followed(row, m * MS, grip, bool(state["sliding"]), draws[m // step_ms], margin, floor)
                command = min(fed + added, row["grip_limit_gf"])
        for part in range(substeps):
            moved = min(abs(command - grip), row["grip_rate_gfs"] * MS * part / substeps)
            _physics(row, state, (m + part / substeps) * MS, MS / substeps, grip + math.copysign(moved, command - grip))
            if state["slide"] > row["drop_slide_mm"]:
                return {
                    "dropped": True,
                    "drop_s": (m + 1) * MS,
                    "slide_mm": state["slide"],
                    "slip_s": state["slip_s"],
                    "peak_grip_gf": peak,
                }
        readings.append(state["speed"] > row["slip_speed_mm_s"])
        grip += max(-row["grip_rate_gfs"] * MS, min(row["grip_rate_gfs"] * MS, command - grip))
        peak = max(peak, grip)
    return {
        "dropped": False,
        "drop_s": None,
        "slide_mm": state["slide"],
        "slip_s": state["slip_s"],
        "peak_grip_gf": peak,
    }
