"""A scenario file read as strict JSON: one line naming the file for anything a hostile or mistaken
file can hold (a key given twice, nesting too deep to parse, an integer too long to be a number,
a file too large to be a scenario), never a traceback, a hang or a silently kept last value.
"""

from __future__ import annotations

import json
from pathlib import Path

from smds_cli.errors import InputDataError
from smds_cli.user_tables import check_regular_file

MAX_FILE_BYTES = 1_000_000  # a scenario is a few hundred bytes; anything this large is not one
MAX_DEPTH = 32  # a scenario nests three levels ({"key": {"uniform": [low, high]}})
MAX_NUMBER_DIGITS = 30  # more digits than any float can use (17 significant, exponents aside)
SHOWN_CHARACTERS = 80  # values quoted in messages are cut to this


class LongInteger:
    """An integer literal of more digits than MAX_NUMBER_DIGITS, kept as text so that the message
    can say what it was (converting 5,000 digits would be refused or lose every digit)."""

    def __init__(self, text: str):
        self.digits = len(text.lstrip("-"))

    def __repr__(self) -> str:
        return f"an integer of {self.digits} digits"


def _integer(text: str) -> int | LongInteger:
    return LongInteger(text) if len(text) > MAX_NUMBER_DIGITS else int(text)


def _no_repeats(source: str):
    def pairs(items: list[tuple[str, object]]) -> dict:
        seen: dict[str, object] = {}
        for key, value in items:
            if key in seen:
                raise InputDataError(f"{source}: key {shown(key)} is given twice (expected each key once)")
            seen[key] = value
        return seen

    return pairs


def _depth(text: str) -> int:
    """The deepest nesting of brackets and braces outside strings (one pass, no recursion)."""
    depth = deepest = 0
    in_string = escaped = False
    for character in text:
        if in_string:
            if escaped:
                escaped = False
            elif character == "\\":
                escaped = True
            elif character == '"':
                in_string = False
        elif character == '"':
            in_string = True
        elif character in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif character in "]}":
            depth -= 1
    return deepest


def shown(value: object) -> str:
    """A value as JSON for a message, cut to SHOWN_CHARACTERS."""
    try:
        text = json.dumps(value) if not isinstance(value, LongInteger) else repr(value)
    except (TypeError, ValueError, RecursionError):
        text = repr(value)
    return text if len(text) <= SHOWN_CHARACTERS else text[: SHOWN_CHARACTERS - 3] + "..."


def read_scenario_json(path: Path) -> object:
    """The parsed JSON of a scenario file, or one InputDataError line naming the file."""
    check_regular_file(path, InputDataError, "scenario file")
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise InputDataError(f"{path}: expected a scenario file under {MAX_FILE_BYTES:,} bytes")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as problem:
        raise InputDataError(f"{path}: not a JSON scenario file ({problem.reason} at byte {problem.start})") from None
    except OSError as problem:
        raise InputDataError(f"{path}: cannot read ({problem.strerror or problem})") from None
    depth = _depth(text)
    if depth > MAX_DEPTH:
        raise InputDataError(f"{path}: nested {depth} levels deep (a scenario file needs 3, at most {MAX_DEPTH} read)")
    try:
        return json.loads(text, object_pairs_hook=_no_repeats(str(path)), parse_int=_integer)
    except json.JSONDecodeError as problem:
        raise InputDataError(f"{path}: not a JSON scenario file ({problem.msg} at line {problem.lineno})") from None
    except (ValueError, RecursionError) as problem:
        raise InputDataError(f"{path}: not a JSON scenario file ({str(problem)[:SHOWN_CHARACTERS]})") from None
