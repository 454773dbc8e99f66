"""The continuous centroid on hand-computed sets and against a fine sampling, and the resolution
table's rows."""

import numpy as np
import pytest

from smds_cli.design.resolution import continuous_centroid, resolution_table, with_points
from smds_cli.errors import DesignError
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

ALWAYS = Variable("x", (0.0, 1.0), (Term("one", "trapmf", (0.0, 0.0, 1.0, 1.0)), Term("ramp", "trimf", (0, 1, 1))))


def system(output_terms, rules, **methods):
    y = Variable("y", (0.0, 10.0), tuple(output_terms))
    return FuzzySystem("t", "mamdani", (ALWAYS,), (y,), tuple(rules), **methods)


def test_a_clipped_shoulder_by_hand():
    # mu = min(0.5, 1 - y / 10) on [0, 10]: area 2.5 + 1.25 = 3.75, moment
    # 0.5 * 25 / 2 + [y^2 / 2 - y^3 / 30] from 5 to 10 = 6.25 + 8.3333, centroid 35 / 9.
    shoulder = system([Term("a", "trimf", (0.0, 0.0, 10.0))], [Rule((1,), (1,), 0.5)])
    assert continuous_centroid(shoulder, np.array([[0.3]]))[0] == pytest.approx(35 / 9, abs=1e-12)
    scaled = system([Term("a", "trimf", (0.0, 0.0, 10.0))], [Rule((1,), (1,), 0.5)], implication="prod")
    assert continuous_centroid(scaled, np.array([[0.3]]))[0] == pytest.approx(10 / 3, abs=1e-12)


def test_crossing_sets_against_a_fine_sampling():
    # Two overlapping triangles, the second firing with the ramp (x = 0.6): the aggregated set
    # has kinks where the clipped sets cross; a sampling of 100,000 points (the engine's
    # discrete centroid) agrees to its step's order, 1e-4.
    terms = [Term("a", "trimf", (0.0, 3.0, 7.0)), Term("b", "trapmf", (2.0, 6.0, 8.0, 10.0))]
    crossing = system(terms, [Rule((1,), (1,), 0.8), Rule((2,), (2,))])
    case = np.array([[0.6]])
    assert continuous_centroid(crossing, case)[0] == pytest.approx(
        with_points(crossing, 100_000).evaluate(case)[0, 0], abs=1e-4
    )


def test_what_it_cannot_integrate_is_refused():
    bell = system([Term("a", "gaussmf", (1.0, 5.0))], [Rule((1,), (1,))])
    with pytest.raises(DesignError, match="needs trimf or trapmf sets, but 'a' is gaussmf"):
        continuous_centroid(bell, np.array([[0.5]]))
    probor = system([Term("a", "trimf", (0.0, 5.0, 10.0))], [Rule((1,), (1,))], aggregation="probor")
    with pytest.raises(DesignError, match="max aggregation, or sum with prod"):
        continuous_centroid(probor, np.array([[0.5]]))


def test_the_table_has_a_row_per_sampling_and_none_for_sugeno(paper_system):
    sugeno = FuzzySystem(
        "s",
        "sugeno",
        paper_system.inputs,
        (Variable("Sm_s", (0, 1), (Term("c", "constant", (5.0,)),)),),
        (Rule((0, 0), (1,)),),
        defuzzification="wtaver",
    )
    table = resolution_table({"paper": paper_system, "sugeno": sugeno}, resolution=11)
    assert table["output_samples"].tolist() == [
        "101 points",
        "201 points",
        "1001 points",
        "continuous",
        "none (Sugeno)",
    ]
    assert table["largest_move_gf"].iloc[0] == 0.0 and table["largest_move_gf"].iloc[-1] == 0.0
