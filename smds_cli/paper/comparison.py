"""Human against SMDS at the human measurement points (Table 9, Figures 15-16)."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from smds_cli.control.lifting import lift_margins
from smds_cli.design.fit import prediction_figures
from smds_cli.errors import InputDataError
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.human_table import INTERVAL_COLUMNS, has_intervals, usable_points
from smds_cli.trials.margins import safety_margin_pct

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
# With a human table that carries 95 % intervals (smds analyze --bootstrap), in gf and in Sm%.
POINT_INTERVAL_COLUMNS = ["human_ci_low_gf", "human_ci_high_gf", "human_ci_low_pct", "human_ci_high_pct"]


@dataclass(frozen=True)
class Comparison:
    """Table 9 and its error figures.

    ``points`` has one row per compared point (columns POINT_COLUMNS, errors SMDS - human, and
    POINT_INTERVAL_COLUMNS when the human table has intervals); ``left_out`` lists the points
    without a human margin (OL or insufficient); ``figures`` holds the error figures of
    :func:`smds_cli.design.fit.error_figures`, the ones ``smds build-fis`` prints.
    """

    points: pd.DataFrame
    left_out: pd.DataFrame
    figures: dict[str, float]

    @property
    def has_intervals(self) -> bool:
        return "human_ci_low_gf" in self.points.columns


def compare(system: FuzzySystem, human: pd.DataFrame, output: str | None = None) -> Comparison:
    """Evaluate the SMDS at every human point with a margin and set the two side by side.

    The SMDS sees each point as the lifting derivation does (Ft_s = W, Fn_s = W / 2 mu); its
    margin is the output named ``output`` (default Sm_s, or its only output).
    """
    points = usable_points(human)
    if points.empty:
        raise InputDataError("human table: no point has a margin (all are OL or insufficient)")
    predicted = lift_margins(system, points["weight_gf"].to_numpy(float), points["cof"].to_numpy(float), output)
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
    columns = list(POINT_COLUMNS)
    if has_intervals(points):
        low, high = INTERVAL_COLUMNS
        result["human_ci_low_gf"], result["human_ci_high_gf"] = points[low], points[high]
        for bound in ("low", "high"):
            result[f"human_ci_{bound}_pct"] = safety_margin_pct(
                result[f"human_ci_{bound}_gf"], result["weight_gf"], result["cof"]
            )
        columns += POINT_INTERVAL_COLUMNS
    left_out = human[human["status"] != "ok"][["weight_gf", "cof", "status"]].reset_index(drop=True)
    return Comparison(result[columns], left_out, prediction_figures(points, predicted["sm_gf"].to_numpy()))
