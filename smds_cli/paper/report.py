"""The reproduction report: agreement of each table with the paper, the discrepancies with
their explanations, the files written, and the Markdown page that puts them together."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.files import atomic_path, write_csv_atomic
from smds_cli.output.figure_files import write_figure
from smds_cli.output.tables import display
from smds_cli.trials.margins import round_half_away

# Why a computed cell may differ from the printed one: (table, weight_gf, cof, explanation).
_NOT_EQ7 = "Table 4 does not follow from Table 3 by eq. 7 here: "
_EXPLANATIONS = [
    ("Table 4", 300, 0.14, _NOT_EQ7 + "2 x 0.14 x 111 / 300 = 10.4 %, printed 11."),
    ("Table 4", 500, 0.14, _NOT_EQ7 + "2 x 0.14 x 190 / 500 = 10.6 %, printed 10."),
    ("Table 4", 300, 0.07, _NOT_EQ7 + "2 x 0.07 x 174 / 300 = 8.1 %, printed 9."),
    (
        "Table 4",
        300,
        0.75,
        "eq. 7 on the margin 33 gf gives 16.5 %, which rounds to 17; the paper's unrounded margin "
        "was evidently a little below 33 (printed 16).",
    ),
    ("Table 7", 900, 0.75, "MATLAB-exact evaluation gives 125.91 gf; the paper prints 125."),
    (
        "Table 8",
        300,
        0.75,
        "the paper computed Sm% from the rounded Sm: 2 x 0.75 x 35 / 300 = 17.5 -> 18; unrounded 17.28 -> 17.",
    ),
    ("Table 9", 900, 0.75, "Table 9's SMDS rows repeat Tables 7 and 8: the Table 7 cell at 900 gf / 0.75."),
    ("Table 9 Sm%", 300, 0.75, "Table 9's SMDS rows repeat Table 8: the rounded-Sm cell at 300 gf / 0.75."),
]
KNOWN: dict[tuple, str] = {(table, float(weight), float(cof)): text for table, weight, cof, text in _EXPLANATIONS}


@dataclass(kw_only=True)
class Report:
    """What reproduce found: per-table agreement, discrepancies, and the files it wrote."""

    trials_label: str = "the shipped synthetic demo trial set (datasets/demo)"
    synthetic_trials: bool = True
    agreement: list[dict] = field(default_factory=list)
    discrepancies: list[dict] = field(default_factory=list)
    figures: dict[str, float] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)
    sections: list[str] = field(default_factory=list)


def agree(
    report: Report,
    table: str,
    computed: np.ndarray | list[float],
    published: np.ndarray | list[float],
    keys: list[tuple],
    tolerance: float = 0.0,
    note: str = "",
) -> dict:
    """Count cells equal after rounding (or within ``tolerance``) and record each that is not."""
    computed, published = np.asarray(computed, float), np.asarray(published, float)
    difference = np.abs(round_half_away(computed) - published)
    equal = difference <= tolerance
    for key, value, printed, ok in zip(keys, computed, published, equal):
        if not ok:
            cell = f"{display(key[0])} gf / {display(key[1], 2)}" if key[0] != 0.21 else f"t = {display(key[1], 1)} s"
            report.discrepancies.append(
                {
                    "table": table,
                    "cell": cell,
                    "computed": float(value),
                    "published": float(printed),
                    "explanation": KNOWN.get((table, *map(float, key)), "not explained"),
                }
            )
    entry = {
        "table": table,
        "cells": int(equal.size),
        "equal": int(equal.sum()),
        "largest_difference": float(np.max(np.abs(computed - published))) if equal.size else 0.0,
        "note": note,
    }
    report.agreement.append(entry)
    return entry


def write_csv(out: Path, name: str, table: pd.DataFrame, report: Report) -> None:
    write_csv_atomic(out / name, table)
    report.files.append(name)


def save_figure(ax, out: Path, name: str, report: Report, svg: bool) -> None:
    figure = ax.figure
    for suffix in ("png", "svg") if svg else ("png",):
        with atomic_path(out / "figures" / f"{name}.{suffix}") as temporary:
            write_figure(figure, temporary, suffix)  # 110 dpi, each figure's own size; SVG text kept as text
        report.files.append(f"figures/{name}.{suffix}")


def add_section(report: Report, title: str, entry: dict | None, *parts: str) -> None:
    lines = [f"## {title}", ""]
    if entry is not None:
        lines += [
            f"Agreement: {entry['equal']} of {entry['cells']} cells equal after rounding; largest difference "
            f"{entry['largest_difference']:.2f}." + (f" {entry['note']}" if entry["note"] else ""),
            "",
        ]
    report.sections.append("\n".join(lines + [p.rstrip() + "\n" for p in parts]))


def markdown(report: Report) -> str:
    header = [
        "# Islek & Ozdemir, reproduced by smds",
        "",
        "Every table of the paper computed by `smds reproduce`, beside the published numbers: Tables 3-4 from "
        f"{report.trials_label}, the others from the paper's SMDS and tables (datasets/paper).",
        "",
        "| table | cells equal after rounding | largest difference |",
        "|---|---|---|",
    ]
    header += [
        f"| {a['table']} | {a['equal']} / {a['cells']} | {a['largest_difference']:.2f} |" for a in report.agreement
    ]
    header += ["", "## Discrepancies", ""]
    header += [
        f"- {d['table']}, {d['cell']}: computed {d['computed']:.2f}, published {d['published']:g}. {d['explanation']}"
        for d in report.discrepancies
    ] or ["- none"]
    return "\n".join(header) + "\n\n" + "\n".join(report.sections)
