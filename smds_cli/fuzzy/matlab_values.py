"""Values as a ``.fis`` file writes them: MATLAB's number lists, read by a tiny safe evaluator.

MATLAB's ``readfis`` passes each value to ``eval``, so files shipped with MATLAB write
``Range=[-pi/4 pi/4]``. This module reads what such files use and nothing else (never ``eval``):
numbers (``Inf``/``inf`` and ``NaN``/``nan`` as MATLAB spells them), ``pi``, unary ``+``/``-``,
binary ``+ - * /`` and parentheses. List elements are separated by commas or spaces, with
MATLAB's rule for a sign after a space: ``[1 -2]`` is two elements, ``[1 - 2]`` and ``[1 -
2]`` one. Arithmetic is IEEE's, as in MATLAB (``1/0`` is ``Inf``, ``1e400`` is ``Inf``); the
readers decide where infinite or non-whole values are allowed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from smds_cli.errors import FisFormatError

# A number, a name, an operator, or (group 4) any other character, which is an error: every
# position matches, so one finditer pass reads the whole text.
_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)|([A-Za-z_]\w*)|([-+*/(),])|(\S))")
# A list of plain numbers (the usual parameter list): read in one split, as the parser would.
_PLAIN = re.compile(r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|Inf|inf|NaN|nan)")
_SEPARATOR = re.compile(r"\s*,\s*|\s+")
_NAMES = {"pi": math.pi, "Inf": math.inf, "inf": math.inf, "NaN": math.nan, "nan": math.nan}
_MAX_DEPTH = 20


def excerpt(text: str, limit: int = 80) -> str:
    """``repr`` of a piece of a file for an error message, cut to ``limit`` characters: a
    hostile file may hold a line of megabytes."""
    text = text.strip()
    return repr(text if len(text) <= limit else text[: limit - 3] + "...")


@dataclass(frozen=True)
class _Token:
    kind: str  # "number" or the operator itself
    value: float
    text: str
    space_before: bool
    space_after: bool


def _tokens(text: str, where: str) -> list[_Token]:
    """The tokens of ``text`` in one pass (linear in its length: a parameter line may hold
    megabytes), or an error naming the first character that is none."""
    found: list[tuple[str, float, str, bool]] = []  # kind, value, text, white space before
    for match in _TOKEN.finditer(text, 0, len(text.rstrip())):
        number, name, operator, other = match.groups()
        if other is not None:
            bad = text[match.start(4) : match.start(4) + 20]
            raise FisFormatError(f"{where}: expected a number, pi or + - * / ( ), but got {bad!r} in {excerpt(text)}")
        if name is not None and name not in _NAMES:
            raise FisFormatError(f"{where}: expected a number, but got {excerpt(name, 30)} (known names: pi, Inf, NaN)")
        value = float(number) if number is not None else _NAMES.get(name or "", math.nan)
        spaced = match.start(match.lastindex or 0) > match.start()
        found.append(("number" if operator is None else operator, value, match.group().strip(), spaced))
    spaced_after = [entry[3] for entry in found[1:]] + [True]
    return [
        _Token(kind, value, token, before, after) for (kind, value, token, before), after in zip(found, spaced_after)
    ]


def _divide(numerator: float, denominator: float) -> float:
    if denominator != 0:
        return numerator / denominator
    if numerator == 0 or math.isnan(numerator):
        return math.nan
    return math.copysign(math.inf, numerator) * math.copysign(1.0, denominator)


class _Parser:
    """Recursive descent over the tokens: list, expression, term, factor."""

    def __init__(self, tokens: list[_Token], text: str, where: str):
        self.tokens, self.text, self.where, self.position = tokens, text, where, 0

    def peek(self) -> _Token | None:
        return self.tokens[self.position] if self.position < len(self.tokens) else None

    def next_is(self, kind: str) -> bool:
        """Whether the next token is one of ``kind`` (False at the end)."""
        token = self.peek()
        return token is not None and token.kind == kind

    def fail(self, expected: str) -> FisFormatError:
        token = self.peek()
        found = excerpt(token.text, 30) if token else "the end"
        return FisFormatError(f"{self.where}: expected {expected}, but got {found} in {excerpt(self.text)}")

    def elements(self) -> tuple[float, ...]:
        values = []
        while self.peek() is not None:
            values.append(self.expression(0, top=True))
            if self.next_is(","):
                self.position += 1
                if self.peek() is None:
                    raise self.fail("a number after ','")
        return tuple(values)

    def expression(self, depth: int, top: bool = False) -> float:
        value = self.term(depth)
        while (token := self.peek()) is not None and token.kind in "+-":
            if top and token.space_before and not token.space_after:
                break  # "[1 -2]": the sign starts the next element
            self.position += 1
            right = self.term(depth)
            value = value + right if token.kind == "+" else value - right
        return value

    def term(self, depth: int) -> float:
        value = self.factor(depth)
        while (token := self.peek()) is not None and token.kind in "*/":
            self.position += 1
            right = self.factor(depth)
            value = value * right if token.kind == "*" else _divide(value, right)
        return value

    def factor(self, depth: int) -> float:
        sign = 1.0
        while (token := self.peek()) is not None and token.kind in "+-":
            sign = -sign if token.kind == "-" else sign
            self.position += 1
        token = self.peek()
        if token is None or token.kind not in ("number", "("):
            raise self.fail("a number")
        self.position += 1
        if token.kind == "number":
            return sign * token.value
        if depth >= _MAX_DEPTH:
            raise FisFormatError(f"{self.where}: parentheses nested deeper than {_MAX_DEPTH} in {excerpt(self.text)}")
        value = self.expression(depth + 1)
        if not self.next_is(")"):
            raise self.fail("')'")
        self.position += 1
        return sign * value


def _plain_numbers(text: str) -> tuple[float, ...] | None:
    """The numbers of a list of signed numbers separated by spaces or commas (``0 -2.5, Inf``),
    or None for anything else (``1 - 2``, ``pi/4``, ``1,,2``), which the parser reads. A sign
    after a space and before a digit starts an element, as the parser's MATLAB rule says."""
    stripped = text.strip()
    if not stripped:
        return ()
    pieces = _SEPARATOR.split(stripped)
    if all(_PLAIN.fullmatch(piece) for piece in pieces):
        return tuple(map(float, pieces))
    return None


def parse_values(text: str, where: str) -> tuple[float, ...]:
    """The numbers of a MATLAB list written without its brackets, e.g. ``-pi/4 pi/4``."""
    plain = _plain_numbers(text)
    if plain is not None:
        return plain
    return _Parser(_tokens(text, where), text, where).elements()


def parse_matrix(text: str, where: str, what: str) -> tuple[float, ...]:
    """The numbers of a bracketed MATLAB list, ``[0 0.5 1]``; ``what`` names it in errors."""
    stripped = text.strip()
    if not (stripped.startswith("[") and stripped.endswith("]")):
        raise FisFormatError(f"{where}: expected {what} in brackets, such as [0 1], but got {excerpt(text)}")
    return parse_values(stripped[1:-1], where)


def whole_number(text: str, where: str, what: str) -> int:
    """A non-negative whole number such as ``NumMFs=3`` (written bare or as a one-element list)."""
    stripped = text.strip()
    values = parse_matrix(stripped, where, what) if stripped.startswith("[") else parse_values(stripped, where)
    if len(values) != 1 or not math.isfinite(values[0]) or values[0] < 0 or not values[0].is_integer():
        raise FisFormatError(f"{where}: expected {what} to be a whole number 0 or more, but got {excerpt(stripped)}")
    return int(values[0])
