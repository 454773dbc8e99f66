"""The safety margin and its reduction per measurement point (eqs. 3-7, Tables 1-2).

Sm = F_nm - F_tmax / (2 mu_s) (eq. 5) is how much more than the slip force a person grips
with at lift-off; Sm% = 2 mu_s Sm / F_tmax x 100 (eq. 7) is the same as a share of the slip
force. A point's optimum is the paper's lowest-14 weighted average (Table 2), or a robust
alternative, a low quantile of the point's margins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import betainc

# The largest static CoF the tools take: rubber on rough surfaces reaches about 2; beyond it a
# number is more likely a typo (or an overflow of eq. 7's 2 mu Sm / W) than a grip.
MAX_COF = 2.0
# The heaviest object the tools take, 1 t: far past any hand, and below it every force of eqs.
# 3-7 stays a finite number that the design's least-squares fits can handle.
MAX_WEIGHT_GF = 1e6


def round_half_away(values: np.ndarray | float, resolution: float = 1.0) -> np.ndarray:
    """Round to a multiple of ``resolution``, halves away from zero (MATLAB's ``round``)."""
    scaled = np.abs(np.asarray(values, dtype=float)) / resolution
    whole = np.floor(scaled)
    rounded = np.where(scaled - whole >= 0.5, whole + 1.0, whole)
    return np.copysign(rounded, values) * resolution


def slip_grip_force_gf(weight_gf, cof):
    """Grip force per finger at which the object just slips, F_tmax / (2 mu_s) (eq. 3)."""
    return np.asarray(weight_gf, dtype=float) / (2.0 * np.asarray(cof, dtype=float))


def tangential_force_gf(grip_force_gf, cof):
    """Local tangential force (local weight) at a slip point, Ft_s = 2 Fn_s mu_ss (eq. 6)."""
    return 2.0 * np.asarray(grip_force_gf, dtype=float) * np.asarray(cof, dtype=float)


def safety_margin_gf(grip_force_gf, weight_gf, cof):
    """Safety margin Sm = F_nm - F_tmax / (2 mu_s) (eq. 5)."""
    return np.asarray(grip_force_gf, dtype=float) - slip_grip_force_gf(weight_gf, cof)


def safety_margin_pct(safety_margin, weight_gf, cof):
    """Safety margin rate Sm% = 2 mu_s Sm / F_tmax x 100 (eq. 7)."""
    return 2.0 * np.asarray(cof, dtype=float) * np.asarray(safety_margin, dtype=float) / np.asarray(weight_gf) * 100.0


@dataclass(frozen=True)
class LowestAverage:
    """The lowest-N weighted average of one point's margins (Table 2).

    ``values_gf`` are the N lowest distinct rounded margins, ``weights`` how often each occurs
    among all the point's margins, ``average_gf`` their weighted mean, ``n_margins`` how many
    margins there were and ``short`` whether fewer than N distinct values existed.
    """

    values_gf: np.ndarray
    weights: np.ndarray
    average_gf: float
    n_margins: int
    short: bool


def lowest_weighted_average(margins_gf: np.ndarray, lowest: int = 14, resolution_gf: float = 1.0) -> LowestAverage:
    """The paper's optimum safety margin of a measurement point (Tables 1-2).

    1. Round every margin to ``resolution_gf``, halves away from zero.
    2. Take the ``lowest`` smallest distinct values.
    3. Weight each by how often it occurs among all the margins; return the weighted mean.

    Table 1's 70 margins give 45.68, printed 46 in Table 2.
    """
    margins = np.asarray(margins_gf, dtype=float)
    margins = margins[~np.isnan(margins)]
    if margins.size == 0:
        return LowestAverage(np.array([]), np.array([]), float("nan"), 0, True)
    values, counts = np.unique(round_half_away(margins, resolution_gf), return_counts=True)
    kept_values, kept_counts = values[:lowest], counts[:lowest]
    average = float(np.sum(kept_values * kept_counts) / np.sum(kept_counts))
    return LowestAverage(kept_values, kept_counts, average, int(margins.size), bool(values.size < lowest))


def harrell_davis_weights(positions: np.ndarray, n: np.ndarray | int, quantile: float) -> np.ndarray:
    """The Beta(q (n+1), (1-q) (n+1)) distribution function at ``positions`` / n: the weight of
    the order statistics up to each position in the Harrell-Davis estimator."""
    n = np.asarray(n, dtype=float)
    return betainc(quantile * (n + 1), (1 - quantile) * (n + 1), np.clip(positions / n, 0.0, 1.0))


def lower_quantile(margins_gf: np.ndarray, quantile: float = 0.2) -> float:
    """A robust optimum: the Harrell-Davis estimate of the ``quantile`` (default the 20th
    percentile) of a point's margins (Harrell & Davis 1982, Biometrika 69(3)).

    1. Sort the n margins: x_(1) <= ... <= x_(n).
    2. Weight x_(i) by B(i/n) - B((i-1)/n), B the Beta(q (n+1), (1-q) (n+1)) distribution
       function, and sum.
    Every margin near the quantile gets a share, so noise of a gf on each margin moves the
    estimate by well under a gf, where it can move the lowest-14 average (which counts ties
    among rounded values) by tens of gf. NaN when there is no margin.
    """
    margins = np.sort(np.asarray(margins_gf, dtype=float))
    margins = margins[~np.isnan(margins)]
    if margins.size == 0:
        return float("nan")
    cumulative = harrell_davis_weights(np.arange(margins.size + 1), margins.size, quantile)
    return float(margins @ np.diff(cumulative))
