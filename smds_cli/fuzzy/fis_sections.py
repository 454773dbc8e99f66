"""The layout of a MATLAB ``.fis`` file: its text cut into numbered lines and sections.

Blank lines, white space and ``%`` / ``#`` comments (outside quotes) are dropped; each line
keeps its number for error messages. A section header used twice is refused, naming both
lines: MATLAB's ``readfis`` reads sections in file order and ignores their numbers, so a doubled
header would silently shift every later section.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field

from smds_cli.errors import FisFormatError, SmdsWarning
from smds_cli.fuzzy.matlab_values import excerpt

_SPECIAL = re.compile(r"['%#]")
_HEADER = re.compile(r"(System|Rules|Input|Output)(\d*)")


class FisFileWarning(SmdsWarning):
    """A .fis file is inconsistent in a way MATLAB's readfis tolerates; it was read as MATLAB
    reads it, and the warning says which line."""


def warn_file(message: str) -> None:
    """Warn about a .fis file with a :class:`FisFileWarning`."""
    warnings.warn(message, FisFileWarning, stacklevel=4)


@dataclass
class Section:
    """One ``[Header]`` and what follows it: Key=Value entries, or rule lines for [Rules]."""

    kind: str  # System, Input, Output or Rules
    number: int  # N of [InputN] / [OutputN], 0 for [System] and [Rules]
    line: int
    entries: list[tuple[int, str, str]] = field(default_factory=list)  # (line, key, value)
    rules: list[tuple[int, str]] = field(default_factory=list)  # (line, text)

    @property
    def title(self) -> str:
        return f"[{self.kind}{self.number or ''}]"


def strip_comment(line: str) -> str:
    """The line up to its first ``%`` or ``#`` outside single quotes (only quotes and comment
    signs are visited: a line may hold megabytes)."""
    inside_quotes = False
    for match in _SPECIAL.finditer(line):
        if match.group() == "'":
            inside_quotes = not inside_quotes
        elif not inside_quotes:
            return line[: match.start()]
    return line


def _header(inner: str, number: int, source: str) -> tuple[str, int]:
    match = _HEADER.fullmatch(inner)
    numbered = match is not None and match.group(1) in ("Input", "Output")
    if match is None or numbered != bool(match.group(2)) or numbered and int(match.group(2)) == 0:
        raise FisFormatError(
            f"{source}: line {number}: unsupported section [{excerpt(inner, 40)[1:-1]}] "
            "(expected [System], [Input1], [Input2], ..., [Output1], ... or [Rules])"
        )
    return match.group(1), int(match.group(2) or 0)


def split_sections(text: str, source: str) -> list[Section]:
    """The file's sections in order, or a :class:`FisFormatError` naming the line."""
    sections: list[Section] = []
    first_line: dict[tuple[str, int], int] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = strip_comment(raw).strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            kind, index = _header(line[1:-1].strip(), number, source)
            section = Section(kind, index, number)
            if (kind, index) in first_line:
                raise FisFormatError(
                    f"{source}: line {number}: {section.title} used twice (first at line {first_line[kind, index]})"
                )
            first_line[kind, index] = number
            sections.append(section)
        elif not sections:
            raise FisFormatError(
                f"{source}: line {number}: expected a section header such as [System], but got {excerpt(line)}"
            )
        elif sections[-1].kind == "Rules":
            sections[-1].rules.append((number, line))
        elif "=" in line:
            key, value = line.split("=", 1)
            sections[-1].entries.append((number, key.strip(), value.strip()))
        else:
            raise FisFormatError(f"{source}: line {number}: expected Key=Value, but got {excerpt(line)}")
    return sections


def quoted(value: str, where: str) -> str:
    """The text inside a single-quoted .fis string, ``'name'``."""
    if len(value) >= 2 and value[0] == value[-1] == "'":
        return value[1:-1]
    raise FisFormatError(f"{where}: expected a quoted string such as 'name', but got {excerpt(value)}")


def numbered_sections(
    sections: list[Section], kind: str, declared: tuple[int, int] | None, source: str
) -> list[Section]:
    """The [InputN] or [OutputN] sections in order of N, which must run 1, 2, ... without gaps
    and, when [System] declares NumInputs / NumOutputs (``declared`` = (count, line)), match it."""
    found = sorted((s for s in sections if s.kind == kind), key=lambda s: s.number)
    numbers = [s.number for s in found]
    if numbers != list(range(1, len(found) + 1)):
        listed = ", ".join(s.title for s in found)
        raise FisFormatError(f"{source}: [{kind}N] sections must be numbered 1, 2, ... without gaps, but got {listed}")
    if declared is not None and declared[0] != len(found):
        listed = ", ".join(s.title for s in found) or "none"
        raise FisFormatError(
            f"{source}: line {declared[1]}: Num{kind}s={declared[0]}, but the file has "
            f"{len(found)} [{kind}N] section(s) ({listed})"
        )
    return found
