"""Whether a system's output depends on how its output is sampled: the surface at several
sample counts and with the continuous centroid, side by side (build-fis's resolution table).

MATLAB's centroid is a sum over ``points`` samples of the output range (101 by default, and the
only count a .fis file implies); fuzzylite integrates by the midpoint rule, scikit-fuzzy the
piecewise-linear set between samples, an embedded engine as its author chose. A system whose
output holds at every such choice is one the paper's readers can run anywhere.

The continuous centroid of a Mamdani output with trimf / trapmf sets is computed exactly: the
aggregated set is piecewise linear, so

1. take every corner of the output's sets inside its range, the range's ends, and (min
   implication) where each set's flanks meet its clipping level;
2. between neighbouring points every implied set is linear: add the points where two of them
   cross (max aggregation), after which their maximum (or sum) is linear between points;
3. integrate mu and x mu over each piece in closed form (a trapezoid and its first moment).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from smds_cli.design.monotone import falls_of, input_grid
from smds_cli.errors import DesignError
from smds_cli.fuzzy.system import FuzzySystem

RESOLUTIONS = (101, 201, 1001)  # MATLAB's default, and two finer samplings
CONTINUOUS = "continuous"
CHUNK_CASES = 512  # cases per pass of the exact centroid: its arrays grow with sets squared


def with_points(system: FuzzySystem, points: int) -> FuzzySystem:
    """The same system sampled at ``points`` output values."""
    return dataclasses.replace(system, points=points)


def _trapezoids(system: FuzzySystem, output: int) -> np.ndarray:
    """(sets, 4) corners a, b, c, d of the output's sets, or an error naming what is not one."""
    variable = system.outputs[output]
    corners: list[tuple[float, ...]] = []
    for term in variable.terms:
        if term.shape == "trimf":
            corners.append((term.params[0], term.params[1], term.params[1], term.params[2]))
        elif term.shape == "trapmf":
            corners.append(tuple(term.params))
        else:
            raise DesignError(f"the continuous centroid needs trimf or trapmf sets, but {term.name!r} is {term.shape}")
    return np.array(corners, dtype=float)


def _set_strengths(system: FuzzySystem, inputs: np.ndarray, output: int) -> np.ndarray:
    """(cases, sets) each output set's strength: the strongest rule (max aggregation) or the
    rules' sum (sum aggregation with prod implication, where sum_r w_r T = (sum_r w_r) T)."""
    supported = system.aggregation == "max" or (system.aggregation, system.implication) == ("sum", "prod")
    if system.type != "mamdani" or not supported:
        raise DesignError(
            "the continuous centroid needs a Mamdani system with max aggregation, or sum with prod implication"
        )
    firing = system.evaluate_detailed(inputs).firing_strengths
    strengths = np.zeros((firing.shape[0], len(system.outputs[output].terms)))
    for r, rule in enumerate(system.rules):
        k = rule.consequent[output]
        if k < 0:
            raise DesignError(f"the continuous centroid cannot take rule {r + 1}'s NOT consequent")
        if k > 0:
            combine = np.maximum if system.aggregation == "max" else np.add
            strengths[:, k - 1] = combine(strengths[:, k - 1], firing[:, r])
    return strengths


def _shapes(corners: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(cases, points, sets) MATLAB's trapmf of every set at x (cases, points) at once: the
    smaller of the two flanks' lines, within [0, 1]; a shoulder (a == b, c == d, an infinite
    foot) has no flank on its side."""
    a, b, c, d = corners.T
    x = x[:, :, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        rising = np.where(np.isfinite(a) & (b > a), (x - a) / (b - a), np.where(x < a, 0.0, 1.0))
        falling = np.where(np.isfinite(d) & (d > c), (d - x) / (d - c), np.where(x > d, 0.0, 1.0))
    return np.clip(np.minimum(rising, falling), 0.0, 1.0)


def _implied(system: FuzzySystem, corners: np.ndarray, strengths: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(cases, points, sets) each implied set at x (cases, points)."""
    shapes = _shapes(corners, x)
    w = strengths[:, None, :]
    return np.minimum(w, shapes) if system.implication == "min" else w * shapes


def _base_points(system: FuzzySystem, corners: np.ndarray, strengths: np.ndarray, low: float, high: float):
    """Step 1 for each case: (cases, points), unsorted, NaN-free."""
    n = strengths.shape[0]
    fixed = corners[np.isfinite(corners)]
    fixed = np.r_[low, high, fixed[(fixed > low) & (fixed < high)]]
    points = [np.broadcast_to(fixed, (n, fixed.size))]
    if system.implication == "min":
        a, b, c, d = corners.T
        with np.errstate(invalid="ignore"):
            rising = np.where(np.isfinite(a) & (b > a), a + strengths * (b - a), low)
            falling = np.where(np.isfinite(d) & (d > c), d - strengths * (d - c), low)
        points += [rising, falling]
    return np.clip(np.concatenate(points, axis=1), low, high)


def _overlapping_pairs(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pairs of sets whose supports overlap: only they can cross."""
    first, second = np.triu_indices(len(corners), k=1)
    overlap = np.maximum(corners[first, 0], corners[second, 0]) < np.minimum(corners[first, 3], corners[second, 3])
    return first[overlap], second[overlap]


def _crossings(x: np.ndarray, values: np.ndarray, pairs: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Step 2: (cases, pieces * pairs) where two implied sets cross inside a piece (else NaN)."""
    first, second = pairs
    x1, x2 = x[:, :-1, None], x[:, 1:, None]
    before = values[:, :-1, first] - values[:, :-1, second]
    after = values[:, 1:, first] - values[:, 1:, second]
    with np.errstate(invalid="ignore", divide="ignore"):
        cross = np.where(before * after < 0, x1 + (x2 - x1) * before / (before - after), np.nan)
    return cross.reshape(x.shape[0], -1)


def _exact_chunk(system: FuzzySystem, corners: np.ndarray, strengths: np.ndarray, output: int) -> np.ndarray:
    low, high = system.outputs[output].range
    x = np.sort(_base_points(system, corners, strengths, low, high), axis=1)
    if system.aggregation == "max":
        crossings = _crossings(x, _implied(system, corners, strengths, x), _overlapping_pairs(corners))
        x = np.concatenate([x, crossings], axis=1)
        x = np.sort(np.where(np.isnan(x), high, x), axis=1)
    implied = _implied(system, corners, strengths, x)
    mu = implied.max(axis=2) if system.aggregation == "max" else implied.sum(axis=2)
    x1, x2, m1, m2 = x[:, :-1], x[:, 1:], mu[:, :-1], mu[:, 1:]
    width = x2 - x1
    area = (width * (m1 + m2) / 2.0).sum(axis=1)
    moment = (width * (2 * x1 * m1 + x1 * m2 + x2 * m1 + 2 * x2 * m2) / 6.0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(area > 0, moment / area, (low + high) / 2.0)


def continuous_centroid(system: FuzzySystem, inputs: np.ndarray, output: int = 0) -> np.ndarray:
    """The exact centroid (an integral, not a sum over samples) of a Mamdani output whose sets
    are trimf / trapmf, at each case of ``inputs``; the middle of the range where nothing fires."""
    corners = _trapezoids(system, output)
    strengths = _set_strengths(system, np.asarray(inputs, dtype=float), output)
    return np.concatenate(
        [
            _exact_chunk(system, corners, strengths[start : start + CHUNK_CASES], output)
            for start in range(0, strengths.shape[0], CHUNK_CASES)
        ]
    )


def resolution_surfaces(system: FuzzySystem, resolution: int = 61) -> dict[str, np.ndarray]:
    """The first output on a resolution x resolution grid at each of RESOLUTIONS samples and
    with the continuous centroid (where it can be computed); a Sugeno system has no samples."""
    _, cases = input_grid(system, resolution)
    if system.type == "sugeno":
        return {"none (Sugeno)": system.evaluate(cases)[:, 0]}
    surfaces = {f"{n} points": with_points(system, n).evaluate(cases)[:, 0] for n in RESOLUTIONS}
    try:
        surfaces[CONTINUOUS] = continuous_centroid(system, cases)
    except DesignError:
        pass  # not piecewise linear: the sampled rows still say how it moves
    return surfaces


def resolution_table(systems: dict[str, FuzzySystem], resolution: int = 61) -> pd.DataFrame:
    """For each system and output sampling: how far the surface moves from the system's own
    (``points``) on a resolution x resolution grid, and whether it still rises everywhere."""
    rows = []
    for label, system in systems.items():
        _, cases = input_grid(system, resolution)
        own = system.evaluate(cases)[:, 0]
        for sampling, surface in resolution_surfaces(system, resolution).items():
            found = falls_of(system, surface, resolution)
            rows.append(
                {
                    "system": label,
                    "output_samples": sampling,
                    "largest_move_gf": float(np.max(np.abs(surface - own))),
                    "falls": found.n_falls,
                    "largest_fall_gf": found.largest_fall_gf,
                    "monotone": found.monotone,
                }
            )
    return pd.DataFrame(rows)
