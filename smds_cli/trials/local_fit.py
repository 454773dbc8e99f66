"""Local polynomial fits in time: the lift-off's crossing and every channel read at an instant.

The fits use the samples' own times (a log need not be sampled at one rate), centred on the
instant and scaled to [-1, 1] to solve.
"""

from __future__ import annotations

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


def read_window(time_s: np.ndarray, at_s: float, half_width_s: float) -> tuple[int, int]:
    """The samples [lo, hi) a channel is read from at ``at_s``: those within ``half_width_s`` of
    it, and at least two on each side."""
    lo = int(np.searchsorted(time_s, at_s - half_width_s, side="left"))
    hi = int(np.searchsorted(time_s, at_s + half_width_s, side="right"))
    middle = int(np.searchsorted(time_s, at_s))
    return max(0, min(lo, middle - 2)), min(time_s.size, max(hi, middle + 2))


def value_at(time_s: np.ndarray, values, at_s: float, half_width_s: float) -> tuple:
    """A channel's value at ``at_s`` from a quadratic through the samples of :func:`read_window`:
    the value, its rate (per s) and the value's error per unit noise. ``values`` may hold several
    channels (rows, or a list of arrays): then value and rate are arrays."""
    lo, hi = read_window(time_s, at_s, half_width_s)
    window = np.array([row[lo:hi] for row in values]) if isinstance(values, (list, tuple)) else values[..., lo:hi]
    coefficients, covariance = polynomial_fit(time_s[lo:hi], window.T, at_s, 2)
    return coefficients[0], coefficients[1], float(np.sqrt(max(covariance[0, 0], 0.0)))
