"""The fast path against the brute force, on the benchmark's own rows: every lifted episode of a
run re-judged from its row of --episodes-out alone (which so carries all it takes) by the per-ms
integration of brute_force.py must get the same verdict."""

import numpy as np
import pytest

from smds_cli.control.benchmark import run_benchmark
from smds_cli.control.brute_force import HOLD_COLUMNS, judge_hold
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers, reading_margin
from smds_cli.control.scenarios import load_scenario, override

CONTROLLERS = DEFAULT_CONTROLLERS + ",fixed:0.2+reactive,reactive:gain_per_s=20,hybrid:fixed:0.2"


@pytest.mark.parametrize(("name", "seed", "episodes"), [("everyday", 11, 160), ("rough", 12, 160)])
def test_brute_force_agrees_with_the_fast_path(name, seed, episodes):
    # A shorter hold (0.3 s still after the move) keeps the brute force's Python loop quick;
    # 2 x 160 episodes x 11 controllers, about 3,300 re-judged at 1 step per ms. That step looks
    # at L and the grip at each ms's start only and so misses a slide that starts and turns into
    # a drop between two of them (a bump starting inside a ms on a grip within 0.1 % of holding):
    # those few rows (at most 1 in 300) are judged again at 10 steps per ms, which must agree.
    task = override(load_scenario(name), "test", hold_s=0.3)
    rows = run_benchmark(parse_controllers(CONTROLLERS), task, episodes, seed=seed).episodes
    lifted = rows[rows["lifted"]]
    assert len(lifted) > 0.8 * len(rows)
    margin = {label: reading_margin(label) for label in CONTROLLERS.split(",")}
    records = [({c: row[c] for c in HOLD_COLUMNS}, margin[row["controller"]]) for _, row in lifted.iterrows()]
    verdicts = [judge_hold(record, margin=m) for record, m in records]
    brute_dropped = np.array([v["dropped"] for v in verdicts])
    held_dropped = lifted["dropped"].to_numpy()
    assert 0.1 < held_dropped.mean() < 0.9  # enough of both verdicts to compare
    unlike = np.flatnonzero(brute_dropped != held_dropped)
    assert unlike.size <= len(lifted) / 300
    finer = [judge_hold(records[k][0], 10, records[k][1])["dropped"] for k in unlike]
    np.testing.assert_array_equal(finer, held_dropped[unlike])
    # The slides of the episodes kept: the same within 2 % or 0.05 mm (the two integrate a ms
    # differently: its start against the trapezoid of its ends).
    kept = ~held_dropped & (brute_dropped == held_dropped)
    brute_slide = np.array([v["slide_mm"] for v in verdicts])[kept]
    np.testing.assert_allclose(brute_slide, lifted["slide_mm"].to_numpy()[kept], rtol=0.02, atol=0.05)
