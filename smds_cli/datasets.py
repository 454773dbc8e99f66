"""The shipped data: the paper's SMDS and tables (``datasets/paper``) and the demo trial set."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from smds_cli.errors import SmdsError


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


def table1_margins() -> pd.DataFrame:
    """Table 1: the 70 margins at 300 gf / 0.55 (columns ``subject, repetition, sm_gf``)."""
    return pd.read_csv(dataset_path("paper", "table1_margins.csv"), comment="#")
