"""The figure kinds `smds plot` draws, in plain Python, so the command line shows them without loading matplotlib."""

from __future__ import annotations

from typing import Literal

PlotKind = Literal["memberships", "surface", "heatmap", "loop", "comparison", "trial", "margins", "benchmark"]
