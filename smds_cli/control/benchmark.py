"""``smds benchmark``: grip controllers on the same randomised lifting tasks, with their drop and
crush rates, what their grip costs, and how they differ on the same episodes.

1. Draw the episodes (objects, disturbances; episodes.py) in units of work (at most
   UNIT_EPISODES, fewer for long holds so that a unit's hold grid stays within GRID_CELLS).
2. Run every controller on every unit (simulation.py), in worker processes when asked; each
   episode's randomness is its own, so the split changes no number.
3. Count each unit's episodes (tallies.py) as it comes: only the counts stay in memory, and the
   episodes' rows only when they are asked for (at most MAX_KEPT_ROWS).
4. Tabulate per controller, against the reference, by cause of failure and per group of
   episodes; every rate is over the feasible episodes, with its 95 % Wilson interval.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.control.controllers import (
    DEFAULT_CONTROLLERS,
    Controller,
    Oracle,
    Reactive,
    controller_sources,
    parse_controller,
    parse_controllers,
)
from smds_cli.control.defaults import DEFAULT_EPISODES, DEFAULT_REFERENCE, MAX_EPISODES
from smds_cli.control.episode_table import episode_table
from smds_cli.control.episodes import draw_episodes
from smds_cli.control.scenarios import (
    DEFAULT_SCENARIO,
    SCENARIO_NAMES,
    SENSOR_STEP_S,
    Scenario,
    load_scenario,
    override,
    scenario_record,
)
from smds_cli.control.simulation import follows_load, simulate_all
from smds_cli.control.tallies import cause_table, group_table, merge, paired_table, summary_table, tally
from smds_cli.errors import InputDataError
from smds_cli.workers import default_workers, map_in_order

UNIT_EPISODES = 20_000  # episodes a worker runs at once, every controller on the same objects
GRID_CELLS = 6_000_000  # episodes x hold control steps of a unit's hold grid (two float arrays of it)
PARALLEL_FROM = 40_000  # controller-episodes; below this, worker processes cost more than they save
MAX_KEPT_ROWS = 2_000_000  # controller-episodes whose rows are kept (--episodes-out, plot): about 1 GB
TRADEOFF_MARGINS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0)  # smds plot benchmark's curve


@dataclass(frozen=True)
class BenchmarkResult:
    """A benchmark run: its scenario, seed and reference controller; ``summary`` (one row per
    controller, tallies.SUMMARY_COLUMNS), ``paired`` (against the reference), ``causes`` (failures
    by cause), ``groups`` (per group of episodes, tallies.GROUP_COLUMNS) and, when kept,
    ``episodes`` (one row per controller and episode, episode_table.EPISODE_COLUMNS)."""

    scenario: Scenario
    seed: int
    reference: str
    summary: pd.DataFrame
    paired: pd.DataFrame
    causes: pd.DataFrame
    groups: pd.DataFrame
    episodes: pd.DataFrame | None

    @property
    def bands(self) -> pd.DataFrame:
        """The groups by CoF band, with the band's centre in a column ``cof_band``."""
        rows = self.groups[self.groups["grouping"] == "cof_band"]
        rows = rows.assign(cof_band=rows["low"]).drop(columns=["grouping", "group", "low", "high"])
        return rows[["controller", "cof_band", *[c for c in rows.columns if c not in ("controller", "cof_band")]]]


def _servo(controller: Controller) -> tuple[float | None, bool, bool]:
    """The servo's gain (None: none), whether the lift's slip is still sensed, whether it follows
    the load: the episode table's hand columns."""
    if isinstance(controller, Oracle) or controller.servo is None:
        return None, False, False
    return controller.servo.gain_per_s, isinstance(controller, Reactive), follows_load(controller)


def _run_unit(unit: tuple[Sequence[Controller], Scenario, int, int, int, str | None, bool]):
    controllers, scenario, seed, start, stop, reference, keep = unit
    episodes = draw_episodes(scenario, seed, start, stop)
    outcomes, required = simulate_all(controllers, episodes, scenario)
    tables = [
        episode_table(c.label, episodes, scenario, required, outcome, *_servo(c))
        for c, outcome in zip(controllers, outcomes)
    ]
    table = pd.concat(tables, ignore_index=True)
    return tally(table, reference), (table if keep else None)


def unit_size(scenario: Scenario) -> int:
    """Episodes per unit: UNIT_EPISODES, or fewer when the hold has many control steps."""
    longest_ms = (scenario.move_duration_s.high + scenario.hold_s) / SENSOR_STEP_S + 1
    steps = longest_ms / (scenario.hold_step_s / SENSOR_STEP_S) + 1
    return int(max(1, min(UNIT_EPISODES, GRID_CELLS // steps)))


def default_jobs(work: int) -> int:
    """Worker processes for ``work`` controller-episodes: up to one per core (at most 4) for large
    runs where fork exists, else one."""
    return default_workers(work, PARALLEL_FROM)


def check_run(controllers: Sequence[Controller], episodes: int, keep_episodes: bool, reference: str | None) -> None:
    """The run's size and reference, checked before any work (the limits are stated above)."""
    if not controllers:
        raise InputDataError("expected at least one controller")
    if not 1 <= episodes <= MAX_EPISODES:
        raise InputDataError(f"episodes: expected 1 to {MAX_EPISODES:,} (one run's counts), but got {episodes:,}")
    rows = episodes * len(controllers)
    if keep_episodes and rows > MAX_KEPT_ROWS:
        raise InputDataError(
            f"episodes: {episodes:,} x {len(controllers)} controllers make {rows:,} rows to keep, more than "
            f"{MAX_KEPT_ROWS:,}; run fewer episodes, or without the episodes' rows"
        )
    labels = [c.label for c in controllers]
    if reference is not None and reference not in labels:
        raise InputDataError(f"reference {reference!r}: expected one of the controllers ({', '.join(labels)})")


def run_benchmark(
    controllers: Sequence[Controller],
    scenario: Scenario,
    episodes: int = DEFAULT_EPISODES,
    seed: int = 1,
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    reference: str | None = None,
    keep_episodes: bool = True,
) -> BenchmarkResult:
    """Every controller on the same ``episodes`` episodes of ``scenario`` (see the module's steps).

    Deterministic for a ``seed`` whatever ``jobs`` (worker processes; default: default_jobs).
    ``reference`` (a controller's label; default the first) is the one the others are paired
    with. ``progress`` is called with (units done, units).
    """
    check_run(controllers, episodes, keep_episodes, reference)
    reference = controllers[0].label if reference is None else reference
    jobs = default_jobs(episodes * len(controllers)) if jobs is None else jobs
    size = unit_size(scenario)
    starts = range(0, episodes, size)
    units = [(controllers, scenario, seed, s, min(s + size, episodes), reference, keep_episodes) for s in starts]
    counts, kept = [], []
    for done, (counted, table) in enumerate(map_in_order(_run_unit, units, jobs), start=1):
        counts.append(counted)
        if table is not None:
            kept.append(table)
        if progress is not None:
            progress(done, len(units))
    merged = merge(counts)
    rows = None
    if kept:  # controller by controller (in the given order), each in episode order
        rows = pd.concat(kept, ignore_index=True)
        order = rows["controller"].map({c.label: k for k, c in enumerate(controllers)}).to_numpy()
        rows = rows.iloc[np.lexsort((rows["episode"].to_numpy(), order))].reset_index(drop=True)
    return result_of(scenario, seed, reference, merged, rows)


def result_of(scenario: Scenario, seed: int, reference: str, counts: pd.DataFrame, rows) -> BenchmarkResult:
    """The tables of a run's merged counts."""
    summary = summary_table(counts)
    return BenchmarkResult(scenario, seed, reference, summary, paired_table(counts, reference), cause_table(counts),
                           group_table(counts), rows)  # fmt: skip


def summarise_episodes(table: pd.DataFrame, reference: str | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The summary and the groups of saved episode rows (a file from --episodes-out)."""
    counts = tally(table, reference)
    return summary_table(counts), group_table(counts)


@dataclass(frozen=True)
class BenchmarkPlan:
    """A benchmark ready to run: its controllers (the reference among them), scenario and size,
    and the files it reads (which no output may replace)."""

    controllers: tuple[Controller, ...]
    scenario: Scenario
    episodes: int
    seed: int
    reference: str
    inputs: tuple[Path, ...]

    def run(self, jobs: int | None = None, progress=None, keep_episodes: bool = True) -> BenchmarkResult:
        return run_benchmark(self.controllers, self.scenario, self.episodes, self.seed, jobs, progress,
                             self.reference, keep_episodes)  # fmt: skip


def plan_benchmark(
    controllers: str = DEFAULT_CONTROLLERS,
    scenario: str = DEFAULT_SCENARIO,
    episodes: int = DEFAULT_EPISODES,
    seed: int = 1,
    reference: str = DEFAULT_REFERENCE,
    output: str | None = None,
    step_s: float | None = None,
) -> BenchmarkPlan:
    """The controllers (a comma list of controllers.CONTROLLER_FORMS; ``output`` names every
    SMDS's margin output), the scenario (a name or a file; ``step_s`` replaces its lift step) and
    the reference, parsed and checked. A reference not in the list is run first."""
    task = load_scenario(scenario)
    if step_s is not None:
        task = override(task, "step_s", step_s=step_s)
    chosen = parse_controllers(controllers, output)
    labels = [c.label for c in chosen]
    if reference.strip() not in labels:
        chosen.insert(0, parse_controller(reference, output))
    check_run(chosen, episodes, False, None)
    given = Path(scenario)
    inputs = ([given] if scenario not in SCENARIO_NAMES and given.exists() else []) + controller_sources(chosen)
    return BenchmarkPlan(tuple(chosen), task, episodes, seed, reference.strip(), tuple(inputs))


def benchmark_record(result: BenchmarkResult) -> dict:
    """The run as JSON-ready data: the scenario in its file's form, the seed, the reference and
    every table."""
    return {
        "scenario": scenario_record(result.scenario),
        "seed": result.seed,
        "reference": result.reference,
        "summary": result.summary,
        "paired": result.paired,
        "causes": result.causes,
        "groups": result.groups,
    }
