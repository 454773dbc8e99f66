"""smds fis show in every format: the system's header (what a methods section names) and its
ranges and parameters as numbers (issue 21: JSON, Markdown, LaTeX and CSV dropped the header,
and CSV held ranges as strings such as "[0, 900]").

The truth is the paper: a min-max Mamdani system with centroid defuzzification (Section 3,
MATLAB's defaults of the time, 101 points), Ft_s in [0, 900] gf with VL = trapmf [0 0 100 300]
(Figure 7), and Table 5's 35 rules.
"""

from __future__ import annotations

import io
import json

import pandas as pd
import pytest

HEADER = {
    "name": "smds",
    "type": "mamdani",
    "inputs": 2,
    "outputs": 1,
    "rules": 35,
    "and_method": "min",
    "or_method": "max",
    "implication": "min",
    "aggregation": "max",
    "defuzzification": "centroid",
    "points": 101,
}


def test_json_carries_the_header_and_numbers(run):
    result = run("fis", "show", "paper", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert {k: data["system"][k] for k in HEADER} == HEADER
    ft = next(v for v in data["variables"] if v["name"] == "Ft_s")
    assert ft["range"] == [0, 900] and ft["role"] == "input" and ft["unit"] == "gf"
    assert ft["terms"][0] == {"name": "VL", "label": "very light", "shape": "trapmf", "params": [0, 0, 100, 300]}
    assert ft["terms"][-1]["params"] == [700, 900, "inf", "inf"]  # JSON has no infinity: smds JSON's spelling
    assert len(data["rules"]) == 35


def test_csv_has_numeric_range_and_parameter_columns_and_the_header(run):
    result = run("fis", "show", "paper", "--format", "csv")
    assert result.exit_code == 0, result.output
    table = pd.read_csv(io.StringIO(result.stdout))
    assert {"range_low", "range_high", "param_1", "param_4"} <= set(table.columns)
    assert "range" not in table.columns and "params" not in table.columns
    for column in ("range_low", "range_high", "param_1", "param_2", "param_3", "param_4"):
        assert pd.api.types.is_float_dtype(table[column]), column
    vl = table[(table["variable"] == "Ft_s") & (table["term"] == "VL")].iloc[0]
    assert (vl["range_low"], vl["range_high"]) == (0, 900)
    assert [vl[f"param_{k}"] for k in range(1, 5)] == [0, 0, 100, 300]
    light = table[(table["variable"] == "Ft_s") & (table["term"] == "L")].iloc[0]
    assert [light["param_1"], light["param_2"], light["param_3"]] == [100, 300, 500]
    assert pd.isna(light["param_4"])  # a triangle has three
    assert len(table) == 5 + 7 + 7  # Figures 7-9: the terms of Ft_s, Fn_s and Sm_s
    header = table[["system", "type", "and_method", "or_method", "implication", "aggregation"]].drop_duplicates()
    assert header.values.tolist() == [["smds", "mamdani", "min", "max", "min", "max"]]
    assert set(table["defuzzification"]) == {"centroid"} and set(table["points"]) == {101}


@pytest.mark.parametrize("fmt", ["markdown", "latex", "table"])
def test_people_formats_carry_the_header(run, fmt):
    result = run("fis", "show", "paper", "--format", fmt)
    assert result.exit_code == 0, result.output
    text = result.stdout
    for words in ("mamdani", "centroid", "101", "35"):
        assert words in text, words
    assert "defuzzification" in text and "implication" in text and "aggregation" in text


def test_a_csv_file_by_its_suffix_is_the_numeric_table(run, tmp_path):
    out = tmp_path / "system.csv"
    assert run("fis", "show", "paper", "--out", out).exit_code == 0
    assert "range_low" in out.read_text().splitlines()[0]
