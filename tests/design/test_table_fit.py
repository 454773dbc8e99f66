"""The rule table's linear program: it recovers a planted table, keeps any data's table inside
the layout (non-decreasing by at least MIN_STEP_GF, every cell at least MIN_MARGIN_GF), and the
smooth surface recovers a planted bilinear surface."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smds_cli.design.monotone import is_monotone_table
from smds_cli.design.partitions import partition
from smds_cli.design.sets import DesignSets
from smds_cli.design.table_fit import MIN_MARGIN_GF, MIN_STEP_GF, TableProblem, cell_strengths, smooth_surface

FT_POINTS = np.array([100.0, 300.0, 500.0])
FN_POINTS = np.array([200.0, 600.0, 1200.0, 2800.0])
SETS = DesignSets(partition("Ft_s", FT_POINTS, (0.0, 500.0)), partition("Fn_s", FN_POINTS, (0.0, 2800.0)))


def points_at_cells(margins: np.ndarray) -> pd.DataFrame:
    """One point at every cell's characteristic points (it fires that cell alone)."""
    ft, fn = np.meshgrid(FT_POINTS, FN_POINTS, indexing="ij")
    return pd.DataFrame({"weight_gf": ft.ravel(), "fn_gf": fn.ravel(), "sm_gf": np.ravel(margins)})


def test_a_planted_monotone_table_comes_back():
    # Truth: a table whose steps are all at least 1 gf, its values as the margins at the cells.
    planted = np.array([[2.0, 12.5, 22.0, 31.0], [12.0, 22.5, 32.0, 41.0], [22.0, 34.0, 44.0, 54.25]])
    table = TableProblem(points_at_cells(planted), SETS).solve(0.01)
    assert table.tolist() == planted.tolist()


def test_strengths_are_products_that_sum_to_one():
    # AND prod on Ruspini sets: at Ft 200 (half L-half M of [100, 300]) and Fn 400 (half of
    # [200, 600]) the four cells fire 0.25 each (by hand).
    strengths = cell_strengths(SETS, np.array([200.0]), np.array([400.0])).reshape(3, 4)
    assert strengths[:2, :2].tolist() == [[0.25, 0.25], [0.25, 0.25]] and strengths.sum() == 1.0


@settings(max_examples=25)
@given(st.lists(st.floats(0.0, 150.0), min_size=12, max_size=12), st.sampled_from([0.1, 1.0, 8.0]))
def test_any_margins_give_a_table_in_the_layout(margins, smoothing):
    table = TableProblem(points_at_cells(np.array(margins)), SETS).solve(smoothing)
    assert is_monotone_table(table, MIN_STEP_GF - 1e-6) and table.min() >= MIN_MARGIN_GF - 1e-6


def test_the_smooth_surface_recovers_a_bilinear_surface():
    # Truth: Sm = 5 + 0.02 Ft + 0.03 Fn + 1e-4 Ft Fn, every slope non-negative, at 20 points.
    rng = np.random.default_rng(2)
    ft, fn = rng.uniform(100, 900, 20), rng.uniform(100, 2800, 20)
    points = pd.DataFrame({"weight_gf": ft, "fn_gf": fn, "sm_gf": 5 + 0.02 * ft + 0.03 * fn + 1e-4 * ft * fn})
    assert smooth_surface(points) == pytest.approx([5.0, 0.02, 0.03, 1e-4], rel=1e-6)
