"""The SMDS as a grip-force controller: the lifting derivation and the closed grasp loop.

Lift (Figure 14, Tables 7-8): an object of weight W lifted at CoF mu sits at its slip point,
so Ft_s = W and Fn_s = W / (2 mu) (eq. 6), and the SMDS gives the margin added there.
Grasp (Figure 11, Table 6, Figures 12-13): starting from a small grip force, every step takes
the slip-point tangential force Ft_s = 2 mu Fn_s (eq. 6), asks the SMDS for Sm_s and adds it
to the grip, until the grip or the weight reaches its limit.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError, InputRangeWarning, check_settings
from smds_cli.inference import evaluate
from smds_cli.margins import safety_margin_pct, slip_grip_force_gf, tangential_force_gf
from smds_cli.system import FuzzySystem
from smds_cli.tables import displayed, grid

PAPER_WEIGHTS_GF = (300.0, 500.0, 700.0, 900.0)
PAPER_COFS = (0.75, 0.55, 0.28, 0.14, 0.07)
# Ten CoFs from 0.07 to 0.75 for Figures 12-13; the paper names its range, not its values,
# so these hold its six named CoFs and fill the gaps evenly.
GRASP_COFS = (0.07, 0.14, 0.21, 0.28, 0.35, 0.42, 0.49, 0.55, 0.65, 0.75)

LIFT_COLUMNS = ["weight_gf", "cof", "fn_gf", "sm_gf", "sm_pct"]
GRASP_COLUMNS = ["cof", "step", "time_s", "ft_gf", "fn_gf", "sm_gf", "sm_pct"]
SUMMARY_COLUMNS = ["cof", "steps", "duration_s", "final_ft_gf", "final_fn_gf", "min_sm_gf", "min_sm_pct", "stopped_by"]


def check_positive(values: Sequence[float], what: str) -> np.ndarray:
    """The values as an array, or an error naming the first that is not a positive number."""
    array = np.asarray(values, dtype=float).reshape(-1)
    if array.size == 0:
        raise InputDataError(f"{what}: expected at least one value")
    for value in array:
        if not np.isfinite(value) or value <= 0:
            raise InputDataError(f"{what}: expected positive numbers, but got {value:g}")
    return array


def lift_margins(system: FuzzySystem, weights_gf: np.ndarray, cofs: np.ndarray) -> pd.DataFrame:
    """The lifting derivation at paired points: row k is weight k lifted at CoF k.

    Columns: ``weight_gf, cof, fn_gf`` (the slip grip force W / 2 mu, eq. 6 with Ft_s = W),
    ``sm_gf`` (the SMDS output) and ``sm_pct`` (eq. 7), unrounded.
    """
    weights = np.asarray(weights_gf, dtype=float)
    frictions = np.asarray(cofs, dtype=float)
    fn = slip_grip_force_gf(weights, frictions)
    sm = system.evaluate(np.column_stack([weights, fn]))[:, 0]
    return pd.DataFrame(
        {
            "weight_gf": weights,
            "cof": frictions,
            "fn_gf": fn,
            "sm_gf": sm,
            "sm_pct": safety_margin_pct(sm, weights, frictions),
        },
        columns=LIFT_COLUMNS,
    )


def simulate_lift(
    system: FuzzySystem, weights_gf: Sequence[float] = PAPER_WEIGHTS_GF, cofs: Sequence[float] = PAPER_COFS
) -> pd.DataFrame:
    """The lifting derivation (Figure 14, Tables 7-8) on the grid of weights x CoFs, CoF-major."""
    weights = check_positive(weights_gf, "weights")
    frictions = check_positive(cofs, "cofs")
    cof_grid, weight_grid = (a.ravel() for a in np.meshgrid(frictions, weights, indexing="ij"))
    return lift_margins(system, weight_grid, cof_grid)


@dataclass(frozen=True)
class GraspSettings:
    """The closed loop's constants (Figure 11); the paper's values are the defaults."""

    initial_grip_gf: float = 20.0
    step_s: float = 0.2
    grip_limit_gf: float = 2800.0
    weight_limit_gf: float = 900.0
    max_steps: int = 1000

    def __post_init__(self) -> None:
        positive = ("initial_grip_gf", "step_s", "grip_limit_gf", "weight_limit_gf")
        check_settings(self, InputDataError, positive, {"max_steps": 1})


def simulate_grasp(
    system: FuzzySystem,
    cofs: Sequence[float] = GRASP_COFS,
    settings: GraspSettings = GraspSettings(),
    progress: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """The closed grasp loop of Figure 11 for every CoF at once, one row per CoF and step.

    1. Step 0 (t = 0) holds the initial grip force only.
    2. Step k: Fn_s = previous Fn_s + previous Sm_s; Ft_s = 2 mu Fn_s (eq. 6);
       Sm_s = SMDS(Ft_s, Fn_s); Sm% = 2 mu Sm_s / Ft_s x 100 (eq. 7).
    3. A CoF's loop ends at the first step whose Fn_s reaches the grip limit or whose Ft_s
       reaches the weight limit, or after ``max_steps``.

    Table 6 (mu = 0.21) is steps 0 to 10. ``progress`` is called with each step number.
    """
    frictions = check_positive(cofs, "cofs")
    grip = np.full(frictions.size, settings.initial_grip_gf)
    running = np.ones(frictions.size, dtype=bool)
    records = [
        pd.DataFrame(
            {
                "cof": frictions,
                "step": 0,
                "time_s": 0.0,
                "ft_gf": np.nan,
                "fn_gf": grip,
                "sm_gf": np.nan,
                "sm_pct": np.nan,
            }
        )
    ]
    outside = 0
    for step in range(1, settings.max_steps + 1):
        index = np.flatnonzero(running)
        ft = tangential_force_gf(grip[index], frictions[index])
        evaluation = evaluate(system, np.column_stack([ft, grip[index]]), warn=False, keep_firing=False)
        sm = evaluation.outputs[:, 0]
        outside += int(evaluation.out_of_range.any(axis=1).sum())
        records.append(
            pd.DataFrame(
                {
                    "cof": frictions[index],
                    "step": step,
                    "time_s": round(step * settings.step_s, 10),
                    "ft_gf": ft,
                    "fn_gf": grip[index],
                    "sm_gf": sm,
                    "sm_pct": safety_margin_pct(sm, ft, frictions[index]),
                }
            )
        )
        if progress is not None:
            progress(step)
        done = (grip[index] >= settings.grip_limit_gf) | (ft >= settings.weight_limit_gf)
        grip[index] = grip[index] + sm
        running[index[done]] = False
        if not running.any():
            break
    if outside:
        warnings.warn(
            f"closed loop: {outside} step(s) had Ft_s or Fn_s outside the SMDS's input ranges "
            "(a run's last step passes its limit); evaluated as they are",
            InputRangeWarning,
            stacklevel=2,
        )
    series = pd.concat(records, ignore_index=True)
    order = {cof: k for k, cof in enumerate(frictions)}
    series = series.sort_values(["cof", "step"], key=lambda c: c.map(order) if c.name == "cof" else c, kind="stable")
    return series.reset_index(drop=True)[GRASP_COLUMNS]


def grasp_summary(series: pd.DataFrame, settings: GraspSettings = GraspSettings()) -> pd.DataFrame:
    """Per CoF: steps taken, final forces, lowest margin and which limit ended the loop."""
    rows = []
    for cof, run in series.groupby("cof", sort=False):
        last = run.iloc[-1]
        if last["fn_gf"] >= settings.grip_limit_gf:
            stopped_by = "grip limit"
        elif last["ft_gf"] >= settings.weight_limit_gf:
            stopped_by = "weight limit"
        else:
            stopped_by = "step limit"
        rows.append(
            {
                "cof": cof,
                "steps": int(last["step"]),
                "duration_s": float(last["time_s"]),
                "final_ft_gf": last["ft_gf"],
                "final_fn_gf": last["fn_gf"],
                "min_sm_gf": run["sm_gf"].min(),
                "min_sm_pct": run["sm_pct"].min(),
                "stopped_by": stopped_by,
            }
        )
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)


def lift_layouts(lift: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """Tables 7 and 8 as the paper lays them out: CoFs down, weights across, rounded."""
    return [
        ("Sm (gf) of the SMDS lifting derivation (Table 7)", grid(lift, "sm_gf")),
        ("Sm% of the SMDS lifting derivation (Table 8)", grid(lift, "sm_pct")),
    ]


def grasp_layouts(series: pd.DataFrame, summary: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """The per-CoF summary and the closed-loop series (Table 6 layout per step), rounded."""
    return [
        ("Closed loop per CoF", displayed(summary, {"cof": 2, "duration_s": 1})),
        ("Closed loop series (Table 6, Figures 12-13)", displayed(series, {"cof": 2, "time_s": 1})),
    ]
