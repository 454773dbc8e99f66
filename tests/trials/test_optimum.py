"""Each point's optimum: OL where a trial saturated (or the others averaged), insufficient without margins."""

import numpy as np
import pandas as pd
import pytest

from smds_cli.datasets import dataset_path
from smds_cli.errors import TrialSetError
from smds_cli.trials.optimum import OptimumOptions, noise_sensitivity, point_optima


def test_ol_policies_and_insufficient_points():
    trials = pd.DataFrame(
        {
            "weight_gf": [900.0] * 3,
            "cof": [0.14] * 3,
            "status": ["ok", "ok", "saturated"],
            "sm_gf": [100.0, 110.0, np.nan],
            "subject": ["E1", "E2", "E3"],
        }
    )
    assert point_optima(trials)["status"].tolist() == ["OL"]
    excluded = point_optima(trials, OptimumOptions(ol_policy="exclude")).iloc[0]
    assert excluded["status"] == "ok" and excluded["sm_gf"] == 105.0
    assert "1 saturated trial(s) excluded" in excluded["note"] and "fewer than 14" in excluded["note"]
    trials["status"] = "missing"
    assert point_optima(trials)["status"].tolist() == ["insufficient"]


@pytest.fixture(scope="module")
def table1_trials():
    """Table 1 as ok trials at 300 gf / 0.55, each margin with its subject E1-E14."""
    table = pd.read_csv(dataset_path("paper", "table1_margins.csv"), comment="#")
    return table.assign(status="ok")[["weight_gf", "cof", "status", "sm_gf", "subject"]]


def test_the_estimators_on_table_1(table1_trials):
    # Table 2: the lowest-14 average of Table 1's margins is 45.68 (printed 46); the robust
    # estimate is their Harrell-Davis 20th percentile (scipy.stats.mstats.hdquantiles: 62.01).
    trials = table1_trials
    paper = point_optima(trials).iloc[0]
    robust = point_optima(trials, OptimumOptions(estimator="quantile")).iloc[0]
    assert paper["sm_gf"] == pytest.approx(45.684, abs=1e-3) and "ci_low_gf" not in paper
    assert robust["sm_gf"] == pytest.approx(62.014, abs=1e-3) and robust["note"] == "20% quantile of 70 margins"
    assert robust["sm_pct"] == pytest.approx(2 * 0.55 * robust["sm_gf"] / 300 * 100)


def test_bootstrap_columns_follow_sm_pct(table1_trials):
    optimum = point_optima(table1_trials, OptimumOptions(bootstrap=200, seed=1))
    columns = list(optimum.columns)
    assert columns[columns.index("sm_pct") + 1 : columns.index("sm_pct") + 3] == ["ci_low_gf", "ci_high_gf"]
    row = optimum.iloc[0]
    assert row["ci_low_gf"] <= row["sm_gf"] <= row["ci_high_gf"]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"estimator": "median"}, "estimator must be one of lowest14, quantile"),
        ({"quantile": 1.5}, "quantile must lie between 0 and 1"),
        ({"bootstrap": -1}, "bootstrap must be at least 0"),
    ],
)
def test_bad_options(options, message):
    with pytest.raises(TrialSetError, match=message):
        OptimumOptions(**options)


def test_noise_moves_the_robust_estimator_by_less_than_the_noise(table1_trials):
    # The requirement: under 2 gf at 1 gf of noise, where the paper's moves by many gf.
    table = noise_sensitivity(table1_trials, (0.0, 1.0), repeats=30, seed=2).set_index(["noise_gf", "estimator"])
    assert table.loc[(0.0, "lowest14"), "max_move_gf"] == 0 == table.loc[(0.0, "quantile"), "max_move_gf"]
    assert table.loc[(1.0, "quantile"), "max_move_gf"] < 2.0
    assert table.loc[(1.0, "lowest14"), "max_move_gf"] > 5.0


def test_counts_of_saturated_and_rejected_trials_are_apart():
    # Hand-counted: 2 ok, 1 saturated, 1 implausible, 2 rejected by their logs: n_rejected is the
    # 3 without a usable margin (implausible counts, saturated does not), n_saturated the 1.
    statuses = ["ok", "saturated", "ok", "implausible", "missing", "gap"]
    trials = pd.DataFrame(
        {
            "weight_gf": 300.0,
            "cof": 0.55,
            "status": statuses,
            "sm_gf": [40.0, np.nan, 50.0, -30.0, np.nan, np.nan],
            "subject": [f"E{k}" for k in range(6)],
        }
    )
    row = point_optima(trials, OptimumOptions(ol_policy="exclude")).iloc[0]
    assert (row["n_trials"], row["n_used"], row["n_saturated"], row["n_rejected"]) == (6, 2, 1, 3)
    assert row["sm_gf"] == 45.0  # the lowest-14 average of 40 and 50, each once


def test_points_come_lightest_first_and_most_slippery_last():
    # Tables 3-4's layout read as rows: weights ascending, within a weight CoFs descending,
    # whatever order the trials come in. Truth: the order written out by hand.
    points = [(900.0, 0.07), (300.0, 0.07), (300.0, 0.75), (500.0, 0.28), (300.0, 0.28), (900.0, 0.75)]
    trials = pd.DataFrame(
        {
            "weight_gf": [w for w, _ in points],
            "cof": [c for _, c in points],
            "status": "ok",
            "sm_gf": 40.0,
            "subject": "E1",
        }
    )
    optimum = point_optima(trials)
    expected = [(300.0, 0.75), (300.0, 0.28), (300.0, 0.07), (500.0, 0.28), (900.0, 0.75), (900.0, 0.07)]
    assert list(zip(optimum["weight_gf"], optimum["cof"])) == expected


@pytest.mark.parametrize(("lowest", "expected"), [(1, 10.0), (2, 38.0 / 3.0), (3, 13.5), (14, 14.4)])
def test_lowest_takes_that_many_distinct_margins(lowest, expected):
    # Margins 10, 14, 14, 16, 18 gf, the lowest-N weighted average (Table 2's rule) by hand: the
    # N lowest distinct values, each weighted by how often it occurs: N=1: 10; N=2: (10 + 2 x 14)
    # / 3; N=3: (10 + 28 + 16) / 4 = 13.5; N=14 (all four): 72 / 5 = 14.4.
    margins = [10.0, 14.0, 14.0, 16.0, 18.0]
    trials = pd.DataFrame({"weight_gf": 300.0, "cof": 0.55, "status": "ok", "sm_gf": margins, "subject": "E1"})
    assert point_optima(trials, OptimumOptions(lowest=lowest)).iloc[0]["sm_gf"] == pytest.approx(expected)
