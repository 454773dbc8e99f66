"""Designing an SMDS from human margins (``smds build-fis``): sets, a monotone rule table fitted
to the points, the smoothing chosen by leave-one-point-out, and how well it all fits.

The paper drew its sets and 35 rules by hand from 15 human optima (Tables 3-5). Here:

1. Ft_s: a Ruspini partition (shoulder, triangles, shoulder) on the tested weights, with a
   shoulder below the lightest mirrored about the next: the paper's five sets on its range,
   the lowest's foot at -inf as the highest's is at +inf.
2. Fn_s: a Ruspini partition (open below, as Ft_s) on the centres of an optimal 1-D clustering
   of the logarithms of the slip forces W / (2 mu) (eq. 6 with Ft_s = W), in whole gf, ending
   at the grip limit.
3. The layout: AND prod, the paper's seven Sm_s sets as equal triangles evenly spaced over the
   table's values, implication prod, aggregation sum, centroid. The output is then the bilinear
   interpolation of the rule table at 101, 201 or 1001 output samples and without samples, and
   monotone in both inputs whenever the table is (:mod:`smds_cli.design.monotone` has the
   proof); ``kind="sugeno"`` writes the same rules as a zero-order Sugeno system (wtaver).
4. The table: a least-absolute-deviation fit to the points, non-decreasing along both inputs,
   pulled towards a smooth surface by a smoothing weight (:mod:`smds_cli.design.table_fit`).
5. The weight: leave-one-point-out over SMOOTHING_GRID (:mod:`smds_cli.design.validation`);
   ``tune`` takes the smallest weight instead, the closest fit.
6. Each cell written with the seven sets: one rule, or two with neighbouring sets and weights
   that share the cell's value between them (:mod:`smds_cli.design.output_sets`).

With a bootstrap the design is made again on resampled human tables: of the points (how the
design depends on which are present) or, given the trials behind the table, of the subjects
(the human optima's uncertainty, the cluster bootstrap of :mod:`smds_cli.trials.bootstrap`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd

from smds_cli.design.fit import fit_figures, prediction_figures
from smds_cli.design.monotone import surface_monotonicity
from smds_cli.design.output_sets import cell_words
from smds_cli.design.partitions import characteristic_points
from smds_cli.design.resolution import resolution_table
from smds_cli.design.sets import DesignSets, DesignSettings, matched_trials, training_points
from smds_cli.design.table_fit import cell_strengths
from smds_cli.design.validation import (
    SMOOTHING_GRID,
    TUNED_SMOOTHING,
    Progress,
    Sweep,
    choose_smoothing,
    design_spread,
    selection_table,
    subject_spread,
    sweep,
)
from smds_cli.errors import DesignError
from smds_cli.files import check_output_file, write_texts_together
from smds_cli.fuzzy import fis_file, json_file
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.bootstrap import resampled_optima
from smds_cli.trials.trial_table import TrialTable

DEFAULT_LABEL = "default"
# what check_bootstrap_source's messages begin with, in the settings' names (a CLI maps them to its options)
TRIALS_NEED_BOOTSTRAP = "a trial table needs bootstrap > 0"
ESTIMATOR_NEEDS_TRIALS = "an estimator needs a trial table"
USE_QUANTILE = "use the quantile estimator (on a human table of quantile optima)"
RESAMPLE_SUBJECTS = "resampling the subjects' trials gives that"
TUNED_LABEL = "tune"
SpreadOf = Literal["points", "subjects"]
SPREAD_TITLES = {
    "points": "Spread of the design over {n} bootstrap resamples of the points: how it depends on which "
    "points are present (design sensitivity), not the human optima's uncertainty "
    f"({RESAMPLE_SUBJECTS})",
    "subjects": "Spread of the design over {n} bootstrap resamples of the subjects ({estimator} optima of "
    "their trials): the human optima's uncertainty carried through the design",
}
LOWEST14_SPREAD_NOTE = (
    "the lowest-14 average of a resample of the subjects sits higher than the table's (a resample "
    "repeats people, so its 14 lowest distinct margins reach further up): read the spread as the "
    f"resampling spread, not a 95 % interval, or {USE_QUANTILE}"
)


@dataclass(frozen=True)
class MethodFit:
    """One way of choosing the smoothing, its system and its error figures (SMDS - human)
    in-sample and by leave-one-point-out."""

    label: str
    smoothing: float
    system: FuzzySystem
    fit: dict[str, float]
    cross_validation: dict[str, float]


@dataclass(kw_only=True, frozen=True)
class Design:
    """A designed SMDS, how it was chosen and how well it fits.

    ``label`` names the method built, one of ``methods``: the default, ``tune`` and any given
    smoothing side by side. ``table_gf``, ``rule_words`` and ``rule_sources`` have Table 5's
    layout (each cell's Sm in gf; its Sm_s sets and their weights; 'data' where a human point
    fires the cell, 'surface' where only the smooth surface and the layout set it);
    ``selection`` the leave-one-out figures of every candidate weight; ``monotonicity`` the
    built system and the reference on a 61 x 61 grid, and ``resolution`` both at several output
    samplings (:func:`smds_cli.design.resolution.resolution_table`); ``spread`` the bootstrap
    spread, if asked,
    with what was resampled (``spread_of``), its title and what a reader of it must know.
    """

    system: FuzzySystem
    label: str
    smoothing: float
    table_gf: pd.DataFrame
    rule_words: pd.DataFrame
    rule_sources: pd.DataFrame
    fit: dict[str, float]
    cross_validation: dict[str, float]
    paper_fit: dict[str, float] | None
    methods: tuple[MethodFit, ...]
    selection: pd.DataFrame
    monotonicity: pd.DataFrame
    resolution: pd.DataFrame
    spread: pd.DataFrame | None = None
    spread_of: SpreadOf | None = None
    spread_title: str | None = None
    notes: tuple[str, ...] = ()


def _candidates(settings: DesignSettings) -> tuple[float, ...]:
    known = SMOOTHING_GRID + (TUNED_SMOOTHING,)
    return known + (() if settings.smoothing is None or settings.smoothing in known else (settings.smoothing,))


def _offset(progress: Progress, offset: int, total: int) -> Progress:
    """A callback reporting one phase's progress as part of the whole."""
    if progress is None:
        return None
    return lambda done, _: progress(offset + done, total)


def _method(result: Sweep, points: pd.DataFrame, label: str, index: int) -> MethodFit:
    return MethodFit(
        label,
        result.smoothings[index],
        result.systems[index],
        prediction_figures(points, result.in_sample_gf[index]),
        prediction_figures(points, result.left_out_gf[index]),
    )


def _methods(result: Sweep, points: pd.DataFrame, settings: DesignSettings) -> tuple[tuple[MethodFit, ...], int]:
    """The default, tuned and (if given) smoothing fits, and which of them was asked for."""
    human = points["sm_gf"].to_numpy(float)
    default = choose_smoothing(result, human, range(len(SMOOTHING_GRID)))
    methods = [
        _method(result, points, DEFAULT_LABEL, default),
        _method(result, points, TUNED_LABEL, len(SMOOTHING_GRID)),
    ]
    if settings.smoothing is not None:
        index = result.smoothings.index(settings.smoothing)
        methods.append(_method(result, points, f"smoothing {settings.smoothing:g}", index))
        return tuple(methods), 2
    return tuple(methods), 1 if settings.tune else 0


def _cell_tables(system: FuzzySystem, sets: DesignSets, points: pd.DataFrame) -> tuple[pd.DataFrame, ...]:
    """Each cell's Sm (gf), its sets in words and where it came from, in Table 5's layout."""
    ft, fn = system.inputs
    values = system.evaluate(
        np.array([(x, y) for x in characteristic_points(ft) for y in characteristic_points(fn)], dtype=float)
    )[:, 0]
    shape = (len(ft.terms), len(fn.terms))
    reached = (cell_strengths(sets, points["weight_gf"], points["fn_gf"]) > 0).any(axis=0).reshape(shape)
    label = f"{ft.name} \\ {fn.name}"
    columns = [t.name for t in fn.terms]
    table = pd.DataFrame(values.reshape(shape), columns=columns)
    sources = pd.DataFrame(np.where(reached, "data", "surface"), columns=columns)
    words = pd.DataFrame(cell_words(system), columns=columns)
    for frame in (table, words, sources):
        frame.insert(0, label, [t.name for t in ft.terms])
    return table, words, sources


def monotonicity_table(systems: dict[str, FuzzySystem], resolution: int = 61) -> pd.DataFrame:
    """Whether each system's output rises with both inputs on a resolution x resolution grid."""
    rows = []
    for label, system in systems.items():
        found = surface_monotonicity(system, resolution)
        ft, fn, along = found.where
        rows.append(
            {
                "system": label,
                "grid": f"{resolution} x {resolution}",
                "steps": found.n_steps,
                "falls": found.n_falls,
                "largest_fall_gf": found.largest_fall_gf,
                "where": f"{along} rising from Ft_s {ft:.0f}, Fn_s {fn:.0f}" if found.n_falls else "",
                "monotone": found.monotone,
            }
        )
    return pd.DataFrame(rows)


def check_bootstrap_source(settings: DesignSettings, with_trials: bool) -> None:
    """Refuse, before anything is read or designed, trials without a bootstrap to resample them
    for, or an estimator without trials to take optima of."""
    if with_trials and not settings.bootstrap:
        raise DesignError(f"{TRIALS_NEED_BOOTSTRAP}: the trials are read only to resample their subjects")
    if settings.estimator is not None and not with_trials:
        raise DesignError(f"{ESTIMATOR_NEEDS_TRIALS}: it takes each point's optimum of the resampled trials")


def _subject_optima(
    human: pd.DataFrame, points: pd.DataFrame, trials: TrialTable, settings: DesignSettings
) -> np.ndarray:
    """(resamples, points) optima of the training points over resamples of the subjects, drawn
    as ``smds analyze --bootstrap`` draws them, once the trials are shown to be the table's."""
    ok = matched_trials(human, points, trials, settings)
    options = settings.optimum
    return resampled_optima(
        ok,
        points,
        settings.resampled_estimator,
        settings.bootstrap,
        settings.seed,
        options.lowest,
        options.resolution_gf,
        options.quantile,
    )


def _spread(
    points: pd.DataFrame,
    optima_gf: np.ndarray | None,
    sets: DesignSets,
    smoothing: float,
    settings: DesignSettings,
    progress: Progress,
) -> tuple[pd.DataFrame, SpreadOf, str, tuple[str, ...]]:
    """The bootstrap spread of the chosen design, what was resampled, the title and the notes."""
    if optima_gf is None:
        spread = design_spread(points, sets, smoothing, settings.bootstrap, settings.seed, progress)
        return spread, "points", SPREAD_TITLES["points"].format(n=int(spread["resamples"].iloc[0])), ()
    estimator = settings.resampled_estimator
    spread = subject_spread(points, optima_gf, sets, smoothing, progress)
    title = SPREAD_TITLES["subjects"].format(n=int(spread["resamples"].iloc[0]), estimator=estimator)
    return spread, "subjects", title, (LOWEST14_SPREAD_NOTE,) if estimator == "lowest14" else ()


def build_fis(
    human: pd.DataFrame,
    settings: DesignSettings | None = None,
    reference: FuzzySystem | None = None,
    progress: Progress = None,
    trials: TrialTable | None = None,
) -> Design:
    """Design an SMDS from a human optimum table and report how it fits, in-sample and by
    leave-one-point-out, beside ``reference`` (the paper's SMDS) on the same points.

    ``settings`` default to DesignSettings(); ``progress(done, total)`` hears of each left-out
    point and each bootstrap resample. With ``trials`` (the trials.csv the table was made from)
    the bootstrap resamples the subjects instead of the points.
    """
    settings = settings if settings is not None else DesignSettings()
    check_bootstrap_source(settings, trials is not None)
    points = training_points(human, settings)
    optima = _subject_optima(human, points, trials, settings) if trials is not None else None
    total = len(points) + settings.bootstrap
    result = sweep(points, settings, _candidates(settings), _offset(progress, 0, total))
    methods, built = _methods(result, points, settings)
    chosen = methods[built]
    table_gf, words, sources = _cell_tables(chosen.system, result.sets, points)
    default = result.smoothings.index(methods[0].smoothing)
    selection = selection_table(result, points["sm_gf"].to_numpy(float), range(len(SMOOTHING_GRID)), default)
    checked = {"built": chosen.system} | ({"paper's SMDS": reference} if reference is not None else {})
    spread = spread_of = title = None
    notes: tuple[str, ...] = ()
    if settings.bootstrap:
        spread_progress = _offset(progress, len(points), total)
        spread, spread_of, title, notes = _spread(
            points, optima, result.sets, chosen.smoothing, settings, spread_progress
        )
    return Design(
        system=chosen.system,
        label=chosen.label,
        smoothing=chosen.smoothing,
        table_gf=table_gf,
        rule_words=words,
        rule_sources=sources,
        fit=chosen.fit,
        cross_validation=chosen.cross_validation,
        paper_fit=fit_figures(reference, points) if reference is not None else None,
        methods=methods,
        selection=selection,
        monotonicity=monotonicity_table(checked),
        resolution=resolution_table(checked),
        spread=spread,
        spread_of=spread_of,
        spread_title=title,
        notes=notes,
    )


def check_output_paths(
    json_path: str | os.PathLike, fis_path: str | os.PathLike, names: tuple[str, str] = ("json_path", "fis_path")
) -> None:
    """Refuse, before anything is designed or written, output names that cannot be written
    (``names``: what a message calls the two, such as a command's options)."""
    for path, suffix, option in ((Path(json_path), ".json", names[0]), (Path(fis_path), ".fis", names[1])):
        if path.suffix.lower() != suffix:
            raise DesignError(f"{option} {path}: expected a {suffix} file name")
        check_output_file(path, option=option, error=DesignError)


def write_system_files(system: FuzzySystem, json_path: str | os.PathLike, fis_path: str | os.PathLike) -> list[Path]:
    """Write the system as smds JSON and MATLAB .fis: both files, or neither if either fails."""
    return write_texts_together([(Path(json_path), json_file.dumps(system)), (Path(fis_path), fis_file.dumps(system))])
