"""What the command line shows and writes: its choices, consoles, tables and progress bar.

Part of the CLI package, the only place rich is imported; the library never prints."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from smds_cli.cli.choices import (  # noqa: F401 (the commands' choices, imported from here)
    GripChoice,
    OlPolicy,
    OutputFormat,
    PlotKind,
    SimulationMode,
    WeightSource,
    choices,
)
from smds_cli.errors import InputDataError

if TYPE_CHECKING:  # pandas and rich load when a command runs, not for --help (cli/choices.py)
    import pandas as pd
    from rich.console import Console


class _Consoles:
    """Consoles made when used, so that they write to the sys.stdout / sys.stderr of the moment;
    piped output is as wide as ``COLUMNS`` says, or a wide page when it says nothing."""

    @property
    def out(self) -> Console:
        from rich.console import Console

        from smds_cli.cli.terminal import page_width

        return Console(highlight=False, width=None if sys.stdout.isatty() else page_width() or 160)

    @property
    def err(self) -> Console:
        from rich.console import Console

        return Console(stderr=True, highlight=False, soft_wrap=True)


consoles = _Consoles()


def parse_numbers(text: str | None, option: str, default: tuple[float, ...]) -> tuple[float, ...]:
    """A comma-separated list of numbers from an option, or the default."""
    if text is None:
        return default
    values = []
    for token in text.replace(";", ",").split(","):
        token = token.strip()
        try:
            values.append(float(token))
        except ValueError:
            raise InputDataError(f"{option}: expected comma-separated numbers, but got {token!r}") from None
    return tuple(values)


def refuse_other_mode_options(mode: str, options_by_mode: dict[str, dict[str, object]]) -> None:
    """A usage error (exit code 2) for an option given that only another mode uses: an option
    silently ignored would let a user believe it took effect."""
    for other, options in options_by_mode.items():
        given = [name for name, value in options.items() if value is not None]
        if other != mode and given:
            raise typer.BadParameter(f"applies to --mode {other}, not --mode {mode}", param_hint=given[0])


def print_table(table: pd.DataFrame, title: str | None = None) -> None:
    """A displayed (string) table on the terminal, fitted to its width (cli/terminal.py)."""
    from smds_cli.cli.terminal import print_table as fitted

    fitted(table, title, consoles.out)


SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".md": "markdown", ".tex": "latex"}


def inputs(*paths: object) -> list[Path]:
    """The command's inputs that are files or folders (a preset name such as ``paper`` is not),
    and the shipped data, none of which an output may write over."""
    from smds_cli.datasets import datasets_dir

    found = [Path(str(p)) for p in paths if p is not None and Path(str(p)).exists()]
    return [*found, datasets_dir()]


def emit(
    tidy: pd.DataFrame | dict,
    layouts: list[tuple[str, pd.DataFrame]],
    fmt: OutputFormat,
    out: Path | None,
    protected: Sequence[Path] = (),
) -> None:
    """Write the machine table (csv/json) or the people layouts (table/markdown/latex) to the
    terminal or to ``out``, never over one of the ``protected`` inputs. With ``--out`` and no
    ``--format``, the file's suffix chooses (.csv, .json, .md, .tex; otherwise Markdown)."""
    from smds_cli.files import write_text_atomic

    if fmt is OutputFormat.table and out is None:
        for title, layout in layouts:
            print_table(layout, title)
        return
    text = output_text(tidy, layouts, fmt, out)
    if out is None:
        sys.stdout.write(text)
    else:
        write_text_atomic(out, text, protected)
        consoles.err.print(f"wrote {out}", markup=False)


def output_text(
    tidy: pd.DataFrame | dict, layouts: list[tuple[str, pd.DataFrame]], fmt: OutputFormat, out: Path | None
) -> str:
    """What :func:`emit` writes for a format other than the terminal's (table with ``--out``:
    the suffix's format)."""
    import pandas as pd

    from smds_cli.output.tables import render, to_csv, to_json

    if fmt is OutputFormat.table:
        fmt = OutputFormat(SUFFIX_FORMATS.get(out.suffix.lower(), "markdown") if out is not None else "markdown")
    if fmt is OutputFormat.csv:
        # A result of several tables gives its first as CSV (the others need JSON).
        return to_csv(
            tidy if isinstance(tidy, pd.DataFrame) else next(v for v in tidy.values() if isinstance(v, pd.DataFrame))
        )
    if fmt is OutputFormat.json:
        return to_json(tidy)
    return "\n".join(render(layout, fmt.value, title, layout) for title, layout in layouts)


@contextlib.contextmanager
def progress_bar(description: str):
    """A rich progress bar on stderr; yields a callback(done, total) for the library. Off a
    terminal (a log file, CI) nothing is drawn, so stderr holds only messages."""
    console = consoles.err
    if not console.is_terminal:
        yield lambda done, total: None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as progress:
        task = progress.add_task(description, total=None)

        def update(done: int, total: int) -> None:
            progress.update(task, completed=done, total=total)

        yield update
