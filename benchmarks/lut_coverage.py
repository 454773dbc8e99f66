"""Does a lookup table's stated bound hold? The engine against the table (smds fis export
--to lut) on 400,000 uniform random inputs, for the paper's SMDS at three bounds, the default
design, a narrow Gaussian and a narrow bell bump, and 12 random systems of narrow sets
(docs/design.md, "smds fis export"). Run: python benchmarks/lut_coverage.py
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from smds_cli.datasets import dataset_path
from smds_cli.design.sets import DesignSettings, design_sets, training_points
from smds_cli.design.validation import design_with
from smds_cli.fuzzy.loading import load_fis
from smds_cli.fuzzy.lookup_table import build_lookup_table, interpolate
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from smds_cli.trials.human_table import read_human_table

CASES = 400_000
ALWAYS = Term("always", "trapmf", (-np.inf, -np.inf, np.inf, np.inf))
NARROW_SHAPES = ("gaussmf", "gbellmf", "sigmf", "trimf", "gauss2mf", "pimf", "smf", "dsigmf")


def coverage(name: str, system: FuzzySystem, bound: float | None) -> None:
    start = time.perf_counter()
    table = build_lookup_table(system, bound)
    rng = np.random.default_rng(0)
    x = np.column_stack([rng.uniform(*v.range, CASES) for v in system.inputs])
    error = np.abs(system.evaluate(x) - interpolate(table.axes, table.values, x)).max(axis=1)
    nodes = " x ".join(str(a.size) for a in table.axes)
    print(
        f"{name}: bound {table.bound[0]:.4g}, {nodes} nodes, largest on the checks {table.measured[0]:.3g}, "
        f"on {CASES:,} random inputs {error.max():.3g}, over the bound {(error > table.bound[0]).sum()} "
        f"({time.perf_counter() - start:.1f} s)"
    )


def bump(term: Term) -> FuzzySystem:
    x = Variable("x", (0.0, 100.0), (ALWAYS, term))
    y = Variable("y", (0.0, 10.0), (Term("lo", "trimf", (0.0, 0.0, 5.0)), Term("hi", "trimf", (5.0, 10.0, 10.0))))
    return FuzzySystem("bump", "mamdani", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))))


def narrow_variable(rng: np.random.Generator, name: str) -> Variable:
    terms = [ALWAYS]
    for j in range(3):
        c, w = float(rng.uniform(0, 100)), float(rng.uniform(0.2, 3))
        shape = NARROW_SHAPES[int(rng.integers(len(NARROW_SHAPES)))]
        params = {
            "gaussmf": (w, c),
            "gbellmf": (w, float(rng.choice([1, 3, 8])), c),
            "sigmf": (float(rng.choice([-1, 1])) * 5 / w, c),
            "trimf": (c - w, c, c + w),
            "gauss2mf": (w, c, w / 2, c + w),
            "pimf": (c - w, c, c + w / 3, c + w),
            "smf": (c, c + w),
            "dsigmf": (5 / w, c, 5 / w, c + 2 * w),
        }[shape]
        terms.append(Term(f"{name}{j}", shape, params))
    return Variable(name, (0.0, 100.0), tuple(terms))


def narrow_system(seed: int) -> FuzzySystem:
    """Two inputs of three narrow sets each (0.2-3 of the range of 100) beside one that always
    holds, random rules, min or prod implication, max or sum aggregation."""
    rng = np.random.default_rng(100 + seed)
    a, b = narrow_variable(rng, "a"), narrow_variable(rng, "b")
    y = Variable(
        "y",
        (0.0, 10.0),
        (Term("lo", "trimf", (0, 0, 5)), Term("mid", "gaussmf", (1, 5)), Term("hi", "trimf", (5, 10, 10))),
    )
    rules = [Rule((1, 1), (2,), 0.2)]
    for _ in range(6):
        antecedent = (int(rng.integers(2, 5)), int(rng.integers(0, 5)))
        rules.append(Rule(antecedent, (int(rng.integers(1, 4)),), 1.0, str(rng.choice(["and", "or"]))))
    methods = {"implication": str(rng.choice(["min", "prod"])), "aggregation": str(rng.choice(["max", "sum"]))}
    return FuzzySystem("narrow", "mamdani", (a, b), (y,), tuple(rules), **methods)


def main() -> None:
    warnings.simplefilter("ignore")
    paper = load_fis("paper")
    for bound in (None, 1.0, 3.0):
        coverage(f"paper's SMDS, bound {bound or 'default'}", paper, bound)
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    (designed,) = design_with(points, design_sets(points, DesignSettings()), (0.5,))
    coverage("designed (default)", designed, None)
    coverage("Gaussian bump", bump(Term("bump", "gaussmf", (0.4, 40.6))), 0.5)
    coverage("bell bump", bump(Term("bell", "gbellmf", (0.3, 4.0, 63.3))), 0.5)
    for seed in range(12):
        coverage(f"narrow sets {seed}", narrow_system(seed), 0.05)


if __name__ == "__main__":
    main()
