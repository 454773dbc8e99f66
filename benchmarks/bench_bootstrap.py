"""How well the cluster bootstrap's 95 % intervals cover the truth, for both estimators, and how
long the bootstrap takes on the demo set (README: "Each optimum's uncertainty").

Synthetic points: 14 subjects whose habits are N(60, between^2), 5 trials each N(habit, within^2).
The quantile estimator's truth is the 20th percentile of N(60, between^2 + within^2); the
lowest-14 average's (which has no population value: it depends on how many distinct whole-gf
margins there are) is its own mean over 4000 such points. Run: python benchmarks/bench_bootstrap.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.stats import norm

from smds_cli.datasets import dataset_path
from smds_cli.trials.analysis import analyse_trial_set
from smds_cli.trials.bootstrap import interval, lowest_average_resamples, quantile_resamples, subject_counts
from smds_cli.trials.margins import lowest_weighted_average
from smds_cli.trials.optimum import OptimumOptions, point_optima

SUBJECTS, REPETITIONS, POINTS, RESAMPLES = 14, 5, 2000, 1000


def _margins(rng: np.random.Generator, between_sd: float, within_sd: float) -> np.ndarray:
    habits = rng.normal(60.0, between_sd, SUBJECTS)
    return (habits[:, None] + rng.normal(0.0, within_sd, (SUBJECTS, REPETITIONS))).ravel()


def coverage(between_sd: float, within_sd: float) -> tuple[float, float]:
    """The share of points whose interval holds the truth: (quantile, lowest-14)."""
    rng = np.random.default_rng(11)
    subject = np.repeat(np.arange(SUBJECTS), REPETITIONS)
    truth = 60.0 + norm.ppf(0.2) * np.hypot(between_sd, within_sd)
    truth_rng = np.random.default_rng(12)  # its own stream: the points are the same for both estimators
    lowest_truth = np.mean(
        [lowest_weighted_average(_margins(truth_rng, between_sd, within_sd)).average_gf for _ in range(4000)]
    )
    held = lowest_held = 0
    for point in range(POINTS):
        margins = _margins(rng, between_sd, within_sd)
        counts = subject_counts(SUBJECTS, RESAMPLES, point)
        low, high = interval(quantile_resamples(margins, subject, counts, 0.2), 0.95, SUBJECTS)
        held += low <= truth <= high
        low, high = interval(lowest_average_resamples(margins, subject, counts), 0.95, SUBJECTS)
        lowest_held += low <= lowest_truth <= high
    return held / POINTS, lowest_held / POINTS


def main() -> None:
    print(f"| between-subject sd (gf) | within-subject sd (gf) | quantile: coverage over {POINTS} points | lowest-14 |")
    print("|---|---|---|---|")
    for between, within in ((0.0, 10.0), (10.0, 10.0), (20.0, 10.0), (40.0, 15.0)):
        quantile_share, lowest_share = coverage(between, within)
        print(f"| {between:g} | {within:g} | {quantile_share:.1%} | {lowest_share:.1%} |")
    trials = analyse_trial_set(dataset_path("demo")).trials
    for estimator in ("lowest14", "quantile"):
        start = time.perf_counter()
        point_optima(trials, OptimumOptions(estimator=estimator, bootstrap=1000))
        print(f"demo set, {estimator}, 1000 resamples: {time.perf_counter() - start:.3f} s")


if __name__ == "__main__":
    main()
