"""The command line's choices and the library defaults its ``--help`` shows.

Every command module is imported to build ``smds --help``, ``smds --version`` and shell
completion, so none may import numpy, pandas, scipy or matplotlib at its top. The values come
from each stage's ``defaults`` module (plain Python, where the library defines them once and
imports them too), keyed here by the name the library also exports them under;
tests/cli/test_startup.py checks those homes still give the same values and that nothing heavy
is loaded.
"""

from __future__ import annotations

import enum
from typing import Any, get_args

from smds_cli.control import defaults as control
from smds_cli.design import defaults as design
from smds_cli.fuzzy import defaults as fuzzy
from smds_cli.output import defaults as output
from smds_cli.paper import defaults as paper
from smds_cli.trials import defaults as trials

# the library's Literal types, by their home
CHOICES: dict[str, tuple[str, ...]] = {
    "smds_cli.output.tables:Format": get_args(output.Format),
    "smds_cli.trials.trial:GripChoice": get_args(trials.GripChoice),
    "smds_cli.trials.trial:WeightSource": get_args(trials.WeightSource),
    "smds_cli.trials.optimum:OlPolicy": get_args(trials.OlPolicy),
    "smds_cli.trials.optimum:Estimator": get_args(trials.Estimator),
    "smds_cli.trials.traces:TraceShape": get_args(trials.TraceShape),
    "smds_cli.trials.units:ForceUnit": get_args(trials.ForceUnit),
    "smds_cli.paper.plot_command:PlotKind": get_args(paper.PlotKind),
    "smds_cli.design.output_sets:SystemKind": get_args(design.SystemKind),
    "smds_cli.fuzzy.export:ExportKind": get_args(fuzzy.ExportKind),
    "smds_cli.fuzzy.input_checks:OutOfRangePolicy": get_args(fuzzy.OutOfRangePolicy),
}

# the library's constants that options show as defaults or bounds, by their home
DEFAULTS: dict[str, object] = {
    "smds_cli.control.benchmark:DEFAULT_EPISODES": control.DEFAULT_EPISODES,
    "smds_cli.control.benchmark:DEFAULT_REFERENCE": control.DEFAULT_REFERENCE,
    "smds_cli.control.benchmark:MAX_EPISODES": control.MAX_EPISODES,
    "smds_cli.control.controllers:DEFAULT_CONTROLLERS": control.DEFAULT_CONTROLLERS,
    "smds_cli.control.scenarios:DEFAULT_SCENARIO": control.DEFAULT_SCENARIO,
    "smds_cli.control.scenarios:SCENARIO_NAMES": control.SCENARIO_NAMES,
    "smds_cli.design.sets:MAX_BOOTSTRAP": design.MAX_BOOTSTRAP,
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
