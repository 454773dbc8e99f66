"""A fuzzy system compiled to the arrays the evaluator works on, built once per system.

Input terms become trapezoid parameter rows (trimf and trapmf) or (shape, params) entries
(the other shapes); each rule becomes the rows of its literals in one matrix of degrees; each
output becomes a plan of its implied sets sampled at ``points`` evenly spaced values of its
range, both ends included, as MATLAB samples them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from smds_cli.fuzzy.clipped_centroid import ClipTables, build_clip_tables
from smds_cli.fuzzy.membership import TRAPEZOID_SHAPES, trapezoid_rows
from smds_cli.fuzzy.single_case import ScalarPlan, scalar_plan

if TYPE_CHECKING:
    from smds_cli.fuzzy.system import FuzzySystem


@dataclass(kw_only=True, frozen=True)
class OutputPlan:
    """One output's implied sets: which rules feed each and its shape on the sample points."""

    sample_x: np.ndarray  # (points,)
    group_rules: tuple[np.ndarray, ...]  # rule indices feeding each implied set
    group_table: np.ndarray  # (groups, points) membership of each set's term
    group_span: np.ndarray  # (groups, 2) first and past-last sample point where table > 0
    sugeno_terms: np.ndarray  # (rules, inputs + 1) linear coefficients, Sugeno only
    midpoint: float
    clip: ClipTables | None = None  # min-max-centroid systems: see smds_cli.fuzzy.clipped_centroid

    @property
    def spans(self) -> list[tuple[int, int]]:
        return [tuple(span) for span in self.group_span.tolist()]


@dataclass(kw_only=True, frozen=True)
class CompiledSystem:
    """A fuzzy system as arrays: input term parameters, rule gather indices, output plans."""

    trapezoid_params: tuple[np.ndarray, ...]  # per input: (6, trapezoid terms) a b c d rise fall
    trapezoid_rows: tuple[np.ndarray, ...]  # per input: rows of those terms in the term matrix
    other_terms: tuple[tuple[int, int, str, tuple[float, ...]], ...]  # (input, row, shape, params)
    n_terms: int
    negated: bool  # some rule has a NOT literal
    antecedent_lists: tuple[tuple[int, ...], ...]  # antecedent_rows as Python ints, per rule
    term_offsets: tuple[int, ...]  # first row of each input's terms, and the total
    antecedent_rows: np.ndarray  # (rules, inputs) rows of the literal matrix
    and_rules: np.ndarray  # (rules,) bool
    weights: np.ndarray  # (rules,)
    weighted: bool  # any weight below 1
    input_ranges: np.ndarray  # (inputs, 2)
    plans: tuple[OutputPlan, ...]

    @cached_property
    def scalar(self) -> ScalarPlan:
        """The same arrays as Python lists, for the one-case path."""
        return scalar_plan(self)


def _output_plan(system: FuzzySystem, output: int) -> OutputPlan:
    variable = system.outputs[output]
    low, high = variable.range
    step = (high - low) / (system.points - 1)
    sample_x = low + step * np.arange(system.points)
    consequents = np.array([rule.consequent[output] for rule in system.rules], dtype=int).reshape(-1)
    feeding = np.flatnonzero(consequents != 0)
    if system.type == "sugeno" or system.aggregation != "max":
        # Each rule is its own implied set; only max aggregation lets rules sharing a term merge.
        literals = [(int(consequents[r]),) for r in feeding]
        group_rules = tuple(np.array([r]) for r in feeding)
    else:
        terms = sorted({int(consequents[r]) for r in feeding})
        group_rules = tuple(feeding[consequents[feeding] == term] for term in terms)
        literals = [(term,) for term in terms]
    sugeno_terms = np.zeros((len(system.rules), len(system.inputs) + 1))
    if system.type == "sugeno":
        for r in feeding:
            term = variable.terms[consequents[r] - 1]
            sugeno_terms[r, -1] = term.params[-1]
            if term.shape == "linear":
                sugeno_terms[r, :-1] = term.params[:-1]
        table = np.zeros((len(group_rules), system.points))
    else:
        rows = []
        for (lit,) in literals:
            mu = variable.terms[abs(lit) - 1].membership(sample_x)
            rows.append(1.0 - mu if lit < 0 else mu)
        table = np.array(rows, dtype=float).reshape(-1, system.points)
    span = np.zeros((len(group_rules), 2), dtype=np.intp)
    for g, row in enumerate(table):
        reached = np.flatnonzero(row > 0)
        span[g] = (reached[0], reached[-1] + 1) if reached.size else (0, 0)
    clip = None
    min_max_centroid = (system.implication, system.aggregation, system.defuzzification) == ("min", "max", "centroid")
    if system.type == "mamdani" and min_max_centroid and len(group_rules) <= 63:
        clip = build_clip_tables(table, sample_x)
    return OutputPlan(
        sample_x=sample_x,
        group_rules=group_rules,
        group_table=table,
        group_span=span,
        sugeno_terms=sugeno_terms,
        midpoint=(low + high) / 2.0,
        clip=clip,
    )


def compile_system(system: FuzzySystem) -> CompiledSystem:
    """Turn a system's records into the arrays :func:`evaluate` uses."""
    offsets = np.cumsum([0] + [len(v.terms) for v in system.inputs])
    n_terms = int(offsets[-1])
    rows_per_input, params_per_input, other_terms = [], [], []
    for i, variable in enumerate(system.inputs):
        rows, params = trapezoid_rows(variable.terms, offsets[i])
        rows_per_input.append(rows)
        params_per_input.append(params)
        other_terms += [
            (i, int(offsets[i] + k), t.shape, t.params)
            for k, t in enumerate(variable.terms)
            if t.shape not in TRAPEZOID_SHAPES
        ]
    # Literal matrix rows: degrees, then complements (NOT), then a row of ones and one of zeros
    # (don't care is 1 under AND and 0 under OR, as in MATLAB).
    antecedent_rows = np.zeros((len(system.rules), len(system.inputs)), dtype=np.intp)
    for r, rule in enumerate(system.rules):
        for i, index in enumerate(rule.antecedent):
            if index > 0:
                antecedent_rows[r, i] = offsets[i] + index - 1
            elif index < 0:
                antecedent_rows[r, i] = n_terms + offsets[i] - index - 1
            else:
                antecedent_rows[r, i] = 2 * n_terms + (0 if rule.connective == "and" else 1)
    return CompiledSystem(
        trapezoid_params=tuple(params_per_input),
        trapezoid_rows=tuple(rows_per_input),
        other_terms=tuple(other_terms),
        n_terms=n_terms,
        negated=bool(((antecedent_rows >= n_terms) & (antecedent_rows < 2 * n_terms)).any()),
        antecedent_lists=tuple(tuple(r) for r in antecedent_rows.tolist()),
        term_offsets=tuple(int(o) for o in offsets),
        antecedent_rows=antecedent_rows,
        and_rules=np.array([rule.connective == "and" for rule in system.rules], dtype=bool),
        weights=np.array([rule.weight for rule in system.rules], dtype=float),
        weighted=any(rule.weight != 1 for rule in system.rules),
        input_ranges=np.array([v.range for v in system.inputs], dtype=float).reshape(-1, 2),
        plans=tuple(_output_plan(system, o) for o in range(len(system.outputs))),
    )
