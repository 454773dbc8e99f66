"""The report's sections on the human margins and the designed SMDS: Tables 3-4 from the trial
logs with each optimum's bootstrap interval, the two estimators side by side with how noise
moves them, and ``smds build-fis`` on the paper's human table beside the paper's SMDS."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from smds_cli.datasets import dataset_path
from smds_cli.design.build import build_fis, write_system_files
from smds_cli.design.sets import DesignSettings
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.output.tables import display, displayed, grid, to_markdown
from smds_cli.paper.layouts import design_layouts
from smds_cli.paper.report import Report, add_section, agree
from smds_cli.trials.analysis import Analysis, AnalysisOptions, analyse_trial_set, write_analysis
from smds_cli.trials.bootstrap import LOWEST14_INTERVAL_NOTE
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.margins import safety_margin_pct
from smds_cli.trials.optimum import OptimumOptions, noise_sensitivity, point_optima

RESAMPLES = 1000  # subjects resampled for each optimum's 95 % interval
SEED = 0
NOISE_LEVELS_GF = (0.0, 0.5, 1.0, 2.0)


def tables_3_4(report: Report, out: Path, trials: Path, progress) -> Analysis:
    """Tables 3-4 from the trial logs (with intervals in analysis/optimum.csv) beside the paper's."""
    analysis = analyse_trial_set(trials, AnalysisOptions(bootstrap=RESAMPLES, seed=SEED), progress=progress)
    write_analysis(analysis, out / "analysis", trials)
    report.files += ["analysis/trials.csv", "analysis/optimum.csv", "analysis/subjects.csv"]
    human = read_human_table(dataset_path("paper", "human_optimum.csv"))
    merged = analysis.optimum.merge(human, on=["weight_gf", "cof"], suffixes=("", "_paper"))
    status_equal = int((merged["status"] == merged["status_paper"]).sum())
    ok = merged[(merged["status"] == "ok") & (merged["status_paper"] == "ok")]
    keys = list(zip(ok["weight_gf"], ok["cof"]))
    note = f"OL marked at the same points: {status_equal} of {len(merged)}."
    entry3 = agree(report, "Table 3", ok["sm_gf"], ok["sm_gf_paper"], keys, note=note)
    pct = safety_margin_pct(ok["sm_gf"], ok["weight_gf"], ok["cof"])
    entry4 = agree(report, "Table 4", pct, ok["sm_pct_paper"], keys, note="Sm% is eq. 7 on each computed optimum.")
    optimum_pct = analysis.optimum.assign(
        sm_pct=safety_margin_pct(analysis.optimum["sm_gf"], analysis.optimum["weight_gf"], analysis.optimum["cof"])
    )
    if report.synthetic_trials:
        trials_note = (
            "The demo trial set is synthetic: its margins were planted from Tables 1 and 3 "
            "(datasets/demo/README.md), so Table 3's agreement checks the analysis, not the people."
        )
    else:
        trials_note = (
            f"Computed from {report.trials_label}: the agreement compares its people with the paper's 14, "
            "not the analysis with planted margins."
        )
    add_section(
        report,
        "Tables 3 and 4: optimum margins from the trial logs",
        entry3,
        trials_note,
        "Computed:",
        to_markdown(grid(analysis.optimum, "sm_gf", status="status")),
        "Published:",
        to_markdown(grid(human, "sm_gf", status="status")),
    )
    add_section(
        report,
        "Table 4 (Sm%)",
        entry4,
        "Computed:",
        to_markdown(grid(optimum_pct, "sm_pct", status="status")),
        "Published:",
        to_markdown(grid(human, "sm_pct", status="status")),
    )
    return analysis


def _intervals(optimum: pd.DataFrame) -> list[str]:
    return [
        "—" if status != "ok" else f"{display(sm, 1)} [{display(low, 1)}, {display(high, 1)}]"
        for status, sm, low, high in zip(
            optimum["status"], optimum["sm_gf"], optimum["ci_low_gf"], optimum["ci_high_gf"]
        )
    ]


def estimators(report: Report, analysis: Analysis) -> None:
    """Both estimators on the demo set with their 95 % intervals, and how noise moves each."""
    robust = point_optima(analysis.trials, OptimumOptions(estimator="quantile", bootstrap=RESAMPLES, seed=SEED))
    table = pd.DataFrame(
        {
            "weight (gf)": [display(w) for w in analysis.optimum["weight_gf"]],
            "CoF": [display(c, 2) for c in analysis.optimum["cof"]],
            "lowest-14 (gf) [bootstrap spread]": _intervals(analysis.optimum),
            "20th percentile (gf) [95 % interval]": _intervals(robust),
        }
    )
    noise = noise_sensitivity(analysis.trials, NOISE_LEVELS_GF, seed=SEED)
    for row in noise.itertuples(index=False):
        report.figures[f"demo_{row.estimator}_max_move_gf_at_noise_{row.noise_gf:g}"] = float(row.max_move_gf)
    text = (
        f"Each interval is a cluster bootstrap over the subjects ({RESAMPLES} resamples, seed {SEED}; "
        "expanded percentile interval): see the README's section on the bootstrap. The quantile "
        "estimator's intervals are close to 95 % ones; " + LOWEST14_INTERVAL_NOTE + ": read them as the resampling "
        "spread. The noise table adds "
        "N(0, noise) to every margin, 20 draws, and measures how far each point's optimum moves."
    )
    shown = displayed(noise, {"noise_gf": 1, "mean_move_gf": 2, "max_move_gf": 2})
    add_section(
        report, "Each optimum's uncertainty, and a robust estimator", None, text, to_markdown(table), to_markdown(shown)
    )


def design(report: Report, out: Path, human: pd.DataFrame, paper: FuzzySystem) -> None:
    """``smds build-fis`` on the paper's human table: the default and --tune systems written to
    designed/, their fit in-sample and by leave-one-point-out beside the paper's SMDS."""
    built = build_fis(human, DesignSettings(), paper)
    for method, name in zip(built.methods, ("smds_built", "smds_built_tuned")):
        write_system_files(method.system, out / "designed" / f"{name}.json", out / "designed" / f"{name}.fis")
        report.files += [f"designed/{name}.json", f"designed/{name}.fis"]
        report.figures[f"{name}_mean_abs_error_gf"] = method.fit["mean_abs_error_gf"]
        report.figures[f"{name}_loo_mean_abs_error_gf"] = method.cross_validation["mean_abs_error_gf"]
        report.figures[f"{name}_smoothing"] = method.smoothing
    assert built.paper_fit is not None  # built with the paper's SMDS as the reference
    report.figures["paper_smds_mean_abs_error_on_design_points_gf"] = built.paper_fit["mean_abs_error_gf"]
    for row in built.monotonicity.itertuples(index=False):
        report.figures[f"monotone_falls_{row.system.replace(' ', '_').replace(chr(39), '')}"] = int(row.falls)
    for system, rows in built.resolution.groupby("system", sort=False):
        name = system.replace(" ", "_").replace(chr(39), "")
        report.figures[f"largest_move_over_output_samplings_gf_{name}"] = float(rows["largest_move_gf"].max())
        report.figures[f"falls_at_any_output_sampling_{name}"] = int(rows["falls"].max())
    layouts = dict(design_layouts(built))
    sections = ("Rule table", "Fit against", "Smoothing chosen", "Output surface", "The output surface")
    titles = [t for t in layouts if t.startswith(sections)]
    add_section(
        report,
        "smds build-fis on the human table, beside the paper's SMDS",
        None,
        "The design algorithm is in smds_cli/design/ (README: smds build-fis; proofs and measured tables: "
        "docs/design.md); the systems are in designed/.",
        *[f"{title}:\n\n{to_markdown(layouts[title])}" for title in titles],
    )
