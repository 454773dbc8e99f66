"""smds's own JSON format for fuzzy systems: versioned, and readable with names, not indices.

Layout (version 1)::

    {"format": "smds-fis", "version": 1, "name": ..., "type": "mamdani",
     "and_method": "min", "or_method": "max", "implication": "min", "aggregation": "max",
     "defuzzification": "centroid", "points": 101, "description": ...,
     "inputs":  [{"name": "Ft_s", "unit": "gf", "range": [0, 900],
                  "terms": [{"name": "VL", "label": "very light", "shape": "trapmf",
                             "params": [0, 0, 100, 300]}, ...]}, ...],
     "outputs": [...same...],
     "rules": [{"if": {"Ft_s": "VL", "Fn_s": "not L"}, "then": {"Sm_s": "VVL"},
                "connective": "and", "weight": 1}, ...]}

An input left out of a rule's "if" is "don't care"; "not X" negates a term; a term may also be
named by its 1-based index (negative for NOT), which the writer uses where a name would not
say which term is meant (two terms of one variable sharing a name, as MATLAB allows). Infinite
parameters are written as the strings "inf" and "-inf"; every other number must be finite
(JSON's NaN and Infinity, and numbers past 1.8e308, are refused), and ``points`` lies in
2..100,000. A whole number may be written in any JSON number form (``1e5`` is 100000, ``2.0`` a
term index of 2): JSON numbers have no integer type, and the .fis reader takes ``NumMFs=3.0``.

Every object is checked against the keys the writer emits: a key given twice (which value
was meant?) and a key the format does not have (a misspelt ``"weigth"`` would otherwise be
ignored and the default used) are errors naming the key's path.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from smds_cli.errors import FisFormatError, SmdsError, brief_names
from smds_cli.files import write_text_atomic
from smds_cli.fuzzy.rule_words import check_named_text
from smds_cli.fuzzy.system import MAX_POINTS, MAX_RULE_CELLS, MIN_POINTS, FuzzySystem, Rule, Term, Variable
from smds_cli.fuzzy.text_files import read_system_text

FORMAT = "smds-fis"
VERSION = 1
DEFAULT_METHODS = {
    "and_method": "min",
    "or_method": "max",
    "implication": "min",
    "aggregation": "max",
    "defuzzification": "centroid",
}


def _number_out(value: float) -> float | int | str:
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return int(value) if float(value).is_integer() and abs(value) < 2**53 else float(value)


def _number_in(value: Any, where: str) -> float:
    """A finite JSON number, or the string "inf" / "-inf"."""
    if isinstance(value, str) and value.strip().lower() in ("inf", "+inf", "-inf"):
        return math.inf if not value.strip().startswith("-") else -math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise FisFormatError(f'{where}: expected a number (or "inf" / "-inf"), but got {_shown(value)}')
    try:
        number = float(value)
    except OverflowError:
        raise FisFormatError(
            f"{where}: expected a number within +-1.8e308, but got a {len(str(value))}-digit integer"
        ) from None
    if not math.isfinite(number):
        raise FisFormatError(f'{where}: expected a finite number (write infinity as "inf"), but got {_shown(value)}')
    return number


def _shown(value: Any) -> str:
    """A value for an error message, cut short: a hostile file may hold a 4,000-digit number."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _literal_out(variable: Variable, index: int, indices: dict[str, int]) -> str | int:
    """A rule literal by name where the reader maps the name back to this index, else by index;
    ``indices`` is :func:`_first_indices` of the variable."""
    name = variable.terms[abs(index) - 1].name
    text = f"not {name}" if index < 0 else name
    return text if _literal_index(variable, text, indices) == index else index


def system_to_dict(system: FuzzySystem) -> dict[str, Any]:
    """The JSON document of a system, as plain Python data."""

    def variable(v: Variable) -> dict[str, Any]:
        terms = []
        for t in v.terms:
            term = {"name": t.name, "shape": t.shape, "params": [_number_out(p) for p in t.params]}
            if t.label:
                term["label"] = t.label
            terms.append(term)
        data: dict[str, Any] = {"name": v.name, "range": [_number_out(x) for x in v.range], "terms": terms}
        if v.unit:
            data["unit"] = v.unit
        return data

    rules = []
    in_indices = [_first_indices(v) for v in system.inputs]
    out_indices = [_first_indices(v) for v in system.outputs]
    for rule in system.rules:
        rules.append(
            {
                "if": {
                    v.name: _literal_out(v, i, k)
                    for v, i, k in zip(system.inputs, rule.antecedent, in_indices)
                    if i != 0
                },
                "then": {
                    v.name: _literal_out(v, i, k)
                    for v, i, k in zip(system.outputs, rule.consequent, out_indices)
                    if i != 0
                },
                "connective": rule.connective,
                "weight": _number_out(rule.weight),
            }
        )
    return {
        "format": FORMAT,
        "version": VERSION,
        "name": system.name,
        "type": system.type,
        "description": system.description,
        "and_method": system.and_method,
        "or_method": system.or_method,
        "implication": system.implication,
        "aggregation": system.aggregation,
        "defuzzification": system.defuzzification,
        "points": system.points,
        "inputs": [variable(v) for v in system.inputs],
        "outputs": [variable(v) for v in system.outputs],
        "rules": rules,
    }


# The keys the writer emits, in its order; no others are read.
_SETTING_KEYS = ("format", "version", "name", "type", "description", *DEFAULT_METHODS, "points")
SYSTEM_KEYS = (*_SETTING_KEYS, "inputs", "outputs", "rules")
VARIABLE_KEYS = ("name", "unit", "range", "terms")
TERM_KEYS = ("name", "label", "shape", "params")
RULE_KEYS = ("if", "then", "connective", "weight")


class _Object(dict):
    """A parsed JSON object that remembers the keys its text gave more than once, with every
    value given (the dict itself keeps the last, as :func:`json.loads` does)."""

    repeated: dict[str, list[Any]] = {}


def _object_pairs(pairs: list[tuple[str, Any]]) -> _Object:
    """``object_pairs_hook`` for :func:`json.loads`: keep the repeats for :func:`_check_keys`,
    which names them with their path (the hook itself does not know where it is)."""
    data = _Object(pairs)
    if len(data) != len(pairs):
        values: dict[str, list[Any]] = {}
        for key, value in pairs:
            values.setdefault(key, []).append(value)
        data.repeated = {key: given for key, given in values.items() if len(given) > 1}
    return data


def _key_at(where: str, key: str) -> str:
    """The path of ``key`` in the object at ``where``; an odd key (a newline, 4,000
    characters) is quoted and cut short, so the message stays one line."""
    shown = key if key.isprintable() and 0 < len(key) <= 60 else _shown(key)
    return f"{where} {shown}" if where.endswith(":") else f"{where}.{shown}"


def _refuse_repeated(data: Any, where: str) -> None:
    for key, given in getattr(data, "repeated", {}).items():
        values = ", then ".join(_shown(value) for value in given)
        raise FisFormatError(f"{_key_at(where, key)}: repeated key ({values}); expected each key once")


def _check_keys(data: Any, allowed: tuple[str, ...], where: str) -> None:
    """Refuse a repeated or unknown key of the object at ``where`` (a non-object is left to
    :func:`_get`, which says what was expected)."""
    if not isinstance(data, dict):
        return
    _refuse_repeated(data, where)
    for key in data:
        if key not in allowed:
            raise FisFormatError(f"{_key_at(where, key)}: unknown key; expected one of {', '.join(allowed)}")


def _whole(value: Any) -> int | None:
    """A JSON number with a whole value as an int (``1e5`` is 100000), else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    return int(value) if isinstance(value, float) and value.is_integer() else None


_KINDS = {str: "a string", int: "a whole number", list: "a list", dict: "an object", bool: "true or false"}


def _get(data: dict, key: str, where: str, kind: type | tuple[type, ...], default: Any = ...) -> Any:
    """``data[key]`` of the given type; ``where`` is the key path so far, ``source:`` at the top."""
    at = f"{where} {key}" if where.endswith(":") else f"{where}.{key}"
    if not isinstance(data, dict):
        raise FisFormatError(f"{where.rstrip(':')}: expected an object, but got {_shown(data)}")
    if key not in data:
        if default is ...:
            raise FisFormatError(f"{where.rstrip(':')}: missing key {key!r}")
        return default
    value = data[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        expected = _KINDS.get(kind, "a number") if isinstance(kind, type) else "a number"
        raise FisFormatError(f"{at}: expected {expected}, but got {_shown(value)}")
    return value


def _variable_in(data: dict, where: str) -> Variable:
    _check_keys(data, VARIABLE_KEYS, where)
    name = _get(data, "name", where, str)
    low_high = _get(data, "range", where, list)
    if len(low_high) != 2:
        raise FisFormatError(f"{where}.range: expected [low, high], but got {_shown(low_high)}")
    terms = []
    for k, term in enumerate(_get(data, "terms", where, list)):
        at = f"{where}.terms[{k}]"
        _check_keys(term, TERM_KEYS, at)
        params = tuple(_number_in(p, f"{at}.params[{j}]") for j, p in enumerate(_get(term, "params", at, list)))
        terms.append(
            Term(_get(term, "name", at, str), _get(term, "shape", at, str), params, _get(term, "label", at, str, ""))
        )
    low, high = (_number_in(x, f"{where}.range") for x in low_high)
    return Variable(name, (low, high), tuple(terms), _get(data, "unit", where, str, ""))


def _first_indices(variable: Variable) -> dict[str, int]:
    """Each term name's 1-based index (the first, should two share the name), built once per
    variable: looking names up in a list per rule literal costs terms x rules."""
    indices: dict[str, int] = {}
    for k, term in enumerate(variable.terms, start=1):
        indices.setdefault(term.name, k)
    return indices


def _literal_index(variable: Variable, literal: Any, indices: dict[str, int] | None = None) -> int | None:
    """The signed 1-based term index a rule literal names, or None: an exact name first, then
    "not NAME", then a whole-number index (negative for NOT). ``indices`` is
    :func:`_first_indices` of the variable, when the caller has it."""
    index = _whole(literal)
    if index is not None:
        return index if abs(index) <= len(variable.terms) else None
    if not isinstance(literal, str):
        return None
    indices = _first_indices(variable) if indices is None else indices
    for name in (literal, literal.strip()):
        if name in indices:
            return indices[name]
    if literal.startswith("not "):
        for name in (literal[4:], literal[4:].strip()):
            if name in indices:
                return -indices[name]
    return None


def _literal_in(variables: list[Variable], lookup: dict, side: dict, where: str) -> tuple[int, ...]:
    """A rule side's term indices in variable order; ``lookup`` maps each variable's name to
    (variable, :func:`_first_indices`), built once for all the rules."""
    _refuse_repeated(side, where)
    for name in side:
        if name not in lookup:
            names = [v.name for v in variables]
            raise FisFormatError(f"{where}: no variable {_shown(name)} (expected one of {brief_names(names)})")
    indices = []
    for variable in variables:
        literal = side.get(variable.name, 0)
        index = _literal_index(variable, literal, lookup[variable.name][1])
        if index is None:
            known = brief_names([t.name for t in variable.terms]) or "no terms"
            raise FisFormatError(
                f"{where}.{variable.name}: expected a term name, 'not NAME' or an index from 1 to "
                f"{len(variable.terms)}, but got {_shown(literal)} ({variable.name!r} has {known})"
            )
        indices.append(index)
    return tuple(indices)


def _points_in(data: dict, source: str) -> int:
    """The sample count: a whole number (``1e5`` too) from MIN_POINTS to MAX_POINTS."""
    value = data.get("points", 101)
    points = _whole(value)
    if points is None:
        raise FisFormatError(f"{source}: points: expected a whole number, but got {_shown(value)}")
    if not MIN_POINTS <= points <= MAX_POINTS:
        expected = f"{MIN_POINTS} to {MAX_POINTS:,} samples"
        shown = _shown(points if abs(points) < 10**16 else value)  # 1e300, not its 301 digits
        raise FisFormatError(f"{source}: points: expected {expected}, but got {shown}")
    return points


def _settings_in(data: dict, source: str) -> dict[str, Any]:
    """The system's name, type, methods, sample count and description."""
    top = f"{source}:"
    settings = {"name": _get(data, "name", top, str), "type": _get(data, "type", top, str)}
    for key, default in DEFAULT_METHODS.items():
        settings[key] = _get(data, key, top, str, default)
    settings["points"] = _points_in(data, source)
    settings["description"] = _get(data, "description", top, str, "")
    return settings


def _rules_in(data: dict, inputs: list[Variable], outputs: list[Variable], source: str) -> list[Rule]:
    listed = _get(data, "rules", f"{source}:", list)
    cells = len(listed) * (len(inputs) + len(outputs))
    if cells > MAX_RULE_CELLS:  # before reading them: each rule costs one entry per variable
        raise FisFormatError(
            f"{source}: rules: {len(listed):,} rules x {len(inputs) + len(outputs):,} variables are {cells:,} "
            f"rule-table entries, more than the {MAX_RULE_CELLS:,} smds evaluates"
        )
    in_lookup = {v.name: (v, _first_indices(v)) for v in inputs}
    out_lookup = {v.name: (v, _first_indices(v)) for v in outputs}
    rules = []
    for r, rule in enumerate(listed):
        where = f"{source}: rules[{r}]"
        _check_keys(rule, RULE_KEYS, where)
        rules.append(
            Rule(
                _literal_in(inputs, in_lookup, _get(rule, "if", where, dict), f"{where}.if"),
                _literal_in(outputs, out_lookup, _get(rule, "then", where, dict), f"{where}.then"),
                _number_in(_get(rule, "weight", where, (int, float), 1.0), f"{where}.weight"),
                _get(rule, "connective", where, str, "and"),
            )
        )
    return rules


def system_from_dict(data: Any, source: str = "<json>") -> FuzzySystem:
    """Build a system from a parsed JSON document; errors name ``source`` and the key path."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise FisFormatError(f'{source}: expected a JSON object with "format": "{FORMAT}"')
    version = data.get("version")
    if version != VERSION or isinstance(version, bool):
        raise FisFormatError(f"{source}: expected version {VERSION}, but got {_shown(version)}")
    top = f"{source}:"
    _check_keys(data, SYSTEM_KEYS, top)
    inputs = [_variable_in(v, f"{source}: inputs[{i}]") for i, v in enumerate(_get(data, "inputs", top, list))]
    outputs = [_variable_in(v, f"{source}: outputs[{i}]") for i, v in enumerate(_get(data, "outputs", top, list))]
    rules = _rules_in(data, inputs, outputs, source)
    settings = _settings_in(data, source)
    try:
        return FuzzySystem(inputs=tuple(inputs), outputs=tuple(outputs), rules=tuple(rules), **settings)
    except SmdsError as error:
        raise FisFormatError(f"{source}: {error}") from None


def dumps(system: FuzzySystem) -> str:
    """The system as JSON text, two-space indented, ending in a newline; refused before it is
    made when its rules, written with names, would pass MAX_TEXT_CHARS (smds reads no larger
    system file)."""
    check_named_text(system, "as smds JSON its rules", FisFormatError)
    return json.dumps(system_to_dict(system), indent=2, ensure_ascii=False) + "\n"


def write_json(system: FuzzySystem, path: str | os.PathLike, protected: Iterable[Path] = ()) -> Path:
    """Write the system to ``path`` atomically, never over a ``protected`` input."""
    return write_text_atomic(path, dumps(system), protected)


def _refuse_constant(name: str) -> None:
    raise FisFormatError(f"expected finite numbers, but got {name} (JSON has no NaN or Infinity)")


def loads(text: str, source: str = "<json>") -> FuzzySystem:
    """A system from smds JSON text; every problem is a :class:`FisFormatError` naming ``source``."""
    try:
        data = json.loads(text, parse_constant=_refuse_constant, object_pairs_hook=_object_pairs)
    except json.JSONDecodeError as error:
        raise FisFormatError(f"{source}: line {error.lineno}: invalid JSON ({error.msg})") from None
    except FisFormatError as error:
        raise FisFormatError(f"{source}: {error}") from None
    except RecursionError:
        raise FisFormatError(f"{source}: invalid JSON (nested too deeply)") from None
    except ValueError as error:  # an integer of more digits than Python converts
        raise FisFormatError(f"{source}: invalid JSON ({str(error).splitlines()[0]})") from None
    return system_from_dict(data, source)


def read_json(path: str | os.PathLike) -> FuzzySystem:
    """Read a system from an smds JSON file."""
    return loads(read_system_text(path), str(path))
