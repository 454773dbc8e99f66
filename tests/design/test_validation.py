"""Choosing the smoothing: the one-standard-error rule on hand-made numbers; the spread over
resampled human tables with margins left out."""

import numpy as np
import pytest

from smds_cli.datasets import dataset_path
from smds_cli.design.fit import predict_margins
from smds_cli.design.sets import DesignSettings, design_sets, training_points
from smds_cli.design.validation import Sweep, choose_smoothing, design_with, selection_table, subject_spread
from smds_cli.trials.human_table import read_human_table


def made_sweep(in_sample_errors, left_out_errors):
    human = np.zeros(4)
    return Sweep(
        (0.5, 1.0, 2.0, 4.0), None, (), np.array(in_sample_errors, float), np.array(left_out_errors, float)
    ), human


def test_within_one_standard_error_the_closest_fit_wins():
    # Leave-one-out absolute errors per weight (rows) and point (columns). The best mean is
    # weight 4 (row 3): errors 2, 4, 6, 8, mean 5, standard error sd / sqrt(4) = 2.582 / 2 = 1.291.
    # Row 1 (mean 6) is within 5 + 1.291; row 0 (mean 7) is not. Row 1 fits in-sample better
    # than rows 2 and 3, so it is chosen.
    result, human = made_sweep(
        [[1, 1, 1, 1], [2, 2, 2, 2], [3, 3, 3, 3], [4, 4, 4, 4]],
        [[7, 7, 7, 7], [6, 6, 6, 6], [9, 5, 5, 5], [2, 4, 6, 8]],
    )
    assert choose_smoothing(result, human, range(4)) == 1
    table = selection_table(result, human, range(4), 1)
    assert table["chosen"].tolist() == [False, True, False, False]
    assert table["loo_standard_error_gf"].iloc[3] == np.std([2, 4, 6, 8], ddof=1) / 2


def test_ties_in_fit_go_to_the_smoother_weight():
    result, human = made_sweep([[3] * 4] * 4, [[5] * 4] * 4)
    assert choose_smoothing(result, human, range(4)) == 3


def test_the_subject_spread_leaves_out_missing_margins():
    # Three resampled tables of the paper's 15 points: the table itself, the table 10 gf higher
    # everywhere but at its first point (no margin there), and no margin anywhere (no design).
    # Truth: the design of the table itself and that of the 14 raised points (output sets of
    # their own), each evaluated at all 15 points.
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    sets = design_sets(points, DesignSettings())
    raised = points["sm_gf"].to_numpy(float) + 10.0
    raised[0] = np.nan
    optima = np.vstack([points["sm_gf"].to_numpy(float), raised, np.full(15, np.nan)])
    spread = subject_spread(points, optima, sets, 1.0, None)
    (own,) = design_with(points, sets, (1.0,))
    fourteen = points.iloc[1:].assign(sm_gf=raised[1:]).reset_index(drop=True)
    (other,) = design_with(fourteen, sets, (1.0,))
    outputs = np.vstack([predict_margins(own, points), predict_margins(other, points)])
    assert (spread["resamples"] == 2).all()
    assert spread["mean_sm_gf"].to_numpy() == pytest.approx(outputs.mean(axis=0))
    assert spread["sd_sm_gf"].to_numpy() == pytest.approx(outputs.std(axis=0, ddof=1))
    assert np.isnan(subject_spread(points, optima[2:], sets, 1.0, None)["mean_sm_gf"]).all()
