"""The grip controllers the benchmark puts side by side, each vectorised over episodes.

A margin policy says how much grip to add at a slip point (Ft_s, Fn_s), the paper's loop
(Figure 11): ``paper`` and any .fis/.json SMDS, ``fixed:K`` (K x the slip grip Fn_s) and
``human`` (the human optimum of Tables 3-4). It sets the grip through the lift and at lift-off
(the lifting derivation, Figure 14) and holds it open-loop, unless given the slip servo of
Romano et al. 2011 on top (``+reactive``). ``hybrid:POLICY`` is what a person does: the policy's
margin as feed-forward that follows the load read in the hold (Flanagan & Wing 1993), plus the
slip servo as a triggered correction (Johansson & Westling 1984). ``reactive`` is that servo
alone, through the lift and the hold; ``oracle`` knows the object and its disturbances and holds
the least grip that never lets it slide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from smds_cli.control.defaults import DEFAULT_CONTROLLERS
from smds_cli.datasets import dataset_path
from smds_cli.errors import InputDataError, SmdsError
from smds_cli.fuzzy.inference import evaluate
from smds_cli.fuzzy.loading import PRESETS, load_fis
from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_columns, slip_point_inputs
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.trials.human_table import read_human_table, usable_points
from smds_cli.trials.margins import safety_margin_pct

SERVO_SUFFIX = "+reactive"
CONTROLLER_FORMS = (
    "paper (the paper's SMDS), a .fis or .json file, fixed:K (K x the slip grip, e.g. fixed:0.2), "
    "human or human:FILE (a human optimum table), any of these with +reactive (the slip servo on top), "
    "hybrid:POLICY (any of these following the load in the hold, with the slip servo), "
    "reactive or reactive:gain_per_s=G, oracle"
)
ROMANO_GAIN_PER_S = math.log(1.002) / 0.001  # pr2_gripper_sensor: x 1.002 per 1 ms tick while slip is sensed
MAX_GAIN_PER_S = 1000.0


@dataclass(frozen=True)
class FuzzyMargin:
    """An SMDS: the margin is its output ``output`` (default Sm_s, or its only output) at
    (Ft_s, Fn_s); inputs and output matched by name. ``source`` is the file it was read from."""

    label: str
    system: FuzzySystem = field(repr=False)
    output: str | None = None
    source: Path | None = None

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
    source: Path | None = None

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
    source: Path | None = None

    @classmethod
    def from_table(cls, label: str, table: pd.DataFrame, source: Path | None = None) -> HumanMargin:
        points = usable_points(table)
        if points.empty:
            raise InputDataError(f"{label}: the human table has no point with a margin")
        pct = safety_margin_pct(points["sm_gf"], points["weight_gf"], points["cof"])
        rows = sorted(points.assign(pct=pct).groupby("cof"), key=lambda item: item[0])
        weights = tuple(row.sort_values("weight_gf")["weight_gf"].to_numpy(float) for _, row in rows)
        pcts = tuple(row.sort_values("weight_gf")["pct"].to_numpy(float) for _, row in rows)
        return cls(label, np.log([cof for cof, _ in rows]), weights, pcts, source)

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


MarginPolicy = FuzzyMargin | FixedMargin | HumanMargin


@dataclass(frozen=True)
class SlipServo:
    """The slip servo of Romano et al. 2011 (pr2_gripper_sensor): at every control step of the
    hold at which slip is sensed, the grip command grows by ``gain_per_s`` of itself a second
    (their 1.002 per 1 ms tick is 2.0 / s); it never lets go."""

    gain_per_s: float = ROMANO_GAIN_PER_S


@dataclass(frozen=True)
class MarginController:
    """A margin policy through the lift and at lift-off; in the hold open-loop, or with ``servo``,
    and when ``follows_load`` with a command that follows the load read every control step (the
    slip grip estimated from it with the lift-off's friction, plus the policy's margin there; the
    policy's label is its own name: ``paper`` in ``hybrid:paper``)."""

    label: str
    policy: MarginPolicy
    servo: SlipServo | None = None
    follows_load: bool = False


@dataclass(frozen=True)
class Reactive:
    """The slip servo alone: the grip grows by ``gain_per_s`` of itself a second while the object
    slips, in the lift (until lift-off is sensed, a latency late) and in the hold."""

    label: str = "reactive"
    gain_per_s: float = ROMANO_GAIN_PER_S

    @property
    def servo(self) -> SlipServo:
        return SlipServo(self.gain_per_s)


@dataclass(frozen=True)
class Oracle:
    """Knows W, mu_s(t) and L(t) and grips with the least constant force that never lets the
    object slide, from the first step (an actuator without a rate limit)."""

    label: str = "oracle"


Controller = MarginController | Reactive | Oracle


def controller_sources(controllers: list[Controller]) -> list[Path]:
    """The files the controllers were read from (an output must never replace one)."""
    policies = [c.policy for c in controllers if isinstance(c, MarginController)]
    return [p.source for p in policies if p.source is not None]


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
        if key == "latency_s":
            raise InputDataError(
                f"controller {spec!r}: the slip latency belongs to the scenario (slip_latency_s); "
                "expected gain_per_s=RATE"
            )
        if key != "gain_per_s" or not value:
            raise InputDataError(f"controller {spec!r}: expected gain_per_s=RATE, got {option!r}")
        gain = _number(value, spec)
        if not 0 < gain <= MAX_GAIN_PER_S:
            raise InputDataError(f"controller {spec!r}: gain_per_s must be in (0, {MAX_GAIN_PER_S:g}], but got {value}")
        values[key] = gain
    return Reactive(spec, **values)


def _is_system_file(text: str) -> bool:
    return Path(text).suffix.lower() in (".fis", ".json") and Path(text).is_file()


def _fuzzy(spec: str, name: str, output: str | None) -> FuzzyMargin:
    try:
        system = load_fis(name)
    except SmdsError as problem:
        raise InputDataError(f"controller {spec!r}: {problem}") from None
    return FuzzyMargin(name, system, output, None if name in PRESETS else Path(name))


def _policy(spec: str, base: str, output: str | None) -> MarginPolicy | None:
    """The margin policy ``base`` names, or None when it names none (reactive, oracle, hybrid)."""
    if base in PRESETS or _is_system_file(base):  # a file's name may hold ':' (./odd:name.json)
        return _fuzzy(spec, base, output)
    kind, _, argument = base.partition(":")
    if kind == "fixed" and argument:
        fraction = _number(argument, spec)
        if not 0 <= fraction <= 100:
            raise InputDataError(f"controller {spec!r}: the margin K must be in [0, 100], but got {argument}")
        return FixedMargin(base, fraction)
    if kind == "human":
        table = Path(argument) if argument else dataset_path("paper", "human_optimum.csv")
        return HumanMargin.from_table(base, read_human_table(table), Path(argument) if argument else None)
    if kind in ("hybrid", "reactive", "oracle"):
        return None
    if Path(base).suffix.lower() in (".fis", ".json"):
        return _fuzzy(spec, base, output)
    raise InputDataError(f"unknown controller {spec!r}: expected {CONTROLLER_FORMS}")


def parse_controller(spec: str, output: str | None = None) -> Controller:
    """One controller from its name (see CONTROLLER_FORMS), or an error naming it. ``output`` names
    the margin output of every SMDS (default: Sm_s, or its only output)."""
    spec = spec.strip()
    servo = spec.endswith(SERVO_SUFFIX) and not _is_system_file(spec)
    base = spec[: -len(SERVO_SUFFIX)] if servo else spec
    policy = _policy(spec, base, output)
    if policy is not None:
        return MarginController(spec, policy, SlipServo() if servo else None)
    kind, _, argument = base.partition(":")
    if servo:
        raise InputDataError(f"controller {spec!r}: {SERVO_SUFFIX} goes after paper, a system file, fixed:K or human")
    if kind == "hybrid":
        inner = _policy(spec, argument, output) if argument else None
        if inner is None:
            raise InputDataError(
                f"controller {spec!r}: expected hybrid:POLICY (paper, a .fis or .json file, fixed:K or human[:FILE])"
            )
        return MarginController(spec, inner, SlipServo(), follows_load=True)
    if kind == "reactive":
        return _reactive(spec, argument)
    if base == "oracle":
        return Oracle()
    raise InputDataError(f"unknown controller {spec!r}: expected {CONTROLLER_FORMS}")


def parse_controllers(text: str = DEFAULT_CONTROLLERS, output: str | None = None) -> list[Controller]:
    """Controllers from a comma list; a name given twice is an error."""
    specs = [s.strip() for s in text.split(",")]
    if not any(specs):
        raise InputDataError("controllers: expected at least one controller")
    if not all(specs):
        raise InputDataError(f"controllers: an empty name in {text!r} (a comma too many?)")
    repeated = sorted({s for s in specs if specs.count(s) > 1})
    if repeated:
        raise InputDataError(f"controllers: {repeated[0]!r} is given twice")
    return [parse_controller(s, output) for s in specs]


def reading_margin(spec: str, output: str | None = None):
    """The margin of the load follower ``spec`` (hybrid:POLICY) at one reading, margin(ft_gf,
    fn_gf) -> gf, as brute_force.judge_hold takes it; None for any other controller."""
    controller = parse_controller(spec, output)
    if not (isinstance(controller, MarginController) and controller.follows_load):
        return None
    policy = controller.policy

    def margin(ft_gf: float, fn_gf: float) -> float:
        return float(policy.margin_gf(np.array([ft_gf], float), np.array([fn_gf], float))[0])

    return margin
