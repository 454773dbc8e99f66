"""smds simulate: Tables 7 and 8 on the terminal, unrounded CSV, the closed loop as JSON and tables."""

import json

import pandas as pd
import pytest


def test_simulate_lift_prints_tables_7_and_8(run):
    result = run("simulate")
    assert result.exit_code == 0, result.output
    assert "Table 7" in result.stdout and "Table 8" in result.stdout
    # Table 7's CoF 0.07 row; * marks the cells whose slip grip is past the SMDS's Fn_s range.
    assert "| 0.07 | 180 | 257* | 257* | 257* |" in result.stdout  # piped without COLUMNS: Markdown (issue 21)
    assert "(Fn_s) is past the SMDS's input range" in result.stdout
    assert result.stderr == ""  # a default run is quiet


def test_simulate_lift_csv_is_unrounded(run, tmp_path):
    out = tmp_path / "lift.csv"
    result = run("simulate", "--weights", "300,900", "--cofs", "0.75", "--format", "csv", "--out", out)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out)
    assert table.columns.tolist() == ["weight_gf", "cof", "fn_gf", "sm_gf", "sm_pct", "outside_range"]
    assert table["sm_gf"].tolist() == pytest.approx([34.55, 125.91], abs=0.005)


def test_simulate_grasp_json_and_summary(run, tmp_path):
    out = tmp_path / "loop.json"
    result = run("simulate", "--mode", "grasp", "--cof", "0.21", "--format", "json", "--out", out)
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert list(data["series"][1]) == ["cof", "step", "time_s", "ft_gf", "fn_gf", "sm_gf", "sm_pct"]
    assert data["summary"][0]["stopped_by"] == "weight limit"
    assert "Closed loop per CoF" in result.stdout


def test_simulate_grasp_terminal_shows_summary_and_series(run):
    result = run("simulate", "--mode", "grasp", "--cof", "0.21,0.55")
    assert result.exit_code == 0
    assert "Closed loop per CoF" in result.stdout and "Table 6" in result.stdout


@pytest.mark.parametrize(
    ("args", "option", "mode"),
    [
        (("--cof", "0.3"), "--cof", "grasp"),
        (("--step-s", "0.1"), "--step-s", "grasp"),
        (("--mode", "grasp", "--weights", "300"), "--weights", "lift"),
        (("--mode", "grasp", "--cofs", "0.5"), "--cofs", "lift"),
    ],
)
def test_an_option_of_the_other_mode_is_a_usage_error(run, args, option, mode):
    result = run("simulate", *args)
    assert result.exit_code == 2
    assert f"Invalid value for {option}: applies to --mode {mode}" in result.stderr
    assert "Traceback" not in result.output


def test_grasp_options_reach_the_loop(run, tmp_path):
    out = tmp_path / "loop.csv"
    result = run("simulate", "--mode", "grasp", "--cof", "0.21", "--step-s", "0.1", "--format", "csv", "--out", out)
    assert result.exit_code == 0, result.output
    assert pd.read_csv(out)["time_s"].iloc[:3].tolist() == [0.0, 0.1, 0.2]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--weights", "1e308"), "--weights: expected values up to 1e+06 gf, but got 1e+308"),
        (("--weights", "300,2e6"), "--weights: expected values up to 1e+06 gf, but got 2000000"),
        (
            ("--weights", "1e6", "--cofs", "1e-310"),
            "--cofs: the slip grip W / (2 mu) of 1000000 gf at CoF 1e-310 is not a finite number; "
            "expected CoFs of at least 1e-302 at this weight",
        ),
        (("--cofs", "3"), "--cofs: expected values up to 2, but got 3"),
        (("--mode", "grasp", "--cof", "0.2,5"), "--cof: expected values up to 2, but got 5"),
    ],
)
def test_weights_and_cofs_are_refused_naming_the_option(run, args, message):
    # Before: --weights 1e308 gave "input 'Fn_s' in row 4 is not a finite number" and a numpy
    # "overflow encountered in divide" warning.
    result = run("simulate", *args)
    assert result.exit_code == 1 and result.stdout == ""
    assert result.stderr.splitlines() == [f"error: {message}"]


def test_the_largest_weight_is_simulated_quietly(run):
    result = run("simulate", "--weights", "1e6", "--cofs", "0.75", "--format", "csv")
    assert result.exit_code == 0 and result.stderr == ""
    assert result.stdout.splitlines()[1].startswith("1000000.0,0.75,666666.6666666")
