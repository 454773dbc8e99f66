"""How close a system's margins come to the human ones: the one definition of the error figures
that ``smds build-fis``, ``smds compare`` and the report share (SMDS - human, Table 9).

The SMDS sees each human point as the lifting derivation does (Ft_s = W, Fn_s = W / 2 mu, eq. 6)
and its Sm% is eq. 7 on its own Sm (Table 8). The human Sm% is the table's ``sm_pct`` column:
Table 4 as printed for the paper's table (three of its cells do not follow from Table 3 by
eq. 7; the published values are kept), eq. 7 on each optimum in tables ``smds analyze`` writes.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_inputs
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.margins import safety_margin_pct, slip_grip_force_gf


def error_figures(human_gf, smds_gf, human_pct, smds_pct) -> dict[str, float]:
    """Mean and largest absolute error and RMSE, in gf and in points of Sm%, and Sm% ranges."""
    error_gf = np.asarray(smds_gf) - np.asarray(human_gf)
    error_pct = np.asarray(smds_pct) - np.asarray(human_pct)
    return {
        "n_points": int(error_gf.size),
        "mean_abs_error_gf": float(np.mean(np.abs(error_gf))),
        "max_abs_error_gf": float(np.max(np.abs(error_gf))),
        "rmse_gf": float(np.sqrt(np.mean(error_gf**2))),
        "mean_abs_error_pct_points": float(np.mean(np.abs(error_pct))),
        "max_abs_error_pct_points": float(np.max(np.abs(error_pct))),
        "rmse_pct_points": float(np.sqrt(np.mean(error_pct**2))),
        "human_sm_pct_min": float(np.min(human_pct)),
        "human_sm_pct_max": float(np.max(human_pct)),
        "smds_sm_pct_min": float(np.min(smds_pct)),
        "smds_sm_pct_max": float(np.max(smds_pct)),
    }


def predict_margins(system: FuzzySystem, points: pd.DataFrame, output: str | None = None) -> np.ndarray:
    """The system's Sm at each point (weight_gf, cof) lifted at its slip point (eq. 6); inputs
    and the margin output (``output``, default Sm_s or the only one) matched by name."""
    weights = points["weight_gf"].to_numpy(float)
    inputs = slip_point_inputs(system, weights, slip_grip_force_gf(weights, points["cof"].to_numpy(float)))
    return system.evaluate(inputs)[:, margin_output_index(system, output)]


def prediction_figures(points: pd.DataFrame, predicted_gf: np.ndarray) -> dict[str, float]:
    """Error figures of predicted margins at the human points (module docstring for Sm%)."""
    predicted = np.asarray(predicted_gf, dtype=float)
    smds_pct = safety_margin_pct(predicted, points["weight_gf"].to_numpy(float), points["cof"].to_numpy(float))
    return error_figures(points["sm_gf"], predicted, points["sm_pct"], smds_pct)


def fit_figures(system: FuzzySystem, points: pd.DataFrame, output: str | None = None) -> dict[str, float]:
    """Error figures of a system against the human points (SMDS - human)."""
    return prediction_figures(points, predict_margins(system, points, output))
