"""The typer application: the ``smds`` command, its shared options, and the one place where
library errors become ``error: ...`` on stderr with exit code 1."""

from __future__ import annotations

import contextlib
import functools
import signal
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer
from typer.core import TyperCommand, TyperGroup

from smds_cli import __version__
from smds_cli.cli.console import OutputFormat, consoles
from smds_cli.errors import SmdsError, SmdsWarning, cut_message

INTERRUPTED = "smds: interrupted; no output was left half-written"
INTERRUPTED_EXIT = 130  # 128 + SIGINT, as shells report it


class DeferredCoercion:
    """A parameter's value converter, built when a value needs it. Typer builds each one with
    pydantic (0.1-0.3 s to import) on the first value it processes, even for an option not
    given (None) or in a shell completion (whose values nobody reads); this builds typer's own
    converter only for a value that will be used, so ``smds --help``, ``smds COMMAND --help``
    and TAB completion stay quick (tests/cli/test_startup.py)."""

    def __init__(self) -> None:
        self.built = None

    def coerce(self, value, param, ctx):
        if value is None:  # as typer's RuntimeParam.coerce does, without building anything
            return () if param.multiple or param.nargs == -1 else None
        if ctx.resilient_parsing:  # completing: the command does not run
            return value
        if self.built is None:
            from typer._coercion import build_runtime_param

            self.built = build_runtime_param(param.type_descriptor)
        return self.built.coerce(value, param=param, ctx=ctx)


def defer_coercion(command, ctx) -> None:
    """Give each typer parameter of ``command`` a :class:`DeferredCoercion` (typer's own
    converters are built lazily into ``_runtime_param``; a typer without it is left as it is)."""
    for param in command.get_params(ctx):
        if getattr(param, "_runtime_param", False) is None:
            param._runtime_param = DeferredCoercion()


class Group(TyperGroup):
    """The ``smds`` and ``smds fis`` groups, with converters built when needed."""

    def parse_args(self, ctx, args: list[str]) -> list[str]:
        defer_coercion(self, ctx)
        return super().parse_args(ctx, args)


app = typer.Typer(
    cls=Group,
    name="smds",
    help="Fuzzy safety-margin derivation for grip-force control (Islek & Ozdemir): analyse human "
    "grip-lift trials, build and run the SMDS, compare it with people.",
    no_args_is_help=True,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)
fis_app = typer.Typer(
    cls=Group,
    help="Show, convert, evaluate and export fuzzy system files (.json or MATLAB .fis).",
    short_help="Show, convert, evaluate and export fuzzy system files.",
    no_args_is_help=True,
    rich_markup_mode=None,
)
app.add_typer(fis_app, name="fis")


class Command(TyperCommand):
    """A command whose usage line names its arguments plainly (``TRIAL_SET``, not typer's
    ``{TRIAL_SET}``), as man pages and other tools do, with converters built when needed."""

    def parse_args(self, ctx, args: list[str]) -> list[str]:
        defer_coercion(self, ctx)
        return super().parse_args(ctx, args)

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


def in_options(text: str, words: dict[str, str]) -> str:
    """``text`` (a library message or note) with each of ``words``' phrases, the library's names
    for its settings, replaced by the command's options that set them."""
    for phrase, options in words.items():
        text = text.replace(phrase, options)
    return text


@contextlib.contextmanager
def options_for(words: dict[str, str]):
    """Re-raise a library error that begins with one of ``words``' phrases (same class, one line)
    beginning with the command's options instead: the library speaks of its settings
    (``bootstrap > 0``), a user typed flags (``--bootstrap N``)."""
    try:
        yield
    except SmdsError as error:
        text = str(error)
        for phrase, options in words.items():
            if text.startswith(phrase):
                raise type(error)(options + text[len(phrase) :]) from None
        raise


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
