"""MATLAB's shipped example systems load as they are and agree with a plain evaluator written
from MATLAB's documented algorithm (tests/fuzzy/reference.py) to 1e-9, on random inputs.

MathWorks' files are not ours to commit: set SMDS_MATLAB_EXAMPLES to a folder holding them
(searched recursively; fuzzylite keeps copies under ``examples/original/*/matlab/``) to run the
test on the real ones; without it each example's test is collected and shown as skipped, with
the reason. The committed equivalents, written for smds with the same features
(``tests/data/fis_corpus/matlab_*.fis``), always run, here as round trips and in
test_hostile_files.py against the reference.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pytest

from smds_cli.fuzzy import fis_file, json_file
from smds_cli.fuzzy.fis_file import read_fis
from tests.fuzzy.test_hostile_files import CORPUS, check_against_reference, random_rows

EXAMPLES = ("shower", "juggler", "slbb", "slcp", "slcp1", "slcpp1", "sltbu", "sltbu_fl", "mam21", "mam22")
EQUIVALENTS = sorted(p.name for p in CORPUS.glob("*.fis") if p.name.startswith(("matlab_", "sugeno_two")))


def example_path(name: str) -> Path:
    """``name``.fis under SMDS_MATLAB_EXAMPLES, preferring a copy under a folder "original";
    the test is skipped, saying why, when the variable is unset or its folder absent, and fails
    when the folder is there without the file."""
    folder = os.environ.get("SMDS_MATLAB_EXAMPLES")
    if not folder:
        pytest.skip("MathWorks' example files are not committed: set SMDS_MATLAB_EXAMPLES to fuzzylite's examples/")
    if not Path(folder).is_dir():
        pytest.skip(f"SMDS_MATLAB_EXAMPLES={folder} is not a folder")
    found = sorted(Path(folder).rglob(f"{name}.fis"), key=lambda p: "original" not in p.parts)
    assert found, f"{name}.fis not found under {folder}"
    return found[0]


@pytest.mark.parametrize("name", EXAMPLES)
def test_matlab_example_loads_and_agrees_with_the_reference(name):
    path = example_path(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # slcp1 labels an MF line twice, and is read as MATLAB reads it
        system = read_fis(path)
    check_against_reference(system, random_rows(system, 200, seed=len(name)))


@pytest.mark.parametrize("name", EQUIVALENTS)
def test_equivalents_survive_fis_and_json_round_trips(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = read_fis(CORPUS / name)
    rows = random_rows(system, 30)
    expected = system.evaluate(rows)
    again = fis_file.loads(fis_file.dumps(system))
    as_json = json_file.loads(json_file.dumps(system))
    assert again == system and as_json == system
    np.testing.assert_array_equal(as_json.evaluate(rows), expected)
