"""Scenarios: the named ones hold the issue's task model, a file may change any parameter, and a
bad file is one line naming the key."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smds_cli.control.scenarios import (
    SCENARIO_NAMES,
    Distribution,
    load_scenario,
    override,
    scenario_from_dict,
    scenario_parameters,
    scenario_record,
)
from smds_cli.control.transport import peak_acceleration_g
from smds_cli.errors import InputDataError


def test_gentle_is_the_default_task_model():
    # The issue's default: W uniform 100-1000 gf, mu log-uniform 0.07-1.0, F_crush 1.5x-4x the slip
    # grip, the hand's limit 2800 gf, a 0.2 s step from 20 gf (Figure 11), noise 2 % + 2 gf,
    # 0.1-0.2 m in 1.0 s, mu dropping 0-20 %.
    gentle = load_scenario()
    assert gentle.name == "gentle"
    assert gentle.weight_gf == Distribution("uniform", 100, 1000)
    assert gentle.cof == Distribution("log_uniform", 0.07, 1.0)
    assert gentle.crush_ratio == Distribution("uniform", 1.5, 4.0)
    assert (gentle.grip_limit_gf, gentle.initial_grip_gf, gentle.step_s) == (2800, 20, 0.2)
    assert (gentle.noise_relative, gentle.noise_gf) == (0.02, 2.0)
    assert gentle.move_distance_m == Distribution("uniform", 0.1, 0.2)
    assert gentle.cof_drop_fraction == Distribution("uniform", 0.0, 0.2)


def test_named_scenarios_differ_only_in_transport_and_friction():
    static, gentle, brisk = (load_scenario(name) for name in SCENARIO_NAMES)
    assert static.move_distance_m.high == 0 and static.cof_drop_fraction.high == 0
    assert peak_acceleration_g(brisk.move_distance_m.high, brisk.move_duration_s.low) == pytest.approx(0.49, abs=0.01)
    assert brisk.cof_drop_fraction == Distribution("uniform", 0.0, 0.3)
    for other in (static, brisk):
        for key in ("weight_gf", "cof", "crush_ratio", "grip_limit_gf", "noise_relative", "noise_gf", "step_s"):
            assert getattr(other, key) == getattr(gentle, key)


def test_a_file_changes_what_it_names(tmp_path):
    path = tmp_path / "light.json"
    path.write_text(json.dumps({"name": "light", "weight_gf": {"uniform": [50, 200]}, "noise_gf": 0}))
    light = load_scenario(path)
    gentle = load_scenario()
    assert light.weight_gf == Distribution("uniform", 50, 200) and light.noise_gf == 0
    assert light.cof == gentle.cof and light.step_s == gentle.step_s
    path.write_text(json.dumps({"noise_gf": 0}))
    unnamed = load_scenario(path)
    assert unnamed.name == "light" and unnamed.description == "light.json, gentle for what it leaves out"
    # A whole scenario written back as a file reads as the same scenario.
    again = tmp_path / "again.json"
    again.write_text(json.dumps(scenario_record(light)))
    assert load_scenario(again) == light
    table = scenario_parameters(light)
    assert dict(zip(table["parameter"], table["value"]))["weight_gf"] == "uniform 50-200"


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"weigth_gf": 300}, "unknown key 'weigth_gf'"),
        ({"weight_gf": -300}, "key 'weight_gf': expected positive weights, but got -300"),
        ({"weight_gf": {"uniform": [-10, 300]}}, "key 'weight_gf': expected positive weights, but got -10"),
        ({"cof": 2.5}, "key 'cof': expected CoFs in (0, 2], but got 2.5"),
        ({"cof": {"log_uniform": [0.0, 1.0]}}, "key 'cof': log_uniform needs a positive low end"),
        ({"cof": 0}, "key 'cof': expected CoFs in (0, 2], but got 0"),
        ({"crush_ratio": {"uniform": []}}, "key 'crush_ratio': uniform needs its parameters [low, high], but got []"),
        ({"move_distance_m": {}}, "key 'move_distance_m': expected a number or one of constant"),
        ({"cof_drop_fraction": {"uniform": None}}, "key 'cof_drop_fraction': uniform needs its parameters"),
        ({"cof_drop_fraction": 1.0}, "key 'cof_drop_fraction': expected fractions in [0, 1)"),
        ({"initial_grip_gf": 3000}, "key 'initial_grip_gf': expected at most grip_limit_gf (2800), but got 3000"),
        ({"max_time_s": -2}, "key 'max_time_s': expected a positive time up to 3600 s, but got -2"),
        ({"step_s": 1e-6}, "key 'step_s': expected a control step from 0.001 to 10 s, but got 1e-06"),
        ({"max_time_s": 3000, "step_s": 0.01}, "key 'max_time_s': at most 100000 control steps"),
        ({"step_s": "fast"}, "key 'step_s': expected a number, but got \"fast\""),
        ({"weight_gf": {"uniform": [900, 300]}}, "key 'weight_gf': uniform needs low <= high"),
        ({"crush_ratio": {"uniform": [0.5, 0.9]}}, "key 'crush_ratio': expected ratios above 1 (a crush limit"),
    ],
)
def test_bad_files_are_one_line_naming_the_key(tmp_path, data, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputDataError) as error:
        load_scenario(path)
    assert message in str(error.value) and "\n" not in str(error.value)
    assert str(error.value).startswith(str(path))


def test_unreadable_and_unknown_scenarios(tmp_path):
    with pytest.raises(InputDataError, match="unknown scenario 'windy': expected one of static, gentle, brisk"):
        load_scenario("windy")
    with pytest.raises(InputDataError, match="no such scenario file"):
        load_scenario(tmp_path / "missing.json")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(InputDataError, match="not a JSON scenario file"):
        load_scenario(tmp_path / "broken.json")
    with pytest.raises(InputDataError, match="missing key"):
        scenario_from_dict({"name": "bare"})
    with pytest.raises(InputDataError, match="--step-s: key 'step_s': expected a control step from 0.001 to 10 s"):
        override(load_scenario(), "--step-s", step_s=0)


@settings(max_examples=40)
@given(st.floats(0.01, 10.0), st.floats(1.0, 100.0), st.integers(0, 2**32 - 1))
def test_draws_stay_within_their_ends(low, span, seed):
    for kind in ("uniform", "log_uniform"):
        draws = Distribution(kind, low, low * span).sample(np.random.default_rng(seed), 200)
        assert draws.min() >= low and draws.max() <= low * span
    # log-uniform: the log is uniform, so its median sits at the geometric mean (within sampling error).
    many = Distribution("log_uniform", 0.07, 1.0).sample(np.random.default_rng(seed), 4000)
    assert np.median(np.log(many)) == pytest.approx(np.log(np.sqrt(0.07)), abs=0.15)
