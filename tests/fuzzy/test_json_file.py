"""smds JSON: names not indices, write-then-read identity, errors naming the key path."""

import json
import re

import pytest
from hypothesis import HealthCheck, given, settings

from smds_cli.errors import FisFormatError
from smds_cli.fuzzy.json_file import dumps, read_json, system_from_dict, system_to_dict, write_json
from tests.strategies import mamdani_systems


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(mamdani_systems())
def test_write_then_read_is_the_identity(system):
    assert system_from_dict(json.loads(dumps(system))) == system


def test_paper_json_is_readable_by_a_person(paper_system):
    data = system_to_dict(paper_system)
    assert data["format"] == "smds-fis" and data["version"] == 1
    assert data["inputs"][0]["terms"][4] == {
        "name": "VH",
        "shape": "trapmf",
        "params": [700, 900, "inf", "inf"],
        "label": "very heavy",
    }
    # "If Ft_s is MW and Fn_s is MH, then Sm_s is MM" (the paper's example rule)
    assert {"if": {"Ft_s": "MW", "Fn_s": "MH"}, "then": {"Sm_s": "MM"}, "connective": "and", "weight": 1} in data[
        "rules"
    ]


def test_not_and_dont_care_are_written_with_names(paper_system):
    from smds_cli.fuzzy.system import Rule

    data = system_to_dict(paper_system)
    data["rules"] = [{"if": {"Ft_s": "not L"}, "then": {"Sm_s": "L"}}]
    system = system_from_dict(data)
    assert system.rules == (Rule((-2, 0), (3,), 1.0, "and"),)
    assert system_to_dict(system)["rules"][0]["if"] == {"Ft_s": "not L"}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d.update(format="other"), "format"),
        (lambda d: d.update(version=99), "expected version 1, but got 99"),
        (
            lambda d: d["inputs"][0]["terms"][0].update(params=[0, "x", 1, 2]),
            r"inputs\[0\].*params\[1\]: expected a number",
        ),
        (lambda d: d["rules"][0]["if"].update(Ft_s="HEAVY"), "but got 'HEAVY' \\('Ft_s' has VL, L, MW, H, VH\\)"),
        (lambda d: d["rules"][0]["if"].update(Grip="L"), "no variable 'Grip'"),
        (lambda d: d.update(defuzzification="median"), "defuzzification must be one of"),
        (lambda d: d["inputs"][0].pop("range"), "missing key 'range'"),
    ],
)
def test_bad_documents_are_errors_naming_where(paper_system, change, message):
    data = system_to_dict(paper_system)
    change(data)
    with pytest.raises(FisFormatError, match=message):
        system_from_dict(data, "bad.json")


def test_invalid_json_names_the_line(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{\n  "format": "smds-fis",\n  oops\n}\n')
    with pytest.raises(FisFormatError, match="line 3: invalid JSON"):
        read_json(path)


def test_write_is_atomic_and_round_trips(tmp_path, paper_system):
    path = write_json(paper_system, tmp_path / "smds.json")
    assert read_json(path) == paper_system
    assert [p.name for p in tmp_path.iterdir()] == ["smds.json"]


def test_repeated_term_names_are_written_by_index_and_read_back():
    from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

    x = Variable("x", (0, 1), (Term("lo", "trimf", (0, 0, 1)), Term("lo", "trimf", (0, 1, 1))))
    y = Variable("y", (0, 1), (Term("not a", "trimf", (0, 0, 1)), Term("a", "trimf", (0, 1, 1))))
    rules = (Rule((1,), (1,)), Rule((2,), (-2,)), Rule((-2,), (2,)))
    system = FuzzySystem("dup", "mamdani", (x,), (y,), rules)
    data = system_to_dict(system)
    # "lo" is ambiguous after the first; a term called "not a" is named as it is, NOT a by name.
    assert [r["if"]["x"] for r in data["rules"]] == ["lo", 2, -2]
    assert [r["then"]["y"] for r in data["rules"]] == ["not a", -2, "a"]
    assert system_from_dict(json.loads(dumps(system))) == system


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"format": "smds-fis", "version": 1, "points": NaN}', "got NaN (JSON has no NaN or Infinity)"),
        ('{"format": "smds-fis", "version": 1, "inputs": ' + "[" * 3000 + "]" * 3000 + "}", "nested too deeply"),
        ('{"format": "smds-fis", "version": 1, "inputs": [' + "1" * 5000 + "]}", "invalid JSON (Exceeds the limit"),
        ('{"format": "smds-fis", "version": true}', "expected version 1, but got True"),
    ],
)
def test_hostile_json_is_one_error_line(text, message):
    from smds_cli.fuzzy.json_file import loads

    with pytest.raises(FisFormatError, match="^bad.json: .*" + re.escape(message)):
        loads(text, "bad.json")


@pytest.mark.parametrize("points", [1, 100_001, 10**7, 2**62])
def test_points_out_of_bounds_are_refused_before_anything_is_sampled(paper_system, points):
    data = system_to_dict(paper_system)
    data["points"] = points
    with pytest.raises(FisFormatError, match=f"points: expected 2 to 100,000 samples, but got {points}"):
        system_from_dict(data, "bad.json")


def test_numbers_must_be_finite_and_fit_a_double(paper_system):
    data = system_to_dict(paper_system)
    data["outputs"][0]["range"] = [0, 1e400]
    with pytest.raises(
        FisFormatError, match=r'outputs\[0\].range: expected a finite number \(write infinity as "inf"\)'
    ):
        system_from_dict(data, "bad.json")
    data["outputs"][0]["range"] = [0, 10**400]
    with pytest.raises(FisFormatError, match="expected a number within"):
        system_from_dict(data, "bad.json")


def _paper_text(paper_system, old: str, new: str) -> str:
    """The paper's SMDS as the writer writes it, with one piece of text replaced."""
    text = dumps(paper_system)
    assert old in text
    return text.replace(old, new, 1)


REPEATED = "repeated key ({}); expected each key once"
UNKNOWN = "unknown key; expected one of "
SYSTEM_KEYS_TEXT = (
    "format, version, name, type, description, and_method, or_method, implication, aggregation, defuzzification, "
    "points, inputs, outputs, rules"
)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('"points": 101,', '"points": 101, "points": 7,', "points: " + REPEATED.format("101, then 7")),
        ('"Ft_s": "VL",', '"Ft_s": "VL", "Ft_s": "L",', "rules[0].if.Ft_s: " + REPEATED.format("'VL', then 'L'")),
        ('"unit": "gf"', '"unit": "gf", "unit": "N"', "inputs[0].unit: " + REPEATED.format("'gf', then 'N'")),
        (
            '"defuzzification": "centroid"',
            '"defuzzificaton": "bisector"',
            "defuzzificaton: " + UNKNOWN + SYSTEM_KEYS_TEXT,
        ),
        ('"weight": 1', '"weigth": 0.1', "rules[0].weigth: " + UNKNOWN + "if, then, connective, weight"),
        ('"unit": "gf"', '"units": "gf"', "inputs[0].units: " + UNKNOWN + "name, unit, range, terms"),
        (
            '"label": "very light"',
            '"lable": "x"',
            "inputs[0].terms[0].lable: " + UNKNOWN + "name, label, shape, params",
        ),
        ('"points": 101,', '"points": 101, "a\\nb": 1,', "'a\\nb': " + UNKNOWN + SYSTEM_KEYS_TEXT),
    ],
)
def test_repeated_and_unknown_keys_are_errors_naming_the_path(paper_system, old, new, message):
    # Before: the later "points" (7) won, and a misspelt key was ignored (centroid, weight 1).
    from smds_cli.fuzzy.json_file import loads

    with pytest.raises(FisFormatError) as raised:
        loads(_paper_text(paper_system, old, new), "bad.json")
    assert str(raised.value) == f"bad.json: {message}"


def test_every_key_the_writer_emits_is_read(paper_system):
    from smds_cli.fuzzy.json_file import RULE_KEYS, SYSTEM_KEYS, TERM_KEYS, VARIABLE_KEYS

    data = system_to_dict(paper_system)  # the paper's SMDS has units, labels and a description
    assert set(data) == set(SYSTEM_KEYS)
    assert {k for v in data["inputs"] + data["outputs"] for k in v} == set(VARIABLE_KEYS)
    assert {k for v in data["inputs"] for t in v["terms"] for k in t} == set(TERM_KEYS)
    assert {k for r in data["rules"] for k in r} == set(RULE_KEYS)


@pytest.mark.parametrize(("written", "points"), [("1e5", 100_000), ("2.0", 2), ("101.0", 101), ("1E2", 100)])
def test_points_may_be_any_json_number_with_a_whole_value(paper_system, written, points):
    from smds_cli.fuzzy.json_file import loads

    assert loads(_paper_text(paper_system, '"points": 101', f'"points": {written}'), "p.json").points == points


@pytest.mark.parametrize(
    ("written", "message"),
    [
        ("101.5", "bad.json: points: expected a whole number, but got 101.5"),
        ('"101"', "bad.json: points: expected a whole number, but got '101'"),
        ("true", "bad.json: points: expected a whole number, but got True"),
        ("2e5", "bad.json: points: expected 2 to 100,000 samples, but got 200000"),
        ("1e300", "bad.json: points: expected 2 to 100,000 samples, but got 1e+300"),
        ("1e400", "bad.json: points: expected a whole number, but got inf"),
    ],
)
def test_points_that_are_not_a_whole_number_in_range(paper_system, written, message):
    from smds_cli.fuzzy.json_file import loads

    with pytest.raises(FisFormatError) as raised:
        loads(_paper_text(paper_system, '"points": 101', f'"points": {written}'), "bad.json")
    assert str(raised.value) == message


def test_a_term_index_may_be_a_whole_float_as_points_may(paper_system):
    data = system_to_dict(paper_system)
    data["rules"][0]["if"] = {"Ft_s": 2.0, "Fn_s": -3.0}
    assert system_from_dict(data).rules[0].antecedent == (2, -3)
    data["rules"][0]["if"] = {"Ft_s": 2.5}
    with pytest.raises(FisFormatError, match=r"rules\[0\].if.Ft_s: expected a term name, .* but got 2.5"):
        system_from_dict(data, "bad.json")
