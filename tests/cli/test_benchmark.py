"""smds benchmark: the scenario above the results, machine formats unrounded, one row per episode
on request, the same numbers for the same seed, bad input as one line with nothing written, no
input ever an output, and bounded runs refused before any work."""

import json

import pandas as pd
import pytest

from smds_cli.control.episode_table import EPISODE_COLUMNS
from smds_cli.control.scenarios import load_scenario, scenario_record
from smds_cli.control.tallies import SUMMARY_COLUMNS
from smds_cli.fuzzy.loading import load_fis, save_fis

DEFAULT = ["paper", "hybrid:paper", "fixed:0.1", "fixed:0.2", "fixed:0.4", "human", "reactive", "oracle"]


@pytest.fixture(scope="module")
def episodes_csv(tmp_path_factory):
    """A small default run's summary (CSV) and episodes, written once for the module."""
    from typer.testing import CliRunner

    from smds_cli.cli import app

    folder = tmp_path_factory.mktemp("bench")
    args = ["benchmark", "--episodes", "300", "--format", "csv", "--out", folder / "summary.csv"]
    result = CliRunner().invoke(app, [str(a) for a in args + ["--episodes-out", folder / "episodes.csv"]])
    assert result.exit_code == 0, result.output
    return folder


def test_terminal_shows_the_scenario_then_the_results(run):
    result = run("benchmark", "--episodes", "200", "--controllers", "paper,fixed:0.2,oracle")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert out.index("Scenario everyday") < out.index("uniform 100-1000") < out.index("Controllers on the same 200")
    order = ["Controllers on the same 200", "Paired with paper", "first failure, by cause", "Per CoF band"]
    assert [out.index(words) for words in order] == sorted(out.index(words) for words in order)
    assert "fixed:0.2" in out and "oracle" in out and "peak_acceleration_g" in out


def test_csv_summary_and_episode_rows(episodes_csv):
    summary = pd.read_csv(episodes_csv / "summary.csv")
    assert summary.columns.tolist() == SUMMARY_COLUMNS
    assert summary["controller"].tolist() == DEFAULT and (summary["episodes"] == 300).all()
    assert summary.loc[summary["controller"] == "oracle", "drop_rate"].iloc[0] == 0
    rows = pd.read_csv(episodes_csv / "episodes.csv")
    assert rows.columns.tolist() == EPISODE_COLUMNS and len(rows) == 8 * 300
    feasible = rows[(rows["controller"] == "paper") & rows["feasible"]]
    assert summary["drop_rate"].iloc[0] == pytest.approx(feasible["dropped"].mean(), rel=1e-15)


def test_json_carries_the_scenario_and_every_table(run):
    result = run("benchmark", "--episodes", "150", "--controllers", "fixed:0.3", "--scenario", "rough", "-f", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["scenario"] == json.loads(json.dumps(scenario_record(load_scenario("rough"))))
    assert data["seed"] == 1 and data["reference"] == "paper"
    assert [row["controller"] for row in data["summary"]] == ["paper", "fixed:0.3"]  # the reference is run too
    assert {row["grouping"] for row in data["groups"]} == {
        "cof_band",
        "friction_loss",
        "peak_acceleration",
        "bump",
        "fragile",
    }
    assert data["paired"][1]["mcnemar_p"] <= 1 and "friction_loss" in data["causes"][0]


def test_same_seed_same_numbers_in_any_jobs(run, tmp_path, episodes_csv):
    again = tmp_path / "again.csv"
    assert run("benchmark", "--episodes", "300", "-f", "csv", "--out", again, "--jobs", "2").exit_code == 0
    assert again.read_text() == (episodes_csv / "summary.csv").read_text()
    fine = run("benchmark", "--episodes", "150", "--controllers", "fixed:0.2", "--step-s", "0.05", "-f", "json")
    coarse = run("benchmark", "--episodes", "150", "--controllers", "fixed:0.2", "-f", "json")
    fine_s, coarse_s = (json.loads(r.stdout)["summary"][1]["mean_liftoff_s"] for r in (fine, coarse))
    assert json.loads(fine.stdout)["scenario"]["step_s"] == 0.05 and fine_s < coarse_s / 3


def test_markdown_to_a_file_still_shows_the_summary(run, tmp_path):
    out = tmp_path / "bench.md"
    result = run("benchmark", "--episodes", "150", "--controllers", "human", "--reference", "human", "--out", out)
    assert result.exit_code == 0
    text = out.read_text()
    assert text.startswith("**Scenario everyday") and "| human | 0.07 |" in text
    assert "Controllers on the same 150" in result.stdout


def test_the_margin_output_is_named(run, tmp_path, paper_system):
    import dataclasses

    margin, other = (dataclasses.replace(paper_system.outputs[0], name=name) for name in ("Margin", "Other"))
    rules = tuple(dataclasses.replace(r, consequent=r.consequent * 2) for r in paper_system.rules)
    renamed = dataclasses.replace(paper_system, outputs=(margin, other), rules=rules)
    save_fis(renamed, tmp_path / "two.json")
    spec = f"hybrid:{tmp_path / 'two.json'}"
    refused = run("benchmark", "--episodes", "20", "--controllers", spec, "--reference", spec)
    assert refused.exit_code == 1 and "expected an output named Sm_s" in refused.stderr
    named = run(
        "benchmark", "--episodes", "20", "--controllers", spec, "--reference", spec, "--output", "Margin", "-f", "csv"
    )
    assert named.exit_code == 0, named.output


def test_a_controller_file_named_with_a_colon_is_an_input(run, tmp_path, monkeypatch):
    # --controllers ./odd:name.json --out ./odd:name.json once overwrote the controller.
    monkeypatch.chdir(tmp_path)
    save_fis(load_fis("paper"), tmp_path / "odd:name.json")
    before = (tmp_path / "odd:name.json").read_bytes()
    result = run("benchmark", "--episodes", "20", "--controllers", "./odd:name.json", "--out", "./odd:name.json")
    assert result.exit_code == 1 and "this is an input of the command" in result.stderr
    again = run(
        "benchmark", "--episodes", "20", "--controllers", "./odd:name.json", "--episodes-out", "./odd:name.json"
    )
    assert again.exit_code == 1 and "this is an input of the command" in again.stderr
    assert (tmp_path / "odd:name.json").read_bytes() == before
    scenario = tmp_path / "task.json"
    scenario.write_text("{}")
    third = run("benchmark", "--episodes", "20", "--scenario", scenario, "--out", scenario)
    assert third.exit_code == 1 and "this is an input" in third.stderr and scenario.read_text() == "{}"


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"weight": 300}, 'unknown key "weight"'),
        ({"weight_gf": {"uniform": [-100, 300]}}, "key 'weight_gf': expected weights in (0, 1e6] gf, but got -100"),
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
    assert message in result.stderr and "Traceback" not in result.output
    assert len(result.stderr.strip().splitlines()) == 1
    assert not out.exists() and not episodes.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--controllers", "paper,pid"), "unknown controller 'pid'"),
        (("--scenario", "windy"), "unknown scenario 'windy'"),
        (("--step-s", "-1"), "step_s: key 'step_s': expected a control step from 0.001 to 10 s, but got -1"),
        (("--reference", "pid"), "unknown controller 'pid'"),
        (("--output", "Nope"), "no output named 'Nope'"),
    ],
)
def test_bad_options_are_one_line(run, args, message):
    result = run("benchmark", "--episodes", "10", *args)
    assert result.exit_code == 1 and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_a_trillion_episodes_are_refused_before_any_work(run, tmp_path):
    # 10^12 episodes once went on to allocate them; the limit is checked first.
    result = run("benchmark", "--episodes", "1000000000000")
    assert result.exit_code == 2 and "--episodes" in result.output and "10000000" in result.output
    rows = run("benchmark", "--episodes", "1000000", "--episodes-out", tmp_path / "e.csv")
    assert rows.exit_code == 2 and "--episodes-out" in rows.output and "2,000,000" in rows.output
    assert not (tmp_path / "e.csv").exists()


def test_plot_benchmark_from_an_episodes_file(run, episodes_csv, tmp_path):
    out = tmp_path / "benchmark.png"
    result = run("plot", "benchmark", "--episodes", episodes_csv / "episodes.csv", "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "wrong.csv").write_text("controller,episode\npaper,0\n")
    bad = run("plot", "benchmark", "--episodes", tmp_path / "wrong.csv", "--out", tmp_path / "x.png")
    assert bad.exit_code == 1 and "missing column(s)" in bad.stderr and not (tmp_path / "x.png").exists()


def test_plot_benchmark_refuses_1e308(run, episodes_csv, tmp_path):
    rows = pd.read_csv(episodes_csv / "episodes.csv")
    rows.loc[3, "excess_pct"] = 1e308
    rows.to_csv(tmp_path / "huge.csv", index=False)
    result = run("plot", "benchmark", "--episodes", tmp_path / "huge.csv", "--out", tmp_path / "x.png")
    assert result.exit_code == 1 and "row 5, column excess_pct" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not (tmp_path / "x.png").exists()


def test_an_episodes_file_that_cannot_be_written_is_refused_before_anything_is(run, tmp_path):
    (tmp_path / "afile").write_text("")
    out = tmp_path / "b.csv"
    result = run("benchmark", "--episodes", "30", "--out", out, "--episodes-out", tmp_path / "afile" / "e.csv")
    assert result.exit_code == 1 and "--episodes-out" in result.stderr and "is not a folder" in result.stderr
    assert not out.exists() and "wrote" not in result.stderr
    both = run("benchmark", "--episodes", "30", "--out", out, "--episodes-out", tmp_path / "e.csv", "-f", "csv")
    assert both.exit_code == 0 and both.stderr.count("wrote") == 2
    assert out.read_text().startswith("controller,") and (tmp_path / "e.csv").read_text().startswith("controller,")
