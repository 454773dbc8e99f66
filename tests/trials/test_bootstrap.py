"""The cluster bootstrap: resampled estimators equal the estimators on the resampled margins,
seeded draws, zero width when nothing varies, the expanded levels, coverage on synthetic points
of a known distribution, intervals that hold the demo set's optima, and the resampled optima of
a table of points."""

import numpy as np
import pandas as pd
import pytest
from scipy.stats import norm

from smds_cli.errors import TrialSetError
from smds_cli.trials.bootstrap import (
    interval,
    interval_levels,
    interval_note,
    lowest_average_resamples,
    point_intervals,
    quantile_resamples,
    resampled_optima,
    subject_counts,
)
from smds_cli.trials.margins import lower_quantile, lowest_weighted_average
from smds_cli.trials.optimum import OptimumOptions, point_optima

SUBJECTS, REPETITIONS = 14, 5


def clustered_margins(rng, between_sd, within_sd, mean=60.0):
    """A point's 70 margins: 14 subjects' habits N(mean, between_sd), 5 trials N(habit, within_sd)."""
    habits = rng.normal(mean, between_sd, SUBJECTS)
    margins = (habits[:, None] + rng.normal(0.0, within_sd, (SUBJECTS, REPETITIONS))).ravel()
    return margins, np.repeat(np.arange(SUBJECTS), REPETITIONS)


def test_resampled_estimators_equal_the_estimators_on_resampled_margins(table1_margins):
    # Truth: each resample spelled out as a list of margins, reduced by the plain estimators.
    subject = np.repeat(np.arange(SUBJECTS), REPETITIONS)
    counts = subject_counts(SUBJECTS, 40, seed=5)
    spelled = [np.repeat(table1_margins, counts[row][subject]) for row in range(40)]
    lowest = lowest_average_resamples(table1_margins, subject, counts)
    robust = quantile_resamples(table1_margins, subject, counts, 0.2)
    assert lowest == pytest.approx([lowest_weighted_average(m).average_gf for m in spelled])
    assert robust == pytest.approx([lower_quantile(m) for m in spelled])
    assert (counts.sum(axis=1) == SUBJECTS).all()


def test_draws_are_seeded_and_equal_margins_give_zero_width():
    assert (subject_counts(14, 50, 1) == subject_counts(14, 50, 1)).all()
    assert not (subject_counts(14, 50, 1) == subject_counts(14, 50, 2)).all()
    subject = np.repeat(np.arange(SUBJECTS), REPETITIONS)
    counts = subject_counts(SUBJECTS, 200, 0)
    for estimates in (
        lowest_average_resamples(np.full(70, 42.0), subject, counts),
        quantile_resamples(np.full(70, 42.0), subject, counts, 0.2),
    ):
        assert interval(estimates, 0.95, SUBJECTS) == pytest.approx((42.0, 42.0))


def test_expanded_levels_for_14_subjects():
    # Hesterberg's expansion: Phi(t_(0.025, 13) sqrt(14/13)) with t_(0.025, 13) = -2.1604 from
    # a t table: Phi(-2.2419) = 0.0125.
    low, high = interval_levels(0.95, 14)
    assert low == pytest.approx(norm.cdf(-2.1604 * np.sqrt(14 / 13)), abs=1e-4) and high == pytest.approx(1 - low)
    assert interval_levels(0.95, 1) == pytest.approx((0.025, 0.975))


@pytest.mark.parametrize(("between_sd", "least"), [(0.0, 0.929), (20.0, 0.90)], ids=["independent", "clustered"])
def test_coverage_of_a_known_quantile(between_sd, least):
    # Truth: the margins of a random subject's random trial are N(60, between^2 + 10^2), whose
    # 20th percentile is 60 + z_0.2 sqrt(between^2 + 10^2). Over 1000 synthetic points the 95 %
    # interval should hold it about 95 % of the time: the binomial standard error is 0.7 %, so
    # independent trials must lie within 3 standard errors (92.9-97.1 %). With 14 clusters of
    # habits twice the trial-to-trial spread the bootstrap is a little liberal (92.5 % measured
    # over 2000 points, README): at least 90 % is required.
    rng = np.random.default_rng(11)
    truth = 60.0 + norm.ppf(0.2) * np.hypot(between_sd, 10.0)
    held = 0
    for repetition in range(1000):
        margins, subject = clustered_margins(rng, between_sd, 10.0)
        counts = subject_counts(SUBJECTS, 400, seed=repetition)
        low, high = interval(quantile_resamples(margins, subject, counts, 0.2), 0.95, SUBJECTS)
        held += low <= truth <= high
    assert least <= held / 1000 <= 0.971


def test_lowest14_intervals_undercover_as_the_note_says():
    # The lowest-14 average has no population value; the truth is its own mean over 2000
    # points. Resamples repeat people, so their lowest 14 distinct values reach higher: the
    # intervals hold that mean far less than 95 % of the time (59-68 % over 2000 points,
    # benchmarks/bench_bootstrap.py), and the note that analyze prints says so.
    rng = np.random.default_rng(3)
    truth = np.mean([lowest_weighted_average(clustered_margins(rng, 0.0, 10.0)[0]).average_gf for _ in range(2000)])
    held = 0
    for repetition in range(300):
        margins, subject = clustered_margins(rng, 0.0, 10.0)
        low, high = interval(
            lowest_average_resamples(margins, subject, subject_counts(SUBJECTS, 400, repetition)), 0.95, SUBJECTS
        )
        held += low <= truth <= high
    assert 0.5 <= held / 300 <= 0.8
    assert "59-68 %" in interval_note("lowest14", 1000) and interval_note("quantile", 1000) is None
    assert interval_note("lowest14", 0) is None


def test_too_few_resamples_are_refused():
    with pytest.raises(TrialSetError, match="at least 100 resamples"):
        OptimumOptions(bootstrap=5)


@pytest.fixture(scope="module")
def demo_trials(demo_set_analysis):
    return demo_set_analysis.trials


@pytest.mark.parametrize("estimator", ["lowest14", "quantile"])
def test_demo_intervals_hold_their_estimates(demo_trials, estimator):
    options = OptimumOptions(estimator=estimator, bootstrap=1000, seed=0)
    optimum = point_optima(demo_trials, options)
    ok = optimum[optimum["status"] == "ok"]
    assert len(ok) == 15 and ((ok["ci_low_gf"] <= ok["sm_gf"]) & (ok["sm_gf"] <= ok["ci_high_gf"])).all()
    assert optimum.loc[optimum["status"] != "ok", ["ci_low_gf", "ci_high_gf"]].isna().all().all()
    again = point_optima(demo_trials, options)
    pd.testing.assert_frame_equal(optimum, again)


def test_point_intervals_use_each_points_subjects():
    rng = np.random.default_rng(3)
    margins, subject = clustered_margins(rng, 20.0, 5.0)
    trials = pd.DataFrame(
        {"weight_gf": 300.0, "cof": 0.55, "subject": [f"E{s + 1}" for s in subject], "sm_gf": margins}
    )
    lone = pd.DataFrame({"weight_gf": 500.0, "cof": 0.55, "subject": "E1", "sm_gf": [40.0, 41.0, 44.0]})
    table = point_intervals(pd.concat([trials, lone]), "quantile", 300, seed=1)
    assert table["ci_low_gf"].iloc[0] < lower_quantile(margins) < table["ci_high_gf"].iloc[0]
    # One subject at 500 gf: a resample that draws E1 k times repeats its three trials k times,
    # which leaves the lowest-14 average (weights scale with k) unchanged: zero width.
    lowest = point_intervals(pd.concat([trials, lone]), "lowest14", 300, seed=1)
    assert lowest.iloc[1][["ci_low_gf", "ci_high_gf"]].tolist() == pytest.approx([125 / 3] * 2)


def test_resampled_optima_are_the_point_intervals_resamples():
    # Truth: every resample spelled out from the counts, as in the first test; a point nobody
    # was measured at is NaN throughout, and a point only E3 was measured at is NaN exactly in
    # the resamples that did not draw E3.
    rng = np.random.default_rng(8)
    margins, subject = clustered_margins(rng, 10.0, 5.0)
    names = np.array([f"E{s + 1}" for s in subject])
    trials = pd.concat(
        [
            pd.DataFrame({"weight_gf": 300.0, "cof": 0.55, "subject": names, "sm_gf": margins}),
            pd.DataFrame({"weight_gf": 500.0, "cof": 0.55, "subject": "E3", "sm_gf": [40.0, 44.0]}),
        ]
    )
    points = pd.DataFrame({"weight_gf": [500.0, 300.0, 900.0], "cof": [0.55, 0.55, 0.14]})
    optima = resampled_optima(trials, points, "lowest14", 60, seed=2)
    counts = subject_counts(SUBJECTS, 60, seed=2)  # subjects sorted as text: E1, E10, ..., E14, E2, ...
    order = {name: k for k, name in enumerate(sorted({f"E{s + 1}" for s in range(SUBJECTS)}))}
    index = np.array([order[n] for n in names])
    spelled = [np.repeat(margins, counts[row][index]) for row in range(60)]
    assert optima[:, 1] == pytest.approx([lowest_weighted_average(m).average_gf for m in spelled])
    assert (np.isnan(optima[:, 0]) == (counts[:, order["E3"]] == 0)).all()
    assert np.isfinite(optima[:, 0]).any() and np.isnan(optima[:, 2]).all()
    robust = resampled_optima(trials, points, "quantile", 400, seed=1)[:, 1]
    table = point_intervals(trials, "quantile", 400, seed=1)
    assert interval(robust, 0.95, SUBJECTS) == pytest.approx(tuple(table.iloc[0][["ci_low_gf", "ci_high_gf"]]))
    assert resampled_optima(trials.iloc[:0], points, "quantile", 5, 1).shape == (5, 3)


def test_too_many_resamples_are_refused_before_any_work():
    # `analyze --bootstrap 1000000000` ended in a MemoryError (a 14 x 1e9 draw); the limit is
    # checked on the options, before a log is read, and by the bootstrap itself.
    with pytest.raises(TrialSetError, match="bootstrap must be at most 100000 resamples"):
        OptimumOptions(bootstrap=1_000_000_000)
    trials = pd.DataFrame({"weight_gf": [300.0], "cof": [0.5], "subject": ["E1"], "sm_gf": [40.0]})
    with pytest.raises(TrialSetError, match="bootstrap must be at most 100000 resamples"):
        point_intervals(trials, "lowest14", 100_001, seed=0)
    points = pd.DataFrame({"weight_gf": np.arange(1000.0), "cof": np.full(1000, 0.5)})
    with pytest.raises(TrialSetError, match="100000 resamples of 1000 points make 100000000 optima"):
        resampled_optima(trials, points, "lowest14", 100_000, seed=0)


def test_resamples_drawn_in_chunks_are_the_draws_of_one(table1_margins, monkeypatch):
    # Memory holds a chunk of resamples at a time; the draws, and so the intervals, are those of
    # one draw of them all. Truth: numpy's generator asked for every resample at once.
    import smds_cli.trials.bootstrap as bootstrap

    rng = np.random.default_rng(9)
    draws = rng.integers(0, SUBJECTS, size=(300, SUBJECTS))
    expected = np.array([np.bincount(row, minlength=SUBJECTS) for row in draws])
    chunks = list(bootstrap.count_chunks(SUBJECTS, 300, 9, rows=7))
    assert [c.shape[0] for c in chunks] == [7] * 42 + [6] and np.array_equal(np.vstack(chunks), expected)
    trials = pd.DataFrame(
        {
            "weight_gf": 300.0,
            "cof": 0.55,
            "subject": np.repeat([f"E{k}" for k in range(SUBJECTS)], REPETITIONS),
            "sm_gf": table1_margins,
        }
    )
    whole = point_intervals(trials, "quantile", 500, seed=3)
    monkeypatch.setattr(bootstrap, "CHUNK_VALUES", 100)  # chunks of one resample
    pd.testing.assert_frame_equal(point_intervals(trials, "quantile", 500, seed=3), whole)
