"""The text of a fuzzy-system file: regular files only (a FIFO or a device would block or
never end), UTF-8 with or without a byte-order mark, every failure one FisFormatError line."""

from __future__ import annotations

import os
from pathlib import Path

from smds_cli.errors import FisFormatError
from smds_cli.user_tables import check_regular_file

MAX_BYTES = 50_000_000  # far past any fuzzy system; a larger file is not one


def read_system_text(path: str | os.PathLike) -> str:
    """The file's text, or a :class:`FisFormatError` saying why it cannot be read."""
    size = check_regular_file(path, FisFormatError).stat().st_size
    if size > MAX_BYTES:
        raise FisFormatError(f"{path}: {size:,} bytes is too large for a fuzzy system file")
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise FisFormatError(f"{path}: cannot read ({error.strerror})") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        raise FisFormatError(f"{path}: line {line}: not UTF-8 text (byte {data[error.start]:#04x})") from None
