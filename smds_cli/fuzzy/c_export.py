"""A fuzzy system as dependency-free C99 (``smds fis export --to c``): the engine's own
computation, step by step, for a robot that has no Python.

The C function computes what :func:`smds_cli.fuzzy.inference.evaluate` computes (MATLAB's
evalfis), from the engine's compiled system:

1. every input term's degree, with MATLAB's definition of its shape (the trapezoids as the
   engine normalises them: a shoulder or an infinite foot has no flank), and its complement
   where a rule says NOT;
2. every rule's strength: AND by min or product, OR by max or probor, in input order, times
   its weight;
3. Mamdani: per implied set (a term and the rules feeding it under max aggregation, else each
   rule), its strength; then over the output's samples (the engine's own sample values and
   sampled terms, written out as tables) the aggregated degree and the defuzzified value:
   centroid, bisector, mom, som or lom, on the samples the active sets reach;
   Sugeno: the weighted average (or sum) of the rules' constant or linear outputs over the
   strength of every rule, as MATLAB's fis.c divides;
4. where no rule reaches an output, the middle of its range and SMDS_NO_RULE_FIRED.

Only the pieces the system uses are written, so the file compiles warning-free with
``-Wall -Wextra -std=c99``; the calling convention is in :mod:`smds_cli.fuzzy.c_source`.
"""

from __future__ import annotations

from smds_cli.fuzzy.c_outputs import output_blocks
from smds_cli.fuzzy.c_source import CType, comment_text, header_text, input_checks
from smds_cli.fuzzy.system import FuzzySystem

TRAPEZOID_HELPER = """static {t} smds_trapezoid({t} x, {t} a, {t} b, {t} c, {t} d, {t} rise, {t} fall)
{{
    {t} left = x >= b ? {one} : (x < a ? {zero} : (x - a) / rise);
    {t} right = x <= c ? {one} : (x > d ? {zero} : (d - x) / fall);
    return left < right ? left : right;
}}
"""


def _gaussian(x: str, sigma: float, c: float, ct: CType) -> str:
    """MATLAB's gaussmf expression where 2 sigma^2 is a normal number, else exp(-z^2 / 2)
    (the engine's two branches, chosen here once)."""
    d = f"({x} - {ct.number(c)})"
    if 1e-150 < abs(sigma) < 1e150:
        return f"{ct.call('exp')}(-({d} * {d}) / {ct.number(2.0 * sigma**2)})"
    z = f"({d} / {ct.number(abs(sigma))})"
    return f"{ct.call('exp')}({ct.number(-0.5)} * ({z} * {z}))"


def _sigmoid(x: str, a: float, c: float, ct: CType) -> str:
    if a == 0:
        return ct.number(0.5)
    return f"({ct.number(1.0)} / ({ct.number(1.0)} + {ct.call('exp')}({ct.number(-a)} * ({x} - {ct.number(c)}))))"


def _spline(x: str, a: float, b: float, ct: CType, rising: bool) -> str:
    """smf (rising) or zmf: 2 t^2 and 1 - 2 t^2 halves, a step at (a + b) / 2 when a >= b."""
    n = ct.number
    one, zero, mid = n(1.0), n(0.0), n((a + b) / 2.0)
    if a >= b:
        return f"({x} >= {mid} ? {one} : {zero})" if rising else f"({x} <= {mid} ? {one} : {zero})"
    ta, tb = f"(({x} - {n(a)}) / {n(b - a)})", f"(({x} - {n(b)}) / {n(b - a)})"
    low_half = f"{n(2.0)} * {ta} * {ta}" if rising else f"{one} - {n(2.0)} * {ta} * {ta}"
    high_half = f"{one} - {n(2.0)} * {tb} * {tb}" if rising else f"{n(2.0)} * {tb} * {tb}"
    before, after = (zero, one) if rising else (one, zero)
    return f"({x} <= {n(a)} ? {before} : ({x} >= {n(b)} ? {after} : ({x} <= {mid} ? {low_half} : {high_half})))"


def _bell(x: str, a: float, b: float, c: float, ct: CType) -> str:
    squared = f"((({x} - {ct.number(c)}) / {ct.number(a)}) * (({x} - {ct.number(c)}) / {ct.number(a)}))"
    value = f"({ct.number(1.0)} / ({ct.number(1.0)} + {ct.call('pow')}({squared}, {ct.number(b)})))"
    if b < 0:  # the engine's 0 where x == c (0 to a negative power)
        return f"({squared} == {ct.number(0.0)} ? {ct.number(0.0)} : {value})"
    return value


def membership_expression(shape: str, params: tuple[float, ...], x: str, ct: CType) -> str:
    """A C expression of MATLAB's membership ``shape`` (other than trimf / trapmf) at ``x``."""
    n = ct.number
    if shape == "gaussmf":
        return _gaussian(x, params[0], params[1], ct)
    if shape == "gauss2mf":
        s1, c1, s2, c2 = params
        left = f"({x} <= {n(c1)} ? {_gaussian(x, s1, c1, ct)} : {n(1.0)})"
        return f"({left} * ({x} >= {n(c2)} ? {_gaussian(x, s2, c2, ct)} : {n(1.0)}))"
    if shape == "gbellmf":
        a, b, c = params
        return _bell(x, a, b, c, ct)
    if shape == "sigmf":
        return _sigmoid(x, params[0], params[1], ct)
    if shape == "dsigmf":
        a1, c1, a2, c2 = params
        return f"{ct.call('fabs')}({_sigmoid(x, a1, c1, ct)} - {_sigmoid(x, a2, c2, ct)})"
    if shape == "psigmf":
        a1, c1, a2, c2 = params
        return f"({_sigmoid(x, a1, c1, ct)} * {_sigmoid(x, a2, c2, ct)})"
    if shape in ("smf", "zmf"):
        return _spline(x, params[0], params[1], ct, shape == "smf")
    a, b, c, d = params  # pimf
    return f"({_spline(x, a, b, ct, True)} * {_spline(x, c, d, ct, False)})"


def _degree_lines(system: FuzzySystem, ct: CType) -> list[str]:
    """Step 1: ``degree[k]`` for every input term (the engine's rows), then NOT complements."""
    compiled = system.compiled
    lines = [f"    {ct.real} degree[{2 * compiled.n_terms + 2}];"]
    for i, (rows, params) in enumerate(zip(compiled.trapezoid_rows, compiled.trapezoid_params)):
        for row, column in zip(rows.tolist(), params.T.tolist()):
            args = ", ".join(ct.number(v, f"input {system.inputs[i].name!r} set") for v in column)
            lines.append(f"    degree[{row}] = smds_trapezoid(x[{i}], {args});")
    for i, row, shape, term_params in compiled.other_terms:
        lines.append(f"    degree[{row}] = {membership_expression(shape, term_params, f'x[{i}]', ct)};")
    if compiled.negated:
        k = compiled.n_terms
        lines.append(f"    for (i = 0; i < {k}; ++i) degree[{k} + i] = {ct.number(1.0)} - degree[i];")
    lines.append(f"    degree[{2 * compiled.n_terms}] = {ct.number(1.0)};")
    lines.append(f"    degree[{2 * compiled.n_terms + 1}] = {ct.number(0.0)};")
    return lines


def _strength_expression(system: FuzzySystem, r: int, ct: CType) -> str:
    compiled = system.compiled
    rows = compiled.antecedent_lists[r]
    is_and = bool(compiled.and_rules[r])
    value = f"degree[{rows[0]}]"
    for row in rows[1:]:
        following = f"degree[{row}]"
        if is_and and system.and_method == "min":
            value = f"smds_min({value}, {following})"
        elif is_and:
            value = f"({value} * {following})"
        elif system.or_method == "max":
            value = f"smds_max({value}, {following})"
        else:
            value = f"smds_probor({value}, {following})"
    weight = float(compiled.weights[r])
    return value if not compiled.weighted else f"{value} * {ct.number(weight)}"


def _strength_lines(system: FuzzySystem, ct: CType) -> list[str]:
    """Step 2: ``strength[r]`` for every rule."""
    lines = [f"    {ct.real} strength[{max(1, len(system.rules))}];"]
    for r in range(len(system.rules)):
        lines.append(f"    strength[{r}] = {_strength_expression(system, r, ct)}; /* rule {r + 1} */")
    return lines


def _helpers(system: FuzzySystem, ct: CType, body: str) -> str:
    t = ct.real
    pieces = []
    if "smds_trapezoid(" in body:
        pieces.append(TRAPEZOID_HELPER.format(t=t, one=ct.number(1.0), zero=ct.number(0.0)))
    if "smds_min(" in body:
        pieces.append(f"static {t} smds_min({t} a, {t} b)\n{{\n    return a < b ? a : b;\n}}\n")
    if "smds_max(" in body:
        pieces.append(f"static {t} smds_max({t} a, {t} b)\n{{\n    return a > b ? a : b;\n}}\n")
    if "smds_probor(" in body:
        pieces.append(f"static {t} smds_probor({t} a, {t} b)\n{{\n    return a + b - a * b;\n}}\n")
    return "\n".join(pieces)


def c_files(system: FuzzySystem, header_name: str, real: str = "double") -> tuple[str, str]:
    """The (.h, .c) texts of ``system`` as C99 with ``real`` numbers (double or float)."""
    ct = CType(real)  # type: ignore[arg-type]
    tables, blocks = output_blocks(system, ct)
    # Only what an output reads (a system without rules reads neither): no unused variables.
    strengths = _strength_lines(system, ct) if any("strength[" in line for line in blocks) else []
    degrees = _degree_lines(system, ct) if any("degree[" in line for line in strengths) else []
    body = [
        f"int smds_evaluate(const {ct.real} *inputs, {ct.real} *outputs)",
        "{",
        *input_checks(system, ct, clip=False),
        *degrees,
        *strengths,
        *blocks,
        "    return status;",
        "}",
        "",
    ]
    function = "\n".join(body)
    what = (
        f"{system.type}, AND {system.and_method}, OR {system.or_method}, implication {system.implication}, "
        f"aggregation {system.aggregation}, {system.defuzzification}"
        + (f" over {system.points} output samples" if system.type == "mamdani" else "")
        + f"; {len(system.rules)} rules; {ct.real}"
    )
    source = "\n".join(
        [
            f"/* {comment_text(header_name[:-2])}.c: the fuzzy system '{comment_text(system.name)}' as C99 "
            "(smds fis export): what the smds engine (MATLAB's evalfis) computes. */",
            "#include <math.h>",
            "",
            f'#include "{header_name}"',
            "",
            _helpers(system, ct, function + tables),
            tables,
            function,
        ]
    )
    return header_text(system, header_name, ct, what), source
