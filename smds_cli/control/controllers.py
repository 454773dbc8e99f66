"""The grip controllers the benchmark puts side by side, each vectorised over episodes.

Margin policies say how much grip to add at a slip point (Ft_s, Fn_s), the paper's loop
(Figure 11): ``paper`` and any .fis/.json SMDS, ``fixed:K`` (K x the slip grip Fn_s) and
``human`` (the human optimum of Tables 3-4). Two controllers work otherwise: ``reactive`` (a
slip-triggered grip increase after Romano et al. 2011) and ``oracle`` (knows the object and the
disturbances; the lower bound on grip).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.datasets import dataset_path
from smds_cli.errors import InputDataError
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.loading import PRESETS, load_fis
from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_columns, slip_point_inputs
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.human_table import read_human_table, usable_points
from smds_cli.trials.margins import safety_margin_pct

DEFAULT_CONTROLLERS = "paper,fixed:0.1,fixed:0.2,fixed:0.4,human,reactive,oracle"
CONTROLLER_FORMS = (
    "paper (the paper's SMDS), a .fis or .json file, fixed:K (K x the slip grip, e.g. fixed:0.2), "
    "human or human:FILE (a human optimum table), reactive or reactive:latency_s=L:gain_per_s=G, oracle"
)


@dataclass(frozen=True)
class FuzzyMargin:
    """An SMDS: the margin is its output ``output`` (default Sm_s, or its only output) at
    (Ft_s, Fn_s); inputs and output matched by name."""

    label: str
    system: FuzzySystem = field(repr=False)
    output: str | None = None

    def __post_init__(self) -> None:
        slip_point_columns(self.system)
        margin_output_index(self.system, self.output)

    def margin_gf(self, ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
        inputs = slip_point_inputs(self.system, ft_gf, fn_gf)
        column = margin_output_index(self.system, self.output)
        return evaluate(self.system, inputs, warn=False, keep_firing=False).outputs[:, column]


@dataclass(frozen=True)
class FixedMargin:
    """A constant share of the slip grip: K x Fn_s (the 10-40 % margins robot grippers use)."""

    label: str
    fraction: float

    def margin_gf(self, ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
        return self.fraction * np.asarray(fn_gf, dtype=float)


@dataclass(frozen=True)
class HumanMargin:
    """The human optimum Sm% (Tables 3-4), interpolated at the slip point's estimated weight
    Ft_s and friction Ft_s / (2 Fn_s) (eq. 6), times the slip grip Fn_s.

    Per CoF of the table, Sm% is linear in the weight between its points; between CoFs, linear in
    log mu; constant beyond the table's ends (its OL cells take the nearest weight's value). Sm%
    is eq. 7 on the table's Sm, so at a table point the margin is that point's Sm exactly.
    """

    label: str
    log_cofs: np.ndarray = field(repr=False)
    weights_gf: tuple[np.ndarray, ...] = field(repr=False)
    sm_pct: tuple[np.ndarray, ...] = field(repr=False)

    @classmethod
    def from_table(cls, label: str, table: pd.DataFrame) -> HumanMargin:
        points = usable_points(table)
        if points.empty:
            raise InputDataError(f"{label}: the human table has no point with a margin")
        pct = safety_margin_pct(points["sm_gf"], points["weight_gf"], points["cof"])
        rows = sorted(points.assign(pct=pct).groupby("cof"), key=lambda item: item[0])
        weights = tuple(row.sort_values("weight_gf")["weight_gf"].to_numpy(float) for _, row in rows)
        pcts = tuple(row.sort_values("weight_gf")["pct"].to_numpy(float) for _, row in rows)
        return cls(label, np.log([cof for cof, _ in rows]), weights, pcts)

    def sm_pct_at(self, weight_gf: np.ndarray, cof: np.ndarray) -> np.ndarray:
        """The interpolated human Sm% at (weight, CoF)."""
        by_row = np.stack([np.interp(weight_gf, w, p) for w, p in zip(self.weights_gf, self.sm_pct)])
        if self.log_cofs.size == 1:
            return by_row[0]
        log_cof = np.clip(np.log(cof), self.log_cofs[0], self.log_cofs[-1])
        upper = np.clip(np.searchsorted(self.log_cofs, log_cof), 1, self.log_cofs.size - 1)
        lower = upper - 1
        share = (log_cof - self.log_cofs[lower]) / (self.log_cofs[upper] - self.log_cofs[lower])
        columns = np.arange(np.size(weight_gf))
        return by_row[lower, columns] * (1.0 - share) + by_row[upper, columns] * share

    def margin_gf(self, ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
        fn = np.maximum(np.asarray(fn_gf, dtype=float), 1e-9)
        cof = np.maximum(np.asarray(ft_gf, dtype=float), 1e-9) / (2.0 * fn)
        return self.sm_pct_at(ft_gf, cof) / 100.0 * fn


@dataclass(frozen=True)
class Reactive:
    """Slip-triggered grip increase (Romano et al. 2011): while the object slips the grip grows
    by ``gain_per_s`` of itself a second (their 1.002 per 1 ms tick is 2.0 / s); the slip's end,
    lift-off, is noticed ``latency_s`` later, and the grip reached then is held."""

    label: str = "reactive"
    latency_s: float = 0.06
    gain_per_s: float = 2.0


@dataclass(frozen=True)
class Oracle:
    """Knows W, mu(t) and a(t) and grips with the least constant force that holds."""

    label: str = "oracle"


Controller = FuzzyMargin | FixedMargin | HumanMargin | Reactive | Oracle
MarginPolicy = FuzzyMargin | FixedMargin | HumanMargin


def _number(text: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise InputDataError(f"controller {spec!r}: expected a number, but got {text!r}")
    return value


def _reactive(spec: str, options: str) -> Reactive:
    values = {}
    for option in filter(None, options.split(":")):
        key, _, value = option.partition("=")
        if key not in ("latency_s", "gain_per_s") or not value:
            raise InputDataError(f"controller {spec!r}: expected latency_s=SECONDS or gain_per_s=RATE, got {option!r}")
        values[key] = _number(value, spec)
        if not values[key] > 0:
            raise InputDataError(f"controller {spec!r}: {key} must be positive, but got {value}")
    return Reactive(spec, **values)


def parse_controller(spec: str) -> Controller:
    """One controller from its name (see CONTROLLER_FORMS), or an error listing the forms."""
    spec = spec.strip()
    kind, _, argument = spec.partition(":")
    if kind == "fixed" and argument:
        fraction = _number(argument, spec)
        if not fraction >= 0:
            raise InputDataError(f"controller {spec!r}: the margin K must be at least 0, but got {argument}")
        return FixedMargin(spec, fraction)
    if kind == "human":
        table = argument or dataset_path("paper", "human_optimum.csv")
        return HumanMargin.from_table(spec, read_human_table(table))
    if kind == "reactive":
        return _reactive(spec, argument)
    if spec == "oracle":
        return Oracle()
    if spec in PRESETS or Path(spec).suffix.lower() in (".fis", ".json"):
        return FuzzyMargin(spec, load_fis(spec))
    raise InputDataError(f"unknown controller {spec!r}: expected {CONTROLLER_FORMS}")


def parse_controllers(text: str = DEFAULT_CONTROLLERS) -> list[Controller]:
    """Controllers from a comma list; a name given twice is an error."""
    specs = [s.strip() for s in text.split(",")]
    if not any(specs):
        raise InputDataError("--controllers: expected at least one controller")
    if not all(specs):
        raise InputDataError(f"--controllers: an empty name in {text!r} (a comma too many?)")
    repeated = sorted({s for s in specs if specs.count(s) > 1})
    if repeated:
        raise InputDataError(f"--controllers: {repeated[0]!r} is given twice")
    return [parse_controller(s) for s in specs]
