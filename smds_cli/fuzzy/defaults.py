"""The engine's named choices, defined once in plain Python: the library and the command line
import them from here (the command line without loading numpy)."""

from __future__ import annotations

from typing import Literal

ExportKind = Literal["c", "lut"]
OutOfRangePolicy = Literal["matlab", "clip", "nan", "error"]
