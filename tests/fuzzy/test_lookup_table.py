"""The lookup table's grid: a narrow set no check point falls on is still held to the bound
(truth: the engine on 100,000 random inputs, through the compiled table), and a grid too large
to check is refused in one line before anything is allocated for it."""

import tracemalloc
import warnings

import numpy as np
import pytest

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.c_lookup_table import lut_c_files
from smds_cli.fuzzy.lookup_table import LookupTable, build_lookup_table, feature_points
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from tests.fuzzy.c_harness import compile_export

ALWAYS = Term("always", "trapmf", (-np.inf, -np.inf, np.inf, np.inf))
OUTPUT = Variable("y", (0.0, 10.0), (Term("lo", "trimf", (0.0, 0.0, 5.0)), Term("hi", "trimf", (5.0, 10.0, 10.0))))


def narrow(term: Term) -> FuzzySystem:
    """y is low, and high where x is in a narrow set: a bump of about 3.4 (of 10) over a few
    tenths of x's range of 100."""
    x = Variable("x", (0.0, 100.0), (ALWAYS, term))
    return FuzzySystem("bump", "mamdani", (x,), (OUTPUT,), (Rule((1,), (1,)), Rule((2,), (2,))))


@pytest.mark.parametrize(
    "term",
    [Term("bump", "gaussmf", (0.4, 40.6)), Term("bell", "gbellmf", (0.3, 4.0, 63.3))],
    ids=["gaussian", "bell"],
)
def test_a_narrow_set_between_the_checks_is_held_to_the_bound(tmp_path, term):
    # 40.6 and 63.3 are 3.1 and 1.2 gf from the nearest check of the range's one cell (every
    # 12.5 gf): a grid from the range's ends alone checked 0 error and missed the bump by 3.4.
    system = narrow(term)
    compiled = compile_export(tmp_path, system, kind="lut", max_error=0.5)
    x = np.random.default_rng(0).uniform(0.0, 100.0, (100_000, 1))
    outputs, _ = compiled.run(x, 1)
    assert np.abs(outputs - system.evaluate(x)).max() <= 0.5


def test_where_sets_change_form_by_hand():
    assert feature_points(Term("g", "gaussmf", (2.0, 10.0))) == [4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0]
    assert feature_points(Term("s", "sigmf", (-0.5, 1.0))) == [-7.0, -3.0, -1.0, 1.0, 3.0, 5.0, 9.0]
    assert feature_points(Term("p", "pimf", (0.0, 2.0, 4.0, 8.0))) == [0.0, 2.0, 4.0, 8.0, 1.0, 6.0]
    assert feature_points(Term("flat", "sigmf", (0.0, 1.0))) == []


def test_a_grid_too_large_to_check_is_refused_before_it_is_allocated():
    # Ten inputs of three nodes each: 59,049 values, but (2 x 7)^10 = 2.9e11 check points
    # (2.1 TiB of float64 coordinates; the table's first version asked numpy for them).
    inputs = tuple(
        Variable(f"i{k}", (0.0, 1.0), (Term("lo", "trimf", (0, 0, 1)), Term("m", "trimf", (0, 0.5, 1))))
        for k in range(10)
    )
    rules = (Rule((1,) * 10, (1,)), Rule((2,) * 10, (2,)))
    system = FuzzySystem("ten", "mamdani", inputs, (OUTPUT,), rules)
    tracemalloc.start()
    try:
        with pytest.raises(SystemDefinitionError, match=r"10 input\(s\) .* needs 2.89e\+11 check points, more than"):
            build_lookup_table(system, 0.05)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50e6


def test_a_float_table_refuses_nodes_float_cannot_tell_apart(tmp_path):
    # Nodes 1e-7 apart at 1000 (float's step there is 6.1e-5): a float cell of width 0 would
    # divide by zero; double tells them apart.
    x = Variable("x", (1000.0, 1001.0), (ALWAYS,))
    system = FuzzySystem("close", "mamdani", (x,), (OUTPUT,), (Rule((1,), (1,)),))
    axes = (np.array([1000.0, 1000.0000001, 1001.0]),)
    table = LookupTable(axes, np.zeros((3, 1)), (1.0,), (0.0,), 14)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert "1000.0000001" in lut_c_files(system, table, "t.h", "double")[1]
    with pytest.raises(SystemDefinitionError, match="closer than float tells apart: use double"):
        lut_c_files(system, table, "t.h", "float")
