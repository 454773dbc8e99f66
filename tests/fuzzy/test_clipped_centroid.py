"""The inclusion-exclusion centroid equals MATLAB's sampled centroid."""

import dataclasses
import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smds_cli.fuzzy.clipped_centroid import build_clip_tables
from smds_cli.fuzzy.inference import evaluate
from tests.strategies import inputs_for, mamdani_systems

from .test_inference import reference_evaluate


@settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(mamdani_systems(methods=False), st.integers(0, 2**32 - 1))
def test_min_max_centroid_systems_equal_the_sampled_reference(system, seed):
    assert all(plan.clip is not None for plan in system.compiled.plans)
    rows = inputs_for(system, np.random.default_rng(seed), 10)  # the reference is plain Python: slow
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = evaluate(system, rows).outputs
    expected = np.array([reference_evaluate(system, row) for row in rows])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


def test_paper_tables_are_singles_and_neighbour_pairs(paper_system):
    tables = paper_system.compiled.plans[0].clip
    assert tables.members == ((0,), (0, 1), (1,), (1, 2), (2,), (2, 3), (3,), (3, 4), (4,), (4, 5), (5,), (5, 6), (6,))
    assert tables.signs[:2] == (1.0, -1.0)


def test_paper_agrees_with_sampling_on_a_large_batch(paper_system):
    rng = np.random.default_rng(5)
    rows = np.column_stack([rng.uniform(0, 900, 50000), rng.uniform(0, 2800, 50000)])
    sampled = dataclasses.replace(paper_system.compiled.plans[0], clip=None)
    fast = paper_system.evaluate(rows)[:, 0]
    object.__setattr__(paper_system, "compiled", dataclasses.replace(paper_system.compiled, plans=(sampled,)))
    try:
        slow = paper_system.evaluate(rows)[:, 0]
    finally:
        del paper_system.__dict__["compiled"]
    np.testing.assert_allclose(fast, slow, atol=1e-9)


def test_too_many_overlaps_fall_back():
    table = np.ones((16, 5))  # every set overlaps every other: 2^16 - 1 subsets
    assert build_clip_tables(table, np.arange(5.0)) is None
