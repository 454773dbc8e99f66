"""Scenarios: the named ones hold the issue's task model, a file may change any parameter, and a
bad or hostile file is one line naming the key, never a traceback or a hang."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smds_cli.control.scenarios import (
    LIMITS,
    SCENARIO_NAMES,
    Distribution,
    load_scenario,
    override,
    scenario_from_dict,
    scenario_parameters,
    scenario_record,
)
from smds_cli.control.transport import peak_acceleration_g
from smds_cli.errors import InputDataError, SmdsError

HOSTILE = Path(__file__).resolve().parents[1] / "data" / "hostile" / "scenarios"


def test_the_default_holds_the_issues_task_model():
    # The issue's defaults: mu_k / mu_s 0.7-0.9, a drop after a 10 mm slide, a slip latency of
    # 0.06-0.10 s, a hold step of 0.01 s, crush limits log-uniform 300-10,000 gf with a fragile
    # class of a few hundred gf; the paper's lift: 20 gf first, a 0.2 s step, noise 2 % + 2 gf.
    task = load_scenario()
    assert task.name == "everyday"
    assert task.kinetic_ratio == Distribution("uniform", 0.7, 0.9)
    assert (task.drop_slide_mm, task.hold_step_s) == (10.0, 0.01)
    assert task.slip_latency_s == Distribution("uniform", 0.06, 0.1)
    assert task.crush_gf == Distribution("log_uniform", 300, 10000)
    assert task.fragile_crush_gf.high <= 1000 and 0 < task.fragile_fraction < 1
    assert 0 < task.bump_probability < 1 and 0 < task.friction_loss_probability < 1
    assert (task.grip_limit_gf, task.initial_grip_gf, task.step_s) == (2800, 20, 0.2)
    assert (task.noise_relative, task.noise_gf) == (0.02, 2.0)


def test_named_scenarios_share_the_objects_and_the_hand():
    tasks = {name: load_scenario(name) for name in SCENARIO_NAMES}
    static = tasks["static"]
    assert static.move_distance_m.high == 0 and static.bump_probability == 0 and static.friction_loss_probability == 0
    # rough: 0.2-0.4 m in 0.6-1 s, so the peak is 10 / sqrt(3) D / T^2 / g = 0.118-0.654 g.
    rough = tasks["rough"]
    low = peak_acceleration_g(rough.move_distance_m.low, rough.move_duration_s.high)
    high = peak_acceleration_g(rough.move_distance_m.high, rough.move_duration_s.low)
    assert (low, high) == pytest.approx((0.118, 0.654), abs=0.001)
    for task in tasks.values():
        for key in ("weight_gf", "cof", "kinetic_ratio", "crush_gf", "grip_limit_gf", "noise_gf", "slip_latency_s"):
            assert getattr(task, key) == getattr(tasks["everyday"], key)


def test_a_file_changes_what_it_names(tmp_path):
    path = tmp_path / "light.json"
    path.write_text(json.dumps({"name": "light", "weight_gf": {"uniform": [50, 200]}, "noise_gf": 0}))
    light = load_scenario(path)
    default = load_scenario()
    assert light.weight_gf == Distribution("uniform", 50, 200) and light.noise_gf == 0
    assert light.cof == default.cof and light.step_s == default.step_s
    path.write_text(json.dumps({"noise_gf": 0}))
    unnamed = load_scenario(path)
    assert unnamed.name == "light" and unnamed.description == "light.json, everyday for what it leaves out"
    again = tmp_path / "again.json"  # a whole scenario written back as a file reads as the same
    again.write_text(json.dumps(scenario_record(light)))
    assert load_scenario(again) == light
    table = scenario_parameters(light)
    assert dict(zip(table["parameter"], table["value"]))["weight_gf"] == "uniform 50-200"


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"weigth_gf": 300}, 'unknown key "weigth_gf"'),
        ({"weight_gf": -300}, "key 'weight_gf': expected weights in (0, 1e6] gf, but got -300"),
        ({"weight_gf": {"uniform": [-10, 300]}}, "key 'weight_gf': expected weights in (0, 1e6] gf, but got -10"),
        ({"cof": 2.5}, "key 'cof': expected CoFs in (0, 2], but got 2.5"),
        ({"cof": {"log_uniform": [0.0, 1.0]}}, "key 'cof': log_uniform needs a positive low end"),
        ({"crush_gf": {"uniform": []}}, "key 'crush_gf': uniform needs its parameters [low, high], but got []"),
        ({"move_distance_m": {}}, "key 'move_distance_m': expected a number or one of constant"),
        ({"friction_loss_fraction": {"uniform": None}}, "key 'friction_loss_fraction': uniform needs its parameters"),
        ({"friction_loss_fraction": 1.0}, "key 'friction_loss_fraction': expected fractions in [0, 1)"),
        ({"bump_probability": -0.1}, "key 'bump_probability': expected a probability in [0, 1]"),
        ({"initial_grip_gf": 3000}, "key 'initial_grip_gf': expected at most grip_limit_gf (2800), but got 3000"),
        ({"max_time_s": -2}, "key 'max_time_s': expected a positive time up to 3600 s, but got -2"),
        ({"step_s": 1e-6}, "key 'step_s': expected a control step from 0.001 to 10 s, but got 1e-06"),
        ({"max_time_s": 3000, "step_s": 0.01}, "key 'max_time_s': at most 100000 control steps"),
        ({"step_s": "fast"}, "key 'step_s': expected a number, but got \"fast\""),
        ({"weight_gf": {"uniform": [900, 300]}}, "key 'weight_gf': uniform needs low <= high"),
        ({"slip_latency_s": 0.8}, "key 'slip_latency_s': expected latencies in [0, 0.5] s"),
        ({"drop_slide_mm": 0}, "key 'drop_slide_mm': expected a slide in (0, 1e4] mm"),
        ({"grip_rate_gfs": 0}, "key 'grip_rate_gfs': expected a rate in (0, 1e9] gf/s"),
    ],
)
def test_bad_files_are_one_line_naming_the_key(tmp_path, data, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputDataError) as error:
        load_scenario(path)
    assert message in str(error.value) and "\n" not in str(error.value)
    assert str(error.value).startswith(str(path))


def _hostile_cases():
    rows = [
        line for line in (HOSTILE / "README.md").read_text().splitlines() if line.startswith("| ") and ".json" in line
    ]
    return [
        pytest.param(*(cell.strip() for cell in row.strip("|").split("|")[0:3:2]), id=row.split("|")[1].strip())
        for row in rows
    ]


@pytest.mark.parametrize(("name", "message"), _hostile_cases())
def test_hostile_scenario_files(name, message):
    path = HOSTILE / name
    with pytest.raises(InputDataError) as error:
        load_scenario(path)
    text = str(error.value)
    assert text.startswith(str(path)) and "\n" not in text and len(text) < 400
    assert message in text


def test_a_scenario_nested_100000_deep(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text('{"cof": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(InputDataError, match="nested 100001 levels deep"):
        load_scenario(path)


def test_unreadable_and_unknown_scenarios(tmp_path):
    with pytest.raises(InputDataError, match="unknown scenario 'windy': expected one of static, calm, everyday, rough"):
        load_scenario("windy")
    with pytest.raises(InputDataError, match="no such scenario file"):
        load_scenario(tmp_path / "missing.json")
    with pytest.raises(InputDataError, match="missing key"):
        scenario_from_dict({"name": "bare"})
    with pytest.raises(InputDataError, match="step_s: key 'step_s': expected a control step from 0.001 to 10 s"):
        override(load_scenario(), "step_s", step_s=0)


KINDS = st.sampled_from(["uniform", "log_uniform", "constant", "x"])
json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(KINDS, inner, max_size=2),
    max_leaves=6,
)


@settings(max_examples=300)
@given(st.dictionaries(st.sampled_from(sorted(LIMITS) + ["name", "bogus"]), json_values, max_size=4))
def test_any_json_object_is_a_scenario_or_one_line(data):
    # Fuzzing: whatever a file holds, the reader gives a scenario or one SmdsError line.
    try:
        task = scenario_from_dict(data, "fuzz.json", base=load_scenario())
    except SmdsError as error:
        assert "\n" not in str(error) and str(error).startswith("fuzz.json")
    else:
        assert task.weight_gf.low > 0


@settings(max_examples=40)
@given(st.floats(0.01, 10.0), st.floats(1.0, 100.0), st.integers(0, 2**32 - 1))
def test_draws_stay_within_their_ends(low, span, seed):
    for kind in ("uniform", "log_uniform"):
        draws = Distribution(kind, low, low * span).sample(np.random.default_rng(seed), 200)
        assert draws.min() >= low and draws.max() <= low * span
    # log-uniform: the log is uniform, so its median sits at the geometric mean (within sampling error).
    many = Distribution("log_uniform", 0.07, 1.0).sample(np.random.default_rng(seed), 4000)
    assert np.median(np.log(many)) == pytest.approx(np.log(np.sqrt(0.07)), abs=0.15)
