"""smds reproduce: the paper's tables agree as promised, and a second run writes the same data.

The reproduction is the suite's most expensive step: it runs once in this process and, at the
same time on the other core, once in a fresh ``smds reproduce`` process, whose data files must
be byte-identical to this run's.
"""

import filecmp
import json
import subprocess
import sys

import pytest

from smds_cli.paper.reproduce import reproduce


@pytest.fixture(scope="session")
def runs(tmp_path_factory):
    first = tmp_path_factory.mktemp("first")
    second = tmp_path_factory.mktemp("second")
    command = [sys.executable, "-m", "smds_cli", "reproduce", "--out", str(second)]
    other = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    report = reproduce(first)
    _, errors = other.communicate(timeout=600)
    assert other.returncode == 0, errors
    return report, first, second


def agreement(report, table):
    return next(a for a in report.agreement if a["table"] == table)


def test_tables_agree_as_promised(runs):
    report = runs[0]
    assert report.figures["table2_weighted_average_gf"] == pytest.approx(45.68, abs=0.01)
    assert agreement(report, "Table 2")["equal"] == 1
    assert agreement(report, "Table 7")["equal"] >= 19 and agreement(report, "Table 8")["equal"] >= 19
    for rows in ("Table 6 Sm_s", "Table 6 Sm%"):
        assert agreement(report, rows)["equal"] == agreement(report, rows)["cells"]
    for rows in ("Table 6 Ft_s", "Table 6 Fn_s"):
        assert agreement(report, rows)["largest_difference"] <= 2
    # Table 9's SMDS rows equal Tables 7-8 as evaluated; the one differing cell is Table 7's.
    assert agreement(report, "Table 9")["equal"] == 14 and agreement(report, "Table 5")["equal"] == 35
    assert all(d["explanation"] != "not explained" for d in report.discrepancies)


def test_report_files(runs):
    _, folder, _ = runs
    text = (folder / "report.md").read_text()
    assert "| Table 7 | 19 / 20 |" in text and "![Figure 12](figures/fig12_closed_loop_sm.png)" in text
    data = json.loads((folder / "report.json").read_text())
    assert {"agreement", "discrepancies", "figures"} <= set(data)
    for name in (
        "fig07_ft_s_memberships",
        "fig10_control_surface",
        "fig13_closed_loop_sm_pct",
        "fig16_comparison_sm_pct",
    ):
        assert (folder / "figures" / f"{name}.png").stat().st_size > 10000


def test_data_outputs_are_byte_identical_between_runs(runs):
    _, first, second = runs
    data_files = sorted(p.relative_to(first) for p in first.rglob("*") if p.suffix in (".csv", ".json", ".fis", ".md"))
    assert len(data_files) > 10
    assert all(filecmp.cmp(first / f, second / f, shallow=False) for f in data_files)


def test_design_and_estimator_figures(runs):
    figures = runs[0].figures
    assert figures["smds_built_mean_abs_error_gf"] <= figures["paper_smds_mean_abs_error_on_design_points_gf"]
    assert figures["smds_built_loo_mean_abs_error_gf"] < 10.0
    assert figures["monotone_falls_built"] == 0 and figures["monotone_falls_papers_SMDS"] > 0
    # The robust estimator moves by under 2 gf at 1 gf of noise; the paper's by many gf.
    assert figures["demo_quantile_max_move_gf_at_noise_1"] < 2.0 < figures["demo_lowest14_max_move_gf_at_noise_1"]
    header = (runs[1] / "analysis" / "optimum.csv").read_text().splitlines()[0]
    assert "ci_low_gf,ci_high_gf" in header


def test_another_trial_set_is_named_and_an_interrupted_run_leaves_the_old_report(tmp_path, monkeypatch):
    # The set has no trial at Table 1's point (300 gf / 0.55) and its first log is missing (the
    # analysis rejects that trial): the trial figure is the first ok trial and the run finishes.
    import smds_cli.paper.reproduce as module
    from smds_cli.trials.analysis import analyse_trial_set
    from tests.demo_sets import demo_subset

    trials, manifest = demo_subset(tmp_path / "set", count=6, weight_gf=500, cof=0.75)
    (trials / manifest["file"].iloc[0]).unlink()
    out = tmp_path / "report"
    report = reproduce(out, trials)
    text = (out / "report.md").read_text()
    assert f"Tables 3-4 from the trial set {trials}" in text and "synthetic" not in text.split("## Figures")[0]
    assert report.synthetic_trials is False
    assert "![trial_liftoff](figures/trial_liftoff.png)" in text and (out / "figures" / "trial_liftoff.png").exists()
    # With no trial giving a margin there is no trial to draw.
    analysis = analyse_trial_set(trials)
    none_ok = type(analysis)(analysis.trials.assign(status="missing"), analysis.optimum, analysis.subjects)
    assert module._trial_figure(module.Report(), tmp_path, none_ok, trials, False) is False
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt  # Ctrl-C half-way, after the tables and before the design

    monkeypatch.setattr(module.human_sections, "design", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reproduce(out, trials)
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report", "set"]  # no staging folder left
