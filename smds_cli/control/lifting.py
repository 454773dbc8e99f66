"""The SMDS's lifting derivation (Figure 14, Tables 7-8).

An object of weight W lifted at CoF mu sits at its slip point, so Ft_s = W and Fn_s = W / (2 mu)
(eq. 6), and the SMDS gives the margin added there.

Weights lie in (0, MAX_WEIGHT_GF] (1e6 gf, a tonne-force, over a thousand times the paper's
heaviest object) as CoFs lie in (0, MAX_COF]; a CoF so small that a slip grip W / (2 mu) of the
grid is not a finite number (1e-310 at 1e6 gf) is refused naming the weight and the CoF.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_inputs
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.margins import MAX_COF, MAX_WEIGHT_GF, safety_margin_pct, slip_grip_force_gf

# The paper's measurement points (Tables 3-4 and 7-8).
PAPER_WEIGHTS_GF = (300.0, 500.0, 700.0, 900.0)
PAPER_COFS = (0.75, 0.55, 0.28, 0.14, 0.07)

MAX_GRID_POINTS = 1_000_000  # weights x CoFs of one lifting grid (Tables 7-8 have 20)

LIFT_COLUMNS = ["weight_gf", "cof", "fn_gf", "sm_gf", "sm_pct", "outside_range"]


def _shown(value: float) -> str:
    """A number as typed, in its shortest exact form: 1e-310, 1000001, 0.5."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def check_positive(
    values: Sequence[float] | np.ndarray, what: str, largest: float = np.inf, unit: str = ""
) -> np.ndarray:
    """The values as an array, or an error naming the first that is not a positive finite
    number up to ``largest`` (in ``unit``, such as " gf")."""
    array = np.asarray(values, dtype=float).reshape(-1)
    if array.size == 0:
        raise InputDataError(f"{what}: expected at least one value")
    for value in array:
        if not np.isfinite(value) or value <= 0:
            raise InputDataError(f"{what}: expected positive numbers, but got {_shown(value)}")
        if value > largest:
            raise InputDataError(f"{what}: expected values up to {largest:g}{unit}, but got {_shown(value)}")
    return array


def check_cofs(values: Sequence[float] | np.ndarray, what: str = "cofs") -> np.ndarray:
    """Coefficients of static friction in (0, MAX_COF], or an error naming the first that is not."""
    return check_positive(values, what, MAX_COF)


def check_weights(values: Sequence[float] | np.ndarray, what: str = "weights") -> np.ndarray:
    """Object weights in (0, MAX_WEIGHT_GF] gf, or an error naming the first that is not."""
    return check_positive(values, what, MAX_WEIGHT_GF, " gf")


def slip_grips_gf(weights_gf: np.ndarray, cofs: np.ndarray, what: str = "cofs") -> np.ndarray:
    """W / (2 mu) at paired points (eq. 6), or an error naming the first pair whose slip grip
    is not a finite number (a CoF so small that the division overflows); never a numpy warning."""
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        fn = slip_grip_force_gf(weights_gf, cofs)
    bad = np.flatnonzero(~np.isfinite(fn))
    if bad.size:
        weight, cof = float(weights_gf[bad[0]]), float(cofs[bad[0]])
        smallest = 10.0 ** math.ceil(math.log10(weight / 2 / np.finfo(float).max))  # a power of ten that fits
        raise InputDataError(
            f"{what}: the slip grip W / (2 mu) of {_shown(weight)} gf at CoF {_shown(cof)} is not a finite number; "
            f"expected CoFs of at least {smallest:g} at this weight"
        )
    return fn


def check_lift(
    weights_gf: Sequence[float] | np.ndarray,
    cofs: Sequence[float] | np.ndarray,
    names: tuple[str, str] = ("weights", "cofs"),
) -> tuple[np.ndarray, np.ndarray]:
    """The weights and CoFs of a lifting grid, checked: each in its range, at most MAX_GRID_POINTS
    pairs (the grid grows as their product), and every slip grip W / (2 mu) of the grid finite;
    errors name ``names`` (the command line's options)."""
    weights = check_weights(weights_gf, names[0])
    frictions = check_cofs(cofs, names[1])
    if weights.size * frictions.size > MAX_GRID_POINTS:
        raise InputDataError(
            f"{names[0]}, {names[1]}: {weights.size:,} weights x {frictions.size:,} CoFs are "
            f"{weights.size * frictions.size:,} points, more than the {MAX_GRID_POINTS:,} of one lifting grid"
        )
    slip_grips_gf(np.full(frictions.size, weights.max()), frictions, names[1])  # the largest W / (2 mu)
    return weights, frictions


def margin_rates_pct(sm_gf: np.ndarray, weights_gf: np.ndarray, cofs: np.ndarray) -> np.ndarray:
    """Sm% = 2 mu Sm / W x 100 (eq. 7) at each point, or an error naming the first weight so small
    that it is not a finite number (1e-320 gf), never a numpy warning."""
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        pct = safety_margin_pct(sm_gf, weights_gf, cofs)
    bad = np.flatnonzero(~np.isfinite(pct) & np.isfinite(sm_gf))
    if bad.size:
        k = bad[0]
        raise InputDataError(
            f"weights: the Sm% (eq. 7) of {_shown(weights_gf[k])} gf at CoF {_shown(cofs[k])}, "
            f"2 mu Sm / W x 100 with Sm = {sm_gf[k]:.4g} gf, is not a finite number: the weight is too small"
        )
    return pct


def lift_margins(
    system: FuzzySystem, weights_gf: np.ndarray, cofs: np.ndarray, output: str | None = None
) -> pd.DataFrame:
    """The lifting derivation at paired points: row k is weight k lifted at CoF k.

    Columns: ``weight_gf, cof, fn_gf`` (the slip grip force W / 2 mu, eq. 6 with Ft_s = W),
    ``sm_gf`` (the SMDS output) and ``sm_pct`` (eq. 7), unrounded, and ``outside_range``: an
    input beyond the SMDS's declared range (the paper's 0.07 and 0.14 CoF cells ask for up to
    6429 gf of a 2800 gf range), evaluated as MATLAB does and flagged, not warned about. The
    system's inputs are matched by name (Ft_s, Fn_s), in whatever order it lists them, and the
    margin is its output named ``output`` (default Sm_s, or its only output).
    """
    weights = np.asarray(weights_gf, dtype=float)
    frictions = np.asarray(cofs, dtype=float)
    fn = slip_grips_gf(weights, frictions)
    column = margin_output_index(system, output)
    evaluation = evaluate(system, slip_point_inputs(system, weights, fn), warn=False, keep_firing=False)
    sm = evaluation.outputs[:, column]
    return pd.DataFrame(
        {
            "weight_gf": weights,
            "cof": frictions,
            "fn_gf": fn,
            "sm_gf": sm,
            "sm_pct": margin_rates_pct(sm, weights, frictions),
            "outside_range": evaluation.out_of_range.any(axis=1),
        },
        columns=LIFT_COLUMNS,
    )


def simulate_lift(
    system: FuzzySystem,
    weights_gf: Sequence[float] | np.ndarray = PAPER_WEIGHTS_GF,
    cofs: Sequence[float] | np.ndarray = PAPER_COFS,
    output: str | None = None,
) -> pd.DataFrame:
    """The lifting derivation (Figure 14, Tables 7-8) on the grid of weights x CoFs, CoF-major;
    the margin is read from ``output`` (see :func:`lift_margins`)."""
    weights, frictions = check_lift(weights_gf, cofs)
    cof_grid, weight_grid = (a.ravel() for a in np.meshgrid(frictions, weights, indexing="ij"))
    return lift_margins(system, weight_grid, cof_grid, output)
