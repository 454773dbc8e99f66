"""The SMDS as a grip-force controller in the closed grasp loop (Figure 11, Table 6, Figures 12-13).

Starting from a small grip force, every step takes the slip-point tangential force
Ft_s = 2 mu Fn_s (eq. 6), asks the SMDS for Sm_s and adds it to the grip, until the grip or the
weight reaches its limit.
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.control.lifting import check_cofs
from smds_cli.errors import InputDataError, InputRangeWarning, check_settings
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_inputs
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.margins import safety_margin_pct, tangential_force_gf

# Ten CoFs from 0.07 to 0.75 for Figures 12-13; the paper names its range, not its values,
# so these hold its six named CoFs and fill the gaps evenly.
GRASP_COFS = (0.07, 0.14, 0.21, 0.28, 0.35, 0.42, 0.49, 0.55, 0.65, 0.75)

GRASP_COLUMNS = ["cof", "step", "time_s", "ft_gf", "fn_gf", "sm_gf", "sm_pct"]
# The loop's step bound, whatever the limits: 10,000 steps of 0.2 s are over half an hour of
# grasping (the paper's loops end within 60 steps), and 100,000 rows for ten CoFs.
MAX_GRASP_STEPS = 10_000
MAX_GRASP_ROWS = 2_000_000  # CoFs x (max_steps + 1): the series a run may hold (about 110 MB)
SUMMARY_COLUMNS = ["cof", "steps", "duration_s", "final_ft_gf", "final_fn_gf", "min_sm_gf", "min_sm_pct", "stopped_by"]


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
        if not isinstance(self.max_steps, numbers.Integral) or isinstance(self.max_steps, bool):
            raise InputDataError(f"max_steps must be a whole number, but got {self.max_steps!r}")
        if self.max_steps > MAX_GRASP_STEPS:
            raise InputDataError(f"max_steps must be at most {MAX_GRASP_STEPS:,}, but got {self.max_steps:,}")
        if self.initial_grip_gf > self.grip_limit_gf:
            raise InputDataError(
                f"initial_grip_gf must not exceed grip_limit_gf ({self.grip_limit_gf:g}), "
                f"but got {self.initial_grip_gf:g}: the loop would stop before its first step"
            )


def _series(steps: list[tuple[np.ndarray, int, float, np.ndarray, np.ndarray, np.ndarray]]) -> pd.DataFrame:
    """The loop's steps (CoFs still running, step, time, Ft_s, Fn_s, Sm_s) as one table with
    Sm% (eq. 7), or an error naming the first step whose Sm% is not a finite number (a grip so
    small that 2 mu Sm / Ft_s overflows), never a numpy warning."""
    cof, ft, fn, sm = (np.concatenate([s[k] for s in steps]) for k in (0, 3, 4, 5))
    sizes = [s[0].size for s in steps]
    step = np.repeat(np.array([s[1] for s in steps], dtype=np.int64), sizes)
    time_s = np.repeat(np.array([s[2] for s in steps], dtype=float), sizes)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        pct = safety_margin_pct(sm, ft, cof)
    bad = np.flatnonzero(np.isfinite(sm) & ~np.isfinite(pct))
    if bad.size:
        k = bad[0]
        raise InputDataError(
            f"closed loop: at CoF {cof[k]:g}, step {step[k]}, the Sm% (eq. 7) of Sm_s {sm[k]:.4g} gf at Ft_s "
            f"{ft[k]:.4g} gf is not a finite number: the initial grip is too small"
        )
    return pd.DataFrame(
        {"cof": cof, "step": step, "time_s": time_s, "ft_gf": ft, "fn_gf": fn, "sm_gf": sm, "sm_pct": pct}
    )


def simulate_grasp(
    system: FuzzySystem,
    cofs: Sequence[float] | np.ndarray = GRASP_COFS,
    settings: GraspSettings = GraspSettings(),
    progress: Callable[[int], None] | None = None,
    output: str | None = None,
) -> pd.DataFrame:
    """The closed grasp loop of Figure 11 for every CoF at once, one row per CoF and step.

    1. Step 0 (t = 0) holds the initial grip force only.
    2. Step k: Fn_s = previous Fn_s + previous Sm_s; Ft_s = 2 mu Fn_s (eq. 6). A CoF's loop
       ends here, before the SMDS is asked, when Fn_s is past the grip limit or Ft_s past the
       weight limit (the paper's: 2800 gf and 900 gf, the ends of the SMDS's input ranges, so
       the loop never evaluates outside them), or after ``max_steps``.
    3. Otherwise Sm_s = SMDS(Ft_s, Fn_s) and Sm% = 2 mu Sm_s / Ft_s x 100 (eq. 7).

    Table 6 (mu = 0.21) is steps 0 to 10. ``progress`` is called with each step number. The
    system's inputs are matched by name (Ft_s, Fn_s), in whatever order it lists them, and Sm_s is
    its output named ``output`` (default Sm_s, or its only output). Only a
    system whose ranges end before the loop's limits is evaluated outside them, with a warning.
    """
    frictions = check_cofs(cofs)
    if frictions.size * (settings.max_steps + 1) > MAX_GRASP_ROWS:
        raise InputDataError(
            f"cofs: {frictions.size:,} CoFs x {settings.max_steps + 1:,} steps could be "
            f"{frictions.size * (settings.max_steps + 1):,} rows, more than the {MAX_GRASP_ROWS:,} of one run"
        )
    column = margin_output_index(system, output)
    grip = np.full(frictions.size, settings.initial_grip_gf)
    running = np.ones(frictions.size, dtype=bool)
    nothing = np.full(frictions.size, np.nan)
    records = [(frictions, 0, 0.0, nothing, grip.copy(), nothing)]
    outside = 0
    for step in range(1, settings.max_steps + 1):
        index = np.flatnonzero(running)
        ft = tangential_force_gf(grip[index], frictions[index])
        past = (grip[index] > settings.grip_limit_gf) | (ft > settings.weight_limit_gf)
        running[index[past]] = False
        index, ft = index[~past], ft[~past]
        if index.size == 0:
            break
        evaluation = evaluate(system, slip_point_inputs(system, ft, grip[index]), warn=False, keep_firing=False)
        sm = evaluation.outputs[:, column]
        outside += int(evaluation.out_of_range.any(axis=1).sum())
        records.append((frictions[index], step, round(step * settings.step_s, 10), ft, grip[index], sm))
        if progress is not None:
            progress(step)
        grip[index] = grip[index] + sm
    if outside:
        warnings.warn(
            f"closed loop: {outside} step(s) had Ft_s or Fn_s inside the loop's limits but outside the SMDS's "
            "input ranges; evaluated as they are",
            InputRangeWarning,
            stacklevel=2,
        )
    series = _series(records)
    order = {cof: k for k, cof in enumerate(frictions)}
    series = series.sort_values(["cof", "step"], key=lambda c: c.map(order) if c.name == "cof" else c, kind="stable")
    return series.reset_index(drop=True)[GRASP_COLUMNS]


def _stopped_by(last: pd.Series, settings: GraspSettings) -> str:
    """Which limit the state after a run's last step passes (the state the loop did not evaluate)."""
    grip = last["fn_gf"] + (0.0 if np.isnan(last["sm_gf"]) else last["sm_gf"])
    if grip > settings.grip_limit_gf:
        return "grip limit"
    if tangential_force_gf(grip, last["cof"]) > settings.weight_limit_gf:
        return "weight limit"
    return "step limit"


def grasp_summary(series: pd.DataFrame, settings: GraspSettings = GraspSettings()) -> pd.DataFrame:
    """Per CoF: steps taken, the forces of the last evaluated step, the lowest margin and which
    limit the next grip would have passed."""
    rows = []
    for cof, run in series.groupby("cof", sort=False):
        last = run.iloc[-1]
        rows.append(
            {
                "cof": cof,
                "steps": int(last["step"]),
                "duration_s": float(last["time_s"]),
                "final_ft_gf": last["ft_gf"],
                "final_fn_gf": last["fn_gf"],
                "min_sm_gf": run["sm_gf"].min(),
                "min_sm_pct": run["sm_pct"].min(),
                "stopped_by": _stopped_by(last, settings),
            }
        )
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)
