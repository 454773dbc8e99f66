"""Random valid fuzzy systems that draw on every membership function and operator the engine
has, for checks against other implementations of the same computation (the C export)."""

from __future__ import annotations

import numpy as np

from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

SHAPES = ("trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "smf", "zmf", "pimf")


def random_term(rng: np.random.Generator, name: str, low: float, high: float) -> Term:
    """A set of a random shape with parameters spread over [low, high] (shoulders, infinite
    feet, steps and negative exponents included)."""
    shape = str(rng.choice(SHAPES))
    span = high - low
    points = np.sort(rng.uniform(low - 0.2 * span, high + 0.2 * span, 4))
    width = float(rng.uniform(0.05, 0.5) * span)
    if shape == "trimf":
        params = tuple(points[:3])
    elif shape == "trapmf":
        a, b, c, d = points
        params = (float(rng.choice([a, b, -np.inf])), b, c, float(rng.choice([c, d, np.inf])))
        params = (min(params[0], b), b, c, max(params[3], c))
    elif shape == "gaussmf":
        params = (width, points[1])
    elif shape == "gauss2mf":
        params = (width, points[1], float(rng.uniform(0.05, 0.5) * span), points[2])
    elif shape == "gbellmf":
        params = (width, float(rng.choice([0.5, 1.0, 2.5, -1.0])), points[1])
    elif shape in ("sigmf", "dsigmf", "psigmf"):
        slope = float(rng.choice([-1, 1]) * rng.uniform(0.5, 20) / span)
        params = (slope, points[1]) if shape == "sigmf" else (slope, points[1], -slope, points[2])
    elif shape in ("smf", "zmf"):
        params = (points[1], points[2]) if rng.random() < 0.8 else (points[2], points[1])
    else:  # pimf
        params = tuple(points)
    return Term(name, shape, tuple(float(p) for p in params))


def _variable(rng, name: str, count: int) -> Variable:
    low = float(rng.uniform(-50, 50))
    high = low + float(rng.uniform(1, 100))
    return Variable(name, (low, high), tuple(random_term(rng, f"{name}{k}", low, high) for k in range(count)))


def _sugeno_output(rng, name: str, n_inputs: int) -> Variable:
    terms = []
    for k in range(int(rng.integers(2, 4))):
        if rng.random() < 0.5:
            terms.append(Term(f"{name}{k}", "constant", (float(rng.uniform(-10, 10)),)))
        else:
            terms.append(Term(f"{name}{k}", "linear", tuple(float(v) for v in rng.uniform(-2, 2, n_inputs + 1))))
    return Variable(name, (0.0, 0.0), tuple(terms))


def _rules(rng, inputs, outputs, negate_outputs: bool) -> tuple[Rule, ...]:
    rules = []
    for _ in range(int(rng.integers(3, 9))):
        antecedent = []
        for variable in inputs:
            index = int(rng.integers(0, len(variable.terms) + 1))
            antecedent.append(-index if index and rng.random() < 0.2 else index)
        consequent = []
        for variable in outputs:
            index = int(rng.integers(0 if len(outputs) > 1 else 1, len(variable.terms) + 1))
            consequent.append(-index if negate_outputs and index and rng.random() < 0.15 else index)
        weight = 1.0 if rng.random() < 0.5 else float(rng.uniform(0.1, 1.0))
        connective = "or" if rng.random() < 0.3 else "and"
        rules.append(Rule(tuple(antecedent), tuple(consequent), weight, connective))
    return tuple(rules)


def random_system(rng: np.random.Generator) -> FuzzySystem:
    """A random Mamdani or Sugeno system of one to three inputs and one to two outputs."""
    n_inputs, n_outputs = int(rng.integers(1, 4)), int(rng.integers(1, 3))
    inputs = tuple(_variable(rng, f"in{i}", int(rng.integers(2, 5))) for i in range(n_inputs))
    common = {
        "and_method": str(rng.choice(["min", "prod"])),
        "or_method": str(rng.choice(["max", "probor"])),
    }
    if rng.random() < 0.3:
        outputs = tuple(_sugeno_output(rng, f"out{o}", n_inputs) for o in range(n_outputs))
        rules = _rules(rng, inputs, outputs, negate_outputs=False)
        defuzzification = str(rng.choice(["wtaver", "wtsum"]))
        return FuzzySystem("random", "sugeno", inputs, outputs, rules, defuzzification=defuzzification, **common)
    outputs = tuple(_variable(rng, f"out{o}", int(rng.integers(2, 5))) for o in range(n_outputs))
    return FuzzySystem(
        "random",
        "mamdani",
        inputs,
        outputs,
        _rules(rng, inputs, outputs, negate_outputs=True),
        implication=str(rng.choice(["min", "prod"])),
        aggregation=str(rng.choice(["max", "sum", "probor"])),
        defuzzification=str(rng.choice(["centroid", "bisector", "mom", "som", "lom"])),
        points=int(rng.choice([21, 101, 257])),
        **common,
    )
