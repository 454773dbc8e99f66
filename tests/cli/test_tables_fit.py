"""Every command's terminal tables at COLUMNS=80: no line wider, no word cut (issue 21: the
benchmark showed controller names as 'fixe…' and piped tables came out 160 columns wide).

The truth is independent of the renderer: the names and intervals the commands print are known
before rendering (the controllers asked for, the paper's points), and each must appear whole.
"""

from __future__ import annotations

import re

import pandas as pd
import pytest

from smds_cli.cli.terminal import fit_to_width
from smds_cli.datasets import dataset_path
from tests.demo_sets import demo_subset

WIDTH = 80
CONTROLLERS = ["paper", "hybrid:paper", "fixed:0.1", "fixed:0.2", "fixed:0.4", "human", "reactive", "oracle"]


def _check_fits(text: str) -> None:
    lines = text.splitlines()
    assert lines, "nothing shown"
    widest = max(lines, key=len)
    assert len(widest) <= WIDTH, widest
    assert "…" not in text


@pytest.fixture
def columns_80(monkeypatch):
    monkeypatch.setenv("COLUMNS", str(WIDTH))


COMMANDS = {
    "fis show": ("fis", "show", "paper"),
    "simulate": ("simulate",),
    "simulate grasp": ("simulate", "--mode", "grasp", "--cof", "0.3"),
    "compare": ("compare",),
    "build-fis": ("build-fis", dataset_path("paper", "human_optimum.csv"), "--out", "s.json"),
}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_table_fits_80_columns(run, columns_80, tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    result = run(*COMMANDS[name])
    assert result.exit_code == 0, result.output
    _check_fits(result.stdout)
    assert "┃" in result.stdout  # a boxed table, not the plain text of a pipe without COLUMNS


def test_fis_eval_fits(run, columns_80, tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s\n300,400\n900,1607\n")
    result = run("fis", "eval", "paper", "--inputs", cases)
    assert result.exit_code == 0, result.output
    _check_fits(result.stdout)
    assert "256.649" in result.stdout  # Table 7: 900 gf at mu 0.28 (1607 gf) gives 256.6 gf


def test_benchmark_names_and_intervals_are_whole(run, columns_80):
    result = run("benchmark", "--episodes", "100")
    assert result.exit_code == 0, result.output
    _check_fits(result.stdout)
    for name in CONTROLLERS:  # the default controllers, each whole on one line
        assert re.search(rf"(^|\s){re.escape(name)}(\s|$)", result.stdout, re.M), name
    rates = re.findall(r"\([01]\.\S*", result.stdout)  # the rates' intervals, within [0, 1]
    assert rates and all(re.fullmatch(r"\(\d\.\d{3}-\d\.\d{3}\)", i) for i in rates), rates[:5]


def test_analyze_shows_intervals_and_notes_in_every_format(run, columns_80, tmp_path):
    trial_set, _ = demo_subset(tmp_path / "set", count=15)  # three subjects' five repetitions
    arguments = ["analyze", trial_set, "--out", tmp_path / "out", "--bootstrap", "100", "--seed", "1"]
    optimum_csv = tmp_path / "out" / "optimum.csv"
    for fmt in ("table", "markdown", "latex"):
        result = run(*arguments, "--format", fmt)
        assert result.exit_code == 0, result.output
        optimum = pd.read_csv(optimum_csv)  # the machine table's interval, as the layouts round it (0.1 gf)
        low, high = optimum["ci_low_gf"].iloc[0], optimum["ci_high_gf"].iloc[0]
        assert f"{low:.1f}-{high:.1f}" in result.stdout, fmt
        assert "bootstrap interval" in result.stdout, fmt
        if fmt == "table":
            _check_fits(result.stdout)


def test_a_point_note_is_shown_beyond_csv(run, tmp_path):
    # 5 trials give at most 5 distinct margins, fewer than the lowest-14 average takes: the
    # optimum table's note says so (trials/optimum.py), and the people formats now show it.
    trial_set, _ = demo_subset(tmp_path / "set", count=5)
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--format", "markdown")
    assert result.exit_code == 0, result.output
    note = pd.read_csv(tmp_path / "out" / "optimum.csv")["note"].iloc[0]
    assert isinstance(note, str) and note in result.stdout


def test_piped_without_columns_is_markdown(run, monkeypatch):
    monkeypatch.delenv("COLUMNS", raising=False)
    result = run("simulate")
    assert result.exit_code == 0, result.output
    assert "**Sm (gf) of the SMDS lifting derivation (Table 7)" in result.stdout
    assert "|---|" in result.stdout and "┃" not in result.stdout


@pytest.mark.parametrize("width", [40, 60, 80, 120])
def test_fit_to_width_keeps_every_column_once_with_the_keys(width):
    # 12 columns of 9-letter words: 12 x (9 + 3) + 1 = 145 columns in one table.
    table = pd.DataFrame({f"column{k:02d}": [f"word{k:05d}", f"more{k:05d}"] for k in range(12)})
    parts = fit_to_width(table, width)
    for part in parts:
        assert 1 + sum(max(len(c), 9) + 3 for c in part.columns) <= width or part.shape[1] == 2
        assert part.columns[0] == "column00"  # the key column, which tells the rows apart
    shown = [c for part in parts for c in part.columns[1:]]
    assert shown == list(table.columns[1:])
    assert (len(parts) == 1) == (width >= 145)
