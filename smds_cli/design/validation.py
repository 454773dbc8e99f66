"""How a design generalises: leave-one-point-out over smoothing weights, the choice of weight,
and the spread of the design's output over resamples of the points or of the subjects behind
them (step 5 of :mod:`smds_cli.design.build`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.design.fit import predict_margins
from smds_cli.design.output_sets import SystemKind, assemble
from smds_cli.design.sets import DesignSets, DesignSettings, design_sets
from smds_cli.design.table_fit import TableProblem
from smds_cli.errors import DesignError
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.margins import safety_margin_pct

SMOOTHING_GRID = (0.5, 1.0, 2.0, 4.0, 8.0)  # the weights leave-one-point-out chooses among
TUNED_SMOOTHING = 0.1  # tune: the closest fit to the points that the monotone layout allows
SPREAD_LEVELS = (0.025, 0.975)  # the spread of the bootstrap designs is their central 95 %

Progress = Callable[[int, int], None] | None


def design_with(
    points: pd.DataFrame, sets: DesignSets, smoothings: tuple[float, ...], kind: SystemKind = "mamdani"
) -> list[FuzzySystem]:
    """One system per smoothing weight on the same points and sets (one linear program each)."""
    problem = TableProblem(points, sets)
    return [assemble(sets.ft, sets.fn, problem.solve(s), kind) for s in smoothings]


@dataclass(frozen=True)
class Sweep:
    """Designs for several smoothing weights: the full-data systems and their predictions at
    the points, in-sample and with each point left out of its own design (rows: weights)."""

    smoothings: tuple[float, ...]
    sets: DesignSets
    systems: tuple[FuzzySystem, ...]
    in_sample_gf: np.ndarray
    left_out_gf: np.ndarray


def sweep(points: pd.DataFrame, settings: DesignSettings, smoothings: tuple[float, ...], progress: Progress) -> Sweep:
    """Design on all points, then without each point in turn (sets, surface and table are all
    made again), predicting the point left out."""
    sets = design_sets(points, settings)
    systems = design_with(points, sets, smoothings, settings.kind)
    in_sample = np.array([predict_margins(system, points) for system in systems])
    left_out = np.empty_like(in_sample)
    for index in range(len(points)):
        training = points.drop(index=index).reset_index(drop=True)
        try:
            fold = design_with(training, design_sets(training, settings), smoothings)
        except DesignError as error:
            point = points.iloc[index]
            raise DesignError(f"leave-one-point-out without {point.weight_gf:g} gf / {point.cof:g}: {error}") from None
        left_out[:, index] = [predict_margins(system, points.iloc[[index]])[0] for system in fold]
        if progress is not None:
            progress(index + 1, len(points))
    return Sweep(tuple(smoothings), sets, tuple(systems), in_sample, left_out)


def choose_smoothing(result: Sweep, human_gf: np.ndarray, candidates: range) -> int:
    """The index of the weight leave-one-point-out picks among ``candidates``.

    1. The best weight has the smallest leave-one-out mean absolute error.
    2. Every weight within one standard error of it (the spread of the 15 or so absolute errors
       over the square root of their number) is as good as far as leave-one-out can tell.
    3. Of those, the one closest to the human points in-sample is taken (ties: the smoother).
    """
    errors = np.abs(result.left_out_gf[list(candidates)] - human_gf)
    mean = errors.mean(axis=1)
    best = int(np.argmin(mean))
    standard_error = errors[best].std(ddof=1) / np.sqrt(errors.shape[1]) if errors.shape[1] > 1 else 0.0
    fits = np.abs(result.in_sample_gf[list(candidates)] - human_gf).mean(axis=1)
    admissible = [k for k in range(len(candidates)) if mean[k] <= mean[best] + standard_error + 1e-12]
    chosen = min(admissible, key=lambda k: (round(fits[k], 9), -result.smoothings[candidates[k]]))
    return candidates[chosen]


def selection_table(result: Sweep, human_gf: np.ndarray, candidates: range, chosen: int) -> pd.DataFrame:
    """Each candidate weight with its in-sample and leave-one-out errors and the choice."""
    errors = np.abs(result.left_out_gf - human_gf)
    rows = []
    for k in candidates:
        rows.append(
            {
                "smoothing": result.smoothings[k],
                "in_sample_mae_gf": float(np.abs(result.in_sample_gf[k] - human_gf).mean()),
                "loo_mae_gf": float(errors[k].mean()),
                "loo_standard_error_gf": float(errors[k].std(ddof=1) / np.sqrt(errors.shape[1])),
                "chosen": k == chosen,
            }
        )
    return pd.DataFrame(rows)


def design_spread(
    points: pd.DataFrame, sets: DesignSets, smoothing: float, resamples: int, seed: int, progress: Progress
) -> pd.DataFrame:
    """The spread of the design's output at the points over bootstrap resamples of the points:
    how much the design depends on which points are present (not how certain their optima are,
    which :func:`subject_spread` measures).

    1. Draw ``resamples`` sets of len(points) points with replacement (seeded).
    2. Fit the surface and the table to each (the input sets stay those of the full design)
       and evaluate the system at every original point (the Mamdani form: the Sugeno form
       gives the same outputs).
    3. Per point: the mean, standard deviation and central 95 % of those outputs.
    """
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(points), size=(resamples, len(points)))
    outputs = np.empty((resamples, len(points)))
    for row, pick in enumerate(picks):
        (system,) = design_with(points.iloc[pick].reset_index(drop=True), sets, (smoothing,))
        outputs[row] = predict_margins(system, points)
        if progress is not None:
            progress(row + 1, resamples)
    return _spread_table(points, outputs)


def subject_spread(
    points: pd.DataFrame, optima_gf: np.ndarray, sets: DesignSets, smoothing: float, progress: Progress
) -> pd.DataFrame:
    """The spread of the design's output at the points over resampled human tables: the human
    optima's uncertainty carried through the design.

    1. ``optima_gf`` holds each point's optimum (columns, in the order of ``points``) in each
       resample of the subjects (rows; :func:`smds_cli.trials.bootstrap.resampled_optima`);
       a point without a margin in a resample (NaN: none of its subjects drawn) is left out of
       that resample's table.
    2. Fit the surface and the table to each resampled table, as :func:`design_spread` does
       (the Ft_s and Fn_s sets stay those of the full design; the output sets are made from
       each table, as the full design's are from its own), and evaluate each system at every
       point.
    3. Per point: the mean, standard deviation and central 95 % of those outputs.
    """
    outputs = np.full(optima_gf.shape, np.nan)
    for row, optima in enumerate(optima_gf):
        present = np.isfinite(optima)
        if present.any():
            table = points[present].reset_index(drop=True)
            margins = optima[present]
            table = table.assign(sm_gf=margins, sm_pct=safety_margin_pct(margins, table["weight_gf"], table["cof"]))
            (system,) = design_with(table, sets, (smoothing,))
            outputs[row] = predict_margins(system, points)
        if progress is not None:
            progress(row + 1, len(optima_gf))
    return _spread_table(points, outputs)


def _spread_table(points: pd.DataFrame, outputs: np.ndarray) -> pd.DataFrame:
    """Step 3 of both spreads over the resamples that gave a design (the finite rows of
    ``outputs``; a resample of the subjects without any margin gives none), and their count."""
    designed = outputs[np.isfinite(outputs).all(axis=1)]
    count = len(designed)
    if count:
        low, high = np.quantile(designed, SPREAD_LEVELS, axis=0)
        mean = designed.mean(axis=0)
    else:
        low = high = mean = np.full(len(points), np.nan)
    return pd.DataFrame(
        {
            "weight_gf": points["weight_gf"],
            "cof": points["cof"],
            "human_sm_gf": points["sm_gf"],
            "mean_sm_gf": mean,
            "sd_sm_gf": designed.std(axis=0, ddof=1) if count > 1 else np.zeros(len(points)),
            "low_sm_gf": low,
            "high_sm_gf": high,
            "resamples": count,
        }
    )
