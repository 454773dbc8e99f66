"""Bounds (issue 17): readers take time linear in a file's length, evaluation memory stays bounded
whatever the system and the batch (the rows go in passes; results do not depend on the cut), a
result past the stated limit is refused before it is allocated, and messages stay readable.

Each hostile case is made in code (the files would be megabytes), named by its test id, and
runs under a time budget (a hang guard, as in test_hostile_files.py, not a timing) or in a
process of its own with a memory limit.
"""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

from smds_cli import load_fis
from smds_cli.errors import MAX_MESSAGE_CHARS, FisFormatError, InputDataError, SmdsError, SystemDefinitionError
from smds_cli.fuzzy import fis_file, inference, json_file
from smds_cli.fuzzy.json_file import system_to_dict
from smds_cli.fuzzy.system import MAX_RULE_CELLS, MAX_SAMPLE_CELLS, FuzzySystem, Rule, Term, Variable
from tests.fuzzy.reference import evaluate_row
from tests.fuzzy.test_hostile_files import time_budget

BUDGET_S = 15  # the fixed readers take 1-2 s here; the quadratic ones took minutes


def long_parameter_line(megabytes: float) -> str:
    """A .fis file whose one MF line carries ``megabytes`` of zero padding after its trimf."""
    padding = " 0" * int(megabytes * 1e6 / 2)
    return (
        "[System]\nName='long'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=1\n"
        "[Input1]\nName='x'\nRange=[0 10]\nNumMFs=1\n"
        f"MF1='a':'trimf',[0 5 10{padding}]\n"
        "[Output1]\nName='y'\nRange=[0 10]\nNumMFs=1\nMF1='b':'trimf',[0 5 10]\n"
        "[Rules]\n1, 1 (1) : 1\n"
    )


def test_a_2_mb_parameter_line_is_read_in_linear_time():
    # The tokenizer copied the rest of the line per token: 2 MB took minutes.
    with time_budget(BUDGET_S):
        system = fis_file.loads(long_parameter_line(2.0), "long.fis")
    assert system.inputs[0].terms[0].params == (0.0, 5.0, 10.0)  # MATLAB reads the first three
    assert system.evaluate([[5.0]])[0, 0] == pytest.approx(evaluate_row(system, [5.0])[0])


def test_a_system_of_50000_inputs_is_validated_in_linear_time():
    # validate() counted each name in the list of all names: 50,000 inputs took minutes.
    term = (Term("a", "trimf", (0.0, 0.5, 1.0)),)
    inputs = tuple(Variable(f"x{i}", (0.0, 1.0), term) for i in range(50_000))
    output = Variable("y", (0.0, 1.0), term)
    with time_budget(BUDGET_S):
        system = FuzzySystem("wide", "mamdani", inputs, (output,), (Rule((1,) + (0,) * 49_999, (1,)),))
        with pytest.raises(
            SystemDefinitionError, match=r"but \['x0'\] appear more than once in \['x0', 'x1',"
        ) as error:
            FuzzySystem("twice", "mamdani", inputs + inputs[:1], (output,), ())
    assert len(system.inputs) == 50_000 and "(50,002 in all)" in str(error.value)


def test_a_json_rule_table_past_the_limit_is_refused_before_it_is_read():
    # Don't-care entries may be left out of a JSON rule, so a small file can ask for
    # rules x variables entries: 20,000 rules x 1,001 variables are 20 million.
    term = [{"name": "a", "shape": "trimf", "params": [0, 0.5, 1]}]
    doc = {
        "format": "smds-fis", "version": 1, "name": "wide", "type": "mamdani",
        "inputs": [{"name": f"x{i}", "range": [0, 1], "terms": term} for i in range(1000)],
        "outputs": [{"name": "y", "range": [0, 1], "terms": term}],
        "rules": [{"if": {"x0": "a"}, "then": {"y": "a"}}] * 20_000,
    }  # fmt: skip
    with time_budget(BUDGET_S), pytest.raises(FisFormatError, match="20,020,000 rule-table entries, more than the"):
        json_file.loads(json.dumps(doc), "wide.json")
    assert MAX_RULE_CELLS == 10_000_000


def grid_system(n_inputs: int, n_terms: int, **settings) -> FuzzySystem:
    """Every combination of ``n_terms`` triangles per input as an AND rule, five output sets."""
    centres = np.linspace(0, 10, n_terms)
    width = centres[1] - centres[0]
    terms = tuple(Term(f"t{j}", "trimf", (c - width, c, c + width)) for j, c in enumerate(centres))
    inputs = tuple(Variable(f"x{i}", (0.0, 10.0), terms) for i in range(n_inputs))
    out = Variable(
        "y", (0.0, 10.0), tuple(Term(f"o{j}", "trimf", (2.5 * j - 2.5, 2.5 * j, 2.5 * j + 2.5)) for j in range(5))
    )
    rules = tuple(
        Rule(tuple(k + 1 for k in combo), (sum(combo) % 5 + 1,))
        for combo in itertools.product(range(n_terms), repeat=n_inputs)
    )
    return FuzzySystem("grid", "mamdani", inputs, (out,), rules, **settings)


CUT_CASES = {
    "min-max centroid (the clipped centroid)": dict(),
    "bisector on 257 points": dict(defuzzification="bisector", points=257),
    "sum aggregation, mom": dict(aggregation="sum", defuzzification="mom"),
    "prod AND, lom": dict(and_method="prod", defuzzification="lom"),
}


@pytest.mark.parametrize("settings", CUT_CASES.values(), ids=CUT_CASES.keys())
def test_results_do_not_depend_on_how_the_rows_are_cut(monkeypatch, settings):
    # 3^5 = 243 rules on 500 rows in one pass, then in passes of 5 rows (firing input by input)
    # and aggregated blocks of a few cases: every value must be the same bit for bit.
    system = grid_system(5, 3, **settings)
    rows = np.random.default_rng(5).uniform(0, 10, (500, 5))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        monkeypatch.setattr(inference, "BATCH_VALUES", 1 << 40)
        whole = system.evaluate(rows)
        monkeypatch.setattr(inference, "BATCH_VALUES", 243 * 5)
        assert inference.rows_per_pass(system) == 5
        cut = system.evaluate(rows)
        detailed = system.evaluate_detailed(rows[:50])
    np.testing.assert_array_equal(cut, whole)
    np.testing.assert_array_equal(detailed.outputs, whole[:50])
    expected = [evaluate_row(system, row)[0] for row in rows[:4]]
    np.testing.assert_allclose(whole[:4, 0], expected, rtol=1e-12, atol=1e-12)


def test_a_result_past_the_limit_is_refused_before_it_is_allocated():
    system = grid_system(2, 250)  # 62,500 rules
    rows = np.full((1000, 2), 5.0)  # 62.5 million firing strengths to keep
    with pytest.raises(InputDataError, match="1,000 cases x 62,500 rules .* more than the 50,000,000 one call returns"):
        system.evaluate_detailed(rows)
    assert system.evaluate(rows).shape == (1000, 1)  # evaluate keeps none


def test_a_sample_table_past_the_limit_is_refused():
    # One implied set per rule (sum aggregation) x 100,000 points is a table of 729 x 100,000.
    with pytest.raises(SystemDefinitionError, match="729 implied output sets x 100,000 points .* use fewer points"):
        grid_system(6, 3, aggregation="sum", points=100_000)
    assert MAX_SAMPLE_CELLS == 20_000_000


EVALUATE_UNDER_LIMITS = """
import resource, sys, warnings
resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))  # 1 GB of address space
import numpy as np
from smds_cli.errors import SmdsError
from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable
from tests.fuzzy.test_bounds import grid_system
warnings.simplefilter("ignore")
case = sys.argv[1]
if case == "bisector on 100,000 points":  # the aggregated block alone was 2,000 x 100,000 x 8 bytes
    wide = tuple(Term(f"g{k}", "gaussmf", (4.0, 5.0 * k)) for k in range(3))  # every set reaches every sample
    x, y = Variable("x", (0.0, 10.0), wide), Variable("y", (0.0, 10.0), wide)
    rules = tuple(Rule((k,), (k,)) for k in (1, 2, 3))
    system = FuzzySystem("wide", "mamdani", (x,), (y,), rules, defuzzification="bisector", points=100_000)
    rows = np.random.default_rng(1).uniform(0, 10, (2000, 1))
elif case == "40 overlapping output sets on 100,000 points":  # the clipped centroid's tables: 3.3 GB
    sets = tuple(Term(f"g{k}", "gaussmf", (5.0, k / 4.0)) for k in range(40))
    x, y = Variable("x", (0.0, 10.0), sets), Variable("y", (0.0, 10.0), sets)
    rules = tuple(Rule((k,), (k,)) for k in range(1, 41))
    system = FuzzySystem("overlap", "mamdani", (x,), (y,), rules, points=100_000)
    rows = np.random.default_rng(1).uniform(0, 10, (50, 1))
else:  # 65,536 rules on 2,500 rows: the firing strengths alone were 1.3 GB
    system = grid_system(2, 256)
    rows = np.random.default_rng(1).uniform(0, 10, (2500, 2))
outputs = system.evaluate(rows)
alone = np.vstack([system.evaluate(row[None, :]) for row in rows[:3]])
print(np.isfinite(outputs).all(), np.allclose(alone, outputs[:3], rtol=1e-12, atol=1e-12))
"""


@pytest.mark.parametrize(
    "case", ["bisector on 100,000 points", "40 overlapping output sets on 100,000 points", "65,536 rules"]
)
def test_evaluation_memory_is_bounded(case):
    done = subprocess.run(
        [sys.executable, "-c", EVALUATE_UNDER_LIMITS, case], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0 and done.stdout.split() == ["True", "True"], done.stdout + done.stderr[-2000:]


def test_a_million_parameter_term_gives_a_readable_error():
    # The message listed every parameter: 15 MB on one line for 3 million, 5 MB for these.
    data = system_to_dict(load_fis("paper"))
    data["inputs"][0]["terms"][0]["params"] = list(range(1_000_000))
    with pytest.raises(FisFormatError) as error:
        json_file.loads(json.dumps(data), "big.json")
    message = str(error.value)
    assert len(message) <= MAX_MESSAGE_CHARS and "\n" not in message
    assert "trapmf takes 4 parameters, but got 1000000: [0.0, 1.0," in message and "(1,000,000 in all)" in message


def test_every_error_message_is_cut_to_a_readable_length():
    long = "x" * 5_000_000
    message = str(SmdsError(f"start {long} end"))
    assert len(message) <= MAX_MESSAGE_CHARS and message.startswith("start xx") and message.endswith("xx end")
    assert "5,000,010 characters in all" in message


def test_rules_naming_one_of_many_terms_are_read_written_and_described_in_linear_time():
    # Each rule literal looked its name up in a fresh list of the variable's terms (and the
    # writer and rule_text did the same): 10,000 terms x 10,000 rules took 35 s, now about 1 s.
    from smds_cli.fuzzy.describe import rules_table

    n = 10_000
    terms = [{"name": f"t{k}", "shape": "trimf", "params": [k - 1, k, k + 1]} for k in range(n)]
    doc = {
        "format": "smds-fis", "version": 1, "name": "many", "type": "mamdani",
        "inputs": [{"name": "x", "range": [0, n], "terms": terms}],
        "outputs": [{"name": "y", "range": [0, n], "terms": terms}],
        "rules": [{"if": {"x": f"t{k}"}, "then": {"y": f"not t{k}"}} for k in range(n)],
    }  # fmt: skip
    with time_budget(BUDGET_S):
        system = json_file.loads(json.dumps(doc), "many.json")
        again = json_file.loads(json_file.dumps(system), "again.json")
        table = rules_table(system)
    assert again == system and system.rules[-1].antecedent == (n,) and system.rules[-1].consequent == (-n,)
    assert table["text"].iloc[-1] == f"IF x is t{n - 1} THEN y is not t{n - 1} (1)"


def test_text_written_with_names_is_measured_before_it_is_made(monkeypatch):
    # 40,000 rules naming two 200-character variables and terms: about 38 million characters as
    # JSON or as rules in words, under the 50 million; with a limit of 1 million both are refused.
    from smds_cli.fuzzy import rule_words
    from smds_cli.fuzzy.describe import rules_table
    from smds_cli.fuzzy.rule_words import named_rules_chars

    terms = tuple(Term(f"{k:03d}" + "t" * 197, "trimf", (k - 1.0, k, k + 1.0)) for k in range(200))
    x, y = Variable("x" * 200, (0.0, 200.0), terms), Variable("y" * 200, (0.0, 200.0), terms)
    rules = tuple(Rule((k % 200 + 1,), (k % 199 + 1,)) for k in range(40_000))
    system = FuzzySystem("long", "mamdani", (x,), (y,), rules)
    size = named_rules_chars(system)
    assert 30e6 < size < rule_words.MAX_TEXT_CHARS
    assert len(json_file.dumps(system)) <= size  # the estimate is an upper bound
    monkeypatch.setattr(rule_words, "MAX_TEXT_CHARS", 1_000_000)
    with pytest.raises(FisFormatError, match="as smds JSON its rules would be about .* more than the 1,000,000"):
        json_file.dumps(system)
    with pytest.raises(SystemDefinitionError, match="its rules in words would be about"):
        rules_table(system)
    monkeypatch.setattr(fis_file, "MAX_TEXT_CHARS", 100_000)
    with pytest.raises(FisFormatError, match="as a .fis file it would be .* more than the 100,000 smds writes"):
        fis_file.dumps(system)
