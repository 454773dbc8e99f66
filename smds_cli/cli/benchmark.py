"""``smds benchmark``: safety-margin controllers on the same randomised lifting tasks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import FormatOption, OutOption, handle_errors
from smds_cli.cli.console import OutputFormat, consoles, emit, inputs, output_text, print_table, progress_bar
from smds_cli.control.benchmark import DEFAULT_EPISODES, run_benchmark
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers
from smds_cli.control.scenarios import DEFAULT_SCENARIO, load_scenario, override, scenario_record
from smds_cli.files import check_output_file, csv_text, write_texts_together
from smds_cli.paper.layouts import benchmark_layouts


@handle_errors
def benchmark_command(
    controllers: Annotated[
        str,
        typer.Option(
            help="Comma list: paper, a .fis/.json file, fixed:K, human[:FILE], "
            "reactive[:latency_s=L][:gain_per_s=G], oracle."
        ),
    ] = DEFAULT_CONTROLLERS,
    scenario: Annotated[
        str, typer.Option(help="static, gentle, brisk, or a .json scenario file (see README).")
    ] = DEFAULT_SCENARIO,
    episodes: Annotated[int, typer.Option(min=1, help="Episodes; every controller meets the same ones.")] = (
        DEFAULT_EPISODES
    ),
    seed: Annotated[int, typer.Option(min=0, help="Seed of the episodes' random streams.")] = 1,
    step_s: Annotated[float | None, typer.Option(help="Control step in s, instead of the scenario's.")] = None,
    jobs: Annotated[
        int | None,
        typer.Option(min=1, help="Worker processes (default: one per core, at most 4, for large runs); same results."),
    ] = None,
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
    episodes_out: Annotated[
        Path | None, typer.Option("--episodes-out", help="Write one row per controller and episode (CSV).")
    ] = None,
) -> None:
    """Put safety-margin controllers against each other on randomised lifting tasks: drop and
    crush rates, excess grip over the oracle, lift-off time, per controller and per CoF band.

    Example: smds benchmark --scenario gentle --controllers paper,fixed:0.2,oracle --episodes 5000
    """
    given = inputs(scenario, *(spec.split(":", 1)[-1] for spec in controllers.split(",")))
    if out is not None and episodes_out is not None and out.resolve() == episodes_out.resolve():
        raise typer.BadParameter("names the same file as --out; give each output its own", param_hint="--episodes-out")
    for path, option in ((out, "--out"), (episodes_out, "--episodes-out")):  # before the work, not after
        if path is not None:
            check_output_file(path, given, option)
    task = load_scenario(scenario)
    if step_s is not None:
        task = override(task, "--step-s", step_s=step_s)
    chosen = parse_controllers(controllers)
    with progress_bar("benchmark (episode units)") as update:
        result = run_benchmark(chosen, task, episodes, seed, jobs, update)
    layouts = benchmark_layouts(result)
    tidy = {"scenario": scenario_record(task), "seed": seed, "summary": result.summary, "bands": result.bands}
    machine = result.summary if fmt is OutputFormat.csv else tidy
    if out is None or episodes_out is None:
        emit(machine, layouts, fmt, out, given)
    if episodes_out is not None:
        texts = [(episodes_out, csv_text(result.episodes))]
        if out is not None:  # both files or neither: one interrupt cannot leave a new one beside an old one
            texts.insert(0, (out, output_text(machine, layouts, fmt, out)))
        for path in write_texts_together(texts, given):
            consoles.err.print(f"wrote {path}", markup=False)
    if out is not None and fmt is OutputFormat.table:
        title, table = layouts[1]
        print_table(table, title)  # the summary still reaches the terminal
