"""Do the designed SMDS's figures hold beyond the default? For the paper's human table at other
smoothing weights, numbers of sets, grip limits and in the Sugeno form, and for the demo's two
tables (lowest-14 and quantile optima): in-sample and leave-one-out MAE, how far the 61 x 61
surface moves at 201 and 1001 output samples and with the continuous centroid (and at 100 and
1000, whose step does not divide the sets' half-width), its falls at all of them, and whether the
closed loop lifts at every CoF from 0.05 to 1.0 (docs/design.md, "Fit").
Run: python benchmarks/design_settings.py
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import numpy as np

from smds_cli.control.closed_loop import GraspSettings, grasp_summary, simulate_grasp
from smds_cli.datasets import dataset_path
from smds_cli.design.build import build_fis
from smds_cli.design.monotone import falls_of, input_grid
from smds_cli.design.resolution import continuous_centroid, with_points
from smds_cli.design.sets import DesignSettings
from smds_cli.trials.human_table import read_human_table

ROOT = Path(__file__).resolve().parents[1]
TABLES = {
    "paper": dataset_path("paper", "human_optimum.csv"),
    "demo lowest-14": ROOT / "reports/paper/analysis/optimum.csv",
    "demo quantile": ROOT / "tests/data/design/demo_quantile_optimum.csv",
}
PAPER_SETTINGS = [
    {},
    {"tune": True},
    {"smoothing": 2.0},
    {"smoothing": 8.0},
    {"kind": "sugeno"},
    {"ft_sets": 3},
    {"ft_sets": 4},
    {"ft_sets": 8},
    {"fn_sets": 3},
    {"fn_sets": 5},
    {"fn_sets": 12},
    {"grip_limit_gf": 1500.0},
    {"grip_limit_gf": 10000.0},
]


def lifts(system) -> bool:
    loop = GraspSettings(max_steps=200)
    series = simulate_grasp(system, np.round(np.arange(0.05, 1.0001, 0.05), 2), loop)
    return set(grasp_summary(series, loop)["stopped_by"]) <= {"grip limit", "weight limit"}


def resolution_row(system) -> tuple[float, float, int]:
    """The largest move at 201, 1001 samples and continuously, at 100 and 1000, and the most falls."""
    _, cases = input_grid(system, 61)
    own = system.evaluate(cases)[:, 0]
    if system.type == "sugeno":
        return 0.0, 0.0, falls_of(system, own, 61).n_falls
    free = [with_points(system, n).evaluate(cases)[:, 0] for n in (201, 1001)] + [continuous_centroid(system, cases)]
    other = [with_points(system, n).evaluate(cases)[:, 0] for n in (100, 1000)]
    falls = max(falls_of(system, s, 61).n_falls for s in [own, *free, *other])
    move = max(float(np.abs(s - own).max()) for s in free)
    return move, max(float(np.abs(s - own).max()) for s in other), falls


def main() -> None:
    warnings.simplefilter("ignore")
    print("| table | settings | smoothing | in-sample MAE (gf) | LOO MAE (gf) | move at 201, 1001, continuous (gf) "
          "| move at 100, 1000 (gf) | falls at any | lifts at every CoF | s |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|")
    runs = [("paper", kw) for kw in PAPER_SETTINGS] + [(t, kw) for t in list(TABLES)[1:] for kw in ({}, {"tune": True})]
    for table, kw in runs:
        start = time.perf_counter()
        design = build_fis(read_human_table(TABLES[table]), DesignSettings(**kw))
        move, other, falls = resolution_row(design.system)
        settings = ", ".join(f"{k} {v}" for k, v in kw.items()) or "default"
        print(
            f"| {table} | {settings} | {design.smoothing:g} | {design.fit['mean_abs_error_gf']:.2f} "
            f"| {design.cross_validation['mean_abs_error_gf']:.2f} | {move:.1e} | {other:.3f} | {falls} "
            f"| {'yes' if lifts(design.system) else 'NO'} | {time.perf_counter() - start:.0f} |"
        )


if __name__ == "__main__":
    main()
