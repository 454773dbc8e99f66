"""smds build-fis, alone and end to end with analyze --bootstrap, compare, fis show and simulate;
the bootstrap of the points and of analyze's subjects; options checked before anything is
written; one-line errors."""

import json

import pytest

from smds_cli.datasets import dataset_path
from smds_cli.design.sets import DesignSettings, training_points
from smds_cli.trials.bootstrap import interval, resampled_optima
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.trial_table import read_trial_table

PAPER_TABLE = dataset_path("paper", "human_optimum.csv")


@pytest.fixture(scope="module")
def demo_analysis(tmp_path_factory):
    from typer.testing import CliRunner

    from smds_cli.cli import app

    out = tmp_path_factory.mktemp("analysis")
    arguments = ["analyze", str(dataset_path("demo")), "--out", str(out), "--format", "csv", "--bootstrap", "200"]
    result = CliRunner().invoke(app, arguments + ["--seed", "4"])
    assert result.exit_code == 0, result.output
    return out


def test_analyze_bootstrap_writes_intervals(demo_analysis):
    header = (demo_analysis / "optimum.csv").read_text().splitlines()[0].split(",")
    assert header[:9] == [
        "weight_gf",
        "cof",
        "status",
        "n_trials",
        "n_used",
        "sm_gf",
        "sm_pct",
        "ci_low_gf",
        "ci_high_gf",
    ]


def test_build_fis_end_to_end_from_the_demo_analysis(run, tmp_path, demo_analysis):
    system = tmp_path / "built.json"
    result = run("build-fis", demo_analysis / "optimum.csv", "--out", system)
    assert result.exit_code == 0, result.output
    assert system.exists() and (tmp_path / "built.fis").exists()
    titles = ("Rule table", "Rule table in words", "Where each cell came from", "leave-one-out", "paper's SMDS")
    for title in titles + ("Output surface", "at other output samplings", "Largest move at 201, 1001 samples"):
        assert title in result.stdout
    compared = run("compare", "--human", demo_analysis / "optimum.csv", "--fis", system)
    assert compared.exit_code == 0, compared.output
    assert "Human bootstrap interval (gf)" in compared.stdout
    shown = run("fis", "show", tmp_path / "built.fis")
    assert shown.exit_code == 0
    loop = run("simulate", "--fis", system, "--mode", "grasp", "--cof", "0.3")
    assert loop.exit_code == 0


def test_build_fis_json_reports_both_methods_and_monotonicity(run, tmp_path):
    result = run("build-fis", PAPER_TABLE, "--out", tmp_path / "s.json", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert [m["label"] for m in data["methods"]] == ["default", "tune"]
    assert data["fit"]["mean_abs_error_gf"] <= data["paper_fit"]["mean_abs_error_gf"]
    assert [row["monotone"] for row in data["monotonicity"]] == [True, False]
    built = [row for row in data["resolution"] if row["system"] == "built"]
    assert [row["output_samples"] for row in built] == ["101 points", "201 points", "1001 points", "continuous"]
    assert all(row["largest_move_gf"] < 1.0 and row["monotone"] for row in built)


def test_build_fis_type_sugeno_writes_the_sugeno_form(run, tmp_path):
    result = run("build-fis", PAPER_TABLE, "--out", tmp_path / "s.json", "--type", "sugeno", "--format", "json")
    assert result.exit_code == 0, result.output
    text = (tmp_path / "s.fis").read_text()
    assert "Type='sugeno'" in text and "DefuzzMethod='wtaver'" in text and "'constant'" in text
    assert json.loads(result.stdout)["resolution"][0]["output_samples"] == "none (Sugeno)"


def test_bootstrap_spread_is_shown(run, tmp_path):
    result = run(
        "build-fis",
        PAPER_TABLE,
        "--out",
        tmp_path / "s.json",
        "--bootstrap",
        "5",
        "--seed",
        "2",
        "--format",
        "markdown",
    )
    assert result.exit_code == 0, result.output
    assert "Spread of the design over 5 bootstrap resamples of the points" in result.stdout
    assert "(design sensitivity), not the human optima's uncertainty (--trials gives that)" in result.stdout


def test_subject_bootstrap_from_the_demo_analysis(run, tmp_path, demo_analysis):
    arguments = ["build-fis", demo_analysis / "optimum.csv", "--out", tmp_path / "s.json", "--bootstrap", "20"]
    arguments += ["--trials", demo_analysis / "trials.csv", "--seed", "4"]
    shown = run(*arguments, "--format", "markdown")
    assert shown.exit_code == 0, shown.output
    assert "Spread of the design over 20 bootstrap resamples of the subjects (lowest14 optima" in shown.stdout
    assert "note: the lowest-14 average of a resample" in shown.stderr
    data = json.loads(run(*arguments, "--format", "json").stdout)  # the seed's repeat: tests/design
    assert data["spread_of"] == "subjects" and len(data["spread"]) == 15
    assert all(row["resamples"] == 20 and row["sd_sm_gf"] > 0 for row in data["spread"])


def test_the_subject_resamples_are_analyzes(demo_analysis):
    # analyze --bootstrap 200 --seed 4 wrote each point's interval; the same draws of the
    # subjects, as build-fis --trials --seed 4 makes them, give the same intervals.
    human = read_human_table(demo_analysis / "optimum.csv")
    points = training_points(human, DesignSettings())
    trials = read_trial_table(demo_analysis / "trials.csv")
    optima = resampled_optima(trials.ok, points, "lowest14", 200, seed=4)
    for column, point in enumerate(points.itertuples(index=False)):
        assert interval(optima[:, column], 0.95, 14) == pytest.approx((point.ci_low_gf, point.ci_high_gf))


def test_trials_that_do_not_match_give_one_line(run, tmp_path, demo_analysis):
    trials = demo_analysis / "trials.csv"
    result = run("build-fis", PAPER_TABLE, "--out", tmp_path / "s.json", "--bootstrap", "5", "--trials", trials)
    assert result.exit_code == 1 and len(result.stderr.strip().splitlines()) == 1
    assert "at 300 gf / 0.55 its 70 ok trial(s) give a lowest14 optimum of 45.68 gf" in result.stderr
    optimum = demo_analysis / "optimum.csv"
    result = run("build-fis", optimum, "--out", tmp_path / "s.json", "--bootstrap", "5", "--trials", optimum)
    assert result.exit_code == 1 and "missing column(s) subject" in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--fis-out", "b.txt"], "--fis-out b.txt: expected a .fis file name"),
        (["--out", "a.fis"], "--out a.fis: expected a .json file name"),
        (["--tune", "--smoothing", "2"], "--tune and --smoothing both choose the smoothing: give one of them"),
        (["--smoothing", "-1"], "--smoothing must be a positive number"),
        (["--fn-sets", "2"], "--fn-sets must be at least 3"),
        (["--bootstrap", "1000000000"], "--bootstrap must be at most 100,000 resamples"),
        (["--trials", "absent.csv"], "--trials needs --bootstrap N"),
        (["--bootstrap", "5", "--estimator", "quantile"], "--estimator needs --trials"),
        (["--bootstrap", "5", "--trials", "absent.csv", "--out", "a.fis"], "--out a.fis: expected a .json file name"),
    ],
)
def test_options_are_checked_before_anything_is_written(run, tmp_path, monkeypatch, arguments, message):
    monkeypatch.chdir(tmp_path)
    result = run("build-fis", PAPER_TABLE, *arguments)
    assert result.exit_code == 1 and message in result.stderr and "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_bad_tables_give_one_line_and_write_nothing(run, tmp_path):
    table = tmp_path / "human.csv"
    table.write_text(
        "weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct\n300,0.5,ok,70,70,40,13\n500,0.5,ok,70,70,60,12\n"
    )
    result = run("build-fis", table, "--out", tmp_path / "s.json")
    # Two forces, one in each leave-one-out fold: no number of Fn_s sets (three at least) will
    # do (this once said "use --fn-sets 3 or fewer", which then failed with a traceback).
    assert result.exit_code == 1 and "fewer points than sets): add points" in result.stderr
    three = run("build-fis", table, "--fn-sets", "3", "--out", tmp_path / "s.json")
    assert three.exit_code == 1 and "Traceback" not in three.output and "add points" in three.stderr
    infinite = tmp_path / "inf.csv"
    infinite.write_text(
        "weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct\n300,0.5,ok,70,70,40,13\ninf,0.5,ok,70,70,60,12\n"
    )
    result = run("build-fis", infinite, "--out", tmp_path / "s.json")
    assert result.exit_code == 1 and "row 3, column weight_gf: expected a finite number" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "s.json").exists() and not (tmp_path / "s.fis").exists()
