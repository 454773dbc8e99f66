"""smds benchmark: the scenario above the results, machine formats unrounded, one row per episode
on request, the same numbers for the same seed, and bad input as one line with nothing written."""

import json

import pandas as pd
import pytest

from smds_cli.control.benchmark import EPISODE_COLUMNS, SUMMARY_COLUMNS
from smds_cli.control.scenarios import load_scenario, scenario_record


@pytest.fixture(scope="module")
def episodes_csv(tmp_path_factory):
    """A small default run's summary (CSV) and episodes, written once for the module."""
    from typer.testing import CliRunner

    from smds_cli.cli import app

    folder = tmp_path_factory.mktemp("bench")
    args = ["benchmark", "--episodes", "400", "--format", "csv", "--out", folder / "summary.csv"]
    result = CliRunner().invoke(app, [str(a) for a in args + ["--episodes-out", folder / "episodes.csv"]])
    assert result.exit_code == 0, result.output
    return folder


def test_terminal_shows_the_scenario_then_the_results(run):
    result = run("benchmark", "--episodes", "300", "--controllers", "paper,fixed:0.2,oracle")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert out.index("Scenario gentle") < out.index("uniform 100-1000") < out.index("Controllers on the same 300")
    assert out.index("Controllers on the same 300") < out.index("Per CoF band")
    assert "fixed:0.2" in out and "oracle" in out and "peak_acceleration_g" in out


def test_csv_summary_and_episode_rows(episodes_csv):
    summary = pd.read_csv(episodes_csv / "summary.csv")
    assert summary.columns.tolist() == SUMMARY_COLUMNS
    assert summary["controller"].tolist() == [
        "paper",
        "fixed:0.1",
        "fixed:0.2",
        "fixed:0.4",
        "human",
        "reactive",
        "oracle",
    ]
    assert (summary["episodes"] == 400).all()
    assert summary.loc[summary["controller"] == "oracle", "drop_rate"].iloc[0] == 0
    rows = pd.read_csv(episodes_csv / "episodes.csv")
    assert rows.columns.tolist() == EPISODE_COLUMNS and len(rows) == 7 * 400
    feasible = rows[(rows["controller"] == "paper") & rows["feasible"]]
    assert summary["drop_rate"].iloc[0] == pytest.approx(feasible["dropped"].mean(), rel=1e-15)


def test_json_carries_the_scenario_and_both_tables(run):
    result = run("benchmark", "--episodes", "200", "--controllers", "fixed:0.3", "--scenario", "brisk", "-f", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["scenario"] == json.loads(json.dumps(scenario_record(load_scenario("brisk"))))
    assert data["seed"] == 1 and len(data["summary"]) == 1 and len(data["bands"]) == 5


def test_same_seed_same_numbers_and_step_option(run, tmp_path, episodes_csv):
    again = tmp_path / "again.csv"
    assert run("benchmark", "--episodes", "400", "-f", "csv", "--out", again, "--jobs", "2").exit_code == 0
    assert again.read_text() == (episodes_csv / "summary.csv").read_text()
    fine = run("benchmark", "--episodes", "200", "--controllers", "fixed:0.2", "--step-s", "0.05", "-f", "json")
    coarse = run("benchmark", "--episodes", "200", "--controllers", "fixed:0.2", "-f", "json")
    fine_s, coarse_s = (json.loads(r.stdout)["summary"][0]["mean_liftoff_s"] for r in (fine, coarse))
    assert json.loads(fine.stdout)["scenario"]["step_s"] == 0.05 and fine_s < coarse_s / 3


def test_markdown_to_a_file_still_shows_the_summary(run, tmp_path):
    out = tmp_path / "bench.md"
    result = run("benchmark", "--episodes", "200", "--controllers", "human", "--out", out)
    assert result.exit_code == 0
    text = out.read_text()
    assert text.startswith("**Scenario gentle") and "| human | 0.07 |" in text
    assert "Controllers on the same 200" in result.stdout


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"weight": 300}, "unknown key 'weight'"),
        ({"weight_gf": {"uniform": [-100, 300]}}, "key 'weight_gf': expected positive weights, but got -100"),
        ({"cof": 3}, "key 'cof': expected CoFs in (0, 2], but got 3"),
        ({"cof": {"log_uniform": []}}, "key 'cof': log_uniform needs its parameters [low, high]"),
    ],
)
def test_bad_scenario_file_is_one_line_and_writes_nothing(run, tmp_path, data, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    out, episodes = tmp_path / "out.csv", tmp_path / "episodes.csv"
    result = run("benchmark", "--scenario", path, "--out", out, "--episodes-out", episodes)
    assert result.exit_code == 1
    assert result.stderr.strip() == f"error: {path}: {result.stderr.strip().split(': ', 2)[2]}"
    assert message in result.stderr and "Traceback" not in result.output
    assert not out.exists() and not episodes.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--controllers", "paper,pid"), "unknown controller 'pid'"),
        (("--scenario", "windy"), "unknown scenario 'windy'"),
        (("--step-s", "-1"), "--step-s: key 'step_s': expected a control step from 0.001 to 10 s, but got -1"),
    ],
)
def test_bad_options_are_one_line(run, args, message):
    result = run("benchmark", "--episodes", "10", *args)
    assert result.exit_code == 1 and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_plot_benchmark_from_an_episodes_file(run, episodes_csv, tmp_path):
    out = tmp_path / "benchmark.png"
    result = run("plot", "benchmark", "--episodes", episodes_csv / "episodes.csv", "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "wrong.csv").write_text("controller,episode\npaper,0\n")
    bad = run("plot", "benchmark", "--episodes", tmp_path / "wrong.csv", "--out", tmp_path / "x.png")
    assert bad.exit_code == 1 and "missing column(s)" in bad.stderr and not (tmp_path / "x.png").exists()


def test_an_episodes_file_that_cannot_be_written_is_refused_before_anything_is(run, tmp_path):
    (tmp_path / "afile").write_text("")
    out = tmp_path / "b.csv"
    result = run("benchmark", "--episodes", "50", "--out", out, "--episodes-out", tmp_path / "afile" / "e.csv")
    assert result.exit_code == 1 and "--episodes-out" in result.stderr and "is not a folder" in result.stderr
    assert not out.exists() and "wrote" not in result.stderr
    both = run("benchmark", "--episodes", "50", "--out", out, "--episodes-out", tmp_path / "e.csv", "-f", "csv")
    assert both.exit_code == 0 and both.stderr.count("wrote") == 2
    assert out.read_text().startswith("controller,") and (tmp_path / "e.csv").read_text().startswith("controller,")
