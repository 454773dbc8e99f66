"""Episodes: the same object, disturbances and noise for an episode whatever the run's length or
split; the draws within the scenario's ends and at its probabilities; the sensor's noise model
worked by hand."""

import numpy as np
import pytest

from smds_cli.control.episodes import BLOCK_EPISODES, StepNoise, draw_episodes, hold_end_ms, latency_ms, measured
from smds_cli.control.scenarios import load_scenario, override


@pytest.fixture(scope="module")
def everyday():
    return load_scenario("everyday")


def _same(a, b):
    for name in ("number", "weight_gf", "cof", "crush_gf", "bump_gf", "friction_loss_time_s", "weight_noise"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_an_episode_is_the_same_in_any_run(everyday):
    whole = draw_episodes(everyday, 7, 0, 3 * BLOCK_EPISODES)
    _same(draw_episodes(everyday, 7, 0, 150), whole.take(slice(0, 150)))
    _same(draw_episodes(everyday, 7, 250, 260), whole.take(slice(250, 260)))
    assert not np.array_equal(draw_episodes(everyday, 8, 0, 150).weight_gf, whole.weight_gf[:150])


def test_a_changed_parameter_moves_no_other_draw(everyday):
    # Every parameter draws its uniforms whether used or not, so bumping every episode changes the
    # bumps only.
    base = draw_episodes(everyday, 3, 0, 500)
    bumped = draw_episodes(override(everyday, "test", bump_probability=1.0), 3, 0, 500)
    for name in ("weight_gf", "cof", "crush_gf", "friction_loss_fraction", "slip_latency_s", "weight_noise"):
        np.testing.assert_array_equal(getattr(base, name), getattr(bumped, name))
    assert (bumped.bump_gf > 0).all() and (base.bump_gf == 0).any()


def test_draws_within_their_ends_and_at_their_probabilities(everyday):
    episodes = draw_episodes(everyday, 5, 0, 20_000)
    assert episodes.weight_gf.min() >= 100 and episodes.weight_gf.max() <= 1000
    assert episodes.kinetic_ratio.min() >= 0.7 and episodes.kinetic_ratio.max() <= 0.9
    fragile = episodes.fragile
    assert episodes.crush_gf[fragile].max() <= 600 and episodes.crush_gf[~fragile].min() >= 300
    # Bernoulli draws: 20,000 x p within 4 standard deviations sqrt(n p (1 - p)).
    for flags, p in ((fragile, 0.2), (episodes.bump_gf > 0, 0.3), (episodes.friction_loss_fraction > 0, 0.2)):
        assert abs(flags.sum() - 20_000 * p) < 4 * np.sqrt(20_000 * p * (1 - p))
    bumped = episodes.bump_gf[episodes.bump_gf > 0]
    assert bumped.min() >= 10 and bumped.max() <= 300


def test_noise_of_an_episode_does_not_depend_on_the_others(everyday):
    whole = draw_episodes(everyday, 3, 0, 2 * BLOCK_EPISODES + 20)
    picked = np.array([5, 150, 210])
    full, alone = StepNoise(whole), StepNoise(whole.take(picked))
    active = np.arange(whole.size)
    for step in range(6):
        rows = full.draw(active)
        np.testing.assert_array_equal(alone.draw(np.arange(3)), rows[np.searchsorted(active, picked)])
        active = active[(active % 7 != step) | np.isin(active, picked)]  # others finish at random


def test_the_sensor_reads_force_plus_relative_and_absolute_noise():
    # "2 % + 2 gf": a draw of 1.5 standard deviations on 100 gf reads 100 (1 + 0.02 x 1.5) + 2 x 1.5 = 106 gf;
    # a draw of -2 on 0 gf reads -4 gf (the absolute term alone).
    task = override(load_scenario(), "test", noise_relative=0.02, noise_gf=2.0)
    assert measured(np.array([100.0, 0.0]), np.array([1.5, -2.0]), task).tolist() == pytest.approx([106.0, -4.0])


def test_the_hold_in_whole_ms(everyday):
    episodes = draw_episodes(everyday, 2, 0, 100)
    # move_duration_s + hold_s (1 s), rounded up to the ms: 0.8-1.6 s + 1 s.
    expected = np.ceil((episodes.move_duration_s + 1.0) * 1000 - 1e-6)
    np.testing.assert_array_equal(hold_end_ms(episodes, everyday), expected)
    np.testing.assert_array_equal(latency_ms(episodes), np.rint(episodes.slip_latency_s * 1000))
