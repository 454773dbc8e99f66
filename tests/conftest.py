"""Shared fixtures: the paper's SMDS and its tables; the hypothesis profile; matplotlib's Agg backend."""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
import pytest
from hypothesis import settings

from smds_cli import load_fis
from smds_cli.datasets import dataset_path
from smds_cli.fuzzy.system import FuzzySystem

matplotlib.use("Agg")
# No per-example deadline: CI machines vary in speed, and the laws tested do not depend on it.
settings.register_profile("smds", deadline=None)
settings.load_profile("smds")

PAPER_WEIGHTS = [300, 500, 700, 900]
PAPER_COFS = [0.75, 0.55, 0.28, 0.14, 0.07]


@pytest.fixture(scope="session")
def paper_system() -> FuzzySystem:
    return load_fis("paper")


@pytest.fixture(scope="session")
def paper_lift_table() -> pd.DataFrame:
    """Tables 7 and 8 as printed."""
    return pd.read_csv(dataset_path("paper", "table7_8_lift.csv"), comment="#")


@pytest.fixture(scope="session")
def table1_margins() -> np.ndarray:
    return pd.read_csv(dataset_path("paper", "table1_margins.csv"), comment="#")["sm_gf"].to_numpy(float)


@pytest.fixture(scope="session")
def demo_set_analysis():
    """The shipped demo trial set analysed with the defaults, once per session (read only)."""
    from smds_cli.trials.analysis import analyse_trial_set

    return analyse_trial_set(dataset_path("demo"))
