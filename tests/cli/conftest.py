"""The CLI tests' runner: ``run(*args)`` invokes ``smds`` in-process with typer's CliRunner."""

import pytest
from typer.testing import CliRunner

from smds_cli.cli import app


@pytest.fixture(autouse=True)
def piped_without_columns(monkeypatch):
    """Output as a plain pipe gets it (no COLUMNS: Markdown tables, cli/terminal.py), whatever the
    test process inherited (pytest-xdist's workers set COLUMNS); a test wanting a width sets it."""
    monkeypatch.delenv("COLUMNS", raising=False)


@pytest.fixture
def run():
    runner = CliRunner()

    def invoke(*args):
        return runner.invoke(app, [str(a) for a in args])

    return invoke
