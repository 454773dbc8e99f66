"""Inputs matched by name: the paper's SMDS with its inputs listed the other way round gives the
same margins everywhere it is used, and a system without Ft_s and Fn_s is refused in one line."""

import dataclasses

import numpy as np
import pytest

from smds_cli.control.closed_loop import simulate_grasp
from smds_cli.control.controllers import FuzzyMargin
from smds_cli.control.lifting import lift_margins
from smds_cli.errors import InputDataError
from smds_cli.fuzzy.slip_point import margin_output_index, slip_point_columns, slip_point_inputs


@pytest.fixture(scope="module")
def swapped(paper_system):
    """The paper's SMDS with Fn_s listed first: the inputs swapped and so every rule's antecedent."""
    return dataclasses.replace(
        paper_system,
        inputs=paper_system.inputs[::-1],
        rules=tuple(dataclasses.replace(r, antecedent=r.antecedent[::-1]) for r in paper_system.rules),
    )


def test_columns_follow_the_names(paper_system, swapped):
    assert slip_point_columns(paper_system) == (0, 1)
    assert slip_point_columns(swapped) == (1, 0)
    assert slip_point_inputs(swapped, np.array([300.0]), np.array([200.0])).tolist() == [[200.0, 300.0]]


def test_swapped_system_lifts_as_the_paper(paper_system, swapped):
    # Table 7, 300 gf / 0.75: 34.55 evaluates (printed 35); by position the swapped system gave 40.61.
    margins = lift_margins(swapped, np.array([300.0, 900.0]), np.array([0.75, 0.28]))
    assert margins["sm_gf"].tolist() == pytest.approx([34.55, 256.65], abs=0.005)
    by_position = swapped.evaluate(np.array([[300.0, 200.0]]))[0, 0]
    assert by_position == pytest.approx(40.61, abs=0.005)


def test_swapped_system_runs_the_same_closed_loop(paper_system, swapped):
    np.testing.assert_allclose(
        simulate_grasp(swapped, [0.21, 0.55])["sm_gf"], simulate_grasp(paper_system, [0.21, 0.55])["sm_gf"]
    )


def test_benchmark_controller_matches_by_name(paper_system, swapped):
    ft, fn = np.array([8.4, 500.0]), np.array([20.0, 1200.0])
    np.testing.assert_allclose(
        FuzzyMargin("swapped", swapped).margin_gf(ft, fn), FuzzyMargin("paper", paper_system).margin_gf(ft, fn)
    )


def test_unmatched_inputs_are_refused_in_one_line(paper_system):
    renamed = dataclasses.replace(
        paper_system, inputs=(dataclasses.replace(paper_system.inputs[0], name="weight"), paper_system.inputs[1])
    )
    with pytest.raises(InputDataError) as error:
        lift_margins(renamed, np.array([300.0]), np.array([0.75]))
    message = str(error.value)
    assert "\n" not in message
    assert "expected two inputs named Ft_s and Fn_s, but got weight, Fn_s" in message
    assert "Ft_s: the local tangential force" in message and "Fn_s: the local normal (grip) force" in message
    with pytest.raises(InputDataError, match="named Ft_s and Fn_s"):
        simulate_grasp(renamed, [0.21])
    with pytest.raises(InputDataError, match="named Ft_s and Fn_s"):
        FuzzyMargin("renamed", renamed)


@pytest.fixture(scope="module")
def margin_second(paper_system):
    """The paper's SMDS with a decoy output listed before Sm_s: every rule sets the decoy to its
    first set, so read by position the margin would be the decoy's centroid."""
    sm = paper_system.outputs[0]
    decoy = dataclasses.replace(sm, name="Decoy", terms=(dataclasses.replace(sm.terms[-1], name="High"),))
    return dataclasses.replace(
        paper_system,
        outputs=(decoy, sm),
        rules=tuple(dataclasses.replace(r, consequent=(1, *r.consequent)) for r in paper_system.rules),
    )


def test_margin_output_found_by_name(paper_system, margin_second):
    assert margin_output_index(paper_system) == 0
    assert margin_output_index(margin_second) == 1
    assert margin_output_index(margin_second, "decoy") == 0


def test_margin_read_from_sm_s_wherever_it_is_listed(margin_second):
    # Table 7, 300 gf / 0.75 and 900 gf / 0.28: 34.55 and 256.65 (printed 35 and 257).
    margins = lift_margins(margin_second, np.array([300.0, 900.0]), np.array([0.75, 0.28]))
    assert margins["sm_gf"].tolist() == pytest.approx([34.55, 256.65], abs=0.005)
    # Table 6, 0.21: Sm_s 21 at 0.2 s and 24 at 2 s.
    loop = simulate_grasp(margin_second, [0.21])
    assert loop["sm_gf"].round().iloc[[1, 10]].tolist() == [21, 24]
    assert FuzzyMargin("two outputs", margin_second).margin_gf(np.array([300.0]), np.array([200.0])) == pytest.approx(
        [34.55], abs=0.005
    )
    # The decoy, read by position, is far from any margin: its one set is TMM's shoulder.
    assert margin_second.evaluate(np.array([[300.0, 200.0]]))[0, 0] > 200


def test_several_outputs_and_no_sm_s_are_refused(margin_second):
    renamed = dataclasses.replace(
        margin_second, outputs=(margin_second.outputs[0], dataclasses.replace(margin_second.outputs[1], name="Grip"))
    )
    with pytest.raises(InputDataError, match="expected an output named Sm_s .* but got Decoy, Grip"):
        lift_margins(renamed, np.array([300.0]), np.array([0.75]))
    with pytest.raises(InputDataError, match="no output named 'margin'"):
        FuzzyMargin("x", renamed, output="margin")
    assert lift_margins(renamed, np.array([300.0]), np.array([0.75]), output="Grip")["sm_gf"].iloc[0] == pytest.approx(
        34.55, abs=0.005
    )


def test_error_figures_and_table_9_read_the_margin_by_name(paper_system, swapped, margin_second):
    from smds_cli.datasets import dataset_path
    from smds_cli.design.fit import fit_figures
    from smds_cli.paper.comparison import compare
    from smds_cli.trials.human_table import read_human_table, usable_points

    human = read_human_table(dataset_path("paper", "human_optimum.csv"))
    # The paper's SMDS against Tables 3-4: 5.45 gf mean absolute error (README, smds compare).
    for system in (paper_system, swapped, margin_second):
        assert compare(system, human).figures["mean_abs_error_gf"] == pytest.approx(5.45, abs=0.005)
        assert fit_figures(system, usable_points(human))["mean_abs_error_gf"] == pytest.approx(5.45, abs=0.005)


def test_the_command_line_names_the_margin_output(tmp_path, margin_second):
    from typer.testing import CliRunner

    from smds_cli.cli import app
    from smds_cli.fuzzy.loading import save_fis

    path = tmp_path / "two.json"
    save_fis(
        dataclasses.replace(
            margin_second,
            outputs=margin_second.outputs[::-1],
            rules=tuple(dataclasses.replace(r, consequent=r.consequent[::-1]) for r in margin_second.rules),
        ),
        path,
    )
    runner = CliRunner()
    lifted = runner.invoke(
        app, ["simulate", "--fis", str(path), "--format", "csv", "--weights", "300", "--cofs", "0.75"]
    )
    assert lifted.exit_code == 0, lifted.output
    assert float(lifted.stdout.splitlines()[1].split(",")[3]) == pytest.approx(34.55, abs=0.005)
    decoy = runner.invoke(
        app,
        ["simulate", "--fis", str(path), "--output", "Decoy", "--format", "csv", "--weights", "300", "--cofs", "0.75"],
    )
    assert float(decoy.stdout.splitlines()[1].split(",")[3]) > 200
    missing = runner.invoke(app, ["compare", "--fis", str(path), "--output", "grip"])
    assert missing.exit_code == 1 and "no output named 'grip'" in missing.stderr
