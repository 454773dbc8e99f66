"""The designed SMDS's output: the paper's seven Sm_s sets as evenly spaced triangles of one
width, and each rule-table cell written with them as MATLAB rules (steps 3 and 6 of
:mod:`smds_cli.design.build`).

1. The sets: centres c_k = first + k gap (k = 0..6, VVL to TMM), each a triangle
   [c_k - gap, c_k, c_k + gap]: neighbours cross at 1/2 and the degrees of the inner sets sum
   to 1, as in a Ruspini partition. ``first`` is the table's smallest value (in whole gf, down)
   and ``gap`` just reaches its largest, a multiple of ``GAP_QUANTUM_GF``.
2. The range: 100 steps of gap / HALF_WIDTH_STEPS, the seven triangles whole inside it (they
   take 96 steps, two are left at each end), so MATLAB's 101 samples, 201, 1001, fuzzylite's
   100 midpoints and the continuous centroid all see each set whole, with its corners on
   samples (:mod:`smds_cli.design.monotone` says why that matters). The range reaches below
   0 gf when the table's smallest value is under one gap: VVL is then a whole triangle around
   a small margin, and the output never leaves [c_0, c_6].
3. A cell's value v lies between two neighbouring centres, v = (1 - share) c_k + share c_(k+1),
   share rounded to hundredths (a linguistic 2-tuple, Herrera & Martinez 2000): the cell is one
   rule (weight 1) when the share is 0, otherwise two rules with the same antecedent and the
   weights 1 - share and share. Rounding is a non-decreasing map of v, so a monotone table
   stays monotone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smds_cli.design.defaults import SystemKind
from smds_cli.design.partitions import PAPER_NAMES
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from smds_cli.trials.margins import round_half_away

SYSTEM_KINDS: tuple[str, ...] = ("mamdani", "sugeno")
SM_SETS = 7  # the paper's Sm_s sets, VVL to TMM
RANGE_STEPS = 100  # MATLAB's 101 output samples
HALF_WIDTH_STEPS = 12  # each set's half-width in range steps: seven whole sets take 96 of the 100
SHARE_RESOLUTION = 0.01  # a cell's share of its upper set, as a rule weight: hundredths
GAP_QUANTUM_GF = HALF_WIDTH_STEPS / 64  # so that the step is a multiple of 1/64 gf: exact samples


@dataclass(frozen=True)
class OutputSets:
    """Seven triangles of half-width ``gap_gf`` centred at ``first_gf + k gap_gf``."""

    first_gf: float
    gap_gf: float
    count: int = SM_SETS

    @property
    def centres_gf(self) -> np.ndarray:
        return self.first_gf + self.gap_gf * np.arange(self.count)

    @property
    def step_gf(self) -> float:
        return self.gap_gf / HALF_WIDTH_STEPS

    @property
    def range_gf(self) -> tuple[float, float]:
        spare = (RANGE_STEPS - (self.count + 1) * HALF_WIDTH_STEPS) // 2
        low = self.first_gf - self.gap_gf - spare * self.step_gf
        return float(low), float(low + RANGE_STEPS * self.step_gf)

    def shares(self, values_gf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each value's lower set (0-based) and its share of the next, in hundredths (step 3)."""
        position = (np.asarray(values_gf, dtype=float) - self.first_gf) / self.gap_gf
        hundredths = round_half_away(np.clip(position, 0.0, self.count - 1), SHARE_RESOLUTION) / SHARE_RESOLUTION
        hundredths = np.rint(hundredths).astype(int)
        lower = np.minimum(hundredths // 100, self.count - 1)
        return lower, (hundredths - 100 * lower) / 100.0


def output_sets_for(values_gf: np.ndarray) -> OutputSets:
    """Step 1: the sets for a table of values (gf): the first centre at the smallest value in
    whole gf (rounded down), the last at or just above the largest."""
    values = np.asarray(values_gf, dtype=float)
    first = float(np.floor(values.min()))
    span = max(float(values.max()) - first, GAP_QUANTUM_GF * (SM_SETS - 1))
    gap = float(np.ceil(span / (SM_SETS - 1) / GAP_QUANTUM_GF) * GAP_QUANTUM_GF)
    return OutputSets(first, gap)


def _output_variable(sets: OutputSets, kind: SystemKind, name: str) -> Variable:
    names = PAPER_NAMES["Sm_s"].get(sets.count) or [(f"S{k + 1}", "") for k in range(sets.count)]
    centres = [float(c) for c in sets.centres_gf]
    if kind == "sugeno":
        terms = tuple(Term(n, "constant", (c,), label) for (n, label), c in zip(names, centres))
    else:
        gap = sets.gap_gf
        terms = tuple(Term(n, "trimf", (c - gap, c, c + gap), label) for (n, label), c in zip(names, centres))
    return Variable(name, sets.range_gf, terms, "gf")


def cell_rules(table_gf: np.ndarray, sets: OutputSets) -> tuple[Rule, ...]:
    """Step 3: the rules of a table (rows: the first input's sets, columns: the second's)."""
    lower, share = sets.shares(table_gf)
    rules = []
    for (i, j), k in np.ndenumerate(lower):
        upper = float(share[i, j])
        antecedent = (i + 1, j + 1)
        if upper < 1.0:
            rules.append(Rule(antecedent, (int(k) + 1,), 1.0 if upper == 0 else round(1.0 - upper, 2)))
        if upper > 0:
            rules.append(Rule(antecedent, (int(k) + 2,), upper))
    return tuple(rules)


DESCRIPTIONS = {
    "mamdani": "Designed by smds build-fis from human optimum margins: Ruspini inputs, AND prod, the paper's "
    "seven Sm_s sets as equal triangles, implication prod, aggregation sum, centroid: the output is the "
    "bilinear interpolation of a monotone rule table at any number of output samples that divides the "
    "sets' width, and without samples.",
    "sugeno": "Designed by smds build-fis from human optimum margins: the zero-order Sugeno form of the "
    "designed Mamdani system (AND prod, wtaver): the bilinear interpolation of a monotone rule table.",
}


def assemble(ft: Variable, fn: Variable, table_gf: np.ndarray, kind: SystemKind = "mamdani") -> FuzzySystem:
    """The designed system for a table of cell values (gf): the Mamdani form (AND prod,
    implication prod, aggregation sum, centroid) or the zero-order Sugeno form (AND prod,
    wtaver) with the same sets and rules; both give the same output everywhere."""
    table = np.asarray(table_gf, dtype=float)
    sets = output_sets_for(table)
    output = _output_variable(sets, kind, "Sm_s")
    rules = cell_rules(table, sets)
    description = DESCRIPTIONS[kind]
    if kind == "sugeno":
        return FuzzySystem(
            "smds-designed", "sugeno", (ft, fn), (output,), rules,
            and_method="prod", defuzzification="wtaver", description=description,
        )  # fmt: skip
    return FuzzySystem(
        "smds-designed", "mamdani", (ft, fn), (output,), rules,
        and_method="prod", implication="prod", aggregation="sum", description=description,
    )  # fmt: skip


def cell_words(system: FuzzySystem) -> list[list[str]]:
    """Each cell of a designed system (Table 5's layout) in words: its set, or its two sets
    with their weights ('0.63 N + 0.37 M')."""
    ft, fn = system.inputs
    output = system.outputs[0]
    parts: dict[tuple[int, ...], list[str]] = {}
    for rule in system.rules:
        name = output.terms[rule.consequent[0] - 1].name
        parts.setdefault(rule.antecedent, []).append(name if rule.weight == 1 else f"{rule.weight:g} {name}")
    return [
        [" + ".join(parts.get((i, j), ["—"])) for j in range(1, len(fn.terms) + 1)] for i in range(1, len(ft.terms) + 1)
    ]
