"""Controllers: the names the command line takes (with +reactive, hybrid:POLICY and file names
holding ':'), the margin output named, hostile specs as one line, and the human optimum
interpolated from the table (Tables 3-4) checked at and between its points by hand."""

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from smds_cli.control.controllers import (
    FixedMargin,
    FuzzyMargin,
    HumanMargin,
    MarginController,
    Oracle,
    Reactive,
    SlipServo,
    controller_sources,
    parse_controller,
    parse_controllers,
)
from smds_cli.datasets import dataset_path
from smds_cli.errors import SmdsError
from smds_cli.fuzzy.loading import save_fis

HOSTILE = Path(__file__).resolve().parents[1] / "data" / "hostile" / "controllers"


def test_the_default_list(paper_system):
    controllers = parse_controllers()
    assert [c.label for c in controllers] == [
        "paper", "hybrid:paper", "fixed:0.1", "fixed:0.2", "fixed:0.4", "human", "reactive", "oracle",
    ]  # fmt: skip
    paper, hybrid, fixed = controllers[0], controllers[1], controllers[3]
    assert isinstance(paper, MarginController) and paper.policy.system == paper_system and paper.servo is None
    assert hybrid.policy.system == paper_system and hybrid.servo == SlipServo()
    assert isinstance(fixed.policy, FixedMargin) and fixed.policy.margin_gf([100.0], [500.0]).tolist() == [100.0]
    assert isinstance(controllers[5].policy, HumanMargin) and isinstance(controllers[7], Oracle)
    # Romano et al.'s grip growth of 1.002 per 1 ms tick is ln(1.002) / 0.001 = 1.998 per second.
    assert controllers[6] == Reactive("reactive", math.log(1.002) / 0.001)
    assert SlipServo().gain_per_s == pytest.approx(1.998, abs=5e-4)


def test_the_slip_servo_on_top_of_a_margin():
    plain, servo = parse_controller("fixed:0.2"), parse_controller("fixed:0.2+reactive")
    assert plain.servo is None and servo.servo == SlipServo() and servo.policy == plain.policy
    assert parse_controller("human+reactive").servo == SlipServo()
    assert parse_controller("paper+reactive").policy.label == parse_controller("hybrid:paper").policy.label == "paper"
    # +reactive: open-loop in the hold with the servo; hybrid: following the load, with the servo
    assert not parse_controller("paper+reactive").follows_load and parse_controller("hybrid:paper").follows_load


@pytest.mark.parametrize(("spec", "kind"), [("hybrid:fixed:0.2", FixedMargin), ("hybrid:human", HumanMargin)])
def test_any_margin_policy_can_follow_the_load(spec, kind):
    controller = parse_controller(spec)
    assert isinstance(controller.policy, kind) and controller.follows_load and controller.servo == SlipServo()
    # its lift is the policy's own (the same label, so the benchmark lifts it once)
    assert controller.policy.label == spec.removeprefix("hybrid:")


def test_files_and_options(tmp_path, paper_system):
    save_fis(paper_system, tmp_path / "mine.fis")
    mine = parse_controller(str(tmp_path / "mine.fis"))
    assert isinstance(mine.policy, FuzzyMargin) and len(mine.policy.system.rules) == 35
    assert controller_sources([mine]) == [tmp_path / "mine.fis"]
    assert parse_controller("reactive:gain_per_s=4") == Reactive("reactive:gain_per_s=4", 4.0)
    table = pd.read_csv(dataset_path("paper", "human_optimum.csv"), comment="#")
    table["sm_gf"] = table["sm_gf"] * 2
    table.to_csv(tmp_path / "double.csv", index=False)
    double = parse_controller(f"human:{tmp_path / 'double.csv'}")
    assert double.policy.margin_gf(np.array([300.0]), np.array([200.0])) == pytest.approx([66.0])
    assert controller_sources([double]) == [tmp_path / "double.csv"]


def test_a_file_named_with_a_colon_is_a_file(tmp_path, paper_system):
    # ./odd:name.json once parsed as a controller kind "./odd" with the argument "name.json".
    save_fis(paper_system, tmp_path / "odd:name.json")
    for spec in (str(tmp_path / "odd:name.json"), f"hybrid:{tmp_path / 'odd:name.json'}"):
        controller = parse_controller(spec)
        assert controller.policy.system == paper_system
        assert controller_sources([controller]) == [tmp_path / "odd:name.json"]
    assert parse_controller(str(tmp_path / "odd:name.json") + "+reactive").servo == SlipServo()


def test_the_margin_output_is_named(paper_system):
    # A system whose margin is its second output, named "Margin", after a decoy: read by name.
    sm = paper_system.outputs[0]
    decoy = dataclasses.replace(sm, name="Decoy", terms=(dataclasses.replace(sm.terms[-1], name="High"),))
    two = dataclasses.replace(
        paper_system,
        outputs=(decoy, dataclasses.replace(sm, name="Margin")),
        rules=tuple(dataclasses.replace(r, consequent=(1, *r.consequent)) for r in paper_system.rules),
    )
    ft, fn = np.array([300.0, 800.0]), np.array([400.0, 1500.0])
    named = FuzzyMargin("two", two, "Margin").margin_gf(ft, fn)
    np.testing.assert_allclose(named, FuzzyMargin("paper", paper_system).margin_gf(ft, fn))
    with pytest.raises(SmdsError, match="expected an output named Sm_s"):
        FuzzyMargin("two", two)
    with pytest.raises(SmdsError, match="no output named 'Sm'"):
        parse_controller("paper", output="Sm")


def _hostile():
    with open(HOSTILE / "bad_specs.csv", newline="") as file:
        return [pytest.param(row["spec"], row["message"], id=row["spec"]) for row in csv.DictReader(file)]


@pytest.mark.parametrize(("text", "message"), _hostile())
def test_hostile_specs(text, message):
    with pytest.raises(SmdsError) as error:
        parse_controllers(text)
    assert message in str(error.value) and "\n" not in str(error.value)


@pytest.fixture(scope="module")
def human():
    return parse_controller("human").policy


def test_human_margin_at_the_table_points_is_table_3(human):
    # Table 3: at a point's slip point (Ft_s = W, Fn_s = W / 2 mu) the human controller adds the
    # point's optimum Sm, for all 15 points with a margin.
    table = pd.read_csv(dataset_path("paper", "human_optimum.csv"), comment="#").dropna(subset=["sm_gf"])
    weight, cof = table["weight_gf"].to_numpy(float), table["cof"].to_numpy(float)
    np.testing.assert_allclose(human.margin_gf(weight, weight / (2 * cof)), table["sm_gf"], rtol=1e-12)


def test_human_margin_between_and_beyond_the_points(human):
    # By hand from Table 3 and eq. 7 (Sm% = 2 mu Sm / W x 100):
    pct = {(300, 0.55): 2 * 0.55 * 46 / 3, (500, 0.55): 2 * 0.55 * 70 / 5, (300, 0.28): 2 * 0.28 * 71 / 3}
    pct[(300, 0.07)] = 2 * 0.07 * 174 / 3
    pct[(900, 0.75)] = 2 * 0.75 * 120 / 9
    expected = (pct[(300, 0.55)] + pct[(500, 0.55)]) / 2  # 400 gf at 0.55: halfway between 300 and 500 gf
    assert human.sm_pct_at(np.array([400.0]), np.array([0.55]))[0] == pytest.approx(expected)
    expected = (pct[(300, 0.28)] + pct[(300, 0.55)]) / 2  # the geometric mean of 0.28 and 0.55: halfway in log mu
    assert human.sm_pct_at(np.array([300.0]), np.array([math.sqrt(0.28 * 0.55)]))[0] == pytest.approx(expected)
    beyond = human.sm_pct_at(np.array([900.0, 1000.0, 50.0]), np.array([0.05, 1.0, 0.07]))
    assert beyond.tolist() == pytest.approx([pct[(300, 0.07)], pct[(900, 0.75)], pct[(300, 0.07)]])
    fn = 400 / (2 * 0.55)
    assert human.margin_gf(np.array([400.0]), np.array([fn]))[0] == pytest.approx(
        (pct[(300, 0.55)] + pct[(500, 0.55)]) / 2 / 100 * fn
    )
