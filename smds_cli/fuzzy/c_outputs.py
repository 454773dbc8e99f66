"""The outputs' part of an exported C file (step 3 of :mod:`smds_cli.fuzzy.c_export`): the
Mamdani implied sets over the engine's own output samples and defuzzification, or the Sugeno
weighted average, each output in its own block.

A Mamdani output's samples and sampled terms are the engine's compiled plan, written out as
tables (so the C sees exactly the values the engine sums); each implied set is a row of the
distinct rows table, and only the samples from the first to the last that an active set
reaches are visited, as the engine visits them. No array of samples is kept: the aggregated
degree at a sample is recomputed in each pass a defuzzifier needs (one for the centroid, two
for the others).
"""

from __future__ import annotations

import numpy as np

from smds_cli.fuzzy.c_source import CType, comment_text
from smds_cli.fuzzy.system import FuzzySystem

PASS_AGGREGATE = """        for (k = lo; k < hi; ++k) {{
            {t} m = {zero};
            for (a = 0; a < active; ++a) {{
                const int g = set[a];
                const {t} v = {implied};
                m = {aggregated};
            }}
{use}
        }}"""

DEFUZZIFY = {
    # (before the passes, the first pass's use of m, between passes, the second pass's use, the value)
    "centroid": ("{t} area = {zero}, moment = {zero};", "area += m; moment += m * X[k];", None, None,
                 "area > {zero} ? moment / area : NAN"),
    "bisector": ("{t} total = {zero}, running = {zero}; int found = -1;", "total += m;", None,
                 "running += m; if (found < 0 && running >= total / {two}) found = k;",
                 "total > {zero} ? X[found] : NAN"),
    "mom": ("{t} top = {zero}, sum = {zero}; int count = 0;", "if (m > top) top = m;", None,
            "if (m == top) {{ sum += X[k]; ++count; }}", "top > {zero} ? sum / ({t}) count : NAN"),
    "som": ("{t} top = {zero}; int found = -1;", "if (m > top) top = m;", None,
            "if (m == top && (found < 0 || {fabs}(X[k]) < {fabs}(X[found]))) found = k;",
            "top > {zero} ? X[found] : NAN"),
    "lom": ("{t} top = {zero}; int found = -1;", "if (m > top) top = m;", None,
            "if (m == top && (found < 0 || {fabs}(X[k]) > {fabs}(X[found]))) found = k;",
            "top > {zero} ? X[found] : NAN"),
}  # fmt: skip


def _distinct(table: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if table.shape[0] == 0:
        return table, np.zeros(0, dtype=int)
    rows, index = np.unique(table, axis=0, return_inverse=True)
    return rows, np.asarray(index).reshape(-1)


def _mamdani_tables(system: FuzzySystem, o: int, ct: CType) -> tuple[str, int]:
    plan = system.compiled.plans[o]
    rows, index = _distinct(plan.group_table)
    where = f"output {system.outputs[o].name!r}"
    n = len(plan.group_rules)
    lines = [
        f"/* output {o} ({comment_text(system.outputs[o].name)}): its {system.points} samples, its sets' distinct "
        "sampled rows, and each implied set's row and first and past-last sample where it is above 0 */",
        f"static const {ct.real} smds_x{o}[{system.points}] = {ct.numbers(plan.sample_x, where)};",
        f"static const {ct.real} smds_rows{o}[{max(1, len(rows))}][{system.points}] = {{",
        ",\n".join(ct.numbers(row, where) for row in rows) if len(rows) else ct.numbers(np.zeros(system.points)),
        "};",
        f"static const int smds_row{o}[{max(1, n)}] = {{{', '.join(map(str, index.tolist())) or '0'}}};",
        f"static const int smds_span{o}[{max(1, n)}][2] = {{"
        + (", ".join(f"{{{a}, {b}}}" for a, b in plan.spans) or "{0, 0}")
        + "};",
        "",
    ]
    return "\n".join(lines), n


def _set_strength_lines(system: FuzzySystem, o: int, ct: CType) -> list[str]:
    """Each implied set's strength: its rule's, or the strongest of those feeding its term."""
    plan = system.compiled.plans[o]
    lines = []
    for g, rules in enumerate(plan.group_rules):
        value = f"strength[{int(rules[0])}]"
        for r in rules[1:]:
            value = f"smds_max({value}, strength[{int(r)}])"
        lines.append(f"        w[{g}] = {value};")
    return lines


def _mamdani_block(system: FuzzySystem, o: int, ct: CType, n_sets: int) -> list[str]:
    t, zero = ct.real, ct.number(0.0)
    before, first, _, second, value = DEFUZZIFY[system.defuzzification]
    fill = {"t": t, "zero": zero, "two": ct.number(2.0), "fabs": ct.call("fabs")}
    implied = "w[g] < R[g][k] ? w[g] : R[g][k]" if system.implication == "min" else "w[g] * R[g][k]"
    aggregated = {"max": "m > v ? m : v", "sum": "m + v", "probor": "m + v - m * v"}[system.aggregation]
    midpoint = ct.number(system.compiled.plans[o].midpoint)

    def one_pass(use: str) -> str:
        return PASS_AGGREGATE.format(t=t, zero=zero, implied=implied, aggregated=aggregated, use=" " * 12 + use)

    lines = [
        f"    {{ /* output {o}: {comment_text(system.outputs[o].name)} */",
        f"        {t} w[{n_sets}];",
        f"        int set[{n_sets}];",
        f"        int active = 0, lo = {system.points}, hi = 0, k, a;",
        f"        {before.format(**fill)}",
        *_set_strength_lines(system, o, ct),
        f"        for (a = 0; a < {n_sets}; ++a) {{",
        f"            if (w[a] > {zero}) {{",
        "                set[active++] = a;",
        f"                if (smds_span{o}[a][0] < lo) lo = smds_span{o}[a][0];",
        f"                if (smds_span{o}[a][1] > hi) hi = smds_span{o}[a][1];",
        "            }",
        "        }",
        one_pass(first.format(**fill)),
    ]
    if second is not None:
        lines.append(one_pass(second.format(**fill)))
    lines += [
        f"        outputs[{o}] = active > 0 && hi > lo ? {value.format(**fill)} : NAN;",
        f"        if (isnan(outputs[{o}])) {{ outputs[{o}] = {midpoint}; status |= SMDS_NO_RULE_FIRED; }}",
        "    }",
    ]
    text = "\n".join(lines).replace("R[g][k]", f"smds_rows{o}[smds_row{o}[g]][k]").replace("X[", f"smds_x{o}[")
    return text.split("\n")


def _sugeno_block(system: FuzzySystem, o: int, ct: CType) -> list[str]:
    plan = system.compiled.plans[o]
    zero = ct.number(0.0)
    weighted = zero
    for rules in plan.group_rules:
        r = int(rules[0])
        coefficients = plan.sugeno_terms[r]
        level = ct.number(coefficients[-1])
        if np.any(coefficients[:-1] != 0):
            products = " + ".join(f"{ct.number(c)} * x[{i}]" for i, c in enumerate(coefficients[:-1]))
            level = f"(({products}) + {level})"
        weighted = f"{weighted} + strength[{r}] * {level}" if weighted != zero else f"strength[{r}] * {level}"
    value = "weighted / total" if system.defuzzification == "wtaver" else "weighted"
    return [
        f"    {{ /* output {o}: {comment_text(system.outputs[o].name)} */",
        f"        const {ct.real} weighted = {weighted};",
        f"        outputs[{o}] = total > {zero} ? {value} : NAN;",
        f"        if (total == {zero}) {{ outputs[{o}] = {ct.number(plan.midpoint)}; status |= SMDS_NO_RULE_FIRED; }}",
        f"        else if (!isfinite(outputs[{o}])) {{ for (i = 0; i < {len(system.outputs)}; ++i) outputs[i] = NAN;"
        " return SMDS_NOT_FINITE; }",
        "    }",
    ]


def output_blocks(system: FuzzySystem, ct: CType) -> tuple[str, list[str]]:
    """The static tables (Mamdani) and the function's lines that compute every output."""
    tables, blocks = [], []
    if system.type == "sugeno":
        total = " + ".join(f"strength[{r}]" for r in range(len(system.rules))) or ct.number(0.0)
        blocks.append(f"    const {ct.real} total = {total};")
    for o in range(len(system.outputs)):
        if system.type == "sugeno":
            blocks += _sugeno_block(system, o, ct)
            continue
        text, n_sets = _mamdani_tables(system, o, ct)
        if n_sets == 0:
            midpoint = ct.number(system.compiled.plans[o].midpoint)
            blocks.append(f"    outputs[{o}] = {midpoint}; status |= SMDS_NO_RULE_FIRED; /* no rule reaches it */")
            continue
        tables.append(text)
        blocks += _mamdani_block(system, o, ct, n_sets)
    return "\n".join(tables), blocks
