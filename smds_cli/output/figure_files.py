"""How a figure becomes a file: its format (PNG, SVG or PDF), resolution and size. SVG keeps its
text as ``<text>`` elements (``svg.fonttype: none``) so that a journal's editor can change a
label, and no file carries the date or the software's version, so the same figure writes the
same bytes."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, get_args

from smds_cli.errors import InputDataError

FigureFormat = Literal["png", "svg", "pdf"]
FIGURE_FORMATS: tuple[str, ...] = get_args(FigureFormat)
DEFAULT_DPI = 110
MAX_SIDE_PX = 20_000  # a side of a raster image; more is a typo, and its memory a hazard
MAX_SIDE_IN = 100.0
MIN_DPI, MAX_DPI = 10, 2400


@dataclass(frozen=True, kw_only=True)
class FigureLook:
    """How figures are written: ``dpi`` (raster resolution; an SVG's or PDF's images too), and
    ``size_in`` (width, height in inches), None to keep each figure's own."""

    dpi: int = DEFAULT_DPI
    size_in: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not MIN_DPI <= self.dpi <= MAX_DPI:
            raise InputDataError(f"dpi: expected a whole number from {MIN_DPI} to {MAX_DPI}, but got {self.dpi}")
        if self.size_in is not None:
            width, height = self.size_in
            if not all(math.isfinite(v) and 0.5 <= v <= MAX_SIDE_IN for v in (width, height)):
                raise InputDataError(
                    f"size: expected a width and a height from 0.5 to {MAX_SIDE_IN:g} inches, but got {width:g}, "
                    f"{height:g}"
                )
            if max(width, height) * self.dpi > MAX_SIDE_PX:
                raise InputDataError(
                    f"size: {width:g} x {height:g} in at {self.dpi} dpi is more than {MAX_SIDE_PX} pixels a side"
                )


DEFAULT_LOOK = FigureLook()


def figure_path(path: Path, file_format: str | None = None) -> Path:
    """A figure's file name, checked before any work: its suffix names the format (.png, .svg or
    .pdf); with ``file_format`` a name without a suffix gets that one, and another suffix is an error."""
    suffix = path.suffix.lower().lstrip(".")
    if file_format is not None and file_format not in FIGURE_FORMATS:
        raise InputDataError(f"format: expected one of {', '.join(FIGURE_FORMATS)}, but got {file_format!r}")
    if file_format is not None and suffix == "":
        return path.with_name(f"{path.name}.{file_format}")
    if suffix not in FIGURE_FORMATS:
        raise InputDataError(f"{path}: expected a .png, .svg or .pdf file name")
    if file_format is not None and suffix != file_format:
        raise InputDataError(f"{path}: the name says {suffix}, but the format asked for is {file_format}")
    return path


def write_figure(figure, target, file_format: str, look: FigureLook = DEFAULT_LOOK) -> None:
    """Write ``figure`` to ``target`` (a path or a binary file) as ``file_format``; the figure
    takes ``look.size_in`` first when given (its layout is redone at that size)."""
    from matplotlib import rc_context  # here, not at the top: the CLI reads this module's names at start-up

    if look.size_in is not None:
        figure.set_size_inches(*look.size_in)
    metadata = {"Software": None} if file_format == "png" else {"Creator": None, "Date": None}
    if file_format == "pdf":
        metadata = {"Creator": None, "Producer": None, "CreationDate": None}
    with rc_context({"svg.fonttype": "none", "svg.hashsalt": "smds", "pdf.fonttype": 42}):
        figure.savefig(target, format=file_format, dpi=look.dpi, metadata=metadata)
