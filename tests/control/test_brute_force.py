"""The fast path against the brute force, on the benchmark's own rows: every lifted episode of a
run re-judged from its row of --episodes-out alone (which so carries all it takes) by the per-ms
integration of brute_force.py must get the same verdict."""

import numpy as np
import pytest

from smds_cli.control.benchmark import run_benchmark
from smds_cli.control.brute_force import HOLD_COLUMNS, judge_hold
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers
from smds_cli.control.scenarios import load_scenario, override

CONTROLLERS = DEFAULT_CONTROLLERS + ",fixed:0.2+reactive,reactive:gain_per_s=20"


@pytest.mark.parametrize(("name", "seed", "episodes"), [("everyday", 11, 160), ("rough", 12, 160)])
def test_brute_force_agrees_with_the_fast_path(name, seed, episodes):
    # A shorter hold (0.3 s still after the move) keeps the brute force's Python loop quick;
    # 2 x 160 episodes x 10 controllers, about 3,000 re-judged.
    task = override(load_scenario(name), "test", hold_s=0.3)
    rows = run_benchmark(parse_controllers(CONTROLLERS), task, episodes, seed=seed).episodes
    lifted = rows[rows["lifted"]]
    assert len(lifted) > 0.8 * len(rows)
    verdicts = [judge_hold({c: row[c] for c in HOLD_COLUMNS}) for _, row in lifted.iterrows()]
    brute_dropped = np.array([v["dropped"] for v in verdicts])
    held_dropped = lifted["dropped"].to_numpy()
    assert 0.1 < held_dropped.mean() < 0.9  # enough of both verdicts to compare
    np.testing.assert_array_equal(brute_dropped, held_dropped)
    # The slides of the episodes kept: the same within 2 % or 0.05 mm (the two integrate a ms
    # differently: its start against the trapezoid of its ends).
    kept = ~held_dropped
    brute_slide = np.array([v["slide_mm"] for v in verdicts])[kept]
    np.testing.assert_allclose(brute_slide, lifted["slide_mm"].to_numpy()[kept], rtol=0.02, atol=0.05)
