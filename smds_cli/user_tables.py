"""Files in: the one reader of users' CSV tables (manifests, human tables, inputs to evaluate,
saved episodes) and the check that a path to be read is a regular file.
"""

from __future__ import annotations

import csv
import io
import os
import re
import stat
import warnings
from pathlib import Path

import pandas as pd

from smds_cli.errors import SmdsError

MAX_TABLE_BYTES = 2**30  # a user's table is read whole: past this, one line instead of running out of memory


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
    """A user's CSV table, or one ``error`` line naming the file when it is absent, too large
    (``MAX_TABLE_BYTES``) or not a CSV. A line that starts with '#' is a comment ('#' elsewhere is
    text: ``P#1`` is a subject); a BOM and padding are allowed; empty cells are missing;
    ``text_columns`` stay text; a column named twice is an error. A row with a value past the
    header's fields is an error, or with ``lenient`` noted in ``table.attrs["extra_fields"]``
    (row index: (line, what is wrong)) for the caller to reject alone."""
    path = check_regular_file(path, error)
    options = {"dtype": {name: str for name in text_columns}}
    try:
        size = path.stat().st_size
        if size > MAX_TABLE_BYTES:
            raise error(
                f"{path}: holds {size / 2**20:.3g} MiB, more than a table may ({MAX_TABLE_BYTES / 2**20:.3g} MiB)"
            )
        text = _without_comments(path.read_bytes())
        header = _header_fields(text)
        _check_unique(header, path, error)
        try:
            table = _read_table(text, options)
            extra = {}
        except _ExtraFields:  # a row longer than the header: read the header's fields, then say which
            table = _read_table(text, {**options, "usecols": range(len(header))}, header)
            extra = _extra_fields(text, header)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError, csv.Error) as problem:
        raise error(f"{path}: not a readable CSV table ({first_line(problem)})") from None
    except OSError as problem:
        raise error(f"{path}: cannot read ({problem.strerror or problem})") from None
    if extra and not lenient:
        line, what = next(iter(extra.values()))
        raise error(f"{path}: line {line} has {what}")
    table.columns = [str(c).strip() for c in table.columns]
    table.attrs["extra_fields"] = extra
    return table


_COMMENT = re.compile(r"^[ \t]*#[^\r\n]*", re.MULTILINE)


def _without_comments(raw: bytes) -> bytes:
    """The table (UTF-8, a BOM dropped) with its comment lines blanked: a line whose first
    non-blank character is '#'. A quoted cell may span lines; a '#' line inside one is kept (the
    slow path, only for tables that hold both a quote and a '#')."""
    raw = raw[3:] if raw.startswith(b"\xef\xbb\xbf") else raw
    if b"#" not in raw:
        return raw
    text = raw.decode("utf-8")
    if '"' not in text:
        return _COMMENT.sub("", text).encode("utf-8")
    return "".join(line for _, line in _lines(text)).encode("utf-8")


def _lines(text: str) -> list[tuple[int, str]]:
    """The table's lines (number, text) that are not comments or blank, outside quoted cells.
    Lines end at '\n', '\r' or '\r\n', as the CSV parser's do."""
    kept, quoted = [], False
    for number, line in enumerate(io.StringIO(text, newline=""), start=1):
        if not quoted and (not line.strip() or line.lstrip().startswith("#")):
            continue
        kept.append((number, line))
        quoted ^= line.count('"') % 2 == 1
    return kept


def _check_unique(header: list[str], path: Path, error: type[SmdsError]) -> None:
    """A column named twice (empty names aside, as trailing commas leave) is ambiguous: refused."""
    seen: dict[str, int] = {}
    for position, name in enumerate((field.strip() for field in header), start=1):
        if name and name in seen:
            raise error(
                f"{path}: column {name!r} appears twice (columns {seen[name]} and {position}): which one is meant?"
            )
        seen.setdefault(name, position)


def first_line(problem: Exception) -> str:
    """A parser's message cut to its first line and 200 characters (or the exception's name)."""
    return (str(problem).splitlines() or [type(problem).__name__])[0][:200]


class _ExtraFields(Exception):
    """A row has more fields than the header (pandas warns, or refuses the whole file)."""


def _read_table(text: bytes, options: dict, header: list[str] | None = None) -> pd.DataFrame:
    # index_col=False: a longer row never turns the first column into an index.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", pd.errors.ParserWarning)
        try:
            table = pd.read_csv(
                io.BytesIO(text),
                encoding="utf-8",
                skipinitialspace=True,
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


def _header_fields(text: bytes) -> list[str]:
    """The first line's fields, read as CSV (its comments already blanked)."""
    for line in io.BytesIO(text):
        line = line.split(b"\r")[0]  # '\r\n' or a lone '\r' ends a line too
        if line.strip():
            return next(csv.reader([line.decode("utf-8", errors="replace")]), [])
    return []


def _extra_fields(text: bytes, header: list[str]) -> dict[int, tuple[int, str]]:
    """The rows (index among the data rows) whose fields past the header's hold a value: the
    file's line and what is wrong; empty extra fields, as a trailing comma leaves, pass."""
    found = {}
    for row, (number, line) in enumerate(_lines(text.decode("utf-8", errors="replace"))[1:]):
        fields = next(csv.reader([line]), [])
        values = [field.strip() for field in fields[len(header) :] if field.strip()]
        if values:
            found[row] = (
                number,
                f"{len(fields)} fields, more than the header's {len(header)} (extra value {values[0]!r})",
            )
    return found
