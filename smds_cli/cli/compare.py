"""``smds compare``: human against SMDS at the human measurement points (Table 9)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import FisOption, FormatOption, MarginOutputOption, OutOption, handle_errors
from smds_cli.cli.console import OutputFormat, emit, inputs


@handle_errors
def compare_command(
    human: Annotated[
        Path | None,
        typer.Option(help="Human optimum table (optimum.csv from smds analyze); default: the paper's Tables 3-4."),
    ] = None,
    fis: FisOption = "paper",
    output: MarginOutputOption = None,
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Human against SMDS at the human measurement points (Table 9), with error figures.

    Example: smds compare --human reports/analysis/optimum.csv --fis smds.json
    """
    from smds_cli.datasets import dataset_path
    from smds_cli.fuzzy.loading import load_fis
    from smds_cli.paper.comparison import compare
    from smds_cli.paper.layouts import comparison_layouts
    from smds_cli.trials.human_table import read_human_table

    table = read_human_table(human if human is not None else dataset_path("paper", "human_optimum.csv"))
    result = compare(load_fis(fis), table, output)
    tidy = (
        result.points
        if fmt is OutputFormat.csv
        else {"points": result.points, "figures": result.figures, "left_out": result.left_out}
    )
    # The paper's wide Table 9 has 17 columns: on a terminal it is shown one row per point.
    emit(tidy, comparison_layouts(result, wide=fmt is not OutputFormat.table), fmt, out, inputs(human, fis))
