"""The Wilson interval against published values and its coverage measured on known truth; the
exact McNemar p-value worked by hand."""

import numpy as np
import pytest

from smds_cli.control.statistics import mcnemar_exact_p, wilson_interval


def test_wilson_against_published_values():
    # Newcombe (1998), Statistics in Medicine 17:857, Table I, method 3 (score, no continuity
    # correction): 81/263 -> 0.2553-0.3662; 15/148 -> 0.0624-0.1605; 0/20 -> 0-0.1611; 1/29 -> 0.0061-0.1718.
    low, high = wilson_interval([81, 15, 0, 1], [263, 148, 20, 29])
    np.testing.assert_allclose(low, [0.2553, 0.0624, 0.0, 0.0061], atol=5e-5)
    np.testing.assert_allclose(high, [0.3662, 0.1605, 0.1611, 0.1718], atol=5e-5)
    # 0 of n: the upper end is z^2 / (n + z^2) exactly (1.96^2 = 3.8415; 3.8415 / 23.8415 = 0.16112).
    assert high[2] == pytest.approx(1.959963984540054**2 / (20 + 1.959963984540054**2), rel=1e-12)
    low, high = wilson_interval([0], [0])
    assert np.isnan(low[0]) and np.isnan(high[0])


@pytest.mark.parametrize(("p", "n"), [(0.01, 400), (0.05, 400), (0.3, 200), (0.5, 60), (0.9, 1000)])
def test_wilson_covers_about_95_percent(p, n):
    # Coverage on known truth: 4,000 binomial samples per case. The Wilson interval's coverage
    # oscillates around 95 % (Brown, Cai and DasGupta 2001, Fig. 4); 4,000 samples measure it to
    # +-0.7 %, so it must come out within 92-98 %.
    rng = np.random.default_rng(17)
    k = rng.binomial(n, p, 4000)
    low, high = wilson_interval(k, np.full(4000, n))
    coverage = np.mean((low <= p) & (p <= high))
    assert 0.92 <= coverage <= 0.98


def test_mcnemar_exact_by_hand():
    # b = 1, c = 7: under H0 b ~ Bin(8, 1/2); P(X <= 1) = (1 + 8) / 256, two-sided 18 / 256.
    assert mcnemar_exact_p(1, 7) == pytest.approx(18 / 256, rel=1e-12)
    assert mcnemar_exact_p(7, 1) == pytest.approx(18 / 256, rel=1e-12)
    # b = c: the smaller tail passes 1/2, so p = 1; nothing discordant: p = 1.
    assert mcnemar_exact_p(5, 5) == 1.0 and mcnemar_exact_p(0, 0) == 1.0
    # b = 0, c = 10: 2 / 2^10.
    assert mcnemar_exact_p(0, 10) == pytest.approx(2 / 1024, rel=1e-12)
