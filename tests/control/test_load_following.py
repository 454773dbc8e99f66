"""The load follower (hybrid:POLICY) in the hold, on cases worked here from its definition: the
command at each control step is max(the lift-off command, Ft_read / (2 mu_est) + margin) plus
what the servo has added, or the servo's growth of the last command while it senses slip; Ft is
the load while the object is held and 2 mu_k Fn while it slides; the readings' noise is the
documented stream. The carry's load is written out from the minimum-jerk
profile (x = D (10 s^3 - 15 s^4 + 6 s^5)), not taken from the code."""

import numpy as np
import pytest

from smds_cli.control.brute_force import judge_hold
from smds_cli.control.controllers import FixedMargin
from smds_cli.control.episodes import draw_episodes, hold_reading_draws
from smds_cli.control.scenarios import load_scenario
from tests.control.hold_cases import episodes, hold, plan, row, scenario
from tests.control.test_hold import _servo_slide_mm

G = 9.80665
FIXED_02 = FixedMargin("fixed:0.2", 0.2)


def carry_load_gf(weight_gf, distance_m, duration_s, time_s):
    """W (1 + a / g), a = D / T^2 (60 s - 180 s^2 + 120 s^3) during the move, 0 after."""
    s = np.clip(np.asarray(time_s) / duration_s, 0, 1)
    return weight_gf * (1 + distance_m / duration_s**2 * (60 * s - 180 * s**2 + 120 * s**3) / G)


def follower(command_gf=600.0, gain_per_s=None, cof_estimate=0.5):
    # W 500 gf at mu_s 0.5, lifted with the command 600 gf (fixed:0.2 of the slip grip 500 gf); no rate limit
    return plan(600.0, command_gf, gain_per_s, rate_gfs=1e9, cof_estimate=cof_estimate, policy=FIXED_02)


def margin(ft, fn):
    return 0.2 * fn


def test_a_follower_holds_a_carry_that_its_lift_off_grip_drops():
    # A carry of 0.3 m in 0.8 s peaks at 10 / sqrt(3) x 0.3 / 0.64 / g = 0.276 g: the load reaches
    # 638 gf, past the open-loop capacity 2 x 0.5 x 600 = 600 gf; a slide under mu_k = 0.8 mu_s
    # does not stop and drops. The follower (no noise) commands 1.2 L(t_k) at every 10 ms step;
    # the load rises less than 4 % in a step, under its 20 %, so nothing slides, and its grip
    # peaks at 1.2 max_k L(t_k) (the steps t_k = 0, 0.01, ... of the 1.8 s hold).
    task = scenario(hold_s=1.0, noise_relative=0.0, noise_gf=0.0)
    chosen = episodes(move_distance_m=0.3, move_duration_s=0.8)
    open_loop = hold(task, chosen, plan(600.0))
    assert open_loop.dropped[0] and judge_hold(row(task, chosen, plan(600.0)))["dropped"]
    fast = hold(task, chosen, follower())
    steps = np.arange(180) * 0.01
    commands = np.maximum(600.0, 1.2 * carry_load_gf(500, 0.3, 0.8, steps))
    assert not fast.dropped[0] and fast.slide_mm[0] == 0
    assert fast.peak_grip_gf[0] == pytest.approx(commands.max(), rel=1e-12)
    assert fast.mean_grip_gf[0] == pytest.approx(commands.mean(), rel=1e-9)  # each command held 10 ms
    brute = judge_hold(row(task, chosen, follower()), margin=margin)
    assert not brute["dropped"] and brute["peak_grip_gf"] == pytest.approx(commands.max(), rel=1e-12)


def test_a_followers_readings_carry_the_sensors_noise():
    # The same carry with the sensor's 2 % + 2 gf: the reading at step k is L (1 + 0.02 z_k) + 2 z_k
    # with z_k the episode's draw in its block's stream SeedSequence(seed, spawn_key=(block, 2)),
    # standard_normal((steps, 100))[k, episode % 100], drawn here with numpy directly.
    task = scenario(hold_s=1.0)
    chosen = episodes(move_distance_m=0.3, move_duration_s=0.8)
    sequence = np.random.SeedSequence(int(chosen.seed), spawn_key=(0, 2))
    z = np.random.Generator(np.random.PCG64(sequence)).standard_normal((180, 100))[:, int(chosen.number[0]) % 100]
    load = carry_load_gf(500, 0.3, 0.8, np.arange(180) * 0.01)
    commands = np.maximum(600.0, 1.2 * (load * (1 + 0.02 * z) + 2.0 * z))
    fast = hold(task, chosen, follower())
    assert not fast.dropped[0]
    assert fast.peak_grip_gf[0] == pytest.approx(commands.max(), rel=1e-12)
    assert fast.mean_grip_gf[0] == pytest.approx(commands.mean(), rel=1e-9)
    assert judge_hold(row(task, chosen, follower()), margin=margin)["peak_grip_gf"] == pytest.approx(commands.max())


def test_a_follower_never_lets_go_of_a_sliding_object():
    # The friction halves at 0.1 s (mu_s 0.25, mu_k 0.2): the object slides at a = g (500 - 0.4 x
    # 600) / 500 = 0.52 g and the fingers then carry only 2 mu_k Fn = 240 gf; read with the lift's
    # stale mu_est 0.5 the follower's feed-forward is 1.2 x 240 = 288 gf. Its command stays at the
    # lift-off 600 gf (without that floor it would release the object), so it slides as open-loop
    # does and drops sqrt(2 x 10 mm / 0.52 g) = 62.6 ms after the loss.
    task = scenario(hold_s=0.5, noise_relative=0.0, noise_gf=0.0)
    chosen = episodes(friction_loss_fraction=0.5, friction_loss_time_s=0.1)
    fast = hold(task, chosen, follower())
    assert fast.dropped[0] and fast.drop_s[0] == pytest.approx(0.1 + np.sqrt(2 * 10 / (0.52 * G * 1000)), abs=0.0015)
    assert fast.peak_grip_gf[0] == 600.0 and fast.mean_grip_gf[0] == pytest.approx(600.0, rel=1e-12)
    brute = judge_hold(row(task, chosen, follower()), margin=margin)
    assert brute["dropped"] and brute["peak_grip_gf"] == 600.0


def test_a_follower_reads_the_kinetic_friction_while_sliding():
    # mu_k = mu_s = 0.5, grip 600 gf (fixed:0.2 of the 500 gf slip grip). A 150 gf bump from 101 to
    # 115 ms: L = 650 > 600 gf, the object slides at a1 = g (650 - 600) / 500 = 0.1 g for 9 ms. At
    # the step of 110 ms it is sliding and the fingers carry 2 mu_k Fn = 600 gf, not the 650 gf
    # load: the follower commands 1.2 x 600 = 720 gf (had it read the load, 780 gf). The slide
    # slows at a2 = g (650 - 720) / 500 = -0.14 g to the bump's end, then at a3 = g (500 - 720) /
    # 500 = -0.44 g until it stops: 0.067 mm. From 120 ms the load is 500 gf, the command 600 gf.
    task = scenario(hold_s=1.0, noise_relative=0.0, noise_gf=0.0)
    chosen = episodes(kinetic_ratio=1.0, bump_gf=150.0, bump_time_s=0.101, bump_duration_s=0.014)
    a1, a2, a3 = (0.1 * G * 1000, -0.14 * G * 1000, -0.44 * G * 1000)
    v1 = a1 * 0.009
    v2 = v1 + a2 * 0.005
    expected = a1 * 0.009**2 / 2 + v1 * 0.005 + a2 * 0.005**2 / 2 + v2**2 / (2 * -a3)
    fast = hold(task, chosen, follower())
    assert fast.peak_grip_gf[0] == pytest.approx(720.0, rel=1e-12) and not fast.dropped[0]
    assert fast.mean_grip_gf[0] == pytest.approx((600.0 * 1.5 + 120.0 * 0.01) / 1.5, rel=1e-9)  # the 1.5 s hold
    # within 10 %: the fast path takes the acceleration as linear across each ms, so the grip's
    # jump at 110 ms (no rate limit here) and the bump's end at 115 ms are each spread over a ms
    assert fast.slide_mm[0] == pytest.approx(expected, rel=0.1)
    fine = judge_hold(row(task, chosen, follower()), 100, margin=margin)
    assert fine["peak_grip_gf"] == pytest.approx(720.0, rel=1e-12) and not fine["dropped"]
    assert fine["slide_mm"] == pytest.approx(expected, rel=0.01)


def test_the_readings_are_the_same_in_any_unit_and_any_length():
    # Common random numbers: episode i's draw at step k does not depend on which other episodes are
    # drawn with it, nor on how many steps are.
    task = load_scenario("everyday")
    whole = hold_reading_draws(draw_episodes(task, 4, 0, 250), 200)
    part = hold_reading_draws(draw_episodes(task, 4, 130, 170), 50)
    np.testing.assert_array_equal(part, whole[130:170, :50])
    assert np.corrcoef(whole[:, 0], whole[:, 1])[0, 1] == pytest.approx(0, abs=0.2)


def test_a_followers_servo_grows_its_command():
    # test_hold's slow slide (mu_k = mu_s, the friction 20 % lower from 0.1 s, a0 = 0.04 g): the
    # follower reads 500 gf while held (1.2 x 500 = 600 gf, its floor) and 2 mu_k Fn = 480 gf
    # while sliding (576 gf, under the floor) until the servo sees the slip; then its command
    # grows x 1.002 a ms as the open-loop grip with the servo does: the same closed-form slide
    # (2.5 mm at 60 ms latency). Once the slip is no longer sensed it keeps the servo's share.
    expected, _ = _servo_slide_mm(1.0, 0.06)
    task = scenario(hold_s=0.5, hold_step_s=0.001, noise_relative=0.0, noise_gf=0.0)
    chosen = episodes(kinetic_ratio=1.0, friction_loss_fraction=0.2, friction_loss_time_s=0.1, slip_latency_s=0.06)
    how = follower(gain_per_s=np.log(1.002) / 0.001)
    fast = hold(task, chosen, how)
    assert not fast.dropped[0] and fast.slide_mm[0] == pytest.approx(expected, rel=0.04)
    brute = judge_hold(row(task, chosen, how), margin=margin)
    assert not brute["dropped"] and brute["slide_mm"] == pytest.approx(expected, rel=0.04)
    # The grip it keeps, and then holds: 600 x 1.002^n after the n ms the slide was faster than
    # 2 mm/s (each such reading seen once, a latency late), by the closed form's speed (+-1 ms).
    first, last = _servo_slide_mm.sensed_s
    n = (last - first) * 1000
    for peak in (fast.peak_grip_gf[0], brute["peak_grip_gf"]):
        assert 600 * 1.002 ** (n - 1.5) < peak < 600 * 1.002 ** (n + 1.5)
    assert fast.mean_grip_gf[0] > 0.6 * fast.peak_grip_gf[0] + 0.4 * 600  # held to the end, not let go
