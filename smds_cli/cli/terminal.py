"""Tables on a terminal that fit its width without cutting a name or a number.

A rich table narrower than its words would end them in '…'. Here each column needs its longest
word (header or cell; rich wraps at spaces): when the columns together need more than the page,
the table is cut into parts side by side that do, each repeating the key columns that tell its
rows apart (as :func:`smds_cli.output.tables.split_columns` does for a printed page). Piped
output follows ``COLUMNS`` when it is set, and is Markdown-like text when it is not.
"""

from __future__ import annotations

import os
import sys
import textwrap
from typing import TYPE_CHECKING, Literal

from smds_cli.output.labels import label

if TYPE_CHECKING:
    import pandas as pd

MIN_WIDTH = 20  # a COLUMNS below this is taken for a mistake: the text is plain instead
EDGE = 1  # the table's left border
PER_COLUMN = 3  # a column's padding either side and its right border
COMFORTABLE = 7  # a column narrower than this (and than its text) is cut into parts first


def page_width() -> int | None:
    """Columns of the page: the terminal's, else ``COLUMNS`` when piped, else None (plain text)."""
    if sys.stdout.isatty():
        import shutil

        return shutil.get_terminal_size().columns
    text = os.environ.get("COLUMNS", "").strip()
    return int(text) if text.isdigit() and int(text) >= MIN_WIDTH else None


def _longest_word(text: str) -> int:
    return max((len(word) for word in str(text).split()), default=0)


def needed_widths(table: pd.DataFrame, comfortable: bool = False) -> list[int]:
    """Each column's narrowest width without cutting a word: its longest word, header or cell;
    ``comfortable``: at least COMFORTABLE too (or its natural width if less), so that a header
    in words wraps onto a few lines, not one word a line."""
    needed = [
        max([_longest_word(label(column)), *(_longest_word(v) for v in table[column])], default=1) or 1
        for column in table.columns
    ]
    if not comfortable:
        return needed
    return [max(n, min(w, COMFORTABLE)) for n, w in zip(needed, natural_widths(table))]


def key_columns(table: pd.DataFrame) -> int:
    """The fewest leading columns that tell the rows apart (at least one, never all)."""
    keys = 1
    while keys < table.shape[1] - 1 and table.iloc[:, :keys].duplicated().any():
        keys += 1
    return keys


def natural_widths(table: pd.DataFrame) -> list[int]:
    """Each column's width on one line: its header's or its longest cell's."""
    return [max([len(label(column)), *(len(str(v)) for v in table[column])]) for column in table.columns]


def column_widths(table: pd.DataFrame, width: int) -> list[int] | None:
    """Widths for the columns within ``width`` with no word cut: each at its natural width if
    all fit, else the widest narrowed first, none below its longest word; None if they cannot."""
    room = width - EDGE - PER_COLUMN * table.shape[1]
    widths = natural_widths(table)
    needed = needed_widths(table, comfortable=True)
    if sum(needed) > room:
        needed = needed_widths(table)
    if sum(needed) > room:
        return None
    while sum(widths) > room:
        widest = max((i for i in range(len(widths)) if widths[i] > needed[i]), key=lambda i: widths[i])
        widths[widest] -= 1
    return widths


def fit_to_width(table: pd.DataFrame, width: int) -> list[pd.DataFrame]:
    """The table, or parts of its columns each repeating the key columns, that fit ``width``
    columns of a boxed table at their narrowest (one data column per part at the least)."""
    needed = needed_widths(table, comfortable=True)
    if EDGE + sum(w + PER_COLUMN for w in needed) <= width:
        return [table]
    keys = key_columns(table)
    room = width - EDGE - sum(w + PER_COLUMN for w in needed[:keys])
    parts: list[list[int]] = [[]]
    used = 0
    for index in range(keys, table.shape[1]):
        cost = needed[index] + PER_COLUMN
        if parts[-1] and used + cost > room:
            parts.append([])
            used = 0
        parts[-1].append(index)
        used += cost
    return [table.iloc[:, list(range(keys)) + part] for part in parts]


def _rich_table(table: pd.DataFrame, width: int):
    from rich.table import Table

    found = column_widths(table, width)
    widths: list[int | None] = list(found) if found else [None] * table.shape[1]  # None: a word past the page
    shown = Table(show_lines=False)
    for column, column_width in zip(table.columns, widths):
        first_text = table[column].dtype == object and column == table.columns[0]
        justify: Literal["left", "right"] = "left" if first_text else "right"
        shown.add_column(label(column), justify=justify, overflow="fold", width=column_width)
    for row in table.itertuples(index=False):
        shown.add_row(*[str(v) for v in row])
    return shown


def print_table(table: pd.DataFrame, title: str | None = None, console=None) -> None:
    """A displayed (string) table on ``console`` (the terminal's): boxed and cut to the page's
    width, or as Markdown when piped without ``COLUMNS``."""
    width = page_width()
    if width is None:
        from smds_cli.output.tables import to_markdown

        sys.stdout.write(to_markdown(table, title) + "\n")
        return
    parts = fit_to_width(table, width)
    for number, part in enumerate(parts):
        heading = title if number == 0 else (f"{title} (continued)" if title else None)
        if heading:  # lines of their own, wrapped at spaces: rich would wrap a title to the table's width
            for line in textwrap.wrap(heading, width, break_long_words=False, break_on_hyphens=False):
                console.print(line, markup=False, highlight=False, soft_wrap=True)
        console.print(_rich_table(part, width))
