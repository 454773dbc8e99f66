"""Nested leave-one-point-out of the default build on the paper's human table: for each point,
the smoothing sweep and its choice on the other 14 points, then the point predicted by the
system designed on them (README, build-fis step 5). Run: python benchmarks/nested_loo.py
"""

from __future__ import annotations

import time

import numpy as np

from smds_cli.datasets import dataset_path
from smds_cli.design.fit import predict_margins
from smds_cli.design.sets import DesignSettings, training_points
from smds_cli.design.validation import SMOOTHING_GRID, choose_smoothing, sweep
from smds_cli.trials.human_table import read_human_table


def main() -> None:
    settings = DesignSettings()
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), settings)
    start = time.perf_counter()
    errors, chosen = [], []
    for left_out in range(len(points)):
        training = points.drop(index=left_out).reset_index(drop=True)
        result = sweep(training, settings, SMOOTHING_GRID, None)
        best = choose_smoothing(result, training["sm_gf"].to_numpy(float), range(len(SMOOTHING_GRID)))
        chosen.append(SMOOTHING_GRID[best])
        predicted = predict_margins(result.systems[best], points.iloc[[left_out]])[0]
        errors.append(abs(predicted - points["sm_gf"].iloc[left_out]))
    print(f"nested leave-one-out: mean absolute error {np.mean(errors):.2f} gf, largest {np.max(errors):.2f} gf")
    print(f"smoothing chosen per fold: {chosen} ({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
