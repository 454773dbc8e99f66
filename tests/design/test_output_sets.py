"""The designed output: the paper's seven sets as whole equal triangles on the range's samples,
each cell's value shared between two neighbouring sets (by hand), and the rounding that keeps a
monotone table monotone."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from smds_cli.design.output_sets import GAP_QUANTUM_GF, OutputSets, assemble, cell_rules, cell_words, output_sets_for
from smds_cli.design.partitions import partition


def test_the_sets_for_a_table_by_hand():
    # Values 26.6 to 394.9 gf: the first centre at 26 gf (whole gf, down), the gap the first
    # multiple of 12/64 = 0.1875 gf at or above (394.9 - 26) / 6 = 61.483: 61.5 (= 328 * 0.1875).
    sets = output_sets_for(np.array([26.6, 100.0, 394.9]))
    assert (sets.first_gf, sets.gap_gf) == (26.0, 61.5)
    assert sets.centres_gf.tolist() == [26.0, 87.5, 149.0, 210.5, 272.0, 333.5, 395.0]
    # 100 steps of 61.5 / 12 = 5.125 gf, two spare steps below VVL's foot at 26 - 61.5:
    assert sets.range_gf == (26.0 - 61.5 - 2 * 5.125, 26.0 - 61.5 - 2 * 5.125 + 100 * 5.125)


def test_the_seven_sets_are_named_whole_and_on_the_samples():
    ft = partition("Ft_s", np.array([100.0, 300.0]), (0.0, 300.0))
    fn = partition("Fn_s", np.array([200.0, 600.0]), (0.0, 600.0))
    system = assemble(ft, fn, np.array([[10.0, 40.0], [55.0, 300.0]]))
    output = system.outputs[0]
    low, high = output.range
    assert [t.name for t in output.terms] == ["VVL", "VL", "L", "N", "M", "MM", "TMM"]
    samples = low + (high - low) / 100 * np.arange(101)  # MATLAB's 101 output samples
    for term in output.terms:
        a, b, c = term.params
        assert term.shape == "trimf" and low <= a and c <= high and b - a == c - b
        assert (c - a) / (high - low) >= 0.02  # each set at least 2 % of the range wide
        for corner in (a, b, c):
            assert np.min(np.abs(samples - corner)) < 1e-9 * (high - low)
    assert (system.and_method, system.implication, system.aggregation) == ("prod", "prod", "sum")


def test_a_value_is_shared_between_its_two_sets_by_hand():
    sets = OutputSets(0.0, 60.0)
    # 75 gf is 1.25 gaps: set 1 (VL, centre 60) with a quarter of set 2 (L, centre 120).
    lower, share = sets.shares(np.array([75.0, 60.0, 360.0, 0.3]))
    assert lower.tolist() == [1, 1, 6, 0] and share.tolist() == [0.25, 0.0, 0.0, 0.01]
    rules = cell_rules(np.array([[75.0, 60.0]]), sets)
    assert [(r.antecedent, r.consequent, r.weight) for r in rules] == [
        ((1, 1), (2,), 0.75),
        ((1, 1), (3,), 0.25),
        ((1, 2), (2,), 1.0),
    ]


def test_the_words_of_a_cell():
    ft = partition("Ft_s", np.array([100.0, 300.0]), (0.0, 300.0))
    fn = partition("Fn_s", np.array([200.0, 600.0]), (0.0, 600.0))
    # Values 10 to 370 gf: first 10, gap 60 gf; 85 gf is VL with a quarter of L.
    system = assemble(ft, fn, np.array([[10.0, 85.0], [70.0, 370.0]]))
    assert system.outputs[0].terms[0].params[1] == 10.0 and system.outputs[0].terms[1].params[1] == 70.0
    assert cell_words(system) == [["VVL", "0.75 VL + 0.25 L"], ["VL", "TMM"]]


@given(st.lists(st.floats(0.0, 5000.0), min_size=2, max_size=40))
def test_rounding_keeps_the_order_and_stays_within_half_a_hundredth(values):
    values = np.sort(np.array(values))
    sets = output_sets_for(values)
    lower, share = sets.shares(values)
    held = sets.first_gf + sets.gap_gf * (lower + share)
    assert (np.diff(held) >= 0).all()
    assert np.abs(held - values).max() <= sets.gap_gf * 0.005 + 1e-9
    assert sets.gap_gf % GAP_QUANTUM_GF == pytest.approx(0.0, abs=1e-9)
