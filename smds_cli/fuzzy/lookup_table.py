"""A fuzzy system as a lookup table with multilinear (for two inputs, bilinear) interpolation,
its grid chosen for a stated error bound, and the table as C99 (``smds fis export --to lut``).

A table costs a few comparisons and one interpolation per call, whatever the system. Its grid:

1. per input, the nodes start at the range's ends and every corner of the input's trimf /
   trapmf sets inside it (where the surface may have a kink);
2. every cell is checked on a CHECK x CHECK (x ...) sub-grid of its interior, the engine
   against the interpolated table; each axis interval of a cell whose error passes half the
   bound (a safety factor for the points between the checks) is halved;
3. until no cell does; the largest error found on the last check is reported beside the bound
   (``smds fis export`` prints both; the tests hold the bound on 100,000 random inputs).

An input outside its range is taken at the range's nearest end and flagged
(SMDS_OUT_OF_RANGE): a table knows nothing beyond its grid.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.c_source import CType, comment_text, header_text, input_checks
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.system import FuzzySystem

DEFAULT_RELATIVE_ERROR = 0.005  # of each output's range, when no bound is given
CHECK = 8  # each cell is checked at fractions 1/8 .. 7/8 of its intervals
SAFETY = 0.5  # a cell is split while its checked error passes this share of the bound
MAX_ENTRIES = 1_000_000  # table values (nodes x outputs): 8 MB of doubles
MAX_ROUNDS = 30
JUMP_WIDTH = 1e-7  # a cell this narrow (of the input's range) that still misses the bound holds a jump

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


def _start_axes(system: FuzzySystem) -> list[np.ndarray]:
    axes = []
    for variable in system.inputs:
        low, high = variable.range
        corners = [p for t in variable.terms if t.shape in ("trimf", "trapmf") for p in t.params]
        inside = [p for p in corners if np.isfinite(p) and low < p < high]
        axes.append(np.unique(np.r_[low, high, inside]))
    return axes


def _check_points(axes: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
    """The sub-grid points of every cell (n, inputs) and, per input, each point's cell."""
    inner = np.arange(1, CHECK) / CHECK
    per_axis = [(np.repeat(np.arange(a.size - 1), inner.size), np.tile(inner, a.size - 1)) for a in axes]
    positions = [a[c] + f * (a[c + 1] - a[c]) for a, (c, f) in zip(axes, per_axis)]
    grids = np.meshgrid(*positions, indexing="ij")
    cell_grids = np.meshgrid(*[c for c, _ in per_axis], indexing="ij")
    return np.column_stack([g.ravel() for g in grids]), [c.ravel() for c in cell_grids]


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


def _edge_errors(
    system: FuzzySystem, axes: list[np.ndarray], values: np.ndarray, bound: np.ndarray
) -> list[np.ndarray]:
    """Per input, each interval's largest error of interpolating along it alone, on the lines
    through the nodes of the other inputs (in units of the bound)."""
    found = []
    inner = np.arange(1, CHECK) / CHECK
    for i, nodes in enumerate(axes):
        along = (nodes[:-1, None] + inner[None, :] * np.diff(nodes)[:, None]).ravel()
        lines = [a if k != i else along for k, a in enumerate(axes)]
        grids = np.meshgrid(*lines, indexing="ij")
        points = np.column_stack([g.ravel() for g in grids])
        error = (np.abs(_outputs(system, points) - interpolate(tuple(axes), values, points)) / bound).max(axis=1)
        error = np.moveaxis(error.reshape([len(line) for line in lines]), i, 0).reshape(nodes.size - 1, inner.size, -1)
        found.append(error.max(axis=(1, 2)))
    return found


def _split(system, axes: list[np.ndarray], values: np.ndarray, cells: list[np.ndarray], failing: np.ndarray, bound):
    """Halve, per input, the intervals of the failing cells along which the error lies (every
    input's, where the error lies along none alone)."""
    edges = _edge_errors(system, axes, values, bound)
    blamed = np.array([edge[cell[failing]] > SAFETY / 2 for edge, cell in zip(edges, cells)])
    nobody = ~blamed.any(axis=0)
    for i, nodes in enumerate(axes):
        split = np.unique(cells[i][failing][blamed[i] | nobody])
        axes[i] = np.sort(np.r_[nodes, (nodes[split] + nodes[split + 1]) / 2.0])


def build_lookup_table(system: FuzzySystem, max_error: float | None = None, progress: Progress = None) -> LookupTable:
    """The table whose checked error stays within half of ``max_error`` (in each output's
    unit; default DEFAULT_RELATIVE_ERROR of each output's range): steps 1-3 of the module."""
    bound = _bounds(system, max_error)
    axes = _start_axes(system)
    for round_number in range(1, MAX_ROUNDS + 1):
        entries = int(np.prod([a.size for a in axes])) * len(system.outputs)
        if entries > MAX_ENTRIES:
            raise SystemDefinitionError(
                f"a lookup table within {', '.join(f'{b:g}' for b in bound)} needs more than {MAX_ENTRIES:,} values: "
                "give a larger error bound"
            )
        values = _node_values(system, axes)
        points, cells = _check_points(axes)
        error = np.abs(_outputs(system, points) - interpolate(tuple(axes), values, points)) / bound
        worst = error.max(axis=1)
        if progress is not None:
            progress(round_number, MAX_ROUNDS)
        failing = worst > SAFETY
        if not failing.any():
            measured = tuple(float(v) for v in (error * bound).max(axis=0))
            return LookupTable(tuple(axes), values, tuple(float(b) for b in bound), measured, len(points))
        _check_not_a_jump(system, axes, points[failing][np.argmax(worst[failing])], float(worst.max()), bound)
        _split(system, axes, values, cells, failing, bound)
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


def _lut_body(system: FuzzySystem, table: LookupTable, ct: CType) -> list[str]:
    """The function: clip and flag the inputs, find each one's cell by halving, interpolate."""
    n_in, n_out = len(system.inputs), len(system.outputs)
    body = [
        f"int smds_evaluate(const {ct.real} *inputs, {ct.real} *outputs)",
        "{",
        *input_checks(system, ct, clip=True),
        f"    int cell[{n_in}];",
        f"    {ct.real} fraction[{n_in}];",
        "    int corner, o;",
    ]
    for i, a in enumerate(table.axes):
        body += [
            f"    {{ /* input {i}: the cell holding x[{i}], by halving */",
            f"        int lo = 0, hi = {a.size - 1};",
            "        while (hi - lo > 1) {",
            "            const int mid = (lo + hi) / 2;",
            f"            if (smds_nodes{i}[mid] <= x[{i}]) lo = mid; else hi = mid;",
            "        }",
            f"        cell[{i}] = lo;",
            f"        fraction[{i}] = (x[{i}] - smds_nodes{i}[lo]) / (smds_nodes{i}[lo + 1] - smds_nodes{i}[lo]);",
            "    }",
        ]
    return body + [
        f"    for (o = 0; o < {n_out}; ++o) outputs[o] = {ct.number(0.0)};",
        f"    for (corner = 0; corner < {2**n_in}; ++corner) {{",
        f"        {ct.real} weight = {ct.number(1.0)};",
        "        int at = 0;",
        f"        for (i = 0; i < {n_in}; ++i) {{",
        f"            const int up = (corner >> ({n_in - 1} - i)) & 1;",
        f"            weight *= up ? fraction[i] : {ct.number(1.0)} - fraction[i];",
        "            at += (cell[i] + up) * smds_stride[i];",
        "        }",
        f"        for (o = 0; o < {n_out}; ++o) outputs[o] += weight * smds_values[at * {n_out} + o];",
        "    }",
        "    return status;",
        "}",
        "",
    ]


def lut_c_files(system: FuzzySystem, table: LookupTable, header_name: str, real: str = "double") -> tuple[str, str]:
    """The (.h, .c) texts of the table: nodes, values and the interpolation, in ``real``."""
    ct = CType(real)  # type: ignore[arg-type]
    strides = np.cumprod([1] + [a.size for a in table.axes[::-1]])[::-1][1:].tolist()
    axis_lines = [
        f"static const {ct.real} smds_nodes{i}[{a.size}] = {ct.numbers(a)};" for i, a in enumerate(table.axes)
    ]
    bounds = ", ".join(
        f"{v.name} {b:g} (largest found {m:.3g})" for v, b, m in zip(system.outputs, table.bound, table.measured)
    )
    nodes = " x ".join(str(a.size) for a in table.axes)
    what = f"a lookup table of {nodes} nodes, multilinear; within {bounds}; {ct.real}"
    source = "\n".join(
        [
            f"/* {comment_text(header_name[:-2])}.c: the fuzzy system '{comment_text(system.name)}' as a lookup table "
            f"(smds fis export --to lut): {comment_text(what)}. */",
            "#include <math.h>",
            "",
            f'#include "{header_name}"',
            "",
            *axis_lines,
            f"static const int smds_stride[{len(system.inputs)}] = {{{', '.join(map(str, strides))}}};",
            f"static const {ct.real} smds_values[{table.values.size}] = {ct.numbers(table.values.ravel())};",
            "",
            *_lut_body(system, table, ct),
        ]
    )
    return header_text(system, header_name, ct, what, outside="lut"), source
