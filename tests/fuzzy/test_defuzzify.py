"""Defuzzifiers: MATLAB's definitions on hand-made sets, and the laws they keep."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from smds_cli.fuzzy.defuzzify import defuzzify


def test_defuzzifiers_follow_matlab_definitions():
    x = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])
    mu = np.array([[1.0, 0.5, 0.0, 0.5, 1.0], [0.0, 0.2, 0.6, 0.2, 0.0]])
    assert defuzzify("centroid", x, mu).tolist() == [0.0, 0.0]
    assert defuzzify("mom", x, mu).tolist() == [0.0, 0.0]
    # som / lom pick by magnitude; ties keep the first (MATLAB's min/max of abs).
    assert defuzzify("som", x, mu).tolist() == [-2.0, 0.0]
    assert defuzzify("lom", x, mu).tolist() == [-2.0, 0.0]
    # bisector: the first sample where the running sum reaches half the total.
    assert defuzzify("bisector", x, mu).tolist() == [-1.0, 0.0]
    assert np.isnan(defuzzify("centroid", x, np.zeros((1, 5)))[0])


# Asymmetric sets, worked by hand from MATLAB's definitions (defuzz.m), so that a reversed axis,
# a mirrored set or swapped som/lom cannot pass as the symmetric cases above let them:
# x = 1..5, mu = [0, .5, 1, 1, .25]: centroid (0 + 1 + 3 + 4 + 1.25) / 2.75 = 9.25 / 2.75;
# bisector: running sums 0, .5, 1.5, 2.5, 2.75 first reach half of 2.75 (1.375) at x = 3;
# the maximum 1 is at x = 3 and 4: mom 3.5, som 3, lom 4.
# x = -3..1, mu = [1, .2, 0, .3, 1]: centroid (-3 - 0.4 + 0 + 0 + 1) / 2.5 = -0.96; bisector:
# running sums 1, 1.2, 1.2, 1.5, 2.5 reach 1.25 at x = 0; the maximum at x = -3 and 1: mom -1,
# som 1 (the smaller magnitude), lom -3 (the larger).
# x = 1..5, mu = [.5, .5, 0, .5, .5] splits its area exactly: running sums .5, 1 reach half of 2
# at x = 2 from the left (MATLAB's rule), at x = 4 were they summed from the right; centroid and
# mom 3, som 1, lom 5.
ASYMMETRIC = {
    "centroid": [9.25 / 2.75, -0.96, 3.0],
    "bisector": [3.0, 0.0, 2.0],
    "mom": [3.5, -1.0, 3.0],
    "som": [3.0, 1.0, 1.0],
    "lom": [4.0, -3.0, 5.0],
}


@pytest.mark.parametrize("method", ASYMMETRIC)
def test_defuzzifiers_on_asymmetric_sets_worked_by_hand(method):
    rising = (np.arange(1.0, 6.0), np.array([0.0, 0.5, 1.0, 1.0, 0.25]))
    signed = (np.arange(-3.0, 2.0), np.array([1.0, 0.2, 0.0, 0.3, 1.0]))
    split = (np.arange(1.0, 6.0), np.array([0.5, 0.5, 0.0, 0.5, 0.5]))
    for (x, mu), expected in zip((rising, signed, split), ASYMMETRIC[method]):
        assert defuzzify(method, x, mu[None, :])[0] == pytest.approx(expected, abs=1e-12)
    # both rows in one batch (each case is defuzzified alone), and the first mirrored: x -> 6 - x
    batch = defuzzify(method, rising[0], np.vstack([rising[1], rising[1][::-1]]))
    mirrored = {"som": 2.0, "lom": 3.0}.get(method, 6.0 - ASYMMETRIC[method][0])  # maximum at 2 and 3
    assert batch.tolist() == pytest.approx([ASYMMETRIC[method][0], mirrored], abs=1e-12)


@given(
    arrays(float, st.integers(2, 40), elements=st.floats(0, 1)),
    st.sampled_from(["centroid", "bisector", "mom", "som", "lom"]),
)
def test_every_method_returns_a_value_inside_the_samples(mu, method):
    x = np.linspace(-5.0, 20.0, mu.size)
    value = defuzzify(method, x, mu[None, :])[0]
    if mu.sum() == 0:
        assert np.isnan(value)
    else:
        assert x[0] - 1e-9 <= value <= x[-1] + 1e-9


@given(arrays(float, 25, elements=st.floats(0.01, 1)))
def test_maximum_methods_order(mu):
    x = np.linspace(0.0, 10.0, 25)
    som, mom, lom = (defuzzify(m, x, mu[None, :])[0] for m in ("som", "mom", "lom"))
    assert som <= mom + 1e-12 and mom <= lom + 1e-12  # on positive x, magnitude order is value order
