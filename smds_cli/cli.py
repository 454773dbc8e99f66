"""The ``smds`` command line: each command parses its options, calls one library function and
renders the result. This is the only module that imports typer; with cli_output.py (what is
shown) it is the CLI layer, the only place rich is used."""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer

from smds_cli import __version__
from smds_cli.analysis import AnalysisOptions, analyse_trial_set, analysis_layouts, write_analysis
from smds_cli.cli_output import (
    GripChoice,
    OlPolicy,
    OutputFormat,
    PlotKind,
    SimulationMode,
    WeightSource,
    consoles,
    emit,
    parse_numbers,
    print_table,
    progress_bar,
)
from smds_cli.comparison import compare, comparison_layouts
from smds_cli.describe import rule_grid, rules_table, summary_lines, variables_table
from smds_cli.design import DesignSettings, build_fis, design_layouts
from smds_cli.errors import InputDataError, SmdsError
from smds_cli.figures import draw
from smds_cli.fis_eval import evaluate_table
from smds_cli.human_table import read_human_table
from smds_cli.loading import dataset_path, load_fis, save_fis
from smds_cli.reproduce import reproduce
from smds_cli.simulation import (
    GRASP_COFS,
    PAPER_COFS,
    PAPER_WEIGHTS_GF,
    GraspSettings,
    grasp_layouts,
    grasp_summary,
    lift_layouts,
    simulate_grasp,
    simulate_lift,
)
from smds_cli.synth import SynthSettings, synthesize
from smds_cli.tables import displayed

app = typer.Typer(
    name="smds",
    help="Fuzzy safety-margin derivation for grip-force control (Islek & Ozdemir): analyse human "
    "grip-lift trials, build and run the SMDS, compare it with people.",
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)
fis_app = typer.Typer(
    help="Show, convert and evaluate fuzzy system files (.json or MATLAB .fis).",
    no_args_is_help=True,
    rich_markup_mode=None,
)
app.add_typer(fis_app, name="fis")


FisOption = Annotated[str, typer.Option("--fis", help="Fuzzy system: a preset name (paper) or a .json/.fis file.")]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", "-f", help="Output format: a terminal table, or csv, json, markdown, latex.")
]
OutOption = Annotated[
    Path | None,
    typer.Option("--out", "-o", help="Write the output to this file (atomically) instead of the terminal."),
]


def handle_errors(command: Callable) -> Callable:
    """Turn library errors into one line on stderr and exit code 1; show warnings as lines."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                return command(*args, **kwargs)
            except SmdsError as error:
                consoles.err.print(f"error: {error}", markup=False)
                raise typer.Exit(1) from None
            except OSError as error:
                where = f"{error.filename}: " if error.filename else ""
                consoles.err.print(f"error: {where}{error.strerror or error}", markup=False)
                raise typer.Exit(1) from None
            finally:
                for message in dict.fromkeys(str(w.message) for w in caught):
                    consoles.err.print(f"warning: {message}", markup=False)

    return wrapper


def version_callback(value: bool) -> None:
    if value:
        typer.echo(f"smds {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=version_callback, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Fuzzy safety-margin derivation for grip-force control."""


@app.command()
@handle_errors
def simulate(
    fis: FisOption = "paper",
    mode: Annotated[
        SimulationMode,
        typer.Option(help="lift: Tables 7-8 (Figure 14); grasp: the closed loop of Table 6 and Figures 12-13."),
    ] = SimulationMode.lift,
    weights: Annotated[str | None, typer.Option(help="lift: object weights in gf, comma-separated.")] = None,
    cofs: Annotated[str | None, typer.Option("--cofs", help="lift: coefficients of friction, comma-separated.")] = None,
    cof: Annotated[str | None, typer.Option("--cof", help="grasp: one CoF or a comma-separated list.")] = None,
    initial_grip_gf: Annotated[float, typer.Option(help="grasp: grip force at the start.")] = 20.0,
    step_s: Annotated[float, typer.Option(help="grasp: time per control step.")] = 0.2,
    grip_limit_gf: Annotated[float, typer.Option(help="grasp: stop when the grip force reaches this.")] = 2800.0,
    weight_limit_gf: Annotated[float, typer.Option(help="grasp: stop when the tangential force reaches this.")] = 900.0,
    max_steps: Annotated[int, typer.Option(help="grasp: stop after this many steps in any case.")] = 1000,
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Run an SMDS as a grip-force controller: the lifting derivation or the closed grasp loop.

    Example: smds simulate --mode grasp --cof 0.21 --format csv --out loop.csv
    """
    system = load_fis(fis)
    if mode is SimulationMode.lift:
        lift = simulate_lift(
            system, parse_numbers(weights, "--weights", PAPER_WEIGHTS_GF), parse_numbers(cofs, "--cofs", PAPER_COFS)
        )
        emit(lift, lift_layouts(lift), fmt, out)
        return
    settings = GraspSettings(initial_grip_gf, step_s, grip_limit_gf, weight_limit_gf, max_steps)
    series = simulate_grasp(system, parse_numbers(cof, "--cof", GRASP_COFS), settings)
    summary = grasp_summary(series, settings)
    layouts = grasp_layouts(series, summary)
    emit(series if fmt is OutputFormat.csv else {"series": series, "summary": summary}, layouts, fmt, out)
    if out is not None:
        title, table = layouts[0]
        print_table(table, title)  # the per-CoF summary still reaches the terminal


@app.command(name="compare")
@handle_errors
def compare_command(
    human: Annotated[
        Path | None,
        typer.Option(help="Human optimum table (optimum.csv from smds analyze); default: the paper's Tables 3-4."),
    ] = None,
    fis: FisOption = "paper",
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Human against SMDS at the human measurement points (Table 9), with error figures.

    Example: smds compare --human reports/analysis/optimum.csv --fis smds.json
    """
    table = read_human_table(human if human is not None else dataset_path("paper", "human_optimum.csv"))
    result = compare(load_fis(fis), table)
    tidy = (
        result.points
        if fmt is OutputFormat.csv
        else {"points": result.points, "figures": result.figures, "left_out": result.left_out}
    )
    # The paper's wide Table 9 has 17 columns: on a terminal it is shown one row per point.
    emit(tidy, comparison_layouts(result, wide=fmt is not OutputFormat.table), fmt, out)


@fis_app.command("show")
@handle_errors
def fis_show(
    system_file: Annotated[str, typer.Argument(metavar="FILE", help="A preset name (paper) or a .json/.fis file.")],
    fmt: FormatOption = OutputFormat.table,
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
    if fmt is OutputFormat.table:
        for line in summary_lines(system):
            consoles.out.print(line, markup=False)
    emit({"variables": variables_table(system), "rules": rules_table(system)}, layouts, fmt, None)


@fis_app.command("convert")
@handle_errors
def fis_convert(
    source: Annotated[str, typer.Argument(metavar="IN", help="A preset name or a .json/.fis file.")],
    target: Annotated[Path, typer.Argument(metavar="OUT", help="The file to write, .json or .fis.")],
) -> None:
    """Convert a fuzzy system between smds JSON and MATLAB .fis.

    Example: smds fis convert paper smds.fis
    """
    save_fis(load_fis(source), target)
    consoles.err.print(f"wrote {target}")


@fis_app.command("eval")
@handle_errors
def fis_eval(
    system_file: Annotated[str, typer.Argument(metavar="FILE", help="A preset name or a .json/.fis file.")],
    inputs: Annotated[Path, typer.Option(help="CSV whose header names the system's inputs.")],
    fmt: FormatOption = OutputFormat.table,
    out: OutOption = None,
) -> None:
    """Evaluate a fuzzy system on a CSV of inputs, as MATLAB's evalfis.

    Example: smds fis eval paper --inputs cases.csv --format csv --out outputs.csv
    """
    result = evaluate_table(load_fis(system_file), inputs)
    emit(result, [("Outputs", displayed(result, {c: 3 for c in result.columns}))], fmt, out)


@app.command()
@handle_errors
def analyze(
    trial_set: Annotated[
        Path, typer.Argument(metavar="TRIAL_SET", help="A folder with trials.csv and the logs it names.")
    ],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Folder for trials.csv, optimum.csv and subjects.csv.")
    ] = Path("reports/analysis"),
    baseline_s: Annotated[
        float, typer.Option(help="Seconds at the start of each log with the object at rest, fingers off.")
    ] = 0.2,
    grip: Annotated[
        GripChoice,
        typer.Option(help="Grip force F_nm at lift-off from the thumb, the index finger, their mean or the smaller."),
    ] = GripChoice.mean,
    weight_source: Annotated[
        WeightSource, typer.Option(help="F_tmax in eqs. 5 and 7: the nominal weight or the one the base cell measured.")
    ] = WeightSource.nominal,
    limit_gf: Annotated[
        float, typer.Option(help="Load cell limit: a grip reading at or above it before lift-off saturates the trial.")
    ] = 3100.0,
    resolution_gf: Annotated[
        float, typer.Option(help="Margins are rounded to this before the lowest-N average.")
    ] = 1.0,
    lowest: Annotated[
        int, typer.Option(help="How many lowest distinct margins the weighted average takes (Table 2).")
    ] = 14,
    ol_policy: Annotated[
        OlPolicy, typer.Option(help="any: a point with a saturated trial is OL; exclude: average the others.")
    ] = OlPolicy.any,
    strict: Annotated[bool, typer.Option("--strict", help="Exit with an error if any trial is rejected.")] = False,
    fmt: FormatOption = OutputFormat.table,
) -> None:
    """Find each trial's lift-off, compute Sm (eq. 5) and Sm% (eq. 7), and each point's optimum (Tables 1-4).

    Example: smds analyze datasets/demo --out reports/analysis
    """
    options = AnalysisOptions(
        baseline_s=baseline_s,
        grip=grip.value,
        weight_source=weight_source.value,
        limit_gf=limit_gf,
        resolution_gf=resolution_gf,
        lowest=lowest,
        ol_policy=ol_policy.value,
    )
    with progress_bar("reading logs") as update:
        result = analyse_trial_set(trial_set, options, update)
    for path in write_analysis(result, out):
        consoles.err.print(f"wrote {path}", markup=False)
    rejected = result.rejected
    for row in rejected.head(20).itertuples(index=False):
        consoles.err.print(f"rejected {row.trial_id}: {row.status}: {row.reason}", markup=False)
    if len(rejected) > 20:
        consoles.err.print(
            f"... and {len(rejected) - 20} more rejected trials (see {out / 'trials.csv'})", markup=False
        )
    emit(result.optimum, analysis_layouts(result), fmt, None)
    if strict and not rejected.empty:
        raise InputDataError(f"{len(rejected)} trial(s) rejected and --strict given")


@app.command()
@handle_errors
def synth(
    out: Annotated[Path, typer.Argument(metavar="OUT", help="Folder to write the synthetic trial set into.")],
    seed: Annotated[int, typer.Option(help="Random seed: the same seed gives the same files.")] = 1,
    rate_hz: Annotated[float, typer.Option(help="Sampling rate of the logs.")] = 1000.0,
    noise_gf: Annotated[float, typer.Option(help="Standard deviation of the sensor noise on every channel.")] = 0.5,
    max_offset_gf: Annotated[float, typer.Option(help="Per-channel offsets are drawn from +- this.")] = 10.0,
    limit_gf: Annotated[float, typer.Option(help="Grip cells saturate at this reading.")] = 3100.0,
) -> None:
    """Write a synthetic trial set (14 subjects x 5 repetitions x the paper's 20 points) with planted margins.

    Example: smds synth /tmp/demo --rate-hz 1000 --seed 1
    """
    settings = SynthSettings(
        seed=seed, rate_hz=rate_hz, noise_gf=noise_gf, max_offset_gf=max_offset_gf, limit_gf=limit_gf
    )
    with progress_bar("writing logs") as update:
        folder = synthesize(out, settings, update)
    consoles.err.print(f"wrote a synthetic trial set to {folder}", markup=False)


@app.command(name="build-fis")
@handle_errors
def build_fis_command(
    human_table: Annotated[
        Path,
        typer.Argument(
            metavar="HUMAN_TABLE",
            help="optimum.csv from smds analyze, or the paper's datasets/paper/human_optimum.csv.",
        ),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Where to write the system as smds JSON.")] = Path(
        "smds.json"
    ),
    fis_out: Annotated[
        Path | None, typer.Option(help="Where to write it as a MATLAB .fis file (default: beside --out).")
    ] = None,
    ft_sets: Annotated[int, typer.Option(help="Number of Ft_s sets.")] = 5,
    fn_sets: Annotated[int, typer.Option(help="Number of Fn_s sets.")] = 7,
    sm_sets: Annotated[int, typer.Option(help="Number of Sm_s sets.")] = 7,
    grip_limit_gf: Annotated[float, typer.Option(help="Upper end of the Fn_s range: the grip force limit.")] = 2800.0,
    tune: Annotated[
        bool, typer.Option("--tune", help="Also move the Fn_s and Sm_s breakpoints to lower the error (scipy).")
    ] = False,
    seed: Annotated[int, typer.Option(help="Seed of the tuning's restarts.")] = 0,
    cross_validation: Annotated[
        bool, typer.Option("--cross-validation/--no-cross-validation", help="Report the leave-one-point-out error.")
    ] = True,
    fmt: FormatOption = OutputFormat.table,
) -> None:
    """Design an SMDS from human optimum margins: membership ranges, rules, optional tuning.

    Example: smds build-fis datasets/paper/human_optimum.csv --out smds.json --tune
    """
    settings = DesignSettings(
        ft_sets=ft_sets, fn_sets=fn_sets, sm_sets=sm_sets, grip_limit_gf=grip_limit_gf, tune=tune, seed=seed
    )
    design = build_fis(read_human_table(human_table), settings, load_fis("paper"), cross_validation)
    fis_path = fis_out if fis_out is not None else out.with_suffix(".fis")
    for path in (save_fis(design.system, out), save_fis(design.system, fis_path)):
        consoles.err.print(f"wrote {path}", markup=False)
    tidy = {
        "fit": design.fit,
        "cross_validation": design.cross_validation,
        "paper_fit": design.paper_fit,
        "rule_sources": design.rule_sources,
    }
    emit(design.rule_sources if fmt is OutputFormat.csv else tidy, design_layouts(design), fmt, None)


@app.command(name="reproduce")
@handle_errors
def reproduce_command(
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the tables, figures and report.")] = Path(
        "reports/paper"
    ),
    trials: Annotated[
        Path | None, typer.Option(help="Trial set for Tables 3-4 (default: the shipped synthetic demo).")
    ] = None,
    svg: Annotated[bool, typer.Option("--svg", help="Write every figure as SVG too.")] = False,
) -> None:
    """Reproduce the whole paper from the shipped data: tables, figures, report.md and report.json.

    Example: smds reproduce --out reports/paper
    """
    with progress_bar("reproducing (reading logs)") as update:
        report = reproduce(out, trials, svg, update)
    for entry in report.agreement:
        consoles.err.print(f"{entry['table']}: {entry['equal']}/{entry['cells']} cells equal", markup=False)
    for name in report.files:
        consoles.err.print(f"wrote {out / name}", markup=False)
    consoles.err.print(f"the report: {out / 'report.md'}", markup=False)


@app.command()
@handle_errors
def plot(
    kind: Annotated[PlotKind, typer.Argument(help="What to draw.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Image to write (.png or .svg).")],
    fis: FisOption = "paper",
    variable: Annotated[
        str | None, typer.Option(help="memberships: the variable (default: all, one file each).")
    ] = None,
    series: Annotated[
        Path | None, typer.Option(help="loop: a CSV from smds simulate --mode grasp (default: run it).")
    ] = None,
    quantity: Annotated[str, typer.Option(help="loop/comparison: sm_gf or sm_pct.")] = "sm_gf",
    human: Annotated[Path | None, typer.Option(help="comparison: human optimum table (default: the paper's).")] = None,
    trials: Annotated[Path | None, typer.Option(help="trial/margins: a trial set folder.")] = None,
    trial_id: Annotated[str | None, typer.Option(help="trial: which trial (default: the first).")] = None,
    weight_gf: Annotated[
        float | None, typer.Option(help="margins: the point's weight (default: Table 1's data).")
    ] = None,
    cof: Annotated[float | None, typer.Option(help="margins: the point's CoF.")] = None,
) -> None:
    """Draw one of the paper's figures from a fuzzy system, a simulation CSV or a trial set.

    Example: smds plot surface --fis paper --out surface.png
    """
    for path in draw(
        kind.value,
        out,
        fis=fis,
        variable=variable,
        series=series,
        quantity=quantity,
        human=human,
        trials=trials,
        trial_id=trial_id,
        weight_gf=weight_gf,
        cof=cof,
    ):
        consoles.err.print(f"wrote {path}", markup=False)
