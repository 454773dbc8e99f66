"""``smds simulate``: the lifting derivation (Tables 7-8) and the closed grasp loop (Table 6)."""

from __future__ import annotations

from typing import Annotated

import typer

from smds_cli.cli.app import FisOption, FormatOption, MarginOutputOption, OutOption, handle_errors
from smds_cli.cli.console import (
    OutputFormat,
    SimulationMode,
    emit,
    inputs,
    parse_numbers,
    print_table,
    refuse_other_mode_options,
)


@handle_errors
def simulate(
    fis: FisOption = "paper",
    output: MarginOutputOption = None,
    mode: Annotated[
        SimulationMode,
        typer.Option(help="lift: Tables 7-8 (Figure 14); grasp: the closed loop of Table 6 and Figures 12-13."),
    ] = SimulationMode.lift,
    weights: Annotated[
        str | None, typer.Option(help="lift: object weights in gf, comma-separated, each in (0, 1e6].")
    ] = None,
    cofs: Annotated[
        str | None, typer.Option("--cofs", help="lift: coefficients of friction, comma-separated, each in (0, 2].")
    ] = None,
    cof: Annotated[str | None, typer.Option("--cof", help="grasp: one CoF or a comma-separated list.")] = None,
    initial_grip_gf: Annotated[float | None, typer.Option(help="grasp: grip force at the start (20).")] = None,
    step_s: Annotated[float | None, typer.Option(help="grasp: time per control step (0.2).")] = None,
    grip_limit_gf: Annotated[float | None, typer.Option(help="grasp: the grip force limit (2800).")] = None,
    weight_limit_gf: Annotated[float | None, typer.Option(help="grasp: the tangential force limit (900).")] = None,
    max_steps: Annotated[int | None, typer.Option(help="grasp: stop after this many steps in any case (1000).")] = None,
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Run an SMDS as a grip-force controller: the lifting derivation or the closed grasp loop.

    Example: smds simulate --mode grasp --cof 0.21 --format csv --out loop.csv
    """
    from smds_cli.fuzzy.loading import load_fis

    grasp_options: dict[str, object] = {
        "--cof": cof,
        "--initial-grip-gf": initial_grip_gf,
        "--step-s": step_s,
        "--grip-limit-gf": grip_limit_gf,
        "--weight-limit-gf": weight_limit_gf,
        "--max-steps": max_steps,
    }
    refuse_other_mode_options(mode.value, {"lift": {"--weights": weights, "--cofs": cofs}, "grasp": grasp_options})
    system = load_fis(fis)
    if mode is SimulationMode.lift:
        _lift(system, weights, cofs, output, fmt, out, inputs(fis))
    else:
        _grasp(system, cof, grasp_options, output, fmt, out, inputs(fis))


def _lift(system, weights: str | None, cofs: str | None, output: str | None, fmt, out, protected) -> None:
    """Tables 7-8 for the weights and CoFs given (default: the paper's)."""
    from smds_cli.control.lifting import PAPER_COFS, PAPER_WEIGHTS_GF, check_lift, simulate_lift
    from smds_cli.paper.layouts import lift_layouts

    weights_gf, frictions = check_lift(
        parse_numbers(weights, "--weights", PAPER_WEIGHTS_GF),
        parse_numbers(cofs, "--cofs", PAPER_COFS),
        ("--weights", "--cofs"),
    )
    lift = simulate_lift(system, weights_gf, frictions, output)
    emit(lift, lift_layouts(lift), fmt, out, protected)


def _grasp(system, cof: str | None, grasp_options: dict, output: str | None, fmt, out, protected) -> None:
    """The closed grasp loop at each CoF given, with the options given (default: the paper's)."""
    from smds_cli.control.closed_loop import GRASP_COFS, GraspSettings, grasp_summary, simulate_grasp
    from smds_cli.control.lifting import check_cofs
    from smds_cli.paper.layouts import grasp_layouts

    given = {name.lstrip("-").replace("-", "_"): value for name, value in grasp_options.items() if value is not None}
    settings = GraspSettings(**{k: v for k, v in given.items() if k != "cof"})
    series = simulate_grasp(
        system, check_cofs(parse_numbers(cof, "--cof", GRASP_COFS), "--cof"), settings, output=output
    )
    summary = grasp_summary(series, settings)
    layouts = grasp_layouts(series, summary)
    tidy = series if fmt is OutputFormat.csv else {"series": series, "summary": summary}
    emit(tidy, layouts, fmt, out, protected)
    if out is not None:
        title, table = layouts[0]
        print_table(table, title)  # the per-CoF summary still reaches the terminal
