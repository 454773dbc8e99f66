"""A fuzzy system as a lookup table with multilinear (for two inputs, bilinear) interpolation,
its grid chosen for a stated error bound (``smds fis export --to lut``; the C text is
:mod:`smds_cli.fuzzy.c_lookup_table`).

A table costs a few comparisons and one interpolation per call, whatever the system. Its grid:

1. per input, the nodes start at the range's ends and, inside it, where each of the input's
   sets changes form: every corner of a trimf / trapmf / pimf, the ends and middle of an smf /
   zmf, a Gaussian's centre and 1, 2 and 3 standard deviations either side, a bell's centre
   and half, one and two widths either side, a sigmoid's centre and 1, 2 and 4 over its slope
   either side (so that no narrow set lies unseen between two checks);
2. every cell is checked on a CHECK x CHECK (x ...) sub-grid of its interior, the engine
   against the interpolated table; each axis interval of a cell whose error passes half the
   bound (a safety factor for the points between the checks) is halved;
3. until no cell does; the largest error found on the last check is reported beside the bound
   (``smds fis export`` prints both; the tests hold the bound on 100,000 random inputs).

The check is evaluated CHUNK_POINTS at a time, and a grid whose values or check points pass
MAX_ENTRIES or MAX_CHECK_POINTS is refused before anything is allocated for it: memory and time
stay bounded whatever the system (a system of ten inputs is refused at once). An input outside
its range is taken at the range's nearest end and flagged (SMDS_OUT_OF_RANGE): a table knows
nothing beyond its grid.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.system import FuzzySystem, Term

DEFAULT_RELATIVE_ERROR = 0.005  # of each output's range, when no bound is given
CHECK = 8  # each cell is checked at fractions 1/8 .. 7/8 of its intervals
SAFETY = 0.5  # a cell is split while its checked error passes this share of the bound
MAX_ENTRIES = 1_000_000  # table values (nodes x outputs): 8 MB of doubles
MAX_CHECK_POINTS = 20_000_000  # engine evaluations a round (about 20 s on one idle core)
CHUNK_POINTS = 250_000  # check points evaluated at once: a few MB whatever the grid
MAX_ROUNDS = 30
JUMP_WIDTH = 1e-7  # a cell this narrow (of the input's range) that still misses the bound holds a jump
GAUSS_STEPS = (-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0)  # standard deviations about a Gaussian's centre
BELL_STEPS = (-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0)  # widths about a bell's centre
SIGMOID_STEPS = (-4.0, -2.0, -1.0, 0.0, 1.0, 2.0, 4.0)  # over the slope, about a sigmoid's centre

Progress = Callable[[int, int], None] | None


@dataclass(frozen=True)
class LookupTable:
    """Node positions per input, the outputs at every node (nodes..., outputs), the stated
    bound per output and the largest error found on the last check (``checked`` points)."""

    axes: tuple[np.ndarray, ...]
    values: np.ndarray
    bound: tuple[float, ...]
    measured: tuple[float, ...]
    checked: int

    @property
    def entries(self) -> int:
        return int(self.values.size)


def interpolate(axes: tuple[np.ndarray, ...], values: np.ndarray, inputs: np.ndarray) -> np.ndarray:
    """Multilinear interpolation of ``values`` (nodes..., outputs) at ``inputs`` (n, inputs),
    each input taken at its range's nearest end beyond it."""
    inputs = np.asarray(inputs, dtype=float)
    cells, fractions = [], []
    for i, nodes in enumerate(axes):
        x = np.clip(inputs[:, i], nodes[0], nodes[-1])
        cell = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
        cells.append(cell)
        fractions.append((x - nodes[cell]) / (nodes[cell + 1] - nodes[cell]))
    result = np.zeros((inputs.shape[0], values.shape[-1]))
    for corner in itertools.product((0, 1), repeat=len(axes)):
        weight = np.ones(inputs.shape[0])
        for f, up in zip(fractions, corner):
            weight = weight * (f if up else 1.0 - f)
        index = tuple(c + up for c, up in zip(cells, corner))
        result += weight[:, None] * values[index]
    return result


def _outputs(system: FuzzySystem, inputs: np.ndarray) -> np.ndarray:
    """The engine's outputs, without its warnings: where no rule fires the table holds the
    middle of the range, as the engine gives it."""
    return evaluate(system, inputs, warn=False, keep_firing=False).outputs


def _sigmoid_features(slope: float, centre: float) -> list[float]:
    return [centre + k / abs(slope) for k in SIGMOID_STEPS] if slope != 0 else []


def feature_points(term: Term) -> list[float]:
    """Where a set changes form (step 1 of the module): its corners, or its centre and the
    points about it where its curve bends most."""
    p = [float(v) for v in term.params]
    if term.shape in ("trimf", "trapmf"):
        return p
    if term.shape in ("pimf", "smf", "zmf"):
        return p + [(p[0] + p[1]) / 2.0] + ([(p[2] + p[3]) / 2.0] if term.shape == "pimf" else [])
    if term.shape == "gaussmf":
        return [p[1] + k * abs(p[0]) for k in GAUSS_STEPS]
    if term.shape == "gauss2mf":
        return [p[1] + k * abs(p[0]) for k in GAUSS_STEPS if k <= 0] + [
            p[3] + k * abs(p[2]) for k in GAUSS_STEPS if k >= 0
        ]
    if term.shape == "gbellmf":
        return [p[2] + k * abs(p[0]) for k in BELL_STEPS]
    if term.shape == "sigmf":
        return _sigmoid_features(p[0], p[1])
    return _sigmoid_features(p[0], p[1]) + _sigmoid_features(p[2], p[3])  # dsigmf, psigmf


def _start_axes(system: FuzzySystem) -> list[np.ndarray]:
    axes = []
    for variable in system.inputs:
        low, high = variable.range
        features = [x for term in variable.terms for x in feature_points(term)]
        inside = [x for x in features if np.isfinite(x) and low < x < high]
        axes.append(np.unique(np.r_[low, high, inside]))
    return axes


def _node_values(system: FuzzySystem, axes: list[np.ndarray]) -> np.ndarray:
    grids = np.meshgrid(*axes, indexing="ij")
    nodes = np.column_stack([g.ravel() for g in grids])
    return _outputs(system, nodes).reshape(*[a.size for a in axes], len(system.outputs))


def _bounds(system: FuzzySystem, max_error: float | None) -> np.ndarray:
    if max_error is not None:
        if not (np.isfinite(max_error) and max_error > 0):
            raise SystemDefinitionError(
                f"the lookup table's error bound must be a positive number, but got {max_error}"
            )
        return np.full(len(system.outputs), float(max_error))
    return np.array([DEFAULT_RELATIVE_ERROR * (v.range[1] - v.range[0]) for v in system.outputs])


@dataclass(frozen=True)
class GridErrors:
    """The engine against the table on a tensor grid of points: the largest error (in units
    of the bound) in each group of points, the point of the largest, and each output's largest
    error (in its unit)."""

    worst: np.ndarray
    where: np.ndarray
    measured: np.ndarray


def _grid_errors(system, axes, values, bound, lines: list[np.ndarray], groups: list[np.ndarray]) -> GridErrors:
    """The errors on the grid ``lines`` (per input, its positions), each point's group being
    its positions' ``groups`` (per input, a group index per position), CHUNK_POINTS at a time."""
    shape = [len(line) for line in lines]
    worst = np.zeros([int(g.max()) + 1 for g in groups])
    where, largest, measured = np.array([line[0] for line in lines]), -1.0, np.zeros(len(system.outputs))
    total = math.prod(shape)
    for start in range(0, total, CHUNK_POINTS):
        index = np.unravel_index(np.arange(start, min(total, start + CHUNK_POINTS)), shape)
        points = np.column_stack([line[k] for line, k in zip(lines, index)])
        error = np.abs(_outputs(system, points) - interpolate(tuple(axes), values, points))
        measured = np.maximum(measured, error.max(axis=0))
        scaled = (error / bound).max(axis=1)
        np.maximum.at(worst, tuple(g[k] for g, k in zip(groups, index)), scaled)
        if scaled.max() > largest:
            largest, where = float(scaled.max()), points[int(np.argmax(scaled))]
    return GridErrors(worst, where, measured)


def _interior(nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The check positions inside every interval of ``nodes`` and each one's interval."""
    inner = np.arange(1, CHECK) / CHECK
    return (nodes[:-1, None] + inner[None, :] * np.diff(nodes)[:, None]).ravel(), np.repeat(
        np.arange(nodes.size - 1), inner.size
    )


def _cell_errors(system, axes: list[np.ndarray], values: np.ndarray, bound) -> GridErrors:
    """Step 2: each cell's largest error on its CHECK x CHECK (x ...) interior sub-grid."""
    interiors = [_interior(nodes) for nodes in axes]
    return _grid_errors(system, axes, values, bound, [p for p, _ in interiors], [c for _, c in interiors])


def _edge_errors(system, axes: list[np.ndarray], values: np.ndarray, bound) -> list[np.ndarray]:
    """Per input, each interval's largest error of interpolating along it alone, on the lines
    through the nodes of the other inputs (in units of the bound)."""
    found = []
    for i, nodes in enumerate(axes):
        along, intervals = _interior(nodes)
        lines = [a if k != i else along for k, a in enumerate(axes)]
        groups = [np.zeros(a.size, dtype=int) if k != i else intervals for k, a in enumerate(axes)]
        found.append(_grid_errors(system, axes, values, bound, lines, groups).worst.reshape(-1))
    return found


def _split(system, axes: list[np.ndarray], values: np.ndarray, failing: np.ndarray, bound) -> None:
    """Halve, per input, the intervals of the failing cells (rows of cell indices) along which
    the error lies (every input's, where the error lies along none alone)."""
    edges = _edge_errors(system, axes, values, bound)
    blamed = np.array([edge[failing[:, i]] > SAFETY / 2 for i, edge in enumerate(edges)])
    nobody = ~blamed.any(axis=0)
    for i, nodes in enumerate(axes):
        split = np.unique(failing[:, i][blamed[i] | nobody])
        axes[i] = np.sort(np.r_[nodes, (nodes[split] + nodes[split + 1]) / 2.0])


def _check_size(system: FuzzySystem, axes: list[np.ndarray], bound: np.ndarray) -> int:
    """Refuse, before anything is allocated, a grid of more than MAX_ENTRIES values or more
    than MAX_CHECK_POINTS check points; the number of check points."""
    entries = math.prod(a.size for a in axes) * len(system.outputs)
    checks = math.prod((a.size - 1) * (CHECK - 1) for a in axes)
    within = ", ".join(f"{b:g}" for b in bound)
    if entries > MAX_ENTRIES:
        raise SystemDefinitionError(
            f"a lookup table within {within} needs more than {MAX_ENTRIES:,} values: give a larger error bound"
        )
    if checks > MAX_CHECK_POINTS:
        raise SystemDefinitionError(
            f"a lookup table of {len(axes)} input(s) within {within} needs {checks:.3g} check points, more than "
            f"{MAX_CHECK_POINTS:,}: give a larger error bound, or export the system as C instead of a table"
        )
    return checks


def build_lookup_table(system: FuzzySystem, max_error: float | None = None, progress: Progress = None) -> LookupTable:
    """The table whose checked error stays within half of ``max_error`` (in each output's
    unit; default DEFAULT_RELATIVE_ERROR of each output's range): steps 1-3 of the module."""
    bound = _bounds(system, max_error)
    axes = _start_axes(system)
    for round_number in range(1, MAX_ROUNDS + 1):
        checks = _check_size(system, axes, bound)
        values = _node_values(system, axes)
        found = _cell_errors(system, axes, values, bound)
        if progress is not None:
            progress(round_number, MAX_ROUNDS)
        failing = np.argwhere(found.worst > SAFETY)
        if not len(failing):
            measured = tuple(float(v) for v in found.measured)
            return LookupTable(tuple(axes), values, tuple(float(b) for b in bound), measured, checks)
        _check_not_a_jump(system, axes, found.where, float(found.worst.max()), bound)
        _split(system, axes, values, failing, bound)
    raise SystemDefinitionError(f"no lookup table within the bound after {MAX_ROUNDS} refinements")


def _check_not_a_jump(system: FuzzySystem, axes: list[np.ndarray], where: np.ndarray, worst: float, bound) -> None:
    """Refuse, naming the place, a surface that still misses the bound in a cell narrower than
    JUMP_WIDTH of an input's range: the output jumps there (no refinement can hold it)."""
    for i, (nodes, variable) in enumerate(zip(axes, system.inputs)):
        k = int(np.clip(np.searchsorted(nodes, where[i]) - 1, 0, nodes.size - 2))
        if nodes[k + 1] - nodes[k] < JUMP_WIDTH * (variable.range[1] - variable.range[0]):
            at = ", ".join(f"{v.name} = {x:.6g}" for v, x in zip(system.inputs, where))
            raise SystemDefinitionError(
                f"the output jumps near {at} (by {worst * float(np.max(bound)):.3g} or more): a lookup table "
                "cannot hold it within the bound"
            )
