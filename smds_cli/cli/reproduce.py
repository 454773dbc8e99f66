"""``smds reproduce`` (the whole paper into a report) and ``smds plot`` (one figure)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, get_args

import typer

from smds_cli.cli.app import handle_errors
from smds_cli.cli.console import GripChoice, PlotKind, choices, consoles, progress_bar
from smds_cli.errors import InputDataError
from smds_cli.output.figure_files import DEFAULT_DPI, FigureFormat, FigureLook


@handle_errors
def reproduce_command(
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the tables, figures and report.")] = Path(
        "reports/paper"
    ),
    trials: Annotated[
        Path | None,
        typer.Option(help="Trial set for Tables 3-4 (default: the shipped synthetic demo); the report names it."),
    ] = None,
    svg: Annotated[bool, typer.Option("--svg", help="Write every figure as SVG too.")] = False,
) -> None:
    """Reproduce the whole paper from the shipped data: tables, figures, report.md and report.json.

    Example: smds reproduce --out reports/paper
    """
    from smds_cli.paper.reproduce import reproduce

    with progress_bar("reproducing: the logs, then each table and figure") as update:
        report = reproduce(out, trials, svg, update)
    for entry in report.agreement:
        consoles.err.print(f"{entry['table']}: {entry['equal']}/{entry['cells']} cells equal", markup=False)
    for name in report.files:
        consoles.err.print(f"wrote {out / name}", markup=False)
    consoles.err.print(f"the report: {out / 'report.md'}", markup=False)


SurfaceInputsOption = Annotated[
    str | None,
    typer.Option(help="surface/heatmap: the two inputs across, A,B (default: the first two; others at mid-range)."),
]
ShownOutputOption = Annotated[
    str | None,
    typer.Option(
        help="The output shown: surface/heatmap default to every output, one panel each; loop/comparison to Sm_s, "
        "or the only one."
    ),
]


FigureFormatChoice = choices("FigureFormatChoice", get_args(FigureFormat))
DpiOption = Annotated[int, typer.Option(help="Resolution of a PNG (and of images inside an SVG or PDF).")]
SizeOption = Annotated[
    str | None, typer.Option(metavar="W,H", help="Figure size in inches, width,height (default: each kind's own).")
]
FormatOption = Annotated[
    FigureFormatChoice | None,
    typer.Option("--format", help="png, svg (text kept as text) or pdf (default: from --out's suffix)."),
]


def figure_size(text: str | None) -> tuple[float, float] | None:
    """``--size W,H`` in inches, such as ``7,4.5``."""
    if text is None:
        return None
    parts = [part.strip() for part in text.split(",")]
    try:
        width, height = (float(part) for part in parts)
    except ValueError:
        raise InputDataError(f"--size: expected a width and a height in inches, W,H, but got {text!r}") from None
    return width, height


def figure_look(dpi: int, size: str | None) -> FigureLook:
    """How the figure is written, from --dpi and --size (the library's words become the flags)."""
    size_in = figure_size(size)
    try:
        return FigureLook(dpi=dpi, size_in=size_in)
    except InputDataError as error:
        raise InputDataError(f"--{error}") from None


def two_names(text: str, option: str) -> tuple[str, str]:
    """Two comma-separated names from an option, such as ``Ft_s,Fn_s``."""
    names = tuple(name.strip() for name in text.split(","))
    if len(names) != 2 or not all(names):
        raise InputDataError(f"{option}: expected two input names separated by a comma, but got {text!r}")
    return names


def _draw(*args, **kwargs) -> list:
    """The library's plot command, imported when a figure is drawn (not for --help)."""
    from smds_cli.paper.plot_command import draw

    return draw(*args, **kwargs)


@handle_errors
def plot(
    kind: Annotated[PlotKind, typer.Argument(metavar="KIND", help="What to draw.")],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Image to write (.png, .svg or .pdf; with --format, no suffix needed).")
    ],
    fis: Annotated[
        str | None, typer.Option("--fis", help="A preset name (paper, the default) or a .json/.fis file.")
    ] = None,
    variable: Annotated[
        str | None, typer.Option(help="memberships: the variable (default: all, one file each).")
    ] = None,
    series: Annotated[
        Path | None, typer.Option(help="loop: a CSV from smds simulate --mode grasp (default: run it).")
    ] = None,
    quantity: Annotated[str | None, typer.Option(help="loop/comparison: sm_gf (the default) or sm_pct.")] = None,
    human: Annotated[Path | None, typer.Option(help="comparison: human optimum table (default: the paper's).")] = None,
    trials: Annotated[Path | None, typer.Option(help="trial/margins: a trial set folder.")] = None,
    trial_id: Annotated[str | None, typer.Option(help="trial: which trial (default: the first).")] = None,
    weight_gf: Annotated[
        float | None, typer.Option(help="margins: the point's weight (default: Table 1's data).")
    ] = None,
    cof: Annotated[float | None, typer.Option(help="margins: the point's CoF.")] = None,
    episodes: Annotated[
        Path | None,
        typer.Option(help="benchmark: a CSV from smds benchmark --episodes-out (default: run the default benchmark)."),
    ] = None,
    baseline_s: Annotated[float | None, typer.Option(help="trial/margins: as smds analyze's (default 0.2 s).")] = None,
    hold_s: Annotated[float | None, typer.Option(help="trial/margins: as smds analyze's (default 0.2 s).")] = None,
    grip: Annotated[GripChoice | None, typer.Option(help="trial/margins: as smds analyze's (default mean).")] = None,
    inputs: SurfaceInputsOption = None,
    output: ShownOutputOption = None,
    dpi: DpiOption = DEFAULT_DPI,
    size: SizeOption = None,
    file_format: FormatOption = None,
) -> None:
    """Draw one figure from a fuzzy system, a simulation CSV, a trial set or a benchmark run.

    Each kind takes only its own options (memberships: --fis --variable; surface, heatmap: --fis
    --inputs --output; loop: --fis --series --quantity --output; comparison: --fis --human
    --quantity --output; trial: --trials --trial-id; margins: --trials --weight-gf --cof;
    benchmark: --episodes; trial and margins also --baseline-s --hold-s --grip, as analyze's).
    Every kind takes --dpi, --size and --format.

    Example: smds plot surface --fis paper --out surface.png

    Example: smds plot loop --quantity sm_pct --size 3.5,2.6 --format svg --out fig13
    """
    written = _draw(kind.value, out, fis=fis, variable=variable, series=series, quantity=quantity, human=human,
                   trials=trials, trial_id=trial_id, weight_gf=weight_gf, cof=cof, episodes=episodes,
                   baseline_s=baseline_s, hold_s=hold_s, grip=None if grip is None else grip.value,
                   inputs=None if inputs is None else two_names(inputs, "--inputs"), output=output,
                   look=figure_look(dpi, size),
                   file_format=None if file_format is None else file_format.value)  # fmt: skip
    for path in written:
        consoles.err.print(f"wrote {path}", markup=False)
