"""The load and friction of the hold, and the least grip that holds, against a dense search over
the hold written out here (min-jerk acceleration, a rectangular bump, a step in friction)."""

import numpy as np
import pytest

from smds_cli.control.episodes import draw_episodes
from smds_cli.control.loads import CAUSES, holding_grip_gf, interval_bounds_gf, required_grip_gf, slide_cause
from smds_cli.control.scenarios import load_scenario
from tests.control.hold_cases import episodes as made


def _dense(episodes, k, start, end, samples=20001):
    """max of L / (2 mu_s) over [start, end] on a dense grid with the edges added."""
    t = np.linspace(start, end, samples)
    edges = [
        episodes.bump_time_s[k],
        episodes.bump_time_s[k] + episodes.bump_duration_s[k],
        episodes.friction_loss_time_s[k],
    ]
    t = np.sort(np.concatenate([t, [e for e in edges if start <= e <= end]]))
    s = np.clip(t / episodes.move_duration_s[k], 0, 1)
    a = episodes.move_distance_m[k] / episodes.move_duration_s[k] ** 2 * (60 * s - 180 * s**2 + 120 * s**3)
    bump = np.where((t >= edges[0]) & (t < edges[1]), episodes.bump_gf[k], 0.0)
    mu = episodes.cof[k] * np.where(t >= edges[2], 1 - episodes.friction_loss_fraction[k], 1)
    return np.max((episodes.weight_gf[k] * (1 + a / 9.80665) + bump) / (2 * mu))


@pytest.mark.parametrize("name", ["everyday", "rough", "static"])
def test_least_holding_grip_against_a_dense_search(name):
    task = load_scenario(name)
    episodes = draw_episodes(task, 11, 0, 40)
    rng = np.random.default_rng(3)
    start = rng.uniform(0, 1.5, 40)
    end = start + rng.uniform(0, 1.0, 40)
    found = holding_grip_gf(episodes, start, end)
    dense = np.array([_dense(episodes, k, start[k], end[k]) for k in range(40)])
    assert np.all(found >= dense * (1 - 1e-12))  # never below a sampled instant
    np.testing.assert_allclose(found, dense, rtol=2e-5)
    required = required_grip_gf(episodes, task)
    assert np.all(required >= episodes.slip_grip_gf * (1 - 1e-12))
    if name == "static":
        np.testing.assert_allclose(required, episodes.slip_grip_gf, rtol=1e-12)


def test_interval_bounds_are_never_below_the_interval():
    task = load_scenario("rough")
    episodes = draw_episodes(task, 12, 0, 30)
    starts = np.arange(0, 1.6, 0.01)
    bounds = interval_bounds_gf(episodes, starts, 0.01)
    for k in range(30):
        for j in range(0, starts.size, 7):
            assert bounds[k, j] >= _dense(episodes, k, starts[j], starts[j] + 0.01, 201) * (1 - 1e-12)


def test_a_slide_is_put_down_to_its_largest_share():
    # W 500 gf, mu_s 0.5 at a grip of 450 gf: 2 mu_s Fn = 450, so 50 gf of the weight is not held
    # ("weight"). With a 200 gf bump on at 0.3 s the bump's 200 gf is the largest share; after a
    # 40 % friction loss, 2 x 0.5 x 0.4 x 450 = 180 gf lost to friction beats the 50 gf.
    episodes = made(3, bump_gf=[0.0, 200.0, 0.0], bump_time_s=0.2, bump_duration_s=0.2,
                    friction_loss_fraction=[0.0, 0.0, 0.4], friction_loss_time_s=0.1)  # fmt: skip
    codes = slide_cause(episodes, np.arange(3), np.full(3, 0.3), np.full(3, 450.0))
    assert [CAUSES[c] for c in codes] == ["weight", "bump", "friction_loss"]
