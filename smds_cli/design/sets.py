"""What a designed SMDS is built on: its settings, the training points, the Ft_s and Fn_s
partitions (steps 1-2 of :mod:`smds_cli.design.build`), and the trials behind the points when
their subjects are resampled."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from smds_cli.design.defaults import MAX_BOOTSTRAP
from smds_cli.design.output_sets import SYSTEM_KINDS, SystemKind
from smds_cli.design.partitions import optimal_clusters, partition, strictly_increasing
from smds_cli.errors import DesignError, InputDataError, check_settings
from smds_cli.fuzzy.system import Variable
from smds_cli.trials.human_table import usable_points
from smds_cli.trials.margins import round_half_away, slip_grip_force_gf
from smds_cli.trials.optimum import ESTIMATORS, Estimator, OptimumOptions, estimate_optimum
from smds_cli.trials.trial_table import TrialTable

FN_RESOLUTION_GF = 1.0  # Fn_s characteristic points are whole gf, as the paper's are
MAX_SETS = 60  # Ft_s and Fn_s sets together: a table of at most 30 x 30 cells
MATCH_TOLERANCE = 1e-9  # relative: a point's optimum from the trials must be the human table's to this


@dataclass(kw_only=True, frozen=True)
class DesignSettings:
    """How many sets each input gets, the grip limit, the smoothing, the kind of system, and
    the bootstrap.

    ``kind`` is the Mamdani form (the default) or its zero-order Sugeno form, which gives the
    same output (:mod:`smds_cli.design.output_sets`). ``smoothing`` None means chosen by
    leave-one-point-out; ``tune`` means the smallest smoothing (the closest fit the layout
    allows). ``bootstrap`` resamples (seeded by ``seed``, at most MAX_BOOTSTRAP) measure the
    spread of the design's output: of the points, or, given the trials behind them, of the
    subjects, each point's optimum taken by ``estimator`` (None: the paper's lowest-14
    average; it applies only to resampled subjects), with the lowest count, margin resolution
    and quantile of ``optimum`` (how the trial set's points were reduced: the paper's Table 2
    by default, as ``analyze`` reduces them by default).
    """

    ft_sets: int = 5
    fn_sets: int = 7
    grip_limit_gf: float = 2800.0
    tune: bool = False
    smoothing: float | None = None
    bootstrap: int = 0
    seed: int = 0
    estimator: Estimator | None = None
    kind: SystemKind = "mamdani"
    optimum: OptimumOptions = field(default_factory=OptimumOptions)

    def __post_init__(self) -> None:
        check_settings(self, DesignError, ("grip_limit_gf",), {"ft_sets": 3, "fn_sets": 3, "bootstrap": 0, "seed": 0})
        if not np.isfinite(self.grip_limit_gf):
            raise DesignError(f"grip_limit_gf must be a finite number, but got {self.grip_limit_gf}")
        if self.smoothing is not None and not (np.isfinite(self.smoothing) and self.smoothing > 0):
            raise DesignError(f"smoothing must be a positive number, but got {self.smoothing}")
        if self.tune and self.smoothing is not None:
            raise DesignError("tune and smoothing both choose the smoothing: give one of them")
        if self.ft_sets + self.fn_sets > MAX_SETS:
            raise DesignError(f"ft_sets + fn_sets must be at most {MAX_SETS}, but got {self.ft_sets + self.fn_sets}")
        if self.bootstrap > MAX_BOOTSTRAP:
            raise DesignError(
                f"bootstrap must be at most {MAX_BOOTSTRAP:,} resamples (each designs a system; 1000 take "
                f"about 10 s), but got {self.bootstrap:,}"
            )
        if self.kind not in SYSTEM_KINDS:
            raise DesignError(f"kind must be one of {', '.join(SYSTEM_KINDS)}, but got {self.kind!r}")
        if self.estimator is not None and self.estimator not in ESTIMATORS:
            raise DesignError(f"estimator must be one of {', '.join(ESTIMATORS)}, but got {self.estimator!r}")

    @property
    def resampled_estimator(self) -> Estimator:
        """The estimator of the resampled optima: ``estimator``, or the paper's lowest-14 average."""
        return self.estimator or "lowest14"


@dataclass(frozen=True)
class DesignSets:
    """The two input partitions of a design."""

    ft: Variable
    fn: Variable


def training_points(human: pd.DataFrame, settings: DesignSettings) -> pd.DataFrame:
    """The human points with a margin, lightest first and most slippery last, with their slip
    grip force ``fn_gf`` (eq. 6 with Ft_s = W); errors say which settings would do."""
    points = usable_points(human)
    if points.empty:
        raise DesignError("human table: no point has a margin (all are OL, insufficient or missing)")
    weights = np.unique(points["weight_gf"])
    if weights.size < 2:
        raise DesignError(
            f"human table: every point with a margin has the weight {weights[0]:g} gf; "
            "the Ft_s sets need at least two tested weights"
        )
    slip = np.minimum(slip_grip_force_gf(points["weight_gf"], points["cof"]), settings.grip_limit_gf)
    forces, counts = np.unique(slip, return_counts=True)
    # Leave-one-point-out designs without each point: leaving out a force no other point has
    # leaves one fewer to cluster.
    distinct, in_every_fold = forces.size, forces.size - int((counts == 1).any())
    if in_every_fold < settings.fn_sets - 1:
        fix = f"use {in_every_fold + 1} Fn_s sets or fewer" if in_every_fold + 1 >= 3 else "add points"
        raise DesignError(
            f"human table: {len(points)} point(s) with a margin have {distinct} distinct slip force(s) "
            f"W / (2 mu) ({in_every_fold} once leave-one-point-out leaves one out), but "
            f"{settings.fn_sets} Fn_s sets need at least {settings.fn_sets - 1} (fewer points than sets): {fix}"
        )
    points = points.sort_values(["weight_gf", "cof"], ascending=[True, False], kind="stable").reset_index(drop=True)
    return points.assign(fn_gf=slip_grip_force_gf(points["weight_gf"], points["cof"]))


def _ft_points(weights: np.ndarray, count: int) -> np.ndarray:
    tested = np.unique(weights)
    inner = tested if tested.size == count - 1 else np.linspace(tested.min(), tested.max(), count - 1)
    first = max(0.0, inner[0] - (inner[1] - inner[0]))
    return strictly_increasing(np.r_[first, inner], 0.0)


def _fn_points(slip_gf: np.ndarray, count: int, grip_limit_gf: float) -> np.ndarray:
    """Cluster centres of the slip forces' logarithms (the forces span a decade, and the
    paper's Fn_s sets widen as Fn_s grows), in whole gf, increasing, below the grip limit."""
    centres = np.exp(optimal_clusters(np.log(np.minimum(slip_gf, grip_limit_gf)), count - 1))
    inner = round_half_away(centres, FN_RESOLUTION_GF)
    floor = 0.0
    for index in range(inner.size):  # each point at least one resolution above the previous
        inner[index] = floor = max(inner[index], floor + FN_RESOLUTION_GF)
    ceiling = grip_limit_gf
    for index in range(inner.size - 1, -1, -1):  # and below the next and the grip limit
        inner[index] = ceiling = min(inner[index], ceiling - FN_RESOLUTION_GF)
    return np.r_[inner, grip_limit_gf]


def design_sets(points: pd.DataFrame, settings: DesignSettings) -> DesignSets:
    """Steps 1-2: the Ft_s and Fn_s partitions from the training points, open below (an input
    a little under 0 gf gets the lowest sets' answer, as one past the range the highest's)."""
    ft_points = _ft_points(points["weight_gf"].to_numpy(float), settings.ft_sets)
    ft = partition("Ft_s", ft_points, (0.0, float(ft_points[-1])), open_below=True)
    fn_points = _fn_points(points["fn_gf"].to_numpy(float), settings.fn_sets, settings.grip_limit_gf)
    fn = partition("Fn_s", fn_points, (0.0, settings.grip_limit_gf), open_below=True)
    return DesignSets(ft, fn)


def _check_same_points(human: pd.DataFrame, table: TrialTable) -> None:
    """The human table's points (every status) must be exactly those the trials were made at."""
    given = table.trials.dropna(subset=["weight_gf", "cof"])
    trial_points = set(zip(given["weight_gf"], given["cof"]))
    human_points = set(zip(human["weight_gf"].astype(float), human["cof"].astype(float)))
    for missing, found in ((human_points - trial_points, "no trial"), (trial_points - human_points, "trials")):
        if missing:
            weight, cof = min(missing)
            where = "a point of the human table" if found == "no trial" else "a point the human table does not have"
            raise InputDataError(
                f"{table.source}: {found} at {weight:g} gf / {cof:g}, {where}: "
                "the two must come from one smds analyze run"
            )


def matched_trials(
    human: pd.DataFrame, points: pd.DataFrame, table: TrialTable, settings: DesignSettings
) -> pd.DataFrame:
    """The ok trials behind the training ``points`` of ``human``, once the trials are shown to be
    the table's: the same points, and at each training point as many ok trials as it used,
    giving its optimum by ``settings.estimator``."""
    _check_same_points(human, table)
    ok = table.ok
    estimator = settings.resampled_estimator
    options = dataclasses.replace(settings.optimum, estimator=estimator)
    for point in points.itertuples(index=False):
        margins = ok.loc[(ok["weight_gf"] == point.weight_gf) & (ok["cof"] == point.cof), "sm_gf"].to_numpy(float)
        optimum = estimate_optimum(margins, options)[0]
        agrees = abs(optimum - point.sm_gf) <= MATCH_TOLERANCE * max(1.0, abs(point.sm_gf))
        if margins.size != point.n_used or not agrees:
            raise InputDataError(
                f"{table.source}: at {point.weight_gf:g} gf / {point.cof:g} its {margins.size} ok trial(s) give a "
                f"{estimator} optimum of {optimum:.2f} gf, but the human table has {point.sm_gf:.2f} gf from "
                f"{point.n_used:g}: the two must come from one analysis (lowest 14, resolution_gf 1, "
                "keep_implausible off) and the estimator must be that analysis's"
            )
    return ok
