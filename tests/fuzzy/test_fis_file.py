"""MATLAB .fis files: a MATLAB-written file reads, write-then-read is the identity, errors name the line."""

import dataclasses
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from smds_cli.errors import FisFormatError
from smds_cli.fuzzy.fis_file import dumps, format_number, loads, read_fis, write_fis
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from tests.strategies import mamdani_systems

DATA = Path(__file__).resolve().parents[1] / "data"


def test_reads_a_matlab_file_with_comments_and_white_space():
    system = read_fis(DATA / "matlab_tipper.fis")
    assert system.name == "tipper" and system.type == "mamdani"
    assert [v.name for v in system.inputs] == ["service", "food"]
    assert system.inputs[1].terms[1] == Term("delicious", "trapmf", (7.0, 9.0, 10.0, 10.0))
    assert system.rules[0] == Rule((1, 1), (1,), 1.0, "or")
    assert system.rules[1] == Rule((2, 0), (2,), 1.0, "and")
    # MATLAB's tipper gives 15 for service 5 and food 5 (only "average" fires, symmetric).
    assert system.evaluate([[5.0, 5.0]])[0, 0] == pytest.approx(15.0)


def test_matlab_file_rewritten_keeps_its_meaning(tmp_path):
    original = read_fis(DATA / "matlab_tipper.fis")
    again = read_fis(write_fis(original, tmp_path / "again.fis"))
    assert again == original
    grid = np.array([[s, f] for s in np.linspace(0, 10, 11) for f in np.linspace(0, 10, 11)])
    np.testing.assert_array_equal(again.evaluate(grid), original.evaluate(grid))


def strip_extras(system: FuzzySystem) -> FuzzySystem:
    """What a .fis file can hold: no labels, units or sample count."""

    def plain(v: Variable) -> Variable:
        return Variable(v.name, v.range, tuple(Term(t.name, t.shape, t.params) for t in v.terms))

    return FuzzySystem(
        system.name,
        system.type,
        tuple(map(plain, system.inputs)),
        tuple(map(plain, system.outputs)),
        system.rules,
        and_method=system.and_method,
        or_method=system.or_method,
        implication=system.implication,
        aggregation=system.aggregation,
        defuzzification=system.defuzzification,
    )


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(mamdani_systems())
def test_write_then_read_is_the_identity(system):
    plain = strip_extras(system)
    assert loads(dumps(plain)) == plain


def test_paper_fis_equals_paper_json(paper_system):
    from smds_cli.datasets import dataset_path

    assert read_fis(dataset_path("paper", "smds.fis")) == strip_extras(paper_system)


def test_numbers_are_written_exactly():
    assert format_number(math.inf) == "Inf" and format_number(-math.inf) == "-Inf"
    assert format_number(300.0) == "300" and float(format_number(0.1 + 0.2)) == 0.1 + 0.2


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "[System]\nName='x'\nType='mamdani'\n[Input1]\nName='a'\nRange=[0 1]\nNumMFs=1\nMF1='lo':'trimf',[0 1]\n",
            "trimf takes 3 parameters",
        ),
        ("[System]\nName='x'\nType='mamdani'\n[Input1]\nName='a'\nRange=[0 1]\nMF1='lo':'wiggle',[0 1]\n", "wiggle"),
        ("[System]\nName='x'\nBogus=1\n", "line 3: unsupported key 'Bogus' in [System] (expected one of Name, Type"),
        ("Name='x'\n", "line 1: expected a section header"),
        ("[System]\nName='x'\n[Input1]\nName='a'\nRange=[0 one]\n", "line 5: expected a number, but got 'one'"),
        (
            "[System]\nName='x'\nType='mamdani'\n[Input1]\nName='a'\nRange=[0 1]\nMF1='lo':'trimf',[0 0 1]\n"
            "[Output1]\nName='y'\nRange=[0 1]\nMF1='lo':'trimf',[0 0 1]\n[Rules]\n1 1 (1) : 1\n1, 1 (1) : 3\n",
            "line 14: expected connective 1 (AND) or 2 (OR)",
        ),
        ("[System]\nName='x'\nType='fuzzy-type-2'\n", "unsupported system type"),
        ("[System]\nName='x'\n[Input2]\nName='a'\nRange=[0 1]\n", "numbered 1, 2, ..."),
        ("[System]\nName='x'\n[Weird]\n", "unsupported section [Weird]"),
    ],
)
def test_malformed_files_give_errors_naming_the_place(text, message):
    with pytest.raises(FisFormatError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        loads(text, "bad.fis")


def test_old_rule_layout_without_comma_reads():
    text = (
        "[System]\nName='x'\nType='mamdani'\n[Input1]\nName='a'\nRange=[0 1]\nMF1='lo':'trimf',[0 0 1]\n"
        "[Output1]\nName='y'\nRange=[0 1]\nMF1='lo':'trimf',[0 0 1]\n[Rules]\n1 1 0.5 1\n"
    )
    assert loads(text).rules == (Rule((1,), (1,), 0.5, "and"),)


def test_unreadable_file(tmp_path):
    with pytest.raises(FisFormatError, match="missing.fis: no such file"):
        read_fis(tmp_path / "missing.fis")


MINIMAL = (
    "[System]\nName='m'\nType='{type}'\nDefuzzMethod='{defuzz}'\n[Input1]\nName='x'\nRange={range}\n{input_mfs}\n"
    "[Output1]\nName='y'\nRange={out_range}\n{output_mfs}\n[Rules]\n{rules}\n"
)


def minimal(**fields) -> str:
    values = {
        "type": "mamdani",
        "defuzz": "centroid",
        "range": "[0 10]",
        "input_mfs": "MF1='lo':'trimf',[0 0 10]",
        "out_range": "[0 10]",
        "output_mfs": "MF1='lo':'trimf',[0 0 10]",
        "rules": "1, 1 (1) : 1",
    }
    return MINIMAL.format(**{**values, **fields})


def test_zero_padding_is_matlab_s_layout_and_is_dropped_silently():
    # MATLAB's shower.fis writes trimf [-10 0 10 0]: its older FIS matrix padded every parameter
    # list with zeros, and trimf.m reads the first three.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        system = loads(minimal(input_mfs="MF1='lo':'trimf',[0 0 10 0 0]"))
    assert system.inputs[0].terms[0].params == (0.0, 0.0, 10.0)


def test_matlab_expressions_sets_without_terms_and_repeated_names():
    text = minimal(
        type="sugeno",
        defuzz="wtaver",
        range="[-pi/4 pi/4]",
        input_mfs="NumMFs=0",
        out_range="[0 0]",
        output_mfs="MF1='k':'linear',[2 1]\nMF2='k':'constant',[3 0 0]",
        rules="0, 1 (1) : 1\n0, 2 (0.5) : 1",
    )
    system = loads(text)
    assert system.inputs[0].range == pytest.approx((-math.pi / 4, math.pi / 4)) and system.inputs[0].terms == ()
    assert [t.name for t in system.outputs[0].terms] == ["k", "k"]
    # both rules always fire (don't care); weights 1 and 0.5: (1 (2 x + 1) + 0.5 * 3) / 1.5
    assert system.evaluate([[0.5]])[0, 0] == pytest.approx((2.0 + 1.5) / 1.5)
    assert loads(dumps(system)) == system


def test_rule_lines_in_both_layouts_with_not_and_dont_care():
    text = minimal(input_mfs="MF1='lo':'trimf',[0 0 10]\nMF2='hi':'trimf',[0 10 10]", rules="-1, 1 (0.5) : 2\n0 1 1 1")
    assert loads(text).rules == (Rule((-1,), (1,), 0.5, "or"), Rule((0,), (1,), 1.0, "and"))


def test_a_written_file_refuses_names_it_cannot_hold(paper_system):
    changed = dataclasses.replace(paper_system.inputs[0], name="Ft's")
    object.__setattr__(paper_system, "inputs", (changed, *paper_system.inputs[1:]))
    try:
        with pytest.raises(FisFormatError, match="cannot write 'smds' as a .fis file: variable name \"Ft's\""):
            dumps(paper_system)
    finally:
        object.__setattr__(
            paper_system, "inputs", (dataclasses.replace(changed, name="Ft_s"), *paper_system.inputs[1:])
        )


def test_overlong_values_are_cut_in_messages():
    with pytest.raises(FisFormatError) as error:
        loads(minimal(rules="1, 1 (1) : 1" + " 1" * 400))
    assert len(str(error.value)) < 300
