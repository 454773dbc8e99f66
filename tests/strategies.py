"""Hypothesis strategies shared by the engine's tests: random valid terms, variables and
Mamdani systems of every MATLAB shape and method, and random inputs over their ranges."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable


def _sorted_params(draw, count: int, low: float, high: float) -> tuple[float, ...]:
    values = sorted(draw(st.lists(st.floats(low, high, allow_nan=False), min_size=count, max_size=count)))
    return tuple(float(v) for v in values)


@st.composite
def terms(draw, low: float = 0.0, high: float = 10.0, shapes: tuple[str, ...] | None = None) -> Term:
    """A valid input/output term on [low, high] of any MATLAB shape."""
    shape = draw(
        st.sampled_from(
            shapes
            or ("trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "smf", "zmf", "pimf")
        )
    )
    span = high - low
    position = st.floats(low, high, allow_nan=False)
    width = st.floats(span / 20, span, allow_nan=False)
    slope = st.floats(0.2, 5.0).map(lambda s: s / span * 10) | st.floats(-5.0, -0.2).map(lambda s: s / span * 10)
    if shape == "trimf":
        params = _sorted_params(draw, 3, low - span / 4, high + span / 4)
    elif shape in ("trapmf", "pimf"):
        params = _sorted_params(draw, 4, low - span / 4, high + span / 4)
        if shape == "trapmf" and draw(st.booleans()):
            params = (-math.inf, -math.inf, *params[2:]) if draw(st.booleans()) else (*params[:2], math.inf, math.inf)
    elif shape == "gaussmf":
        params = (draw(width), draw(position))
    elif shape == "gauss2mf":
        c1, c2 = sorted((draw(position), draw(position)))
        params = (draw(width), c1, draw(width), c2)
    elif shape == "gbellmf":
        params = (draw(width), draw(st.floats(0.5, 4.0)), draw(position))
    elif shape == "sigmf":
        params = (draw(slope), draw(position))
    elif shape in ("dsigmf", "psigmf"):
        params = (draw(slope), draw(position), draw(slope), draw(position))
    else:  # smf, zmf
        params = _sorted_params(draw, 2, low, high)
    return Term(f"t{draw(st.integers(0, 10**6))}", shape, params)


@st.composite
def variables(draw, name: str, n_terms: int | None = None, shapes=None) -> Variable:
    low = draw(st.floats(-100, 100, allow_nan=False))
    high = low + draw(st.floats(1, 200, allow_nan=False))
    count = n_terms or draw(st.integers(1, 4))
    chosen = [draw(terms(low, high, shapes)) for _ in range(count)]
    chosen = [Term(f"{name}{k}", t.shape, t.params) for k, t in enumerate(chosen)]
    return Variable(name, (low, high), tuple(chosen))


@st.composite
def mamdani_systems(draw, shapes=None, methods: bool = True) -> FuzzySystem:
    """A random valid Mamdani system: 1-3 inputs, 1-2 outputs, rules with NOT, don't care, OR, weights."""
    inputs = tuple(draw(variables(f"in{i}", shapes=shapes)) for i in range(draw(st.integers(1, 3))))
    outputs = tuple(draw(variables(f"out{o}", shapes=shapes)) for o in range(draw(st.integers(1, 2))))
    rules = []
    for _ in range(draw(st.integers(1, 8))):
        antecedent = tuple(draw(st.integers(-len(v.terms), len(v.terms))) for v in inputs)
        consequent = tuple(draw(st.integers(-len(v.terms), len(v.terms))) for v in outputs)
        # Weights of 0 or from 1e-250: a weight within a few hundred binary orders of the smallest
        # normal double (2.2e-308, which hypothesis found) leaves its products of memberships
        # subnormal, with a few digits of precision, and MATLAB's sampled sums and the clipped
        # centroid then differ past the 1e-9 the tests hold (5.6e-9 measured).
        small = draw(st.one_of(st.just(0.0), st.floats(1e-250, 1)))
        weight = draw(st.sampled_from([1.0, 1.0, 0.5, 0.25, small]))
        rules.append(Rule(antecedent, consequent, weight, draw(st.sampled_from(["and", "or"]))))
    options = {}
    if methods:
        options = dict(
            and_method=draw(st.sampled_from(["min", "prod"])),
            or_method=draw(st.sampled_from(["max", "probor"])),
            implication=draw(st.sampled_from(["min", "prod"])),
            aggregation=draw(st.sampled_from(["max", "sum", "probor"])),
            defuzzification=draw(st.sampled_from(["centroid", "bisector", "mom", "som", "lom"])),
        )
    return FuzzySystem(
        "random", "mamdani", inputs, outputs, tuple(rules), points=draw(st.sampled_from([11, 101, 257])), **options
    )


def inputs_for(system: FuzzySystem, rng: np.random.Generator, n: int) -> np.ndarray:
    """Random inputs over each input's range, 10 % beyond either end."""
    columns = []
    for variable in system.inputs:
        low, high = variable.range
        margin = (high - low) * 0.1
        columns.append(rng.uniform(low - margin, high + margin, n))
    return np.column_stack(columns)
