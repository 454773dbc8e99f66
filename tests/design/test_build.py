"""Designing an SMDS from human margins: the paper's Ft_s sets and seven Sm_s sets, the default
beating the paper's SMDS without overfitting, an output that does not depend on its sampling,
monotone surfaces on random and demo human tables, the Sugeno form, the closed loop, the
bootstrap spread of the points and of the subjects, determinism, bad tables and trial tables,
and the output files."""

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smds_cli.control.closed_loop import GraspSettings, grasp_summary, simulate_grasp
from smds_cli.datasets import dataset_path
from smds_cli.design.build import build_fis, check_output_paths, write_system_files
from smds_cli.design.fit import error_figures, predict_margins
from smds_cli.design.monotone import falls_of, input_grid, surface_monotonicity
from smds_cli.design.resolution import continuous_centroid, with_points
from smds_cli.design.sets import MAX_BOOTSTRAP, DesignSettings, design_sets, training_points
from smds_cli.design.validation import design_spread, design_with
from smds_cli.errors import DesignError, InputDataError, InputRangeWarning, OutputError
from smds_cli.fuzzy.loading import load_fis
from smds_cli.trials.bootstrap import resampled_optima
from smds_cli.trials.human_table import read_human_table, validate_human_table
from smds_cli.trials.margins import lower_quantile, safety_margin_pct
from smds_cli.trials.optimum import OptimumOptions
from smds_cli.trials.trial_table import validate_trial_table

PAPER_SMDS_MAE_GF = 5.449  # the paper's SMDS on its 15 human points (Tables 3 and 9), MATLAB-exact
DEMO_TABLES = {
    # smds analyze datasets/demo (lowest-14 optima, as smds reproduce writes them) and
    # smds analyze datasets/demo --estimator quantile: two more human tables to design from.
    "demo lowest14": "reports/paper/analysis/optimum.csv",
    "demo quantile": "tests/data/design/demo_quantile_optimum.csv",
}
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def human():
    return read_human_table(dataset_path("paper", "human_optimum.csv"))


@pytest.fixture(scope="module")
def built(human, paper_system):
    return build_fis(human, DesignSettings(), paper_system)


def test_ft_sets_are_the_papers_open_below(built, paper_system):
    # "VL (very light): [0, 0, 100, 300]; L: [100, 300, 500]; MW: [300, 500, 700]; H: [500, 700, 900];
    #  VH: [700, 900, +inf, +inf]": the same sets on the range, VL's foot at -inf as VH's is at +inf.
    designed, paper = built.system.inputs[0], paper_system.inputs[0]
    assert designed.range == paper.range and designed.terms[1:] == paper.terms[1:]
    assert designed.terms[0].params == (-np.inf, -np.inf, 100.0, 300.0)
    x = np.linspace(0.0, 900.0, 9001)
    for ours, theirs in zip(designed.terms, paper.terms):
        assert (ours.membership(x) == theirs.membership(x)).all()


def test_inputs_a_little_under_the_range_get_the_lowest_sets_answer(built):
    # A grip sensor's noise about 0 gf: the designed output is the bilinear interpolation of
    # its table, constant below the first characteristic points (Ft_s 100, Fn_s 200 gf; the
    # paper's sets, whose feet are at 0, fire no rule there and give the middle of the range).
    system = built.system
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputRangeWarning)
        detail = system.evaluate_detailed(np.array([[-1.0, 400.0], [300.0, -0.1], [-5.0, -5.0], [50.0, 100.0]]))
    inside = system.evaluate(np.array([[0.0, 400.0], [300.0, 0.0], [0.0, 0.0], [50.0, 100.0]]))
    np.testing.assert_array_equal(detail.outputs, inside)
    assert not detail.no_rule_fired.any() and detail.out_of_range[:3].any(axis=1).all()


def test_the_default_beats_the_papers_smds_without_overfitting(built):
    default, tuned = built.methods
    assert built.paper_fit["mean_abs_error_gf"] == pytest.approx(PAPER_SMDS_MAE_GF, abs=0.001)
    assert default.label == "default" and built.system is default.system
    assert built.fit["mean_abs_error_gf"] <= built.paper_fit["mean_abs_error_gf"]
    assert built.cross_validation["mean_abs_error_gf"] < 10.0
    # --tune fits closer and generalises worse: that is why it is not the default.
    assert tuned.fit["mean_abs_error_gf"] <= default.fit["mean_abs_error_gf"]
    assert tuned.cross_validation["mean_abs_error_gf"] >= default.cross_validation["mean_abs_error_gf"]


def test_the_figures_readme_and_docs_quote(built):
    # README (build-fis) and docs/design.md quote these for the default build on the paper's
    # table: a change that moves them must change the text too.
    default, tuned = built.methods
    assert (built.smoothing, tuned.smoothing, len(built.system.rules)) == (0.5, 0.1, 70)
    assert (
        round(default.fit["mean_abs_error_gf"], 2) == 0.61
        and round(default.cross_validation["mean_abs_error_gf"], 2) == 8.82
    )
    assert (
        round(tuned.fit["mean_abs_error_gf"], 2) == 0.43
        and round(tuned.cross_validation["mean_abs_error_gf"], 2) == 9.16
    )
    assert np.round(built.system.outputs[0].range, 1).tolist() == [-46.0, 468.1]


def test_fit_figures_are_the_engines_outputs_against_tables_3_and_4(built, human):
    points = human[human["status"] == "ok"]
    inputs = np.column_stack([points["weight_gf"], points["weight_gf"] / (2 * points["cof"])])
    smds = built.system.evaluate(inputs)[:, 0]
    smds_pct = safety_margin_pct(smds, points["weight_gf"], points["cof"])
    expected = error_figures(points["sm_gf"], smds, points["sm_pct"], smds_pct)
    assert built.fit == pytest.approx(expected)


def test_monotone_on_61_by_61_and_the_papers_smds_is_not(built):
    rows = built.monotonicity.set_index("system")
    assert rows.loc["built", "falls"] == 0 and rows.loc["built", "monotone"]
    assert rows.loc["paper's SMDS", "falls"] > 0 and not rows.loc["paper's SMDS", "monotone"]


def test_every_cell_and_no_input_unfired(built):
    # Each of the 35 cells is one rule, or two sharing its value between neighbouring sets.
    cells = [rule.antecedent for rule in built.system.rules]
    assert set(cells) == {(i, j) for i in range(1, 6) for j in range(1, 8)}
    assert all(1 <= cells.count(cell) <= 2 for cell in set(cells))
    assert set(built.rule_sources.iloc[:, 1:].to_numpy().ravel()) <= {"data", "surface"}
    rng = np.random.default_rng(1)
    inputs = np.column_stack([rng.uniform(0, 900, 20000), rng.uniform(0, 2800, 20000)])
    assert not built.system.evaluate_detailed(inputs).no_rule_fired.any()


def test_the_output_sets_are_the_papers_seven_and_wide(built):
    output = built.system.outputs[0]
    low, high = output.range
    assert [t.name for t in output.terms] == ["VVL", "VL", "L", "N", "M", "MM", "TMM"]
    assert all((t.params[2] - t.params[0]) / (high - low) >= 0.02 for t in output.terms)


def test_the_output_does_not_depend_on_its_sampling(built):
    # Issue 20: on the 61 x 61 grid, 101, 201 and 1001 output samples and the continuous
    # centroid (each computed by the engine or smds_cli.design.resolution, whose truth is
    # tests/design/test_resolution.py) agree within 1 gf and none falls by more than 1e-6 gf.
    system = built.system
    _, cases = input_grid(system, 61)
    surfaces = [with_points(system, n).evaluate(cases)[:, 0] for n in (101, 201, 1001)]
    surfaces.append(continuous_centroid(system, cases))
    for surface in surfaces:
        assert np.abs(surface - surfaces[0]).max() < 1.0
        found = falls_of(system, surface, 61)
        assert found.largest_fall_gf <= 1e-6 and found.n_falls == 0
    rows = built.resolution[built.resolution["system"] == "built"]
    assert rows["output_samples"].tolist() == ["101 points", "201 points", "1001 points", "continuous"]
    assert (rows["largest_move_gf"] < 1.0).all() and rows["monotone"].all()


def test_every_method_is_resolution_free_and_other_samplings_move_it_little(built):
    # The default and --tune designs alike (the theorem does not depend on the smoothing); at
    # samplings whose step does not divide the sets' half-width (100 and 1000 points, the
    # issue's trial) the sampled sets' areas differ by a small part (measured when written:
    # 0.04 and 0.0004 gf at most).
    _, cases = input_grid(built.system, 61)
    for method in built.methods:
        own = method.system.evaluate(cases)[:, 0]
        assert np.abs(continuous_centroid(method.system, cases) - own).max() < 1e-9
        for n in (100, 1000):
            assert np.abs(with_points(method.system, n).evaluate(cases)[:, 0] - own).max() < 0.1


def test_the_sugeno_form_gives_the_same_outputs(human, built):
    sugeno = build_fis(human, DesignSettings(kind="sugeno"))
    assert (sugeno.system.type, sugeno.system.defuzzification, sugeno.system.and_method) == ("sugeno", "wtaver", "prod")
    assert [r.antecedent for r in sugeno.system.rules] == [r.antecedent for r in built.system.rules]
    _, cases = input_grid(built.system, 61)
    np.testing.assert_allclose(sugeno.system.evaluate(cases), built.system.evaluate(cases), rtol=0, atol=1e-9)
    assert sugeno.resolution["output_samples"].tolist()[0] == "none (Sugeno)"


@pytest.mark.parametrize("table", list(DEMO_TABLES), ids=list(DEMO_TABLES))
def test_designs_from_the_demo_tables_hold_too(table):
    design = build_fis(read_human_table(ROOT / DEMO_TABLES[table]))
    assert design.monotonicity["monotone"].all()
    rows = design.resolution
    assert (rows["largest_move_gf"] < 1.0).all() and rows["monotone"].all()
    assert design.cross_validation["mean_abs_error_gf"] < 15.0  # 8.72 and 11.99 gf when written
    series = simulate_grasp(design.system, np.round(np.arange(0.05, 1.0001, 0.05), 2), GraspSettings(max_steps=200))
    assert set(grasp_summary(series, GraspSettings(max_steps=200))["stopped_by"]) <= {"grip limit", "weight limit"}


@pytest.mark.parametrize("method", [0, 1], ids=["default", "tuned"])
def test_closed_loop_lifts_at_every_cof(built, method):
    system = built.methods[method].system
    loop_settings = GraspSettings(max_steps=200)
    cofs = np.round(np.arange(0.05, 1.0001, 0.05), 2)
    series = simulate_grasp(system, cofs, loop_settings)
    summary = grasp_summary(series, loop_settings)
    assert set(summary["stopped_by"]) <= {"grip limit", "weight limit"}
    assert (series["sm_gf"].dropna() > 0).all()


def monotone_table(margins):
    """A human table at the paper's 16 points with margins rising with weight and slipperiness."""
    weights, cofs = (300, 500, 700, 900), (0.75, 0.55, 0.28, 0.14)
    grid = np.cumsum(np.cumsum(np.array(margins).reshape(4, 4), axis=0), axis=1)
    rows = [(w, c, "ok", 70, 70, grid[i, j], 0.0) for i, w in enumerate(weights) for j, c in enumerate(cofs)]
    table = pd.DataFrame(rows, columns=["weight_gf", "cof", "status", "n_trials", "n_used", "sm_gf", "sm_pct"])
    return validate_human_table(table)


@settings(max_examples=25)
@given(st.lists(st.floats(1, 60), min_size=16, max_size=16), st.sampled_from([0.1, 1.0, 8.0]))
def test_random_monotone_human_tables_give_monotone_surfaces(margins, smoothing):
    points = training_points(monotone_table(margins), DesignSettings())
    (system,) = design_with(points, design_sets(points, DesignSettings()), (smoothing,))
    assert surface_monotonicity(system, 61).n_falls == 0
    _, cases = input_grid(system, 61)
    assert falls_of(system, continuous_centroid(system, cases), 61).n_falls == 0


@settings(max_examples=8)
@given(st.permutations(list(range(15))))
def test_row_order_does_not_matter(human, order):
    shuffled = human.iloc[list(order) + list(range(15, len(human)))].reset_index(drop=True)
    first, second = (training_points(table, DesignSettings()) for table in (human, shuffled))
    assert design_with(first, design_sets(first, DesignSettings()), (1.0,)) == design_with(
        second, design_sets(second, DesignSettings()), (1.0,)
    )


def test_the_bootstrap_spread_is_seeded(human, built):
    points = training_points(human, DesignSettings())
    sets = design_sets(points, DesignSettings())
    first, again, other = (design_spread(points, sets, 1.0, 12, seed, None) for seed in (3, 3, 4))
    pd.testing.assert_frame_equal(first, again)
    assert not first["mean_sm_gf"].equals(other["mean_sm_gf"])
    assert (first["low_sm_gf"] <= first["mean_sm_gf"]).all() and (first["mean_sm_gf"] <= first["high_sm_gf"]).all()
    assert len(first) == 15 and (first["resamples"] == 12).all() and built.spread is None


def test_bad_tables_say_what_would_do(human):
    five = human.iloc[[0, 1, 2, 5, 6]]  # 300 gf and 500 gf, five distinct slip forces
    with pytest.raises(DesignError, match=r"5 distinct slip force\(s\) .* need at least 6 .* use 5 Fn_s sets or fewer"):
        build_fis(five)
    # Six sets need five forces, and leave-one-point-out has four: once a traceback from the
    # clustering (the message said "use --fn-sets 6 or fewer"); so are 16 sets on 15 points.
    with pytest.raises(DesignError, match=r"\(4 once leave-one-point-out leaves one out\)"):
        build_fis(five, DesignSettings(fn_sets=6))
    with pytest.raises(DesignError, match=r"15 distinct .* \(14 once .* use 15 Fn_s sets or fewer"):
        build_fis(human, DesignSettings(fn_sets=16))
    assert len(build_fis(five, DesignSettings(fn_sets=5)).system.inputs[1].terms) == 5
    with pytest.raises(DesignError, match="no point has a margin"):
        build_fis(human.assign(status="OL"))
    with pytest.raises(DesignError, match="at least two tested weights"):
        build_fis(human[human["weight_gf"] == 300])
    with pytest.raises(DesignError, match="give one of them"):
        DesignSettings(tune=True, smoothing=2.0)
    with pytest.raises(
        DesignError, match=f"bootstrap must be at most {MAX_BOOTSTRAP:,} resamples .* got 1,000,000,000"
    ):
        DesignSettings(bootstrap=1_000_000_000)
    with pytest.raises(DesignError, match="kind must be one of mamdani, sugeno"):
        DesignSettings(kind="tsk")


def test_output_files_are_written_both_or_neither(tmp_path, paper_system):
    with pytest.raises(DesignError, match="expected a .fis file name"):
        check_output_paths(tmp_path / "a.json", tmp_path / "b.txt")
    (tmp_path / "file").write_text("not a folder")
    with pytest.raises(DesignError, match="is not a folder"):
        check_output_paths(tmp_path / "a.json", tmp_path / "file" / "b.fis")
    with pytest.raises(OutputError, match="expected a folder for the output, but it is a file"):
        write_system_files(paper_system, tmp_path / "a.json", tmp_path / "file" / "b.fis")
    assert not (tmp_path / "a.json").exists()
    written = write_system_files(paper_system, tmp_path / "a.json", tmp_path / "b.fis")
    cases = np.array([[300.0, 400.0], [900.0, 1607.0]])
    for path in written:
        assert load_fis(path).evaluate(cases) == pytest.approx(paper_system.evaluate(cases))


def paper_trials(human, subject_offsets_gf=None, repetition_offsets_gf=(-1, 0, 0, 1, 2)):
    """A trials.csv behind the paper's table: 14 subjects x 5 repetitions at each of its 20
    points; at an ok point subject s lifts with margins Table 3 + offset_s + each repetition's
    offset, at an OL point every trial is saturated."""
    offsets = np.zeros(14) if subject_offsets_gf is None else np.asarray(subject_offsets_gf, float)
    rows = []
    for point in human.itertuples(index=False):
        for s, offset in enumerate(offsets):
            for r, extra in enumerate(repetition_offsets_gf):
                ok = point.status == "ok"
                margin = point.sm_gf + offset + extra if ok else np.nan
                rows.append(
                    (
                        f"t{len(rows)}",
                        f"E{s + 1}",
                        point.weight_gf,
                        point.cof,
                        r + 1,
                        "ok" if ok else "saturated",
                        margin,
                    )
                )
    return validate_trial_table(
        pd.DataFrame(rows, columns=["trial_id", "subject", "weight_gf", "cof", "repetition", "status", "sm_gf"])
    )


def quantile_table(human: pd.DataFrame, trials, quantile: float) -> pd.DataFrame:
    """The human table with each ok point's Sm the lower ``quantile`` of its ok trials' margins
    (truth for the subject bootstrap's estimator: trials.margins.lower_quantile itself)."""
    ok = trials.ok
    table = human.copy()
    for index, point in human[human["status"] == "ok"].iterrows():
        at = ok[(ok["weight_gf"] == point.weight_gf) & (ok["cof"] == point.cof)]["sm_gf"].to_numpy()
        table.loc[index, "sm_gf"] = lower_quantile(at, quantile)
    return table


def test_identical_subjects_give_zero_spread(human, paper_system):
    # Every subject lifts with Table 3 + (-1, 0, 0, 1, 2) gf: the lowest-14 average of those
    # margins is Table 3 + (-1 + 0 + 0 + 1 + 2) / 5 = Table 3 + 0.4 gf, and any draw of the
    # subjects repeats the same five values in the same proportions, so every resample is that
    # table: the designs are all the full design, sd 0, mean = low = high = its output.
    table = human.assign(sm_gf=human["sm_gf"] + 0.4)
    trials = paper_trials(human)
    design = build_fis(table, DesignSettings(bootstrap=6, seed=3), paper_system, trials=trials)
    spread = design.spread
    predicted = predict_margins(design.system, training_points(table, DesignSettings()))
    assert design.spread_of == "subjects" and "resamples of the subjects" in design.spread_title
    assert len(spread) == 15 and (spread["resamples"] == 6).all()
    assert spread["sd_sm_gf"].to_numpy() == pytest.approx(np.zeros(15), abs=1e-9)  # the mean's last bit
    for column in ("mean_sm_gf", "low_sm_gf", "high_sm_gf"):
        assert spread[column].to_numpy() == pytest.approx(predicted, abs=1e-9)
    assert design.notes and "use the quantile estimator" in design.notes[0]


def test_the_subject_spread_is_seeded_and_takes_the_estimator(human, paper_system):
    # Subjects lift 0-13 gf above Table 3: resamples differ, so the spread is not zero, the same
    # seed repeats it and another seed does not.
    trials = paper_trials(human, subject_offsets_gf=np.arange(14))
    robust = quantile_table(human, trials, 0.2)
    settings = DesignSettings(bootstrap=5, seed=1, estimator="quantile")
    first, again = (build_fis(robust, settings, None, trials=trials) for _ in range(2))
    other = build_fis(robust, DesignSettings(bootstrap=5, seed=2, estimator="quantile"), None, trials=trials)
    pd.testing.assert_frame_equal(first.spread, again.spread)
    assert not first.spread["mean_sm_gf"].equals(other.spread["mean_sm_gf"])
    assert (first.spread["sd_sm_gf"] > 0).all() and first.notes == ()
    assert "quantile optima" in first.spread_title


def test_a_point_missing_from_a_resample_is_left_out_of_its_table(human):
    # Only E1 was measured at 300 gf / 0.75 (its other trials are dropped): a resample without
    # E1 has no margin there (about a third of them: (13/14)^14 = 0.35), yet every design is
    # evaluated at every point.
    trials = paper_trials(human)
    kept = trials.trials[
        ~((trials.trials["weight_gf"] == 300) & (trials.trials["cof"] == 0.75)) | (trials.trials["subject"] == "E1")
    ]
    table = human.assign(sm_gf=human["sm_gf"] + 0.4)
    table.loc[0, "n_used"] = 5
    design = build_fis(table, DesignSettings(bootstrap=8, seed=0), None, trials=validate_trial_table(kept))
    optima = resampled_optima(kept[kept["status"] == "ok"], training_points(table, DesignSettings()), "lowest14", 8, 0)
    assert 0 < np.isnan(optima[:, 0]).sum() < 8 and np.isfinite(optima[:, 1:]).all()
    assert np.isfinite(design.spread[["mean_sm_gf", "sd_sm_gf", "low_sm_gf", "high_sm_gf"]].to_numpy()).all()
    assert (design.spread["resamples"] == 8).all()


def test_trials_that_are_not_the_tables_are_refused(human):
    trials = paper_trials(human)
    table = human.assign(sm_gf=human["sm_gf"] + 0.4)
    with pytest.raises(DesignError, match=r"a trial table needs bootstrap > 0"):
        build_fis(table, DesignSettings(), trials=trials)
    with pytest.raises(DesignError, match=r"an estimator needs a trial table"):
        build_fis(table, DesignSettings(bootstrap=5, estimator="quantile"))
    with pytest.raises(DesignError, match="estimator must be one of lowest14, quantile"):
        DesignSettings(estimator="median")
    settings = DesignSettings(bootstrap=5)
    with pytest.raises(InputDataError, match=r"no trial at 900 gf / 0.07, a point of the human table"):
        build_fis(table, settings, trials=validate_trial_table(trials.trials.iloc[:-70]))
    with pytest.raises(InputDataError, match=r"trials at 900 gf / 0.07, a point the human table does not have"):
        build_fis(table.iloc[:-1], settings, trials=trials)
    with pytest.raises(
        InputDataError,
        match=r"300 gf / 0.75 its 70 ok trial\(s\) give a lowest14 optimum of 33.40 gf, but the human table has 33.00",
    ):
        build_fis(human, settings, trials=trials)
    with pytest.raises(InputDataError, match=r"give a quantile optimum .* the estimator must be that analysis's"):
        build_fis(table, DesignSettings(bootstrap=5, estimator="quantile"), trials=trials)
    fewer = table.assign(n_used=69)
    with pytest.raises(InputDataError, match=r"70 ok trial\(s\) .* from 69"):
        build_fis(fewer, settings, trials=trials)


def test_the_written_design_reads_back_to_the_same_outputs(built, tmp_path):
    # Rule weights in hundredths, negative range ends and the prod-sum methods survive both
    # formats (the .fis drops only labels and units).
    written = write_system_files(built.system, tmp_path / "d.json", tmp_path / "d.fis")
    _, cases = input_grid(built.system, 31)
    for path in written:
        np.testing.assert_array_equal(load_fis(path).evaluate(cases), built.system.evaluate(cases))


def test_the_subject_bootstrap_reduces_trials_as_the_table_was_reduced(human, paper_system):
    # A table of each point's lower median (quantile 0.5) of its trials: the design's settings
    # say so (optimum quantile 0.5) and it is accepted; the paper's default quantile (0.2) does
    # not give the table's values and is refused, as it was silently assumed before.
    trials = paper_trials(human, subject_offsets_gf=np.arange(14))
    median_table = quantile_table(human, trials, 0.5)
    stated = DesignSettings(bootstrap=5, seed=1, estimator="quantile", optimum=OptimumOptions(quantile=0.5))
    design = build_fis(median_table, stated, None, trials=trials)
    assert (design.spread["sd_sm_gf"] > 0).all()
    with pytest.raises(InputDataError, match="quantile optimum of"):
        build_fis(median_table, DesignSettings(bootstrap=5, seed=1, estimator="quantile"), None, trials=trials)
