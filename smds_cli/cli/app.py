"""The typer application: the ``smds`` command, its shared options, and the one place where
library errors become ``error: ...`` on stderr with exit code 1."""

from __future__ import annotations

import functools
import signal
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer
from typer.core import TyperCommand

from smds_cli import __version__
from smds_cli.cli.console import OutputFormat, consoles
from smds_cli.errors import SmdsError, SmdsWarning, cut_message

INTERRUPTED = "smds: interrupted; no output was left half-written"
INTERRUPTED_EXIT = 130  # 128 + SIGINT, as shells report it

app = typer.Typer(
    name="smds",
    help="Fuzzy safety-margin derivation for grip-force control (Islek & Ozdemir): analyse human "
    "grip-lift trials, build and run the SMDS, compare it with people.",
    no_args_is_help=True,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)
fis_app = typer.Typer(
    help="Show, convert, evaluate and export fuzzy system files (.json or MATLAB .fis).",
    short_help="Show, convert, evaluate and export fuzzy system files.",
    no_args_is_help=True,
    rich_markup_mode=None,
)
app.add_typer(fis_app, name="fis")


class Command(TyperCommand):
    """A command whose usage line names its arguments plainly (``TRIAL_SET``, not typer's
    ``{TRIAL_SET}``), as man pages and other tools do."""

    def collect_usage_pieces(self, ctx) -> list[str]:
        return [_plain(piece) for piece in super().collect_usage_pieces(ctx)]


def _plain(piece: str) -> str:
    """A usage piece without typer's braces: ``{TRIAL_SET}`` as ``TRIAL_SET``, ``{FILES}...`` as ``FILES...``."""
    stem, dots = (piece[:-3], "...") if piece.endswith("...") else (piece, "")
    return stem[1:-1] + dots if stem.startswith("{") and stem.endswith("}") else piece


FisOption = Annotated[str, typer.Option("--fis", help="Fuzzy system: a preset name (paper) or a .json/.fis file.")]
MarginOutputOption = Annotated[
    str | None,
    typer.Option(
        "--output",
        help="The system's output that is the safety margin (default: the one named Sm_s, or its only output).",
    ),
]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", "-f", help="Output format: a terminal table, or csv, json, markdown, latex.")
]
OutOption = Annotated[
    Path | None,
    typer.Option("--out", "-o", help="Write the output to this file (atomically) instead of the terminal."),
]


def one_line(message: str) -> str:
    """A message as one line of readable length: the library's are already, and this is the
    safety net for any that is not (line breaks become spaces; past MAX_MESSAGE_CHARS its
    middle is cut)."""
    return cut_message(" ".join(message.split("\n")))


def handle_errors(command: Callable) -> Callable:
    """Turn library errors into one line on stderr and exit code 1, Ctrl-C into one line and
    exit code 130 (the outputs' temporaries are removed on the way out); show warnings as lines."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        with warnings.catch_warnings(record=True) as caught:
            # Every smds warning is recorded (and shown once per message); others (numpy's,
            # pandas') follow the process's filters, so `python -W error::RuntimeWarning` works.
            warnings.simplefilter("always", SmdsWarning)
            try:
                return command(*args, **kwargs)
            except SmdsError as error:
                consoles.err.print(f"error: {one_line(str(error))}", markup=False)
                raise typer.Exit(1) from None
            except OSError as error:
                where = f"{error.filename}: " if error.filename else ""
                consoles.err.print(f"error: {one_line(where + str(error.strerror or error))}", markup=False)
                raise typer.Exit(1) from None
            except KeyboardInterrupt:
                signal.signal(signal.SIGINT, signal.SIG_IGN)  # we are leaving: a second Ctrl-C changes nothing
                consoles.err.print(INTERRUPTED, markup=False)
                raise typer.Exit(INTERRUPTED_EXIT) from None
            finally:
                for message in dict.fromkeys(one_line(str(w.message)) for w in caught):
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
