"""``smds reproduce`` (the whole paper into a report) and ``smds plot`` (one figure)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import handle_errors
from smds_cli.cli.console import GripChoice, PlotKind, consoles, progress_bar
from smds_cli.errors import InputDataError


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
    str | None, typer.Option(help="surface/heatmap/loop/comparison: the output shown (default: Sm_s, or the only one).")
]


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
    out: Annotated[Path, typer.Option("--out", "-o", help="Image to write (.png, .svg or .pdf).")],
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
) -> None:
    """Draw one figure from a fuzzy system, a simulation CSV, a trial set or a benchmark run.

    Each kind takes only its own options (memberships: --fis --variable; surface, heatmap: --fis
    --inputs --output; loop: --fis --series --quantity --output; comparison: --fis --human
    --quantity --output; trial: --trials --trial-id; margins: --trials --weight-gf --cof;
    benchmark: --episodes; trial and margins also --baseline-s --hold-s --grip, as analyze's).

    Example: smds plot surface --fis paper --out surface.png
    """
    for path in _draw(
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
        episodes=episodes,
        baseline_s=baseline_s,
        hold_s=hold_s,
        grip=None if grip is None else grip.value,
        inputs=None if inputs is None else two_names(inputs, "--inputs"),
        output=output,
    ):
        consoles.err.print(f"wrote {path}", markup=False)
