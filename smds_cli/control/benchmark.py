"""``smds benchmark``: safety-margin controllers on the same randomised lifting tasks, with their
drop and crush rates.

1. Draw the episodes (objects, disturbances; episodes.py) in units of UNIT_EPISODES.
2. Run every controller on every unit (simulation.py), in worker processes when asked; each
   episode's randomness is its own, so the split changes no number.
3. Tally per episode: dropped if the object is never lifted or the held grip is below the least
   grip that holds, 2 mu(t) Fn < W (1 + a(t) / g) at some instant; crushed if the grip ever
   exceeds the crush limit; infeasible if no constant grip within the hand's limit avoids both.
4. Summarise per controller and per CoF band; every rate is over the feasible episodes.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.control.controllers import Controller
from smds_cli.control.episodes import Episodes, draw_episodes, feasible, required_grip_gf
from smds_cli.control.lifting import PAPER_COFS
from smds_cli.control.scenarios import Scenario
from smds_cli.control.simulation import Outcome, simulate
from smds_cli.errors import InputDataError
from smds_cli.user_tables import read_csv_table
from smds_cli.workers import default_workers, map_in_order

UNIT_EPISODES = 20_000  # episodes a worker runs at once, every controller on the same objects
PARALLEL_FROM = 40_000  # controller-episodes; below this, worker processes cost more than they save
DEFAULT_EPISODES = 20_000
TRADEOFF_MARGINS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0)  # smds plot benchmark's curve

DRAWN_COLUMNS = ["weight_gf", "cof", "crush_gf", "move_distance_m", "move_duration_s"]
DRAWN_COLUMNS += ["cof_drop_fraction", "cof_drop_time_s"]
OBJECT_COLUMNS = DRAWN_COLUMNS + ["required_grip_gf", "feasible"]
OUTCOME_COLUMNS = ["lifted", "liftoff_s", "steps", "liftoff_grip_gf", "held_grip_gf", "max_grip_gf"]
EPISODE_COLUMNS = ["controller", "episode"] + OBJECT_COLUMNS + OUTCOME_COLUMNS + ["excess_pct", "dropped", "crushed"]
SUMMARY_COLUMNS = ["controller", "episodes", "success_rate", "drop_rate", "crush_rate", "infeasible"]
SUMMARY_COLUMNS += ["mean_excess_pct", "p95_excess_pct", "mean_liftoff_s", "mean_steps"]
BAND_CENTRES = tuple(sorted(PAPER_COFS))  # the paper's five CoFs


@dataclass(frozen=True)
class BenchmarkResult:
    """A benchmark run: its scenario and seed, ``episodes`` (one row per controller and episode,
    EPISODE_COLUMNS), ``summary`` (one row per controller, SUMMARY_COLUMNS) and ``bands`` (the
    same per CoF band, a ``cof_band`` column after ``controller``)."""

    scenario: Scenario
    seed: int
    episodes: pd.DataFrame
    summary: pd.DataFrame
    bands: pd.DataFrame


def cof_band(cof: np.ndarray) -> np.ndarray:
    """The nearest of the paper's five CoFs on a log scale: the bands meet at geometric means."""
    centres = np.asarray(BAND_CENTRES)
    edges = np.sqrt(centres[:-1] * centres[1:])
    return centres[np.searchsorted(edges, np.asarray(cof), side="right")]


def episode_table(label: str, episodes: Episodes, scenario: Scenario, outcome: Outcome) -> pd.DataFrame:
    """One controller's episodes as rows (EPISODE_COLUMNS), with the drop and crush verdicts."""
    required = required_grip_gf(episodes, scenario)
    held = outcome.held_grip_gf
    table = {
        "controller": label,
        "episode": episodes.number,
        **{name: getattr(episodes, name) for name in DRAWN_COLUMNS},
        "required_grip_gf": required,
        "feasible": feasible(episodes, scenario),
        **{name: getattr(outcome, name) for name in OUTCOME_COLUMNS},
        "excess_pct": (held - required) / required * 100.0,
        "dropped": ~outcome.lifted | ~(held >= required),
        "crushed": outcome.max_grip_gf > episodes.crush_gf,
    }
    return pd.DataFrame(table, columns=EPISODE_COLUMNS)


def _run_unit(unit: tuple[Sequence[Controller], Scenario, int, int, int]) -> list:
    controllers, scenario, seed, start, stop = unit
    episodes = draw_episodes(scenario, seed, start, stop)
    return [episode_table(c.label, episodes, scenario, simulate(c, episodes, scenario)) for c in controllers]


def default_jobs(work: int) -> int:
    """Worker processes for ``work`` controller-episodes: up to one per core (at most 4) for large
    runs where fork exists, else one."""
    return default_workers(work, PARALLEL_FROM)


def _run_units(
    controllers: Sequence[Controller], scenario: Scenario, seed: int, n: int, jobs: int, progress
) -> list[list[pd.DataFrame]]:
    starts = list(range(0, n, UNIT_EPISODES))
    stops = [min(s + UNIT_EPISODES, n) for s in starts]
    units = [(controllers, scenario, seed, start, stop) for start, stop in zip(starts, stops)]
    tables = []
    for unit in map_in_order(_run_unit, units, jobs):
        tables.append(unit)
        if progress is not None:
            progress(len(tables), len(starts))
    return tables


def _tally(group: pd.DataFrame) -> pd.Series:
    ok = group[group["feasible"]]
    lifted = ok[ok["lifted"]]
    rate = (lambda flags: float(flags.mean())) if len(ok) else (lambda flags: float("nan"))
    return pd.Series(
        {
            "episodes": len(group),
            "success_rate": rate(~ok["dropped"] & ~ok["crushed"]),
            "drop_rate": rate(ok["dropped"]),
            "crush_rate": rate(ok["crushed"]),
            "infeasible": int((~group["feasible"]).sum()),
            "mean_excess_pct": lifted["excess_pct"].mean(),
            "p95_excess_pct": lifted["excess_pct"].quantile(0.95) if len(lifted) else float("nan"),
            "mean_liftoff_s": lifted["liftoff_s"].mean(),
            "mean_steps": lifted["steps"].mean(),
        }
    )


def summarise(episodes: pd.DataFrame, by_band: bool = False) -> pd.DataFrame:
    """Per controller (in first-seen order), or per controller and CoF band: SUMMARY_COLUMNS.

    Rates are over the feasible episodes; excess grip, lift-off time and steps over the
    feasible ones the controller lifted.
    """
    keys = ["controller", "cof_band"] if by_band else ["controller"]
    frame = episodes.assign(cof_band=cof_band(episodes["cof"].to_numpy(float))) if by_band else episodes
    order = {label: k for k, label in enumerate(dict.fromkeys(episodes["controller"]))}
    groups = [
        (key if isinstance(key, tuple) else (key,), _tally(group)) for key, group in frame.groupby(keys, sort=False)
    ]
    groups.sort(key=lambda item: (order[item[0][0]], *item[0][1:]))
    rows = [{**dict(zip(keys, key)), **tally.to_dict()} for key, tally in groups]
    columns = SUMMARY_COLUMNS[:1] + keys[1:] + SUMMARY_COLUMNS[1:]
    table = pd.DataFrame(rows, columns=columns)
    return table.astype({"episodes": int, "infeasible": int})


def read_episode_table(path: str | os.PathLike) -> pd.DataFrame:
    """An episodes CSV written by ``smds benchmark --episodes-out``, checked."""
    table = read_csv_table(path, InputDataError, ("controller",))
    missing = [c for c in EPISODE_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(f"{path}: missing column(s) {', '.join(missing)} (expected smds benchmark --episodes-out)")
    for column in ("feasible", "lifted", "dropped", "crushed"):
        if table[column].dtype != bool:
            raise InputDataError(f"{path}: column {column}: expected True or False in every row")
    for column in ("cof", "excess_pct", "liftoff_s", "steps"):
        if not pd.api.types.is_numeric_dtype(table[column]):
            raise InputDataError(f"{path}: column {column}: expected numbers")
    return table


def run_benchmark(
    controllers: Sequence[Controller],
    scenario: Scenario,
    episodes: int = DEFAULT_EPISODES,
    seed: int = 1,
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> BenchmarkResult:
    """Every controller on the same ``episodes`` episodes of ``scenario`` (see the module's steps).

    Deterministic for a ``seed`` whatever ``jobs`` (worker processes; default: default_jobs).
    ``progress`` is called with (units done, units).
    """
    if episodes < 1:
        raise InputDataError(f"episodes must be at least 1, but got {episodes}")
    if not controllers:
        raise InputDataError("expected at least one controller")
    jobs = default_jobs(episodes * len(controllers)) if jobs is None else jobs
    units = _run_units(controllers, scenario, seed, episodes, jobs, progress)
    table = pd.concat([units[u][c] for c in range(len(controllers)) for u in range(len(units))], ignore_index=True)
    return BenchmarkResult(scenario, seed, table, summarise(table), summarise(table, by_band=True))
