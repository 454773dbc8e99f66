"""Rules in words, as MATLAB's rule editor shows them ('IF Ft_s is MW AND Fn_s is MH THEN Sm_s
is MM (1)'), and how long such text would be before it is written (names repeat in every rule)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from smds_cli.fuzzy.system import FuzzySystem, Rule, Variable

# Text written with names (smds JSON, rules in words) and a .fis text are at most this long: what
# smds reads back as a system file (names repeat in every rule, so it is measured before it is made).
MAX_TEXT_CHARS = 50_000_000


def _literal(variable: Variable, index: int) -> str:
    term = variable.terms[abs(index) - 1].name
    if term in variable.repeated_names:  # MATLAB allows repeated names
        term = f"{term} (set {abs(index)})"
    return f"{variable.name} is {'not ' if index < 0 else ''}{term}"


def rule_text(system: FuzzySystem, rule: Rule) -> str:
    """A rule written with names, as MATLAB's rule editor shows it."""
    joiner = " AND " if rule.connective == "and" else " OR "
    conditions = [_literal(v, i) for v, i in zip(system.inputs, rule.antecedent) if i != 0]
    results = [_literal(v, i) for v, i in zip(system.outputs, rule.consequent) if i != 0]
    weight = f"{rule.weight:g}"
    return f"IF {joiner.join(conditions) or 'always'} THEN {', '.join(results)} ({weight})"


def named_rules_chars(system: FuzzySystem, per_literal: int = 20, per_rule: int = 120) -> int:
    """About how many characters the rules take written with names (a variable's name and its
    term's per literal, ``per_literal`` more for quotes and layout, ``per_rule`` per rule): known
    before any of it is written."""
    total = per_rule * len(system.rules)
    for variables, side in ((system.inputs, 0), (system.outputs, 1)):
        for k, variable in enumerate(variables):
            lengths = [len(variable.name) + len(term.name) + per_literal for term in variable.terms]
            for rule in system.rules:
                index = (rule.antecedent, rule.consequent)[side][k]
                total += lengths[abs(index) - 1] if index else 0
    return total


def check_named_text(system: FuzzySystem, what: str, error: type) -> None:
    """Refuse to write ``what`` (the rules with names) past MAX_TEXT_CHARS, saying how long."""
    size = named_rules_chars(system)
    if size > MAX_TEXT_CHARS:
        raise error(
            f"{system.name!r}: {what} would be about {size:,} characters, more than the {MAX_TEXT_CHARS:,} "
            "smds writes (its names are repeated in every rule)"
        )
