"""``smds import``: trial sets from other laboratories' files (``smds import way-eeg-gal``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from smds_cli.cli.app import handle_errors
from smds_cli.cli.console import consoles, progress_bar
from smds_cli.errors import InputDataError

import_app = typer.Typer(
    help="Import other laboratories' recordings as smds trial sets.",
    short_help="Import other laboratories' recordings as trial sets.",
    no_args_is_help=True,
    rich_markup_mode=None,
)
SHOWN = 20  # problems listed one by one on stderr


def parse_cof(text: str) -> dict[str, float]:
    """``sandpaper=1.2,suede=0.8`` as {surface: friction coefficient}."""
    cof = {}
    for item in (part.strip() for part in text.split(",")):
        name, _, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            raise InputDataError(f"--cof: expected surface=number pairs, but got {item!r}") from None
        if name.strip() in cof:
            raise InputDataError(f"--cof: surface {name.strip()!r} given twice")
        cof[name.strip()] = number
    return cof


@handle_errors
def way_eeg_gal(
    ws_files: Annotated[list[Path], typer.Argument(metavar="WS_FILES", help="WAY-EEG-GAL series files, WS_P*_S*.mat.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the trial set (trials.csv, logs, rig.json).")],
    cof: Annotated[
        str,
        typer.Option(help="Friction coefficient per surface, e.g. sandpaper=1.2,suede=0.8,silk=0.35 (none measured)."),
    ],
) -> None:
    """Write a trial set from WAY-EEG-GAL series files: one log per lift window, its rig, and a manifest.

    Example: smds import way-eeg-gal WS_P1_S1.mat WS_P1_S2.mat --out p1 --cof sandpaper=1.2,suede=0.8,silk=0.35
    """
    from smds_cli.trials.way_eeg_gal import import_way_eeg_gal  # scipy: loaded when the command runs

    surfaces = parse_cof(cof)
    with progress_bar("reading series") as update:
        result = import_way_eeg_gal(ws_files, out, surfaces, update)
    for problem in result.problems[:SHOWN]:
        consoles.err.print(f"skipped {problem}", markup=False)
    if len(result.problems) > SHOWN:
        consoles.err.print(f"... and {len(result.problems) - SHOWN} more skipped", markup=False)
    consoles.err.print(f"wrote a trial set of {result.trials} lift(s) to {result.folder}", markup=False)
