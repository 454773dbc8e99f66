"""``smds fis show|convert|eval|export``: fuzzy system files shown, converted, evaluated and
exported to C."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import FormatOption, OutOption, handle_errors
from smds_cli.cli.console import OutputFormat, choices, consoles, emit, progress_bar
from smds_cli.cli.console import inputs as console_inputs

OutOfRange = choices("OutOfRange", "smds_cli.fuzzy.input_checks:OutOfRangePolicy")
ExportChoice = choices("ExportChoice", "smds_cli.fuzzy.export:ExportKind")


@handle_errors
def fis_show(
    system_file: Annotated[str, typer.Argument(metavar="FILE", help="A preset name (paper) or a .json/.fis file.")],
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Print a fuzzy system: its methods, variables with their terms, and its rule table.

    Example: smds fis show paper
    """
    from smds_cli.fuzzy.describe import (
        rule_grid,
        rules_table,
        summary_lines,
        system_header,
        terms_frame,
        variable_records,
        variables_table,
    )
    from smds_cli.fuzzy.loading import load_fis

    system = load_fis(system_file)
    grid = rule_grid(system)
    header = system_header(system)
    layouts = [
        ("System", _header_layout(header)),
        ("Variables and terms", variables_table(system)),
        ("Rule table (Table 5 layout)", grid) if grid is not None else ("Rules", rules_table(system)),
    ]
    if fmt is OutputFormat.table and out is None:
        for line in summary_lines(system):  # the header in a few lines instead of a table
            consoles.out.print(line, markup=False)
        layouts = layouts[1:]
    if fmt is OutputFormat.csv or (out is not None and out.suffix.lower() == ".csv" and fmt is OutputFormat.table):
        tidy = terms_frame(system)  # the header's fields on every row, numbers in their own columns
    else:
        tidy = {"system": header, "variables": variable_records(system), "rules": rules_table(system)}
    emit(tidy, layouts, fmt, out, console_inputs(system_file))


def _header_layout(header: dict):
    """The system's header as a two-column table for people (Markdown, LaTeX)."""
    import pandas as pd

    shown = {k: v for k, v in header.items() if k != "description" or v}
    return pd.DataFrame({"Field": [k.replace("_", " ") for k in shown], "Value": [str(v) for v in shown.values()]})


@handle_errors
def fis_convert(
    source: Annotated[str, typer.Argument(metavar="IN", help="A preset name or a .json/.fis file.")],
    target: Annotated[Path, typer.Argument(metavar="OUT", help="The file to write, .json or .fis.")],
) -> None:
    """Convert a fuzzy system between smds JSON and MATLAB .fis.

    Example: smds fis convert paper smds.fis
    """
    from smds_cli.fuzzy.loading import load_fis, save_fis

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
    from smds_cli.fuzzy.loading import load_fis
    from smds_cli.fuzzy.table_eval import evaluate_table
    from smds_cli.output.tables import displayed

    result = evaluate_table(load_fis(system_file), inputs, out_of_range.value)
    layouts = [("Outputs", displayed(result, {c: 3 for c in result.columns}))]
    emit(result, layouts, fmt, out, console_inputs(system_file, inputs))


@handle_errors
def fis_export(
    system_file: Annotated[str, typer.Argument(metavar="SYSTEM", help="A preset name (paper) or a .json/.fis file.")],
    to: Annotated[
        ExportChoice,
        typer.Option(
            "--to",
            help="c: the engine's computation itself (MATLAB's evalfis); lut: a lookup table with "
            "bilinear interpolation, its grid chosen for --max-error.",
        ),
    ] = ExportChoice.c,
    out: Annotated[Path, typer.Option("--out", "-o", help="The .c file to write; the .h is written beside it.")] = Path(
        "smds_system.c"
    ),
    single: Annotated[
        bool, typer.Option("--float", help="float instead of double (for microcontrollers without a double FPU).")
    ] = False,
    max_error: Annotated[
        float | None,
        typer.Option(
            help="--to lut: the largest error allowed, in each output's unit (default: 0.5 % of each output's range)."
        ),
    ] = None,
) -> None:
    """Write a fuzzy system as dependency-free C99 (<math.h> only, no allocation): a .c and a .h.

    Example: smds fis export smds.json --to c --out smds_system.c

    Example: smds fis export paper --to lut --max-error 1 --out smds_lut.c
    """
    from smds_cli.fuzzy.export import export_system
    from smds_cli.fuzzy.loading import load_fis

    if max_error is not None and to is not ExportChoice.lut:
        raise typer.BadParameter("applies to --to lut, not --to c", param_hint="--max-error")
    system = load_fis(system_file)
    real = "float" if single else "double"
    if to is ExportChoice.lut:
        with progress_bar("choosing the lookup table's grid (refinements)") as update:
            done = export_system(system, out, "lut", real, max_error, console_inputs(system_file), update, "--out")
    else:
        done = export_system(system, out, "c", real, None, console_inputs(system_file), option="--out")
    for path in done.paths:
        consoles.err.print(f"wrote {path}", markup=False)
    if done.table is not None:
        table = done.table
        nodes = " x ".join(str(a.size) for a in table.axes)
        for variable, bound, measured in zip(system.outputs, table.bound, table.measured):
            consoles.out.print(
                f"lookup table: {nodes} nodes ({table.entries:,} values); {variable.name}: within {bound:g} "
                f"{variable.unit} (the bound), largest error found {measured:.3g} {variable.unit} "
                f"on {table.checked:,} check points",
                markup=False,
            )
