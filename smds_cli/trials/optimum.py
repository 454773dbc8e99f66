"""Each measurement point's optimum margin (Tables 1-4): the paper's lowest-14 weighted
average of the point's margins or a robust quantile, OL where the load cells saturated, a
cluster-bootstrap interval when asked, each subject's figures, and how each estimator moves
when the margins carry noise."""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args

import numpy as np
import pandas as pd

from smds_cli.errors import TrialSetError, check_settings
from smds_cli.trials.bootstrap import check_resamples, point_intervals
from smds_cli.trials.defaults import Estimator, OlPolicy
from smds_cli.trials.human_table import HUMAN_COLUMNS, INTERVAL_COLUMNS
from smds_cli.trials.margins import lower_quantile, lowest_weighted_average, safety_margin_pct

ESTIMATORS: tuple[str, ...] = get_args(Estimator)

OPTIMUM_COLUMNS = HUMAN_COLUMNS + ["n_saturated", "n_rejected", "note"]
SUBJECT_COLUMNS = ["weight_gf", "cof", "subject", "n", "mean_sm_gf", "sd_sm_gf", "min_sm_gf", "max_sm_gf"]


MIN_RESAMPLES = 100  # below this a 95 % interval's ends rest on one or two resamples


@dataclass(frozen=True)
class OptimumOptions:
    """How a point's margins are reduced; the defaults are the paper's (Table 2).

    ``estimator``: the lowest-``lowest`` weighted average of margins rounded to
    ``resolution_gf`` (the paper's), or their ``quantile`` (robust to noise). ``bootstrap``
    resamples of the subjects (seeded by ``seed``) give each point a ``confidence`` interval.
    """

    resolution_gf: float = 1.0
    lowest: int = 14
    ol_policy: OlPolicy = "any"
    estimator: Estimator = "lowest14"
    quantile: float = 0.2
    bootstrap: int = 0
    seed: int = 0
    confidence: float = 0.95

    def __post_init__(self) -> None:
        check_optimum_options(self)


def check_optimum_options(options: OptimumOptions) -> None:
    """Raise TrialSetError naming the first per-point setting that cannot be used."""
    check_settings(options, TrialSetError, ("resolution_gf",), {"lowest": 1, "bootstrap": 0, "seed": 0})
    if options.estimator not in ESTIMATORS:
        raise TrialSetError(f"estimator must be one of {', '.join(ESTIMATORS)}, but got {options.estimator!r}")
    if 0 < options.bootstrap < MIN_RESAMPLES:
        raise TrialSetError(
            f"bootstrap must be 0 (off) or at least {MIN_RESAMPLES} resamples (1000 is usual): a "
            f"{options.confidence:.0%} interval's ends are quantiles of the resamples, but got {options.bootstrap}"
        )
    check_resamples(options.bootstrap)
    for name in ("quantile", "confidence"):
        value = getattr(options, name)
        if not 0 < value < 1:
            raise TrialSetError(f"{name} must lie between 0 and 1, but got {value}")


def estimate_optimum(margins_gf: np.ndarray, options: OptimumOptions) -> tuple[float, list[str]]:
    """The point's optimum by the chosen estimator (NaN without margins), and what to note about it."""
    if options.estimator == "quantile":
        note = f"{options.quantile:.0%} quantile of {margins_gf.size} margins"
        return lower_quantile(margins_gf, options.quantile), [note]
    optimum = lowest_weighted_average(margins_gf, options.lowest, options.resolution_gf)
    if optimum.short:
        return optimum.average_gf, [
            f"only {optimum.values_gf.size} distinct margins (fewer than {options.lowest}): all averaged"
        ]
    return optimum.average_gf, []


def _point_row(weight: float, cof: float, trials: pd.DataFrame, options: OptimumOptions) -> dict:
    ok = trials[trials["status"] == "ok"]
    saturated = int((trials["status"] == "saturated").sum())
    rejected = len(trials) - len(ok) - saturated
    row = {
        "weight_gf": weight,
        "cof": cof,
        "n_trials": len(trials),
        "n_saturated": saturated,
        "n_rejected": rejected,
        "sm_gf": np.nan,
        "sm_pct": np.nan,
        "n_used": 0,
        "note": "",
    }
    if saturated and options.ol_policy == "any":
        return {**row, "status": "OL", "note": f"{saturated} trial(s) reached the load cells' limit"}
    if ok.empty:
        return {**row, "status": "insufficient", "note": "no trial gave a margin"}
    margin, notes = estimate_optimum(ok["sm_gf"].to_numpy(float), options)
    if saturated:
        notes.insert(0, f"{saturated} saturated trial(s) excluded")
    return {
        **row,
        "status": "ok",
        "n_used": len(ok),
        "sm_gf": margin,
        "sm_pct": float(safety_margin_pct(margin, weight, cof)),
        "note": "; ".join(notes),
    }


def point_optima(trials: pd.DataFrame, options: OptimumOptions = OptimumOptions()) -> pd.DataFrame:
    """One row per measurement point, lightest first and most slippery last, as Tables 3-4;
    with ``options.bootstrap``, ``ci_low_gf`` and ``ci_high_gf`` after ``sm_pct`` for the ok
    points (:mod:`smds_cli.trials.bootstrap`)."""
    check_optimum_options(options)
    rows = [
        _point_row(weight, cof, group, options)
        for (weight, cof), group in trials.groupby(["weight_gf", "cof"], sort=False)
    ]
    optimum = pd.DataFrame(rows, columns=OPTIMUM_COLUMNS)
    if options.bootstrap:
        optimum = _with_intervals(optimum, trials, options)
    return optimum.sort_values(["weight_gf", "cof"], ascending=[True, False], kind="stable").reset_index(drop=True)


def _with_intervals(optimum: pd.DataFrame, trials: pd.DataFrame, options: OptimumOptions) -> pd.DataFrame:
    ok = trials[trials["status"] == "ok"]
    intervals = point_intervals(
        ok,
        options.estimator,
        options.bootstrap,
        options.seed,
        options.confidence,
        options.lowest,
        options.resolution_gf,
        options.quantile,
    )
    merged = optimum.merge(intervals, on=["weight_gf", "cof"], how="left")
    merged.loc[merged["status"] != "ok", INTERVAL_COLUMNS] = np.nan
    position = OPTIMUM_COLUMNS.index("sm_pct") + 1
    return merged[OPTIMUM_COLUMNS[:position] + INTERVAL_COLUMNS + OPTIMUM_COLUMNS[position:]]


def subject_figures(trials: pd.DataFrame) -> pd.DataFrame:
    """Mean, spread and range of each subject's margins at each point (ok trials only)."""
    ok = trials[trials["status"] == "ok"]
    grouped = ok.groupby(["weight_gf", "cof", "subject"], sort=True)["sm_gf"]
    figures = grouped.agg(n="count", mean_sm_gf="mean", sd_sm_gf="std", min_sm_gf="min", max_sm_gf="max").reset_index()
    return figures.sort_values(["weight_gf", "cof", "subject"], ascending=[True, False, True]).reset_index(drop=True)[
        SUBJECT_COLUMNS
    ]


NOISE_COLUMNS = ["noise_gf", "estimator", "mean_move_gf", "max_move_gf"]


def noise_sensitivity(
    trials: pd.DataFrame,
    noise_levels_gf: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0),
    repeats: int = 20,
    seed: int = 0,
    options: OptimumOptions = OptimumOptions(),
) -> pd.DataFrame:
    """How far each estimator's optimum moves when every ok margin gets Gaussian noise.

    For each noise level and each of ``repeats`` seeded draws, N(0, noise) is added to every
    margin and both estimators are recomputed at every point; the table gives the mean and the
    largest absolute move from the noise-free optimum over points and draws.
    """
    ok = trials[trials["status"] == "ok"]
    groups = [group["sm_gf"].to_numpy(float) for _, group in ok.groupby(["weight_gf", "cof"], sort=False)]
    rng = np.random.default_rng(seed)
    estimators = {
        "lowest14": lambda m: lowest_weighted_average(m, options.lowest, options.resolution_gf).average_gf,
        "quantile": lambda m: lower_quantile(m, options.quantile),
    }
    rows = []
    for noise in noise_levels_gf:
        draws = [[margins + rng.normal(0.0, noise, margins.size) for margins in groups] for _ in range(repeats)]
        for name, estimate in estimators.items():
            clean = np.array([estimate(margins) for margins in groups])
            moves = np.abs(np.array([[estimate(m) for m in draw] for draw in draws]) - clean)
            rows.append(
                {"noise_gf": noise, "estimator": name, "mean_move_gf": moves.mean(), "max_move_gf": moves.max()}
            )
    return pd.DataFrame(rows, columns=NOISE_COLUMNS)
