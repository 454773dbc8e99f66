"""Start-up: ``smds --help``, ``--version`` and TAB completion load none of the scientific
libraries (issue 21: they took 2-4 s because pandas, scipy and matplotlib loaded first).

Each case runs in a fresh interpreter, since this test process has long imported them all.
No case is timed: what is checked is which modules a start-up leaves in ``sys.modules``.
"""

from __future__ import annotations

import importlib
import json
import os
import pkgutil
import subprocess
import sys
from typing import get_args

import pytest

import smds_cli.cli
from smds_cli.cli.choices import CHOICES, DEFAULTS

# pandas, scipy and matplotlib are the issue's; numpy takes 0.14 s alone, and typer's pydantic
# (which typer loads to convert an option's value) 0.1-0.3 s: neither is needed to print help.
HEAVY = ("numpy", "pandas", "scipy", "matplotlib", "pydantic")

RUN = """
import json, sys
sys.argv = ["smds", *json.loads(sys.argv[1])]
from smds_cli.__main__ import main
try:
    main()
except SystemExit:
    pass
sys.stderr.write("\\nLOADED " + json.dumps(sorted(m for m in {heavy} if m in sys.modules)) + "\\n")
"""


def _loaded(code: str, *args: str, env: dict | None = None) -> tuple[list[str], str]:
    """The heavy modules a fresh interpreter holds after ``code``, and what it printed."""
    done = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120, env=env, check=False
    )
    marker = done.stderr.rsplit("LOADED ", 1)
    assert len(marker) == 2, done.stderr
    return json.loads(marker[1]), done.stdout


def _cli_modules() -> list[str]:
    """Every module of the CLI package as it stands (importer.py and others included when they come)."""
    return [f"smds_cli.cli.{m.name}" for m in pkgutil.iter_modules(smds_cli.cli.__path__)]


@pytest.mark.parametrize("module", ["smds_cli", "smds_cli.cli", *_cli_modules()])
def test_importing_the_cli_loads_no_scientific_library(module):
    report = f"sys.stderr.write('LOADED ' + json.dumps([m for m in {HEAVY} if m in sys.modules]))"
    code = f"import sys, json\nimport {module}\n{report}"
    loaded, _ = _loaded(code)
    assert loaded == []


@pytest.mark.parametrize(
    "args",
    [
        ["--version"],
        ["--help"],
        ["fis", "--help"],
        *[["fis", name, "--help"] for name in ("show", "convert", "eval", "export")],
        *[[name, "--help"] for name in ("analyze", "synth", "build-fis", "simulate", "compare", "benchmark")],
        *[[name, "--help"] for name in ("reproduce", "plot")],
    ],
    ids=" ".join,
)
def test_help_and_version_load_no_scientific_library(args):
    loaded, shown = _loaded(RUN.format(heavy=HEAVY), json.dumps(args))
    assert loaded == []
    assert shown.startswith("smds 0.1.0" if args == ["--version"] else "Usage: smds")


@pytest.mark.parametrize(
    "words, expected",
    [
        ("smds ana", "analyze"),  # a command's name
        ("smds analyze --gr", "--grip"),  # an option of a command
        ("smds analyze --grip m", "mean"),  # an option's choices
        ("smds fis sh", "show"),
    ],
    ids=["command", "option", "choice", "subcommand"],
)
def test_completion_loads_no_scientific_library(words, expected):
    env = {**os.environ, "_SMDS_COMPLETE": "complete_bash", "COMP_WORDS": words}
    env["COMP_CWORD"] = str(len(words.split()) - 1)
    loaded, shown = _loaded(RUN.format(heavy=HEAVY), "[]", env=env)
    assert loaded == []
    assert expected in shown.split()


def _library_value(home: str) -> object:
    module, name = home.split(":")
    return getattr(importlib.import_module(module), name)


@pytest.mark.parametrize("home", sorted(CHOICES))
def test_the_cli_choices_are_the_library_literals(home):
    # the truth: the library's own Literal, which the CLI repeats so as not to import it
    assert CHOICES[home] == get_args(_library_value(home))


@pytest.mark.parametrize("home", sorted(DEFAULTS))
def test_the_cli_defaults_are_the_library_constants(home):
    assert DEFAULTS[home] == _library_value(home)


def test_an_option_value_is_still_converted_and_checked(run):
    # Conversion is deferred, not dropped: a value that is no number is refused as typer does.
    result = run("benchmark", "--episodes", "many")
    assert result.exit_code == 2
    assert "Invalid value for '--episodes'" in result.output
