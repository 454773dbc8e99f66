"""smds fis show|convert|eval, and malformed system files."""

import os
from pathlib import Path

import pandas as pd
import pytest

from smds_cli.datasets import datasets_dir


def test_fis_show_convert_and_eval(run, tmp_path):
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


def test_malformed_fis_names_the_line_and_writes_nothing(run, tmp_path):
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\n[Input1]\nName='a'\nRange=[0 1]\nMF1='lo':'wiggle',[0 1]\n")
    out = tmp_path / "out.json"
    result = run("fis", "convert", bad, out)
    assert result.exit_code == 1
    assert "bad.fis" in result.stderr and "wiggle" in result.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.fis"]


def test_malformed_json(run, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    result = run("fis", "show", bad)
    assert result.exit_code == 1 and "format" in result.stderr


CORPUS = Path(__file__).resolve().parents[1] / "data" / "fis_corpus"


def test_eval_out_of_range_policies(run, tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s\n300,400\n900,6429\n")
    default = run("fis", "eval", "paper", "--inputs", cases, "--format", "csv")
    assert default.exit_code == 0 and "evaluated as they are" in default.stderr
    nan = run("fis", "eval", "paper", "--inputs", cases, "--format", "csv", "--out-of-range", "nan")
    assert nan.exit_code == 0 and nan.stdout.splitlines()[-1] == "900.0,6429.0,"
    out = tmp_path / "out.csv"
    refused = run("fis", "eval", "paper", "--inputs", cases, "--out-of-range", "error", "--out", out)
    assert refused.exit_code == 1 and not out.exists()
    assert refused.stderr.strip().splitlines() == [
        f"error: {cases}: input 'Fn_s' in row 3 is 6429, outside its range [0.0, 2800.0] "
        "(1 value(s) outside in all; out-of-range policy 'error')"
    ]
    assert run("fis", "eval", "paper", "--inputs", cases, "--out-of-range", "wrap").exit_code == 2


def test_hostile_files_are_one_error_line_and_write_nothing(run, tmp_path):
    for name in ("name_with_quote.json", "section_input_twice.fis", "points_ten_million.json"):
        out = tmp_path / "out.fis"
        result = run("fis", "convert", CORPUS / name, out)
        assert result.exit_code == 1 and len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert result.stderr.startswith(f"error: {CORPUS / name}: ") and not out.exists()
    fifo = tmp_path / "pipe.fis"
    os.mkfifo(fifo)
    result = run("fis", "show", fifo)
    assert result.exit_code == 1 and "expected a regular file, but it is a FIFO" in result.stderr


def test_matlab_like_files_show_convert_and_evaluate(run, tmp_path):
    source = CORPUS / "matlab_duplicate_names_range_zero.fis"
    shown = run("fis", "show", source)
    assert shown.exit_code == 0 and "THEN correction is plane (set 4)" in shown.stdout
    converted = tmp_path / "thrower.json"
    assert run("fis", "convert", source, converted).exit_code == 0
    cases = tmp_path / "cases.csv"
    cases.write_text("miss,angle\n0.5,0.8\n")
    from_fis = run("fis", "eval", source, "--inputs", cases, "--format", "csv")
    from_json = run("fis", "eval", converted, "--inputs", cases, "--format", "csv")
    assert from_fis.exit_code == 0 and from_fis.stdout == from_json.stdout


def test_eval_nan_policy_does_not_say_no_rule_fired(run, tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s\n300,400\n-100,400\n")
    nan = run("fis", "eval", "paper", "--inputs", cases, "--format", "csv", "--out-of-range", "nan")
    assert nan.exit_code == 0 and nan.stdout.splitlines()[-1] == "-100.0,400.0,"
    assert nan.stderr.splitlines() == [
        "warning: 1 value(s) of input 'Ft_s' outside its range [0.0, 900.0] (first -100); outputs set to NaN"
    ]
    matlab = run("fis", "eval", "paper", "--inputs", cases, "--format", "csv")  # evaluated: none fired
    assert "warning: no rule fired for output 'Sm_s' in 1 case(s)" in matlab.stderr


def test_json_with_a_repeated_or_misspelt_key_is_one_error_line(run, tmp_path):
    from smds_cli import load_fis
    from smds_cli.fuzzy.json_file import dumps

    text = dumps(load_fis("paper"))
    for name, old, new, message in [
        ("dup.json", '"points": 101,', '"points": 101, "points": 7,', "points: repeated key (101, then 7)"),
        ("typo.json", '"weight": 1', '"weigth": 0.1', "rules[0].weigth: unknown key; expected one of if, then"),
    ]:
        path = tmp_path / name
        path.write_text(text.replace(old, new, 1))
        result = run("fis", "show", path)
        assert result.exit_code == 1 and result.stdout == ""
        lines = result.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {path}: {message}"), lines


def test_fis_export_writes_the_pair_and_states_the_tables_bound(run, tmp_path):
    result = run("fis", "export", "paper", "--out", tmp_path / "smds_system.c")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["smds_system.c", "smds_system.h"]
    assert "int smds_evaluate(const double *inputs, double *outputs);" in (tmp_path / "smds_system.h").read_text()
    assert "wrote" in result.stderr and "#include <math.h>" in (tmp_path / "smds_system.c").read_text()
    single = run("fis", "export", "paper", "--float", "--out", tmp_path / "f.c")
    assert single.exit_code == 0 and "const float *inputs" in (tmp_path / "f.h").read_text()
    table = run("fis", "export", "paper", "--to", "lut", "--max-error", "3", "--out", tmp_path / "lut.c")
    assert table.exit_code == 0, table.output
    assert "Sm_s: within 3 gf (the bound), largest error found" in table.stdout
    assert "nodes (" in table.stdout and (tmp_path / "lut.h").exists()


@pytest.mark.parametrize(
    ("arguments", "code", "message"),
    [
        (["--max-error", "1"], 2, "applies to --to lut, not --to c"),
        (["--out", "x.txt"], 1, "--out x.txt: expected a .c file name"),
        (["--to", "lut", "--max-error", "-1"], 1, "error bound must be a positive number"),
        (["--to", "fortran"], 2, "fortran"),
    ],
)
def test_fis_export_refuses_in_one_line_and_writes_nothing(run, tmp_path, monkeypatch, arguments, code, message):
    monkeypatch.chdir(tmp_path)
    result = run("fis", "export", "paper", *arguments)
    assert result.exit_code == code and message in result.stderr and "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_fis_export_never_writes_into_the_shipped_data(run):
    target = datasets_dir() / "paper" / "smds_review_probe.c"
    try:
        result = run("fis", "export", "paper", "--out", target)
        assert result.exit_code == 1 and "choose another output" in result.stderr
    finally:
        written = [p for p in (target, target.with_suffix(".h")) if p.exists()]
        for path in written:
            path.unlink()
    assert written == []
