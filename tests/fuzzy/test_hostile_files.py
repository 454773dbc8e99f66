"""Hostile and odd system files: the regression corpus replayed, and random mutations of valid
files, never end in anything but one line of the project's error family (or a correct result).

The corpus is ``tests/data/fis_corpus/`` (its README says what each file exercises). Each case
runs under a 5 s alarm, so a hang fails the test instead of stalling the suite.
"""

from __future__ import annotations

import contextlib
import dataclasses
import random
import signal
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smds_cli import load_fis
from smds_cli.errors import SmdsError
from smds_cli.fuzzy import fis_file, json_file
from smds_cli.fuzzy.fis_sections import FisFileWarning
from smds_cli.fuzzy.system import FuzzySystem, Term, Variable
from tests.fuzzy import mutations
from tests.fuzzy.mutations import exercise, mutate_json_text, mutate_text
from tests.fuzzy.reference import evaluate_row

CORPUS = Path(__file__).resolve().parents[1] / "data" / "fis_corpus"
TIPPER = Path(__file__).resolve().parents[1] / "data" / "matlab_tipper.fis"
BUDGET_S = 5


@dataclass(frozen=True)
class Case:
    """What a corpus file must give: a load error, warnings, outputs, or an evaluation error."""

    error: str = ""  # part of the one-line load error
    warning: str = ""  # part of a FisFileWarning raised on loading
    rows: tuple[tuple[float, ...], ...] = ()  # inputs with hand-worked outputs ...
    expected: tuple[tuple[float, ...], ...] = ()  # ... these
    reference: bool = False  # outputs at random inputs equal tests/fuzzy/reference.py
    evaluation_error: str = ""  # part of the error evaluating ``rows``


CASES = {
    "section_input_twice.fis": Case(error="line 20: [Input1] used twice (first at line 13)"),
    "section_system_twice.fis": Case(error="line 27: [System] used twice (first at line 1)"),
    "section_rules_twice.fis": Case(error="line 31: [Rules] used twice (first at line 27)"),
    "nummfs_inf.fis": Case(error="line 16: expected NumMFs to be a whole number 0 or more, but got 'inf'"),
    "nummfs_nan.fis": Case(error="line 23: expected NumMFs to be a whole number 0 or more, but got 'nan'"),
    "old_rule_connective_inf.fis": Case(error="line 29: expected connective 1 (AND) or 2 (OR), but got inf"),
    "rules_cut_short.fis": Case(error="line 6: NumRules=3, but [Rules] lists 2 rule(s) (is the file cut short?)"),
    "no_rules_section.fis": Case(error="line 6: NumRules=2, but [Rules] lists 0 rule(s)"),
    "mf_lines_cut_short.fis": Case(error="[Input1]: NumMFs=3 (line 16), but only 2 MF line(s) follow"),
    "numinputs_mismatch.fis": Case(error="line 4: NumInputs=2, but the file has 1 [InputN] section(s) ([Input1])"),
    "range_not_finite.fis": Case(
        error="input 'x' needs a finite range [low, high] with low < high, but got [0.0, inf]"
    ),
    "parameter_nan.fis": Case(error="term 'lo': trimf parameters must be numbers, but got NaN"),
    "parameter_huge.fis": Case(error="trapmf parameters must lie within +-1e+300"),
    "rule_weight_inf.fis": Case(error="line 29: expected a finite weight in [0, 1], but got inf"),
    "rule_index_fraction.fis": Case(error="line 29: term indices must be whole numbers, but got '1.5, 2 (1) : 1'"),
    "unknown_name_in_range.fis": Case(error="line 15: expected a number, but got 'e' (known names: pi, Inf, NaN)"),
    "not_utf8.fis": Case(error="line 2: not UTF-8 text (byte 0xe9)"),
    "integer_past_1e308.json": Case(error="params[0]: expected a number within +-1.8e308, but got a 401-digit integer"),
    "points_ten_million.json": Case(error="points: expected 2 to 100,000 samples, but got 10000000"),
    "points_2_to_the_62.json": Case(error="points: expected 2 to 100,000 samples, but got 4611686018427387904"),
    "points_1e400.json": Case(error="points: expected a whole number, but got inf"),
    "nan_literal.json": Case(error="got NaN (JSON has no NaN or Infinity)"),
    "deep_nesting.json": Case(error="invalid JSON (nested too deeply)"),
    "name_with_quote.json": Case(error='input name "Ft\'s" must not contain quotes or control characters'),
    # Issue 17: a name is repeated wherever a rule uses it, so a 100,000-character name in a
    # .fis of 30,000 rules made 3 GB of JSON; names are at most 200 characters.
    "name_of_300_characters.json": Case(error="input name must be at most 200 characters, but has 300: 'xxxx"),
    "name_with_newline.json": Case(error="term 1 name 'lo\\n[Rules]' must not contain quotes or control characters"),
    "system_key_twice.fis": Case(
        warning="line 8: AndMethod is set again in [System] (first at line 7)", reference=True
    ),
    "extra_rule_lines.fis": Case(
        warning="line 6: NumRules=1, but [Rules] lists 2 rule(s); all are read", reference=True
    ),
    "extra_mf_lines.fis": Case(
        warning="NumMFs=1 (line 16), but 2 MF lines follow; the rest are ignored", reference=True
    ),
    "nonzero_padding.fis": Case(warning="trimf takes 3 parameters; the rest, [3.0], are ignored", reference=True),
    # Issue 17: the warning listed all 5,000 ignored values; the error all 2,000 parameters.
    "nonzero_padding_5000.fis": Case(warning="the rest, [3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, ... (5,000 in all)]"),
    "term_with_2000_parameters.json": Case(error="trapmf takes 4 parameters, but got 2000: [0.0, 1.0, 2.0, 3.0, 4.0, "),
    "matlab_mf_labels_out_of_order.fis": Case(warning="labels its MF lines [1, 2, 2]", reference=True),
    "matlab_zero_padding.fis": Case(reference=True),
    "matlab_nummfs0_pi_ranges.fis": Case(reference=True),
    "matlab_duplicate_names_range_zero.fis": Case(reference=True),
    "duplicate_term_names_by_index.json": Case(reference=True),
    "ten_inputs_nine_gaussmf.fis": Case(reference=True),
    # Hand-worked (the file's comment): at x = 4, lo = 0.6 and hi = 0.4 and every output is
    # divided by their sum, 1; at x = 0 only lo fires, so y2 is 0 / 1 = 0, not "no rule fired".
    "sugeno_two_outputs_zero_consequent.fis": Case(rows=((4.0,), (0.0,)), expected=((6.0, 8.0), (10.0, 0.0))),
    # sigma 1e200: the set is exp(-(x - 5)^2 / 2e400) = 1 on [0, 10], so "mid" [10 15 20] fires
    # fully and its sampled centroid is its centre, 15, by symmetry.
    "gaussmf_sigma_1e200.json": Case(rows=((0.0,), (10.0,)), expected=((15.0,), (15.0,))),
    # sigma 1e-320: "good" is 1 at service 5 and 0 elsewhere; at (5, 5) cheap and generous fire
    # equally (poor(5) = excellent(5)), so the tip is 15 by symmetry, alone and in a batch.
    "gaussmf_sigma_1e-320.json": Case(rows=((5.0, 5.0), (5.0, 5.0)), expected=((15.0,), (15.0,)), reference=True),
    "sugeno_overflow.json": Case(rows=((1e10,),), evaluation_error="output 'y' in row 1 is not a finite number"),
}


@contextlib.contextmanager
def time_budget(seconds: int):
    """Fail, rather than hang, past ``seconds`` of this process's CPU time (not wall time: a
    loaded machine must not fail a linear reader, only a quadratic one or a hang may)."""

    def expire(signum, frame):
        raise TimeoutError(f"over the {seconds} s CPU budget")

    previous = signal.signal(signal.SIGPROF, expire)
    signal.setitimer(signal.ITIMER_PROF, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, previous)


def random_rows(system: FuzzySystem, n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(v.range[0], v.range[1], n) for v in system.inputs])


def reference_system(system: FuzzySystem) -> FuzzySystem:
    """The system for the reference evaluator: a Gaussian of sigma below 1e-150 (1 at its
    centre, 0 elsewhere in floating point) as the equal trimf [c c c], which plain Python can
    evaluate without dividing by 2 sigma^2 = 0."""

    def plain(variable: Variable) -> Variable:
        terms = tuple(
            Term(t.name, "trimf", (t.params[1],) * 3) if t.shape == "gaussmf" and abs(t.params[0]) < 1e-150 else t
            for t in variable.terms
        )
        return Variable(variable.name, variable.range, terms)

    return dataclasses.replace(system, inputs=tuple(map(plain, system.inputs)))


def test_every_corpus_file_has_a_case():
    files = sorted(p.name for p in CORPUS.iterdir() if p.suffix in (".fis", ".json"))
    assert files == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_corpus_case(name):
    case = CASES[name]
    with time_budget(BUDGET_S), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            system = load_fis(CORPUS / name)
            problem = None
        except SmdsError as error:
            problem = str(error)
        if case.warning:
            messages = [str(w.message) for w in caught if issubclass(w.category, FisFileWarning)]
            assert any(case.warning in m for m in messages), messages
            assert all(len(m) <= 1000 for m in messages), [len(m) for m in messages]
        if case.error:
            assert problem is not None and "\n" not in problem and case.error in problem, problem
            assert len(problem) <= 1000, len(problem)
            assert problem.startswith(str(CORPUS / name))
            return
        assert problem is None, problem
        rows = np.array(case.rows, dtype=float).reshape(-1, len(system.inputs))
        if case.evaluation_error:
            with pytest.raises(SmdsError, match=case.evaluation_error):
                system.evaluate(rows)
            with pytest.raises(SmdsError, match=case.evaluation_error):
                system.evaluate(rows[:1])
            return
        if case.expected:
            batch = system.evaluate(rows)
            alone = np.vstack([system.evaluate(row[None, :]) for row in rows])
            np.testing.assert_allclose(batch, case.expected, atol=1e-9)
            np.testing.assert_allclose(alone, batch, rtol=1e-12, atol=1e-12)
        if case.reference:
            check_against_reference(system, random_rows(system, 20))


def check_against_reference(system: FuzzySystem, rows: np.ndarray, tolerance: float = 1e-9) -> None:
    """Batch and one-row outputs equal the plain reference evaluator's."""
    plain = reference_system(system)
    expected = np.array([evaluate_row(plain, row) for row in rows])
    batch = system.evaluate(rows)
    np.testing.assert_allclose(batch, expected, rtol=tolerance, atol=tolerance)
    alone = np.vstack([system.evaluate(row[None, :]) for row in rows[:5]])
    np.testing.assert_allclose(alone, batch[:5], rtol=1e-12, atol=1e-12)


def _seed_texts() -> list[tuple[str, str]]:
    """Valid files to mutate: the paper's SMDS, MATLAB's tipper, the corpus files that load."""
    texts = [("fis", (Path(__file__).resolve().parents[2] / "datasets/paper/smds.fis").read_text())]
    texts += [("fis", TIPPER.read_text()), ("json", json_file.dumps(load_fis("paper")))]
    for name, case in sorted(CASES.items()):
        if not case.error and not case.evaluation_error:
            texts.append(("json" if name.endswith(".json") else "fis", (CORPUS / name).read_text()))
    return texts


SEEDS = _seed_texts()


def load_and_evaluate(kind: str, text: str) -> None:
    """Load a text and, if it loads, use it as a user would (tests.fuzzy.mutations.exercise: one
    row, a batch past its ranges, by name, with firing strengths, written back as .fis and JSON):
    only SmdsError may escape, as one short line."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            system = (json_file.loads if kind == "json" else fis_file.loads)(text, "mutated")
            exercise(system)
        except SmdsError as error:
            assert "\n" not in str(error) and len(str(error)) <= 1000, str(error)


@settings(max_examples=600, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.sampled_from(SEEDS), st.integers(0, 2**32 - 1))
def test_mutated_files_give_a_system_or_one_error_line(monkeypatch, seed_text, seed):
    kind, text = seed_text
    rng = random.Random(seed)
    monkeypatch.setattr(mutations, "BLOW_UP", mutations.SMALL_BLOW_UP)  # the script runs the large ones
    mutated = mutate_json_text(text, rng) if kind == "json" else mutate_text(text, rng)
    with time_budget(BUDGET_S + len(mutated) // 100_000):  # a hang guard, 1 s more per 100 kB
        load_and_evaluate(kind, mutated)


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([t for k, t in SEEDS if k == "fis"]), st.data())
def test_every_truncation_gives_a_system_or_one_error_line(text, data):
    cut = data.draw(st.integers(0, len(text)))
    with time_budget(BUDGET_S):
        load_and_evaluate("fis", text[:cut])


REPLAY_UNDER_LIMITS = """
import resource, sys, warnings
from pathlib import Path
resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))  # 4 GB of memory at most
import numpy as np
from smds_cli import load_fis
from smds_cli.errors import SmdsError
failures = []
for path in sorted(Path(sys.argv[1]).iterdir()):
    if path.suffix not in (".fis", ".json"):
        continue
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            system = load_fis(path)
            low, high = (np.array([v.range[k] for v in system.inputs]) for k in (0, 1))
            system.evaluate(np.linspace(low, high, 50))
        except SmdsError:
            pass
        except BaseException as error:  # MemoryError included
            failures.append(f"{path.name}: {type(error).__name__}: {error}")
print("\\n".join(failures))
"""


def test_the_whole_corpus_loads_and_evaluates_within_4_gb_and_20_s():
    # The budget per case, for all of them at once, in a process of its own so that the
    # memory limit binds only the replay.
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-c", REPLAY_UNDER_LIMITS, str(CORPUS)], capture_output=True, text=True, timeout=20
    )
    assert done.returncode == 0 and done.stdout.strip() == "", done.stdout + done.stderr
