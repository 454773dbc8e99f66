"""Fuzzy inference with MATLAB's evalfis semantics, on whole numpy arrays.

Mamdani: fuzzify, fire each rule (AND/OR, NOT, don't care, weight), imply onto the output
term sampled at ``points`` evenly spaced values of the output range (both ends included),
aggregate, and defuzzify on those samples; the centroid is ``sum(x*mu)/sum(mu)`` exactly as
MATLAB's discrete sum, which is what reproduces the paper's Table 7. Sugeno: weighted average
or weighted sum of constant or linear rule outputs.

Speed comes from sparsity: for any one input only a few rules fire, so cases are grouped by
which implied sets are active and each group is aggregated only on the sample points those
sets reach. Points outside add zero to every sum the defuzzifiers take, so the result is the
dense one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from smds_cli.errors import InputDataError
from smds_cli.fuzzy.clipped_centroid import clipped_centroid
from smds_cli.fuzzy.defuzzify import defuzzify
from smds_cli.fuzzy.input_checks import (
    OutOfRangePolicy,
    check_inputs,
    check_policy,
    outside_error,
    overflow_error,
    ranged,
    warn_flags,
)
from smds_cli.fuzzy.membership import membership, trapezoids
from smds_cli.fuzzy.single_case import evaluate_one

if TYPE_CHECKING:
    from collections.abc import Mapping

    import pandas as pd

    from smds_cli.fuzzy.compiled import CompiledSystem, OutputPlan
    from smds_cli.fuzzy.system import FuzzySystem

CHUNK_ROWS = 16384  # rows per pass: small enough that the term matrix stays in cache
# Memory is bounded whatever the system and the batch: each working array of a pass (the literal
# matrix, the firing strengths, an aggregated block) holds at most BATCH_VALUES values (64 MB),
# fewer rows per pass where a system has many rules, terms or output samples; results do not
# depend on how the rows are cut. What the caller asks to keep (the outputs, and the firing
# strengths of evaluate_detailed) is checked against MAX_RESULT_VALUES before it is allocated.
BATCH_VALUES = 1 << 23
MAX_RESULT_VALUES = 50_000_000
FEW_ROWS = 1024  # below this many rows a pass, rules are fired input by input, not rule by rule


@dataclass(frozen=True)
class Evaluation:
    """What one call of the evaluator found, one row per case.

    ``outputs`` (n, outputs); ``firing_strengths`` (n, rules), weight included;
    ``no_rule_fired`` (n, outputs), where the output is the middle of its range;
    ``out_of_range`` (n, inputs), inputs outside their declared range (evaluated as they are).
    """

    outputs: np.ndarray
    firing_strengths: np.ndarray
    no_rule_fired: np.ndarray
    out_of_range: np.ndarray


def _literal_matrix(compiled: CompiledSystem, inputs_t: np.ndarray) -> np.ndarray:
    """(2 * terms + 2, n): every input term's degree, its complement, ones and zeros."""
    n = inputs_t.shape[1]
    k = compiled.n_terms
    literals = np.empty((2 * k + 2, n))
    for i, (rows, params) in enumerate(zip(compiled.trapezoid_rows, compiled.trapezoid_params)):
        if rows.size:
            literals[rows] = trapezoids(inputs_t[i], params)
    for i, row, shape, term_params in compiled.other_terms:
        literals[row] = membership(shape, inputs_t[i], term_params)
    if compiled.negated:  # complements only when some rule says NOT
        np.subtract(1.0, literals[:k], out=literals[k : 2 * k])
    literals[2 * k] = 1.0
    literals[2 * k + 1] = 0.0
    return literals


def _fire(
    system: FuzzySystem, compiled: CompiledSystem, literals: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """(rules, n) firing strengths, rule weights applied; written into ``out`` when given."""
    rows = compiled.antecedent_rows
    strengths = np.empty((rows.shape[0], literals.shape[1])) if out is None else out
    if rows.shape[0] == 0:
        return strengths
    and_rules = compiled.and_rules
    if and_rules.all() and rows.shape[1] > 1 and literals.shape[1] < FEW_ROWS:
        # Input by input over all rules at once: with few rows a pass, a call per rule would cost
        # more than the arithmetic. The same products in the same order as rule by rule.
        combine = np.minimum if system.and_method == "min" else np.multiply
        strengths[...] = literals[rows[:, 0]]
        for i in range(1, rows.shape[1]):
            combine(strengths, literals[rows[:, i]], out=strengths)
    elif and_rules.all() and rows.shape[1] > 1:
        # Rule by rule into ``out``: a call per rule costs less than copying gathered rows.
        combine = np.minimum if system.and_method == "min" else np.multiply
        for r, literal_rows in enumerate(compiled.antecedent_lists):
            combine(literals[literal_rows[0]], literals[literal_rows[1]], out=strengths[r])
            for row in literal_rows[2:]:
                combine(strengths[r], literals[row], out=strengths[r])
    elif and_rules.all():
        strengths[...] = literals[rows[:, 0]]
    else:
        and_degrees = or_degrees = literals[rows[:, 0]]
        for i in range(1, rows.shape[1]):
            following = literals[rows[:, i]]
            and_degrees = np.minimum(and_degrees, following) if system.and_method == "min" else and_degrees * following
            if system.or_method == "max":
                or_degrees = np.maximum(or_degrees, following)
            else:
                or_degrees = or_degrees + following - or_degrees * following
        strengths[...] = np.where(and_rules[:, None], and_degrees, or_degrees)
    if compiled.weighted:
        strengths *= compiled.weights[:, None]
    return strengths


def _aggregate_into(system: FuzzySystem, aggregated: np.ndarray, strength: np.ndarray, table_row: np.ndarray) -> None:
    """Imply one set (strength per case) onto its sampled term and aggregate it in place."""
    implied = np.minimum(strength[:, None], table_row) if system.implication == "min" else strength[:, None] * table_row
    if system.aggregation == "max":
        np.maximum(aggregated, implied, out=aggregated)
    elif system.aggregation == "sum":
        aggregated += implied
    else:  # MATLAB's probor, (a + b) - a b, in that order so that ties at the maximum agree
        aggregated[...] = aggregated + implied - aggregated * implied


def _implied(system: FuzzySystem, strengths: np.ndarray, table: np.ndarray) -> np.ndarray:
    """Aggregated membership (cases, points) of implied sets with strengths (sets, cases)."""
    aggregated = np.zeros((strengths.shape[1], table.shape[1]))
    for strength, row in zip(strengths, table):
        _aggregate_into(system, aggregated, strength, row)
    return aggregated


def _group_codes(active: np.ndarray) -> np.ndarray:
    """One integer per case whose bits say which implied sets are active."""
    n_groups = active.shape[0]
    dtype = np.uint16 if n_groups <= 16 else np.uint64
    codes = np.zeros(active.shape[1], dtype=dtype)
    for g in range(n_groups):
        codes |= active[g].astype(dtype) << dtype(g)  # type: ignore[misc]  # numpy's stubs: uint |= uint
    return codes


def _set_strengths(plan: OutputPlan, firing: np.ndarray) -> np.ndarray:
    """(sets, n): each implied set's strength, the strongest of the rules feeding it."""
    strengths = np.empty((len(plan.group_rules), firing.shape[1]))
    for g, rules in enumerate(plan.group_rules):
        if rules.size > 8:  # one call for many rules (the maximum is exact: the same values)
            np.max(firing[rules], axis=0, out=strengths[g])
            continue
        strengths[g] = firing[rules[0]]
        for r in rules[1:]:
            np.maximum(strengths[g], firing[r], out=strengths[g])
    return strengths


def pattern_runs(active: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int, int]]]:
    """Cases sorted by which implied sets are active (at most 63 sets): the sorting order and
    (start, stop, code) of each run of equal codes, code 0 (nothing active) left out."""
    codes = _group_codes(active)
    order = np.argsort(codes, kind="stable")  # a radix sort for 16-bit codes
    sorted_codes = codes[order]
    starts = np.flatnonzero(np.r_[True, sorted_codes[1:] != sorted_codes[:-1]])
    stops = np.r_[starts[1:], codes.size]
    return order, [(int(a), int(b), int(sorted_codes[a])) for a, b in zip(starts, stops) if sorted_codes[a] != 0]


def _patterns(active: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Cases grouped by which implied sets are active: (active sets, case indices) pairs."""
    if active.shape[0] > 63:
        return [(np.ones(active.shape[0], bool), np.flatnonzero(active.any(axis=0)))]
    order, runs = pattern_runs(active)
    return [(active[:, order[start]], order[start:stop]) for start, stop, _ in runs]


def _mamdani_output(system: FuzzySystem, plan: OutputPlan, firing: np.ndarray) -> np.ndarray:
    """Crisp values (n,) of one Mamdani output; NaN where no rule fired.

    1. Strength of each implied set: the strongest rule feeding it.
    2. Group the cases by the sets active for them.
    3. Per group, aggregate on the span of sample points the active sets reach (in blocks of at
       most BATCH_VALUES values), defuzzify there.
    """
    n = firing.shape[1]
    result = np.full(n, np.nan)
    if not plan.group_rules:
        return result
    strengths = _set_strengths(plan, firing)
    if plan.clip is not None:
        return clipped_centroid(plan.clip, strengths, *pattern_runs(strengths > 0))
    for groups, all_cases in _patterns(strengths > 0):
        members = np.flatnonzero(groups)
        low = plan.group_span[members, 0].min()
        high = plan.group_span[members, 1].max()
        block = max(1, BATCH_VALUES // max(high - low, 1))  # cases per aggregated block
        for first in range(0, all_cases.size, block):
            cases = all_cases[first : first + block]
            aggregated = np.zeros((cases.size, high - low))
            for g in members:
                start, stop = plan.group_span[g]
                table_row = plan.group_table[g, start:stop]
                _aggregate_into(system, aggregated[:, start - low : stop - low], strengths[g, cases], table_row)
            result[cases] = defuzzify(system.defuzzification, plan.sample_x[low:high], aggregated)
    return result


def _sugeno_output(
    system: FuzzySystem, plan: OutputPlan, firing: np.ndarray, inputs_t: np.ndarray, total: np.ndarray
) -> np.ndarray:
    """Crisp values (n,) of one Sugeno output; NaN where no rule fired (for wtaver and wtsum).

    ``total`` is the firing strength summed over every rule, as MATLAB's evalfis (fis.c) divides
    by it: a rule whose consequent is 0 for this output adds 0 to the sum it weights, but its
    strength still counts in the denominator.
    """
    rules = np.concatenate(plan.group_rules) if plan.group_rules else np.zeros(0, dtype=np.intp)
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is caught by the caller
        levels = plan.sugeno_terms[rules, :-1] @ inputs_t + plan.sugeno_terms[rules, -1:]
        weighted = (firing[rules] * levels).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        result = weighted / total if system.defuzzification == "wtaver" else weighted
    return np.where(total == 0, np.nan, result)


def rows_per_pass(system: FuzzySystem) -> int:
    """How many rows one pass evaluates: CHUNK_ROWS, or fewer where the literal matrix or the
    firing strengths (one value per term or rule and row) would pass BATCH_VALUES."""
    widest = max(len(system.rules), 2 * system.compiled.n_terms + 2, 1)
    return max(1, min(CHUNK_ROWS, BATCH_VALUES // widest))


def check_result_size(system: FuzzySystem, n: int, keep_firing: bool) -> None:
    """Refuse, before allocating it, a result of more than MAX_RESULT_VALUES values: the outputs
    (n x outputs) or the firing strengths kept for evaluate_detailed (n x rules)."""
    kept = [("outputs", len(system.outputs), "outputs", "")]
    if keep_firing:
        kept.append(("rules", len(system.rules), "firing strengths", "; evaluate keeps no firing strengths"))
    for unit, width, what, hint in kept:
        if n * width > MAX_RESULT_VALUES:
            raise InputDataError(
                f"{n:,} cases x {width:,} {unit} of {system.name!r} are {n * width:,} {what}, more than the "
                f"{MAX_RESULT_VALUES:,} one call returns: evaluate fewer cases at a time{hint}"
            )


def _evaluate_arrays(system: FuzzySystem, array: np.ndarray, keep_firing: bool) -> tuple[np.ndarray, np.ndarray | None]:
    """Outputs (n, outputs) with NaN where no rule fired, and firing strengths (rules, n) if kept;
    the rows go in passes of :func:`rows_per_pass`, so the working memory is bounded."""
    compiled = system.compiled
    n = array.shape[0]
    check_result_size(system, n, keep_firing)
    step = rows_per_pass(system)
    outputs = np.empty((n, len(system.outputs)))
    # The firing strengths of every row when kept, else one pass's worth reused by every pass.
    firing_all = np.empty((len(system.rules), n if keep_firing else min(n, step)))
    for start in range(0, n, step):
        chunk_t = np.ascontiguousarray(array[start : start + step].T)
        stop = start + chunk_t.shape[1]
        out = firing_all[:, start:stop] if keep_firing else firing_all[:, : stop - start]
        firing = _fire(system, compiled, _literal_matrix(compiled, chunk_t), out=out)
        if system.type == "mamdani":
            for o, plan in enumerate(compiled.plans):
                outputs[start:stop, o] = _mamdani_output(system, plan, firing)
            continue
        total = firing.sum(axis=0)
        for o, plan in enumerate(compiled.plans):
            values = _sugeno_output(system, plan, firing, chunk_t, total)
            bad = np.flatnonzero(~np.isfinite(values) & (total > 0))
            if bad.size:
                raise overflow_error(system, o, start + int(bad[0]))
            outputs[start:stop, o] = values
    return outputs, (firing_all if keep_firing else None)


def _evaluate_single(system: FuzzySystem, array: np.ndarray, warn: bool, keep_firing: bool, policy: str) -> Evaluation:
    """One input row on Python floats (see :mod:`smds_cli.fuzzy.single_case`), same results."""
    row = array[0].tolist()
    ranges = system.compiled.scalar.input_ranges
    out_of_range = [not low <= x <= high for x, (low, high) in zip(row, ranges)]
    if any(out_of_range):
        if policy == "error":
            raise outside_error(system, array, np.array([out_of_range]))
        if policy == "clip":
            row = [min(max(x, low), high) for x, (low, high) in zip(row, ranges)]
    values, firing = evaluate_one(system, row)
    plans = system.compiled.plans
    no_rule_fired = [value != value for value in values]  # NaN marks "no rule fired"
    values = [plan.midpoint if empty else value for value, empty, plan in zip(values, no_rule_fired, plans)]
    if policy == "nan" and any(out_of_range):
        values = [math.nan] * len(values)
    evaluation = Evaluation(
        np.array([values]),
        np.array([firing]) if keep_firing else np.empty((1, 0)),
        np.array([no_rule_fired]),
        np.array([out_of_range]),
    )
    if warn and (any(no_rule_fired) or any(out_of_range)):
        warn_flags(system, evaluation.out_of_range, evaluation.no_rule_fired, array, policy)
    return evaluation


def evaluate(
    system: FuzzySystem,
    inputs: np.ndarray | pd.DataFrame | Mapping,
    *,
    warn: bool = True,
    keep_firing: bool = True,
    out_of_range: OutOfRangePolicy = "matlab",
) -> Evaluation:
    """Evaluate a system on inputs (n, number of inputs), as MATLAB's evalfis.

    1. Check the inputs are finite; flag those outside their ranges and apply the
       ``out_of_range`` policy (see :mod:`smds_cli.fuzzy.input_checks`; MATLAB's is "matlab":
       evaluate them as they are).
    2. Fuzzify every input term and fire every rule, weights applied.
    3. Per output: aggregate the implied sets and defuzzify (Mamdani) or take the weighted
       average or sum of the rule outputs over every rule (Sugeno).
    4. Where no rule fired, return the middle of the output range and flag the case; under
       policy "nan", a case with an input outside its range gets NaN outputs.
    5. An output that is not a finite number although rules fired (a linear consequent
       overflowing) is an error, never reported as "no rule fired".

    ``keep_firing=False`` skips keeping the (n, rules) firing strengths, which for a large
    batch costs more memory traffic than the rest of the evaluation.
    """
    check_policy(out_of_range)
    array = check_inputs(system, inputs)
    if array.shape[0] == 1:
        return _evaluate_single(system, array, warn, keep_firing, out_of_range)
    flags, evaluated = ranged(system, array, out_of_range)
    outputs, firing = _evaluate_arrays(system, evaluated, keep_firing)
    no_rule_fired = np.isnan(outputs)
    if no_rule_fired.any():
        midpoints = np.array([plan.midpoint for plan in system.compiled.plans])
        outputs = np.where(no_rule_fired, midpoints, outputs)
    if out_of_range == "nan" and flags.any():
        outputs[flags.any(axis=1)] = np.nan
    if warn and (no_rule_fired.any() or flags.any()):
        warn_flags(system, flags, no_rule_fired, array, out_of_range)
    strengths = firing.T if firing is not None else np.empty((array.shape[0], 0))
    return Evaluation(outputs, strengths, no_rule_fired, flags)


def aggregated_membership(system: FuzzySystem, inputs: np.ndarray, output: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The sample points and the aggregated output set (n, points) of a Mamdani system, densely.

    This is what MATLAB's rule viewer draws before defuzzification; tests compare it with peers.
    """
    array = check_inputs(system, inputs)
    compiled = system.compiled
    plan = compiled.plans[output]
    firing = _fire(system, compiled, _literal_matrix(compiled, array.T))
    if not plan.group_rules:
        return plan.sample_x, np.zeros((array.shape[0], plan.sample_x.size))
    return plan.sample_x, _implied(system, _set_strengths(plan, firing), plan.group_table)
