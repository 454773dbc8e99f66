"""The command line's choices and the library defaults its ``--help`` shows, in plain Python.

Every command module is imported to build ``smds --help``, ``smds --version`` and shell
completion, so none may import numpy, pandas, scipy or matplotlib at its top: the library's
modules that define these values do. They are repeated here and tests/cli/test_startup.py
checks each against the library's own (a ``Literal``'s values, a default), so the two cannot
drift apart unnoticed.
"""

from __future__ import annotations

import enum
from typing import Any

# the library's Literal types, by their home
CHOICES: dict[str, tuple[str, ...]] = {
    "smds_cli.output.tables:Format": ("table", "csv", "json", "markdown", "latex"),
    "smds_cli.trials.trial:GripChoice": ("thumb", "index", "mean", "min"),
    "smds_cli.trials.trial:WeightSource": ("nominal", "measured"),
    "smds_cli.trials.optimum:OlPolicy": ("any", "exclude"),
    "smds_cli.trials.optimum:Estimator": ("lowest14", "quantile"),
    "smds_cli.trials.traces:TraceShape": ("bell", "ramp"),
    "smds_cli.trials.units:ForceUnit": ("gf", "N"),
    "smds_cli.paper.plot_command:PlotKind": (
        "memberships",
        "surface",
        "heatmap",
        "loop",
        "comparison",
        "trial",
        "margins",
        "benchmark",
    ),
    "smds_cli.design.output_sets:SystemKind": ("mamdani", "sugeno"),
    "smds_cli.fuzzy.export:ExportKind": ("c", "lut"),
    "smds_cli.fuzzy.input_checks:OutOfRangePolicy": ("matlab", "clip", "nan", "error"),
}

# the library's constants that options show as defaults or bounds, by their home
DEFAULTS: dict[str, object] = {
    "smds_cli.control.benchmark:DEFAULT_EPISODES": 20_000,
    "smds_cli.control.benchmark:DEFAULT_REFERENCE": "paper",
    "smds_cli.control.benchmark:MAX_EPISODES": 10_000_000,
    "smds_cli.control.controllers:DEFAULT_CONTROLLERS": (
        "paper,hybrid:paper,fixed:0.1,fixed:0.2,fixed:0.4,human,reactive,oracle"
    ),
    "smds_cli.control.scenarios:DEFAULT_SCENARIO": "everyday",
    "smds_cli.control.scenarios:SCENARIO_NAMES": ("static", "calm", "everyday", "rough"),
    "smds_cli.design.sets:MAX_BOOTSTRAP": 100_000,
}


def choices(name: str, values: tuple[str, ...] | str) -> Any:  # an Enum made at run time
    """A str Enum (what typer shows as choices) of a library ``Literal``'s values, given as
    the values or as the Literal's home in :data:`CHOICES`."""
    if isinstance(values, str):
        values = CHOICES[values]
    return enum.Enum(name, {value: value for value in values}, type=str)


def default(home: str) -> Any:
    """A library constant by its home in :data:`DEFAULTS`."""
    return DEFAULTS[home]


OutputFormat = choices("OutputFormat", "smds_cli.output.tables:Format")
GripChoice = choices("GripChoice", "smds_cli.trials.trial:GripChoice")
WeightSource = choices("WeightSource", "smds_cli.trials.trial:WeightSource")
OlPolicy = choices("OlPolicy", "smds_cli.trials.optimum:OlPolicy")
SimulationMode = choices("SimulationMode", ("lift", "grasp"))
PlotKind = choices("PlotKind", "smds_cli.paper.plot_command:PlotKind")
