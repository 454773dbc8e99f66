"""Membership functions with MATLAB Fuzzy Logic Toolbox definitions, evaluated on numpy arrays.

Each function takes an array of crisp values and a parameter tuple in MATLAB's order and returns
degrees in [0, 1] of the same shape. Edge cases (a == b shoulders, infinite parameters, points
exactly on a breakpoint) follow MATLAB's ``trimf.m``, ``trapmf.m``, ... line for line.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Literal, get_args

import numpy as np

from smds_cli.errors import SystemDefinitionError, brief

Shape = Literal[
    "trimf",
    "trapmf",
    "gaussmf",
    "gauss2mf",
    "gbellmf",
    "sigmf",
    "dsigmf",
    "psigmf",
    "smf",
    "zmf",
    "pimf",
    "constant",
    "linear",
]
SHAPES: tuple[str, ...] = get_args(Shape)
SUGENO_SHAPES = ("constant", "linear")
TRAPEZOID_SHAPES = ("trimf", "trapmf")
MAX_MAGNITUDE = 1e300  # largest finite parameter or range end: no difference of two overflows

PARAMETER_COUNT: dict[str, int] = {
    "trimf": 3,
    "trapmf": 4,
    "gaussmf": 2,
    "gauss2mf": 4,
    "gbellmf": 3,
    "sigmf": 2,
    "dsigmf": 4,
    "psigmf": 4,
    "smf": 2,
    "zmf": 2,
    "pimf": 4,
    "constant": 1,
}


def trapmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Trapezoid [a, b, c, d]; a == b or c == d make shoulders, and +-inf extends them."""
    a, b, c, d = params
    x = np.asarray(x, dtype=float)
    # An infinite foot makes its flank flat at 1 (the limit of the slope), never NaN.
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        rising = (x - a) / (b - a) if b != a and np.isfinite(a) else np.ones_like(x)
        falling = (d - x) / (d - c) if d != c and np.isfinite(d) else np.ones_like(x)
    left = np.where(x >= b, 1.0, np.where(x < a, 0.0, rising))
    right = np.where(x <= c, 1.0, np.where(x > d, 0.0, falling))
    return np.minimum(left, right)


def trimf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Triangle [a, b, c]: exactly MATLAB's trimf, which equals trapmf [a, b, b, c]."""
    a, b, c = params
    return trapmf(x, (a, b, b, c))


def _gaussian(x: np.ndarray, sigma: float, c: float) -> np.ndarray:
    """exp(-(x - c)^2 / (2 sigma^2)), MATLAB's expression where 2 sigma^2 is a normal number and
    the same value computed as exp(-z^2 / 2), z = (x - c) / sigma, where it would over- or
    underflow (sigma past 1e150 or below 1e-150): never NaN, and 1 exactly at c."""
    with np.errstate(over="ignore"):
        if 1e-150 < abs(sigma) < 1e150:
            return np.exp(-((x - c) ** 2) / (2.0 * sigma**2))
        z = (x - c) / abs(sigma)
        return np.exp(-0.5 * (z * z))


def gaussmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Gaussian [sigma, c]."""
    sigma, c = params
    return _gaussian(np.asarray(x, dtype=float), sigma, c)


def gauss2mf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Two-sided Gaussian [sigma1, c1, sigma2, c2]: left flank of the first, right of the second."""
    sigma1, c1, sigma2, c2 = params
    x = np.asarray(x, dtype=float)
    left = np.where(x <= c1, _gaussian(x, sigma1, c1), 1.0)
    right = np.where(x >= c2, _gaussian(x, sigma2, c2), 1.0)
    return left * right


def gbellmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Generalised bell [a, b, c]: 1 / (1 + |(x - c) / a|^(2b))."""
    a, b, c = params
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", over="ignore"):
        squared = ((x - c) / a) ** 2
        y = 1.0 / (1.0 + squared**b)
    if b == 0:
        y = np.where(squared == 0, 0.5, y)
    elif b < 0:
        y = np.where(squared == 0, 0.0, y)
    return y


def sigmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Sigmoid [a, c]: 1 / (1 + exp(-a (x - c)))."""
    a, c = params
    x = np.asarray(x, dtype=float)
    if a == 0:  # flat at 1/2; a * (x - c) could be 0 * inf where x - c overflows
        return np.full_like(x, 0.5)
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + np.exp(-a * (x - c)))


def dsigmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Difference of two sigmoids [a1, c1, a2, c2], absolute value as in MATLAB."""
    a1, c1, a2, c2 = params
    return np.abs(sigmf(x, (a1, c1)) - sigmf(x, (a2, c2)))


def psigmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Product of two sigmoids [a1, c1, a2, c2]."""
    a1, c1, a2, c2 = params
    return sigmf(x, (a1, c1)) * sigmf(x, (a2, c2))


def smf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """S-shaped spline [a, b] rising from 0 at a to 1 at b; a step at (a+b)/2 when a >= b."""
    a, b = params
    x = np.asarray(x, dtype=float)
    if a >= b:
        return (x >= (a + b) / 2.0).astype(float)
    middle = (a + b) / 2.0
    with np.errstate(over="ignore"):  # far outside [a, b] the unused branch may overflow
        y = np.where(x <= middle, 2.0 * ((x - a) / (b - a)) ** 2, 1.0 - 2.0 * ((x - b) / (b - a)) ** 2)
    return np.where(x <= a, 0.0, np.where(x >= b, 1.0, y))


def zmf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Z-shaped spline [a, b] falling from 1 at a to 0 at b; a step at (a+b)/2 when a >= b."""
    a, b = params
    x = np.asarray(x, dtype=float)
    if a >= b:
        return (x <= (a + b) / 2.0).astype(float)
    middle = (a + b) / 2.0
    with np.errstate(over="ignore"):
        y = np.where(x <= middle, 1.0 - 2.0 * ((x - a) / (b - a)) ** 2, 2.0 * ((x - b) / (b - a)) ** 2)
    return np.where(x <= a, 1.0, np.where(x >= b, 0.0, y))


def pimf(x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Pi-shaped [a, b, c, d]: smf [a, b] times zmf [c, d]."""
    a, b, c, d = params
    return smf(x, (a, b)) * zmf(x, (c, d))


MEMBERSHIP_FUNCTIONS: dict[str, Callable[[np.ndarray, Sequence[float]], np.ndarray]] = {
    "trimf": trimf,
    "trapmf": trapmf,
    "gaussmf": gaussmf,
    "gauss2mf": gauss2mf,
    "gbellmf": gbellmf,
    "sigmf": sigmf,
    "dsigmf": dsigmf,
    "psigmf": psigmf,
    "smf": smf,
    "zmf": zmf,
    "pimf": pimf,
}


def membership(shape: str, x: np.ndarray, params: Sequence[float]) -> np.ndarray:
    """Degree of membership of ``x`` in a set of the named MATLAB shape.

    The functions never give NaN for finite ``x`` and valid parameters; should one ever do, this
    is an error naming the set and the value, not a degree that reads as "no rule fired".
    """
    try:
        function = MEMBERSHIP_FUNCTIONS[shape]
    except KeyError:
        raise SystemDefinitionError(
            f"expected a membership function in {', '.join(MEMBERSHIP_FUNCTIONS)}, but got {shape!r}"
        ) from None
    degrees = function(x, params)
    if shape not in TRAPEZOID_SHAPES and np.isnan(degrees).any():
        at = float(np.asarray(x, dtype=float).reshape(-1)[np.flatnonzero(np.isnan(degrees))[0]])
        raise SystemDefinitionError(f"{shape} {brief(params)} is not a number at x = {at!r}")
    return degrees


def is_real_number(value: object) -> bool:
    """A Python or numpy int or float (not a bool) that converts to a float: what a parameter,
    range end or weight may be."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        return False
    try:
        float(value)
    except OverflowError:  # an int past 1.8e308
        return False
    return True


def parameter_problems(shape: str, params: Sequence[float], n_inputs: int = 0) -> list[str]:
    """Every reason the parameters do not define a valid set of this shape (empty when valid).

    Parameters are real numbers, never NaN, of magnitude at most ``MAX_MAGNITUDE`` (so that no
    difference of two of them overflows); only trimf and trapmf feet may be infinite.
    """
    if shape not in SHAPES:
        return [f"expected a shape in {', '.join(SHAPES)}, but got {shape!r}"]
    expected = n_inputs + 1 if shape == "linear" else PARAMETER_COUNT[shape]
    if len(params) != expected:
        return [f"{shape} takes {expected} parameters, but got {len(params)}: {brief(params)}"]
    if not all(map(is_real_number, params)):
        return [f"{shape} parameters must be numbers, but got {brief(params)}"]
    values = np.asarray(params, dtype=float)
    if np.isnan(values).any():
        return [f"{shape} parameters must be numbers, but got NaN in {brief(params)}"]
    problems = []
    finite = np.isfinite(values)
    if shape not in TRAPEZOID_SHAPES and not finite.all():
        problems.append(f"{shape} parameters must be finite, but got {brief(params)}")
    if (np.abs(values[finite]) > MAX_MAGNITUDE).any():
        problems.append(f"{shape} parameters must lie within +-{MAX_MAGNITUDE:g}, but got {brief(params)}")
    if shape in TRAPEZOID_SHAPES and any(later < earlier for earlier, later in zip(values, values[1:])):
        problems.append(f"{shape} parameters must not decrease, but got {brief(params)}")
    if shape in ("gaussmf", "gauss2mf") and any(values[i] == 0 for i in ((0,) if shape == "gaussmf" else (0, 2))):
        problems.append(f"{shape} needs a non-zero sigma, but got {brief(params)}")
    if shape == "gbellmf" and values[0] == 0:
        problems.append(f"gbellmf needs a non-zero width a, but got {brief(params)}")
    return problems


def trapezoid_rows(variable_terms, offset: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and (6, terms) parameters (a, b, c, d, rise, fall) of trimf/trapmf terms, shoulders normalised.

    trimf [a, b, c] is trapmf [a, b, b, c]; an infinite foot makes its whole flank 1, which
    the evaluator gets by moving the shoulder to the same infinity; an equal pair (a == b,
    c == d) gets a denominator of 1 that is never used, so no NaN can arise.
    """
    rows, params = [], []
    for index, term in enumerate(variable_terms):
        if term.shape in TRAPEZOID_SHAPES:
            a, b, c, d = (
                term.params
                if term.shape == "trapmf"
                else (term.params[0], term.params[1], term.params[1], term.params[2])
            )
            if a == -np.inf:
                b = -np.inf
            if d == np.inf:
                c = np.inf
            rows.append(offset + index)
            params.append((a, b, c, d, b - a if b != a else 1.0, d - c if d != c else 1.0))
    return np.array(rows, dtype=np.intp), np.array(params, dtype=float).reshape(-1, 6).T.copy()


def trapezoids(x: np.ndarray, params: np.ndarray) -> np.ndarray:
    """MATLAB trapmf for many terms at once: (terms, n) degrees of x (n,) in each term."""
    a, b, c, d, rise, fall = (p[:, None] for p in params)
    with np.errstate(over="ignore", invalid="ignore"):  # only the branches np.where discards overflow
        left = np.where(x >= b, 1.0, np.where(x < a, 0.0, (x - a) / rise))
        right = np.where(x <= c, 1.0, np.where(x > d, 0.0, (d - x) / fall))
    return np.minimum(left, right)
