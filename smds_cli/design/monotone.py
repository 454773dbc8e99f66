"""A monotone output surface by construction, at every output resolution: the designed layout,
its proof, and the measure of how a system's surface falls.

A min-max Mamdani system with a centroid is not monotone in general, even when its rule table
is: operators and output sets matter as much as the rules (Van Broekhoven & De Baets, IEEE
Trans. Fuzzy Systems, 2009). The paper's own SMDS falls in 896 of the 7,320 steps of a 61 x 61
grid over its inputs (:func:`surface_monotonicity` measures it). The designed systems use a
layout that is monotone whatever the data, and whose output does not depend on how the output
is sampled:

- inputs: Ruspini partitions (shoulder, triangles, shoulder; the degrees sum to 1), the outer
  shoulders open to -inf and +inf so that they do for every real input;
- AND prod: rule (i, j) fires with mu_i(Ft) nu_j(Fn), and these strengths sum to 1;
- output: equal triangles of half-width h, each whole inside the output range, with implication
  prod and aggregation sum (an additive fuzzy system: Kosko, *Fuzzy Engineering*, 1997);
- each cell one rule, or two with neighbouring sets and weights 1 - share and share
  (:mod:`smds_cli.design.output_sets`), and the cells' values non-decreasing along each input.

Proof:

1. With prod implication and sum aggregation the aggregated set is sum_r w_r T_r(x) (w_r: the
   rule's strength times its weight), so the centroid is sum_r w_r M_r / sum_r w_r A_r, where
   A_r and M_r are the area and moment of rule r's set: sums over the samples, sum_x T(x) and
   sum_x x T(x), for MATLAB's discrete centroid; integrals for the continuous one.
2. A triangle of centre c and half-width h = m d (m whole) sampled every d, at any offset u in
   [0, 1) of the samples, has A = m and M = c m: the samples within h of c sit at c + (k - u) d,
   k = 1-m..m, and sum_k (1 - |k - u| / m) = 2m - (m (m+1) / 2 + m (m-1) / 2) / m = m, while the
   moment about c is d (g(1-u) - g(u)) with g(v) = sum_(i<m) (i + v)(1 - (i + v) / m), which
   works out to a constant plus v (1 - v), the same at v and 1 - v: it is 0. The integrals are
   A = h and M = c h. Every set has the same A, so the centroid is sum_r w_r c_r / sum_r w_r:
   the weighted mean of the rules' centres, at every resolution whose step divides h.
3. The two rules of a cell share its strength s: they add s ((1 - share) c_k + share c_(k+1)) =
   s v_ij to the mean's numerator and s to its denominator. With prod AND the strengths sum to
   1, so the output is sum_ij mu_i(Ft) nu_j(Fn) v_ij: the bilinear interpolation of the table on
   the grid of characteristic points (constant beyond the outer ones on every side, where one
   set holds).
4. Between characteristic points i and i+1 of Ft_s the derivative is
   sum_j nu_j(Fn) (v_(i+1)j - v_ij) / (k_(i+1) - k_i) >= 0 when every column is non-decreasing
   (Fn_s likewise with the rows). The surface is continuous, so it is non-decreasing over the
   whole input box, at 101, 201 or 1001 samples, in the continuous centroid, and in the
   zero-order Sugeno form with the same rules (wtaver), which is the same weighted mean.

The step in 2 is why the sets are whole, equal and h = 12 steps of a 100-step range: a set cut
by the range's end, or a set clipped (min implication) instead of scaled, has an area that
depends on where the samples fall, and the centroid then moves with the resolution
(docs/design.md measures a layout that did). MATLAB's min AND would need more: the weighted
mean of a monotone table with min strengths dips unless each 2 x 2 block is balanced.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smds_cli.fuzzy.system import FuzzySystem

FALL_TOLERANCE_GF = 1e-9  # rounding in the centroid's sums, far below any real fall


def monotone_constraints(rows: int, columns: int) -> np.ndarray:
    """The table's steps as ``M @ table.ravel()``: each step along a row, then each down a
    column (every entry >= 0 for a non-decreasing table)."""
    index = np.arange(rows * columns).reshape(rows, columns)
    pieces = []
    for high, low in ((index[:, 1:], index[:, :-1]), (index[1:, :], index[:-1, :])):
        block = np.zeros((high.size, rows * columns))
        block[np.arange(high.size), high.ravel()] = 1.0
        block[np.arange(high.size), low.ravel()] = -1.0
        pieces.append(block)
    return np.vstack(pieces)


def is_monotone_table(table: np.ndarray, step: float = 0.0) -> bool:
    """Whether a table rises by at least ``step`` along each row and down each column."""
    table = np.asarray(table, dtype=float)
    return bool((monotone_constraints(*table.shape) @ table.ravel() >= step).all())


@dataclass(frozen=True)
class Monotonicity:
    """How a two-input system's output behaves along a grid over its input ranges.

    ``n_steps`` neighbouring pairs were compared along each input; ``n_falls`` of them fall by
    more than rounding; ``largest_fall_gf`` is the largest fall and ``where`` its inputs.
    """

    resolution: int
    n_steps: int
    n_falls: int
    largest_fall_gf: float
    where: tuple[float, float, str]

    @property
    def monotone(self) -> bool:
        return self.n_falls == 0


def input_grid(system: FuzzySystem, resolution: int = 61) -> tuple[np.ndarray, np.ndarray]:
    """The two inputs' grids (``resolution`` values each, ends included) and the grid's cases
    (first input slowest), as :func:`surface_monotonicity` evaluates them."""
    first, second = system.inputs
    x, y = np.linspace(*first.range, resolution), np.linspace(*second.range, resolution)
    grid_x, grid_y = np.meshgrid(x, y, indexing="ij")
    return np.vstack([x, y]), np.column_stack([grid_x.ravel(), grid_y.ravel()])


def falls_of(system: FuzzySystem, surface: np.ndarray, resolution: int = 61) -> Monotonicity:
    """Count the falls of a surface (resolution x resolution, first input down) of ``system``."""
    axes, _ = input_grid(system, resolution)
    z = np.asarray(surface, dtype=float).reshape(resolution, resolution)
    along_first, along_second = np.diff(z, axis=0), np.diff(z, axis=1)
    falls = int((along_first < -FALL_TOLERANCE_GF).sum() + (along_second < -FALL_TOLERANCE_GF).sum())
    names = [v.name for v in system.inputs]
    if along_first.min() <= along_second.min():
        i, j = np.unravel_index(int(along_first.argmin()), along_first.shape)
        largest, where = -float(along_first[i, j]), (float(axes[0, i]), float(axes[1, j]), names[0])
    else:
        i, j = np.unravel_index(int(along_second.argmin()), along_second.shape)
        largest, where = -float(along_second[i, j]), (float(axes[0, i]), float(axes[1, j]), names[1])
    steps = along_first.size + along_second.size
    return Monotonicity(resolution, steps, falls, largest if largest > 0 else 0.0, where)


def surface_monotonicity(system: FuzzySystem, resolution: int = 61) -> Monotonicity:
    """Evaluate the surface on a resolution x resolution grid (one batch) and count the falls."""
    _, cases = input_grid(system, resolution)
    return falls_of(system, system.evaluate(cases)[:, 0], resolution)
