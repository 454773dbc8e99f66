"""The hold's physics on cases with a closed-form answer, written out here from Newton's law for
an object between two fingers (relative acceleration g (L - 2 mu_k Fn) / W while it slides), for
both the fast path (hold.py) and the brute-force path (brute_force.py)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from smds_cli.control.brute_force import judge_hold
from tests.control.hold_cases import episodes, hold, plan, row, scenario

G_MM = 9806.65  # mm/s^2


def both(task, chosen, how):
    """The fast path's outcome and the brute force's verdict for episode 0."""
    return hold(task, chosen, how), judge_hold(row(task, chosen, how))


def test_a_constant_deficit_slides_half_a_t_squared():
    # W 500 gf, mu_s 0.5, grip 600 gf: the static capacity 2 mu_s Fn = 600 gf holds until the
    # friction halves at 0.1 s; then 2 mu_s Fn = 300 < 500 and the kinetic capacity is 0.8 x 300:
    # a = g (500 - 240) / 500 = 0.52 g, constant, so x = a (t - 0.1)^2 / 2.
    a = 0.52 * G_MM
    task = scenario(hold_s=0.5, drop_slide_mm=1e4)
    chosen = episodes(friction_loss_fraction=0.5, friction_loss_time_s=0.1)
    fast, brute = both(task, chosen, plan(600.0))
    expected = a * (1.0 - 0.1) ** 2 / 2  # the hold ends at 0.5 + 0.5 s: 2065 mm, not dropped (limit 1e4)
    assert fast.slide_mm[0] == pytest.approx(expected, rel=0.005)
    assert brute["slide_mm"] == pytest.approx(expected, rel=0.005)
    assert not fast.dropped[0] and not brute["dropped"]
    # Dropped when the slide passes 10 mm: t = sqrt(2 x 10 / a) = 62.6 ms after the loss.
    task = scenario(hold_s=0.5)
    fast, brute = both(task, chosen, plan(600.0))
    drop_s = 0.1 + math.sqrt(2 * 10 / a)
    assert fast.dropped[0] and brute["dropped"]
    assert fast.drop_s[0] == pytest.approx(drop_s, abs=0.0015) and brute["drop_s"] == pytest.approx(drop_s, abs=0.0015)
    assert fast.slip_s[0] == pytest.approx(0.1, abs=0.0011) and fast.cause[0] == 4  # friction_loss


def test_a_grip_that_catches_up_stops_the_slide_at_the_integral():
    # The friction is halved from the start (mu_s 0.25, mu_k 0.2); the grip ramps from 900 gf at
    # 1000 gf/s: a(t) = g (500 - 0.4 (900 + 1000 t)) / 500 = a0 - k t, a0 = 0.28 g, k = 0.8 g/s.
    # v = a0 t - k t^2 / 2 is 0 again at t = 2 a0 / k = 0.7 s, where x = 2 a0^3 / (3 k^2).
    a0, k = 0.28 * G_MM, 0.8 * G_MM
    expected = 2 * a0**3 / (3 * k**2)  # 224.3 mm
    task = scenario(hold_s=1.0, drop_slide_mm=1000.0)
    chosen = episodes(friction_loss_fraction=0.5, friction_loss_time_s=0.0)
    fast, brute = both(task, chosen, plan(900.0, 2000.0, rate_gfs=1000.0))
    assert fast.slide_mm[0] == pytest.approx(expected, rel=0.01)
    assert brute["slide_mm"] == pytest.approx(expected, rel=0.01)
    assert not fast.dropped[0] and not brute["dropped"]


def test_a_bump_slides_and_kinetic_friction_stops_it():
    # Grip 700 gf: the static capacity is 700 gf, the kinetic 560 gf. A 300 gf bump for 50 ms:
    # a1 = g (800 - 560) / 500 = 0.48 g for 0.05 s, then a2 = g (500 - 560) / 500 = -0.12 g until
    # it stops: x = a1 d^2 / 2 + (a1 d)^2 / (2 |a2|) = 0.003 g s^2 = 29.4 mm.
    expected = 0.48 * 0.05**2 / 2 * G_MM + (0.48 * 0.05) ** 2 / (2 * 0.12) * G_MM
    task = scenario(hold_s=1.0, drop_slide_mm=100.0)
    chosen = episodes(bump_gf=300.0, bump_time_s=0.2, bump_duration_s=0.05)
    fast, brute = both(task, chosen, plan(700.0))
    # within 2 %: the sub-steps see the bump's edges at their ends, half a ms early or late
    assert fast.slide_mm[0] == pytest.approx(expected, rel=0.02)
    assert brute["slide_mm"] == pytest.approx(expected, rel=0.02)
    assert fast.cause[0] == -1 and fast.slip_s[0] == pytest.approx(0.2, abs=0.0011)
    # The same bump on a grip of 600 gf (kinetic 480 < 500 gf): nothing stops the slide.
    fast, brute = both(scenario(hold_s=1.0), chosen, plan(600.0))
    assert fast.dropped[0] and brute["dropped"] and fast.cause[0] == 3  # bump


def test_a_grip_that_holds_never_slides():
    # Static: 2 mu_s Fn = 501 gf >= W = 500 gf at every instant, with every disturbance absent.
    fast, brute = both(scenario(), episodes(), plan(501.0))
    assert fast.slide_mm[0] == 0 and np.isnan(fast.slip_s[0]) and brute["slip_s"] is None


def test_the_actuator_ramps_at_its_rate():
    # 500 gf to 800 gf at 1000 gf/s: 0.3 s of ramp, then 0.7 s flat over a 1 s hold:
    # integral 500 x 0.3 + 1000 x 0.3^2 / 2 + 800 x 0.7 = 755 gf s, mean 755 gf, peak 800 gf.
    task = scenario(hold_s=0.5)
    fast = hold(task, episodes(weight_gf=100.0), plan(500.0, 800.0, rate_gfs=1000.0))
    assert fast.impulse_gfs[0] == pytest.approx(755.0) and fast.mean_grip_gf[0] == pytest.approx(755.0)
    assert fast.peak_grip_gf[0] == pytest.approx(800.0)


@pytest.mark.parametrize(("latency_s", "dropped"), [(0.03, False), (0.05, False), (0.07, True), (0.09, True)])
def test_the_slip_latency_decides_whether_a_fast_servo_catches_a_slide(latency_s, dropped):
    # The constant deficit of the first test (a = 0.52 g from 0.1 s); the sensor reports the
    # slide once it is faster than 2 mm/s (t = 2 / a = 0.4 ms in) and a latency later; a servo
    # that grows the grip e-fold every ms (1000 / s, every 1 ms, no rate limit) stops it within a
    # few ms of that. It is dropped iff a (t + latency)^2 / 2 > 10 mm: latency > 62.2 ms.
    a = 0.52 * G_MM
    seen_mm = a * (2.0 / a + latency_s) ** 2 / 2
    assert (seen_mm > 10) == dropped
    task = scenario(hold_s=0.5, hold_step_s=0.001, grip_limit_gf=1e6)
    chosen = episodes(friction_loss_fraction=0.5, friction_loss_time_s=0.1, slip_latency_s=latency_s)
    fast, brute = both(task, chosen, plan(600.0, gain_per_s=1000.0, rate_gfs=1e9))
    assert fast.dropped[0] == dropped and brute["dropped"] == dropped
    if not dropped:
        # Once seen (at the next ms), the grip grows e-fold a ms: the kinetic capacity 0.4 Fn makes
        # the deceleration pass 2 g within 2 ms and 8 g within 3, so the slide (at v = a t, about
        # 0.2 m/s) goes on by less than v x 3 ms + v^2 / (2 x 8 g), under 1 mm.
        # Both paths read the sensor at the end of each ms: seen up to 1 ms late, v x 1 ms more.
        v = a * (2.0 / a + latency_s) / 1000  # m/s
        bound = seen_mm + (v * 0.001 + v * 0.003 + v**2 / (2 * 8 * 9.80665)) * 1000
        assert seen_mm < fast.slide_mm[0] < bound and seen_mm < brute["slide_mm"] < bound


def test_feedback_without_latency_or_rate_limit_never_loses_a_feasible_object():
    # Any step disturbance a grip within the hand's limit can hold (a bump, a friction loss of up
    # to half): a servo that reads the slip at once, every ms, and grows the grip 35 % per ms with
    # no rate limit catches every slide within a few ms, long before 10 mm.
    rng = np.random.default_rng(7)
    n = 400
    chosen = episodes(
        n,
        weight_gf=rng.uniform(100, 1000, n),
        cof=rng.uniform(0.2, 1.0, n),
        kinetic_ratio=rng.uniform(0.7, 0.9, n),
        bump_gf=rng.uniform(0, 400, n),
        bump_time_s=rng.uniform(0, 0.8, n),
        bump_duration_s=rng.uniform(0.01, 0.3, n),
        friction_loss_fraction=rng.uniform(0, 0.5, n),
        friction_loss_time_s=rng.uniform(0, 0.8, n),
        slip_latency_s=0.0,
    )
    task = scenario(hold_s=0.5, hold_step_s=0.001, grip_limit_gf=1e6)
    start = chosen.weight_gf / (2 * chosen.cof)  # the slip grip: the least that lifts it
    fast = hold(task, chosen, plan(start, gain_per_s=300.0, rate_gfs=1e9, count=n))
    assert (fast.slide_mm > 0).mean() > 0.9  # nearly every episode slides at least once
    assert not fast.dropped.any() and fast.slide_mm.max() < 1.0


def _servo_slide_mm(kinetic_ratio: float, latency_s: float) -> tuple[float, float]:
    """The slide of the friction loss below (mu_s 0.5 -> 0.4 at 0.1 s, W 500 gf, grip 600 gf) under
    pr2_gripper_sensor's servo (x 1.002 per ms, gamma = ln 1.002 / 1 ms), worked in closed form.

    From the loss, a0 = g (500 - 2 mu_k 600) / 500; the sensor first reads v > 2 mm/s at the end
    of the ms in which v passes 2 (6 ms at a0 = 0.04 g, 1 ms at 0.232 g), and the servo sees that
    reading a latency later, at tau = 0, with v_s = a0 t_s, x_s = a0 t_s^2 / 2. Then
    Fn = 600 e^(gamma tau), a = A - B e^(gamma tau) (A = g, B = g 2 mu_k 600 / 500),
    v = v_s + A tau - B / gamma (e^(gamma tau) - 1), x = x_s + v_s tau + A tau^2 / 2
    - B / gamma ((e^(gamma tau) - 1) / gamma - tau); the slide ends where v = 0 again (a root).
    Returns (the whole slide in mm, the time from the loss to 10 mm of slide in s, NaN if never);
    keeps in ``sensed_s`` when the slide passes 2 mm/s and falls back under it (s after the loss)."""
    gamma = math.log(1.002) / 0.001
    mu_k = 0.4 * kinetic_ratio
    a0 = G_MM * (500 - 2 * mu_k * 600) / 500
    seen_s = math.ceil(2.0 / a0 * 1000) / 1000 + latency_s
    v_s, x_s = a0 * seen_s, a0 * seen_s**2 / 2
    big_a, big_b = G_MM, G_MM * 2 * mu_k * 600 / 500

    def speed(tau):
        return v_s + big_a * tau - big_b / gamma * (math.exp(gamma * tau) - 1)

    def slide(tau):
        return x_s + v_s * tau + big_a * tau**2 / 2 - big_b / gamma * ((math.exp(gamma * tau) - 1) / gamma - tau)

    stop = brentq(speed, math.log(big_a / big_b) / gamma, 5.0)
    _servo_slide_mm.sensed_s = seen_s - latency_s, brentq(lambda tau: speed(tau) - 2.0, 0.0, stop) + seen_s
    if slide(stop) < 10:
        return slide(stop), math.nan
    ten = math.sqrt(2 * 10 / a0) if x_s >= 10 else seen_s + brentq(lambda tau: slide(tau) - 10, 0.0, stop)
    return slide(stop), ten


@pytest.mark.parametrize("latency_s", [0.06, 0.1])
def test_the_default_servo_saves_a_slow_slide_that_open_loop_drops(latency_s):
    # mu_k = mu_s (kinetic_ratio 1): after the loss a0 = 0.04 g, and open-loop the slide passes
    # 10 mm sqrt(2 x 10 / a0) = 226 ms after it. pr2's servo, seen 66-106 ms after the loss, raises
    # the grip the 4.2 % it needs in 20 ms and stops the slide at 2.5 mm (60 ms) or 5.1 mm (100 ms),
    # _servo_slide_mm's closed form. The grip changes once a ms (1 ms control step, no rate limit).
    expected, _ = _servo_slide_mm(1.0, latency_s)
    assert expected < 10
    chosen = episodes(kinetic_ratio=1.0, friction_loss_fraction=0.2, friction_loss_time_s=0.1, slip_latency_s=latency_s)
    task = scenario(hold_s=0.5, hold_step_s=0.001)
    open_loop, brute_open = both(task, chosen, plan(600.0))
    assert open_loop.dropped[0] and brute_open["dropped"]
    assert open_loop.drop_s[0] == pytest.approx(0.1 + math.sqrt(2 * 10 / (0.04 * G_MM)), abs=0.0015)
    fast, brute = both(task, chosen, plan(600.0, gain_per_s=math.log(1.002) / 0.001, rate_gfs=1e9))
    assert not fast.dropped[0] and not brute["dropped"]
    # within 4 %: the closed form grows the grip continuously, the servo by x 1.002 at each ms's start
    assert fast.slide_mm[0] == pytest.approx(expected, rel=0.04)
    assert brute["slide_mm"] == pytest.approx(expected, rel=0.04)
    # The scenario's own servo (every 10 ms, 3000 gf/s): the grip lags the per-ms one by at most
    # 10 ms at under 50 mm/s, 0.5 mm more; still saved.
    default = scenario(hold_s=0.5)
    fast, brute = both(default, chosen, plan(600.0, gain_per_s=math.log(1.002) / 0.001))
    assert not fast.dropped[0] and not brute["dropped"] and fast.slide_mm[0] < expected + 0.6


@pytest.mark.parametrize("latency_s", [0.06, 0.1])
def test_the_default_servo_cannot_save_a_slide_under_kinetic_friction(latency_s):
    # The same loss with mu_k = 0.8 mu_s: a0 = 0.232 g, and the grip must rise 30 % before the slide
    # even stops accelerating (132 ms of the servo); the closed form slides 69 mm (60 ms) or 104 mm
    # (100 ms) in all and passes 10 mm 94 ms after the loss (at 100 ms, before it is even seen).
    whole, ten_s = _servo_slide_mm(0.8, latency_s)
    assert whole > 10
    chosen = episodes(friction_loss_fraction=0.2, friction_loss_time_s=0.1, slip_latency_s=latency_s)
    servo = plan(600.0, gain_per_s=math.log(1.002) / 0.001, rate_gfs=1e9)
    task = scenario(hold_s=0.5, hold_step_s=0.001)
    fast, brute = both(task, chosen, servo)
    assert fast.dropped[0] and brute["dropped"]
    assert fast.drop_s[0] == pytest.approx(0.1 + ten_s, abs=0.002)
    fast, brute = both(scenario(hold_s=0.5, hold_step_s=0.001, drop_slide_mm=1e4), chosen, servo)
    assert fast.slide_mm[0] == pytest.approx(whole, rel=0.04) and brute["slide_mm"] == pytest.approx(whole, rel=0.04)


@pytest.mark.parametrize("start_s", [0.2, 1.5069173924631938, 0.1 + 1 / 3, 0.7 + 1e-7])
@pytest.mark.parametrize(("disturbance", "code"), [("bump", 3), ("friction_loss", 4)])
def test_a_slide_that_a_step_disturbance_starts_is_put_down_to_it(start_s, disturbance, code):
    # Still (no carry), grip 600 gf on W 500 gf at mu_s 0.5: only the step starts the slide,
    # a 200 gf bump (L = 700 > 600 gf) or a friction loss of a half (2 mu_s Fn = 300 < 500 gf),
    # at an instant that is not a whole ms. Its share of L - 2 mu_s Fn is the only positive one,
    # so the cause is the step's: bump (3) or friction_loss (4), never the carry (2) that a
    # slide's onset rounded a hair before the step would give.
    values = {"bump": {"bump_gf": 200.0, "bump_time_s": start_s, "bump_duration_s": 1.0}}
    values["friction_loss"] = {"friction_loss_fraction": 0.5, "friction_loss_time_s": start_s}
    fast = hold(scenario(hold_s=2.0), episodes(**values[disturbance]), plan(600.0))
    assert fast.dropped[0] and fast.cause[0] == code
    assert fast.slip_s[0] == pytest.approx(start_s, abs=1e-9)
