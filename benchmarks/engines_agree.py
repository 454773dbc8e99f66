"""How far other engines are from smds on the 61 x 61 grid, each reading the written .fis with
its documented defuzzifier settings (tests/design/peer_engines.py): pyfuzzylite 7 (midpoint
rule, resolution 100), scikit-fuzzy's functions (the piecewise-linear set's exact centroid on
MATLAB's 101 samples) and, for min-max systems, its control API. Run: python benchmarks/engines_agree.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests.design.peer_engines

from smds_cli.datasets import dataset_path  # noqa: E402
from smds_cli.design.monotone import input_grid  # noqa: E402
from smds_cli.design.sets import DesignSettings, design_sets, training_points  # noqa: E402
from smds_cli.design.validation import design_with  # noqa: E402
from smds_cli.fuzzy import fis_file  # noqa: E402
from smds_cli.fuzzy.loading import load_fis  # noqa: E402
from smds_cli.trials.human_table import read_human_table  # noqa: E402
from tests.design.peer_engines import (  # noqa: E402
    fuzzylite_evaluator,
    read_plain_fis,
    skfuzzy_control_evaluator,
    skfuzzy_evaluator,
)


def main() -> None:
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    (designed,) = design_with(points, design_sets(points, DesignSettings()), (0.5,))
    print("| system | engine | largest difference from smds (gf) | cases over 1e-9 gf | time (s) |")
    print("|---|---|---|---|---|")
    for label, system in (("paper's SMDS", load_fis("paper")), ("designed", designed)):
        plain = read_plain_fis(fis_file.dumps(system))
        _, cases = input_grid(system, 61)
        ours = system.evaluate(cases)[:, 0]
        engines = {"pyfuzzylite 7": fuzzylite_evaluator, "scikit-fuzzy functions": skfuzzy_evaluator}
        if (plain.methods["ImpMethod"], plain.methods["AggMethod"]) == ("min", "max"):
            engines["scikit-fuzzy control"] = skfuzzy_control_evaluator
        for name, make in engines.items():
            start = time.perf_counter()
            difference = np.abs(make(plain)(cases) - ours)
            seconds = time.perf_counter() - start
            print(f"| {label} | {name} | {difference.max():.3g} | {(difference > 1e-9).sum()} | {seconds:.1f} |")


if __name__ == "__main__":
    main()
