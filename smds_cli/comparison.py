"""Human against SMDS at the human measurement points (Table 9, Figures 15-16)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from smds_cli.errors import InputDataError
from smds_cli.human_table import usable_points
from smds_cli.simulation import lift_margins
from smds_cli.system import FuzzySystem
from smds_cli.tables import display, displayed

POINT_COLUMNS = [
    "weight_gf",
    "cof",
    "human_sm_gf",
    "smds_sm_gf",
    "human_sm_pct",
    "smds_sm_pct",
    "error_gf",
    "error_pct_points",
]


@dataclass(frozen=True)
class Comparison:
    """Table 9 and its error figures.

    ``points`` has one row per compared point (columns POINT_COLUMNS, errors SMDS - human);
    ``left_out`` lists the points without a human margin (OL or insufficient); ``figures``
    holds mean and largest absolute error and RMSE in gf and in Sm% points, and the Sm%
    range of each side.
    """

    points: pd.DataFrame
    left_out: pd.DataFrame
    figures: dict[str, float]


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


def compare(system: FuzzySystem, human: pd.DataFrame) -> Comparison:
    """Evaluate the SMDS at every human point with a margin and set the two side by side.

    The SMDS sees each point as the lifting derivation does (Ft_s = W, Fn_s = W / 2 mu).
    """
    points = usable_points(human)
    if points.empty:
        raise InputDataError("human table: no point has a margin (all are OL or insufficient)")
    predicted = lift_margins(system, points["weight_gf"].to_numpy(float), points["cof"].to_numpy(float))
    result = pd.DataFrame(
        {
            "weight_gf": points["weight_gf"],
            "cof": points["cof"],
            "human_sm_gf": points["sm_gf"],
            "smds_sm_gf": predicted["sm_gf"].to_numpy(),
            "human_sm_pct": points["sm_pct"],
            "smds_sm_pct": predicted["sm_pct"].to_numpy(),
        }
    )
    result["error_gf"] = result["smds_sm_gf"] - result["human_sm_gf"]
    result["error_pct_points"] = result["smds_sm_pct"] - result["human_sm_pct"]
    left_out = human[human["status"] != "ok"][["weight_gf", "cof", "status"]].reset_index(drop=True)
    figures = error_figures(result["human_sm_gf"], result["smds_sm_gf"], result["human_sm_pct"], result["smds_sm_pct"])
    return Comparison(result[POINT_COLUMNS], left_out, figures)


def table9_layout(comparison: Comparison) -> pd.DataFrame:
    """Table 9: rows Human and SMDS for Sm and Sm%, one column per point (weight / CoF)."""
    points = comparison.points
    columns = [f"{display(w)} gf / {display(c, 2)}" for w, c in zip(points["weight_gf"], points["cof"])]
    rows = [
        ("Sm (gf)", "Human", "human_sm_gf"),
        ("Sm (gf)", "SMDS", "smds_sm_gf"),
        ("Sm (%)", "Human", "human_sm_pct"),
        ("Sm (%)", "SMDS", "smds_sm_pct"),
    ]
    data = [{"quantity": q, "source": s, **dict(zip(columns, (display(v) for v in points[c])))} for q, s, c in rows]
    return pd.DataFrame(data)


def figures_table(figures: dict[str, float]) -> pd.DataFrame:
    """The error figures as a two-column table, two decimals."""
    return pd.DataFrame(
        {
            "figure": list(figures),
            "value": [display(v, 2) if isinstance(v, float) else str(v) for v in figures.values()],
        }
    )


def points_layout(comparison: Comparison) -> pd.DataFrame:
    """Table 9 turned a quarter: one row per point, which fits a terminal."""
    return displayed(comparison.points.rename(columns={"error_pct_points": "error_pct"}), {"cof": 2})


def comparison_layouts(comparison: Comparison, wide: bool = True) -> list[tuple[str, pd.DataFrame]]:
    """Table 9 (the paper's wide layout, or one row per point), error figures, points left out."""
    table9 = table9_layout(comparison) if wide else points_layout(comparison)
    layouts = [
        ("Human against SMDS (Table 9)", table9),
        ("Error figures (SMDS - human)", figures_table(comparison.figures)),
    ]
    if not comparison.left_out.empty:
        layouts.append(("Points left out (no human margin)", displayed(comparison.left_out, {"cof": 2})))
    return layouts
