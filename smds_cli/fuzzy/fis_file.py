"""MATLAB Fuzzy Logic Toolbox ``.fis`` files: read (``readfis``) and write (``writefis``).

The reader takes the sections [System], [InputN], [OutputN] and [Rules], tolerates blank lines,
extra white space and ``%`` / ``#`` comments, and reads what MATLAB's own files use: values
such as ``[-pi/4 pi/4]`` (see :mod:`smds_cli.fuzzy.matlab_values`), parameter lists padded
with zeros (MATLAB reads the first N), inputs without sets (``NumMFs=0``, used by linear
outputs only), repeated set names (rules refer to sets by index) and Sugeno outputs with
``Range=[0 0]``. Every number is checked where it is read, and the declared counts (NumInputs,
NumOutputs, NumMFs, NumRules) against what follows. Where MATLAB's readfis reads an
inconsistent file in a defined way (a [System] key set twice, MF lines past NumMFs, rule lines
past NumRules, MF lines labelled out of order) smds reads it the same way and warns
(:class:`FisFileWarning`); anything else malformed is an error naming the line.

Term labels, units and the number of output sample points have no place in a .fis file: they
are dropped on writing and take their defaults on reading.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from smds_cli.errors import FisFormatError, SmdsError, brief
from smds_cli.files import write_text_atomic
from smds_cli.fuzzy.fis_sections import FisFileWarning, Section, numbered_sections, quoted, split_sections, warn_file
from smds_cli.fuzzy.matlab_values import excerpt, parse_matrix, parse_values, whole_number
from smds_cli.fuzzy.membership import PARAMETER_COUNT
from smds_cli.fuzzy.rule_words import MAX_TEXT_CHARS
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable, name_problems
from smds_cli.fuzzy.text_files import read_system_text

__all__ = ["FisFileWarning", "dumps", "format_number", "loads", "read_fis", "write_fis"]

_SYSTEM_KEYS = {
    "Name": "name",
    "Type": "type",
    "AndMethod": "and_method",
    "OrMethod": "or_method",
    "ImpMethod": "implication",
    "AggMethod": "aggregation",
    "DefuzzMethod": "defuzzification",
}
_COUNT_KEYS = ("NumInputs", "NumOutputs", "NumRules")
_IGNORED_SYSTEM_KEYS = ("Version", "DisableStructuredFIS")
_MF_VALUE = re.compile(r"^'([^']*)'\s*:\s*'([^']*)'\s*,\s*(\[[^\]]*\])$")
_RULE_LINE = re.compile(r"^([^,:()]*),([^,:()]*)\(([^,:()]*)\)\s*:([^,:()]*)$")


def format_number(value: float) -> str:
    """A number as MATLAB reads it back exactly: integers bare, Inf spelled out, else repr."""
    if math.isinf(value):
        return "Inf" if value > 0 else "-Inf"
    if float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def _variable_text(section: str, variable: Variable) -> list[str]:
    lines = [
        f"[{section}]",
        f"Name='{variable.name}'",
        f"Range=[{' '.join(map(format_number, variable.range))}]",
        f"NumMFs={len(variable.terms)}",
    ]
    for k, term in enumerate(variable.terms, start=1):
        lines.append(f"MF{k}='{term.name}':'{term.shape}',[{' '.join(map(format_number, term.params))}]")
    return lines + [""]


def _check_writable(system: FuzzySystem) -> None:
    """Names a .fis file cannot hold (quotes, line breaks) are refused before anything is written;
    a validated system never has them, so this guards systems changed after validation."""
    problems = name_problems("system name", system.name)
    for variable in system.inputs + system.outputs:
        problems += name_problems("variable name", variable.name)
        for term in variable.terms:
            problems += name_problems(f"{variable.name!r} term name", term.name)
    if problems:
        raise FisFormatError(f"cannot write {system.name!r} as a .fis file: " + "; ".join(problems))


def dumps(system: FuzzySystem) -> str:
    """The system as .fis text, laid out as MATLAB's writefis does."""
    _check_writable(system)
    lines = [
        "[System]",
        f"Name='{system.name}'",
        f"Type='{system.type}'",
        "Version=2.0",
        f"NumInputs={len(system.inputs)}",
        f"NumOutputs={len(system.outputs)}",
        f"NumRules={len(system.rules)}",
        f"AndMethod='{system.and_method}'",
        f"OrMethod='{system.or_method}'",
        f"ImpMethod='{system.implication}'",
        f"AggMethod='{system.aggregation}'",
        f"DefuzzMethod='{system.defuzzification}'",
        "",
    ]
    for i, variable in enumerate(system.inputs, start=1):
        lines += _variable_text(f"Input{i}", variable)
    for o, variable in enumerate(system.outputs, start=1):
        lines += _variable_text(f"Output{o}", variable)
    lines.append("[Rules]")
    for rule in system.rules:
        antecedent = " ".join(str(i) for i in rule.antecedent)
        consequent = " ".join(str(i) for i in rule.consequent)
        connective = 1 if rule.connective == "and" else 2
        lines.append(f"{antecedent}, {consequent} ({format_number(rule.weight)}) : {connective}")
    text = "\n".join(lines) + "\n"
    if len(text) > MAX_TEXT_CHARS:  # rules as indices: no longer than the system's own size
        raise FisFormatError(
            f"{system.name!r}: as a .fis file it would be {len(text):,} characters, "
            f"more than the {MAX_TEXT_CHARS:,} smds writes"
        )
    return text


def _system_settings(section: Section, source: str) -> tuple[dict[str, Any], dict[str, tuple[int, int]]]:
    """The [System] methods and names, and the declared counts as (count, line).

    A key set twice takes its later value, as MATLAB's readfis (which evaluates each line) does,
    with a warning naming both lines.
    """
    settings: dict[str, Any] = {}  # text, checked by FuzzySystem
    counts: dict[str, tuple[int, int]] = {}
    seen: dict[str, int] = {}
    for line, key, value in section.entries:
        where = f"{source}: line {line}"
        if key in seen:
            warn_file(f"{where}: {key} is set again in [System] (first at line {seen[key]}); the later value is used")
        seen[key] = line
        if key in _SYSTEM_KEYS:
            settings[_SYSTEM_KEYS[key]] = quoted(value, where)
        elif key in _COUNT_KEYS:
            counts[key] = (whole_number(value, where, key), line)
        elif key not in _IGNORED_SYSTEM_KEYS:
            known = ", ".join([*_SYSTEM_KEYS, *_COUNT_KEYS, *_IGNORED_SYSTEM_KEYS])
            raise FisFormatError(f"{where}: unsupported key {excerpt(key, 40)} in [System] (expected one of {known})")
    settings["type"] = settings.get("type", "mamdani").lower()
    if settings["type"] not in ("mamdani", "sugeno"):
        raise FisFormatError(
            f"{source}: unsupported system type {excerpt(settings['type'], 40)} (expected mamdani or sugeno)"
        )
    return settings, counts


def _fitted_parameters(shape: str, params: tuple[float, ...], n_inputs: int, where: str) -> tuple[float, ...]:
    """MATLAB reads the first N parameters of a set: zeros past them are the padding of the old
    FIS-matrix layout and are dropped; anything else past them is dropped with a warning."""
    expected = n_inputs + 1 if shape == "linear" else PARAMETER_COUNT.get(shape)
    if expected is None or len(params) <= expected:
        return params
    extra = params[expected:]
    if any(value != 0 for value in extra):
        warn_file(f"{where}: {shape} takes {expected} parameters; the rest, {brief(extra)}, are ignored as MATLAB does")
    return params[:expected]


def _term(line: int, value: str, n_inputs: int, source: str) -> Term:
    where = f"{source}: line {line}"
    match = _MF_VALUE.match(value)
    if not match:
        raise FisFormatError(f"{where}: expected MFk='name':'shape',[params], but got {excerpt(value)}")
    name, shape, params = match.groups()
    numbers = parse_matrix(params, where, "parameters")
    return Term(name, shape, _fitted_parameters(shape, numbers, n_inputs, where))


def _check_mf_count(section: Section, declared: tuple[int, int] | None, labels: list[int], source: str) -> int:
    """How many of the MF lines to read: NumMFs when given (fewer lines is an error, more are
    ignored with a warning, as MATLAB's readfis ignores them), else all of them."""
    where = f"{source}: line {section.line}: {section.title}"
    if labels != list(range(1, len(labels) + 1)):
        warn_file(f"{where} labels its MF lines {labels}; they are read in file order, as MATLAB reads them")
    if declared is None:
        return len(labels)
    count, line = declared
    if count > len(labels):
        raise FisFormatError(f"{where}: NumMFs={count} (line {line}), but only {len(labels)} MF line(s) follow")
    if count < len(labels):
        warn_file(f"{where}: NumMFs={count} (line {line}), but {len(labels)} MF lines follow; the rest are ignored")
    return count


def _variable(section: Section, n_inputs: int, source: str) -> Variable:
    """A variable from its [InputN] / [OutputN] section: Name, Range, NumMFs and MF lines."""
    fields: dict[str, tuple[str, int]] = {}
    mf_lines: list[tuple[int, str]] = []
    labels: list[int] = []
    for line, key, value in section.entries:
        where = f"{source}: line {line}"
        label = re.fullmatch(r"MF(\d+)", key)
        if label:
            labels.append(int(label.group(1)))
            mf_lines.append((line, value))
        elif key in ("Name", "Range", "NumMFs"):
            if key in fields:
                raise FisFormatError(f"{where}: {key} given twice in {section.title} (first at line {fields[key][1]})")
            fields[key] = (value, line)
        else:
            raise FisFormatError(
                f"{where}: unsupported key {excerpt(key, 40)} in {section.title} (expected Name, Range, NumMFs, MFk)"
            )
    if "Name" not in fields or "Range" not in fields:
        raise FisFormatError(f"{source}: line {section.line}: {section.title} needs Name= and Range=")
    declared = None
    if "NumMFs" in fields:
        value, line = fields["NumMFs"]
        declared = (whole_number(value, f"{source}: line {line}", "NumMFs"), line)
    count = _check_mf_count(section, declared, labels, source)
    name = quoted(fields["Name"][0], f"{source}: line {fields['Name'][1]}")
    where = f"{source}: line {fields['Range'][1]}"
    bounds = parse_matrix(fields["Range"][0], where, "Range")
    if len(bounds) != 2:
        raise FisFormatError(f"{where}: expected Range=[low high], but got {excerpt(fields['Range'][0])}")
    terms = tuple(_term(line, value, n_inputs, source) for line, value in mf_lines[:count])
    return Variable(name, bounds, terms)


def _indices(values: tuple[float, ...], where: str, text: str) -> tuple[int, ...]:
    if not all(math.isfinite(v) and v.is_integer() for v in values):
        raise FisFormatError(f"{where}: term indices must be whole numbers, but got {excerpt(text)}")
    return tuple(int(v) for v in values)


def _rule(line: int, text: str, n_inputs: int, n_outputs: int, source: str) -> Rule:
    """One rule line: 'in1 .. inN, out1 .. outM (weight) : connective', or the older layout
    of the same numbers without punctuation."""
    where = f"{source}: line {line}"
    layout = f"'in1 .. in{n_inputs}, out1 .. out{n_outputs} (weight) : 1|2'"
    match = _RULE_LINE.match(text)
    if match:
        antecedent, consequent, weight, connective = (parse_values(part, where) for part in match.groups())
    else:
        numbers = parse_values(re.sub(r"[,:()]", " ", text), where)
        if len(numbers) != n_inputs + n_outputs + 2:
            raise FisFormatError(f"{where}: expected a rule {layout}, but got {excerpt(text)}")
        antecedent, consequent = numbers[:n_inputs], numbers[n_inputs : n_inputs + n_outputs]
        weight, connective = numbers[-2:-1], numbers[-1:]
    if len(antecedent) != n_inputs or len(consequent) != n_outputs or len(weight) != 1 or len(connective) != 1:
        raise FisFormatError(
            f"{where}: expected {n_inputs} inputs, {n_outputs} outputs and a weight, but got {excerpt(text)}"
        )
    if connective[0] not in (1, 2):
        raise FisFormatError(
            f"{where}: expected connective 1 (AND) or 2 (OR), but got {connective[0]:g} in {excerpt(text)}"
        )
    if not math.isfinite(weight[0]):
        raise FisFormatError(f"{where}: expected a finite weight in [0, 1], but got {weight[0]} in {excerpt(text)}")
    indices = _indices(antecedent + consequent, where, text)
    return Rule(indices[:n_inputs], indices[n_inputs:], weight[0], "and" if connective[0] == 1 else "or")


def _rules(section: Section | None, declared: tuple[int, int] | None, n_in: int, n_out: int, source: str) -> list[Rule]:
    """Every rule line, checked against NumRules when declared: fewer lines is an error (a file
    cut short), more are all read with a warning, as MATLAB's readfis reads every rule line."""
    lines = section.rules if section is not None else []
    if declared is not None and declared[0] != len(lines):
        count, line = declared
        message = f"{source}: line {line}: NumRules={count}, but [Rules] lists {len(lines)} rule(s)"
        if count > len(lines):
            raise FisFormatError(message + " (is the file cut short?)")
        warn_file(message + "; all are read")
    return [_rule(line, text, n_in, n_out, source) for line, text in lines]


def loads(text: str, source: str = "<fis>") -> FuzzySystem:
    """Parse .fis text as MATLAB's readfis reads it; ``source`` names the file in messages.

    1. Cut the text into sections (a header used twice is an error).
    2. Read [System]: names, methods, and the declared counts.
    3. Read [Input1..N] and [Output1..M] (their count must match NumInputs / NumOutputs).
    4. Read the rule lines (their count must not fall short of NumRules).
    5. Build and validate the system; every problem is reported with the file's name.
    """
    sections = split_sections(text, source)
    system = next((s for s in sections if s.kind == "System"), None)
    if system is None:
        found = ", ".join(s.title for s in sections) or "no sections"
        raise FisFormatError(f"{source}: no [System] section (found {found})")
    settings, counts = _system_settings(system, source)
    input_sections = numbered_sections(sections, "Input", counts.get("NumInputs"), source)
    output_sections = numbered_sections(sections, "Output", counts.get("NumOutputs"), source)
    n_inputs, n_outputs = len(input_sections), len(output_sections)
    inputs = tuple(_variable(s, n_inputs, source) for s in input_sections)
    outputs = tuple(_variable(s, n_inputs, source) for s in output_sections)
    rules_section = next((s for s in sections if s.kind == "Rules"), None)
    rules = tuple(_rules(rules_section, counts.get("NumRules"), n_inputs, n_outputs, source))
    try:
        return FuzzySystem(inputs=inputs, outputs=outputs, rules=rules, **{"name": "fis", **settings})
    except SmdsError as error:
        raise FisFormatError(f"{source}: {error}") from None


def read_fis(path: str | os.PathLike) -> FuzzySystem:
    """Read a MATLAB .fis file."""
    return loads(read_system_text(path), str(path))


def write_fis(system: FuzzySystem, path: str | os.PathLike, protected: Iterable[Path] = ()) -> Path:
    """Write the system as a .fis file, atomically, never over a ``protected`` input."""
    return write_text_atomic(path, dumps(system), protected)
