"""Reading a trial set: the manifest ``trials.csv`` and the load-cell log of each trial.

A trial set is a folder with ``trials.csv`` (columns ``trial_id, subject, weight_gf, cof,
repetition, file`` in any order, others kept) and the logs it names. A log is a CSV with
``time_s``, ``grip_thumb_gf``, ``grip_index_gf`` and ``base_gf`` (any force may be in newtons
as ``_N``); leading ``#`` lines, a UTF-8 byte-order mark and CRLF line ends are accepted.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.errors import TrialSetError
from smds_cli.files import read_csv_table

MANIFEST_COLUMNS = ["trial_id", "subject", "weight_gf", "cof", "repetition", "file"]
FORCE_CHANNELS = ("grip_thumb", "grip_index", "base")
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


class TrialRejected(Exception):
    """A trial that cannot be analysed: ``status`` is a short word, ``reason`` a sentence."""

    def __init__(self, status: str, reason: str):
        super().__init__(reason)
        self.status = status
        self.reason = reason


def read_manifest(folder: str | os.PathLike) -> pd.DataFrame:
    """The checked manifest of a trial set; errors name the row (the header is row 1)."""
    folder = Path(folder)
    path = folder / "trials.csv"
    if not folder.is_dir():
        raise TrialSetError(f"{folder}: not a folder (expected a trial set holding trials.csv)")
    if not path.is_file():
        raise TrialSetError(f"{path}: no such file (a trial set needs trials.csv)")
    manifest = read_csv_table(path, TrialSetError, ("trial_id", "subject", "file", "weight_gf", "cof"))
    missing = [c for c in MANIFEST_COLUMNS if c not in manifest.columns]
    if missing:
        raise TrialSetError(f"{path}: missing column(s) {', '.join(missing)} (expected {', '.join(MANIFEST_COLUMNS)})")
    root = os.path.normpath(os.path.abspath(folder))
    for column in ("trial_id", "subject", "file", "weight_gf", "cof"):
        manifest[column] = manifest[column].fillna("").astype(str).str.strip()
    for index, row in manifest.iterrows():
        where = f"{path}: row {index + 2}"
        for column in ("weight_gf", "cof"):
            try:
                value = float(row[column])
            except ValueError:
                value = float("nan")
            if not np.isfinite(value) or value <= 0:
                raise TrialSetError(f"{where}, column {column}: expected a positive number, but got {row[column]!r}")
        if not row["trial_id"].strip():
            raise TrialSetError(f"{where}, column trial_id: empty")
        target = os.path.normpath(os.path.join(root, row["file"]))
        if not row["file"] or os.path.isabs(row["file"]) or not target.startswith(root + os.sep):
            raise TrialSetError(f"{where}, column file: {row['file']!r} leaves the trial set folder")
    duplicated = manifest["trial_id"].duplicated()
    if duplicated.any():
        index = int(np.flatnonzero(duplicated)[0])
        raise TrialSetError(f"{path}: row {index + 2}: duplicate trial_id {manifest['trial_id'].iloc[index]!r}")
    manifest["weight_gf"] = manifest["weight_gf"].astype(float)
    manifest["cof"] = manifest["cof"].astype(float)
    return manifest


def _force_column(columns: list[str], channel: str) -> tuple[str, float]:
    if f"{channel}_gf" in columns:
        return f"{channel}_gf", 1.0
    if f"{channel}_N" in columns:
        return f"{channel}_N", GF_PER_NEWTON
    raise TrialRejected("bad_columns", f"the log has no {channel}_gf (or {channel}_N) column")


def _after_comments(raw: bytes) -> bytes:
    """The file from its header on: a byte-order mark and leading '#' lines removed."""
    body = raw[3:] if raw.startswith(b"\xef\xbb\xbf") else raw
    while body.lstrip().startswith(b"#"):
        newline = body.find(b"\n")
        body = body[newline + 1 :] if newline >= 0 else b""
    return body.lstrip(b"\r\n")


def _numeric_columns(body: bytes, columns: list[str], names: list[str]) -> np.ndarray:
    """The named columns as floats; cells that are missing or not numbers become NaN."""
    wanted = [columns.index(name) for name in names]
    try:
        frame = pd.read_csv(io.BytesIO(body), usecols=wanted, dtype=np.float64, skipinitialspace=True)
    except ValueError:  # a non-numeric cell somewhere: parse as text, then coerce
        frame = pd.read_csv(io.BytesIO(body), usecols=wanted, dtype=str, skipinitialspace=True)
        frame = frame.apply(pd.to_numeric, errors="coerce")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        raise TrialRejected("unreadable", f"the log is not a readable CSV ({str(error).splitlines()[0]})") from None
    # usecols keeps the file's column order; put the columns in the order asked for.
    order = np.argsort(np.argsort(wanted))
    return frame.to_numpy(dtype=float)[:, order]


def read_log(path: str | os.PathLike) -> TrialLog:
    """Read one log; raises :class:`TrialRejected` with the reason when it cannot be used.

    Rows with a missing or non-numeric value are dropped and counted; more than 1 % of them
    rejects the trial, as does time that does not strictly increase.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise TrialRejected("missing", f"the log file {path.name} does not exist") from None
    except OSError as error:
        raise TrialRejected("missing", f"the log file {path.name} cannot be read ({error.strerror})") from None
    if not raw.strip():
        raise TrialRejected("empty", f"the log file {path.name} is empty")
    body = _after_comments(raw)
    header = body.split(b"\n", 1)[0].decode("utf-8", errors="replace").strip().split(",")
    columns = [c.strip() for c in header]
    if "time_s" not in columns:
        raise TrialRejected("bad_columns", "the log has no time_s column")
    sources = [_force_column(columns, channel) for channel in FORCE_CHANNELS]
    names = ["time_s"] + [name for name, _ in sources]
    data = _numeric_columns(body, columns, names)
    if data.shape[0] == 0:
        raise TrialRejected("empty", "the log has a header but no samples")
    good = np.isfinite(data).all(axis=1)
    dropped = int(data.shape[0] - good.sum())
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
    scale = [factor for _, factor in sources]
    return TrialLog(time_s, data[:, 1] * scale[0], data[:, 2] * scale[1], data[:, 3] * scale[2], dropped)
