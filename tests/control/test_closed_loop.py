"""The closed loop: Table 6 cell by cell, eq. 6 at every step, and every run ending at a limit."""

import warnings

import numpy as np
import pandas as pd
import pytest

from smds_cli.control.closed_loop import GRASP_COFS, GraspSettings, grasp_summary, simulate_grasp
from smds_cli.datasets import dataset_path
from smds_cli.errors import InputDataError
from smds_cli.trials.margins import round_half_away


@pytest.fixture(scope="module")
def loop(paper_system):
    return simulate_grasp(paper_system, [0.21])


def test_table6_margin_rows_exactly(loop):
    table6 = pd.read_csv(dataset_path("paper", "table6_closed_loop.csv"), comment="#")
    first = loop.iloc[: len(table6)]
    assert first["time_s"].tolist() == pytest.approx(table6["time_s"].tolist())
    # Table 6 rows Sm_s and Sm%, t = 0.2 ... 2 s: 21 21 21 21 21 22 22 23 23 24 / 106 51 34 25 20 17 15 13 12 11
    assert round_half_away(first["sm_gf"].iloc[1:].to_numpy()).tolist() == table6["sm_gf"].iloc[1:].tolist()
    assert round_half_away(first["sm_pct"].iloc[1:].to_numpy()).tolist() == table6["sm_pct"].iloc[1:].tolist()


def test_table6_force_rows_within_2_gf(loop):
    table6 = pd.read_csv(dataset_path("paper", "table6_closed_loop.csv"), comment="#")
    first = loop.iloc[: len(table6)]
    assert np.max(np.abs(first["fn_gf"].to_numpy() - table6["fn_gf"].to_numpy())) <= 2
    assert np.max(np.abs(first["ft_gf"].iloc[1:].to_numpy() - table6["ft_gf"].iloc[1:].to_numpy())) <= 2


def test_loop_follows_eq6_and_adds_the_margin(loop):
    steps = loop.iloc[1:]
    np.testing.assert_allclose(steps["ft_gf"], 2 * 0.21 * steps["fn_gf"])
    np.testing.assert_allclose(steps["fn_gf"].to_numpy()[1:], (steps["fn_gf"] + steps["sm_gf"]).to_numpy()[:-1])


def test_every_default_cof_ends_at_a_limit(paper_system):
    series = simulate_grasp(paper_system)
    summary = grasp_summary(series)
    assert summary["cof"].tolist() == list(GRASP_COFS)
    assert set(summary["stopped_by"]) <= {"grip limit", "weight limit"}
    # Figure 13: "The lowest Sm% value was recorded as 3% at 0.07 CoF value."
    assert round_half_away(summary.loc[summary["cof"] == 0.07, "min_sm_pct"].iloc[0]) == 3
    assert summary["min_sm_pct"].idxmin() == 0


def test_bad_values_are_errors(paper_system):
    with pytest.raises(InputDataError, match="cofs: expected positive numbers, but got 0"):
        simulate_grasp(paper_system, [0.0])
    with pytest.raises(InputDataError, match="step_s must be positive"):
        GraspSettings(step_s=0)


def test_the_loop_never_asks_the_smds_past_its_limits(paper_system):
    # The paper's limits are the ends of its SMDS's ranges: no evaluation outside them, no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        series = simulate_grasp(paper_system)
    evaluated = series.dropna(subset=["sm_gf"])
    assert evaluated["ft_gf"].max() <= 900 and evaluated["fn_gf"].max() <= 2800
    summary = grasp_summary(series)
    for row in summary.itertuples():
        run = evaluated[evaluated["cof"] == row.cof].iloc[-1]
        next_grip = run["fn_gf"] + run["sm_gf"]
        passed = {"grip limit": next_grip > 2800, "weight limit": 2 * row.cof * next_grip > 900}
        assert passed[row.stopped_by], row  # the next, unevaluated state passes the limit named


def test_cofs_past_two_are_refused(paper_system):
    with pytest.raises(InputDataError, match="cofs: expected values up to 2, but got 1e\\+308"):
        simulate_grasp(paper_system, [1e308])


def test_the_loop_has_a_stated_bound_on_its_steps():
    # Issue 17: --max-steps 1e11 with limits of 1e300 never ended.
    from smds_cli.control.closed_loop import MAX_GRASP_STEPS

    with pytest.raises(InputDataError, match="max_steps must be at most 10,000, but got 100,000,000,000"):
        GraspSettings(max_steps=100_000_000_000, grip_limit_gf=1e300, weight_limit_gf=1e300)
    with pytest.raises(InputDataError, match="max_steps must be a whole number, but got 5.0"):
        GraspSettings(max_steps=5.0)
    assert MAX_GRASP_STEPS == 10_000


def test_the_loop_s_series_has_a_stated_bound(paper_system):
    # 300 CoFs x 10,001 steps could hold 3 million rows; the limit is 2 million.
    from smds_cli.control.closed_loop import MAX_GRASP_ROWS

    with pytest.raises(
        InputDataError, match="300 CoFs x 10,001 steps could be 3,000,300 rows, more than the 2,000,000"
    ):
        simulate_grasp(paper_system, [0.5] * 300, GraspSettings(max_steps=10_000))
    assert MAX_GRASP_ROWS == 2_000_000


def test_a_grip_too_small_for_its_sm_pct_is_one_error(paper_system):
    # 2 mu Sm / Ft_s x 100 with Ft_s = 2 x 0.3 x 1e-320 gf overflows: an error, not inf and a warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputDataError, match="at CoF 0.3, step 1, the Sm% .* is not a finite number"):
            simulate_grasp(paper_system, [0.3], GraspSettings(initial_grip_gf=1e-320))
