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
    """A fuzzy system from a preset name or a file.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A preset (``paper``: the paper's SMDS, Figures 7-9 and Table 5) or a path to an smds
        ``.json`` or a MATLAB ``.fis`` file.

    Returns
    -------
    FuzzySystem
        The system, checked whole (ranges, terms, rules, methods).

    Raises
    ------
    FisFormatError
        An unknown preset or suffix, a missing file, or a file that is not a valid system
        (the message names the file, section and key).

    Examples
    --------
    >>> smds = load_fis("paper")
    >>> round(float(smds.evaluate([[300.0, 400.0]])[0, 0]), 2)
    57.31
    """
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
    """Write a system as smds JSON or MATLAB ``.fis``, chosen by the file's suffix.

    Parameters
    ----------
    system : FuzzySystem
        The system to write.
    path : str or os.PathLike
        The target, ending in ``.json`` or ``.fis``; written whole or not at all (a temporary
        beside it, renamed), never inside smds's own package or shipped data.
    protected : iterable of Path, optional
        Inputs of the same run that must not be overwritten.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    FisFormatError
        Another suffix.
    OutputError
        A target that cannot or may not be written.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".json":
        return write_json(system, path, protected)
    if suffix == ".fis":
        return write_fis(system, path, protected)
    raise FisFormatError(f"{path}: expected a .json or .fis file name")
