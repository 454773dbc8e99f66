"""The library speaks its own words: no message or label in design/, fuzzy/ or control/ names
a command-line option (issue 21: build.py labelled data "--tune" and raised "--trials needs
--bootstrap N"); the CLI maps the library's setting names to its options (cli/app.py)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import smds_cli

PACKAGES = ("design", "fuzzy", "control")
FLAG = re.compile(r"(^|[\s(\[,'\"])--[a-z]")
# Text that names a command on purpose: a generated C file says which command wrote it.
ALLOWED = {("fuzzy/c_lookup_table.py", "(smds fis export --to lut)")}


def _docstrings(tree: ast.AST) -> set[int]:
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                found.add(id(first.value))
    return found


def _texts(path: Path) -> list[str]:
    """The string constants of a module (f-strings' literal parts included), docstrings left out."""
    tree = ast.parse(path.read_text())
    skip = _docstrings(tree)
    return [
        node.value
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip
    ]


MODULES = sorted(p for package in PACKAGES for p in (Path(smds_cli.__file__).parent / package).glob("*.py"))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_no_library_text_names_a_command_line_option(path):
    where = f"{path.parent.name}/{path.name}"
    allowed = [words for module, words in ALLOWED if module == where]
    flagged = [text for text in _texts(path) if FLAG.search(text) and not any(w in text for w in allowed)]
    assert flagged == []
