"""The written .fis of the default design, read without smds and evaluated by pyfuzzylite and
scikit-fuzzy with their documented defuzzifier settings, agrees with smds on the 61 x 61 grid
(issue 20: within 1 gf; it agrees far closer), and so does its Sugeno form in pyfuzzylite.
Where the engines' semantics differ: fuzzylite integrates by the midpoint rule (100 samples) and
treats activation degrees within its tolerance (1e-5) as 0, which moves two of the 3,721 cases
by under 0.001 gf; scikit-fuzzy integrates the piecewise-linear set through MATLAB's 101
samples, exact here because every corner of the designed sets is a sample."""

import numpy as np
import pytest

from smds_cli.datasets import dataset_path
from smds_cli.design.monotone import input_grid
from smds_cli.design.sets import DesignSettings, design_sets, training_points
from smds_cli.design.validation import design_with
from smds_cli.fuzzy import fis_file
from smds_cli.trials.human_table import read_human_table
from tests.design.peer_engines import fuzzylite_evaluator, read_plain_fis, skfuzzy_evaluator

CHUNKS = 4  # pyfuzzylite takes one case per call (a few ms each): the grid in four parts


@pytest.fixture(scope="module")
def designed():
    # The default build from the paper's table (its smoothing, 0.5, chosen by leave-one-out).
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    (system,) = design_with(points, design_sets(points, DesignSettings()), (0.5,))
    _, cases = input_grid(system, 61)
    return system, read_plain_fis(fis_file.dumps(system)), cases


def test_the_plain_reader_reads_what_smds_wrote(designed):
    system, plain, _ = designed
    assert plain.methods["AndMethod"] == "prod" and plain.methods["AggMethod"] == "sum"
    assert [t[0] for t in plain.output.terms] == [t.name for t in system.outputs[0].terms]
    assert len(plain.rules) == len(system.rules)
    assert [r[2] for r in plain.rules] == [r.weight for r in system.rules]


def test_scikit_fuzzy_agrees(designed):
    system, plain, cases = designed
    difference = np.abs(skfuzzy_evaluator(plain)(cases) - system.evaluate(cases)[:, 0])
    assert difference.max() < 1e-9


@pytest.mark.parametrize("part", range(CHUNKS))
def test_pyfuzzylite_agrees(designed, part):
    system, plain, cases = designed
    chunk = np.array_split(cases, CHUNKS)[part]
    difference = np.abs(fuzzylite_evaluator(plain)(chunk) - system.evaluate(chunk)[:, 0])
    assert difference.max() < 1e-3  # 1e-13 but where fuzzylite drops a rule below 1e-5


def test_pyfuzzylite_agrees_on_the_sugeno_form():
    # --type sugeno: the same rules with the sets' centres as constants (wtaver). fuzzylite's
    # WeightedAverage has no samples: exact to rounding, but where fuzzylite treats an activation
    # under its tolerance (1e-5) as 0, as in the Mamdani form (0.00094 gf when written).
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    (sugeno,) = design_with(points, design_sets(points, DesignSettings()), (0.5,), "sugeno")
    plain = read_plain_fis(fis_file.dumps(sugeno))
    assert plain.methods["Type"] == "sugeno" and plain.output.terms[0][1] == "constant"
    _, cases = input_grid(sugeno, 61)
    difference = np.abs(fuzzylite_evaluator(plain)(cases) - sugeno.evaluate(cases)[:, 0])
    assert difference.max() < 1e-3 and (difference > 1e-9).sum() <= 2
