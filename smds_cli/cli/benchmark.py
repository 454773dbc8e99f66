"""``smds benchmark``: grip controllers against each other on randomised lifting tasks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import FormatOption, MarginOutputOption, OutOption, handle_errors, options_for
from smds_cli.cli.choices import default
from smds_cli.cli.console import OutputFormat, consoles, emit, inputs, output_text, print_table, progress_bar

# the library's, repeated in plain Python for a light --help (cli/choices.py)
DEFAULT_CONTROLLERS = default("smds_cli.control.controllers:DEFAULT_CONTROLLERS")
DEFAULT_EPISODES = default("smds_cli.control.benchmark:DEFAULT_EPISODES")
DEFAULT_REFERENCE = default("smds_cli.control.benchmark:DEFAULT_REFERENCE")
DEFAULT_SCENARIO = default("smds_cli.control.scenarios:DEFAULT_SCENARIO")
MAX_EPISODES = default("smds_cli.control.benchmark:MAX_EPISODES")
SCENARIO_NAMES = default("smds_cli.control.scenarios:SCENARIO_NAMES")


def _check_outputs(out: Path | None, episodes_out: Path | None, protected: list[Path]) -> None:
    """Both outputs checked before the work: neither an input, nor the same file."""
    from smds_cli.files import check_output_file

    if out is not None and episodes_out is not None and out.resolve() == episodes_out.resolve():
        raise typer.BadParameter("names the same file as --out; give each output its own", param_hint="--episodes-out")
    for path, option in ((out, "--out"), (episodes_out, "--episodes-out")):
        if path is not None:
            check_output_file(path, protected, option)


@handle_errors
def benchmark_command(
    controllers: Annotated[
        str,
        typer.Option(
            help="Comma list: paper, a .fis/.json file, fixed:K, human[:FILE], any of these +reactive, "
            "hybrid:POLICY (one of these but +reactive, following the load read, with the servo), "
            "reactive[:gain_per_s=G], oracle."
        ),
    ] = DEFAULT_CONTROLLERS,
    scenario: Annotated[
        str, typer.Option(help=f"{', '.join(SCENARIO_NAMES)}, or a .json scenario file (see docs/benchmark.md).")
    ] = DEFAULT_SCENARIO,
    episodes: Annotated[
        int, typer.Option(min=1, max=MAX_EPISODES, help="Episodes; every controller meets the same ones.")
    ] = DEFAULT_EPISODES,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the episodes' random streams.")] = 1,
    reference: Annotated[
        str, typer.Option(help="The controller the others are paired with (run too if not listed).")
    ] = DEFAULT_REFERENCE,
    output: MarginOutputOption = None,
    step_s: Annotated[
        float | None, typer.Option(help="The lift's control step in s, instead of the scenario's.")
    ] = None,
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
    """Put grip controllers against each other on randomised lifting tasks: drop and crush rates
    with 95 % intervals, paired against a reference, failures by cause, and the grip each costs.

    Example: smds benchmark --controllers paper,hybrid:paper,fixed:0.2,oracle --episodes 5000
    """
    from smds_cli.control.benchmark import MAX_KEPT_ROWS, plan_benchmark

    with options_for({"controllers: ": "--controllers: "}):  # the library's parameter, the user's option
        plan = plan_benchmark(controllers, scenario, episodes, seed, reference, output, step_s)
    protected = inputs(*plan.inputs)
    _check_outputs(out, episodes_out, protected)
    rows = episodes * len(plan.controllers)
    if episodes_out is not None and rows > MAX_KEPT_ROWS:
        raise typer.BadParameter(
            f"{episodes:,} episodes x {len(plan.controllers)} controllers make {rows:,} rows, more than the "
            f"{MAX_KEPT_ROWS:,} kept at most; run fewer episodes for the rows",
            param_hint="--episodes-out",
        )
    with progress_bar("benchmark (episode units)") as update:
        result = plan.run(jobs, update, keep_episodes=episodes_out is not None)
    _write(result, fmt, out, episodes_out, protected)


def _write(result, fmt: OutputFormat, out: Path | None, episodes_out: Path | None, protected: list[Path]) -> None:
    from smds_cli.control.benchmark import benchmark_record
    from smds_cli.files import csv_text, write_texts_together
    from smds_cli.paper.layouts import benchmark_layouts

    layouts = benchmark_layouts(result)
    machine = result.summary if fmt is OutputFormat.csv else benchmark_record(result)
    if out is None or episodes_out is None:
        emit(machine, layouts, fmt, out, protected)
    if episodes_out is not None:
        texts = [(episodes_out, csv_text(result.episodes))]
        if out is not None:  # both files or neither: one interrupt cannot leave a new one beside an old one
            texts.insert(0, (out, output_text(machine, layouts, fmt, out)))
        for path in write_texts_together(texts, protected):
            consoles.err.print(f"wrote {path}", markup=False)
    if out is not None and fmt is OutputFormat.table:
        title, table = layouts[1]
        print_table(table, title)  # the summary still reaches the terminal
