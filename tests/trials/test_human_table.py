"""Reading human optimum tables: errors name the row and column."""

import re

import pytest

from smds_cli.datasets import dataset_path
from smds_cli.errors import InputDataError
from smds_cli.trials.human_table import has_intervals, read_human_table, usable_points

HEADER = "weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct\n"


def test_reads_the_papers_table():
    table = read_human_table(dataset_path("paper", "human_optimum.csv"))
    assert len(table) == 20 and len(usable_points(table)) == 15


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("300,0.55,ok,70,70,46\n", None),
        ("300,0.55,ok,70,70,46,17\n300,0.55,ok,70,70,46,17\n", "row 3: duplicate point 300 gf / 0.55"),
        ("300,-0.5,ok,70,70,46,17\n", "row 2, column cof: expected a number in [0.001, 2], but got -0.5"),
        ("0,0.5,ok,70,70,46,17\n", "row 2, column weight_gf: expected a number in [0.001, 1e+06], but got 0"),
        ("300,100,ok,70,70,46,17\n", "row 2, column cof: expected a number in [0.001, 2], but got 100"),
        ("1e200,0.5,ok,70,70,46,17\n", "row 2, column weight_gf: expected a number in [0.001, 1e+06], but got 1e+200"),
        ("300,0.5,fine,70,70,46,17\n", "row 2, column status: expected one of ok, OL, insufficient"),
        ("300,0.5,ok,70,70,lots,17\n", "row 2, column sm_gf: expected a number, but got 'lots'"),
        ("300,0.5,ok,70,70,,\n", "row 2, column sm_gf: an 'ok' point needs a margin"),
        ("300,0.5,ok,70,70,46,\n", "row 2, column sm_pct: an 'ok' point needs a margin"),
        ("300,0.55,ok,70,70,46,17\n300,inf,ok,70,70,46,17\n", "row 3, column cof: expected a finite number"),
        ("inf,0.5,ok,70,70,46,17\n", "row 2, column weight_gf: expected a finite number, but got inf"),
        ("300,0.5,ok,70,70,-inf,17\n", "row 2, column sm_gf: expected a finite number"),
        ("300,0.5,ok,70,70,46,nan\n", "row 2, column sm_pct: expected a number, but got 'nan'"),
    ],
)
def test_bad_rows(tmp_path, body, message):
    path = tmp_path / "human.csv"
    if message is None:
        path.write_text("weight_gf,cof,status,n_trials,n_used,sm_gf\n" + body)
        with pytest.raises(InputDataError, match="missing column"):
            read_human_table(path)
        return
    path.write_text(HEADER + body)
    with pytest.raises(InputDataError, match=re.escape(message)):
        read_human_table(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputDataError, match="no such file"):
        read_human_table(tmp_path / "none.csv")


@pytest.mark.parametrize(
    ("header", "body", "message"),
    [
        (",ci_low_gf", "300,0.5,ok,70,70,46,17,40\n", "column ci_low_gf needs its partner"),
        (",ci_low_gf,ci_high_gf", "300,0.5,ok,70,70,46,17,50,40\n", "row 2: expected ci_low_gf <= ci_high_gf"),
        (",ci_low_gf,ci_high_gf", "300,0.5,ok,70,70,46,17,40,\n", "row 2: expected both ci_low_gf and ci_high_gf"),
        (",ci_low_gf,ci_high_gf", "300,0.5,ok,70,70,46,17,40,inf\n", "row 2, column ci_high_gf: expected a finite"),
    ],
)
def test_bad_intervals(tmp_path, header, body, message):
    path = tmp_path / "human.csv"
    path.write_text(HEADER.strip() + header + "\n" + body)
    with pytest.raises(InputDataError, match=message):
        read_human_table(path)


def test_intervals_are_read(tmp_path):
    path = tmp_path / "human.csv"
    path.write_text(HEADER.strip() + ",ci_low_gf,ci_high_gf\n300,0.5,ok,70,70,46,17,40,52\n500,0.07,OL,70,0,,,,\n")
    table = read_human_table(path)
    assert has_intervals(table) and table["ci_high_gf"].iloc[0] == 52.0
    assert not has_intervals(read_human_table(dataset_path("paper", "human_optimum.csv")))


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("300,0.55,ok,70,70,1e300,17", "column sm_gf: expected a number in [-1e+07, 1e+07], but got 1e+300"),
        ("300,0.55,ok,70,70,-2e7,17", "column sm_gf: expected a number in [-1e+07, 1e+07], but got -2e+07"),
        ("300,0.55,ok,70,70,46,1e300", "column sm_pct: expected a number in [-10000, 10000], but got 1e+300"),
        ("1e-300,0.55,ok,70,70,46,17", "column weight_gf: expected a number in [0.001, 1e+06], but got 1e-300"),
        ("300,1e-300,ok,70,70,46,17", "column cof: expected a number in [0.001, 2], but got 1e-300"),
        ("300,0.55,ok,1e300,70,46,17", "column n_trials: expected a whole number in [0, 1e+09], but got 1e+300"),
        ("300,0.55,ok,70,2.5,46,17", "column n_used: expected a whole number in [0, 1e+09], but got 2.5"),
        ("300,0.55,ok,70,-1,46,17", "column n_used: expected a whole number in [0, 1e+09], but got -1"),
    ],
)
def test_numbers_past_what_the_tools_can_compute_with_are_refused(tmp_path, row, message):
    # build-fis on a table holding 1e300 ended in a traceback (a linear program fed inf); tiny
    # weights and CoFs overflowed eq. 7's squares. Each bound is stated in human_table.BOUNDS.
    path = tmp_path / "human.csv"
    path.write_text(HEADER + row + "\n")
    with pytest.raises(InputDataError, match=re.escape(f"row 2, {message}")):
        read_human_table(path)


def test_the_bounds_themselves_are_accepted(tmp_path):
    path = tmp_path / "human.csv"
    path.write_text(HEADER + "0.001,0.001,ok,0,0,-1e7,-1e4\n1e6,2,ok,1e9,1e9,1e7,1e4\n500,0.07,OL,70,,,\n")
    table = read_human_table(path)
    assert table["sm_gf"].tolist()[:2] == [-1e7, 1e7] and table["status"].tolist() == ["ok", "ok", "OL"]
