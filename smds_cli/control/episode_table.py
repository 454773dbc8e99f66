"""One row per controller and episode (``smds benchmark --episodes-out``): everything needed to
re-judge the episode from its row alone (brute_force.judge_hold reads the hold's part), and the
reader that checks a saved file before anything is drawn or counted from it.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pandas as pd

from smds_cli.control.episodes import Episodes, hold_end_s
from smds_cli.control.loads import CAUSES, feasible
from smds_cli.control.scenarios import Scenario
from smds_cli.control.simulation import NO_FAILURE, Outcome
from smds_cli.errors import InputDataError
from smds_cli.user_tables import read_csv_table

OBJECT_COLUMNS = ["weight_gf", "cof", "kinetic_ratio", "crush_gf", "fragile"]
TASK_COLUMNS = ["move_distance_m", "move_duration_s", "peak_acceleration_g", "bump_gf", "bump_time_s"]
TASK_COLUMNS += ["bump_duration_s", "friction_loss_fraction", "friction_loss_time_s"]
HAND_COLUMNS = ["slip_latency_s", "hold_end_s", "hold_step_s", "grip_rate_gfs", "slip_speed_mm_s"]
HAND_COLUMNS += ["drop_slide_mm", "grip_limit_gf", "noise_relative", "noise_gf", "servo_gain_per_s", "sensed_before"]
HAND_COLUMNS += ["follows_load", "seed"]
DERIVED_COLUMNS = ["slip_grip_gf", "required_grip_gf", "feasible"]
OUTCOME_COLUMNS = ["lifted", "liftoff_s", "steps", "liftoff_grip_gf", "command_gf", "cof_estimate", "held_grip_gf"]
OUTCOME_COLUMNS += ["peak_grip_gf"]
OUTCOME_COLUMNS += ["grip_impulse_gfs", "margin_pct", "excess_pct", "slide_mm", "slip_s", "dropped", "crushed"]
OUTCOME_COLUMNS += ["cause", "failure_s"]
EPISODE_COLUMNS = ["controller", "episode", *OBJECT_COLUMNS, *TASK_COLUMNS, *HAND_COLUMNS, *DERIVED_COLUMNS]
EPISODE_COLUMNS += OUTCOME_COLUMNS
FLAG_COLUMNS = ("fragile", "sensed_before", "follows_load", "feasible", "lifted", "dropped", "crushed")
TEXT_COLUMNS = ("controller", "cause")
MAX_MAGNITUDE = 1e9  # no saved number is larger (forces are within 1e7 gf, times within an hour)
MAX_FILE_BYTES = 4_000_000_000  # an episodes file is read whole: about 10 million rows


def episode_table(label: str, episodes: Episodes, scenario: Scenario, required: np.ndarray, outcome: Outcome,
                  servo_gain: float | None, sensed_before: bool,
                  follows_load: bool = False) -> pd.DataFrame:  # fmt: skip
    """One controller's episodes as rows (EPISODE_COLUMNS)."""
    slip = episodes.slip_grip_gf
    held = outcome.held_grip_gf
    columns = {name: getattr(episodes, name) for name in OBJECT_COLUMNS + TASK_COLUMNS + ["slip_latency_s"]}
    constants = {name: getattr(scenario, name) for name in HAND_COLUMNS[2:9]}
    table = {
        "controller": label,
        "episode": episodes.number,
        **columns,
        "hold_end_s": hold_end_s(episodes, scenario),
        **constants,
        "servo_gain_per_s": math.nan if servo_gain is None else servo_gain,
        "sensed_before": sensed_before,
        "follows_load": follows_load,
        "seed": episodes.seed,
        "slip_grip_gf": slip,
        "required_grip_gf": required,
        "feasible": feasible(episodes, scenario, required),
        **{name: getattr(outcome, name) for name in OUTCOME_COLUMNS if hasattr(outcome, name)},
        "margin_pct": (held - slip) / slip * 100.0,
        "excess_pct": (held - required) / required * 100.0,
    }
    return pd.DataFrame(table, columns=EPISODE_COLUMNS)


def _check_numbers(table: pd.DataFrame, path) -> None:
    """Every number finite (or missing) and within MAX_MAGNITUDE, naming the first that is not."""
    for column in EPISODE_COLUMNS:
        if column in FLAG_COLUMNS + TEXT_COLUMNS:
            continue
        values = table[column]
        if not pd.api.types.is_numeric_dtype(values):
            bad = pd.to_numeric(values, errors="coerce").isna() & values.notna()
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise InputDataError(
                f"{path}: row {row + 2}, column {column}: expected a number, but got {values.iloc[row]!r}"
            )
        numbers = values.to_numpy(float)
        bad = np.isinf(numbers) | (np.abs(np.nan_to_num(numbers)) > MAX_MAGNITUDE)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise InputDataError(
                f"{path}: row {row + 2}, column {column}: expected a number within +-{MAX_MAGNITUDE:g}, "
                f"but got {numbers[row]:g}"
            )


def _check_meaning(table: pd.DataFrame, path) -> None:
    """The values a figure or a tally relies on: CoFs in (0, 2], known causes, named controllers."""
    cof = table["cof"].to_numpy(float)
    bad = ~((cof > 0) & (cof <= 2))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise InputDataError(f"{path}: row {row + 2}, column cof: expected a CoF in (0, 2], but got {cof[row]:g}")
    known = {*CAUSES, NO_FAILURE}
    unknown = ~table["cause"].isin(known)
    if unknown.any():
        row = int(np.flatnonzero(unknown.to_numpy())[0])
        raise InputDataError(
            f"{path}: row {row + 2}, column cause: expected one of {', '.join(sorted(known))}, "
            f"but got {table['cause'].iloc[row]!r}"
        )
    if table["controller"].isna().any():
        row = int(np.flatnonzero(table["controller"].isna().to_numpy())[0])
        raise InputDataError(f"{path}: row {row + 2}, column controller: expected a controller's name")


def read_episode_table(path: str | os.PathLike) -> pd.DataFrame:
    """An episodes CSV written by ``smds benchmark --episodes-out``, checked."""
    try:
        size = os.stat(path).st_size
    except OSError:
        size = 0  # read_csv_table says what is wrong with it
    if size > MAX_FILE_BYTES:
        raise InputDataError(f"{path}: expected an episodes file under {MAX_FILE_BYTES:,} bytes, but it has {size:,}")
    table = read_csv_table(path, InputDataError, TEXT_COLUMNS)
    missing = [c for c in EPISODE_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(
            f"{path}: missing column(s) {', '.join(missing)} "
            "(expected a benchmark's episode rows, one per controller and episode)"
        )
    if table.empty:
        raise InputDataError(f"{path}: no episode rows")
    for column in FLAG_COLUMNS:
        if table[column].dtype != bool:
            raise InputDataError(f"{path}: column {column}: expected True or False in every row")
    _check_numbers(table, path)
    _check_meaning(table, path)
    return table[EPISODE_COLUMNS]
