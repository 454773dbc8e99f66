"""One case at a time: the call a controller makes every control step, kept under 30 us.

Array set-up costs more than the arithmetic for a single input row, so fuzzification, rule
firing and set strengths run on Python floats here; only the aggregation over the output
samples uses numpy. The results equal :func:`smds_cli.fuzzy.inference.evaluate` (tests hold it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from smds_cli.fuzzy.defuzzify import defuzzify
from smds_cli.fuzzy.input_checks import overflow_error
from smds_cli.fuzzy.membership import membership

if TYPE_CHECKING:
    from smds_cli.fuzzy.compiled import CompiledSystem, OutputPlan
    from smds_cli.fuzzy.system import FuzzySystem


@dataclass(kw_only=True, frozen=True)
class ScalarPlan:
    """The compiled system's index arrays as Python lists, for float-by-float evaluation.

    ``rules_by_row`` maps, per input, each literal row (a term, or don't care) to the rules that
    use it; it is None unless every rule is an AND without NOT, where a rule fires only if each
    of its literals is non-zero and so only the rules of the non-zero terms need looking at.
    """

    trapezoids: tuple[tuple[int, int, tuple[float, ...]], ...]  # (input, row, a b c d rise fall)
    rule_columns: tuple[list[int], ...]  # per input, each rule's literal row
    and_rules: tuple[bool, ...]
    weights: tuple[float, ...] | None
    group_rules: tuple[tuple[tuple[int, ...], ...], ...]  # per output, per set: its rules
    rule_sets: tuple[tuple[int, ...], ...]  # per output, per rule: its set (-1: none)
    spans: tuple[tuple[tuple[int, int], ...], ...]
    rules_by_row: tuple[dict[int, tuple[int, ...]], ...] | None
    rule_literals: tuple[tuple[int, ...], ...]  # per rule, its literal rows
    input_rows: tuple[tuple[int, ...], ...]  # per input, the literal rows of its terms
    ones_row: int
    input_ranges: tuple[tuple[float, float], ...]


def _rule_sets(plan: OutputPlan, n_rules: int) -> tuple[int, ...]:
    sets = [-1] * n_rules
    for g, rules in enumerate(plan.group_rules):
        for r in rules.tolist():
            sets[r] = g
    return tuple(sets)


def _rules_by_row(compiled: CompiledSystem) -> tuple[dict[int, tuple[int, ...]], ...] | None:
    rows = compiled.antecedent_rows
    negated = (rows >= compiled.n_terms) & (rows != 2 * compiled.n_terms)
    if not compiled.and_rules.all() or negated.any():
        return None
    per_input: list[dict[int, tuple[int, ...]]] = []
    for column in rows.T.tolist():
        grouped: dict[int, list[int]] = {}
        for r, row in enumerate(column):
            grouped.setdefault(row, []).append(r)
        per_input.append({row: tuple(rules) for row, rules in grouped.items()})
    return tuple(per_input)


def scalar_plan(compiled: CompiledSystem) -> ScalarPlan:
    """Lists of the compiled system's indices and parameters (built once, kept on it)."""
    trapezoids = []
    for i, (rows, params) in enumerate(zip(compiled.trapezoid_rows, compiled.trapezoid_params)):
        trapezoids += [(i, k, tuple(column)) for k, column in zip(rows.tolist(), params.T.tolist())]
    offsets = compiled.term_offsets
    return ScalarPlan(
        trapezoids=tuple(trapezoids),
        rule_columns=tuple(compiled.antecedent_rows.T.tolist()),
        and_rules=tuple(compiled.and_rules.tolist()),
        weights=tuple(compiled.weights.tolist()) if compiled.weighted else None,
        group_rules=tuple(tuple(tuple(r.tolist()) for r in plan.group_rules) for plan in compiled.plans),
        rule_sets=tuple(_rule_sets(plan, len(compiled.weights)) for plan in compiled.plans),
        spans=tuple(tuple(plan.spans) for plan in compiled.plans),
        rules_by_row=_rules_by_row(compiled),
        rule_literals=compiled.antecedent_lists,
        input_rows=tuple(tuple(range(a, b)) for a, b in zip(offsets[:-1], offsets[1:])),
        ones_row=2 * compiled.n_terms,
        input_ranges=tuple(tuple(r) for r in compiled.input_ranges.tolist()),
    )


def _literals(compiled: CompiledSystem, plan: ScalarPlan, row: list[float]) -> list[float]:
    degrees = [0.0] * compiled.n_terms
    for i, k, (a, b, c, d, rise, fall) in plan.trapezoids:
        x = row[i]
        left = 1.0 if x >= b else (0.0 if x < a else (x - a) / rise)
        right = 1.0 if x <= c else (0.0 if x > d else (d - x) / fall)
        degrees[k] = left if left < right else right
    for i, k, shape, params in compiled.other_terms:
        degrees[k] = float(membership(shape, np.array([row[i]]), params)[0])
    return degrees + [1.0 - v for v in degrees] + [1.0, 0.0]


def _fire_sparse(system: FuzzySystem, plan: ScalarPlan, literals: list[float]) -> list[float]:
    """Firing strengths of AND rules without NOT, visiting only the rules that can fire.

    1. Per input, the rules that use one of its non-zero terms or don't care it: no other rule
       can fire.
    2. Take the input with the fewest such rules and fire just those (min or product of their
       literals in input order, as the batch path combines them).

    The cost is linear in the number of rules whatever the number of inputs (enumerating the
    combinations of active terms instead grows as their product).
    """
    assert plan.rules_by_row is not None  # the caller's condition
    candidates: list[tuple[int, ...]] = []
    fewest = -1
    for rows, by_row in zip(plan.input_rows, plan.rules_by_row):
        found = [by_row[r] for r in rows if literals[r] > 0 and r in by_row]
        if plan.ones_row in by_row:
            found.append(by_row[plan.ones_row])
        size = sum(map(len, found))
        if fewest < 0 or size < fewest:
            candidates, fewest = found, size
            if size == 0:
                break
    strengths = [0.0] * len(plan.and_rules)
    combine = min if system.and_method == "min" else math.prod
    for rules in candidates:
        for r in rules:
            strengths[r] = combine([literals[k] for k in plan.rule_literals[r]])
    return strengths


def _fire(system: FuzzySystem, plan: ScalarPlan, literals: list[float]) -> list[float]:
    if plan.rules_by_row is not None:
        strengths = _fire_sparse(system, plan, literals)
    else:
        columns = [[literals[r] for r in column] for column in plan.rule_columns]
        strengths = []
        for values, is_and in zip(zip(*columns), plan.and_rules):
            strength = values[0]
            for v in values[1:]:
                if is_and:
                    strength = min(strength, v) if system.and_method == "min" else strength * v
                else:
                    strength = max(strength, v) if system.or_method == "max" else strength + v - strength * v
            strengths.append(strength)
    if plan.weights is not None:
        strengths = [s * w for s, w in zip(strengths, plan.weights)]
    return strengths


def _mamdani(system: FuzzySystem, plan: OutputPlan, rule_sets: tuple[int, ...], spans, firing: list[float]) -> float:
    strongest: dict[int, float] = {}
    for r, strength in enumerate(firing):
        g = rule_sets[r]
        if strength > 0 and g >= 0 and strength > strongest.get(g, 0.0):
            strongest[g] = strength
    if not strongest:
        return float("nan")
    sets = sorted(strongest)
    low = min(spans[g][0] for g in sets)
    high = max(spans[g][1] for g in sets)
    if high <= low:  # the active sets are zero at every sample point
        return float("nan")
    # Each set is zero outside its span, so taking the whole [low, high) block is exact.
    block = plan.group_table[sets, low:high]
    strengths = np.array([strongest[g] for g in sets])[:, None]
    implied = np.minimum(strengths, block) if system.implication == "min" else strengths * block
    if system.aggregation == "max":
        aggregated = implied.max(axis=0)
    elif system.aggregation == "sum":
        aggregated = implied.sum(axis=0)
    else:
        aggregated = implied[0]
        for layer in implied[1:]:
            aggregated = aggregated + layer - aggregated * layer
    x = plan.sample_x[low:high]
    if system.defuzzification == "centroid":
        total = aggregated.sum()
        return float(np.dot(aggregated, x) / total) if total > 0 else float("nan")
    return float(defuzzify(system.defuzzification, x, aggregated[None, :])[0])


def _sugeno(system: FuzzySystem, plan: OutputPlan, firing: list[float], row: list[float], total: float) -> float:
    """Weighted average (or sum) of the rule outputs; ``total`` sums every rule's strength, as
    MATLAB's evalfis does (see :func:`smds_cli.fuzzy.inference._sugeno_output`)."""
    if total == 0:
        return math.nan
    weighted = 0.0
    for rules in plan.group_rules:
        r = int(rules[0])
        coefficients = plan.sugeno_terms[r].tolist()
        level = sum(c * x for c, x in zip(coefficients[:-1], row)) + coefficients[-1]
        weighted += firing[r] * level
    return weighted / total if system.defuzzification == "wtaver" else weighted


def evaluate_one(system: FuzzySystem, row: list[float]) -> tuple[list[float], list[float]]:
    """Outputs (NaN where no rule fired) and firing strengths of one input row of floats."""
    compiled = system.compiled
    plan = compiled.scalar
    firing = _fire(system, plan, _literals(compiled, plan, row))
    if system.type == "mamdani":
        outputs = [
            _mamdani(system, output_plan, plan.rule_sets[o], plan.spans[o], firing)
            for o, output_plan in enumerate(compiled.plans)
        ]
    else:
        total = sum(firing)
        outputs = [_sugeno(system, output_plan, firing, row, total) for output_plan in compiled.plans]
        for o, value in enumerate(outputs):
            if total > 0 and not math.isfinite(value):
                raise overflow_error(system, o, 0)
    return outputs, firing
