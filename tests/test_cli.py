"""The command line: every command runs, has help, and turns bad input into one line and an exit code."""

import ast
import json
from pathlib import Path

import pandas as pd
import pytest
import typer
from typer.testing import CliRunner

from smds_cli import __version__
from smds_cli.cli import app

runner = CliRunner()
PACKAGE = Path(__file__).resolve().parent.parent / "smds_cli"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_version():
    result = run("--version")
    assert result.exit_code == 0 and result.stdout.strip() == f"smds {__version__}"


def _commands(group: typer.Typer, prefix=()):
    for info in group.registered_commands:
        yield (*prefix, info.name or info.callback.__name__.replace("_", "-"))
    for sub in group.registered_groups:
        yield from _commands(sub.typer_instance, (*prefix, sub.name))


@pytest.mark.parametrize("command", list(_commands(app)))
def test_every_command_has_help_with_an_example(command):
    result = run(*command, "--help")
    assert result.exit_code == 0, result.output
    assert "Example:" in result.stdout


def test_only_the_cli_layer_imports_typer_or_rich():
    for path in PACKAGE.glob("*.py"):
        tree = ast.parse(path.read_text())
        names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        names += [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module]
        roots = {n.split(".")[0] for n in names}
        if path.name != "cli.py":
            assert "typer" not in roots, path.name
        if path.name not in ("cli.py", "cli_output.py"):
            assert "rich" not in roots, path.name


def test_simulate_lift_prints_tables_7_and_8():
    result = run("simulate")
    assert result.exit_code == 0, result.output
    assert "Table 7" in result.stdout and "Table 8" in result.stdout
    assert "│ 0.07 │    180 │    257 │    257 │    257 │" in result.stdout


def test_simulate_lift_csv_is_unrounded(tmp_path):
    out = tmp_path / "lift.csv"
    result = run("simulate", "--weights", "300,900", "--cofs", "0.75", "--format", "csv", "--out", out)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out)
    assert table.columns.tolist() == ["weight_gf", "cof", "fn_gf", "sm_gf", "sm_pct"]
    assert table["sm_gf"].tolist() == pytest.approx([34.55, 125.91], abs=0.005)


def test_simulate_grasp_json_and_summary(tmp_path):
    out = tmp_path / "loop.json"
    result = run("simulate", "--mode", "grasp", "--cof", "0.21", "--format", "json", "--out", out)
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert list(data["series"][1]) == ["cof", "step", "time_s", "ft_gf", "fn_gf", "sm_gf", "sm_pct"]
    assert data["summary"][0]["stopped_by"] == "weight limit"
    assert "Closed loop per CoF" in result.stdout


def test_simulate_grasp_terminal_shows_summary_and_series():
    result = run("simulate", "--mode", "grasp", "--cof", "0.21,0.55")
    assert result.exit_code == 0
    assert "Closed loop per CoF" in result.stdout and "Table 6" in result.stdout


def test_compare_markdown_and_latex():
    markdown = run("compare", "--format", "markdown")
    assert markdown.exit_code == 0
    assert "| Sm (gf) | SMDS | 35 | 43 | 68 | 103 | 180 |" in markdown.stdout
    latex = run("compare", "--format", "latex")
    assert "\\toprule" in latex.stdout and "\\bottomrule" in latex.stdout


def test_compare_terminal_lists_left_out_points():
    result = run("compare")
    assert result.exit_code == 0
    assert "Points left out" in result.stdout and "mean_abs_error_gf" in result.stdout


def test_fis_show_convert_and_eval(tmp_path):
    shown = run("fis", "show", "paper")
    assert shown.exit_code == 0 and "Rule table" in shown.stdout and "TMM" in shown.stdout
    converted = tmp_path / "smds.fis"
    assert run("fis", "convert", "paper", converted).exit_code == 0
    assert "MF5='VH':'trapmf',[700 900 Inf Inf]" in converted.read_text()
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s,note\n900,1607,a\n300,400,b\n")
    out = tmp_path / "out.csv"
    result = run("fis", "eval", converted, "--inputs", cases, "--format", "csv", "--out", out)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out)
    assert table.columns.tolist() == ["Ft_s", "Fn_s", "Sm_s"]
    assert table["Sm_s"].iloc[0] == pytest.approx(256.6493, abs=1e-4)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("simulate", "--fis", "nonesuch"), "unknown fuzzy system 'nonesuch'"),
        (("simulate", "--cofs", "0.5,-0.2"), "cofs: expected positive numbers, but got -0.2"),
        (("simulate", "--mode", "grasp", "--cof", "0"), "expected positive numbers, but got 0"),
        (("simulate", "--weights", "300,heavy"), "--weights: expected comma-separated numbers, but got 'heavy'"),
        (("simulate", "--fis", "missing.fis"), "missing.fis: no such file"),
    ],
)
def test_bad_input_is_one_line_and_exit_1(args, message):
    result = run(*args)
    assert result.exit_code == 1
    assert result.stderr.strip().splitlines() == [f"error: {result.stderr.strip()[7:]}"]
    assert message in result.stderr
    assert "Traceback" not in result.output


def test_malformed_fis_names_the_line_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\n[Input1]\nName='a'\nRange=[0 1]\nMF1='lo':'wiggle',[0 1]\n")
    out = tmp_path / "out.json"
    result = run("fis", "convert", bad, out)
    assert result.exit_code == 1
    assert "bad.fis" in result.stderr and "wiggle" in result.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.fis"]


def test_malformed_json(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    result = run("fis", "show", bad)
    assert result.exit_code == 1 and "format" in result.stderr


def test_unknown_option_is_a_usage_error():
    result = run("simulate", "--mode", "hover")
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_warnings_are_shown_as_lines():
    result = run("simulate")
    assert "warning: 4 value(s) of input 'Fn_s' outside its range" in result.stderr


def small_trial_set(tmp_path, broken: bool = False):
    import shutil

    from smds_cli.loading import dataset_path

    source = dataset_path("demo")
    manifest = pd.read_csv(source / "trials.csv", comment="#")
    point = manifest[(manifest["weight_gf"] == 300) & (manifest["cof"] == 0.55)].head(5).copy()
    for file in point["file"]:
        (tmp_path / file).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(source / file, tmp_path / file)
    if broken:
        (tmp_path / point["file"].iloc[0]).write_text("")
    point.to_csv(tmp_path / "trials.csv", index=False)
    return tmp_path


def test_analyze_writes_tables_and_prints_table3(tmp_path):
    trial_set = small_trial_set(tmp_path / "set", broken=True)
    out = tmp_path / "out"
    result = run("analyze", trial_set, "--out", out)
    assert result.exit_code == 0, result.output
    assert "Table 3" in result.stdout and "Table 4" in result.stdout
    assert "rejected w300_mu0.55_E01_r1: empty" in result.stderr
    optimum = pd.read_csv(out / "optimum.csv")
    assert optimum[["status", "n_trials", "n_used"]].values.tolist() == [["ok", 5, 4]]
    assert pd.read_csv(out / "trials.csv")["status"].tolist()[0] == "empty"
    strict = run("analyze", trial_set, "--out", out, "--strict")
    assert strict.exit_code == 1 and "--strict" in strict.stderr


def test_analyze_csv_format_and_bad_manifest(tmp_path):
    trial_set = small_trial_set(tmp_path / "set")
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--format", "csv")
    assert result.exit_code == 0 and result.stdout.startswith("weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct")
    (trial_set / "trials.csv").write_text("trial_id,subject,weight_gf,cof,repetition,file\na,E1,300,-1,1,x.csv\n")
    bad = run("analyze", trial_set, "--out", tmp_path / "out2")
    assert bad.exit_code == 1 and "row 2, column cof" in bad.stderr
    assert not (tmp_path / "out2").exists()


def test_synth_writes_a_trial_set(tmp_path, monkeypatch):
    import smds_cli.synth as synth

    few = synth.planted_points().head(1)
    monkeypatch.setattr(synth, "planted_points", lambda: few)
    result = run("synth", tmp_path / "demo", "--rate-hz", "100", "--seed", "3")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "demo" / "trials.csv").exists() and (tmp_path / "demo" / "README.md").exists()


def test_build_fis_end_to_end_from_the_demo_analysis(tmp_path):
    from smds_cli.loading import dataset_path

    out = tmp_path / "analysis"
    assert run("analyze", dataset_path("demo"), "--out", out, "--format", "csv").exit_code == 0
    system = tmp_path / "built.json"
    result = run("build-fis", out / "optimum.csv", "--out", system, "--no-cross-validation")
    assert result.exit_code == 0, result.output
    assert system.exists() and (tmp_path / "built.fis").exists()
    assert "Rule table" in result.stdout and "Where each rule came from" in result.stdout
    compared = run("compare", "--human", out / "optimum.csv", "--fis", system)
    assert compared.exit_code == 0, compared.output
    shown = run("fis", "show", tmp_path / "built.fis")
    assert shown.exit_code == 0
    loop = run("simulate", "--fis", system, "--mode", "grasp", "--cof", "0.3")
    assert loop.exit_code == 0


def test_build_fis_bad_table_writes_nothing(tmp_path):
    table = tmp_path / "human.csv"
    table.write_text(
        "weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct\n300,0.5,ok,70,70,40,13\n500,0.5,ok,70,70,60,12\n"
    )
    result = run("build-fis", table, "--out", tmp_path / "s.json")
    assert result.exit_code == 1 and "fewer points than sets" in result.stderr
    assert not (tmp_path / "s.json").exists()
