"""The baseline rule and the noise estimator, on noise whose standard deviation is known."""

import numpy as np
import pytest

from smds_cli.trials.baseline import (
    MIN_BASELINE_SAMPLES,
    NOISE_FLOOR_GF,
    baseline_mask,
    baseline_samples,
    is_quiet,
    noise_sd_gf,
)


def test_baseline_is_the_first_seconds_and_needs_three_samples():
    time_s = np.arange(10) / 10.0
    assert baseline_mask(time_s, 0.25).tolist() == [True] * 3 + [False] * 7
    assert baseline_samples(time_s, 0.25) == MIN_BASELINE_SAMPLES > baseline_samples(time_s, 0.15)
    for baseline_s in (0.0, 0.1, 0.3, 0.30000001, 2.0):  # the count is the mask's, ties included
        assert baseline_samples(time_s, baseline_s) == baseline_mask(time_s, baseline_s).sum()


@pytest.mark.parametrize("sd_gf", [0.1, 0.5, 2.0])
def test_noise_estimate_of_gaussian_noise(sd_gf):
    # Truth: numpy's Gaussian generator with this standard deviation; 20,000 samples put the
    # estimate within a few per cent, and a slow drift of 50 gf across them does not move it.
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, sd_gf, 20_000)
    drift = np.linspace(0.0, 50.0, noise.size)
    assert noise_sd_gf(noise) == pytest.approx(sd_gf, rel=0.05)
    assert noise_sd_gf(noise + drift) == pytest.approx(sd_gf, rel=0.05)


def test_noise_estimate_ignores_spikes_and_has_a_floor():
    values = np.zeros(1000)
    assert noise_sd_gf(values) == NOISE_FLOOR_GF
    spiky = np.random.default_rng(1).normal(0.0, 1.0, 1000)
    spiky[::100] += 500.0
    assert noise_sd_gf(spiky) == pytest.approx(1.0, rel=0.15)


def test_quiet_means_flat_within_noise():
    rng = np.random.default_rng(3)
    assert is_quiet(rng.normal(0.0, 0.5, 200))
    assert not is_quiet(np.r_[np.zeros(100), np.full(100, 40.0)])
