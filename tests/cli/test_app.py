"""The command line as a whole: version, help with an example for every command, usage errors,
one-line errors, warnings."""

import pytest
import typer

from smds_cli import __version__
from smds_cli.cli import app
from tests.demo_sets import demo_subset


def test_version(run):
    result = run("--version")
    assert result.exit_code == 0 and result.stdout.strip() == f"smds {__version__}"


def _commands(group: typer.Typer, prefix=()):
    for info in group.registered_commands:
        yield (*prefix, info.name or info.callback.__name__.replace("_", "-"))
    for sub in group.registered_groups:
        yield from _commands(sub.typer_instance, (*prefix, sub.name))


@pytest.mark.parametrize("command", list(_commands(app)))
def test_every_command_has_help_with_an_example(run, command):
    result = run(*command, "--help")
    assert result.exit_code == 0, result.output
    assert "Example:" in result.stdout


def test_unknown_option_is_a_usage_error(run):
    result = run("simulate", "--mode", "hover")
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_warnings_are_shown_as_lines(run, tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s\n300,3000\n")
    result = run("fis", "eval", "paper", "--inputs", cases)
    assert result.exit_code == 0
    assert "warning: 1 value(s) of input 'Fn_s' outside its range" in result.stderr


def test_default_runs_are_quiet(run):
    for command in (("simulate",), ("simulate", "--mode", "grasp"), ("compare",)):
        result = run(*command)
        assert result.exit_code == 0 and result.stderr == "", (command, result.stderr)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("simulate", "--fis", "nonesuch"), "unknown fuzzy system 'nonesuch'"),
        (("simulate", "--cofs", "0.5,-0.2"), "cofs: expected positive numbers, but got -0.2"),
        (("simulate", "--mode", "grasp", "--cof", "0"), "expected positive numbers, but got 0"),
        (("simulate", "--weights", "300,heavy"), "--weights: expected comma-separated numbers, but got 'heavy'"),
        (("simulate", "--fis", "missing.fis"), "missing.fis: no such file"),
    ],
)
def test_bad_input_is_one_line_and_exit_1(run, args, message):
    result = run(*args)
    assert result.exit_code == 1
    assert result.stderr.strip().splitlines() == [f"error: {result.stderr.strip()[7:]}"]
    assert message in result.stderr
    assert "Traceback" not in result.output


def test_summaries_are_whole_sentences_and_usage_lines_plain(run):
    listing = run("--help").stdout
    summaries = [line.split(None, 1)[1] for line in listing.split("Commands:")[1].splitlines() if line.strip()]
    assert len(summaries) == len(list(app.registered_commands)) + len(app.registered_groups)
    assert all(not s.endswith(("...", "(eq.")) for s in summaries), summaries
    for command in _commands(app):
        usage = run(*command, "--help").stdout.splitlines()[0]
        assert "{" not in usage and "}" not in usage, usage
    assert "--install-completion" in listing


def test_ctrl_c_is_one_line_and_exit_130(run, monkeypatch):
    import smds_cli.control.lifting as command  # the CLI imports it when the command runs (issue 21)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(command, "simulate_lift", interrupted)
    result = run("simulate")
    assert result.exit_code == 130
    assert result.stderr.strip().splitlines() == ["smds: interrupted; no output was left half-written"]


def test_ctrl_c_while_starting_is_one_line_and_exit_130(monkeypatch, capsys):
    import builtins

    import smds_cli.__main__ as program

    real_import = builtins.__import__

    def slow_import(name, *args, **kwargs):
        if name == "smds_cli.cli":
            raise KeyboardInterrupt  # Ctrl-C while the scientific libraries load
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", slow_import)
    with pytest.raises(SystemExit) as exited:
        program.main()
    assert exited.value.code == 130
    assert capsys.readouterr().err == "smds: interrupted while starting\n"


def test_no_progress_bar_or_blank_lines_on_stderr_off_a_terminal(run, tmp_path):
    demo_subset(tmp_path / "set", count=3, weight_gf=None, cof=None)
    result = run("analyze", tmp_path / "set", "--out", tmp_path / "out")
    assert result.exit_code == 0, result.output
    lines = result.stderr.splitlines()
    assert lines and all(line.strip() for line in lines) and not any("reading logs" in line for line in lines)


# --- issue 17: numpy's warnings follow the process's filters; messages stay one readable line ---


def test_a_library_warning_follows_the_process_s_filters(capsys):
    # handle_errors used to record every warning under an "always" filter, so
    # `python -W error::RuntimeWarning` could never see a numpy warning of a command.
    import warnings

    import numpy as np

    from smds_cli.cli.app import handle_errors

    overflow = handle_errors(lambda: np.float64(1e308) * 10)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with pytest.raises(RuntimeWarning, match="overflow"):
            overflow()
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        overflow()
    assert "warning: overflow encountered in scalar multiply" in capsys.readouterr().err


def test_any_error_is_printed_as_one_line_of_readable_length(capsys):
    import typer

    from smds_cli.cli.app import handle_errors
    from smds_cli.errors import MAX_MESSAGE_CHARS

    def failing():
        raise OSError(2, "No such file or directory", "x" * 100_000 + "\nsecond line")

    with pytest.raises(typer.Exit):
        handle_errors(failing)()
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("error: xxx") and line.endswith("No such file or directory")
    assert len(line) <= len("error: ") + MAX_MESSAGE_CHARS


def _readme_runs(tmp_path):
    """The README's example of every command (lighter where the example is minutes of work: a
    demo subset for analyze, 500 benchmark episodes)."""
    from smds_cli.datasets import dataset_path

    trial_set, _ = demo_subset(tmp_path / "set", count=20, weight_gf=None, cof=None)
    cases = tmp_path / "cases.csv"
    cases.write_text("Ft_s,Fn_s\n900,1607\n300,400\n")
    human = dataset_path("paper", "human_optimum.csv")
    out = tmp_path / "out"
    return {
        "simulate": ("simulate", "--format", "markdown"),
        "simulate grasp": ("simulate", "--mode", "grasp"),
        "compare": ("compare",),
        "benchmark": ("benchmark", "--episodes", "500", "--format", "markdown"),
        "analyze": ("analyze", trial_set, "--out", out / "analysis", "--format", "markdown", "--bootstrap", "200"),
        "build-fis": ("build-fis", human, "--out", out / "smds.json", "--format", "markdown"),
        "fis show": ("fis", "show", "paper"),
        "fis convert": ("fis", "convert", "paper", out / "smds.fis"),
        "fis eval": ("fis", "eval", "paper", "--inputs", cases, "--format", "csv"),
        **{f"plot {kind}": ("plot", kind, "--out", out / f"{kind}.png") for kind in
           ("memberships", "surface", "heatmap", "loop", "comparison", "trial", "margins")},
    }  # fmt: skip


README_EXAMPLES = (
    ["simulate", "simulate grasp", "compare", "benchmark", "analyze", "build-fis", "fis show"]
    + ["fis convert", "fis eval", *(f"plot {k}" for k in ("memberships", "surface", "heatmap", "loop", "comparison"))]
    + ["plot trial", "plot margins"]
)


@pytest.mark.parametrize("name", README_EXAMPLES)
def test_readme_examples_raise_no_numpy_warning(run, tmp_path, name):
    # As `python -W error::RuntimeWarning -m smds_cli ...` runs them: any overflow, division by
    # zero or invalid value numpy warns about becomes an exception, and the command fails.
    import warnings

    args = _readme_runs(tmp_path)[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        result = run(*args)
    assert result.exit_code == 0 and result.exception is None, (name, result.output, result.exception)
