"""``smds fis show|convert|eval``: fuzzy system files shown, converted and evaluated."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import FormatOption, OutOption, handle_errors
from smds_cli.cli.console import OutputFormat, choices, consoles, emit
from smds_cli.cli.console import inputs as console_inputs
from smds_cli.fuzzy.describe import rule_grid, rules_table, summary_lines, variables_table
from smds_cli.fuzzy.input_checks import OutOfRangePolicy
from smds_cli.fuzzy.loading import load_fis, save_fis
from smds_cli.fuzzy.table_eval import evaluate_table
from smds_cli.output.tables import displayed

OutOfRange = choices("OutOfRange", OutOfRangePolicy)


@handle_errors
def fis_show(
    system_file: Annotated[str, typer.Argument(metavar="FILE", help="A preset name (paper) or a .json/.fis file.")],
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Print a fuzzy system: its methods, variables with their terms, and its rule table.

    Example: smds fis show paper
    """
    system = load_fis(system_file)
    grid = rule_grid(system)
    layouts = [
        ("Variables and terms", variables_table(system)),
        ("Rule table (Table 5 layout)", grid) if grid is not None else ("Rules", rules_table(system)),
    ]
    if fmt is OutputFormat.table and out is None:
        for line in summary_lines(system):
            consoles.out.print(line, markup=False)
    tidy = {"variables": variables_table(system), "rules": rules_table(system)}
    emit(tidy, layouts, fmt, out, console_inputs(system_file))


@handle_errors
def fis_convert(
    source: Annotated[str, typer.Argument(metavar="IN", help="A preset name or a .json/.fis file.")],
    target: Annotated[Path, typer.Argument(metavar="OUT", help="The file to write, .json or .fis.")],
) -> None:
    """Convert a fuzzy system between smds JSON and MATLAB .fis.

    Example: smds fis convert paper smds.fis
    """
    save_fis(load_fis(source), target, console_inputs(source))
    consoles.err.print(f"wrote {target}", markup=False)


@handle_errors
def fis_eval(
    system_file: Annotated[str, typer.Argument(metavar="FILE", help="A preset name or a .json/.fis file.")],
    inputs: Annotated[Path, typer.Option(help="CSV whose header names the system's inputs.")],
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
    out_of_range: Annotated[
        OutOfRange,
        typer.Option(
            "--out-of-range",
            help="An input outside its range: matlab evaluates it as it is (MATLAB's evalfis), clip "
            "evaluates the range's nearest end, nan gives NaN outputs, error refuses the table.",
        ),
    ] = OutOfRange.matlab,
) -> None:
    """Evaluate a fuzzy system on a CSV of inputs, as MATLAB's evalfis.

    Example: smds fis eval paper --inputs cases.csv --format csv --out outputs.csv
    """
    result = evaluate_table(load_fis(system_file), inputs, out_of_range.value)
    layouts = [("Outputs", displayed(result, {c: 3 for c in result.columns}))]
    emit(result, layouts, fmt, out, console_inputs(system_file, inputs))
