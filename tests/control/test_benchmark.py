"""The benchmark's bookkeeping and the laws its verdicts obey: common random numbers, the same
numbers in any split or number of processes, rates and intervals recounted here from the rows,
the pairs against the reference, fixed:K monotone in K, the oracle's record, bounded runs."""

import numpy as np
import pandas as pd
import pytest

from smds_cli.control import benchmark
from smds_cli.control.benchmark import MAX_EPISODES, plan_benchmark, run_benchmark, summarise_episodes
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers
from smds_cli.control.episode_table import EPISODE_COLUMNS, read_episode_table
from smds_cli.control.scenarios import load_scenario
from smds_cli.control.tallies import cof_band
from smds_cli.errors import InputDataError
from smds_cli.files import write_csv_atomic


@pytest.fixture(scope="module")
def controllers():
    return parse_controllers(DEFAULT_CONTROLLERS)


@pytest.fixture(scope="module")
def everyday_run(controllers):
    return run_benchmark(controllers, load_scenario("everyday"), 1200, seed=2)


def test_every_controller_meets_the_same_episodes(everyday_run):
    rows = everyday_run.episodes
    assert rows.columns.tolist() == EPISODE_COLUMNS
    drawn = [
        "episode",
        "weight_gf",
        "cof",
        "crush_gf",
        "bump_gf",
        "friction_loss_fraction",
        "slip_latency_s",
        "required_grip_gf",
    ]
    first = rows[rows["controller"] == "paper"][drawn].reset_index(drop=True)
    for label, group in rows.groupby("controller"):
        pd.testing.assert_frame_equal(group[drawn].reset_index(drop=True), first, obj=label)


def test_the_same_numbers_in_any_split(controllers, monkeypatch, everyday_run):
    monkeypatch.setattr(benchmark, "UNIT_EPISODES", 500)
    calls = []
    split = run_benchmark(
        controllers, load_scenario("everyday"), 1200, seed=2, jobs=2, progress=lambda *a: calls.append(a)
    )
    pd.testing.assert_frame_equal(split.episodes, everyday_run.episodes)
    pd.testing.assert_frame_equal(split.summary, everyday_run.summary)
    pd.testing.assert_frame_equal(split.groups, everyday_run.groups)
    assert calls == [(1, 3), (2, 3), (3, 3)]
    other = run_benchmark(controllers[:1], load_scenario("everyday"), 1200, seed=3).summary
    assert other["drop_rate"].iloc[0] != everyday_run.summary["drop_rate"].iloc[0]


def test_summary_recounted_from_the_rows(everyday_run):
    rows = everyday_run.episodes[everyday_run.episodes["controller"] == "fixed:0.2"]
    feasible = rows[rows["feasible"]]
    row = everyday_run.summary.set_index("controller").loc["fixed:0.2"]
    assert row["episodes"] == 1200 and row["feasible"] == len(feasible)
    k, n = int(feasible["dropped"].sum()), len(feasible)
    assert row["drop_rate"] == pytest.approx(k / n)
    # Wilson's interval from the counts, written out (z = 1.959964).
    z, p = 1.959963984540054, k / n
    centre, half = (
        (p + z**2 / (2 * n)) / (1 + z**2 / n),
        z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / (1 + z**2 / n),
    )
    assert (row["drop_rate_ci_low"], row["drop_rate_ci_high"]) == pytest.approx((centre - half, centre + half))
    assert row["success_rate"] == pytest.approx((~feasible["dropped"] & ~feasible["crushed"]).mean())
    lifted = feasible[feasible["lifted"]]
    assert row["mean_excess_pct"] == pytest.approx(lifted["excess_pct"].mean())
    assert row["mean_margin_pct"] == pytest.approx(((lifted["held_grip_gf"] / lifted["slip_grip_gf"] - 1) * 100).mean())
    assert everyday_run.summary["controller"].tolist() == DEFAULT_CONTROLLERS.split(",")
    bands = everyday_run.bands[everyday_run.bands["controller"] == "fixed:0.2"]
    assert bands["cof_band"].tolist() == [0.07, 0.14, 0.28, 0.55, 0.75]
    assert bands["episodes"].sum() == 1200 and bands["feasible"].sum() == row["feasible"]


def test_pairs_and_causes_recounted_from_the_rows(everyday_run):
    rows = everyday_run.episodes
    ok = rows[rows["controller"] == "paper"]["feasible"].to_numpy()
    paper = rows[rows["controller"] == "paper"]["dropped"].to_numpy() & ok
    for label in ("fixed:0.4", "reactive"):
        mine = rows[rows["controller"] == label]["dropped"].to_numpy() & ok
        pair = everyday_run.paired.set_index("controller").loc[label]
        assert pair["only_reference_dropped"] == (paper & ~mine).sum()
        assert pair["only_controller_dropped"] == (mine & ~paper).sum()
    causes = everyday_run.causes.set_index("controller").loc["fixed:0.1"]
    feasible = rows[(rows["controller"] == "fixed:0.1") & rows["feasible"]]
    for cause, count in feasible["cause"].value_counts().items():
        if cause != "none":
            assert causes[cause] == count
    assert causes[["never_lifted", "weight", "carry", "bump", "friction_loss", "crushed"]].sum() == (
        (feasible["dropped"] | feasible["crushed"]).sum()
    )


@pytest.mark.parametrize("name", ["everyday", "rough"])
def test_the_oracle_never_drops_or_crushes_a_feasible_object(name):
    rows = run_benchmark(parse_controllers("oracle"), load_scenario(name), 1500, seed=9).episodes
    feasible = rows[rows["feasible"]]
    assert len(feasible) > 500
    assert not feasible["dropped"].any() and not feasible["crushed"].any() and (feasible["slide_mm"] == 0).all()
    assert np.all(feasible["peak_grip_gf"] <= feasible["crush_gf"])


@pytest.mark.parametrize(("name", "seed"), [("everyday", 3), ("rough", 4), ("calm", 5)])
def test_fixed_margins_drop_less_and_crush_more_as_k_grows(name, seed):
    ks = [0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0, 1.5]
    labels = ",".join(f"fixed:{k}" for k in ks)
    summary = run_benchmark(
        parse_controllers(labels), load_scenario(name), 1500, seed=seed, keep_episodes=False
    ).summary
    assert np.all(np.diff(summary["drop_rate"]) <= 0) and np.all(np.diff(summary["crush_rate"]) >= 0)
    assert summary["drop_rate"].iloc[0] == 1  # fixed:0 adds nothing and never lifts


def test_without_disturbance_a_positive_margin_holds(controllers):
    rows = run_benchmark(controllers, load_scenario("static"), 1000, seed=5).episodes
    lifted = rows[rows["lifted"] & (rows["controller"] != "oracle")]
    holds = lifted["command_gf"] >= lifted["slip_grip_gf"]  # a margin above the slip grip
    assert holds.mean() > 0.97
    assert not lifted.loc[holds, "dropped"].any()


def test_cof_bands_meet_at_geometric_means():
    # The paper's CoFs 0.07, 0.14, 0.28, 0.55, 0.75; 0.07 x 0.14 = 0.0098, so the first edge is 0.099.
    assert cof_band(np.array([0.05, 0.0989, 0.0991, 0.2, 0.39, 0.4, 0.64, 0.65, 1.0])).tolist() == [
        0.07, 0.07, 0.14, 0.28, 0.28, 0.55, 0.55, 0.75, 0.75,
    ]  # fmt: skip


def test_episode_table_round_trip(everyday_run, tmp_path):
    path = write_csv_atomic(tmp_path / "episodes.csv", everyday_run.episodes)
    summary, groups = summarise_episodes(read_episode_table(path))
    pd.testing.assert_frame_equal(summary, everyday_run.summary)
    pd.testing.assert_frame_equal(groups, everyday_run.groups)
    pd.read_csv(path).drop(columns=["crushed"]).to_csv(tmp_path / "short.csv", index=False)
    with pytest.raises(InputDataError, match="short.csv: missing column\\(s\\) crushed"):
        read_episode_table(tmp_path / "short.csv")


@pytest.mark.parametrize(
    ("column", "value", "message"),
    [
        ("excess_pct", "1e308", "column excess_pct: expected a number within +-1e+09, but got 1e+308"),
        ("weight_gf", "inf", "column weight_gf: expected a number within"),
        ("cof", "0", "column cof: expected a CoF in (0, 2], but got 0"),
        ("cause", "gremlins", "column cause: expected one of"),
        ("slide_mm", "lots", "column slide_mm: expected a number, but got 'lots'"),
    ],
)
def test_a_saved_file_is_checked_before_use(everyday_run, tmp_path, column, value, message):
    table = everyday_run.episodes.head(20).astype({column: object})
    table.loc[7, column] = value
    path = write_csv_atomic(tmp_path / "bad.csv", table)
    with pytest.raises(InputDataError) as error:
        read_episode_table(path)
    assert f"row 9, {message}" in str(error.value) and "\n" not in str(error.value)


def test_runs_are_bounded_before_any_work(controllers):
    with pytest.raises(InputDataError, match="episodes: expected 1 to 10,000,000"):
        run_benchmark(controllers, load_scenario(), 1_000_000_000_000)
    with pytest.raises(InputDataError, match="episodes: expected 1 to"):
        run_benchmark(controllers, load_scenario(), 0)
    with pytest.raises(InputDataError, match="rows to keep, more than 2,000,000"):
        run_benchmark(controllers, load_scenario(), MAX_EPISODES // 2)
    with pytest.raises(InputDataError, match="reference 'human:x': expected one of the controllers"):
        run_benchmark(controllers, load_scenario(), 10, reference="human:x")


def test_a_plan_adds_its_reference_and_names_its_inputs(tmp_path):
    path = tmp_path / "task.json"
    path.write_text('{"bump_probability": 1}')
    plan = plan_benchmark("fixed:0.2,oracle", str(path), 50, reference="paper")
    assert [c.label for c in plan.controllers] == ["paper", "fixed:0.2", "oracle"]
    assert plan.inputs == (path,) and plan.scenario.bump_probability == 1
    result = plan.run(keep_episodes=False)
    assert result.episodes is None and result.paired["reference"].tolist() == ["paper"] * 3


def test_every_benchmark_label_names_a_column_it_writes(everyday_run):
    # Stale labels (infeasible, p95_excess_pct) outlived their columns once; the benchmark's words
    # in output/labels.py must each name a column of one of its tables.
    from smds_cli.control.scenarios import scenario_parameters
    from smds_cli.output.labels import BENCHMARK_LABELS

    tables = (everyday_run.summary, everyday_run.groups, everyday_run.bands, scenario_parameters(load_scenario()))
    columns = {column for table in tables for column in table.columns}
    assert set(BENCHMARK_LABELS) <= columns, set(BENCHMARK_LABELS) - columns
