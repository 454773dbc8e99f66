"""``smds build-fis``: an SMDS designed from human optimum margins."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.analyze import EstimatorChoice
from smds_cli.cli.app import FormatOption, handle_errors, in_options, options_for
from smds_cli.cli.choices import default
from smds_cli.cli.console import OutputFormat, choices, consoles, emit, progress_bar

MAX_BOOTSTRAP = default("smds_cli.design.sets:MAX_BOOTSTRAP")  # the library's (cli/choices.py)
# DesignSettings' messages begin with the setting's name: shown as the option that sets it
SETTING_OPTIONS = {"ft_sets + fn_sets": "--ft-sets + --fn-sets", "tune and smoothing": "--tune and --smoothing"}
SETTING_OPTIONS |= {f"{name} ": f"--{name.replace('_', '-')} " for name in ("ft_sets", "fn_sets", "grip_limit_gf")}
SETTING_OPTIONS |= {f"{name} ": f"--{name} " for name in ("smoothing", "bootstrap", "seed", "estimator")}
SETTING_OPTIONS |= {"kind ": "--type "}

TuneOption = Annotated[
    bool, typer.Option("--tune", help="Fit the human points as closely as the monotone layout allows (smoothing 0.1).")
]
SmoothingOption = Annotated[
    float | None, typer.Option(help="Pull towards the smooth surface (default: chosen by leave-one-point-out).")
]
BootstrapOption = Annotated[
    int,
    typer.Option(
        help="Design this many bootstrap resamples and show the spread (0: off): of the points (design "
        f"sensitivity), or with --trials of the subjects (the human optima's uncertainty); at most {MAX_BOOTSTRAP:,}."
    ),
]
KindChoice = choices("KindChoice", "smds_cli.design.output_sets:SystemKind")
KindOption = Annotated[
    KindChoice,
    typer.Option(
        "--type",
        help="mamdani (centroid, the same output at any number of output samples) or its zero-order "
        "sugeno form (wtaver, no samples at all): the same rules and outputs.",
    ),
]
TrialsOption = Annotated[
    Path | None,
    typer.Option(
        help="The trials.csv that smds analyze --out wrote with HUMAN_TABLE: --bootstrap resamples its "
        "subjects (as analyze --bootstrap does) instead of the points."
    ),
]
EstimatorOption = Annotated[
    EstimatorChoice | None,
    typer.Option(help="With --trials, each resampled point's optimum (default lowest14, the paper's; as analyze)."),
]


@handle_errors
def build_fis_command(
    human_table: Annotated[
        Path,
        typer.Argument(
            metavar="HUMAN_TABLE",
            help="optimum.csv from smds analyze, or the paper's datasets/paper/human_optimum.csv.",
        ),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Where to write the system as smds JSON (.json).")] = Path(
        "smds.json"
    ),
    fis_out: Annotated[
        Path | None, typer.Option(help="Where to write it as a MATLAB .fis file (default: beside --out).")
    ] = None,
    ft_sets: Annotated[int, typer.Option(help="Number of Ft_s sets.")] = 5,
    fn_sets: Annotated[int, typer.Option(help="Number of Fn_s sets.")] = 7,
    grip_limit_gf: Annotated[float, typer.Option(help="Upper end of the Fn_s range: the grip force limit.")] = 2800.0,
    tune: TuneOption = False,
    smoothing: SmoothingOption = None,
    bootstrap: BootstrapOption = 0,
    trials: TrialsOption = None,
    estimator: EstimatorOption = None,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the bootstrap resamples.")] = 0,
    kind: KindOption = KindChoice.mamdani,
    fmt: FormatOption = OutputFormat.table,
) -> None:
    """Design an SMDS from human optimum margins, with a monotone output surface.

    Example: smds build-fis datasets/paper/human_optimum.csv --out smds.json

    Example: smds build-fis out/optimum.csv --bootstrap 1000 --trials out/trials.csv

    Example: smds build-fis datasets/paper/human_optimum.csv --type sugeno --out sugeno.json
    """
    from smds_cli.design.build import DesignSettings

    with options_for(SETTING_OPTIONS):
        settings = DesignSettings(
            ft_sets=ft_sets,
            fn_sets=fn_sets,
            grip_limit_gf=grip_limit_gf,
            tune=tune,
            smoothing=smoothing,
            bootstrap=bootstrap,
            seed=seed,
            estimator=estimator.value if estimator is not None else None,
            kind=kind.value,
        )
    _design(human_table, trials, settings, out, fis_out if fis_out is not None else out.with_suffix(".fis"), fmt)


def _design(human_table: Path, trials: Path | None, settings, out: Path, fis_path: Path, fmt: OutputFormat) -> None:
    """Check the outputs, read the tables, design, write the system and show the design."""
    from smds_cli.design import build
    from smds_cli.fuzzy.loading import load_fis
    from smds_cli.paper.layouts import design_layouts
    from smds_cli.trials.human_table import read_human_table
    from smds_cli.trials.trial_table import read_trial_table

    words = {
        build.TRIALS_NEED_BOOTSTRAP: "--trials needs --bootstrap N",
        build.ESTIMATOR_NEEDS_TRIALS: "--estimator needs --trials",
        build.USE_QUANTILE: "use --estimator quantile (on a table from smds analyze --estimator quantile)",
        build.RESAMPLE_SUBJECTS: "--trials gives that",
    }
    with options_for(words):
        build.check_bootstrap_source(settings, trials is not None)
    build.check_output_paths(out, fis_path, ("--out", "--fis-out"))
    human = read_human_table(human_table)
    trial_table = read_trial_table(trials) if trials is not None else None
    with progress_bar("designing (leave-one-point-out, bootstrap)") as update:
        design = build.build_fis(human, settings, load_fis("paper"), update, trial_table)
    for path in build.write_system_files(design.system, out, fis_path):
        consoles.err.print(f"wrote {path}", markup=False)
    for note in design.notes:
        consoles.err.print(f"note: {in_options(note, words)}", markup=False)
    layouts = [(in_options(title, words), table) for title, table in design_layouts(design)]
    emit(design.table_gf if fmt is OutputFormat.csv else _tidy(design), layouts, fmt, None)


def _tidy(design) -> dict:
    """The design for machines (--format json)."""
    return {
        "smoothing": design.smoothing,
        "fit": design.fit,
        "cross_validation": design.cross_validation,
        "paper_fit": design.paper_fit,
        "methods": [
            {"label": m.label, "smoothing": m.smoothing, "fit": m.fit, "cross_validation": m.cross_validation}
            for m in design.methods
        ],
        "selection": design.selection,
        "monotonicity": design.monotonicity,
        "resolution": design.resolution,
        "rule_table_gf": design.table_gf,
        "rule_words": design.rule_words,
        "rule_sources": design.rule_sources,
        "spread": design.spread,
        "spread_of": design.spread_of,
    }
