"""One controller on many episodes: the lift (grasping.py), then the hold (hold.py), and what
became of each episode: lifted or not, dropped or crushed, why and when, and what grip it cost.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from smds_cli.control.controllers import Controller, MarginController, MarginPolicy, Oracle, Reactive
from smds_cli.control.episodes import Episodes
from smds_cli.control.grasping import Liftoff, margin_liftoff, oracle_liftoff, reactive_liftoff, run_loop
from smds_cli.control.hold import HoldOutcome, HoldPlan, hold_grid, run_hold
from smds_cli.control.loads import CAUSES, required_grip_gf
from smds_cli.control.scenarios import Scenario

TRACE_COLUMNS = ["episode", "step", "time_s", "ft_gf", "fn_gf", "sm_gf"]
NO_FAILURE = "none"


@dataclass(frozen=True)
class Outcome:
    """What a controller did in each episode. The lift: ``lifted``, ``liftoff_s`` and ``steps``,
    the grip at lift-off and the hold's first command. The hold: the mean grip held, the slide
    (mm) and when it began. The whole episode: the largest grip and the grip's time integral
    (gf s); ``dropped`` (never lifted counts as dropped), ``crushed``, the first failure's
    ``cause`` (loads.CAUSES, or "none") and time; the CoF estimated at lift-off (a margin
    policy's). Times from the grasp's start; missing: NaN."""

    lifted: np.ndarray
    liftoff_s: np.ndarray
    steps: np.ndarray
    liftoff_grip_gf: np.ndarray
    command_gf: np.ndarray
    cof_estimate: np.ndarray
    held_grip_gf: np.ndarray
    slide_mm: np.ndarray
    slip_s: np.ndarray
    peak_grip_gf: np.ndarray
    grip_impulse_gfs: np.ndarray
    dropped: np.ndarray
    crushed: np.ndarray
    cause: np.ndarray
    failure_s: np.ndarray


def _spread(values: np.ndarray, where: np.ndarray, size: int, fill: object = np.nan) -> np.ndarray:
    """Values of the lifted episodes put back among all (``fill`` for the others)."""
    out = np.full(size, fill, dtype=np.asarray(values).dtype)
    out[where] = values
    return out


def _failure(lift: Liftoff, drop_s: np.ndarray, drop_cause: np.ndarray, crush_s: np.ndarray):
    """The first failure's cause and time: never lifted (when the hand gave up), crushed, or the
    cause of the slide that dropped the object, whichever came first."""
    drop_at = np.where(lift.lifted, drop_s, lift.end_s)
    drop_code = np.where(lift.lifted, drop_cause, CAUSES.index("never_lifted"))
    crush_first = ~np.isnan(crush_s) & ~(drop_at < crush_s)
    code = np.where(crush_first, CAUSES.index("crushed"), np.where(np.isnan(drop_at), -1, drop_code))
    names = np.array([*CAUSES, NO_FAILURE], dtype=object)
    return names[code], np.where(crush_first, crush_s, drop_at)


def combine(lift: Liftoff, hold: HoldOutcome, crush_gf: np.ndarray) -> Outcome:
    """The lift and the hold (of the lifted episodes) as one Outcome."""
    n, up = lift.lifted.size, lift.lifted
    start = lift.liftoff_s[up]
    slip_s, hold_drop = _spread(start + hold.slip_s, up, n), _spread(start + hold.drop_s, up, n)
    hold_crush = _spread(start + hold.crush_s, up, n)
    crush_s = np.where(np.isnan(lift.crush_s), hold_crush, lift.crush_s)
    cause, failure_s = _failure(lift, hold_drop, _spread(hold.cause, up, n, -1), crush_s)
    peak = np.fmax(lift.peak_grip_gf, _spread(hold.peak_grip_gf, up, n))
    impulse = lift.impulse_gfs + _spread(hold.impulse_gfs, up, n, 0.0)
    return Outcome(
        lifted=up,
        liftoff_s=lift.liftoff_s,
        steps=lift.steps,
        liftoff_grip_gf=lift.liftoff_grip_gf,
        command_gf=lift.command_gf,
        cof_estimate=lift.cof_estimate,
        held_grip_gf=_spread(hold.mean_grip_gf, up, n),
        slide_mm=_spread(hold.slide_mm, up, n),
        slip_s=slip_s,
        peak_grip_gf=peak,
        grip_impulse_gfs=impulse,
        dropped=~up | _spread(hold.dropped, up, n, False),
        crushed=peak > crush_gf,
        cause=cause,
        failure_s=failure_s,
    )


def _liftoff(controller: Controller, episodes: Episodes, scenario: Scenario, required: np.ndarray, cache: dict):
    if isinstance(controller, Oracle):
        return oracle_liftoff(episodes, scenario, required)
    if isinstance(controller, Reactive):
        return reactive_liftoff(controller, episodes, scenario)
    key = (type(controller.policy).__name__, controller.policy.label, getattr(controller.policy, "output", None))
    if key not in cache:
        cache[key] = margin_liftoff(controller.policy, episodes, scenario)
    return cache[key]


def follows_load(controller: Controller) -> bool:
    return isinstance(controller, MarginController) and controller.follows_load


def hold_plan(controller: Controller, lift: Liftoff, scenario: Scenario) -> HoldPlan:
    """What the hold starts from for the lifted episodes, the servo it runs, and for a load
    follower its policy and the CoF estimated at lift-off."""
    up = lift.lifted
    servo = None if isinstance(controller, Oracle) else controller.servo
    gain = None if servo is None else servo.gain_per_s
    sensed = isinstance(controller, Reactive)
    policy = controller.policy if isinstance(controller, MarginController) and controller.follows_load else None
    return HoldPlan.of(lift.liftoff_grip_gf[up], lift.command_gf[up], gain, sensed, scenario.grip_rate_gfs,
                       lift.cof_estimate[up], policy)  # fmt: skip


def _split(hold: HoldOutcome, counts: list[int]) -> list[HoldOutcome]:
    edges = np.cumsum([0, *counts])
    return [HoldOutcome(*(getattr(hold, f.name)[a:b] for f in fields(HoldOutcome))) for a, b in zip(edges, edges[1:])]


def simulate_all(controllers: Sequence[Controller], episodes: Episodes, scenario: Scenario) -> tuple[list, np.ndarray]:
    """What every controller does in every one of ``episodes``, and the least holding grip: each
    controller's lift (the paper loop's once per margin policy: paper and hybrid:paper lift
    alike), then every controller's hold in one loop (their episodes side by side), so that the
    hold's work per control step is shared."""
    readings = any(follows_load(c) for c in controllers)
    required, grid = required_grip_gf(episodes, scenario), hold_grid(episodes, scenario, readings)
    cache: dict = {}
    lifts = [_liftoff(c, episodes, scenario, required, cache) for c in controllers]
    ups = [np.flatnonzero(lift.lifted) for lift in lifts]
    index = np.concatenate(ups) if ups else np.zeros(0, int)
    plan = HoldPlan.join([hold_plan(c, lift, scenario) for c, lift in zip(controllers, lifts)])
    hold = run_hold(episodes.take(index), scenario, plan, grid, index)
    holds = _split(hold, [up.size for up in ups])
    return [combine(lift, part, episodes.crush_gf) for lift, part in zip(lifts, holds)], required


def simulate(controller: Controller, episodes: Episodes, scenario: Scenario) -> Outcome:
    """What ``controller`` does in every one of ``episodes``."""
    return simulate_all([controller], episodes, scenario)[0][0]


def grasp_trace(policy: MarginPolicy | MarginController, episodes: Episodes, scenario: Scenario) -> pd.DataFrame:
    """Every step of the lift's loop as the hand saw it (columns TRACE_COLUMNS; Table 6's layout):
    the readings Ft and Fn and the margin the policy added."""
    trace: list = []
    run_loop(policy.policy if isinstance(policy, MarginController) else policy, episodes, scenario, trace)
    frames = [
        pd.DataFrame(dict(zip(TRACE_COLUMNS, (number, step, round(time_s, 10), ft, fn, sm))))
        for number, step, time_s, ft, fn, sm in trace
    ]
    table = pd.DataFrame(columns=TRACE_COLUMNS) if not frames else pd.concat(frames, ignore_index=True)
    return table.sort_values(["episode", "step"], kind="stable").reset_index(drop=True)
