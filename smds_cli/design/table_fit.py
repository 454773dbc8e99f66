"""The designed rule table: the least-absolute-deviation fit to the human points inside the
monotone layout, pulled towards a smooth surface (step 4 of :mod:`smds_cli.design.build`).

1. A smooth surface through the points, Sm = a + b Ft + c Fn + d Ft Fn with b, c, d >= 0
   (least squares): it rises with both inputs, and Sm% = 100 Sm / Fn then varies with mu and W
   about as Table 4 does. It is read at every cell's characteristic points.
2. The table v (gf) is the linear program
       minimise  mean_n |sum_c phi_nc v_c - m_n|  +  smoothing * mean_c |v_c - p_c|
   with phi_nc cell c's strength at point n (the designed output is sum_c phi_nc v_c, the
   bilinear interpolation of the table; :mod:`smds_cli.design.monotone`), m_n the point's
   margin and p_c the surface, subject to every step along a row and down a column being at
   least MIN_STEP_GF and every cell at least MIN_MARGIN_GF (so that the closed loop always
   adds grip).
3. The solution is rounded to 1e-6 gf, so the result does not hinge on an optimiser's last bits.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import linprog, lsq_linear

from smds_cli.design.monotone import is_monotone_table, monotone_constraints
from smds_cli.design.partitions import characteristic_points
from smds_cli.design.sets import DesignSets
from smds_cli.errors import DesignError

MIN_STEP_GF = 1.0  # each cell this much above its neighbour before it along either input
MIN_MARGIN_GF = 1.0  # every cell adds at least this much grip
DECIMALS = 6  # the program's data and solution are rounded to 1e-6 gf: no last-bit effects


def _surface_features(ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
    ft_gf, fn_gf = np.asarray(ft_gf, dtype=float), np.asarray(fn_gf, dtype=float)
    return np.column_stack([np.ones_like(ft_gf), ft_gf, fn_gf, ft_gf * fn_gf])


def smooth_surface(points: pd.DataFrame) -> np.ndarray:
    """Step 1: the coefficients a, b, c, d of Sm = a + b Ft + c Fn + d Ft Fn (b, c, d >= 0)."""
    features = _surface_features(points["weight_gf"], points["fn_gf"])
    bounds = ([-np.inf, 0.0, 0.0, 0.0], [np.inf] * 4)
    return lsq_linear(features, points["sm_gf"].to_numpy(float), bounds=bounds).x


def cell_strengths(sets: DesignSets, ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
    """(points, cells) firing strengths mu_i(Ft) nu_j(Fn) (AND prod), cells in Table 5's order."""
    ft_degrees = np.array([t.membership(np.asarray(ft_gf, dtype=float)) for t in sets.ft.terms]).T
    fn_degrees = np.array([t.membership(np.asarray(fn_gf, dtype=float)) for t in sets.fn.terms]).T
    return (ft_degrees[:, :, None] * fn_degrees[:, None, :]).reshape(len(ft_degrees), -1)


class TableProblem:
    """Step 2's linear program for one set of training points, solvable for any smoothing."""

    def __init__(self, points: pd.DataFrame, sets: DesignSets):
        self.shape = (len(sets.ft.terms), len(sets.fn.terms))
        shares = np.round(cell_strengths(sets, points["weight_gf"], points["fn_gf"]), 12)
        targets = np.round(points["sm_gf"].to_numpy(float), DECIMALS)
        ft_grid, fn_grid = np.meshgrid(characteristic_points(sets.ft), characteristic_points(sets.fn), indexing="ij")
        surface = _surface_features(ft_grid.ravel(), fn_grid.ravel()) @ smooth_surface(points)
        prior = np.round(np.maximum(surface, MIN_MARGIN_GF), DECIMALS)
        self._matrix, self._bound = self._constraints(shares, targets, prior)
        self._n_points = len(points)

    def _constraints(self, shares: np.ndarray, targets: np.ndarray, prior: np.ndarray):
        """A_ub x <= b_ub over x = (table v, point errors e, cell deviations g); dense, as the
        program is small (a few hundred rows) and numpy builds it faster than sparse blocks."""
        n_points, n_cells = shares.shape
        identity_points, identity_cells = np.eye(n_points), np.eye(n_cells)
        steps = monotone_constraints(*self.shape)
        no_points, no_cells = np.zeros((n_cells, n_points)), np.zeros((n_points, n_cells))
        matrix = np.block(
            [
                [shares, -identity_points, no_cells],
                [-shares, -identity_points, no_cells],
                [identity_cells, no_points, -identity_cells],
                [-identity_cells, no_points, -identity_cells],
                [-steps, np.zeros((len(steps), n_points + n_cells))],
            ]
        )
        bound = np.concatenate([targets, -targets, prior, -prior, np.full(len(steps), -MIN_STEP_GF)])
        return matrix, bound

    def solve(self, smoothing: float) -> np.ndarray:
        """The table (gf, Table 5's layout) for this smoothing weight."""
        n_cells = self.shape[0] * self.shape[1]
        cost = np.concatenate(
            [np.zeros(n_cells), np.full(self._n_points, 1.0 / self._n_points), np.full(n_cells, smoothing / n_cells)]
        )
        bounds = [(MIN_MARGIN_GF, None)] * n_cells + [(0.0, None)] * (self._n_points + n_cells)
        result = linprog(cost, A_ub=self._matrix, b_ub=self._bound, bounds=bounds, method="highs")
        if result.status != 0:
            raise DesignError(f"the rule table's linear program failed: {result.message}")
        table = np.round(result.x[:n_cells], DECIMALS).reshape(self.shape)
        if not is_monotone_table(table):  # the program's constraints hold it; checked all the same
            raise DesignError("the rule table left the monotone layout (please report this)")
        return table
