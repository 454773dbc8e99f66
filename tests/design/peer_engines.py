"""Other engines on a written .fis file: a plain reader of the file (its own few regular
expressions, not smds's reader), pyfuzzylite 7 and scikit-fuzzy, each with its documented
defuzzifier settings, for the tests that the written system means the same elsewhere and for
benchmarks/engines_agree.py."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

SECTION = re.compile(r"^\[(\w+)\]\s*$")
MF = re.compile(r"^MF\d+='([^']*)':'(\w+)',\[([^\]]*)\]$")
RULE = re.compile(r"^([-\d ]+),([-\d ]+)\(([\d.e+-]+)\)\s*:\s*(\d)$")
BIG = 1e12  # scikit-fuzzy's trapmf cannot take infinite feet


@dataclass(frozen=True)
class PlainVariable:
    name: str
    low: float
    high: float
    terms: list[tuple[str, str, list[float]]]  # (name, shape, params)


@dataclass(frozen=True)
class PlainSystem:
    """What a two-input, one-output .fis file says, read without smds."""

    methods: dict[str, str]
    inputs: list[PlainVariable]
    output: PlainVariable
    rules: list[tuple[list[int], int, float, int]]  # (antecedent, consequent, weight, connective)


def read_plain_fis(text: str) -> PlainSystem:
    sections: dict[str, list[str]] = {}
    name = ""
    for line in (raw.strip() for raw in text.splitlines()):
        match = SECTION.match(line)
        if match:
            name = match.group(1)
            sections[name] = []
        elif line:
            sections[name].append(line)

    def variable(lines: list[str]) -> PlainVariable:
        keys = dict(line.split("=", 1) for line in lines if not line.startswith("MF"))
        low, high = (float(v) for v in keys["Range"].strip("[]").split())
        terms = []
        for line in lines:
            found = MF.match(line)
            if found:
                terms.append((found.group(1), found.group(2), [float(v) for v in found.group(3).split()]))
        return PlainVariable(keys["Name"].strip("'"), low, high, terms)

    methods = {k: v.strip("'") for k, v in (line.split("=", 1) for line in sections["System"])}
    rules = []
    for line in sections["Rules"]:
        found = RULE.match(line)
        antecedent, consequent = [int(v) for v in found.group(1).split()], int(found.group(2))
        rules.append((antecedent, consequent, float(found.group(3)), int(found.group(4))))
    inputs = [variable(sections[k]) for k in sorted(s for s in sections if s.startswith("Input"))]
    return PlainSystem(methods, inputs, variable(sections["Output1"]), rules)


def fuzzylite_evaluator(plain: PlainSystem):
    """pyfuzzylite 7 (one case per call), its documented defaults: Centroid's resolution 100
    (the midpoint rule over the output range); AND/implication/aggregation as the file says. A
    Sugeno file (Type='sugeno', constant outputs) gets fuzzylite's Constant terms and its
    WeightedAverage, no implication and no aggregation, as fuzzylite's Takagi-Sugeno examples."""
    import fuzzylite as fl

    # pyfuzzylite 7 formats its sets for a debug log line at every sample (f-strings, made
    # whatever the log level): short names change nothing but the time (63 s to 20 s here).
    fl.Aggregated.__str__ = lambda self: "aggregated"
    fl.Activated.__str__ = lambda self: "activated"
    norms = {"min": fl.Minimum(), "prod": fl.AlgebraicProduct(), "max": fl.Maximum(), "sum": fl.UnboundedSum()}

    sugeno = plain.methods["Type"] == "sugeno"

    def term(name, shape, params):
        kinds = {"trimf": fl.Triangle, "trapmf": fl.Trapezoid, "constant": fl.Constant}
        return kinds[shape](name, *params)

    def variables(kind, v, **extra):
        return kind(name=v.name, minimum=v.low, maximum=v.high, terms=[term(*t) for t in v.terms], **extra)

    methods = plain.methods
    aggregation, defuzzifier = (None, fl.WeightedAverage()) if sugeno else (norms[methods["AggMethod"]], fl.Centroid())
    output = variables(fl.OutputVariable, plain.output, aggregation=aggregation, defuzzifier=defuzzifier)
    block = fl.RuleBlock(
        conjunction=norms[methods["AndMethod"]],
        implication=None if sugeno else norms[methods["ImpMethod"]],
        activation=fl.General(),
    )
    engine = fl.Engine(
        name="peer",
        input_variables=[variables(fl.InputVariable, v) for v in plain.inputs],
        output_variables=[output],
        rule_blocks=[block],
    )
    for antecedent, consequent, weight, _ in plain.rules:
        conditions = " and ".join(f"{v.name} is {v.terms[i - 1][0]}" for v, i in zip(plain.inputs, antecedent))
        then = f"{plain.output.name} is {plain.output.terms[consequent - 1][0]}"
        block.rules.append(fl.Rule.create(f"if {conditions} then {then} with {weight!r}", engine))

    def evaluate(inputs: np.ndarray) -> np.ndarray:
        result = np.empty(len(inputs))
        for k, row in enumerate(inputs.tolist()):
            for variable, value in zip(engine.input_variables, row):
                variable.value = value
            engine.process()
            result[k] = engine.output_variables[0].value
        return result

    return evaluate


def _skfuzzy_degrees(skfuzzy, shape: str, params: list[float], x: np.ndarray) -> np.ndarray:
    if shape == "trimf":
        return skfuzzy.trimf(x, params)
    return skfuzzy.trapmf(x, [max(min(p, BIG), -BIG) for p in params])


def skfuzzy_evaluator(plain: PlainSystem, points: int = 101):
    """scikit-fuzzy's membership functions and its documented centroid (``defuzz(x, mf,
    'centroid')``: the exact centroid of the piecewise-linear set through the samples), on
    MATLAB's ``points`` samples of the output range; AND, implication and aggregation by numpy
    as the file says, as scikit-fuzzy's own tipping example composes them (its control API
    fixes implication to min and aggregation to max)."""
    import skfuzzy

    universe = np.linspace(plain.output.low, plain.output.high, points)
    tables = np.array([_skfuzzy_degrees(skfuzzy, s, p, universe) for _, s, p in plain.output.terms])
    methods = plain.methods

    def evaluate(inputs: np.ndarray) -> np.ndarray:
        degrees = [
            np.array([_skfuzzy_degrees(skfuzzy, s, p, inputs[:, i]) for _, s, p in v.terms])
            for i, v in enumerate(plain.inputs)
        ]
        aggregated = np.zeros((len(inputs), points))
        for antecedent, consequent, weight, _ in plain.rules:
            literals = np.array([degrees[i][j - 1] for i, j in enumerate(antecedent)])
            strength = (literals.prod(axis=0) if methods["AndMethod"] == "prod" else literals.min(axis=0)) * weight
            shape = tables[consequent - 1][None, :]
            implied = strength[:, None] * shape if methods["ImpMethod"] == "prod" else np.fmin(strength[:, None], shape)
            aggregated = aggregated + implied if methods["AggMethod"] == "sum" else np.fmax(aggregated, implied)
        return np.array([skfuzzy.defuzz(universe, row, "centroid") for row in aggregated])

    return evaluate


def skfuzzy_control_evaluator(plain: PlainSystem, points: int = 101):
    """scikit-fuzzy's control API (min implication and max aggregation, which it fixes; AND
    min), its universes MATLAB's ``points`` samples of each range; only for systems of those
    methods."""
    import skfuzzy
    from skfuzzy import control

    def variable(kind, v):
        universe = np.linspace(v.low, v.high, points)
        made = kind(universe, v.name)
        for name, shape, params in v.terms:
            made[name] = _skfuzzy_degrees(skfuzzy, shape, params, universe)
        return made

    antecedents = [variable(control.Antecedent, v) for v in plain.inputs]
    consequent = variable(control.Consequent, plain.output)
    rules = []
    for antecedent, then, weight, _ in plain.rules:
        condition = antecedents[0][plain.inputs[0].terms[antecedent[0] - 1][0]]
        for made, v, j in zip(antecedents[1:], plain.inputs[1:], antecedent[1:]):
            condition = condition & made[v.terms[j - 1][0]]
        rules.append(control.Rule(condition, consequent[plain.output.terms[then - 1][0]] % weight))

    def evaluate(inputs: np.ndarray) -> np.ndarray:
        simulation = control.ControlSystemSimulation(control.ControlSystem(rules))
        for i, v in enumerate(plain.inputs):
            simulation.input[v.name] = inputs[:, i]
        simulation.compute()
        return np.asarray(simulation.output[plain.output.name])

    return evaluate
