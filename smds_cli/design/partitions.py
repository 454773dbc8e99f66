"""Ruspini partitions from characteristic points, and the 1-D clustering that places them.

A partition from k_1 < ... < k_n: set 1 is the shoulder [lo, lo, k_1, k_2], set i the triangle
[k_(i-1), k_i, k_(i+1)], set n the shoulder [k_(n-1), k_n, inf, inf]. At every input from lo up
the degrees sum to 1, so some set always holds. The paper's sets are all of this kind. With
``open_below`` the first shoulder is [-inf, -inf, k_1, k_2]: the degrees sum to 1 below lo too
(MATLAB's trapmf is 0 below its first foot, so with lo as the foot an input a little under the
range, a grip sensor's noise about 0 gf, fires no rule at all).
"""

from __future__ import annotations

import numpy as np

from smds_cli.errors import DesignError
from smds_cli.fuzzy.system import Term, Variable

PAPER_NAMES = {
    "Ft_s": {5: [("VL", "very light"), ("L", "light"), ("MW", "medium-weight"), ("H", "heavy"), ("VH", "very heavy")]},
    "Fn_s": {
        7: [
            ("VL", "very low"),
            ("L", "low"),
            ("ML", "medium low"),
            ("M", "medium"),
            ("MH", "medium high"),
            ("H", "high"),
            ("VH", "very high"),
        ]
    },
    "Sm_s": {
        7: [
            ("VVL", "very very little"),
            ("VL", "very little"),
            ("L", "a little"),
            ("N", "normal"),
            ("M", "more"),
            ("MM", "much more"),
            ("TMM", "too much more"),
        ]
    },
}


def optimal_clusters(values: np.ndarray, k: int) -> np.ndarray:
    """Centres (ascending) of the k-cluster split of 1-D values with least within-cluster
    squared error, found exactly by dynamic programming over the sorted values."""
    x = np.sort(np.asarray(values, dtype=float))
    n = x.size
    if np.unique(x).size < k:
        raise DesignError(f"{np.unique(x).size} distinct value(s) cannot make {k} clusters")
    prefix = np.r_[0.0, np.cumsum(x)]
    prefix2 = np.r_[0.0, np.cumsum(x**2)]

    def cost(i: int, j: int) -> float:  # values i..j-1 as one cluster
        total = prefix[j] - prefix[i]
        return prefix2[j] - prefix2[i] - total * total / (j - i)

    best = np.full((k + 1, n + 1), np.inf)
    split = np.zeros((k + 1, n + 1), dtype=int)
    best[0, 0] = 0.0
    for c in range(1, k + 1):
        for j in range(c, n + 1):
            for i in range(c - 1, j):
                candidate = best[c - 1, i] + cost(i, j)
                if candidate < best[c, j] - 1e-12:
                    best[c, j], split[c, j] = candidate, i
    bounds, j = [], n
    for c in range(k, 0, -1):
        i = split[c, j]
        bounds.append((i, j))
        j = i
    return np.array([x[i:j].mean() for i, j in reversed(bounds)])


def strictly_increasing(points: np.ndarray, low: float) -> np.ndarray:
    """Nudge characteristic points so each is above the previous (and above ``low``)."""
    result = np.asarray(points, dtype=float).copy()
    step = max(1e-6, 1e-6 * float(np.max(np.abs(result))))
    previous = low
    for index in range(result.size):
        result[index] = max(result[index], previous + step)
        previous = result[index]
    return result


def partition(
    name: str, points: np.ndarray, value_range: tuple[float, float], unit: str = "gf", open_below: bool = False
) -> Variable:
    """A Ruspini partition from characteristic points: shoulder, triangles, shoulder (the first
    shoulder's foot at -inf with ``open_below``, else at the range's low end)."""
    k = list(map(float, points))
    n = len(k)
    names = PAPER_NAMES.get(name, {}).get(n) or [(f"S{i + 1}", "") for i in range(n)]
    low = float(value_range[0])
    foot = -np.inf if open_below else low
    terms = [Term(names[0][0], "trapmf", (foot, foot, k[0], k[1]), names[0][1])]
    terms += [Term(names[i][0], "trimf", (k[i - 1], k[i], k[i + 1]), names[i][1]) for i in range(1, n - 1)]
    terms.append(Term(names[-1][0], "trapmf", (k[-2], k[-1], np.inf, np.inf), names[-1][1]))
    return Variable(name, (low, float(value_range[1])), tuple(terms), unit)


def characteristic_points(variable: Variable) -> np.ndarray:
    """The k_1..k_n a partition was made from (the inverse of :func:`partition`)."""
    return np.array([variable.terms[0].params[2]] + [t.params[1] for t in variable.terms[1:]])
