"""``smds plot``: gather what one figure needs (a fuzzy system, a simulation CSV, a trial set),
draw it with :mod:`smds_cli.output.figures` and write it to a file."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from smds_cli.control.benchmark import DEFAULT_EPISODES, TRADEOFF_MARGINS, run_benchmark, summarise_episodes
from smds_cli.control.closed_loop import GRASP_COLUMNS, simulate_grasp
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers
from smds_cli.control.episode_table import read_episode_table
from smds_cli.control.scenarios import load_scenario
from smds_cli.datasets import dataset_path, table1_margins
from smds_cli.errors import InputDataError, TrialRejected, brief_names, shown
from smds_cli.files import write_together
from smds_cli.fuzzy.loading import load_fis
from smds_cli.output.benchmark_figures import plot_benchmark
from smds_cli.output.figure_files import DEFAULT_LOOK, FigureLook, figure_path, write_figure
from smds_cli.output.figures import (
    force_text,
    plot_closed_loop,
    plot_comparison,
    plot_control_surface,
    plot_every_output,
    plot_margin_distribution,
    plot_memberships,
    plot_trial,
)
from smds_cli.paper.comparison import compare
from smds_cli.paper.defaults import PlotKind  # noqa: F401  (re-exported: defined once there)
from smds_cli.trials.analysis import analyse_trial_set
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.logs import read_log
from smds_cli.trials.manifest import read_manifest
from smds_cli.trials.rig import trial_set_rig
from smds_cli.trials.trial import AnalysisOptions, measure_trial
from smds_cli.user_tables import read_csv_table

ANALYSIS_OPTIONS = ("baseline_s", "hold_s", "grip")  # as smds analyze's, so a figure shows what it measured

# The options each kind uses; giving another is an error, not silently ignored.
KIND_OPTIONS: dict[str, tuple[str, ...]] = {
    "memberships": ("fis", "variable"),
    "surface": ("fis", "inputs", "output"),
    "heatmap": ("fis", "inputs", "output"),
    "loop": ("fis", "series", "quantity", "output"),
    "comparison": ("fis", "human", "quantity", "output"),
    "trial": ("trials", "trial_id", *ANALYSIS_OPTIONS),
    "margins": ("trials", "weight_gf", "cof", *ANALYSIS_OPTIONS),
    "benchmark": ("episodes",),
}


def check_figure_path(path: Path, file_format: str | None = None) -> Path:
    """A figure's file name: .png, .svg or .pdf, or given that suffix by ``file_format``
    (checked before any work)."""
    return figure_path(path, file_format)


def save(ax, path: Path, look: FigureLook = DEFAULT_LOOK) -> Path:
    """Write the Axes' figure to ``path`` (format from the suffix), atomically."""
    return save_all([(ax, path)], look)[0]


def save_all(figures: list[tuple[object, Path]], look: FigureLook = DEFAULT_LOOK) -> list[Path]:
    """Write several figures as one: all of them or, on any failure, none (the old files stay)."""

    def writer(ax, path: Path):
        return lambda temporary: write_figure(ax.figure, temporary, path.suffix.lower().lstrip("."), look)

    for _, path in figures:
        check_figure_path(path)
    return write_together([(path, writer(ax, path)) for ax, path in figures])


def file_stems(names: list[str]) -> list[str]:
    """A file-name part per name: characters other than letters, digits, '.', '-' and '_' become
    '_' (a variable named Sm/s must not name a folder), at most 60 of them, no leading dot, and
    a number appended where two would be equal."""
    stems = [re.sub(r"[^A-Za-z0-9._-]", "_", name)[:60].lstrip(".") or "variable" for name in names]
    counts = Counter(stem.casefold() for stem in stems)  # equal up to case is one file on some disks
    return [f"{stem}_{k}" if counts[stem.casefold()] > 1 else stem for k, stem in enumerate(stems, start=1)]


def _series(path: Path | None, fis: str, output: str | None = None) -> pd.DataFrame:
    """The closed loop's series: run it, or read a ``smds simulate --mode grasp --format csv``
    (every value present finite)."""
    if path is None:
        return simulate_grasp(load_fis(fis), output=output)
    if output is not None:
        raise InputDataError("--output: not used with --series (the series already holds the margins)")
    table = read_csv_table(path, InputDataError)
    missing = [c for c in GRASP_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(
            f"{path}: missing column(s) {', '.join(missing)} (expected smds simulate --mode grasp output)"
        )
    numbers = table[GRASP_COLUMNS].apply(pd.to_numeric, errors="coerce")
    bad = (numbers.isna() & table[GRASP_COLUMNS].notna()) | np.isinf(numbers.to_numpy(float))
    if bad.to_numpy().any():
        row, column = np.argwhere(bad.to_numpy())[0]
        found = shown(str(table[GRASP_COLUMNS[column]].iloc[row]))
        raise InputDataError(
            f"{path}: row {row + 2}, column {GRASP_COLUMNS[column]}: expected a finite number, but got {found}"
        )
    if numbers.dropna(subset=["sm_gf"]).empty:
        raise InputDataError(f"{path}: no step with a margin to draw")
    return numbers


def _margins(
    trials: Path | None, weight_gf: float | None, cof: float | None, options: AnalysisOptions
) -> tuple[np.ndarray, str]:
    if trials is None:
        table = table1_margins()
        return table["sm_gf"].to_numpy(), "Table 1: 300 gf, mu_s 0.55"
    if (weight_gf is None) != (cof is None):
        raise InputDataError("--weight-gf and --cof name a point together: give both, or neither for the first")
    analysis = analyse_trial_set(trials, options)
    ok = analysis.trials[analysis.trials["status"] == "ok"]
    if ok.empty:
        raise InputDataError(f"{trials}: no trial gave a margin (see smds analyze for the reasons)")
    if weight_gf is None or cof is None:
        weight_gf, cof = float(ok["weight_gf"].iloc[0]), float(ok["cof"].iloc[0])
    point = ok[(ok["weight_gf"] == weight_gf) & (ok["cof"] == cof)]
    if point.empty:
        raise InputDataError(f"{trials}: no analysed trial at {weight_gf:g} gf / {cof:g}")
    return point["sm_gf"].to_numpy(), f"{weight_gf:g} gf, mu_s {cof:g}"


def _benchmark(episodes: Path | None) -> tuple[pd.DataFrame, pd.DataFrame, list[str]]:
    """Summary and groups of a benchmark's episodes CSV, or of the default benchmark with fixed:K
    from 0.05 to 1 added for the trade-off curve; and the controllers the group panels show (all,
    or when there are more than eight, all but the fixed:K other than 0.1, 0.2 and 0.4)."""
    if episodes is None:
        labels = DEFAULT_CONTROLLERS.split(",")
        labels += [f"fixed:{k:g}" for k in TRADEOFF_MARGINS if f"fixed:{k:g}" not in labels]
        result = run_benchmark(
            parse_controllers(",".join(labels)), load_scenario(), DEFAULT_EPISODES, keep_episodes=False
        )
        summary, groups = result.summary, result.groups
    else:
        summary, groups = summarise_episodes(read_episode_table(episodes))
    labels = list(summary["controller"])
    if len(labels) > 8:
        labels = [c for c in labels if not c.startswith("fixed:") or c in ("fixed:0.1", "fixed:0.2", "fixed:0.4")]
    return summary, groups, labels


def _trial_figure(trials: Path | None, trial_id: str | None, options: AnalysisOptions):
    """One trial drawn with its events and margin, or, if the analysis rejects it, its raw
    readings; the status in the title, a reason in a note below the axes (a log that cannot be
    read is a one-line error)."""
    folder = Path(trials) if trials is not None else dataset_path("demo")
    manifest = read_manifest(folder)
    table = manifest.table
    rows = table if trial_id is None else table[table["trial_id"] == trial_id]
    if rows.empty:
        raise InputDataError(f"{folder}: no trial {trial_id!r}")
    if rows.index[0] in manifest.problems:
        raise InputDataError(f"{manifest.path}: {manifest.problems[rows.index[0]]}")
    row = rows.iloc[0]
    rig = trial_set_rig(folder)
    try:
        log = read_log(folder / row["file"], rig)
    except TrialRejected as rejected:  # nothing to draw: say which trial and why
        raise InputDataError(f"{folder}: trial {row['trial_id']}: {rejected.status}: {rejected.reason}") from None
    try:
        measures = measure_trial(log, row["weight_gf"], row["cof"], options, rig.liftoff)
    except TrialRejected as rejected:  # the status in the title, the reason in a note below the axes
        return plot_trial(log, None, title=f"Trial {row['trial_id']}: {rejected.status}", note=rejected.reason)
    values = measures.values
    margin = f"Sm = {force_text(values['sm_gf'])} gf at lift-off" if np.isfinite(values["sm_gf"]) else "no margin"
    title = f"Trial {row['trial_id']}: {values['status']}, {margin}"
    return plot_trial(log, measures, title=title, note=values["reason"] or None)


def draw(
    kind: str,
    out: Path,
    fis: str | None = None,
    variable: str | None = None,
    series: Path | None = None,
    quantity: str | None = None,
    human: Path | None = None,
    trials: Path | None = None,
    trial_id: str | None = None,
    weight_gf: float | None = None,
    cof: float | None = None,
    episodes: Path | None = None,
    baseline_s: float | None = None,
    hold_s: float | None = None,
    grip: str | None = None,
    inputs: tuple[str, str] | None = None,
    output: str | None = None,
    look: FigureLook = DEFAULT_LOOK,
    file_format: str | None = None,
) -> list[Path]:
    """Draw ``kind`` and write it to ``out``; memberships of every variable go to one file each,
    written together (all or none). Options the kind does not use must be None (KIND_OPTIONS);
    ``fis`` defaults to ``paper``, ``quantity`` to ``sm_gf``, a surface's ``inputs`` to the
    system's first two and its ``output`` to every output of a system of several (one panel
    each; a loop's and a comparison's to Sm_s or the only one), and the trial analysis's
    options to smds analyze's defaults. ``look`` sets every kind's resolution and size, and
    ``file_format`` its format (``out`` without a suffix gets it; another suffix is an error)."""
    given = dict(fis=fis, variable=variable, series=series, quantity=quantity, human=human, trials=trials,
                 trial_id=trial_id, weight_gf=weight_gf, cof=cof, episodes=episodes, baseline_s=baseline_s,
                 hold_s=hold_s, grip=grip, inputs=inputs, output=output)  # fmt: skip
    if kind not in KIND_OPTIONS:
        raise InputDataError(f"expected a plot kind in {', '.join(KIND_OPTIONS)}, but got {kind!r}")
    unused = [name for name, value in given.items() if value is not None and name not in KIND_OPTIONS[kind]]
    if unused:
        raise InputDataError(f"--{unused[0].replace('_', '-')}: not used by plot {kind}")
    if (quantity or "sm_gf") not in ("sm_gf", "sm_pct"):
        raise InputDataError(f"--quantity: expected sm_gf or sm_pct, but got {quantity!r}")
    chosen: dict[str, Any] = {name: given[name] for name in ANALYSIS_OPTIONS if given[name] is not None}
    analysis = AnalysisOptions(**chosen)
    rest = {name: value for name, value in given.items() if name not in ANALYSIS_OPTIONS}
    defaults: dict[str, Any] = {"fis": fis or "paper", "quantity": quantity or "sm_gf", "analysis": analysis}
    target = check_figure_path(Path(out), file_format)
    return save_all(_draw(kind, target, **{**rest, **defaults}), look)


def _memberships(system, variable: str | None, out: Path) -> list[tuple[object, Path]]:
    """Every variable's sets (or the one named), one file each, all drawn before any is written."""
    everything = system.inputs + system.outputs
    chosen = [k for k, v in enumerate(everything) if variable in (None, v.name)]
    if not chosen:
        names = brief_names([v.name for v in everything])
        raise InputDataError(f"no variable {shown(variable)} in {system.name} (it has {names})")
    input_names = tuple(v.name for v in system.inputs)
    if len(chosen) == 1:
        return [(plot_memberships(everything[chosen[0]], input_names=input_names), out)]
    stems = file_stems([v.name for v in everything])
    named = input_names
    return [(plot_memberships(everything[k], input_names=named), out.with_name(f"{out.stem}_{stems[k]}{out.suffix}"))
            for k in chosen]  # fmt: skip


def _draw(kind: str, out: Path, fis: str, variable, series, quantity: str, human, trials, trial_id, weight_gf, cof,
          episodes, analysis: AnalysisOptions, inputs, output) -> list[tuple[object, Path]]:  # fmt: skip
    """The figures of ``kind``, each with the file it goes to (nothing written yet)."""
    if kind == "memberships":
        return _memberships(load_fis(fis), variable, out)
    if kind in ("surface", "heatmap"):
        system = load_fis(fis)
        if output is None and len(system.outputs) > 1:  # every output, one panel each
            return [(plot_every_output(system, style=kind, inputs=inputs)[0], out)]
        return [(plot_control_surface(system, style=kind, inputs=inputs, output=output), out)]
    if kind == "loop":
        return [(plot_closed_loop(_series(series, fis, output), quantity), out)]
    if kind == "comparison":
        table = read_human_table(human if human is not None else dataset_path("paper", "human_optimum.csv"))
        return [(plot_comparison(compare(load_fis(fis), table, output).points, quantity), out)]
    if kind == "trial":
        return [(_trial_figure(trials, trial_id, analysis), out)]
    if kind == "benchmark":
        summary, groups, shown = _benchmark(episodes)
        return [(plot_benchmark(summary, groups, shown)[0], out)]
    margins, title = _margins(trials, weight_gf, cof, analysis)
    return [(plot_margin_distribution(margins, title=title), out)]
