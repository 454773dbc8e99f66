"""A trial set from an instrumented object goes through analyze, build-fis and compare as one
from the paper's base-cell rig does (issue 19: "alike")."""

import math

import pandas as pd
import pytest

from tests.demo_sets import formula_set, instrumented_set

# The paper's weight x CoF points whose slip grip W / (2 mu) stays under 2200 gf (the grip cells
# read to 3100 gf): 15 points, one formula trial each, thumb and index 8 and 6 gf + 10 % of the
# slip grip above it at lift-off.
POINTS = [(w, c) for w in (300.0, 500.0, 700.0, 900.0) for c in (0.75, 0.55, 0.28, 0.14, 0.07) if w / (2 * c) <= 2200]
TRIALS = [
    (f"t{k}", f"S{k % 3}", w, c, 8.0 + 0.1 * w / (2 * c), 6.0 + 0.1 * w / (2 * c)) for k, (w, c) in enumerate(POINTS)
]


def _planted_margin_gf(weight_gf: float, cof: float) -> float:
    """The mean digit's planted margin at lift-off: one trial per point, so its optimum is this
    rounded to whole gf (Table 2's resolution), read within a few tenths of a gf."""
    return 7.0 + 0.1 * weight_gf / (2 * cof)


@pytest.mark.parametrize("rig", ["base cell", "instrumented, position lift-off", "instrumented, load lift-off"])
def test_every_rig_goes_through_analyze_build_fis_and_compare(run, tmp_path, rig):
    if rig == "base cell":
        folder = formula_set(tmp_path / "set", TRIALS)
    else:
        folder = instrumented_set(tmp_path / "set", TRIALS, rig.split(", ")[1].split()[0])
    analysed = run("analyze", folder, "--out", tmp_path / "analysis")
    assert analysed.exit_code == 0, analysed.output
    optimum = pd.read_csv(tmp_path / "analysis" / "optimum.csv")
    ok = optimum[optimum["status"] == "ok"]
    assert len(ok) == len(POINTS)
    trials = pd.read_csv(tmp_path / "analysis" / "trials.csv")
    error_gf = trials["sm_gf"] - [_planted_margin_gf(w, c) for w, c in zip(trials["weight_gf"], trials["cof"])]
    # Each trial's margin within 3 of its stated standard errors (at least 1 gf): the position
    # lift-off of these steep heavy lifts reads up to 3.7 gf off (1.6 of its errors).
    assert (error_gf.abs() <= (3 * trials["sm_error_gf"]).clip(lower=1.0)).all(), error_gf.round(2).tolist()
    merged = ok.merge(trials, on=["weight_gf", "cof"], suffixes=("", "_trial"))
    assert (merged["sm_gf"] == (merged["sm_gf_trial"] + 0.5).apply(math.floor)).all()  # one margin, rounded
    built = run("build-fis", tmp_path / "analysis" / "optimum.csv", "--out", tmp_path / "smds.json",
                "--fis-out", tmp_path / "smds.fis")  # fmt: skip
    assert built.exit_code == 0, built.output
    compared = run("compare", "--human", tmp_path / "analysis" / "optimum.csv", "--fis", tmp_path / "smds.json",
                   "--format", "csv")  # fmt: skip
    assert compared.exit_code == 0, compared.output
    table = pd.read_csv(pd.io.common.StringIO(compared.stdout))
    assert len(table) == len(POINTS)
    # The designed SMDS fits its own 15 points closely whatever the rig (the paper's-layout
    # design fits the shipped table within 5.1 gf in-sample; these points are smooth).
    assert table["error_gf"].abs().max() < 5.0
