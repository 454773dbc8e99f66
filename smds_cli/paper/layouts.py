"""What people read: each result laid out as the paper prints it (Tables 3-5, 7-9), rounded.

The computing modules return tidy DataFrames and records; these functions turn them into
(title, table of strings) pairs that the terminal, Markdown and LaTeX renderers show.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from smds_cli.control.benchmark import BenchmarkResult
from smds_cli.control.scenarios import scenario_parameters
from smds_cli.design.build import Design
from smds_cli.fuzzy.describe import term_ranges
from smds_cli.output.labels import label
from smds_cli.output.tables import display, displayed, grid
from smds_cli.paper.comparison import POINT_COLUMNS, Comparison
from smds_cli.trials.analysis import Analysis

Layouts = list[tuple[str, pd.DataFrame]]


def _point_layout(optimum: pd.DataFrame) -> tuple[str, pd.DataFrame] | None:
    """Each point's optimum with its bootstrap interval, and the points' notes (such as fewer
    distinct margins than the lowest-N average takes), when there are any; else None."""
    has_interval = "ci_low_gf" in optimum and optimum["ci_low_gf"].notna().any()
    notes = optimum["note"].fillna("").astype(str) if "note" in optimum else pd.Series("", index=optimum.index)
    if not has_interval and not (notes != "").any():
        return None
    rows = optimum if has_interval else optimum[notes != ""]
    table = pd.DataFrame(
        {
            "weight_gf": [display(v) for v in rows["weight_gf"]],
            "cof": [display(v, 2) for v in rows["cof"]],
            "status": rows["status"].astype(str).to_list(),
            "sm_gf": [display(v, 1) for v in rows["sm_gf"]],
        }
    )
    if has_interval:
        table["ci_gf"] = [_interval_text(lo, hi, 1) for lo, hi in zip(rows["ci_low_gf"], rows["ci_high_gf"])]
        title = "Each point's optimum Sm (gf) with its 95 % bootstrap interval over the subjects"
    else:
        title = "Notes on the points"
    if (notes[rows.index] != "").any():
        table["note"] = notes[rows.index].to_list()
    return title, table


def analysis_layouts(analysis: Analysis) -> Layouts:
    """Tables 3 and 4 as the paper lays them out, each point's bootstrap interval and notes when
    there are any, and the rejected trials by reason."""
    layouts = [
        ("Optimum safety margins Sm (gf) (Table 3)", grid(analysis.optimum, "sm_gf", status="status")),
        ("Optimum safety margin rates Sm% (Table 4)", grid(analysis.optimum, "sm_pct", status="status")),
    ]
    points = _point_layout(analysis.optimum)
    if points is not None:
        layouts.append(points)
    rejected = analysis.rejected
    if not rejected.empty:
        summary = (
            rejected.groupby("status", sort=True)
            .agg(trials=("trial_id", "count"), first=("trial_id", "first"), reason=("reason", "first"))
            .reset_index()
        )
        layouts.append(("Rejected trials", summary))
    counts = analysis.trials["status"].value_counts()
    totals = pd.DataFrame({"status": counts.index, "trials": [display(v) for v in counts.to_numpy()]})
    layouts.append(("Trials by status", totals))
    return layouts


OUTSIDE_NOTE = (
    "* the weight W (Ft_s) or the slip grip W / (2 mu) (Fn_s) is past the SMDS's input range: "
    "evaluated unclipped, as MATLAB does"
)


def lift_layouts(lift: pd.DataFrame) -> Layouts:
    """Tables 7 and 8 as the paper lays them out: CoFs down, weights across, rounded; a cell
    whose input lies outside the SMDS's range is marked and the title says what the mark means."""
    note = f"; {OUTSIDE_NOTE}" if lift["outside_range"].any() else ""
    return [
        (f"Sm (gf) of the SMDS lifting derivation (Table 7){note}", grid(lift, "sm_gf", mark="outside_range")),
        (f"Sm% of the SMDS lifting derivation (Table 8){note}", grid(lift, "sm_pct", mark="outside_range")),
    ]


def grasp_layouts(series: pd.DataFrame, summary: pd.DataFrame) -> Layouts:
    """The per-CoF summary and the closed-loop series (Table 6 layout per step), rounded."""
    return [
        ("Closed loop per CoF", displayed(summary, {"cof": 2, "duration_s": 1})),
        ("Closed loop series (Table 6, Figures 12-13)", displayed(series, {"cof": 2, "time_s": 1})),
    ]


def _rate_text(table: pd.DataFrame, rate: str) -> list[str]:
    """Each row's rate with its 95 % interval: 0.372 (0.363-0.382)."""
    columns = (table[f"{rate}_rate"], table[f"{rate}_rate_ci_low"], table[f"{rate}_rate_ci_high"])
    return [f"{display(p, 3)} ({display(lo, 3)}-{display(hi, 3)})" for p, lo, hi in zip(*columns)]


def _p_text(p: float) -> str:
    return display(p, 3) if p >= 0.001 else ("<1e-300" if p < 1e-300 else f"{p:.1e}")


BENCHMARK_COSTS = {  # summary column: (words, decimals)
    "mean_margin_pct": ("Mean held grip over the slip grip (%)", 1),
    "mean_excess_pct": ("Mean excess over the oracle (%)", 1),
    "mean_peak_grip_gf": ("Mean peak grip (gf)", 0),
    "mean_grip_impulse_gfs": ("Mean grip impulse (gf s)", 0),
    "mean_liftoff_s": ("Mean lift-off (s)", 2),
}
CAUSE_WORDS = {"feasible": "Feasible", "never_lifted": "Never lifted", "weight": "Held below the weight"}
CAUSE_WORDS |= {"carry": "Carry", "bump": "Bump", "friction_loss": "Friction loss", "crushed": "Crushed"}


def _benchmark_summary(summary: pd.DataFrame) -> pd.DataFrame:
    table = pd.DataFrame({"controller": summary["controller"]})
    for rate in ("success", "drop", "crush"):
        table[f"{rate.capitalize()} rate"] = _rate_text(summary, rate)
    for column, (words, decimals) in BENCHMARK_COSTS.items():
        table[words] = [display(v, decimals) for v in summary[column]]
    return table


def _benchmark_pairs(paired: pd.DataFrame, reference: str) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "controller": paired["controller"],
            f"Only {reference} dropped": paired["only_reference_dropped"].astype(str),
            "Only this one dropped": paired["only_controller_dropped"].astype(str),
            "Exact McNemar p": [_p_text(p) for p in paired["mcnemar_p"]],
        }
    )


def _benchmark_bands(bands: pd.DataFrame) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "controller": bands["controller"],
            "CoF band": [display(v, 2) for v in bands["cof_band"]],
            "Feasible": bands["feasible"].astype(str),
            "Drop rate": _rate_text(bands, "drop"),
            "Crush rate": _rate_text(bands, "crush"),
            "Mean excess over the oracle (%)": [display(v, 1) for v in bands["mean_excess_pct"]],
        }
    )


def benchmark_layouts(result: BenchmarkResult) -> Layouts:
    """The scenario's parameters; per controller the rates with their 95 % Wilson intervals and the
    grip each cost; the pairs against the reference; failures by cause; rates per CoF band."""
    scenario, summary = result.scenario, result.summary
    n, feasible = int(summary["episodes"].iloc[0]), int(summary["feasible"].iloc[0])
    counts = f"{n} episodes, seed {result.seed}; rates over the {feasible} feasible, with 95 % intervals"
    pairs = f"Paired with {result.reference} on the same feasible episodes (dropped by one of the two only)"
    return [
        (f"Scenario {scenario.name}: {scenario.description}", scenario_parameters(scenario)),
        (f"Controllers on the same {counts}", _benchmark_summary(summary)),
        (pairs, _benchmark_pairs(result.paired, result.reference)),
        ("The feasible episodes' first failure, by cause", result.causes.rename(columns=CAUSE_WORDS).astype(str)),
        ("Per CoF band (centred on the paper's five CoFs)", _benchmark_bands(result.bands)),
    ]


def _interval_text(low: float, high: float, decimals: int = 0) -> str:
    return "—" if np.isnan(low) else f"{display(low, decimals)}-{display(high, decimals)}"


def table9_layout(comparison: Comparison) -> pd.DataFrame:
    """Table 9: rows Human and SMDS for Sm and Sm%, one column per point (weight / CoF); with
    intervals in the human table, a row of each point's bootstrap interval under each Human row."""
    points = comparison.points
    columns = [f"{display(w)} gf / {display(c, 2)}" for w, c in zip(points["weight_gf"], points["cof"])]
    data = []
    for quantity, unit in (("Sm (gf)", "gf"), ("Sm (%)", "pct")):
        data.append(
            {"quantity": quantity, "source": "Human", **dict(zip(columns, map(display, points[f"human_sm_{unit}"])))}
        )
        if comparison.has_intervals:
            bounds = zip(points[f"human_ci_low_{unit}"], points[f"human_ci_high_{unit}"])
            data.append(
                {
                    "quantity": quantity,
                    "source": "Human bootstrap interval",
                    **dict(zip(columns, (_interval_text(*b) for b in bounds))),
                }
            )
        data.append(
            {"quantity": quantity, "source": "SMDS", **dict(zip(columns, map(display, points[f"smds_sm_{unit}"])))}
        )
    return pd.DataFrame(data)


def figures_table(figures: dict[str, float]) -> pd.DataFrame:
    """The error figures as a two-column table in words, two decimals."""
    return pd.DataFrame(
        {
            "figure": [label(name) for name in figures],
            "value": [display(v, 2) if isinstance(v, float) else str(v) for v in figures.values()],
        }
    )


def points_layout(comparison: Comparison) -> pd.DataFrame:
    """Table 9 turned a quarter: one row per point, which fits a terminal."""
    points = comparison.points
    shown = displayed(points[POINT_COLUMNS].rename(columns={"error_pct_points": "error_pct"}), {"cof": 2})
    if comparison.has_intervals:
        bounds = zip(points["human_ci_low_gf"], points["human_ci_high_gf"])
        shown.insert(3, "human_ci_gf", [_interval_text(*b, decimals=1) for b in bounds])
    return shown


def comparison_layouts(comparison: Comparison, wide: bool = True) -> Layouts:
    """Table 9 (the paper's wide layout, or one row per point), error figures, points left out."""
    table9 = table9_layout(comparison) if wide else points_layout(comparison)
    layouts = [
        ("Human against SMDS (Table 9)", table9),
        ("Error figures (SMDS - human)", figures_table(comparison.figures)),
    ]
    if not comparison.left_out.empty:
        layouts.append(("Points left out (no human margin)", displayed(comparison.left_out, {"cof": 2})))
    return layouts


FIT_FIGURES = [
    "mean_abs_error_gf",
    "max_abs_error_gf",
    "rmse_gf",
    "mean_abs_error_pct_points",
    "smds_sm_pct_min",
    "smds_sm_pct_max",
]


def _sets_layouts(design: Design) -> Layouts:
    layouts = []
    for variable in design.system.inputs + design.system.outputs:
        low, high = (display(v, 1) for v in variable.range)
        title = f"{variable.name} sets, range [{low}, {high}] {variable.unit}"
        layouts.append((title, pd.DataFrame({"set": term_ranges(variable)})))
    return layouts


def _methods_layout(design: Design) -> pd.DataFrame:
    columns = {}
    for method in design.methods:
        columns[f"{method.label}, in-sample"] = method.fit
        columns[f"{method.label}, leave-one-out"] = method.cross_validation
    if design.paper_fit is not None:
        columns["paper's SMDS, in-sample"] = design.paper_fit
    table = pd.DataFrame(
        {
            "figure": [label(n) for n in FIT_FIGURES],
            **{name: [display(f[n], 2) for n in FIT_FIGURES] for name, f in columns.items()},
        }
    )
    moves = design.resolution.groupby("system", sort=False)["largest_move_gf"].max()
    shown = {f"{design.label}, in-sample": moves.get("built"), "paper's SMDS, in-sample": moves.get("paper's SMDS")}
    row = {"figure": MOVE_FIGURE} | {
        name: "" if shown.get(name) is None else display(shown[name], 2) for name in columns
    }
    return pd.concat([table, pd.DataFrame([row])], ignore_index=True)


MOVE_FIGURE = "Largest move at 201, 1001 samples or continuous (gf)"


def design_layouts(design: Design) -> Layouts:
    """The sets, the rule table (Table 5 layout, in gf and in words) and each cell's source, the
    fit of the default, --tune and the paper's SMDS side by side, the smoothing choice, the
    monotonicity check and how the output moves with its sampling beside the paper's SMDS, and
    the bootstrap spread when there is one."""
    rules = design.table_gf.copy()
    rules[rules.columns[1:]] = rules[rules.columns[1:]].map(lambda v: display(v, 1))
    weights = ", ".join(f"{m.label} {display(m.smoothing, 2)}" for m in design.methods)
    selection = displayed(design.selection, {c: 2 for c in design.selection.columns})
    layouts = _sets_layouts(design) + [
        ("Rule table: Sm_s (gf) of each cell (Table 5 layout)", rules),
        ("Rule table in words: each cell's Sm_s set, or its two sets and their rule weights", design.rule_words),
        ("Where each cell came from (data: a human point fires it)", design.rule_sources),
        (
            f"Fit against the human points (SMDS - human); built: {design.label}; smoothing: {weights}",
            _methods_layout(design),
        ),
        ("Smoothing chosen by leave-one-point-out (within one standard error of the best, closest fit)", selection),
        ("Output surface on a 61 x 61 grid: falls as Ft_s or Fn_s grows", _monotonicity_layout(design)),
        (RESOLUTION_TITLE, _resolution_layout(design)),
    ]
    if design.spread is not None and design.spread_title is not None:  # a spread always has its title
        layouts.append(
            (
                design.spread_title,
                displayed(
                    design.spread.drop(columns="resamples"),
                    {"cof": 2, "mean_sm_gf": 1, "sd_sm_gf": 1, "low_sm_gf": 1, "high_sm_gf": 1},
                ),
            )
        )
    return layouts


RESOLUTION_TITLE = (
    "The output surface (61 x 61 grid) at other output samplings: largest move from the system's own "
    "(MATLAB's 101 samples), and its falls"
)


def _monotonicity_layout(design: Design) -> pd.DataFrame:
    table = design.monotonicity.copy()
    table["monotone"] = table["monotone"].map(lambda v: "yes" if v else "no")
    return displayed(table, {"largest_fall_gf": 2})


def _resolution_layout(design: Design) -> pd.DataFrame:
    table = design.resolution.copy()
    table["monotone"] = table["monotone"].map(lambda v: "yes" if v else "no")
    shown = displayed(table, {"largest_move_gf": 2, "largest_fall_gf": 2})
    return shown.rename(columns={"output_samples": "Output samples", "largest_move_gf": "Largest move (gf)"})
