"""How certain each point's optimum is: a cluster bootstrap over the subjects.

The trials of one person are not independent (each has a habit of gripping), so the units
resampled are the people, their repetitions kept together (Field & Welsh 2007, "Bootstrapping
clustered data", J. R. Statist. Soc. B 69(3)). The interval is a percentile interval (Efron &
Tibshirani 1993, An Introduction to the Bootstrap, ch. 13) widened for the few clusters there
are, as Hesterberg (2015, "What teachers should know about the bootstrap", The American
Statistician 69(4)) proposes: plain percentiles are too narrow by about sqrt((S-1)/S) and use
z where t is due.

1. Draw the subjects with replacement ``resamples`` times (seeded): each resample is a row of
   counts, how often each subject was drawn. The same draws serve every point.
2. At each point a resample's margins are every subject's margins repeated by its count; the
   estimator (lowest-14 average or quantile) is computed for all resamples at once.
3. The interval runs between the quantiles Phi(t_(alpha/2, S-1) sqrt(S / (S-1))) and its
   complement of the resampled estimates, S the number of subjects at the point (for 14
   people and 95 %, the 1.25 % and 98.75 % quantiles).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.stats import norm, t

from smds_cli.errors import TrialSetError
from smds_cli.trials.margins import harrell_davis_weights, round_half_away

MAX_RESAMPLES = 100_000  # a 95 % interval's ends are steady to a few tenths of a percent long before
CHUNK_VALUES = 2**21  # resamples are drawn and reduced in chunks of arrays of about this many values
MAX_OPTIMA_VALUES = 50_000_000  # a (resamples, points) table of optima is at most this large (400 MB)

LOWEST14_INTERVAL_NOTE = (
    "the lowest-14 average's bootstrap intervals are not 95 % intervals: a resample repeats "
    "people, so it has fewer distinct margins and its lowest 14 reach higher; on simulated points "
    "they held the estimator's mean only 59-68 % of the time (the quantile estimator's 92-95 %; "
    "README, benchmarks/bench_bootstrap.py)"
)


def interval_note(estimator: str, resamples: int) -> str | None:
    """What a reader of the intervals must know, or None: the lowest-14 average's undercover."""
    if not resamples or estimator != "lowest14":
        return None
    return LOWEST14_INTERVAL_NOTE + ": read them as the resampling spread, or use --estimator quantile"


def check_resamples(resamples: int, points: int = 1) -> None:
    """Refuse, before any work, more than ``MAX_RESAMPLES`` resamples, or a table of optima of
    more than ``MAX_OPTIMA_VALUES`` values."""
    if resamples > MAX_RESAMPLES:
        raise TrialSetError(
            f"bootstrap must be at most {MAX_RESAMPLES} resamples (1000 is usual; the interval's ends are "
            f"steady long before), but got {resamples}"
        )
    if resamples * points > MAX_OPTIMA_VALUES:
        raise TrialSetError(
            f"{resamples} resamples of {points} points make {resamples * points} optima, more than the "
            f"{MAX_OPTIMA_VALUES} held at once: ask for fewer resamples"
        )


def subject_counts(n_subjects: int, resamples: int, seed: int) -> np.ndarray:
    """Step 1: (resamples, subjects) counts of a draw of ``n_subjects`` with replacement."""
    return np.vstack(list(count_chunks(n_subjects, resamples, seed, resamples)))


def count_chunks(n_subjects: int, resamples: int, seed: int, rows: int):
    """Step 1 in chunks of at most ``rows`` resamples, in order: the same counts as one draw of
    them all (each resample's subjects are drawn in turn from one generator)."""
    rng = np.random.default_rng(seed)
    for start in range(0, resamples, max(1, rows)):
        size = min(max(1, rows), resamples - start)
        draws = rng.integers(0, n_subjects, size=(size, n_subjects))
        counts = np.zeros((size, n_subjects), dtype=np.int64)
        np.add.at(counts, (np.repeat(np.arange(size), n_subjects), draws.ravel()), 1)
        yield counts


def lowest_average_resamples(
    margins_gf: np.ndarray, subject: np.ndarray, counts: np.ndarray, lowest: int = 14, resolution_gf: float = 1.0
) -> np.ndarray:
    """Step 2 for the lowest-N weighted average (Table 2): one estimate per row of ``counts``.

    A value's weight in a resample is how often it occurs there (each subject's occurrences
    times its count); the N lowest values present are averaged with those weights.
    """
    values, value_index = np.unique(round_half_away(margins_gf, resolution_gf), return_inverse=True)
    per_subject = np.zeros((counts.shape[1], values.size))
    np.add.at(per_subject, (subject, value_index), 1.0)
    weights = counts @ per_subject
    present = weights > 0
    kept = np.where(present & (np.cumsum(present, axis=1) <= lowest), weights, 0.0)
    total = kept.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, kept @ values / total, np.nan)


def quantile_resamples(margins_gf: np.ndarray, subject: np.ndarray, counts: np.ndarray, quantile: float) -> np.ndarray:
    """Step 2 for the quantile estimator: the Harrell-Davis quantile of each resample, whose
    sorted margin j holds the ranks from the cumulative count c_(j-1) to c_j (the Beta
    weights are tabulated once per resample size)."""
    order = np.argsort(margins_gf, kind="stable")
    sorted_margins = np.asarray(margins_gf, dtype=float)[order]
    cumulative = np.hstack(
        [np.zeros((counts.shape[0], 1), dtype=np.int64), np.cumsum(counts[:, subject[order]], axis=1)]
    )
    totals = cumulative[:, -1]
    below = np.zeros(cumulative.shape)
    for total in np.unique(totals[totals > 0]):
        rows = totals == total
        below[rows] = harrell_davis_weights(np.arange(total + 1), total, quantile)[cumulative[rows]]
    return np.where(totals > 0, np.diff(below, axis=1) @ sorted_margins, np.nan)


def interval_levels(confidence: float, n_subjects: int) -> tuple[float, float]:
    """Step 3: the quantile levels of the expanded percentile interval for S subjects."""
    alpha = 1.0 - confidence
    if n_subjects < 2:
        return alpha / 2, 1 - alpha / 2
    low = float(norm.cdf(t.ppf(alpha / 2, n_subjects - 1) * np.sqrt(n_subjects / (n_subjects - 1))))
    return low, 1.0 - low


def interval(estimates: np.ndarray, confidence: float, n_subjects: int) -> tuple[float, float]:
    """The interval of resampled estimates (NaN where a resample had no margin is left out)."""
    finite = estimates[np.isfinite(estimates)]
    if finite.size == 0:
        return float("nan"), float("nan")
    low, high = np.quantile(finite, interval_levels(confidence, n_subjects))
    return float(low), float(high)


def point_intervals(
    ok_trials: pd.DataFrame,
    estimator: str,
    resamples: int,
    seed: int,
    confidence: float = 0.95,
    lowest: int = 14,
    resolution_gf: float = 1.0,
    quantile: float = 0.2,
) -> pd.DataFrame:
    """Each point's interval: columns ``weight_gf, cof, ci_low_gf, ci_high_gf`` (steps 1-3), one
    point at a time, so memory holds one point's resamples whatever the number of points."""
    check_resamples(resamples)
    rows = []
    for (weight, cof), estimates, n_subjects in _point_estimates(
        ok_trials, None, estimator, resamples, seed, lowest, resolution_gf, quantile
    ):
        low, high = interval(estimates, confidence, n_subjects)
        rows.append({"weight_gf": weight, "cof": cof, "ci_low_gf": low, "ci_high_gf": high})
    return pd.DataFrame(rows, columns=["weight_gf", "cof", "ci_low_gf", "ci_high_gf"])


def _resampled_estimates(
    margins_gf: np.ndarray,
    subject: np.ndarray,
    counts: np.ndarray,
    estimator: str,
    lowest: int,
    resolution_gf: float,
    quantile: float,
) -> np.ndarray:
    """Step 2 by the named estimator: one estimate per row of ``counts``."""
    if estimator == "quantile":
        return quantile_resamples(margins_gf, subject, counts, quantile)
    return lowest_average_resamples(margins_gf, subject, counts, lowest, resolution_gf)


def _point_estimates(ok_trials, points, estimator, resamples, seed, lowest, resolution_gf, quantile):
    """For each point (those of ``ok_trials`` in order of appearance, or ``points``' rows): the
    point, its estimate in every resample of the subjects (NaN without trials), and how many
    subjects it has. The subjects are drawn again for each point, in chunks of about
    ``CHUNK_VALUES`` values, from the same seed, so every point sees the same draws."""
    subjects, subject_index = np.unique(ok_trials["subject"].astype(str), return_inverse=True)
    grouped = ok_trials.assign(_subject=subject_index).groupby(["weight_gf", "cof"], sort=False)
    at_point = {(float(weight), float(cof)): rows for (weight, cof), rows in grouped}
    wanted = (
        list(at_point) if points is None else list(zip(points["weight_gf"].astype(float), points["cof"].astype(float)))
    )
    for point in wanted:
        rows = at_point.get(point)
        if rows is None:
            yield point, np.full(resamples, np.nan), 0
            continue
        margins, subject = rows["sm_gf"].to_numpy(float), rows["_subject"].to_numpy()
        width = max(subjects.size, margins.size + 1)
        estimates = [
            _resampled_estimates(margins, subject, counts, estimator, lowest, resolution_gf, quantile)
            for counts in count_chunks(subjects.size, resamples, seed, CHUNK_VALUES // width)
        ]
        yield point, np.concatenate(estimates), int(np.unique(subject).size)


def resampled_optima(
    ok_trials: pd.DataFrame,
    points: pd.DataFrame,
    estimator: str,
    resamples: int,
    seed: int,
    lowest: int = 14,
    resolution_gf: float = 1.0,
    quantile: float = 0.2,
) -> np.ndarray:
    """Steps 1-2 for a table of points: a (resamples, points) array of each point's optimum in
    each resample of the subjects (``points``: columns ``weight_gf, cof``, in any order).

    The subjects drawn are those of ``ok_trials`` (columns ``subject, weight_gf, cof, sm_gf``)
    with the draws of :func:`point_intervals` for the same seed, so its intervals are the
    expanded percentile intervals of these columns. NaN where a resample drew none of a point's
    subjects, and in every row of a point without trials. At most ``MAX_RESAMPLES`` resamples
    and ``MAX_OPTIMA_VALUES`` optima (TrialSetError before any work).
    """
    check_resamples(resamples, len(points))
    optima = np.full((resamples, len(points)), np.nan)
    if ok_trials.empty:
        return optima
    found = _point_estimates(ok_trials, points, estimator, resamples, seed, lowest, resolution_gf, quantile)
    for column, (_, estimates, _) in enumerate(found):
        optima[:, column] = estimates
    return optima
