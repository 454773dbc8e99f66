"""The C export compiled and run (skipped, with the reason shown, where no compiler is found):
warning-free under -Wall -Wextra -std=c99, equal to the engine on 100,000 inputs inside the
ranges and at their edges (1e-9 relative in double, 1e-4 of the output range in float, the
stated bound for a lookup table) for the paper's SMDS, a designed one and its Sugeno form;
random systems of every membership function and operator; the status flags; both files or
neither."""

import warnings

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from smds_cli.datasets import dataset_path
from smds_cli.design.sets import DesignSettings, design_sets, training_points
from smds_cli.design.validation import design_with
from smds_cli.errors import NoRuleFiredWarning, OutputError, SystemDefinitionError
from smds_cli.fuzzy.c_source import CType
from smds_cli.fuzzy.export import export_system
from smds_cli.fuzzy.lookup_table import build_lookup_table
from smds_cli.fuzzy.system import DEFUZZIFICATION, METHODS, FuzzySystem, Rule, Term, Variable
from smds_cli.trials.human_table import read_human_table
from tests.fuzzy.c_harness import compile_export, outside_inputs, random_inputs
from tests.fuzzy.random_systems import odd_systems, random_system

CASES = 100_000
RANDOM_SEEDS = range(12)


@pytest.fixture(scope="module")
def systems(paper_system):
    """The paper's SMDS, the default design from its human table and that design's Sugeno form."""
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    sets = design_sets(points, DesignSettings())
    (designed,) = design_with(points, sets, (0.5,))
    (sugeno,) = design_with(points, sets, (0.5,), "sugeno")
    return {"paper": paper_system, "designed": designed, "sugeno": sugeno}


def width(system: FuzzySystem) -> np.ndarray:
    return np.array([v.range[1] - v.range[0] for v in system.outputs])


@pytest.mark.parametrize("name", ["paper", "designed", "sugeno"])
@pytest.mark.parametrize("real", ["double", "float"])
def test_the_export_computes_what_the_engine_computes(tmp_path, systems, name, real):
    system = systems[name]
    compiled = compile_export(tmp_path, system, real=real)
    assert compiled.warnings == ""
    inputs = random_inputs(system, CASES)
    outputs, status = compiled.run(inputs, len(system.outputs))
    expected = system.evaluate(inputs)
    if real == "double":  # the engine (MATLAB's evalfis semantics) is the truth, to 1e-9
        np.testing.assert_allclose(outputs, expected, rtol=1e-9, atol=0)
    else:
        assert (np.abs(outputs - expected) <= 1e-4 * width(system)).all()
    assert (status == 0).all()


@pytest.mark.parametrize("name", ["paper", "designed", "sugeno"])
def test_a_lookup_table_holds_its_stated_bound(tmp_path, systems, name):
    system = systems[name]
    compiled = compile_export(tmp_path, system, kind="lut", max_error=2.0)
    table = compiled.export.table
    assert table.bound == (2.0,) and table.measured[0] <= table.bound[0] / 2
    inputs = random_inputs(system, CASES, seed=1)
    outputs, status = compiled.run(inputs, 1)
    assert np.abs(outputs - system.evaluate(inputs)).max() <= 2.0 and (status == 0).all()


def test_the_designed_system_is_its_own_table(systems):
    # The designed output is the bilinear interpolation of its table (smds_cli.design.monotone):
    # the lookup table's first grid, the range's ends and the sets' corners (the paper's Ft_s
    # points; Fn_s's from the clustering), already holds it. Truth: scipy's bilinear
    # interpolation of the table's node values against the engine on random inputs.
    system = systems["designed"]
    table = build_lookup_table(system, 0.01)
    assert table.axes[0].tolist() == [0.0, 100.0, 300.0, 500.0, 700.0, 900.0] and table.axes[1].size == 8
    x = np.random.default_rng(2).uniform((0.0, 0.0), (900.0, 2800.0), (10_000, 2))
    bilinear = RegularGridInterpolator(table.axes, table.values[..., 0])(x)
    assert np.abs(bilinear - system.evaluate(x)[:, 0]).max() < 1e-9 and table.measured[0] < 1e-9


@pytest.mark.parametrize("seed", RANDOM_SEEDS)
def test_random_systems_of_every_shape_and_operator(tmp_path, seed):
    # Random systems drawing on every membership function, AND/OR method, NOT, don't care,
    # rule weights, implication, aggregation and defuzzification, Mamdani and Sugeno (linear
    # outputs, wtaver and wtsum), one to three inputs and outputs (tests/fuzzy/random_systems.py).
    system = random_system(np.random.default_rng(seed))
    compiled = compile_export(tmp_path, system)
    assert compiled.warnings == ""
    inputs = random_inputs(system, 3000, seed)
    outputs, status = compiled.run(inputs, len(system.outputs))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NoRuleFiredWarning)  # some random systems leave gaps
        detail = system.evaluate_detailed(inputs)
    np.testing.assert_allclose(outputs, detail.outputs, rtol=1e-9, atol=1e-12 * width(system).max())
    np.testing.assert_array_equal(status & 2 > 0, detail.no_rule_fired.any(axis=1))


ODD = odd_systems()


def test_the_systems_checked_draw_on_every_shape_and_method():
    # "Every membership function and operator" is what the export claims to cover: the random
    # and odd systems below must hold each at least once (seeds 0-11 alone had no wtsum, no som).
    systems = [random_system(np.random.default_rng(seed)) for seed in RANDOM_SEEDS] + list(ODD.values())
    shapes = {t.shape for s in systems for v in s.inputs + s.outputs for t in v.terms}
    assert shapes >= {"trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf"}
    assert shapes >= {"smf", "zmf", "pimf", "constant", "linear"}
    for attribute, allowed in METHODS.items():
        assert {getattr(s, attribute) for s in systems if s.type == "mamdani"} == set(allowed), attribute
    for kind, allowed in DEFUZZIFICATION.items():
        assert {s.defuzzification for s in systems if s.type == kind} == set(allowed), kind
    rules = [r for s in systems for r in s.rules]
    assert {r.connective for r in rules} == {"and", "or"} and any(r.weight < 1 for r in rules)
    assert any(i < 0 for r in rules for i in r.antecedent) and any(i == 0 for r in rules for i in r.antecedent)


@pytest.mark.parametrize("sanitize", [False, True], ids=["O2", "sanitizers"])
@pytest.mark.parametrize("name", list(ODD), ids=list(ODD))
def test_odd_systems_compile_clean_and_compute_what_the_engine_computes(tmp_path, name, sanitize):
    # Truth: the engine (MATLAB's evalfis semantics) on the finite rows, with its own flags:
    # out of range (1) where an input is outside its range, no rule fired (2) where an output
    # is the middle of its range; NaN outputs and 4 alone for a NaN, infinite or (float-less)
    # 1e300 input is what the header promises. Under AddressSanitizer and UBSan any read past
    # a table or undefined arithmetic stops the program (subprocess.run(check=True) fails).
    system = ODD[name]
    compiled = compile_export(tmp_path, system, sanitize=sanitize)
    assert compiled.warnings == ""
    inputs = np.vstack([random_inputs(system, 4000, 7), outside_inputs(system)])
    outputs, status = compiled.run(inputs, len(system.outputs))
    finite = np.isfinite(inputs).all(axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        detail = system.evaluate_detailed(inputs[finite])
    np.testing.assert_allclose(outputs[finite], detail.outputs, rtol=1e-9, atol=1e-12 * width(system).max())
    expected = detail.out_of_range.any(axis=1) * 1 + detail.no_rule_fired.any(axis=1) * 2
    np.testing.assert_array_equal(status[finite], expected)
    assert np.isnan(outputs[~finite]).all() and (status[~finite] == 4).all()


def one_input_system():
    x = Variable("x", (0.0, 10.0), (Term("low", "trapmf", (-np.inf, -np.inf, 1.0, 5.0)),))
    y = Variable("y", (0.0, 8.0), (Term("a", "trimf", (0.0, 2.0, 4.0)),))
    return FuzzySystem("one", "mamdani", (x,), (y,), (Rule((1,), (1,)),))


def test_the_status_flags(tmp_path):
    # By hand: at x = 2 the rule fires at 0.75 and the clipped set, symmetric about 2 on samples
    # 0.08 apart (2 is the 25th), has its centroid at 2; at x = 7 nothing fires (the middle of
    # [0, 8], 4, and SMDS_NO_RULE_FIRED = 2); at x = -1
    # the input is out of range (1) and evaluated as it is; NaN gives NaN and SMDS_NOT_FINITE (4).
    compiled = compile_export(tmp_path, one_input_system())
    outputs, status = compiled.run(np.array([[2.0], [7.0], [-1.0], [np.nan]]), 1)
    assert outputs[:3, 0].tolist() == pytest.approx([2.0, 4.0, 2.0], abs=1e-12) and np.isnan(outputs[3, 0])
    assert status.tolist() == [0, 2, 1, 4]
    # A lookup table takes an input outside the range at its nearest end and flags it. This
    # system's output jumps at x = 5 (from 2 to the middle, 4): no table holds that.
    with pytest.raises(SystemDefinitionError, match=r"the output jumps near x = 5 \(by "):
        export_system(one_input_system(), tmp_path / "jump.c", "lut", max_error=1.0)
    smooth = one_input_system()
    low = Term("low", "trapmf", (-np.inf, -np.inf, 1.0, 15.0))  # fires everywhere on [0, 10]: no jump
    smooth = FuzzySystem("one", "mamdani", (Variable("x", (0.0, 10.0), (low,)),), smooth.outputs, smooth.rules)
    (tmp_path / "lut").mkdir()
    table = compile_export(tmp_path / "lut", smooth, kind="lut")
    outputs, status = table.run(np.array([[-1.0], [11.0], [7.0]]), 1)
    expected = smooth.evaluate(np.array([[0.0], [10.0], [7.0]]))[:, 0]
    assert np.abs(outputs[:, 0] - expected).max() <= table.export.table.bound[0] and status.tolist() == [1, 1, 0]


def test_both_files_or_neither_and_one_line_errors(tmp_path):
    with pytest.raises(OutputError, match=r"^\S*s.txt: expected a .c file name") as refused:
        export_system(one_input_system(), tmp_path / "s.txt")
    assert "--" not in str(refused.value)  # the library's words: the CLI names its option
    with pytest.raises(OutputError, match="cannot hold quotes, backslashes or control characters"):
        export_system(one_input_system(), tmp_path / 'a"b.c')  # '#include "a"b.h"' would not compile
    (tmp_path / "s.h").mkdir()
    with pytest.raises(OutputError, match="expected a file name for the output, but it is a folder"):
        export_system(one_input_system(), tmp_path / "s.c")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.h"]
    data = tmp_path / "data"  # an input folder (the CLI protects the shipped data so)
    data.mkdir()
    with pytest.raises(OutputError, match=r"data/sub: is the input folder .* or inside it"):
        export_system(one_input_system(), data / "sub" / "new.c", protected=[data])
    assert list(data.iterdir()) == []
    with pytest.raises(SystemDefinitionError, match="applies to a lookup table"):
        export_system(one_input_system(), tmp_path / "t.c", max_error=1.0)
    with pytest.raises(SystemDefinitionError, match="past float's range"):
        CType("float").number(1e300, "input 'x' set")
