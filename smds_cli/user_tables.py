"""Files in: the one reader of users' CSV tables (manifests, human tables, inputs to evaluate,
saved episodes) and the check that a path to be read is a regular file.
"""

from __future__ import annotations

import csv
import os
import stat
import warnings
from pathlib import Path

import pandas as pd

from smds_cli.errors import SmdsError


def check_regular_file(path: str | os.PathLike, error: type[SmdsError], what: str = "file") -> Path:
    """``path`` if it is an existing regular file (not a folder, FIFO or device, which could
    block or mislead a reader), else one ``error`` line saying what it is."""
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except OSError as problem:
        raise error(f"{path}: cannot read ({problem.strerror or problem})") from None
    if stat.S_ISDIR(mode):
        raise error(f"{path}: expected a {what}, but it is a folder")
    if not stat.S_ISREG(mode):
        raise error(f"{path}: expected a regular {what}, but it is a FIFO, socket or device")
    return path


def read_csv_table(
    path: str | os.PathLike, error: type[SmdsError], text_columns: tuple[str, ...] = (), lenient: bool = False
) -> pd.DataFrame:
    """A user's CSV table ('#' comments, BOM and padding allowed; empty cells missing), or one
    ``error`` line naming the file when it is absent or not a CSV. ``text_columns`` stay text.
    A row with a value past the header's fields is an error, or with ``lenient`` noted in
    ``table.attrs["extra_fields"]`` (row index: (line, what is wrong)) for the caller to reject
    alone."""
    check_regular_file(path, error)
    options = {"dtype": {name: str for name in text_columns}}
    try:
        try:
            table = _read_table(path, options)
            extra = {}
        except _ExtraFields:  # a row longer than the header: read the header's fields, then say which
            header = _header_fields(path)
            table = _read_table(path, {**options, "usecols": range(len(header))}, header)
            extra = _extra_fields(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as problem:
        raise error(f"{path}: not a readable CSV table ({str(problem).splitlines()[0]})") from None
    except OSError as problem:
        raise error(f"{path}: cannot read ({problem.strerror or problem})") from None
    if extra and not lenient:
        line, problem = next(iter(extra.values()))
        raise error(f"{path}: line {line} has {problem}")
    table.columns = [str(c).strip() for c in table.columns]
    table.attrs["extra_fields"] = extra
    return table


class _ExtraFields(Exception):
    """A row has more fields than the header (pandas warns, or refuses the whole file)."""


def _read_table(path, options: dict, header: list[str] | None = None) -> pd.DataFrame:
    # index_col=False: a longer row never turns the first column into an index.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", pd.errors.ParserWarning)
        try:
            table = pd.read_csv(
                path,
                comment="#",
                skipinitialspace=True,
                encoding="utf-8-sig",
                keep_default_na=False,
                na_values=[""],
                index_col=False,
                **options,
            )
        except pd.errors.ParserError as problem:
            if header is None and "Expected" in str(problem) and "fields" in str(problem):
                raise _ExtraFields from None
            raise
    if header is None and any(issubclass(w.category, pd.errors.ParserWarning) for w in caught):
        raise _ExtraFields
    return table


def _header_fields(path) -> list[str]:
    with open(path, encoding="utf-8-sig", newline="", errors="replace") as file:
        for line in file:
            if line.strip() and not line.lstrip().startswith("#"):
                return next(csv.reader([line]), [])
    return []


def _extra_fields(path: str | os.PathLike) -> dict[int, tuple[int, str]]:
    """The rows (index among the data rows) whose fields past the header's hold a value: the
    file's line and what is wrong; empty extra fields, as a trailing comma leaves, pass."""
    found = {}
    with open(path, encoding="utf-8-sig", newline="", errors="replace") as file:
        lines = [
            (n, line) for n, line in enumerate(file, start=1) if line.strip() and not line.lstrip().startswith("#")
        ]
    header = next(csv.reader([lines[0][1]])) if lines else []
    for row, (number, line) in enumerate(lines[1:]):
        fields = next(csv.reader([line]), [])
        values = [field.strip() for field in fields[len(header) :] if field.strip()]
        if values:
            found[row] = (
                number,
                f"{len(fields)} fields, more than the header's {len(header)} (extra value {values[0]!r})",
            )
    return found
