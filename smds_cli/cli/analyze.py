"""``smds analyze`` (margins from trial logs, Tables 1-4) and ``smds synth`` (a synthetic trial set)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from smds_cli.cli.app import FormatOption, handle_errors, options_for
from smds_cli.cli.console import (
    GripChoice,
    OlPolicy,
    OutputFormat,
    WeightSource,
    choices,
    consoles,
    emit,
    progress_bar,
)
from smds_cli.errors import InputDataError
from smds_cli.trials import defaults  # plain constants: light enough for --help

if TYPE_CHECKING:  # the library loads when a command runs, not for --help (cli/choices.py)
    from smds_cli.trials.analysis import Analysis

ShapeChoice = choices("ShapeChoice", "smds_cli.trials.traces:TraceShape")
UnitChoice = choices("UnitChoice", "smds_cli.trials.units:ForceUnit")
SHOWN = 20  # rejected trials listed one by one on stderr
FLAGS = {"baseline_s": "--baseline-s", "hold_s": "--hold-s", "limit_gf": "--limit-gf", "grip": "--grip"}
FLAGS |= {"weight_tolerance": "--weight-tolerance", "bootstrap": "--bootstrap", "lowest": "--lowest"}
FLAGS |= {"resolution_gf": "--resolution-gf", "weight_source": "--weight-source", "seed": "--seed"}


HoldOption = Annotated[
    float, typer.Option(help="Seconds the object must stay up after lift-off: its in-air level and static hold.")
]
ToleranceOption = Annotated[
    float, typer.Option(help="A base falling this share or more short of the nominal weight is no lift-off.")
]
KeepOption = Annotated[
    bool, typer.Option("--keep-implausible", help="Let trials with a margin below zero beyond its error count.")
]


def _report(result: Analysis, out: Path | None) -> None:
    """Rejected trials one per line (the first 20), then each kind of trial warning once, on
    stderr; ``out`` is where trials.csv was written (None: nowhere, so none is pointed at)."""
    where = f" (all in {out / 'trials.csv'})" if out is not None else ""
    rejected = result.rejected
    for row in rejected.head(SHOWN).itertuples(index=False):
        consoles.err.print(f"rejected {row.trial_id}: {row.status}: {row.reason}", markup=False)
    if len(rejected) > SHOWN:
        consoles.err.print(f"... and {len(rejected) - SHOWN} more rejected trials{where}", markup=False)
    for row in result.warnings.itertuples(index=False):
        consoles.err.print(f"warning: {row.trials} trial(s), first {row.first}: {row.example}{where}", markup=False)
    for note in result.notes:
        consoles.err.print(f"note: {note}", markup=False)


def _newton_layouts(result: Analysis) -> list:
    """Tables 3 and 4 and the trial counts with every force in N: the weights across and the
    optima of Table 3 (Sm% has no unit)."""
    from smds_cli.output.tables import grid
    from smds_cli.paper.layouts import analysis_layouts
    from smds_cli.trials.units import in_unit

    layouts = analysis_layouts(result)
    table = result.optimum.copy()
    table["sm_gf"] = in_unit(table[["sm_gf"]], "N")["sm_N"]
    shown = grid(table, "sm_gf", status="status")
    table3 = shown.rename(columns=lambda c: _weight_in_newtons(c))
    table4 = layouts[1][1].rename(columns=lambda c: _weight_in_newtons(c))
    return [("Optimum safety margins Sm (N) (Table 3)", table3), (layouts[1][0], table4), *layouts[2:]]


def _weight_in_newtons(column: str) -> str:
    """A weight's column heading ("300 gf") in newtons ("2.942 N")."""
    if not column.endswith(" gf"):
        return column
    from smds_cli.trials.rig import GF_PER_NEWTON

    return f"{float(column[:-3]) / GF_PER_NEWTON:.4g} N"


EstimatorChoice = choices("EstimatorChoice", "smds_cli.trials.optimum:Estimator")
EstimatorOption = Annotated[
    EstimatorChoice,
    typer.Option(help="A point's optimum: the paper's lowest-14 average, or the robust 20th percentile."),
]
BootstrapOption = Annotated[
    int,
    typer.Option(
        help="Resample the subjects this many times (at least 100; 1000 is usual) for each optimum's 95 % interval."
    ),
]
SeedOption = Annotated[int, typer.Option(min=0, help="Seed of the bootstrap resamples.")]


TrialSetArgument = Annotated[
    Path, typer.Argument(metavar="TRIAL_SET", help="A folder with trials.csv and the logs it names.")
]
AnalysisOutOption = Annotated[
    Path, typer.Option("--out", "-o", help="Folder for trials.csv, optimum.csv and subjects.csv.")
]
BaselineOption = Annotated[
    float, typer.Option(help="Seconds at the start of each log with the object at rest, fingers off.")
]
GripOption = Annotated[
    GripChoice,
    typer.Option(help="Grip force F_nm at lift-off from the thumb, the index finger, their mean or the smaller."),
]
WeightSourceOption = Annotated[
    WeightSource, typer.Option(help="F_tmax in eqs. 5 and 7: the nominal weight or the one the base cell measured.")
]
LimitOption = Annotated[
    float, typer.Option(help="Load cell limit: a grip reading at or above it before lift-off saturates the trial.")
]
ResolutionOption = Annotated[float, typer.Option(help="Margins are rounded to this before the lowest-N average.")]
LowestOption = Annotated[
    int, typer.Option(help="How many lowest distinct margins the weighted average takes (Table 2).")
]
OlPolicyOption = Annotated[
    OlPolicy, typer.Option(help="any: a point with a saturated trial is OL; exclude: average the others.")
]


DEFAULT_GRIP, DEFAULT_WEIGHT_SOURCE = GripChoice(defaults.GRIP), WeightSource(defaults.WEIGHT_SOURCE)
DEFAULT_OL_POLICY, DEFAULT_ESTIMATOR = OlPolicy(defaults.OL_POLICY), EstimatorChoice(defaults.ESTIMATOR)
RigOption = Annotated[
    Path | None,
    typer.Option(help="The logs' rig description (default: the set's rig.json, else the paper's base-cell layout)."),
]
UnitsOption = Annotated[UnitChoice, typer.Option("--units", help="Forces in every output: gf (the paper's) or N.")]


@handle_errors
def analyze(
    trial_set: TrialSetArgument,
    out: AnalysisOutOption = Path("reports/analysis"),
    rig: RigOption = None,
    baseline_s: BaselineOption = defaults.BASELINE_S,
    hold_s: HoldOption = defaults.HOLD_S,
    weight_tolerance: ToleranceOption = defaults.WEIGHT_TOLERANCE,
    keep_implausible: KeepOption = False,
    grip: GripOption = DEFAULT_GRIP,
    weight_source: WeightSourceOption = DEFAULT_WEIGHT_SOURCE,
    limit_gf: LimitOption = defaults.LIMIT_GF,
    resolution_gf: ResolutionOption = defaults.RESOLUTION_GF,
    lowest: LowestOption = defaults.LOWEST,
    ol_policy: OlPolicyOption = DEFAULT_OL_POLICY,
    estimator: EstimatorOption = DEFAULT_ESTIMATOR,
    bootstrap: BootstrapOption = 0,
    seed: SeedOption = 0,
    units: UnitsOption = UnitChoice.gf,
    strict: Annotated[
        bool, typer.Option("--strict", help="Exit with an error, writing nothing, if any trial is rejected.")
    ] = False,
    fmt: FormatOption = OutputFormat.table,
) -> None:
    """Find each trial's lift-off, compute Sm (eq. 5) and Sm% (eq. 7), and each point's optimum (Tables 1-4).

    Example: smds analyze datasets/demo --out reports/analysis
    """
    from smds_cli.files import check_output_folder
    from smds_cli.paper.layouts import analysis_layouts
    from smds_cli.trials.analysis import AnalysisOptions, analyse_trial_set, write_analysis
    from smds_cli.trials.units import in_unit

    with options_for({f"{name} ": f"{flag} " for name, flag in FLAGS.items()}):  # the library's names: flags
        options = AnalysisOptions(baseline_s=baseline_s, hold_s=hold_s, weight_tolerance=weight_tolerance,
                                  keep_implausible=keep_implausible, grip=grip.value, weight_source=weight_source.value,
                                  limit_gf=limit_gf, resolution_gf=resolution_gf, lowest=lowest,
                                  ol_policy=ol_policy.value, estimator=estimator.value, bootstrap=bootstrap,
                                  seed=seed)  # fmt: skip
    check_output_folder(out, [trial_set])  # before reading a log, not after
    with progress_bar("reading logs") as update:
        result = analyse_trial_set(trial_set, options, update, rig=rig)
    if strict and not result.rejected.empty:  # before writing: --strict leaves no output behind
        _report(result, None)
        raise InputDataError(f"{len(result.rejected)} trial(s) rejected and --strict given; nothing written")
    for path in write_analysis(result, out, trial_set, units.value):
        consoles.err.print(f"wrote {path}", markup=False)
    _report(result, out)
    layouts = analysis_layouts(result) if units.value == "gf" else _newton_layouts(result)
    emit(in_unit(result.optimum, units.value), layouts, fmt, None)


@handle_errors
def synth(
    out: Annotated[Path, typer.Argument(metavar="OUT", help="Folder to write the synthetic trial set into.")],
    seed: Annotated[int, typer.Option(min=0, help="Random seed: the same seed gives the same files.")] = 1,
    rate_hz: Annotated[float, typer.Option(help="Sampling rate of the logs.")] = 1000.0,
    noise_gf: Annotated[float, typer.Option(help="Standard deviation of the sensor noise on every channel.")] = 0.5,
    max_offset_gf: Annotated[float, typer.Option(help="Per-channel offsets are drawn from +- this.")] = 10.0,
    limit_gf: Annotated[float, typer.Option(help="Grip cells saturate at this reading.")] = defaults.LIMIT_GF,
    shape: Annotated[
        ShapeChoice, typer.Option(help="bell: bell-shaped force rates, as people's; ramp: straight lines.")
    ] = ShapeChoice.bell,
    putdown: Annotated[bool, typer.Option("--putdown", help="Put the object back down after the hold.")] = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite a trial set already in OUT.")] = False,
) -> None:
    """Write a synthetic trial set (14 subjects x 5 repetitions x the paper's 20 points) with planted margins.

    Example: smds synth /tmp/demo --rate-hz 1000 --seed 1
    """
    from smds_cli.trials.synth import SynthSettings, synthesize

    settings = SynthSettings(
        seed=seed,
        rate_hz=rate_hz,
        noise_gf=noise_gf,
        max_offset_gf=max_offset_gf,
        limit_gf=limit_gf,
        shape=shape.value,
        putdown=putdown,
    )
    with progress_bar("writing logs") as update:
        folder = synthesize(out, settings, update, force=force)
    consoles.err.print(f"wrote a synthetic trial set to {folder}", markup=False)
