"""Finding and loading fuzzy systems by preset name (``paper``) or file path."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from smds_cli.datasets import dataset_path
from smds_cli.errors import FisFormatError
from smds_cli.fuzzy.fis_file import read_fis, write_fis
from smds_cli.fuzzy.json_file import read_json, write_json
from smds_cli.fuzzy.system import FuzzySystem

PRESETS: dict[str, tuple[str, ...]] = {"paper": ("paper", "smds.json")}


def load_fis(name_or_path: str | os.PathLike) -> FuzzySystem:
    """A fuzzy system from a preset name (``paper``) or a ``.json`` / ``.fis`` file."""
    text = str(name_or_path)
    if text in PRESETS:
        return read_json(dataset_path(*PRESETS[text]))
    path = Path(text)
    suffix = path.suffix.lower()
    if suffix not in (".json", ".fis"):
        presets = ", ".join(PRESETS)
        raise FisFormatError(f"unknown fuzzy system {text!r}: expected a preset ({presets}) or a .json or .fis file")
    if not path.exists():
        raise FisFormatError(f"{text}: no such file")
    return read_json(path) if suffix == ".json" else read_fis(path)


def save_fis(system: FuzzySystem, path: str | os.PathLike, protected: Iterable[Path] = ()) -> Path:
    """Write a system as smds JSON or MATLAB .fis, chosen by the file's suffix, never over a
    ``protected`` input."""
    suffix = Path(path).suffix.lower()
    if suffix == ".json":
        return write_json(system, path, protected)
    if suffix == ".fis":
        return write_fis(system, path, protected)
    raise FisFormatError(f"{path}: expected a .json or .fis file name")
