"""Local polynomial fits in time: the lift-off's crossing and every channel read at an instant.

The fits use the samples' own times (a log need not be sampled at one rate), centred on the
last sample and scaled to [-1, 1] to solve. On evenly spaced samples the scaled times depend
only on how many there are, so their design and its inverse are computed once per count and
degree (:func:`steady_fit`).
"""

from __future__ import annotations

import functools

import numpy as np

_DOWN_POWERS = tuple(-np.arange(degree + 1.0) for degree in range(6))


def polynomial_fit(
    time_s: np.ndarray, values: np.ndarray, centre_s: float, degree: int
) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares polynomial (degree 5 at most) in x = t - centre: the coefficients, lowest
    first (one column per channel if ``values`` has columns), and their covariance per unit
    noise variance (x scaled to [-1, 1] to solve)."""
    x = time_s - centre_s
    scale = max(abs(float(x[0])), abs(float(x[-1])), 1e-12)  # times increase: the ends are the extremes
    scaled = x / scale
    powers = np.empty((degree + 1, x.size))
    powers[0] = 1.0
    for k in range(1, degree + 1):
        np.multiply(powers[k - 1], scaled, out=powers[k])
    gram_inverse = np.linalg.inv(powers @ powers.T)
    unscale = scale ** _DOWN_POWERS[degree]
    coefficients = (gram_inverse @ (powers @ values)) * (unscale if values.ndim == 1 else unscale[:, None])
    return coefficients, gram_inverse * np.multiply.outer(unscale, unscale)


@functools.lru_cache(maxsize=2048)
def _steady_design(count: int, degree: int) -> tuple[np.ndarray, np.ndarray]:
    """The powers of ``count`` evenly spaced scaled times ending at 0 (-1 .. 0) and the inverse
    of their Gram matrix (read-only: shared by every fit of this count and degree)."""
    scaled = (np.arange(count, dtype=float) - (count - 1)) / max(count - 1, 1)
    powers = scaled[None, :] ** np.arange(degree + 1.0)[:, None]
    gram_inverse = np.linalg.inv(powers @ powers.T)
    for kept in (powers, gram_inverse):
        kept.flags.writeable = False
    return powers, gram_inverse


def steady_fit(values: np.ndarray, period_s: float, degree: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`polynomial_fit` of samples ``period_s`` apart, centred on the last (the same
    numbers, from the cached design)."""
    count = values.shape[0]
    powers, gram_inverse = _steady_design(count, degree)
    unscale = (max(count - 1, 1) * period_s) ** _DOWN_POWERS[degree]
    coefficients = (gram_inverse @ (powers @ values)) * (unscale if values.ndim == 1 else unscale[:, None])
    return coefficients, gram_inverse * np.multiply.outer(unscale, unscale)
