"""``smds fis export``: a system written as a C99 file pair, its own evaluator or a lookup
table (:mod:`smds_cli.fuzzy.c_export`, :mod:`smds_cli.fuzzy.lookup_table`)."""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from smds_cli.errors import OutputError, SystemDefinitionError
from smds_cli.files import check_output_file, check_output_folder, write_texts_together
from smds_cli.fuzzy.c_export import c_files
from smds_cli.fuzzy.c_lookup_table import lut_c_files
from smds_cli.fuzzy.c_source import REALS
from smds_cli.fuzzy.defaults import ExportKind
from smds_cli.fuzzy.lookup_table import LookupTable, Progress, build_lookup_table
from smds_cli.fuzzy.system import FuzzySystem

EXPORT_KINDS: tuple[str, ...] = ("c", "lut")


@dataclass(frozen=True)
class Export:
    """The files written and, for a lookup table, the table (its grid, bound and error)."""

    paths: tuple[Path, Path]
    table: LookupTable | None = None


def export_paths(source: str | os.PathLike, protected: Iterable[Path] = (), option: str = "") -> tuple[Path, Path]:
    """The .c file and the .h beside it, both checked before anything is computed: never an
    input, nor a new file inside an input folder or the shipped data (``option`` names the
    output in the error)."""
    source_path = Path(source)
    name = f"{option} {source_path}" if option else str(source_path)
    if source_path.suffix != ".c":
        raise OutputError(f"{name}: expected a .c file name (the .h is written beside it)")
    if any(c in source_path.name for c in '"\\') or not source_path.name.isprintable():
        raise OutputError(f"{name}: a C file name cannot hold quotes, backslashes or control characters")
    header = source_path.with_suffix(".h")
    protected = list(protected)
    for path in (source_path, header):
        check_output_file(path, protected, option=option)
    check_output_folder(source_path.parent, protected)
    return source_path, header


def export_system(
    system: FuzzySystem,
    source: str | os.PathLike,
    kind: ExportKind = "c",
    real: str = "double",
    max_error: float | None = None,
    protected: Iterable[Path] = (),
    progress: Progress = None,
    option: str = "",
) -> Export:
    """Write ``system`` as ``source`` (.c) and the .h beside it: both or neither (``option``
    names the output in errors)."""
    if kind not in EXPORT_KINDS or real not in REALS:
        raise SystemDefinitionError(f"expected an export to c or lut in double or float, but got {kind!r}, {real!r}")
    if max_error is not None and kind != "lut":
        raise SystemDefinitionError(f"an error bound applies to a lookup table only, not to an export to {kind!r}")
    protected = list(protected)
    source_path, header = export_paths(source, protected, option)
    table = None
    if kind == "lut":
        table = build_lookup_table(system, max_error, progress)
        texts = lut_c_files(system, table, header.name, real)
    else:
        texts = c_files(system, header.name, real)
    write_texts_together([(header, texts[0]), (source_path, texts[1])], protected)
    return Export((source_path, header), table)
