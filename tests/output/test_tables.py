"""Output formats: CSV and JSON unrounded and deterministic, Markdown and LaTeX as the paper prints."""

import json
import math

import numpy as np
import pandas as pd

from smds_cli.output.tables import display, grid, split_columns, to_csv, to_json, to_latex, to_markdown


def test_csv_keeps_full_precision_and_empty_missing_cells():
    table = pd.DataFrame({"a": [0.1 + 0.2, np.nan], "b": ["x", "y"]})
    assert to_csv(table) == "a,b\n0.30000000000000004,x\n,y\n"


def test_json_has_nulls_not_nans():
    data = json.loads(to_json({"rows": pd.DataFrame({"a": [1.5, np.nan]}), "n": np.int64(3)}))
    assert data == {"rows": [{"a": 1.5}, {"a": None}], "n": 3}


def test_display_rounds_half_away_and_marks_missing():
    assert [display(v) for v in (2.5, -2.5, 125.91, math.nan)] == ["3", "-3", "126", "—"]
    assert display(0.075, 2) == "0.08"


def test_grid_is_the_papers_layout_with_ol():
    table = pd.DataFrame(
        {
            "weight_gf": [300, 500, 300, 500],
            "cof": [0.75, 0.75, 0.07, 0.07],
            "sm_gf": [33.4, 51.0, 174.0, np.nan],
            "status": ["ok", "ok", "ok", "OL"],
        }
    )
    layout = grid(table, "sm_gf", status="status")
    assert layout.values.tolist() == [["0.75", "33", "51"], ["0.07", "174", "OL"]]
    assert layout.columns.tolist() == ["CoF", "300 gf", "500 gf"]


def test_markdown_and_latex():
    table = pd.DataFrame({"CoF": ["0.75"], "300 gf": ["35"]})
    assert to_markdown(table, "T") == "**T**\n\n| CoF | 300 gf |\n|---|---|\n| 0.75 | 35 |\n"
    latex = to_latex(table, "Sm_s in %")
    assert "\\begin{tabular}{lr}" in latex and "Sm\\_s in \\%" in latex and "\\midrule" in latex


def test_people_formats_have_worded_headers_with_units():
    table = pd.DataFrame({"weight_gf": ["300"], "sm_pct": ["16"], "300 gf": ["33"]})
    assert to_markdown(table).splitlines()[0] == "| Weight (gf) | Sm (%) | 300 gf |"
    assert "Weight (gf) & Sm (\\%) & 300 gf \\\\" in to_latex(table)
    assert to_csv(pd.DataFrame({"sm_gf": [1.5]})).startswith("sm_gf\n")  # machines keep the tidy names


def test_a_table_too_wide_for_a_page_comes_in_parts_with_its_labels():
    # Table 9's layout: two label columns and 15 points.
    wide = pd.DataFrame({"quantity": ["Sm (gf)", "Sm (gf)", "Sm (%)", "Sm (%)"], "source": ["Human", "SMDS"] * 2})
    for k in range(15):
        wide[f"p{k}"] = [str(k), str(k + 1), str(k + 2), str(k + 3)]
    parts = split_columns(wide)
    assert [list(p.columns[:2]) for p in parts] == [["quantity", "source"]] * 2
    assert [p.shape[1] for p in parts] == [10, 9]
    assert sum(p.shape[1] - 2 for p in parts) == 15
    text = to_markdown(wide, "Table 9")
    assert text.count("**Table 9") == 2 and "**Table 9 (continued)**" in text
    assert len(split_columns(wide.iloc[:, :10])) == 1


def test_json_writes_infinity_as_text_not_invalid_json():
    assert json.loads(to_json(pd.DataFrame({"x": [float("inf"), float("-inf"), float("nan")]}))) == [
        {"x": "inf"},
        {"x": "-inf"},
        {"x": None},
    ]


def test_split_parts_keep_every_key_column_even_a_numeric_one():
    # A benchmark's per-band table: the controller and the (numeric) CoF band tell rows apart.
    bands = pd.DataFrame({"controller": ["paper", "paper", "oracle", "oracle"], "cof_band": ["0.07", "0.14"] * 2})
    for k in range(12):
        bands[f"c{k}"] = [str(k)] * 4
    parts = split_columns(bands)
    assert all(list(part.columns[:2]) == ["controller", "cof_band"] for part in parts) and len(parts) == 2
    grid_like = pd.DataFrame({"CoF": ["0.50", "0.75"], **{f"{w} gf": ["1", "2"] for w in range(100, 1300, 100)}})
    assert all(part.columns[0] == "CoF" for part in split_columns(grid_like))


def test_display_of_infinite_and_huge_numbers_is_short_text():
    # Issue 17: a Sm% of inf (simulate --weights 1e-320) ended in int(inf), an OverflowError;
    # a cell of 1e300 would be 301 digits.
    assert [display(v) for v in (math.inf, -math.inf, 1e300, -2.5e16)] == ["inf", "-inf", "1e+300", "-2.5e+16"]
    assert display(np.float64(999999999999999.0)) == "999999999999999"  # below 1e15: as before
