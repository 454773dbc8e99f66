"""The benchmark's task model as parameters: what objects are lifted, how the hand senses and
moves, and what happens to the object while it is held (``smds benchmark --scenario NAME|FILE``).

A scenario file is JSON: ``name`` and ``description`` (text) and any of the parameters below; a
parameter left out keeps its value in the default scenario. A random parameter is a number (a
constant) or ``{"uniform": [low, high]}``, ``{"log_uniform": [low, high]}`` or ``{"constant":
value}``. The named scenarios are the files in ``datasets/scenarios``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Literal, get_args

import numpy as np
import pandas as pd

from smds_cli.control.defaults import DEFAULT_SCENARIO, SCENARIO_NAMES
from smds_cli.control.scenario_files import LongInteger, read_scenario_json, shown
from smds_cli.control.transport import peak_acceleration_g
from smds_cli.datasets import datasets_dir
from smds_cli.errors import InputDataError

DistributionKind = Literal["constant", "uniform", "log_uniform"]
SENSOR_STEP_S = 0.001  # the slip sensor's reading period (Romano et al.'s 1 kHz loop) and the slide's time step


@dataclass(frozen=True)
class Distribution:
    """A random parameter: a constant, or uniform / log-uniform between ``low`` and ``high``."""

    kind: DistributionKind
    low: float
    high: float

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        """``size`` draws; always ``size`` uniforms from ``rng``, so the stream advances the same
        whatever the kind and a constant parameter shifts no other parameter's draws."""
        unit = rng.random(size)
        if self.kind == "constant":
            return np.full(size, self.low)
        if self.kind == "uniform":
            drawn = self.low + (self.high - self.low) * unit
        else:
            drawn = np.exp(math.log(self.low) + (math.log(self.high) - math.log(self.low)) * unit)
        return np.clip(drawn, self.low, self.high)  # rounding (exp of a log) may pass an end by an ulp

    def describe(self) -> str:
        """'uniform 100-1000', 'log-uniform 0.07-1', or the constant."""
        if self.kind == "constant":
            return f"{self.low:g}"
        return f"{self.kind.replace('_', '-')} {self.low:g}-{self.high:g}"


def constant(value: float) -> Distribution:
    return Distribution("constant", float(value), float(value))


@dataclass(frozen=True)
class Scenario:
    """Every parameter of the task model (docs/benchmark.md describes each).

    Objects: weight W, static CoF mu_s (``cof``), ``kinetic_ratio`` mu_k / mu_s, crush limit
    ``crush_gf``, or ``fragile_crush_gf`` for the ``fragile_fraction`` that are fragile. Hand: its
    limit, the first grip, the lift's control step ``step_s`` (Figure 11) and ``max_time_s``, the
    force sensors' noise (``noise_relative`` + ``noise_gf``), the actuator's ``grip_rate_gfs``, the
    hold's control step ``hold_step_s``, and a slip sensor that reports a slide ``slip_latency_s``
    late while it is faster than ``slip_speed_mm_s``; the object is dropped once it has slid
    ``drop_slide_mm``. Task: a minimum-jerk vertical move from lift-off, then ``hold_s`` still; an
    external load bump (with ``bump_probability``) of ``bump_gf`` at ``bump_time_s`` for
    ``bump_duration_s``; a friction loss (with ``friction_loss_probability``) of
    ``friction_loss_fraction`` at ``friction_loss_time_s``. Times are after lift-off.
    """

    name: str
    description: str
    weight_gf: Distribution
    cof: Distribution
    kinetic_ratio: Distribution
    crush_gf: Distribution
    fragile_fraction: float
    fragile_crush_gf: Distribution
    grip_limit_gf: float
    initial_grip_gf: float
    step_s: float
    max_time_s: float
    noise_relative: float
    noise_gf: float
    grip_rate_gfs: float
    hold_step_s: float
    slip_latency_s: Distribution
    slip_speed_mm_s: float
    drop_slide_mm: float
    move_distance_m: Distribution
    move_duration_s: Distribution
    hold_s: float
    bump_probability: float
    bump_gf: Distribution
    bump_time_s: Distribution
    bump_duration_s: Distribution
    friction_loss_probability: float
    friction_loss_fraction: Distribution
    friction_loss_time_s: Distribution


TEXT_KEYS = ("name", "description")
RANDOM_KEYS = tuple(f.name for f in fields(Scenario) if f.type == "Distribution")
NUMBER_KEYS = tuple(f.name for f in fields(Scenario) if f.name not in TEXT_KEYS + RANDOM_KEYS)

MAX_STEPS = 100_000  # lift control steps before the hand gives up: a bound on any episode's work
MAX_HOLD_S = 120.0  # the longest hold (move and stillness): a bound on the hold's work

# key: (lowest, highest, lowest allowed itself, highest allowed itself, what is expected)
LIMITS: dict[str, tuple[float, float, bool, bool, str]] = {
    "weight_gf": (0, 1e6, False, True, "weights in (0, 1e6] gf"),
    "cof": (0, 2, False, True, "CoFs in (0, 2]"),
    "kinetic_ratio": (0, 1, False, True, "ratios mu_k / mu_s in (0, 1]"),
    "crush_gf": (0, 1e7, False, True, "crush limits in (0, 1e7] gf"),
    "fragile_fraction": (0, 1, True, True, "a probability in [0, 1]"),
    "fragile_crush_gf": (0, 1e7, False, True, "crush limits in (0, 1e7] gf"),
    "grip_limit_gf": (0, 1e7, False, True, "a force in (0, 1e7] gf"),
    "initial_grip_gf": (0, 1e7, False, True, "a force in (0, 1e7] gf"),
    "step_s": (0.001, 10, True, True, "a control step from 0.001 to 10 s"),
    "max_time_s": (0, 3600, False, True, "a positive time up to 3600 s"),
    "noise_relative": (0, 1, True, True, "a fraction in [0, 1]"),
    "noise_gf": (0, 1e6, True, True, "a force in [0, 1e6] gf"),
    "grip_rate_gfs": (0, 1e9, False, True, "a rate in (0, 1e9] gf/s"),
    "hold_step_s": (0.001, 1, True, True, "a control step from 0.001 to 1 s in whole ms"),
    "slip_latency_s": (0, 0.5, True, True, "latencies in [0, 0.5] s"),
    "slip_speed_mm_s": (0, 1e6, True, True, "a speed in [0, 1e6] mm/s"),
    "drop_slide_mm": (0, 1e4, False, True, "a slide in (0, 1e4] mm"),
    "move_distance_m": (0, 100, True, True, "distances in [0, 100] m"),
    "move_duration_s": (0, 60, False, True, "durations in (0, 60] s"),
    "hold_s": (0, 60, True, True, "a time in [0, 60] s"),
    "bump_probability": (0, 1, True, True, "a probability in [0, 1]"),
    "bump_gf": (0, 1e6, True, True, "loads in [0, 1e6] gf"),
    "bump_time_s": (0, MAX_HOLD_S, True, True, f"times in [0, {MAX_HOLD_S:g}] s"),
    "bump_duration_s": (0, MAX_HOLD_S, False, True, f"durations in (0, {MAX_HOLD_S:g}] s"),
    "friction_loss_probability": (0, 1, True, True, "a probability in [0, 1]"),
    "friction_loss_fraction": (0, 1, True, False, "fractions in [0, 1)"),
    "friction_loss_time_s": (0, MAX_HOLD_S, True, True, f"times in [0, {MAX_HOLD_S:g}] s"),
}


def _within(value: float, key: str) -> bool:
    low, high, low_ok, high_ok, _ = LIMITS[key]
    above = value >= low if low_ok else value > low
    below = value <= high if high_ok else value < high
    return bool(np.isfinite(value) and above and below)


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputDataError(f"{where}: expected a number, but got {shown(value)}")
    return float(value)


def parse_distribution(value: object, where: str) -> Distribution:
    """A random parameter from its JSON form, or an error naming ``where``."""
    if not isinstance(value, dict):
        return constant(_number(value, where))
    kinds = get_args(DistributionKind)
    if len(value) != 1 or next(iter(value)) not in kinds:
        raise InputDataError(
            f"{where}: expected a number or one of {', '.join(kinds)} with its parameters, but got {shown(value)}"
        )
    kind, parameters = next(iter(value.items()))
    if kind == "constant":
        return constant(_number(parameters, where))
    if not isinstance(parameters, list) or len(parameters) != 2:
        raise InputDataError(f"{where}: {kind} needs its parameters [low, high], but got {shown(parameters)}")
    low, high = (_number(p, where) for p in parameters)
    if not low <= high:
        raise InputDataError(f"{where}: {kind} needs low <= high, but got [{low:g}, {high:g}]")
    if kind == "log_uniform" and not low > 0:
        raise InputDataError(f"{where}: log_uniform needs a positive low end, but got {low:g}")
    return Distribution(kind, low, high)


def _checked(key: str, value: object, source: str) -> object:
    where = f"{source}: key {key!r}"
    if isinstance(value, LongInteger):
        raise InputDataError(f"{where}: expected a number, but got {value!r}")
    if key in TEXT_KEYS:
        if not isinstance(value, str):
            raise InputDataError(f"{where}: expected text, but got {shown(value)}")
        return value
    parsed: Distribution | float
    ends: tuple[float, ...]
    if key in RANDOM_KEYS:
        distribution = parse_distribution(value, where)
        parsed, ends = distribution, (distribution.low, distribution.high)
    else:
        number = _number(value, where)
        parsed, ends = number, (number,)
    for end in ends:
        if not _within(end, key):
            raise InputDataError(f"{where}: expected {LIMITS[key][4]}, but got {end:g}")
    return parsed


def _check_together(values: dict, source: str) -> None:
    """The checks that involve two parameters."""
    if values["initial_grip_gf"] > values["grip_limit_gf"]:
        raise InputDataError(
            f"{source}: key 'initial_grip_gf': expected at most grip_limit_gf ({values['grip_limit_gf']:g}), "
            f"but got {values['initial_grip_gf']:g}"
        )
    steps = values["max_time_s"] / values["step_s"]
    if steps > MAX_STEPS:
        raise InputDataError(
            f"{source}: key 'max_time_s': at most {MAX_STEPS} control steps of step_s "
            f"({values['step_s']:g} s), but {values['max_time_s']:g} s makes {steps:.0f}"
        )
    sensor_steps = values["hold_step_s"] / SENSOR_STEP_S
    if abs(sensor_steps - round(sensor_steps)) > 1e-9:
        raise InputDataError(
            f"{source}: key 'hold_step_s': expected a whole number of ms (the slip sensor's period), "
            f"but got {values['hold_step_s']:g}"
        )


def scenario_from_dict(data: object, source: str = "scenario", base: Scenario | None = None) -> Scenario:
    """A checked scenario from a file's parsed JSON; keys left out keep ``base``'s values."""
    if not isinstance(data, dict):
        raise InputDataError(f"{source}: expected a JSON object of scenario parameters")
    known = TEXT_KEYS + RANDOM_KEYS + NUMBER_KEYS
    unknown = [key for key in data if key not in known]
    if unknown:
        raise InputDataError(f"{source}: unknown key {shown(unknown[0])} (expected some of {', '.join(known)})")
    values: dict[str, Any] = {key: _checked(key, value, source) for key, value in data.items()}
    if base is None:
        missing = [key for key in known if key not in values]
        if missing:
            raise InputDataError(f"{source}: missing key(s) {', '.join(missing)}")
    else:
        values = {**{f.name: getattr(base, f.name) for f in fields(Scenario)}, **values}
    _check_together(values, source)
    return Scenario(**values)


def override(scenario: Scenario, source: str, **values: object) -> Scenario:
    """The scenario with some parameters changed, checked as a file's would be."""
    return scenario_from_dict(values, source, base=scenario)


def scenario_path(name: str) -> Path:
    return datasets_dir() / "scenarios" / f"{name}.json"


def load_scenario(name_or_path: str | os.PathLike = DEFAULT_SCENARIO) -> Scenario:
    """A named scenario (SCENARIO_NAMES) or a scenario file, checked.

    A file may give only some parameters; the others are the default scenario's (its name
    defaults to the file's stem).
    """
    text = str(name_or_path)
    if text in SCENARIO_NAMES:
        path = scenario_path(text)
        return scenario_from_dict(read_scenario_json(path), str(path))
    path = Path(text)
    if path.suffix.lower() != ".json":
        raise InputDataError(f"unknown scenario {text!r}: expected one of {', '.join(SCENARIO_NAMES)} or a .json file")
    data = read_scenario_json(path)
    if isinstance(data, dict):  # a file's own name and words, not the default's
        data = {"name": path.stem, "description": f"{path.name}, {DEFAULT_SCENARIO} for what it leaves out", **data}
    return scenario_from_dict(data, text, base=load_scenario(DEFAULT_SCENARIO))


def scenario_parameters(scenario: Scenario) -> pd.DataFrame:
    """The scenario's parameters as a two-column table (parameter, value) for people to read."""
    rows = [("name", scenario.name)]
    for field in fields(Scenario)[2:]:
        value = getattr(scenario, field.name)
        rows.append((field.name, value.describe() if isinstance(value, Distribution) else f"{value:g}"))
    low = peak_acceleration_g(scenario.move_distance_m.low, scenario.move_duration_s.high)
    high = peak_acceleration_g(scenario.move_distance_m.high, scenario.move_duration_s.low)
    rows.append(("peak_acceleration_g (the move's range)", f"{low:.3f}-{high:.3f}"))
    return pd.DataFrame(rows, columns=["parameter", "value"])


def scenario_record(scenario: Scenario) -> dict:
    """The scenario as JSON-ready data, in the scenario file's own form."""
    record: dict[str, object] = {}
    for field in fields(Scenario):
        value = getattr(scenario, field.name)
        if isinstance(value, Distribution):
            value = value.low if value.kind == "constant" else {value.kind: [value.low, value.high]}
        record[field.name] = value
    return record
