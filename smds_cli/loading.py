"""Finding and loading fuzzy systems by preset name or file path, and the shipped datasets."""

from __future__ import annotations

import os
from pathlib import Path

from smds_cli.errors import FisFormatError, SmdsError
from smds_cli.fis_file import read_fis, write_fis
from smds_cli.json_file import read_json, write_json
from smds_cli.system import FuzzySystem

PRESETS: dict[str, tuple[str, ...]] = {"paper": ("paper", "smds.json")}


def datasets_dir() -> Path:
    """The folder of shipped data: ``datasets/`` of the source tree (and of an editable
    install), installed beside the package as ``smds_cli/data`` otherwise."""
    package = Path(__file__).resolve().parent
    installed = package / "data"
    return installed if (installed / "paper").is_dir() else package.parent / "datasets"


def dataset_path(*parts: str) -> Path:
    """A shipped file, such as ``dataset_path("paper", "human_optimum.csv")``."""
    path = datasets_dir().joinpath(*parts)
    if not path.exists():
        raise SmdsError(f"shipped data file {'/'.join(parts)} is missing from {datasets_dir()}")
    return path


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
    if not path.is_file():
        raise FisFormatError(f"{text}: no such file")
    return read_json(path) if suffix == ".json" else read_fis(path)


def save_fis(system: FuzzySystem, path: str | os.PathLike) -> Path:
    """Write a system as smds JSON or MATLAB .fis, chosen by the file's suffix."""
    suffix = Path(path).suffix.lower()
    if suffix == ".json":
        return write_json(system, path)
    if suffix == ".fis":
        return write_fis(system, path)
    raise FisFormatError(f"{path}: expected a .json or .fis file name")
