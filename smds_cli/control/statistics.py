"""The benchmark's statistics: a 95 % Wilson score interval for every rate, and the exact McNemar
test for two controllers on the same episodes.

Wilson (1927): for k successes in n trials and z the normal quantile, the interval is
(p + z^2 / 2n -+ z sqrt(p (1 - p) / n + z^2 / 4n^2)) / (1 + z^2 / n), p = k / n. Unlike p +- z
sqrt(p (1 - p) / n) it stays inside [0, 1] and keeps near its coverage at rates near 0 or 1,
where controllers live (tests/control/test_statistics.py measures its coverage).

McNemar (1947), exact: of the episodes where exactly one of two controllers failed, b are the
first's and c the second's; under "equally good" b is binomial (b + c, 1/2), and the two-sided
p-value is min(1, 2 P(X <= min(b, c))).
"""

from __future__ import annotations

import numpy as np
from scipy.stats import binom

Z_95 = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson_interval(successes, trials, z: float = Z_95) -> tuple[np.ndarray, np.ndarray]:
    """The Wilson score interval (low, high) of successes / trials, elementwise; NaN where there
    are no trials."""
    k, n = np.asarray(successes, dtype=float), np.asarray(trials, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = k / n
        centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
        half = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    low, high = np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)
    return np.where(n > 0, low, np.nan), np.where(n > 0, high, np.nan)


def mcnemar_exact_p(only_first, only_second) -> np.ndarray:
    """The exact two-sided McNemar p-value for the discordant counts, elementwise (1 when both
    are 0: nothing tells the two apart)."""
    b, c = np.asarray(only_first), np.asarray(only_second)
    n = b + c
    tail = binom.cdf(np.minimum(b, c), n, 0.5)
    return np.where(n > 0, np.minimum(1.0, 2.0 * tail), 1.0)
