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


def _every_shape(name: str) -> Variable:
    """One input with a set of every shape, their extreme branches included (a step smf and
    zmf, a flat sigmoid, a negative bell exponent, a single-point triangle, both shoulders)."""
    terms = (
        Term("tri", "trimf", (0.0, 2.0, 5.0)),
        Term("trap", "trapmf", (1.0, 3.0, 4.0, 8.0)),
        Term("g", "gaussmf", (1.5, 5.0)),
        Term("g2", "gauss2mf", (1.0, 3.0, 2.0, 6.0)),
        Term("bell", "gbellmf", (2.0, 3.0, 5.0)),
        Term("bell-", "gbellmf", (2.0, -1.5, 5.0)),
        Term("sig", "sigmf", (2.0, 5.0)),
        Term("flat", "sigmf", (0.0, 5.0)),
        Term("dsig", "dsigmf", (3.0, 2.0, 3.0, 7.0)),
        Term("psig", "psigmf", (3.0, 2.0, -3.0, 7.0)),
        Term("s", "smf", (2.0, 8.0)),
        Term("s step", "smf", (6.0, 6.0)),
        Term("z", "zmf", (1.0, 9.0)),
        Term("z step", "zmf", (7.0, 3.0)),
        Term("pi", "pimf", (1.0, 4.0, 5.0, 9.0)),
        Term("left", "trapmf", (-np.inf, -np.inf, 2.0, 4.0)),
        Term("right", "trapmf", (6.0, 8.0, np.inf, np.inf)),
        Term("point", "trimf", (3.0, 3.0, 3.0)),
    )
    return Variable(name, (0.0, 10.0), terms)


def odd_systems() -> dict[str, FuzzySystem]:
    """Hand-made systems at the edges of what a system may be, by name: no rules, an input with
    one set and one with none, names that C comments must escape, ten inputs, huge and tiny
    parameters, and every shape with OR, NOT, don't care, weights and two outputs."""
    one = Variable("one set", (-5.0, 5.0), (Term("only", "gaussmf", (2.0, 0.0)),))
    out = Variable("out", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.2, 0.5)), Term("c", "trapmf", (0.5, 0.8, 1.0, 1.0))))
    two = Variable("two", (-100.0, 100.0), (Term("n", "zmf", (-80.0, 0.0)), Term("p", "smf", (0.0, 80.0))))
    constant = Variable("k", (0.0, 0.0), (Term("k", "constant", (3.0,)),))
    linear = Variable("l", (0.0, 0.0), (Term("flat", "constant", (-2.0,)), Term("slope", "linear", (1.5, -0.25, 4.0))))
    shapes = _every_shape("x */ /* ???/ σ")
    rng = np.random.default_rng(5)
    rules = []
    for k in range(len(shapes.terms)):
        antecedent = (int(rng.choice([1, -1])) * (k + 1), int(rng.choice([0, 1, -1])))
        consequent = (int(rng.integers(1, 3)) * int(rng.choice([1, 1, -1])), int(rng.integers(0, 3)))
        rules.append(Rule(antecedent, consequent, float(rng.choice([1.0, 0.3, 0.0])), str(rng.choice(["and", "or"]))))
    ten = tuple(
        Variable(f"i{k}", (0.0, 1.0), (Term("lo", "trapmf", (0, 0, 0.3, 0.7)), Term("hi", "trapmf", (0.3, 0.7, 1, 1))))
        for k in range(10)
    )
    ten_rules = tuple(
        Rule(tuple(int(v) for v in rng.integers(0, 3, 10)), (int(rng.integers(1, 3)),)) for _ in range(40)
    )
    tiny = Variable(
        "t", (0.0, 1e-12), (Term("g", "gaussmf", (1e-13, 5e-13)), Term("narrowest", "gaussmf", (1e-160, 5e-13)))
    )
    huge = Variable("h", (-1e12, 1e12), (Term("g", "gaussmf", (1e11, 0.0)), Term("widest", "gaussmf", (1e160, 0.0))))
    small = Variable(
        "o", (-1e-6, 1e-6), (Term("a", "trimf", (-1e-6, -5e-7, 0.0)), Term("b", "trimf", (0.0, 5e-7, 1e-6)))
    )
    return {
        "no rules": FuzzySystem("none", "mamdani", (one,), (out,), ()),
        "no rules, sugeno": FuzzySystem("none", "sugeno", (one,), (constant,), (), defuzzification="wtaver"),
        "one set and none": FuzzySystem(
            "sets", "mamdani", (one, Variable("no set", (0.0, 1.0), ())), (out, two), (Rule((1, 0), (2, 1)),)
        ),
        "names to escape": FuzzySystem(
            "a */ b /* c ???/ σ",
            "mamdani",
            (Variable("Ft */ s", (0.0, 10.0), shapes.terms[:3], "g/* f ??/"),),
            (Variable("Sm /* s", (0.0, 1.0), out.terms, "*/"),),
            (Rule((1,), (1,)), Rule((-2,), (2,), 0.5), Rule((3,), (-1,))),
        ),
        "ten inputs": FuzzySystem("ten", "mamdani", ten, (out,), ten_rules),
        "huge and tiny": FuzzySystem(
            "extremes", "mamdani", (tiny, huge), (small,), (Rule((1, 1), (1,)), Rule((2, 2), (2,), 0.5, "or"))
        ),
        "every shape": FuzzySystem("shapes", "mamdani", (shapes, one), (out, two), tuple(rules), points=57),
        "every shape, max, prod, som": FuzzySystem(
            "shapes", "mamdani", (shapes, one), (out, two), tuple(rules), implication="prod", defuzzification="som"
        ),
        "every shape, sugeno, wtsum": FuzzySystem(
            "shapes",
            "sugeno",
            (shapes, one),
            (linear, constant),
            tuple(Rule(r.antecedent, (abs(r.consequent[0]), 1), r.weight, r.connective) for r in rules),
            or_method="probor",
            defuzzification="wtsum",
        ),
        "every shape, prod, sum, bisector": FuzzySystem(
            "shapes",
            "mamdani",
            (shapes, one),
            (out, two),
            tuple(rules),
            and_method="prod",
            or_method="probor",
            implication="prod",
            aggregation="sum",
            defuzzification="bisector",
        ),
    }
