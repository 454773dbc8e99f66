"""The one exception family of smds; the CLI turns these into one-line messages.

A message is cut to MAX_MESSAGE_CHARS (its start and its end kept): a hostile file can make a
message of megabytes (a term with three million parameters, a name of a megabyte), which is no
longer a line anyone reads.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

MAX_MESSAGE_CHARS = 1000
_KEPT_END = 200  # characters of a cut message's end that are kept (what was expected)


def cut_message(text: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """``text`` if it is at most ``limit`` characters, else its start and end around a note of
    how much was cut."""
    if len(text) <= limit:
        return text
    end = min(_KEPT_END, limit // 4)
    note = f" ... [{len(text):,} characters in all] ... "
    return text[: max(0, limit - end - len(note))] + note + text[len(text) - end :]


def brief(values: Sequence, limit: int = 8) -> str:
    """A list for a message: its first ``limit`` values and how many there are in all."""
    if len(values) <= limit:
        return repr(list(values))
    shown = ", ".join(repr(v) for v in list(values[:limit]))
    return f"[{shown}, ... ({len(values):,} in all)]"


def shown(value: object, limit: int = 60) -> str:
    """``repr`` of a value for a message, cut to ``limit`` characters (a hostile file may hold a
    name or number of megabytes)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def brief_names(names: Sequence[object], limit: int = 8) -> str:
    """Names for a message, unquoted: the first ``limit`` (each cut short) and how many more."""
    listed = ", ".join(str(n) if len(str(n)) <= 40 else str(n)[:37] + "..." for n in list(names[:limit]))
    return listed + (f", ... ({len(names):,} in all)" if len(names) > limit else "")


class SmdsError(Exception):
    """Base of every error smds raises on purpose."""

    def __init__(self, *args: object) -> None:
        if args and isinstance(args[0], str):
            args = (cut_message(args[0]), *args[1:])
        super().__init__(*args)


class FisFormatError(SmdsError):
    """A fuzzy system file (.fis or JSON) is malformed or uses something unsupported."""


class SystemDefinitionError(SmdsError):
    """A fuzzy system is inconsistent (unknown term, bad parameters, bad method)."""


class InputDataError(SmdsError):
    """A table or list given by the user does not hold what was expected."""


class TrialSetError(SmdsError):
    """A trial set (trials.csv and its logs) cannot be used."""


class OutputError(SmdsError):
    """An output cannot be written where it was asked for (or would overwrite an input)."""


class DesignError(SmdsError):
    """A fuzzy system cannot be designed from the given human table."""


class TrialRejected(SmdsError):
    """One trial cannot be analysed: ``status`` is a short word, ``reason`` a sentence.

    The analysis keeps the trial's row with both; only where a single trial is all there is
    (``smds plot trial``) does it reach the user as an error.
    """

    def __init__(self, status: str, reason: str):
        super().__init__(reason)
        self.status = status
        self.reason = reason


class SmdsWarning(UserWarning):
    """Base of the warnings smds emits."""


class NoRuleFiredWarning(SmdsWarning):
    """No rule fired for some case; the output is the middle of its range, as MATLAB does."""


class InputRangeWarning(SmdsWarning):
    """An input lies outside its variable's declared range; it was evaluated as it is."""


def check_settings(
    record: object, error: type[SmdsError], positive: tuple[str, ...] = (), at_least: dict[str, int] | None = None
) -> None:
    """Raise ``error`` naming the first setting of ``record`` that is not a finite positive number,
    or is below its minimum; used by the settings records' ``__post_init__``."""
    for name in positive:
        value = getattr(record, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise error(f"{name} must be positive and finite, but got {value}")
    for name, minimum in (at_least or {}).items():
        value = getattr(record, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= minimum):
            raise error(f"{name} must be at least {minimum}, but got {value}")
