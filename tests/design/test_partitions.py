"""Ruspini partitions and optimal 1-D clustering."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from smds_cli.design.partitions import characteristic_points, optimal_clusters, partition
from smds_cli.errors import DesignError


def test_the_papers_sets_are_partitions(paper_system):
    ft, fn = paper_system.inputs
    sm = paper_system.outputs[0]
    assert partition("Ft_s", [100, 300, 500, 700, 900], (0, 900)) == ft
    assert partition("Fn_s", [100, 400, 750, 1000, 1600, 2500, 2800], (0, 2800)) == fn
    assert partition("Sm_s", [22, 60, 90, 117, 147, 187, 243], (0, 300)) == sm
    assert characteristic_points(fn).tolist() == [100, 400, 750, 1000, 1600, 2500, 2800]


@given(st.lists(st.floats(1, 1000), min_size=3, max_size=8, unique=True), st.floats(0, 5000))
def test_degrees_sum_to_one(points, x):
    variable = partition("Fn_s", sorted(points), (0.0, 6000.0))
    assert sum(float(t.membership(np.array([x]))[0]) for t in variable.terms) == pytest.approx(1.0)


def test_optimal_clusters():
    assert optimal_clusters(np.array([1.0, 2.0, 10.0, 11.0, 30.0]), 3).tolist() == [1.5, 10.5, 30.0]
    # Four clusters of three distinct values once gave infinite centres (and a traceback in
    # the linear program downstream).
    with pytest.raises(DesignError, match="3 distinct value"):
        optimal_clusters(np.array([1.0, 2.0, 2.0, 5.0]), 4)


def test_open_below_holds_below_the_range():
    # By hand: below 0 the paper's form gives every set 0 (MATLAB's trapmf below its foot);
    # open below, the first set holds at 1 there, so the degrees still sum to 1.
    closed = partition("Fn_s", [100, 400, 750], (0.0, 1000.0))
    opened = partition("Fn_s", [100, 400, 750], (0.0, 1000.0), open_below=True)
    x = np.array([-5.0, 0.0, 250.0])
    assert [t.membership(x).tolist() for t in closed.terms][0] == [0.0, 1.0, 0.5]
    assert [t.membership(x).tolist() for t in opened.terms][0] == [1.0, 1.0, 0.5]
    assert opened.terms[1:] == closed.terms[1:] and characteristic_points(opened).tolist() == [100, 400, 750]
