"""One controller on many episodes: the paper's closed loop (Table 6) and lifting derivation
(Table 7) come out of the benchmark's lift when the scenario is the paper's; the hold's command
from the noisy weight reading, worked by hand; reactive and oracle against their closed forms and
a brute-force search; crushing judged on the largest grip."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from smds_cli.control.closed_loop import simulate_grasp
from smds_cli.control.controllers import FuzzyMargin, MarginController, parse_controller
from smds_cli.control.episodes import draw_episodes
from smds_cli.control.grasping import Liftoff
from smds_cli.control.hold import HoldOutcome
from smds_cli.control.scenarios import load_scenario, override
from smds_cli.control.simulation import combine, grasp_trace, simulate
from smds_cli.datasets import dataset_path
from smds_cli.trials.margins import round_half_away, safety_margin_pct
from tests.control.hold_cases import episodes as made_episodes


@pytest.fixture(scope="module")
def paper_scenario():
    """The paper's setting: CoF 0.21, the 900 gf weight limit of Figure 11, no noise, no disturbance,
    nothing fragile."""
    task = override(load_scenario("static"), "paper", weight_gf=900, cof=0.21, noise_relative=0, noise_gf=0)
    return override(task, "paper", crush_gf=1e7, fragile_fraction=0)


@pytest.fixture(scope="module")
def paper(paper_system):
    return MarginController("paper", FuzzyMargin("paper", paper_system))


def test_table6_from_the_benchmark_loop(paper, paper_scenario):
    trace = grasp_trace(paper, draw_episodes(paper_scenario, 1, 0, 1), paper_scenario)
    table6 = pd.read_csv(dataset_path("paper", "table6_closed_loop.csv"), comment="#").iloc[1:]
    first = trace.iloc[: len(table6)]
    assert first["time_s"].tolist() == pytest.approx(table6["time_s"].tolist())
    # Table 6, Sm_s and Sm% at t = 0.2 ... 2 s: 21 21 21 21 21 22 22 23 23 24 / 106 51 34 25 20 17 15 13 12 11
    assert round_half_away(first["sm_gf"].to_numpy()).tolist() == table6["sm_gf"].tolist()
    sm_pct = safety_margin_pct(first["sm_gf"], first["ft_gf"], 0.21)
    assert round_half_away(sm_pct).tolist() == table6["sm_pct"].tolist()
    # Ft_s and Fn_s within 2 gf, as closed_loop reproduces them (the paper's Simulink rounding).
    assert np.max(np.abs(first["fn_gf"].to_numpy() - table6["fn_gf"].to_numpy())) <= 2
    assert np.max(np.abs(first["ft_gf"].to_numpy() - table6["ft_gf"].to_numpy())) <= 2


def test_loop_is_the_closed_loop_until_lift_off(paper, paper_scenario, paper_system):
    # Another implementation: control.closed_loop runs the same Figure 11 loop to the 900 gf limit.
    episodes = draw_episodes(paper_scenario, 1, 0, 1)
    trace = grasp_trace(paper, episodes, paper_scenario)
    series = simulate_grasp(paper_system, [0.21]).iloc[1:]
    np.testing.assert_allclose(trace["fn_gf"], series["fn_gf"].iloc[: len(trace)], rtol=1e-12)
    outcome = simulate(paper, episodes, paper_scenario)
    # The closed loop stops before the state past its 900 gf limit: its last row's grip plus the
    # margin added there (Ft_s = 958 gf) is the grip the benchmark lifts with.
    last = series.iloc[-1]
    assert outcome.liftoff_grip_gf[0] == pytest.approx(last["fn_gf"] + last["sm_gf"], rel=1e-12)
    assert outcome.steps[0] == len(series) and outcome.liftoff_s[0] == pytest.approx(6.4)
    # Nothing disturbs the hold, and the grip only grows to the command: no slide, no drop.
    assert outcome.slide_mm[0] == 0 and not outcome.dropped[0] and outcome.cause[0] == "none"


def test_table7_is_the_held_margin(paper, paper_scenario, paper_lift_table):
    # Without noise the slip grip at lift-off is estimated exactly, so the hold's command is the
    # slip grip plus the lifting derivation's Sm (Table 7); a hand of 7000 gf lifts all 20 objects.
    scenario = override(paper_scenario, "paper", grip_limit_gf=7000)
    published = paper_lift_table
    episodes = dataclasses.replace(
        draw_episodes(scenario, 1, 0, 20),
        weight_gf=published["weight_gf"].to_numpy(float),
        cof=published["cof"].to_numpy(float),
    )
    outcome = simulate(paper, episodes, scenario)
    margin = outcome.command_gf - episodes.slip_grip_gf
    differ = round_half_away(margin) != published["sm_gf"].to_numpy()
    # 19 of 20 cells as printed; 900 gf / 0.75 evaluates to 125.91, printed 125.
    assert published[differ][["weight_gf", "cof"]].values.tolist() == [[900, 0.75]]
    assert margin[differ][0] == pytest.approx(125.91, abs=0.005)


def test_the_hold_command_comes_from_the_noisy_weight_reading():
    # fixed:0.2 on W = 500 gf, mu 0.5, the sensor's noise 2 % + 2 gf with the lift-off weight's
    # draw set to +2 (the lift's own draws are the stream's). Worked by hand: the hand reads
    # W_read = 500 (1 + 0.02 x 2) + 2 x 2 = 524 gf, and estimates the slip grip as W_read times
    # Fn_read / Ft_read of the last slip point; it commands 1.2 times that estimate.
    scenario = override(load_scenario("static"), "noisy", noise_relative=0.02, noise_gf=2.0)
    episodes = made_episodes(weight_noise=2.0)
    controller = parse_controller("fixed:0.2")
    trace = grasp_trace(controller, episodes, scenario)
    last = trace.iloc[-1]
    expected = 1.2 * 524.0 * last["fn_gf"] / last["ft_gf"]
    assert simulate(controller, episodes, scenario).command_gf[0] == pytest.approx(expected, rel=1e-12)


def _lift(peak: float) -> Liftoff:
    one = np.ones(1)
    nan = one * np.nan
    return Liftoff(one > 0, one * 1.0, one.astype(int), one * 300, one * 300, one * peak, one * 100, nan, one, nan)


def _hold(mean: float, peak: float) -> HoldOutcome:
    one = np.ones(1)
    nan = one * np.nan
    return HoldOutcome(one < 0, nan, one * 0, nan, -one.astype(int), one * mean, one * peak, one * mean, nan)


@pytest.mark.parametrize(
    ("lift_peak", "hold_mean", "hold_peak", "crushed"),
    [(500.0, 300.0, 350.0, True), (300.0, 320.0, 450.0, True), (300.0, 350.0, 380.0, False)],
    ids=["the-lift-passes-the-limit", "the-hold-peaks-past-it", "never-past-it"],
)
def test_crushing_is_judged_on_the_largest_grip(lift_peak, hold_mean, hold_peak, crushed):
    # A crush limit of 400 gf: crushed when the grip is ever above it, in the lift or in the hold,
    # whatever the grip held on average (300-350 gf, under the limit in every case).
    outcome = combine(_lift(lift_peak), _hold(hold_mean, hold_peak), np.array([400.0]))
    assert outcome.crushed[0] == crushed and outcome.peak_grip_gf[0] == max(lift_peak, hold_peak)
    assert outcome.held_grip_gf[0] == hold_mean


def test_reactive_lifts_when_its_exponential_grip_reaches_the_slip_grip():
    # Romano et al.'s servo: 1.002 per 1 ms tick, 20 gf at first. The grip 20 x 1.002^(t / 1 ms)
    # reaches the slip grip S at t = ln(S / 20) / ln(1.002) ms (under the actuator's 3000 gf/s:
    # its rate 2 S / s is below it for S < 1500 gf).
    scenario = load_scenario("static")
    weights = np.array([100.0, 300.0, 600.0])
    episodes = made_episodes(3, weight_gf=weights, cof=0.4)
    outcome = simulate(parse_controller("reactive"), episodes, scenario)
    slip = weights / 0.8
    np.testing.assert_allclose(outcome.liftoff_s, np.log(slip / 20) / np.log(1.002) / 1000, rtol=1e-9)
    np.testing.assert_allclose(outcome.liftoff_grip_gf, slip, rtol=1e-12)
    # In the hold the servo goes on for the latency: its steps at 0, 10, ..., 60 ms read readings
    # 60 ms old, from lift-off or before, when the object still slipped: seven steps of 1.002^10.
    np.testing.assert_allclose(outcome.peak_grip_gf, slip * 1.002**70, rtol=1e-9)


def _least_holding_grip(episodes, scenario, samples=200001):
    """max over the hold of L(t) / (2 mu_s(t)) on a dense grid, from the model written out here:
    L = W (1 + a / g) + bump, a from x = D (10 s^3 - 15 s^4 + 6 s^5), mu_s falling by f at t_f."""
    out = []
    for k in range(episodes.size):
        end = np.ceil((episodes.move_duration_s[k] + scenario.hold_s) * 1000 - 1e-6) / 1000
        t = np.sort(
            np.concatenate([np.linspace(0, end, samples), [episodes.bump_time_s[k], episodes.friction_loss_time_s[k]]])
        )
        s = np.clip(t / episodes.move_duration_s[k], 0, 1)
        a = episodes.move_distance_m[k] / episodes.move_duration_s[k] ** 2 * (60 * s - 180 * s**2 + 120 * s**3)
        start, length = episodes.bump_time_s[k], episodes.bump_duration_s[k]
        load = episodes.weight_gf[k] * (1 + a / 9.80665) + np.where(
            (t >= start) & (t < start + length), episodes.bump_gf[k], 0
        )
        mu = episodes.cof[k] * np.where(
            t >= episodes.friction_loss_time_s[k], 1 - episodes.friction_loss_fraction[k], 1
        )
        out.append(np.max(load / (2 * mu)))
    return np.array(out)


def test_the_oracle_holds_the_least_grip_that_holds():
    # The truth: a dense search over the hold, written out above. The oracle holds it (to the
    # grid's precision) and never slides; 0.5 % less than it lets some object slide.
    scenario = load_scenario("rough")
    episodes = draw_episodes(scenario, 4, 0, 60)
    truth = _least_holding_grip(episodes, scenario)
    outcome = simulate(parse_controller("oracle"), episodes, scenario)
    within = truth <= scenario.grip_limit_gf
    np.testing.assert_allclose(outcome.liftoff_grip_gf[within], truth[within], rtol=1e-6)
    assert np.all(outcome.liftoff_grip_gf[within] >= truth[within] * (1 - 1e-12))
    assert np.all(outcome.slide_mm[within] == 0) and not outcome.dropped[within].any()
    assert np.all(outcome.liftoff_s[outcome.lifted] <= scenario.step_s)


@pytest.mark.parametrize("label", ["paper", "fixed:0.3", "human", "hybrid:paper", "reactive"])
def test_controllers_stay_within_the_hand(label):
    scenario = load_scenario("everyday")
    episodes = draw_episodes(scenario, 5, 0, 1000)
    outcome = simulate(parse_controller(label), episodes, scenario)
    assert np.nanmax(outcome.peak_grip_gf) <= scenario.grip_limit_gf * (1 + 1e-12)
    # An object whose slip grip is beyond the hand's limit is never lifted; every other one is.
    np.testing.assert_array_equal(outcome.lifted, episodes.slip_grip_gf <= scenario.grip_limit_gf)
    assert np.all(outcome.peak_grip_gf[outcome.lifted] >= outcome.liftoff_grip_gf[outcome.lifted])
    assert set(outcome.cause[~outcome.lifted]) <= {"never_lifted", "crushed"}


def test_reactive_meets_the_actuators_rate_on_heavy_slippery_objects():
    # Its grip grows at 1.998 x grip per s until that is the actuator's 3000 gf/s, at 3000 / 1.998
    # = 1501.5 gf; then linearly at 3000 gf/s. A slip grip of 2000 gf is reached at
    # ln(1501.5 / 20) / 1.998 + (2000 - 1501.5) / 3000 s.
    gain = np.log(1.002) / 0.001
    knee = 3000 / gain
    outcome = simulate(parse_controller("reactive"), made_episodes(weight_gf=800.0, cof=0.2), load_scenario("static"))
    expected = np.log(knee / 20) / gain + (2000 - knee) / 3000
    assert outcome.liftoff_s[0] == pytest.approx(expected, rel=1e-9)
    assert outcome.liftoff_grip_gf[0] == pytest.approx(2000.0)
