"""The design's kinds of system and bounds, defined once in plain Python: the library and the
command line import them from here (the command line without loading numpy)."""

from __future__ import annotations

from typing import Literal

SystemKind = Literal["mamdani", "sugeno"]
MAX_BOOTSTRAP = 100_000  # resampled designs, one linear program each (1000 take about 10 s)
