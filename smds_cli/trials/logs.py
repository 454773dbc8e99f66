"""Reading one trial's load-cell log: the CSV log format of a trial set.

A log is a CSV with ``time_s``, ``grip_thumb_gf``, ``grip_index_gf`` and ``base_gf`` (any force
may be in newtons as ``_N``); leading ``#`` lines, a UTF-8 byte-order mark and CRLF line ends
are accepted. A reader for another log format returns the same :class:`TrialLog`.
"""

from __future__ import annotations

import io
import os
import stat
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.errors import TrialRejected

FORCE_CHANNELS = ("grip_thumb", "grip_index", "base")
EXPECTED_FORCES = tuple(f"{channel}_gf" for channel in FORCE_CHANNELS)
GF_PER_NEWTON = 101.9716
MAX_BAD_ROW_FRACTION = 0.01


@dataclass(frozen=True)
class TrialLog:
    """One trial's samples in gf, time in s, with the number of unreadable rows dropped."""

    time_s: np.ndarray
    grip_thumb_gf: np.ndarray
    grip_index_gf: np.ndarray
    base_gf: np.ndarray
    dropped_rows: int


def _force_column(columns: list[str], channel: str) -> tuple[str, float]:
    if f"{channel}_gf" in columns:
        return f"{channel}_gf", 1.0
    if f"{channel}_N" in columns:
        return f"{channel}_N", GF_PER_NEWTON
    raise TrialRejected(
        "bad_columns", f"the log has no {channel}_gf (or {channel}_N) column (its columns: {', '.join(columns)})"
    )


def _header_found(header: str) -> str:
    """What the header line says, and the likely cause when it is not comma-separated."""
    shown = header if len(header) <= 80 else header[:77] + "..."
    found = f"its header reads {shown!r}; expected comma-separated {', '.join(('time_s',) + EXPECTED_FORCES)}"
    for separator, name in ((";", "semicolons"), ("\t", "tabs")):
        if separator in header and "," not in header:
            return found + f" (this one is separated by {name})"
    return found


def _read_bytes(path: Path) -> bytes:
    """The log's bytes; only a regular file is opened (a FIFO or device could block forever)."""
    try:
        mode = path.stat().st_mode
        if not stat.S_ISREG(mode):
            kind = "a folder" if stat.S_ISDIR(mode) else "not a regular file (a FIFO, socket or device)"
            raise TrialRejected("unreadable", f"the log file {path.name} is {kind}")
        raw = path.read_bytes()
    except FileNotFoundError:
        raise TrialRejected("missing", f"the log file {path.name} does not exist") from None
    except OSError as error:
        raise TrialRejected("missing", f"the log file {path.name} cannot be read ({error.strerror})") from None
    if not raw.strip():
        raise TrialRejected("empty", f"the log file {path.name} is empty")
    return raw


def _after_comments(raw: bytes) -> bytes:
    """The file from its header on: a byte-order mark and leading '#' lines removed."""
    body = raw[3:] if raw.startswith(b"\xef\xbb\xbf") else raw
    while body.lstrip().startswith(b"#"):
        newline = body.find(b"\n")
        body = body[newline + 1 :] if newline >= 0 else b""
    return body.lstrip(b"\r\n")


def _parse(body: bytes, wanted: list[int], n_columns: int, dtype) -> pd.DataFrame:
    # Bytes that are not UTF-8 become U+FFFD, so such a cell is non-numeric (its row is dropped
    # and counted) instead of losing the whole log. Spaces around numbers need no option (the
    # parser's float conversion skips them); picking columns costs a fifth of the parse, so it
    # is asked for only when the log has columns beyond the four. low_memory=False parses the
    # log in one piece (a tenth faster on logs of a few thousand rows; the dtype is given).
    # index_col=False: a row with more fields than the header (a trailing comma, as some
    # exporters write) keeps its first fields instead of turning the first column into an index;
    # pandas warns about the extra fields, which carry nothing the log format defines.
    options = {"encoding_errors": "replace", "index_col": False, "low_memory": False}
    if wanted != list(range(n_columns)):
        options["usecols"] = wanted
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pd.errors.ParserWarning)
        return pd.read_csv(io.BytesIO(body), dtype=dtype, **options)


def _numeric_columns(body: bytes, columns: list[str], names: list[str]) -> np.ndarray:
    """The named columns as floats; cells that are missing or not numbers become NaN."""
    wanted = [columns.index(name) for name in names]
    try:
        try:
            frame = _parse(body, wanted, len(columns), np.float64)
        except ValueError as error:  # a non-numeric cell somewhere: parse as text, then coerce
            if isinstance(error, (pd.errors.ParserError, pd.errors.EmptyDataError)):
                raise
            frame = _parse(body, wanted, len(columns), str).apply(pd.to_numeric, errors="coerce")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError) as error:
        raise TrialRejected("unreadable", f"the log is not a readable CSV ({str(error).splitlines()[0]})") from None
    # usecols keeps the file's column order; put the columns in the order asked for.
    data = frame.to_numpy(dtype=float)
    return data if wanted == sorted(wanted) else data[:, np.argsort(np.argsort(wanted))]


def read_log(path: str | os.PathLike) -> TrialLog:
    """Read one log; raises :class:`TrialRejected` with the reason when it cannot be used.

    Rows with a missing or non-numeric value are dropped and counted; more than 1 % of them
    rejects the trial, as does time that does not strictly increase.
    """
    raw = _read_bytes(Path(path))
    body = _after_comments(raw)
    header = body.split(b"\n", 1)[0].decode("utf-8", errors="replace").strip()
    columns = [c.strip() for c in header.split(",")]
    if "time_s" not in columns:
        raise TrialRejected("bad_columns", f"the log has no time_s column ({_header_found(header)})")
    sources = [_force_column(columns, channel) for channel in FORCE_CHANNELS]
    names = ["time_s"] + [name for name, _ in sources]
    data = _numeric_columns(body, columns, names)
    if data.shape[0] == 0:
        raise TrialRejected("empty", "the log has a header but no samples")
    # One sum is finite only if every value is (a sum that overflows takes the long way, as
    # does any NaN); a tenth of what the per-row check costs.
    with np.errstate(over="ignore", invalid="ignore"):  # inf - inf or an overflow: the long way
        total = np.add.reduce(data, axis=None)
    good = None if np.isfinite(total) else np.isfinite(data).all(axis=1)
    dropped = 0 if good is None else int(data.shape[0] - good.sum())
    if dropped > MAX_BAD_ROW_FRACTION * data.shape[0]:
        raise TrialRejected(
            "bad_rows",
            f"{dropped} of {data.shape[0]} rows have a missing or non-numeric value "
            f"(more than {MAX_BAD_ROW_FRACTION:.0%})",
        )
    data = data[good] if dropped else data
    time_s = data[:, 0]
    steps = np.diff(time_s)
    if steps.size and not (steps > 0).all():
        row = int(np.flatnonzero(steps <= 0)[0])
        raise TrialRejected(
            "bad_time", f"time_s does not strictly increase (at {time_s[row + 1]:g} s after {time_s[row]:g} s)"
        )
    time_s, *forces = data.T.copy()  # each channel contiguous
    for force, (_, factor) in zip(forces, sources):
        if factor != 1.0:
            force *= factor
    return TrialLog(time_s, *forces, dropped)
