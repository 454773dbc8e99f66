"""Tables for people and machines: CSV, JSON, Markdown and LaTeX (booktabs) from DataFrames.

Machine formats (CSV, JSON) carry unrounded values; the paper's layouts for people round
half away from zero as MATLAB and the paper do. The terminal rendering lives in the CLI.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd

from smds_cli.files import csv_text as to_csv
from smds_cli.output.defaults import Format  # noqa: F401  (re-exported: defined once there)
from smds_cli.output.labels import label
from smds_cli.trials.margins import round_half_away

MAX_PAGE_COLUMNS = 10  # columns of small numbers that fit a portrait page in Markdown or LaTeX
LARGEST_PRINTED = 1e15  # cells at least this large (or infinite) are shown in six significant digits


def _cell(value: object) -> object:
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        if math.isinf(value):  # JSON has no infinity; smds writes it as smds JSON files do
            return "inf" if value > 0 else "-inf"
        return None if math.isnan(value) else float(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def to_records(table: pd.DataFrame) -> list[dict[str, object]]:
    """The rows as plain dicts with JSON-ready values (NaN becomes None)."""
    return [{str(k): _cell(v) for k, v in row.items()} for row in table.to_dict(orient="records")]


def to_json(data: pd.DataFrame | dict) -> str:
    """JSON text: a table becomes a list of records; a dict may hold tables and figures."""

    def convert(value):
        if isinstance(value, pd.DataFrame):
            return to_records(value)
        if isinstance(value, dict):
            return {str(k): convert(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [convert(v) for v in value]
        return _cell(value)

    return json.dumps(convert(data), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def display(value: object, decimals: int = 0) -> str:
    """A cell as the paper prints it: numbers rounded half away from zero, missing as '—'."""
    if value is None or isinstance(value, float) and math.isnan(value):
        return "—"
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value)).lower()
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number) or abs(number) >= LARGEST_PRINTED:  # no 309-digit cells, no int(inf)
            return f"{number:.6g}"
        rounded = float(round_half_away(number, 10.0**-decimals))
        return f"{rounded:.{decimals}f}" if decimals else str(int(rounded))
    return str(value)


def displayed(table: pd.DataFrame, decimals: dict[str, int] | None = None) -> pd.DataFrame:
    """The table as strings, each column rounded to its number of decimals (default 0)."""
    decimals = decimals or {}
    return pd.DataFrame({c: [display(v, decimals.get(c, 0)) for v in table[c]] for c in table.columns})


def split_columns(table: pd.DataFrame, max_columns: int = MAX_PAGE_COLUMNS) -> list[pd.DataFrame]:
    """A wide table cut into tables of at most ``max_columns`` columns that fit a page, each
    repeating the key columns: the fewest leading columns that tell the rows apart (Table 9's
    quantity and source, a benchmark band's controller and CoF band)."""
    if table.shape[1] <= max_columns:
        return [table]
    keys = 1
    while keys < min(table.shape[1] - 1, max_columns - 1) and table.iloc[:, :keys].duplicated().any():
        keys += 1
    per_part = max(1, max_columns - keys)
    data = list(range(keys, table.shape[1]))
    parts = -(-len(data) // per_part)
    size = -(-len(data) // parts)  # parts of even width
    return [table.iloc[:, list(range(keys)) + data[k : k + size]] for k in range(0, len(data), size)]


def _titles(title: str | None, count: int) -> list[str | None]:
    return [title] + [f"{title} (continued)" if title else None] * (count - 1)


def to_markdown(table: pd.DataFrame, title: str | None = None) -> str:
    """GitHub Markdown of the (already displayed) cells under worded headers, with an optional
    bold title; a table too wide for a page comes in parts (:func:`split_columns`)."""
    parts = split_columns(table)
    return "\n".join(_markdown_part(part, name) for part, name in zip(parts, _titles(title, len(parts))))


def _markdown_part(table: pd.DataFrame, title: str | None) -> str:
    cells = table.astype(str)
    header = "| " + " | ".join(label(c) for c in cells.columns) + " |"
    rule = "|" + "|".join("---" for _ in cells.columns) + "|"
    body = ["| " + " | ".join(row) + " |" for row in cells.itertuples(index=False)]
    prefix = [f"**{title}**", ""] if title else []
    return "\n".join(prefix + [header, rule] + body) + "\n"


def _latex_escape(text: str) -> str:
    for plain, escaped in (
        ("\\", r"\textbackslash{}"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("_", r"\_"),
        ("#", r"\#"),
        ("—", "---"),
    ):
        text = text.replace(plain, escaped)
    return text


def to_latex(table: pd.DataFrame, caption: str | None = None) -> str:
    """A booktabs tabular under worded headers, ready to paste into a paper (needs
    \\usepackage{booktabs}); a table too wide for a page comes in parts (:func:`split_columns`)."""
    parts = split_columns(table)
    return "\n".join(_latex_part(part, name) for part, name in zip(parts, _titles(caption, len(parts))))


def _latex_part(table: pd.DataFrame, caption: str | None) -> str:
    cells = table.astype(str)
    align = "l" + "r" * (len(cells.columns) - 1)
    lines = []
    if caption:
        lines += ["\\begin{table}", "\\centering", f"\\caption{{{_latex_escape(caption)}}}"]
    lines += [
        f"\\begin{{tabular}}{{{align}}}",
        "\\toprule",
        " & ".join(_latex_escape(label(c)) for c in cells.columns) + " \\\\",
        "\\midrule",
    ]
    lines += [" & ".join(_latex_escape(v) for v in row) + " \\\\" for row in cells.itertuples(index=False)]
    lines += ["\\bottomrule", "\\end{tabular}"]
    if caption:
        lines.append("\\end{table}")
    return "\n".join(lines) + "\n"


def grid(
    table: pd.DataFrame,
    value: str,
    row_label: str = "CoF",
    missing: str = "—",
    status: str | None = None,
    mark: str | None = None,
) -> pd.DataFrame:
    """The paper's layout of Tables 3, 4, 7 and 8: CoFs down (in first-seen order), weights across.

    Cells are displayed (rounded); where ``status`` names a column, cells whose status is not
    ``ok`` show that status (``OL``) instead; where ``mark`` names a boolean column, cells where
    it holds get a footnote mark, ``*``.
    """
    cofs = list(dict.fromkeys(table["cof"]))
    weights = sorted(dict.fromkeys(table["weight_gf"]))
    rows = []
    for cof in cofs:
        row = {row_label: display(cof, 2)}
        for weight in weights:
            match = table[(table["cof"] == cof) & (table["weight_gf"] == weight)]
            if match.empty:
                row[f"{display(weight)} gf"] = missing
            elif status and match[status].iloc[0] != "ok":
                row[f"{display(weight)} gf"] = str(match[status].iloc[0])
            else:
                flagged = bool(mark and match[mark].iloc[0])
                row[f"{display(weight)} gf"] = display(match[value].iloc[0]) + ("*" if flagged else "")
        rows.append(row)
    return pd.DataFrame(rows)


def render(table: pd.DataFrame, fmt: str, title: str | None = None, layout: pd.DataFrame | None = None) -> str:
    """Text of a table in a machine format (tidy ``table``) or a people format (``layout``)."""
    if fmt == "csv":
        return to_csv(table)
    if fmt == "json":
        return to_json(table)
    shown = layout if layout is not None else displayed(table)
    if fmt == "markdown":
        return to_markdown(shown, title)
    if fmt == "latex":
        return to_latex(shown, title)
    raise ValueError(f"render: expected one of csv, json, markdown, latex, but got {fmt!r}")
