"""The benchmark's task model as parameters: what objects are lifted, how the hand measures, how
the object is moved and how its friction changes (``smds benchmark --scenario NAME|FILE``).

A scenario file is JSON: ``name`` and ``description`` (text) and any of the parameters below;
a parameter left out keeps its value in ``gentle``, the default. A random parameter is a number
(a constant) or ``{"uniform": [low, high]}``, ``{"log_uniform": [low, high]}`` or
``{"constant": value}``. The named scenarios are the files in ``datasets/scenarios``.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Literal, get_args

import numpy as np
import pandas as pd

from smds_cli.control.transport import peak_acceleration_g
from smds_cli.datasets import datasets_dir
from smds_cli.errors import InputDataError
from smds_cli.user_tables import check_regular_file

DistributionKind = Literal["constant", "uniform", "log_uniform"]
SCENARIO_NAMES = ("static", "gentle", "brisk")
DEFAULT_SCENARIO = "gentle"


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
    """Every parameter of the task model (the README's "Benchmark" section describes it).

    Objects: ``weight_gf`` W, ``cof`` mu (static CoF), ``crush_ratio`` (the crush limit over the
    slip grip W / 2 mu). Hand: ``grip_limit_gf`` (its own limit), ``initial_grip_gf``, ``step_s``
    (control step), ``max_time_s`` (when it gives up lifting), sensor noise ``noise_relative`` + ``noise_gf`` (standard
    deviations). Transport: a minimum-jerk vertical move of ``move_distance_m`` in
    ``move_duration_s`` starting at lift-off, then ``hold_s`` still. Friction: mu falls by
    ``cof_drop_fraction`` at ``cof_drop_time_s`` after lift-off (no effect after the hold ends).
    """

    name: str
    description: str
    weight_gf: Distribution
    cof: Distribution
    crush_ratio: Distribution
    grip_limit_gf: float
    initial_grip_gf: float
    step_s: float
    max_time_s: float
    noise_relative: float
    noise_gf: float
    move_distance_m: Distribution
    move_duration_s: Distribution
    hold_s: float
    cof_drop_fraction: Distribution
    cof_drop_time_s: Distribution


TEXT_KEYS = ("name", "description")
RANDOM_KEYS = tuple(f.name for f in fields(Scenario) if f.type == "Distribution")
NUMBER_KEYS = tuple(f.name for f in fields(Scenario) if f.name not in TEXT_KEYS + RANDOM_KEYS)

MAX_STEPS = 100_000  # control steps before the hand gives up: a bound on any episode's work

# key: (lowest, highest, lowest allowed itself, highest allowed itself, what is expected)
LIMITS: dict[str, tuple[float, float, bool, bool, str]] = {
    "weight_gf": (0, math.inf, False, False, "positive weights"),
    "cof": (0, 2, False, True, "CoFs in (0, 2]"),
    "crush_ratio": (1, math.inf, False, False, "ratios above 1 (a crush limit above the slip grip)"),
    "grip_limit_gf": (0, math.inf, False, False, "a positive force"),
    "initial_grip_gf": (0, math.inf, False, False, "a positive force"),
    "step_s": (0.001, 10, True, True, "a control step from 0.001 to 10 s"),
    "max_time_s": (0, 3600, False, True, "a positive time up to 3600 s"),
    "noise_relative": (0, math.inf, True, False, "a fraction of at least 0"),
    "noise_gf": (0, math.inf, True, False, "a force of at least 0"),
    "move_distance_m": (0, math.inf, True, False, "distances of at least 0"),
    "move_duration_s": (0, math.inf, False, False, "positive durations"),
    "hold_s": (0, math.inf, True, False, "a time of at least 0"),
    "cof_drop_fraction": (0, 1, True, False, "fractions in [0, 1)"),
    "cof_drop_time_s": (0, math.inf, True, False, "times of at least 0"),
}


def _within(value: float, key: str) -> bool:
    low, high, low_ok, high_ok, _ = LIMITS[key]
    above = value >= low if low_ok else value > low
    below = value <= high if high_ok else value < high
    return bool(np.isfinite(value) and above and below)


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputDataError(f"{where}: expected a number, but got {json.dumps(value)}")
    return float(value)


def parse_distribution(value: object, where: str) -> Distribution:
    """A random parameter from its JSON form, or an error naming ``where``."""
    if not isinstance(value, dict):
        return constant(_number(value, where))
    kinds = get_args(DistributionKind)
    if len(value) != 1 or next(iter(value)) not in kinds:
        raise InputDataError(
            f"{where}: expected a number or one of {', '.join(kinds)} with its parameters, but got {json.dumps(value)}"
        )
    kind, parameters = next(iter(value.items()))
    if kind == "constant":
        return constant(_number(parameters, where))
    if not isinstance(parameters, list) or len(parameters) != 2:
        raise InputDataError(f"{where}: {kind} needs its parameters [low, high], but got {json.dumps(parameters)}")
    low, high = (_number(p, where) for p in parameters)
    if not low <= high:
        raise InputDataError(f"{where}: {kind} needs low <= high, but got [{low:g}, {high:g}]")
    if kind == "log_uniform" and not low > 0:
        raise InputDataError(f"{where}: log_uniform needs a positive low end, but got {low:g}")
    return Distribution(kind, low, high)


def _checked(key: str, value: object, source: str) -> object:
    where = f"{source}: key {key!r}"
    if key in TEXT_KEYS:
        if not isinstance(value, str):
            raise InputDataError(f"{where}: expected text, but got {json.dumps(value)}")
        return value
    if key in RANDOM_KEYS:
        parsed = parse_distribution(value, where)
        ends = (parsed.low, parsed.high)
    else:
        parsed = _number(value, where)
        ends = (parsed,)
    for end in ends:
        if not _within(end, key):
            raise InputDataError(f"{where}: expected {LIMITS[key][4]}, but got {end:g}")
    return parsed


def scenario_from_dict(data: dict, source: str = "scenario", base: Scenario | None = None) -> Scenario:
    """A checked scenario from a file's parsed JSON; keys left out keep ``base``'s values."""
    if not isinstance(data, dict):
        raise InputDataError(f"{source}: expected a JSON object of scenario parameters")
    known = TEXT_KEYS + RANDOM_KEYS + NUMBER_KEYS
    unknown = [key for key in data if key not in known]
    if unknown:
        raise InputDataError(f"{source}: unknown key {unknown[0]!r} (expected some of {', '.join(known)})")
    values = {key: _checked(key, value, source) for key, value in data.items()}
    if base is None:
        missing = [key for key in known if key not in values]
        if missing:
            raise InputDataError(f"{source}: missing key(s) {', '.join(missing)}")
    else:
        values = {**{f.name: getattr(base, f.name) for f in fields(Scenario)}, **values}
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
    return Scenario(**values)


def override(scenario: Scenario, source: str, **values: object) -> Scenario:
    """The scenario with some parameters changed, checked as a file's would be."""
    return scenario_from_dict(values, source, base=scenario)


def _read_json(path: Path) -> dict:
    check_regular_file(path, InputDataError, "scenario file")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputDataError(f"{path}: no such file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as problem:
        raise InputDataError(f"{path}: not a JSON scenario file ({problem})") from None


def scenario_path(name: str) -> Path:
    return datasets_dir() / "scenarios" / f"{name}.json"


def load_scenario(name_or_path: str | os.PathLike = DEFAULT_SCENARIO) -> Scenario:
    """A named scenario (static, gentle, brisk) or a scenario file, checked.

    A file may give only some parameters; the others are ``gentle``'s (its name defaults to the
    file's stem).
    """
    text = str(name_or_path)
    if text in SCENARIO_NAMES:
        path = scenario_path(text)
        return scenario_from_dict(_read_json(path), str(path))
    path = Path(text)
    if path.suffix.lower() != ".json":
        raise InputDataError(f"unknown scenario {text!r}: expected one of {', '.join(SCENARIO_NAMES)} or a .json file")
    data = _read_json(path)
    if isinstance(data, dict):  # a file's own name and words, not gentle's
        data = {"name": path.stem, "description": f"{path.name}, {DEFAULT_SCENARIO} for what it leaves out", **data}
    return scenario_from_dict(data, text, base=load_scenario(DEFAULT_SCENARIO))


def scenario_parameters(scenario: Scenario) -> pd.DataFrame:
    """The scenario's parameters as a two-column table (parameter, value) for people to read."""
    rows = [("name", scenario.name)]
    for field in fields(Scenario)[2:]:
        value = getattr(scenario, field.name)
        rows.append((field.name, value.describe() if isinstance(value, Distribution) else f"{value:g}"))
    move = (scenario.move_distance_m.high, scenario.move_duration_s.low)
    rows.append(("peak_acceleration_g (largest move)", f"{peak_acceleration_g(*move):.3f}"))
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
