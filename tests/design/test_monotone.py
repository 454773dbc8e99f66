"""The monotone layout: its constraints, the sampled triangle's area and moment (step 2 of the
proof), the output as the bilinear interpolation of the table at every sampling (truth: scipy's
interpolator on the table), monotone tables giving monotone surfaces, why clipped sets are not
used, and the monotonicity measure on the paper's SMDS (README's figures)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import RegularGridInterpolator

from smds_cli.design.monotone import falls_of, input_grid, is_monotone_table, monotone_constraints, surface_monotonicity
from smds_cli.design.output_sets import assemble
from smds_cli.design.partitions import characteristic_points, partition
from smds_cli.design.resolution import continuous_centroid, with_points
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

SAMPLINGS = (101, 201, 1001)


def test_monotone_constraints_by_hand():
    # A 2 x 3 table: 2 x 2 steps along the rows, 3 down the columns.
    matrix = monotone_constraints(2, 3)
    assert matrix.shape == (2 * 2 + 3, 6)
    assert is_monotone_table(np.array([[0, 1, 1], [2, 3, 4]]))
    assert not is_monotone_table(np.array([[0, 1, 1], [2, 3, 4]]), step=1.0)  # 1 -> 1 is flat
    assert not is_monotone_table(np.array([[0, 2], [1, 1]]))  # 2 above 1 down the second column


@settings(max_examples=200)
@given(st.integers(1, 40), st.floats(0.0, 1.0, exclude_max=True), st.floats(-50, 50))
def test_a_sampled_triangle_has_the_area_and_moment_of_its_width(m, offset, centre):
    # Step 2 of the proof in smds_cli.design.monotone, by brute force: a triangle of half-width
    # m samples, the samples at any offset, sums to m with its moment c m (closed form).
    spacing = 0.5
    x = centre + spacing * (np.arange(-m - 2, m + 3) - offset)
    degrees = np.clip(1 - np.abs(x - centre) / (m * spacing), 0, None)
    assert degrees.sum() == pytest.approx(m, rel=1e-12)
    assert (x * degrees).sum() == pytest.approx(centre * m, rel=1e-9, abs=1e-9)


def test_a_half_width_off_the_samples_has_another_area():
    # Why the half-width is a whole number of steps: 2.5 steps at offset 0 sums to
    # 1 + 2 (0.6 + 0.2) = 2.6, not 2.5 (by hand).
    x = np.arange(-3, 4, dtype=float)
    assert np.clip(1 - np.abs(x) / 2.5, 0, None).sum() == pytest.approx(2.6)


@st.composite
def monotone_designs(draw):
    """A random non-decreasing table (gf) on random Ruspini partitions, and the system."""
    rows, columns = draw(st.integers(2, 5)), draw(st.integers(2, 7))
    down = np.cumsum(draw(st.lists(st.floats(0, 80), min_size=rows, max_size=rows)))
    across = np.cumsum(draw(st.lists(st.floats(0, 80), min_size=columns, max_size=columns)))
    bumps = np.array(draw(st.lists(st.floats(0, 30), min_size=rows * columns, max_size=rows * columns)))
    table = (
        1
        + down[:, None]
        + across[None, :]
        + np.maximum.accumulate(np.maximum.accumulate(bumps.reshape(rows, columns), axis=0), axis=1)
    )
    ft_points = np.cumsum(draw(st.lists(st.floats(1, 250), min_size=rows, max_size=rows)))
    fn_points = np.cumsum(draw(st.lists(st.floats(1, 500), min_size=columns, max_size=columns)))
    ft = partition("Ft_s", ft_points, (0.0, float(ft_points[-1]) + 50))
    fn = partition("Fn_s", fn_points, (0.0, float(fn_points[-1]) + 100))
    return table, ft, fn


def bilinear(table, ft, fn, cases):
    """The table interpolated bilinearly on the characteristic points, constant beyond them:
    scipy's interpolator, independent of the fuzzy engine."""
    grid = (characteristic_points(ft), characteristic_points(fn))
    clipped = np.column_stack([np.clip(cases[:, i], g[0], g[-1]) for i, g in enumerate(grid)])
    return RegularGridInterpolator(grid, table)(clipped)


@settings(max_examples=25)
@given(monotone_designs())
def test_the_output_is_the_tables_bilinear_interpolation_at_every_sampling(case):
    table, ft, fn = case
    mamdani, sugeno = assemble(ft, fn, table), assemble(ft, fn, table, "sugeno")
    _, cases = input_grid(mamdani, 31)
    # The rules' weights share each cell between two sets in hundredths of their gap: the
    # values the system holds are the table rounded so (at most half a hundredth of a gap).
    gap = mamdani.outputs[0].terms[1].params[1] - mamdani.outputs[0].terms[0].params[1]
    expected = bilinear(table, ft, fn, cases)
    for outputs in [with_points(mamdani, n).evaluate(cases)[:, 0] for n in SAMPLINGS] + [
        continuous_centroid(mamdani, cases),
        sugeno.evaluate(cases)[:, 0],
    ]:
        assert np.abs(outputs - expected).max() <= gap * 0.005 + 1e-9


@settings(max_examples=20)
@given(monotone_designs())
def test_monotone_tables_give_monotone_surfaces_at_every_sampling(case):
    # The theorem of smds_cli.design.monotone, checked by the engine on a 61 x 61 grid at each
    # sampling and with the continuous centroid.
    table, ft, fn = case
    system = assemble(ft, fn, table)
    _, cases = input_grid(system, 61)
    for n in SAMPLINGS:
        assert surface_monotonicity(with_points(system, n), 61).n_falls == 0
    assert falls_of(system, continuous_centroid(system, cases), 61).n_falls == 0


def test_a_falling_table_gives_a_falling_surface():
    # Down the first column the table falls from 50 to 10 gf: the surface falls along Ft_s.
    ft = partition("Ft_s", np.array([0.0, 100.0]), (0.0, 100.0))
    fn = partition("Fn_s", np.array([0.0, 100.0]), (0.0, 100.0))
    found = surface_monotonicity(assemble(ft, fn, np.array([[50.0, 60.0], [10.0, 70.0]])), 11)
    assert not found.monotone and found.where[2] == "Ft_s"


def test_clipped_sets_move_with_the_sampling():
    # The same two equal triangles (half-width 10) with min implication and max aggregation
    # (the paper's methods): one rule fires fully, the other at 0.25. By hand: continuously, a
    # has area 10 and b clipped at 0.25 has 10 * 0.25 * (2 - 0.25) = 4.375, so the centroid is
    # (10 * 10 + 4.375 * 30) / 14.375 = 16.0870; on 61 samples (step 1) b's samples sum to
    # 15 * 0.25 + 2 * 0.2 + 2 * 0.1 = 4.35, giving (100 + 4.35 * 30) / 14.35 = 16.0627. Scaled
    # and summed (the designed layout) it is the weighted mean (10 + 0.25 * 30) / 1.25 = 14 at
    # every sampling and continuously.
    x = Variable("x", (0.0, 1.0), (Term("one", "trapmf", (0.0, 0.0, 1.0, 1.0)),))
    y = Variable("y", (-10.0, 50.0), (Term("a", "trimf", (0.0, 10.0, 20.0)), Term("b", "trimf", (20.0, 30.0, 40.0))))
    rules = (Rule((1,), (1,)), Rule((1,), (2,), 0.25))
    clipped = FuzzySystem("clipped", "mamdani", (x,), (y,), rules, points=61)
    scaled = FuzzySystem("scaled", "mamdani", (x,), (y,), rules, implication="prod", aggregation="sum")
    case = np.array([[0.5]])
    assert clipped.evaluate(case)[0, 0] == pytest.approx(230.5 / 14.35, abs=1e-12)
    assert continuous_centroid(clipped, case)[0] == pytest.approx(231.25 / 14.375, abs=1e-12)
    for n in (61, 121, 1201):
        assert with_points(scaled, n).evaluate(case)[0, 0] == pytest.approx(14.0, abs=1e-12)
    assert continuous_centroid(scaled, case)[0] == pytest.approx(14.0, abs=1e-12)


def test_the_papers_smds_is_not_monotone(paper_system):
    # README (build-fis): on the 61 x 61 grid 896 of the 7,320 neighbouring steps fall, by up
    # to 3.07 gf, the largest as Fn_s rises from Ft_s 660, Fn_s 2567.
    found = surface_monotonicity(paper_system, 61)
    assert (found.n_steps, found.n_falls) == (7320, 896)
    assert round(found.largest_fall_gf, 2) == 3.07
    assert found.where[2] == "Fn_s" and (round(found.where[0]), round(found.where[1])) == (660, 2567)
