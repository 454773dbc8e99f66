"""The lifting derivation: Tables 7 and 8, cell by cell."""

import warnings

import pytest

from smds_cli.control.lifting import simulate_lift
from smds_cli.errors import InputDataError
from smds_cli.trials.margins import round_half_away


@pytest.fixture(scope="module")
def lift(paper_system):
    return simulate_lift(paper_system)


def _cells(lift, published, column):
    merged = lift.merge(published, on=["weight_gf", "cof"], suffixes=("", "_paper"))
    assert len(merged) == 20
    rounded = round_half_away(merged[column].to_numpy())
    return merged, rounded != merged[f"{column}_paper"].to_numpy()


def test_table7_at_least_19_of_20_cells(lift, paper_lift_table):
    merged, differ = _cells(lift, paper_lift_table, "sm_gf")
    assert differ.sum() <= 1
    # The one cell that differs: 900 gf / 0.75 evaluates to 125.91 and is printed 125.
    different = merged[differ]
    assert different[["weight_gf", "cof"]].values.tolist() == [[900, 0.75]]
    assert different["sm_gf"].iloc[0] == pytest.approx(125.91, abs=0.005)


def test_table8_at_least_19_of_20_cells(lift, paper_lift_table):
    merged, differ = _cells(lift, paper_lift_table, "sm_pct")
    assert differ.sum() <= 1
    # 300 gf / 0.75: 17.28 evaluates; the paper printed 18 = eq. 7 on the rounded Sm of 35.
    assert merged[differ][["weight_gf", "cof"]].values.tolist() == [[300, 0.75]]
    assert round_half_away(2 * 0.75 * 35 / 300 * 100) == 18


def test_table7_every_cell(lift):
    # Table 7 as printed, CoF-major (0.75, 0.55, 0.28, 0.14, 0.07) by weight (300 ... 900).
    printed = [35, 50, 96, 125, 43, 62, 108, 151, 68, 105, 161, 257, 103, 193, 257, 257, 180, 257, 257, 257]
    got = round_half_away(lift["sm_gf"].to_numpy()).astype(int).tolist()
    assert [g for g, p in zip(got, printed) if g != p] == [126]


def test_bad_values_are_errors(paper_system):
    with pytest.raises(InputDataError, match="cofs: expected positive numbers, but got -0.5"):
        simulate_lift(paper_system, [300], [-0.5])


def test_cells_past_the_fn_range_are_flagged_not_warned(paper_system):
    # W / (2 mu) > 2800 gf at 500-900 gf / 0.07 and 900 gf / 0.14: the four cells Table 7 shows as 257.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lift = simulate_lift(paper_system)
    flagged = lift[lift["outside_range"]]
    assert sorted(zip(flagged["weight_gf"], flagged["cof"])) == [(500, 0.07), (700, 0.07), (900, 0.07), (900, 0.14)]
    assert (flagged["fn_gf"] > 2800).all() and not lift[~lift["outside_range"]]["fn_gf"].gt(2800).any()
    with pytest.raises(InputDataError, match="expected values up to 2"):
        simulate_lift(paper_system, [300], [1e308])


@pytest.mark.parametrize(
    ("weights", "cofs", "message"),
    [
        ([1e308], [0.75], "weights: expected values up to 1e+06 gf, but got 1e+308"),
        ([1_000_001], [0.75], "weights: expected values up to 1e+06 gf, but got 1000001"),
        ([float("inf")], [0.75], "weights: expected positive numbers, but got inf"),
        (
            [300, 1e6],
            [0.75, 1e-310],
            "cofs: the slip grip W / (2 mu) of 1000000 gf at CoF 1e-310 is not a finite number; "
            "expected CoFs of at least 1e-302 at this weight",
        ),
    ],
)
def test_weights_and_slip_grips_are_checked_without_numpy_warnings(paper_system, weights, cofs, message):
    # Before: 1e308 gf passed, W / (2 mu) overflowed with a numpy warning, and the evaluator
    # said "input 'Fn_s' in row 4 is not a finite number" of rows the user never gave.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputDataError) as raised:
            simulate_lift(paper_system, weights, cofs)
    assert str(raised.value) == message


def test_the_largest_weight_at_the_smallest_cof_that_fits_is_evaluated(paper_system):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lift = simulate_lift(paper_system, [1e6], [1e-302, 2.0])
    assert lift["fn_gf"].tolist() == [5e307, 250_000.0] and lift["outside_range"].all()
    assert lift["sm_gf"].tolist() == pytest.approx([256.73, 256.73], abs=0.005)  # the VH / TMM shoulders


def test_check_lift_names_the_options_it_is_given():
    from smds_cli.control.lifting import check_lift

    with pytest.raises(InputDataError, match=r"^--weights: expected values up to 1e\+06 gf, but got 2000000$"):
        check_lift([2e6], [0.5], ("--weights", "--cofs"))
    with pytest.raises(InputDataError, match="^--cofs: the slip grip W / "):
        check_lift([300, 900], [5e-324], ("--weights", "--cofs"))


def test_a_weight_too_small_for_its_sm_pct_is_one_error(paper_system):
    # Issue 17: --weights 1e-320 gave Sm% = inf and a traceback when displayed.
    from smds_cli.control.lifting import simulate_lift

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputDataError, match="the Sm% .* of 1e-320 gf at CoF 0.75, .* the weight is too small"):
            simulate_lift(paper_system, [1e-320], [0.75])


def test_a_lifting_grid_has_a_stated_bound(paper_system):
    from smds_cli.control.lifting import MAX_GRID_POINTS, check_lift

    with pytest.raises(InputDataError, match="1,001 weights x 1,000 CoFs are 1,001,000 points"):
        check_lift([300.0] * 1001, [0.5] * 1000)
    assert MAX_GRID_POINTS == 1_000_000
