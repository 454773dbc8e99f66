"""Hostile and careless command lines end in one line and exit code 1, never a traceback, and
write nothing (the regression corpus of issue 10's command-line findings)."""

import os
import stat
from pathlib import Path

import pytest

from tests.demo_sets import demo_subset

CASES = [
    (("simulate", "--cofs", "1e308"), "cofs: expected values up to 2, but got 1e+308"),
    (("simulate", "--mode", "grasp", "--cof", "0.3", "--step-s", "inf", "-f", "json"), "step_s must be positive"),
    (("simulate", "--weights", "nan"), "weights: expected positive numbers, but got nan"),
    (("simulate", "--mode", "grasp", "--cof", "0.3", "--max-steps", "0"), "max_steps must be at least 1"),
    (("simulate", "--mode", "grasp", "--cof", "0.3", "--initial-grip-gf", "1e400"), "initial_grip_gf must be"),
    (("simulate", "--fis", "datasets/paper/README.md"), "expected a preset (paper) or a .json or .fis file"),
]


@pytest.mark.parametrize(("args", "message"), CASES, ids=[" ".join(a) for a, _ in CASES])
def test_one_line_exit_1_nothing_written(run, tmp_path, args, message):
    out = tmp_path / "out.txt"
    result = run(*args, "--out", out)
    assert result.exit_code == 1, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
    assert "Traceback" not in result.output and not out.exists()


# --- issue 17: commands that ended in a traceback or a half-written set of files --------------

COMMAND_CASES = [
    (("simulate", "--weights", "1e-320"), "the Sm% (eq. 7) of 1e-320 gf at CoF 0.75"),
    (("simulate", "--mode", "grasp", "--cof", "0.3", "--max-steps", "100000000000"), "max_steps must be at most"),
    (("simulate", "--mode", "grasp", "--cof", "0.3", "--initial-grip-gf", "1e-320"), "the initial grip is too small"),
    (("simulate", "--weights", ",".join(["300"] * 1001), "--cofs", ",".join(["0.5"] * 1000)), "1,001,000 points"),
]


@pytest.mark.parametrize(("args", "message"), COMMAND_CASES, ids=[" ".join(a)[:60] for a, _ in COMMAND_CASES])
def test_issue_17_commands_give_one_line(run, tmp_path, args, message):
    test_one_line_exit_1_nothing_written(run, tmp_path, args, message)


SYSTEMS = Path(__file__).resolve().parents[1] / "data" / "hostile" / "systems"

# (file, command, expected): "files: a, b" (exactly these, exit 0) or "error: part of the line".
SYSTEM_CASES = [
    ("names_not_file_names.json", ("plot", "memberships"), "files: o_Fn_s.png, o_Ft_s.png, o_Sm_s_3.png, o_Sm_s_4.png"),
    ("names_not_file_names.json", ("plot", "surface"), "files: o.png"),
    ("one_input.json", ("plot", "surface"), "error: has 1 input (x): a control surface needs two"),
    ("one_input.json", ("plot", "heatmap"), "error: has 1 input (x): a control surface needs two"),
    ("three_inputs.json", ("plot", "heatmap"), "files: o.png"),
    ("three_inputs.json", ("plot", "surface", "--inputs", "c,a"), "files: o.png"),
    ("ten_inputs.json", ("plot", "surface"), "files: o.png"),
    ("ten_inputs.json", ("plot", "heatmap", "--inputs", "x3,x7"), "files: o.png"),
    ("ten_inputs.json", ("plot", "heatmap", "--inputs", "x3,x77"), "error: but got x3, x77 (its inputs: x0, x1,"),
    ("ten_inputs.json", ("plot", "heatmap", "--inputs", "x3"), "error: --inputs: expected two input names"),
    ("sugeno_constant_and_linear.json", ("plot", "memberships"), "files: o_x.png, o_y.png"),
    ("two_outputs_no_sm_s.json", ("plot", "surface"), "files: o.png"),  # every output, one panel each
    ("two_outputs_no_sm_s.json", ("plot", "surface", "--output", "second"), "files: o.png"),
    ("two_outputs_no_sm_s.json", ("plot", "surface", "--output", "third"), "error: no output named 'third'"),
    ("two_outputs_no_sm_s.json", ("simulate",), "error: expected an output named Sm_s"),
    ("two_outputs_no_sm_s.json", ("compare",), "error: expected an output named Sm_s"),
    ("two_outputs_no_sm_s.json", ("plot", "loop", "--output", "first"), "files: o.png"),
    ("ten_inputs.json", ("simulate",), "error: expected two inputs named Ft_s and Fn_s"),
]


@pytest.mark.parametrize(
    ("name", "command", "expected"), SYSTEM_CASES, ids=[f"{n} {' '.join(c)}" for n, c, _ in SYSTEM_CASES]
)
def test_hostile_systems_give_all_their_files_or_one_line(run, tmp_path, name, command, expected):
    out = tmp_path / "out"
    out.mkdir()
    target = ["--out", out / "o.png"] if command[0] == "plot" else []
    result = run(*command[:2], "--fis", SYSTEMS / name, *command[2:], *target)
    assert "Traceback" not in result.output and result.exception is None or isinstance(result.exception, SystemExit)
    written = sorted(p.name for p in out.iterdir())
    if expected.startswith("files: "):
        assert result.exit_code == 0, result.output
        assert written == expected[len("files: ") :].split(", ")
    else:
        errors = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
        assert result.exit_code == 1 and len(errors) == 1 and expected[len("error: ") :] in errors[0], result.stderr
        assert written == []


def test_every_hostile_system_has_a_case():
    assert sorted(p.name for p in SYSTEMS.glob("*.json")) == sorted({name for name, _, _ in SYSTEM_CASES})


def test_a_figure_set_is_written_whole_or_not_at_all(run, tmp_path, monkeypatch):
    # The third of the paper's three membership figures cannot be written: none of them is.
    from matplotlib.figure import Figure

    original = Figure.savefig
    calls = []

    def failing(self, *args, **kwargs):
        calls.append(args[0])
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", failing)
    result = run("plot", "memberships", "--out", tmp_path / "m.png")
    assert result.exit_code == 1 and "m_Sm_s.png: cannot write (No space left on device)" in result.stderr
    assert list(tmp_path.iterdir()) == []


# --- issue 17: targets that are smds's own files, links or FIFOs ---------------------------------

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def targets(tmp_path, monkeypatch):
    """The places the cases write to, made fresh (run from the repository root, as a user would)."""
    monkeypatch.chdir(REPO)
    (tmp_path / "mine.csv").write_text("a user's file\n")
    (tmp_path / "link.csv").symlink_to(tmp_path / "mine.csv")
    (tmp_path / "paper").symlink_to(REPO / "datasets" / "paper", target_is_directory=True)
    os.mkfifo(tmp_path / "fifo.png")
    trial_set, _ = demo_subset(tmp_path / "set", count=2)
    up = Path(*[".."] * len(tmp_path.parts))
    return {"tmp": tmp_path, "set": trial_set, "up": tmp_path / up / REPO.relative_to("/") / "datasets"}


TARGET_CASES = {
    "build-fis --out datasets/paper/smds.json": lambda t: (
        "build-fis", "datasets/paper/human_optimum.csv", "--out", "datasets/paper/smds.json"),
    "analyze SET --out datasets/demo": lambda t: ("analyze", t["set"], "--out", "datasets/demo"),
    "simulate --out ../datasets/paper/x.csv": lambda t: ("simulate", "--out", t["up"] / "paper" / "x.csv"),
    "compare --out LINK/table9.md": lambda t: ("compare", "--out", t["tmp"] / "paper" / "table9.md"),
    "fis convert paper smds_cli/x.json": lambda t: ("fis", "convert", "paper", "smds_cli/x.json"),
    "reproduce --out datasets/paper": lambda t: ("reproduce", "--out", "datasets/paper"),
    "simulate --out LINK.csv": lambda t: ("simulate", "--format", "csv", "--out", t["tmp"] / "link.csv"),
    "plot surface --out FIFO.png": lambda t: ("plot", "surface", "--out", t["tmp"] / "fifo.png"),
    "benchmark --episodes-out datasets/x.csv": lambda t: (
        "benchmark", "--episodes", "20", "--out", t["tmp"] / "b.md", "--episodes-out", "datasets/x.csv"),
}  # fmt: skip
TARGET_MESSAGES = {
    "simulate --out LINK.csv": "is a symbolic link",
    "plot surface --out FIFO.png": "expected a regular file or a new name, but it is a FIFO",
    "fis convert paper smds_cli/x.json": "is inside smds's installed package",
}


def _snapshot(*folders: Path) -> dict[str, bytes]:
    """Every file under the folders (compiled bytecode left out: other test processes write it)."""
    files = (p for folder in folders for p in sorted(folder.rglob("*")) if "__pycache__" not in p.parts)
    return {str(p): p.read_bytes() for p in files if p.is_file()}


@pytest.mark.parametrize("case", TARGET_CASES, ids=TARGET_CASES)
def test_own_files_links_and_fifos_are_never_targets(run, targets, case):
    shipped = _snapshot(REPO / "datasets", REPO / "smds_cli")
    try:
        result = run(*TARGET_CASES[case](targets))
        errors = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
        assert result.exit_code == 1 and len(errors) == 1, result.output
        assert TARGET_MESSAGES.get(case, "is inside smds's shipped data") in errors[0], errors[0]
    finally:
        now = _snapshot(REPO / "datasets", REPO / "smds_cli")
        for path, data in shipped.items():  # a failing case must not leave the checkout damaged
            if now.get(path) != data:
                Path(path).write_bytes(data)
        for path in set(now) - set(shipped):
            Path(path).unlink()
    assert now == shipped, "the shipped files changed"
    tmp = targets["tmp"]
    assert (tmp / "link.csv").is_symlink() and (tmp / "mine.csv").read_text() == "a user's file\n"
    assert stat.S_ISFIFO((tmp / "fifo.png").stat().st_mode) and (tmp / "paper").is_symlink()


# --- issue 17's fuzzing campaign: awkward option values ------------------------------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

AWKWARD = ["0", "-1", "1e-320", "5e-324", "1e-300", "0.3", "2", "2.0000001", "1e6", "1e308", "1e400", "inf", "-inf",
           "nan", "", " ", "abc", "0x10", "1,2", "1;2", ",", "3" * 400]  # fmt: skip
NUMBER_LISTS = st.lists(st.sampled_from(AWKWARD), min_size=1, max_size=4).map(",".join)
GRASP_OPTIONS = ["--cof", "--initial-grip-gf", "--step-s", "--grip-limit-gf", "--weight-limit-gf"]


def _assert_clean(result, out: Path) -> None:
    """Exit 0 with the file written, 1 with one error line and nothing written, or 2 (usage)."""
    assert result.exit_code in (0, 1, 2), (result.exit_code, result.output)
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    if result.exit_code == 1:
        errors = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
        assert len(errors) == 1 and len(errors[0]) <= 1010, result.stderr
    assert out.exists() == (result.exit_code == 0), result.output


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(NUMBER_LISTS, NUMBER_LISTS)
def test_simulate_lift_with_awkward_grids(run, tmp_path, weights, cofs):
    out = tmp_path / "lift.csv"
    out.unlink(missing_ok=True)
    _assert_clean(run("simulate", "--weights", weights, "--cofs", cofs, "--format", "csv", "--out", out), out)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.dictionaries(st.sampled_from(GRASP_OPTIONS), st.sampled_from(AWKWARD), max_size=4), st.sampled_from(
    ["1", "10", "0", "-3", "300", "10001", "100000000000", "nan", "2.5", None]))  # fmt: skip
def test_simulate_grasp_with_awkward_settings(run, tmp_path, options, max_steps):
    out = tmp_path / "loop.csv"
    out.unlink(missing_ok=True)
    args = [item for name, value in options.items() for item in (name, value)]
    if max_steps is not None:
        args += ["--max-steps", max_steps]
    _assert_clean(run("simulate", "--mode", "grasp", *args, "--format", "csv", "--out", out), out)


CORPUS_SYSTEMS = sorted(
    [
        p
        for p in (Path(__file__).resolve().parents[1] / "data" / "fis_corpus").iterdir()
        if p.suffix in (".fis", ".json")
    ]
    + list(SYSTEMS.glob("*.json"))
)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.sampled_from(CORPUS_SYSTEMS),
    st.sampled_from([("plot", "memberships"), ("plot", "surface"), ("plot", "heatmap"), ("simulate",), ("compare",)]),
)
def test_every_corpus_system_through_the_commands(run, tmp_path, system, command):
    out = tmp_path / ("o.png" if command[0] == "plot" else "o.csv")
    for old in tmp_path.glob("o*"):
        old.unlink()
    result = run(*command, "--fis", system, "--out", out)
    written = sorted(tmp_path.glob("o*"))
    assert result.exit_code in (0, 1) and "Traceback" not in result.output, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    if result.exit_code == 1:
        assert written == [] and len([x for x in result.stderr.splitlines() if x.startswith("error: ")]) == 1
    else:
        assert written, result.output
