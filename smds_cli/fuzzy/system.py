"""A fuzzy inference system as plain frozen records: terms, variables, rules and the system.

The vocabulary is pyfuzzylite's (Term, Variable, Rule) and the semantics are MATLAB's: rule
antecedents hold 1-based term indices per input, negative for NOT and 0 for "don't care".
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import KW_ONLY, dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np
import pandas as pd

from smds_cli.errors import SystemDefinitionError, brief, shown
from smds_cli.fuzzy.compiled import CompiledSystem, compile_system
from smds_cli.fuzzy.inference import Evaluation, evaluate
from smds_cli.fuzzy.input_checks import OutOfRangePolicy
from smds_cli.fuzzy.membership import MAX_MAGNITUDE, SUGENO_SHAPES, is_real_number, membership, parameter_problems
from smds_cli.fuzzy.rule_words import rule_text

SystemType = Literal["mamdani", "sugeno"]
AndMethod = Literal["min", "prod"]
OrMethod = Literal["max", "probor"]
ImplicationMethod = Literal["min", "prod"]
AggregationMethod = Literal["max", "sum", "probor"]
MamdaniDefuzzification = Literal["centroid", "bisector", "mom", "som", "lom"]
SugenoDefuzzification = Literal["wtaver", "wtsum"]
Connective = Literal["and", "or"]

METHODS: dict[str, tuple[str, ...]] = {
    "and_method": ("min", "prod"),
    "or_method": ("max", "probor"),
    "implication": ("min", "prod"),
    "aggregation": ("max", "sum", "probor"),
}
MIN_POINTS, MAX_POINTS = 2, 100_000  # output samples; MATLAB's default is 101
# Sizes whose cost grows as a product, not with a file's length, so they are bounded apart: the
# rule table (one term index per rule and variable: 10 million is 80 MB of indices, a JSON file
# can leave don't-care entries out) and the output samples the evaluator tabulates (one row of
# `points` values per implied set: 20 million is 160 MB).
MAX_RULE_CELLS = 10_000_000
MAX_SAMPLE_CELLS = 20_000_000
# A name is written wherever a rule uses its variable or term (smds JSON, rules in words), so a
# name of a megabyte in a file of thousands of rules would write gigabytes: names are at most
# MAX_NAME_CHARS long (MATLAB's own identifiers stop at 63), and text written with names is
# measured before it is made (MAX_TEXT_CHARS, in rule_words).
MAX_NAME_CHARS = 200
DEFUZZIFICATION: dict[str, tuple[str, ...]] = {
    "mamdani": ("centroid", "bisector", "mom", "som", "lom"),
    "sugeno": ("wtaver", "wtsum"),
}


@dataclass(frozen=True)
class Term:
    """A linguistic term: a named fuzzy set of one variable (MATLAB: a membership function).

    Parameters
    ----------
    name : str
        The term's name, as rules in words use it.
    shape : str
        A MATLAB membership function (``trimf``, ``trapmf``, ``gaussmf``, ...; a Sugeno output
        term ``constant`` or ``linear``).
    params : tuple of float
        Its parameters, in MATLAB's order.
    label : str, optional
        A longer name for figures and tables.
    """

    name: str
    shape: str
    params: tuple[float, ...]
    label: str = ""

    def membership(self, x: np.ndarray) -> np.ndarray:
        """Degrees of membership of the crisp values ``x``."""
        return membership(self.shape, x, self.params)


@dataclass(frozen=True)
class Variable:
    """An input or output variable with its declared range and terms.

    Parameters
    ----------
    name : str
        The variable's name (the SMDS's are ``Ft_s``, ``Fn_s`` and ``Sm_s``).
    range : tuple of float
        (low, high), the declared universe of discourse.
    terms : tuple of Term
        Its terms, in the order rules index them (1-based).
    unit : str, optional
        The unit of its values (``gf``), for tables and figures.
    """

    name: str
    range: tuple[float, float]
    terms: tuple[Term, ...]
    unit: str = ""

    @cached_property
    def repeated_names(self) -> frozenset[str]:
        """Term names two or more terms share (MATLAB allows it; rules then say which by index)."""
        return frozenset(name for name, count in Counter(t.name for t in self.terms).items() if count > 1)

    def term_index(self, name: str) -> int:
        """1-based index of the named term (the first, should two share the name), as MATLAB
        rules use."""
        for index, term in enumerate(self.terms, start=1):
            if term.name == name:
                return index
        known = ", ".join(t.name for t in self.terms)
        raise SystemDefinitionError(f"variable {self.name!r} has no term {name!r} (it has {known})")


@dataclass(frozen=True)
class Rule:
    """IF inputs THEN outputs: 1-based term indices, negative for NOT, 0 for don't care.

    Parameters
    ----------
    antecedent : tuple of int
        One index per input.
    consequent : tuple of int
        One index per output (0: the rule does not set that output).
    weight : float, optional
        In [0, 1]; scales the rule's firing strength.
    connective : {"and", "or"}, optional
        How the antecedent's literals combine.
    """

    antecedent: tuple[int, ...]
    consequent: tuple[int, ...]
    weight: float = 1.0
    connective: Connective = "and"


@dataclass(frozen=True)
class FuzzySystem:
    """A Mamdani or Sugeno fuzzy inference system with MATLAB's methods and defaults.

    Parameters
    ----------
    name : str
        The system's name.
    type : {"mamdani", "sugeno"}
        The inference type.
    inputs, outputs : tuple of Variable
        The variables, in the order rules index them.
    rules : tuple of Rule
        The rule base.
    and_method, or_method, implication, aggregation, defuzzification : str, keyword-only
        MATLAB's method names (defaults min, max, min, max, centroid; Sugeno: wtaver).
    points : int, keyword-only
        Samples of each Mamdani output range for defuzzification (MATLAB's 101).
    description : str, keyword-only
        Free text, kept in smds JSON.

    Raises
    ------
    SystemDefinitionError
        Every problem found, in one message (names, ranges, parameters, rule indices, methods).
    """

    name: str
    type: SystemType
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    rules: tuple[Rule, ...]
    _: KW_ONLY  # the methods by name: FuzzySystem(name, type, inputs, outputs, rules, and_method="prod")
    and_method: AndMethod = "min"
    or_method: OrMethod = "max"
    implication: ImplicationMethod = "min"
    aggregation: AggregationMethod = "max"
    defuzzification: str = "centroid"
    points: int = 101
    description: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        problems = validate(self)
        if problems:
            raise SystemDefinitionError(f"fuzzy system {self.name!r}: " + "; ".join(problems))

    @cached_property
    def compiled(self) -> CompiledSystem:
        """The arrays the evaluator works on, built once per system."""
        return compile_system(self)

    def evaluate(
        self, inputs: np.ndarray | pd.DataFrame | Mapping, out_of_range: OutOfRangePolicy = "matlab"
    ) -> np.ndarray:
        """Crisp outputs of the system, as MATLAB's ``evalfis``.

        Parameters
        ----------
        inputs : array_like, DataFrame or mapping
            Shape (n, number of inputs), or one case of shape (number of inputs,). A plain
            array is taken in the order of ``inputs``; a DataFrame's columns (a dict's keys, a
            Series' entries) are matched to the inputs by name, whatever their order.
        out_of_range : {"matlab", "clip", "nan", "error"}
            An input outside its range: ``matlab`` evaluates it as it is (with a warning),
            ``clip`` evaluates the range's nearest end, ``nan`` gives NaN outputs for the case,
            ``error`` raises (see :mod:`smds_cli.fuzzy.input_checks`).

        Returns
        -------
        numpy.ndarray
            Shape (n, number of outputs); where no rule fires, the middle of the output's
            range (MATLAB's convention; :meth:`evaluate_detailed` flags those cases).

        Raises
        ------
        InputDataError
            Inputs that are not finite real numbers, of the wrong shape, or a missing, unknown
            or repeated name.
        """
        return evaluate(self, inputs, keep_firing=False, out_of_range=out_of_range).outputs

    def evaluate_detailed(
        self, inputs: np.ndarray | pd.DataFrame | Mapping, out_of_range: OutOfRangePolicy = "matlab"
    ) -> Evaluation:
        """Outputs with firing strengths and the no-rule-fired and out-of-range flags; inputs as
        :meth:`evaluate` takes them (by name from a DataFrame or dict)."""
        return evaluate(self, inputs, out_of_range=out_of_range)

    def rule_text(self, rule: Rule) -> str:
        """A rule in words: 'IF Ft_s is MW AND Fn_s is MH THEN Sm_s is MM (1)'."""
        return rule_text(self, rule)


def name_problems(what: str, name: object) -> list[str]:
    """Why ``name`` cannot name a system, variable or term: a .fis file quotes names with ' and
    holds one setting a line, so a name is a non-empty string without quotes or control
    characters (newlines, tabs)."""
    if not isinstance(name, str) or not name:
        return [f"{what} must be a non-empty string, but got {shown(name)}"]
    if len(name) > MAX_NAME_CHARS:
        return [f"{what} must be at most {MAX_NAME_CHARS} characters, but has {len(name):,}: {shown(name)}"]
    bad = sorted({c for c in name if c == "'" or ord(c) < 32 or ord(c) == 127})
    if bad:
        return [f"{what} {shown(name)} must not contain quotes or control characters, but has {brief(bad)}"]
    return []


def _range_problems(where: str, bounds: tuple, allow_point: bool) -> list[str]:
    if len(bounds) != 2 or not all(map(is_real_number, bounds)):
        return [f"{where} needs a range [low, high] of two numbers, but got {brief(bounds)}"]
    low, high = bounds
    relation = "low <= high" if allow_point else "low < high"
    if not all(math.isfinite(v) and abs(v) <= MAX_MAGNITUDE for v in bounds) or not (
        low <= high if allow_point else low < high
    ):
        return [f"{where} needs a finite range [low, high] with {relation}, but got {list(bounds)}"]
    return []


def _variable_problems(variable: Variable, role: str, n_inputs: int, sugeno_output: bool) -> list[str]:
    where = f"{role} {variable.name!r}"
    problems = name_problems(f"{role} name", variable.name)
    # A Sugeno output's range is used only for the no-rule-fired value: MATLAB writes [0 0].
    problems += _range_problems(where, tuple(variable.range), allow_point=sugeno_output)
    if not variable.terms and role == "output":
        problems.append(f"{where} has no terms")
    for k, term in enumerate(variable.terms, start=1):
        problems += name_problems(f"{where} term {k} name", term.name)
        if sugeno_output != (term.shape in SUGENO_SHAPES):
            kind = "constant or linear" if sugeno_output else "a membership function (not constant/linear)"
            problems.append(f"{where} term {term.name!r} must be {kind}, but is {term.shape}")
            continue
        problems += [f"{where} term {term.name!r}: {p}" for p in parameter_problems(term.shape, term.params, n_inputs)]
    return problems


def _is_index(value: object) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _rule_problems(system: FuzzySystem) -> list[str]:
    problems = []
    for number, rule in enumerate(system.rules, start=1):
        where = f"rule {number}"
        if len(rule.antecedent) != len(system.inputs) or len(rule.consequent) != len(system.outputs):
            problems.append(
                f"{where} expected {len(system.inputs)} inputs and {len(system.outputs)} outputs, "
                f"but got {len(rule.antecedent)} and {len(rule.consequent)}"
            )
            continue
        indices = rule.antecedent + rule.consequent
        if not all(map(_is_index, indices)):
            problems.append(f"{where} term indices must be whole numbers, but got {brief(indices)}")
            continue
        for variable, index in zip(system.inputs + system.outputs, indices):
            if abs(index) > len(variable.terms):
                problems.append(f"{where} names term {index} of {variable.name!r}, which has {len(variable.terms)}")
        if system.type == "sugeno" and any(i < 0 for i in rule.consequent):
            problems.append(f"{where}: a Sugeno rule cannot negate its output")
        if not (is_real_number(rule.weight) and 0 <= rule.weight <= 1):
            problems.append(f"{where} weight must be a number in [0, 1], but got {rule.weight!r}")
        if rule.connective not in ("and", "or"):
            problems.append(f"{where} connective must be 'and' or 'or', but got {rule.connective!r}")
    return problems


def _settings_problems(system: FuzzySystem) -> list[str]:
    problems = name_problems("system name", system.name)
    for attribute, allowed in METHODS.items():
        value = getattr(system, attribute)
        if value not in allowed:
            problems.append(f"{attribute} must be one of {', '.join(allowed)}, but got {value!r}")
    if system.defuzzification not in DEFUZZIFICATION[system.type]:
        methods = ", ".join(DEFUZZIFICATION[system.type])
        problems.append(f"{system.type} defuzzification must be one of {methods}, but got {system.defuzzification!r}")
    if not (_is_index(system.points) and MIN_POINTS <= system.points <= MAX_POINTS):
        problems.append(f"points must be a whole number from {MIN_POINTS} to {MAX_POINTS:,}, but got {system.points!r}")
    return problems


def implied_sets(system: FuzzySystem, output: int) -> int:
    """How many implied sets the evaluator tabulates for an output: one per distinct consequent
    term under max aggregation (rules sharing a term merge), else one per rule feeding it."""
    consequents = [rule.consequent[output] for rule in system.rules if len(rule.consequent) > output]
    feeding = [c for c in consequents if c != 0]
    try:
        return len(set(feeding)) if system.aggregation == "max" else len(feeding)
    except TypeError:  # unhashable indices: _rule_problems reports them
        return len(feeding)


def size_problems(system: FuzzySystem) -> list[str]:
    """A rule table or sample table past MAX_RULE_CELLS / MAX_SAMPLE_CELLS (checked first, before
    any work that grows with them)."""
    cells = len(system.rules) * (len(system.inputs) + len(system.outputs))
    if cells > MAX_RULE_CELLS:
        return [
            f"{len(system.rules):,} rules x {len(system.inputs) + len(system.outputs):,} variables are {cells:,} "
            f"rule-table entries, more than the {MAX_RULE_CELLS:,} smds evaluates"
        ]
    if system.type != "mamdani" or not isinstance(system.points, int):
        return []
    sets = sum(implied_sets(system, o) for o in range(len(system.outputs)))
    if sets * system.points > MAX_SAMPLE_CELLS:
        return [
            f"{sets:,} implied output sets x {system.points:,} points are {sets * system.points:,} sampled values, "
            f"more than the {MAX_SAMPLE_CELLS:,} smds tabulates: use fewer points"
        ]
    return []


def validate(system: FuzzySystem) -> list[str]:
    """Every problem with the system, collected rather than stopping at the first (a system too
    large to evaluate is refused on that alone)."""
    if system.type not in DEFUZZIFICATION:
        return [f"type must be mamdani or sugeno, but got {system.type!r}"]
    too_large = size_problems(system)
    if too_large:
        return too_large
    problems = _settings_problems(system)
    if not system.inputs or not system.outputs:
        problems.append("a system needs at least one input and one output")
    names = [v.name for v in system.inputs + system.outputs]
    duplicates = sorted((n for n, count in Counter(names).items() if count > 1), key=str)
    if duplicates:
        problems.append(
            f"variable names must be unique, but {brief(duplicates)} appear more than once in {brief(names)}"
        )
    for variable in system.inputs:
        problems += _variable_problems(variable, "input", len(system.inputs), sugeno_output=False)
    for variable in system.outputs:
        problems += _variable_problems(variable, "output", len(system.inputs), system.type == "sugeno")
    return problems + _rule_problems(system)
