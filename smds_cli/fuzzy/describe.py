"""A fuzzy system in words and tables: its variables and terms, and its rules (Table 5)."""

from __future__ import annotations

from typing import Any

import pandas as pd

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.fis_file import format_number
from smds_cli.fuzzy.rule_words import check_named_text
from smds_cli.fuzzy.system import FuzzySystem, Variable


def short_number(value: float) -> str:
    """A parameter for people: at most one decimal, 'inf' for infinity."""
    if value in (float("inf"), float("-inf")):
        return "inf" if value > 0 else "-inf"
    return f"{value:.1f}".rstrip("0").rstrip(".")


def term_ranges(variable: Variable) -> list[str]:
    """Each term as the paper writes it: 'VL (very light): trapmf [0, 0, 100, 300]'."""
    lines = []
    for term in variable.terms:
        label = f" ({term.label})" if term.label else ""
        params = ", ".join(short_number(p) for p in term.params)
        lines.append(f"{term.name}{label}: {term.shape} [{params}]")
    return lines


def variables_table(system: FuzzySystem) -> pd.DataFrame:
    """One row per term: variable, role, range, term, label, shape and parameters."""
    rows = []
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for variable in variables:
            shown = {
                "variable": variable.name,
                "role": role,
                "unit": variable.unit,
                "range": f"[{format_number(variable.range[0])}, {format_number(variable.range[1])}]",
            }
            if not variable.terms:  # an input used only by linear outputs (MATLAB's NumMFs=0)
                rows.append({**shown, "term": "", "label": "", "shape": "", "params": ""})
            for term in variable.terms:
                params = "[" + ", ".join(format_number(p).replace("Inf", "inf") for p in term.params) + "]"
                rows.append({**shown, "term": term.name, "label": term.label, "shape": term.shape, "params": params})
    return pd.DataFrame(rows, columns=["variable", "role", "unit", "range", "term", "label", "shape", "params"])


def rule_grid(system: FuzzySystem) -> pd.DataFrame | None:
    """Table 5's layout (first input down, second across) when the rules fill such a grid.

    Returns None unless the system has two inputs and one output, term names are unique (they
    label the rows, columns and cells) and every rule is a plain AND of one term per input with
    weight 1.
    """
    if len(system.inputs) != 2 or len(system.outputs) != 1:
        return None
    rows_var, cols_var = system.inputs
    for variable in system.inputs + system.outputs:
        names = [t.name for t in variable.terms]
        if len(set(names)) != len(names):
            return None
    output = system.outputs[0]
    cells: dict[tuple[int, int], str] = {}
    for rule in system.rules:
        i, j = rule.antecedent
        if i <= 0 or j <= 0 or rule.weight != 1 or rule.connective != "and" or rule.consequent[0] <= 0:
            return None
        cells[(i, j)] = output.terms[rule.consequent[0] - 1].name
    grid = []
    for i, row_term in enumerate(rows_var.terms, start=1):
        row = {f"{rows_var.name} \\ {cols_var.name}": row_term.name}
        row.update({t.name: cells.get((i, j), "—") for j, t in enumerate(cols_var.terms, start=1)})
        grid.append(row)
    return pd.DataFrame(grid)


def rules_table(system: FuzzySystem) -> pd.DataFrame:
    """Every rule in words, numbered from 1 as MATLAB numbers them (refused, saying how long,
    past MAX_TEXT_CHARS)."""
    check_named_text(system, "its rules in words", SystemDefinitionError)
    return pd.DataFrame(
        {"rule": range(1, len(system.rules) + 1), "text": [system.rule_text(rule) for rule in system.rules]}
    )


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def summary_lines(system: FuzzySystem) -> list[str]:
    """A few lines on the system's type and methods."""
    lines = [
        f"{system.name}: {system.type}, {_count(len(system.inputs), 'input')}, "
        f"{_count(len(system.outputs), 'output')}, {_count(len(system.rules), 'rule')}",
        f"AND {system.and_method}, OR {system.or_method}, implication {system.implication}, "
        f"aggregation {system.aggregation}, defuzzification {system.defuzzification}, {system.points} points",
    ]
    if system.description:
        lines.append(system.description)
    return lines


def system_header(system: FuzzySystem) -> dict[str, object]:
    """What a methods section names: the system's name, type, sizes and methods (its FIS header)."""
    return {
        "name": system.name,
        "type": system.type,
        "inputs": len(system.inputs),
        "outputs": len(system.outputs),
        "rules": len(system.rules),
        "and_method": system.and_method,
        "or_method": system.or_method,
        "implication": system.implication,
        "aggregation": system.aggregation,
        "defuzzification": system.defuzzification,
        "points": system.points,
        "description": system.description,
    }


def variable_records(system: FuzzySystem) -> list[dict[str, Any]]:
    """Each variable with its range and terms as numbers (for JSON): range [low, high], params a list."""
    records = []
    for role, variables in (("input", system.inputs), ("output", system.outputs)):
        for variable in variables:
            terms = [
                {"name": t.name, "label": t.label, "shape": t.shape, "params": [float(p) for p in t.params]}
                for t in variable.terms
            ]
            records.append(
                {
                    "name": variable.name,
                    "role": role,
                    "unit": variable.unit,
                    "range": [float(v) for v in variable.range],
                    "terms": terms,
                }
            )
    return records


def terms_frame(system: FuzzySystem) -> pd.DataFrame:
    """One row per term with numbers in columns (for CSV): the header's fields, the variable's
    range_low and range_high, the term's param_1, param_2, ... (empty past a shape's count)."""
    header = {k: v for k, v in system_header(system).items() if k not in ("inputs", "outputs", "rules", "description")}
    header = {"system": header.pop("name"), **header}
    rows = []
    for variable in variable_records(system):
        shown = {"variable": variable["name"], "role": variable["role"], "unit": variable["unit"]}
        shown |= {"range_low": variable["range"][0], "range_high": variable["range"][1]}
        for term in variable["terms"] or [{"name": "", "label": "", "shape": "", "params": []}]:
            params = {f"param_{k}": p for k, p in enumerate(term["params"], start=1)}
            rows.append(
                {**header, **shown, "term": term["name"], "label": term["label"], "shape": term["shape"], **params}
            )
    return pd.DataFrame(rows)
