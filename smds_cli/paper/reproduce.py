"""The whole paper from the shipped data: every table beside its published numbers, with
per-table agreement and every discrepancy explained, the figures, ``report.md`` and
``report.json`` (``smds reproduce``)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from smds_cli.control.closed_loop import GRASP_COFS, simulate_grasp
from smds_cli.control.lifting import simulate_lift
from smds_cli.datasets import dataset_path, datasets_dir, table1_margins
from smds_cli.files import output_folder, write_text_atomic
from smds_cli.fuzzy.describe import rule_grid, term_ranges
from smds_cli.fuzzy.loading import load_fis
from smds_cli.output.figures import (
    plot_closed_loop,
    plot_comparison,
    plot_control_surface,
    plot_margin_distribution,
    plot_memberships,
    plot_trial,
)
from smds_cli.output.tables import display, grid, to_json, to_markdown
from smds_cli.paper import human_sections
from smds_cli.paper.comparison import compare
from smds_cli.paper.layouts import table9_layout
from smds_cli.paper.report import Report, add_section, agree, markdown, save_figure, write_csv
from smds_cli.trials.analysis import Analysis
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.logs import read_log
from smds_cli.trials.margins import lowest_weighted_average
from smds_cli.trials.trial import measure_trial


def _tables_1_2(report: Report, out: Path) -> None:
    margins = table1_margins()
    optimum = lowest_weighted_average(margins["sm_gf"].to_numpy())
    table2 = pd.DataFrame({"sm_gf": optimum.values_gf, "w": optimum.weights})
    write_csv(out, "table2_lowest14.csv", table2, report)
    entry = agree(
        report,
        "Table 2",
        [optimum.average_gf],
        [46.0],
        [(300, 0.55)],
        note="The seed text's Table 2 weight row has one entry too many; the 14 values with their "
        "counts among the 70 margins are the ones below.",
    )
    report.figures["table2_weighted_average_gf"] = optimum.average_gf
    shown = pd.DataFrame(
        {"Sm (gf)": [display(v) for v in optimum.values_gf], "w": [display(v) for v in optimum.weights]}
    ).T
    shown.columns = [str(c + 1) for c in shown.columns]
    add_section(
        report,
        "Tables 1 and 2: the lowest-14 weighted average",
        entry,
        f"Table 1's 70 margins (300 gf, mu_s 0.55) give a weighted average of {optimum.average_gf:.2f} gf, "
        "printed 46 in Table 2.",
        to_markdown(shown.reset_index().rename(columns={"index": ""})),
    )


def _table_5(report: Report, system) -> None:
    published = pd.read_csv(dataset_path("paper", "table5_rules.csv"), comment="#")
    shipped = rule_grid(system)
    ft, fn, sm = system.inputs[0], system.inputs[1], system.outputs[0]
    names = {
        (ft.terms[r.antecedent[0] - 1].name, fn.terms[r.antecedent[1] - 1].name): sm.terms[r.consequent[0] - 1].name
        for r in system.rules
    }
    equal = sum(names[(a, b)] == c for a, b, c in published.itertuples(index=False))
    entry = {"table": "Table 5", "cells": len(published), "equal": int(equal), "largest_difference": 0.0, "note": ""}
    report.agreement.append(entry)
    listing = "\n".join(f"- {v.name}: " + "; ".join(term_ranges(v)) for v in system.inputs + system.outputs)
    add_section(
        report,
        "The paper's SMDS: membership functions (Figures 7-9) and rules (Table 5)",
        entry,
        listing,
        to_markdown(shipped),
    )


def _table_6(report: Report, out: Path, system) -> pd.DataFrame:
    series = simulate_grasp(system, GRASP_COFS)
    write_csv(out, "closed_loop.csv", series, report)
    published = pd.read_csv(dataset_path("paper", "table6_closed_loop.csv"), comment="#")
    first = series[series["cof"] == 0.21].iloc[: len(published)]
    keys = [(0.21, t) for t in published["time_s"].iloc[1:]]
    sm = agree(report, "Table 6 Sm_s", first["sm_gf"].iloc[1:], published["sm_gf"].iloc[1:], keys)
    pct = agree(report, "Table 6 Sm%", first["sm_pct"].iloc[1:], published["sm_pct"].iloc[1:], keys)
    ft = agree(
        report,
        "Table 6 Ft_s",
        first["ft_gf"].iloc[1:],
        published["ft_gf"].iloc[1:],
        keys,
        tolerance=2.0,
        note="Forces are compared within 2 gf.",
    )
    fn = agree(
        report,
        "Table 6 Fn_s",
        first["fn_gf"],
        published["fn_gf"],
        [(0.21, t) for t in published["time_s"]],
        tolerance=2.0,
        note="Forces are compared within 2 gf.",
    )
    shown = pd.DataFrame(
        {
            "Time (s)": [display(t, 1) for t in first["time_s"]],
            "Ft_s (gf)": [display(v) for v in first["ft_gf"]],
            "Fn_s (gf)": [display(v) for v in first["fn_gf"]],
            "Sm_s (gf)": [display(v) for v in first["sm_gf"]],
            "Sm%": [display(v) for v in first["sm_pct"]],
        }
    )
    steps = series[series["cof"] == 0.21]["step"].max()
    text = (
        f"Sm_s {sm['equal']}/{sm['cells']} and Sm% {pct['equal']}/{pct['cells']} cells equal; Ft_s {ft['equal']}/"
        f"{ft['cells']} and Fn_s {fn['equal']}/{fn['cells']} within 2 gf "
        f"(largest {max(ft['largest_difference'], fn['largest_difference']):.2f} gf). "
        f"The paper says the grasp at CoF 0.21 takes 7 s; here it ends after {steps} steps ({steps * 0.2:.1f} s), "
        "before a step whose Ft_s would pass 900 gf (the end of the SMDS's Ft_s range)."
    )
    report.figures["closed_loop_cof_0.21_steps"] = int(steps)
    report.figures["closed_loop_lowest_sm_pct"] = float(series["sm_pct"].min())
    add_section(
        report,
        "Table 6 and Figures 12-13: the closed loop",
        None,
        text,
        to_markdown(shown),
        "![Figure 12](figures/fig12_closed_loop_sm.png)",
        "![Figure 13](figures/fig13_closed_loop_sm_pct.png)",
    )
    return series


def _tables_7_8(report: Report, out: Path, system) -> None:
    lift = simulate_lift(system)
    write_csv(out, "table7_8_lift.csv", lift, report)
    published = pd.read_csv(dataset_path("paper", "table7_8_lift.csv"), comment="#")
    merged = lift.merge(published, on=["weight_gf", "cof"], suffixes=("", "_paper"))
    keys = list(zip(merged["weight_gf"], merged["cof"]))
    e7 = agree(report, "Table 7", merged["sm_gf"], merged["sm_gf_paper"], keys)
    e8 = agree(report, "Table 8", merged["sm_pct"], merged["sm_pct_paper"], keys)
    add_section(
        report,
        "Table 7: Sm of the lifting derivation",
        e7,
        "Computed:",
        to_markdown(grid(lift, "sm_gf")),
        "Published:",
        to_markdown(grid(published, "sm_gf")),
    )
    add_section(
        report,
        "Table 8: Sm% of the lifting derivation",
        e8,
        "Computed:",
        to_markdown(grid(lift, "sm_pct")),
        "Published:",
        to_markdown(grid(published, "sm_pct")),
    )


def _table_9(report: Report, out: Path, system, human: pd.DataFrame):
    result = compare(system, human)
    write_csv(out, "table9_comparison.csv", result.points, report)
    published = pd.read_csv(dataset_path("paper", "table9_comparison.csv"), comment="#")
    keys = list(zip(published["weight_gf"], published["cof"]))
    e_sm = agree(
        report, "Table 9", result.points["smds_sm_gf"], published["smds_sm_gf"], keys, note="SMDS row, Sm (gf)."
    )
    e_pct = agree(
        report, "Table 9 Sm%", result.points["smds_sm_pct"], published["smds_sm_pct"], keys, note="SMDS row, Sm%."
    )
    report.figures.update({f"paper_smds_{k}": v for k, v in result.figures.items()})
    figures = result.figures
    text = (
        f"Mean absolute error of the paper's SMDS against the humans: {figures['mean_abs_error_gf']:.2f} gf "
        f"(largest {figures['max_abs_error_gf']:.2f} gf, RMSE {figures['rmse_gf']:.2f} gf); Sm% ranges: humans "
        f"{figures['human_sm_pct_min']:.0f}-{figures['human_sm_pct_max']:.0f} %, SMDS "
        f"{figures['smds_sm_pct_min']:.1f}-{figures['smds_sm_pct_max']:.1f} % (the paper: 9-20 % and 8-21 %)."
    )
    add_section(
        report,
        "Table 9 and Figures 15-16: human against SMDS",
        e_sm,
        f"SMDS Sm% row: {e_pct['equal']} of {e_pct['cells']} cells equal.",
        text,
        to_markdown(table9_layout(result)),
        "![Figure 15](figures/fig15_comparison_sm.png)",
        "![Figure 16](figures/fig16_comparison_sm_pct.png)",
    )
    return result


def _figures(
    report: Report, out: Path, system, series, comparison, analysis: Analysis, trials: Path, svg: bool
) -> None:
    for number, variable in zip((7, 8, 9), system.inputs + system.outputs):
        save_figure(
            plot_memberships(variable),
            out,
            f"fig{number:02d}_{variable.name.lower()}_memberships",
            report,
            svg,
        )
    save_figure(plot_control_surface(system), out, "fig10_control_surface", report, svg)
    save_figure(plot_control_surface(system, style="heatmap"), out, "fig10_control_surface_heatmap", report, svg)
    save_figure(plot_closed_loop(series, "sm_gf"), out, "fig12_closed_loop_sm", report, svg)
    save_figure(plot_closed_loop(series, "sm_pct"), out, "fig13_closed_loop_sm_pct", report, svg)
    save_figure(plot_comparison(comparison.points, "sm_gf"), out, "fig15_comparison_sm", report, svg)
    save_figure(plot_comparison(comparison.points, "sm_pct"), out, "fig16_comparison_sm_pct", report, svg)
    drew_trial = _trial_figure(report, out, analysis, trials, svg)
    margins = table1_margins()["sm_gf"].to_numpy()
    ax = plot_margin_distribution(margins, title="Table 1: the 70 margins at 300 gf, mu_s 0.55")
    save_figure(ax, out, "table1_margins", report, svg)
    report.sections.append(
        "## Figures\n\n"
        + "\n".join(
            f"![{name}](figures/{name}.png)"
            for name in (
                "fig07_ft_s_memberships",
                "fig08_fn_s_memberships",
                "fig09_sm_s_memberships",
                "fig10_control_surface",
                "fig10_control_surface_heatmap",
                *(["trial_liftoff"] if drew_trial else []),
                "table1_margins",
            )
        )
        + ("" if drew_trial else "\n\nNo trial of the set gave a margin, so no trial is drawn.")
        + "\n"
    )


def _trial_figure(report: Report, out: Path, analysis: Analysis, trials: Path, svg: bool) -> bool:
    """One analysed trial with its events and margin: the first ok one at Table 1's point
    (300 gf, 0.55), else the first ok one; False if no trial gave a margin."""
    ok = analysis.trials[analysis.trials["status"] == "ok"]
    at_table1 = ok[(ok["weight_gf"] == 300) & (ok["cof"] == 0.55)]
    chosen = at_table1 if not at_table1.empty else ok
    if chosen.empty:
        return False
    first = chosen.iloc[0]
    log = read_log(trials / first["file"])
    measures = measure_trial(log, first["weight_gf"], first["cof"], analysis.options)
    kind = " (synthetic)" if report.synthetic_trials else ""
    ax = plot_trial(log, measures, title=f"Trial {first['trial_id']}{kind}")
    save_figure(ax, out, "trial_liftoff", report, svg)
    return True


STAGES = 8  # the steps after the analysis of the logs, one tick of the progress each


def reproduce(
    out_dir: str | Path = "reports/paper",
    trials: str | Path | None = None,
    svg: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> Report:
    """Reproduce the paper into ``out_dir``: tables (CSV), figures (PNG, SVG on request),
    ``report.md`` and ``report.json``. CSV and JSON outputs are the same on every run.

    Everything is written into a hidden folder first and moved into ``out_dir`` together, so
    an interrupted run leaves the previous report whole. ``trials`` (default: the shipped
    demo) gives Tables 3-4, and the report says which trial set it was. ``progress`` is called
    with (done, total): the logs read, then each later step.
    """
    demo = dataset_path("demo")
    trials = Path(trials) if trials is not None else demo
    synthetic = trials.resolve() == demo.resolve()
    label = "the shipped synthetic demo trial set (datasets/demo)" if synthetic else f"the trial set {trials}"
    report = Report(trials_label=label, synthetic_trials=synthetic)
    # Neither the trial set nor the shipped data may be written over (their tables are the ones
    # the report compares with).
    with output_folder(out_dir, protected=[trials, datasets_dir()]) as out:
        _reproduce_into(out, report, trials, svg, _StageProgress(progress))
    return report


class _StageProgress:
    """Turns the analysis's (logs read, logs) and each later step into one (done, total) count."""

    def __init__(self, progress: Callable[[int, int], None] | None):
        self.progress, self.logs, self.done = progress, 0, 0

    def logs_read(self, done: int, total: int) -> None:
        self.logs = total
        if self.progress is not None:
            self.progress(done, total + STAGES)

    def step(self) -> None:
        self.done += 1
        if self.progress is not None:
            self.progress(self.logs + self.done, self.logs + STAGES)


def _reproduce_into(out: Path, report: Report, trials: Path, svg: bool, stages: _StageProgress) -> None:
    paper = load_fis("paper")
    human = read_human_table(dataset_path("paper", "human_optimum.csv"))
    _tables_1_2(report, out)
    analysis = human_sections.tables_3_4(report, out, trials, stages.logs_read)
    human_sections.estimators(report, analysis)
    stages.step()
    _table_5(report, paper)
    series = _table_6(report, out, paper)
    stages.step()
    _tables_7_8(report, out, paper)
    stages.step()
    comparison = _table_9(report, out, paper, human)
    stages.step()
    human_sections.design(report, out, human, paper)
    stages.step()
    _figures(report, out, paper, series, comparison, analysis, trials, svg)
    stages.step()
    data = {"agreement": report.agreement, "discrepancies": report.discrepancies, "figures": report.figures}
    write_text_atomic(out / "report.json", to_json(data))
    stages.step()
    write_text_atomic(out / "report.md", markdown(report))
    report.files += ["report.json", "report.md"]
    stages.step()
