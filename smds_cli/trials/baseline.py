"""The baseline of a log and its noise: one rule for both, shared by every detector.

Each log starts with the object resting on the base and the fingers off it; the first
``baseline_s`` seconds are the baseline, from which rest levels, tares and the sensor noise
are taken. Fewer than :data:`MIN_BASELINE_SAMPLES` samples are no baseline at all.
"""

from __future__ import annotations

import numpy as np

MIN_BASELINE_SAMPLES = 3
# Scale of the median absolute deviation to a Gaussian standard deviation.
MAD_TO_SD = 1.4826
NOISE_FLOOR_GF = 0.01  # a noise estimate is never below this (noise-free synthetic logs)


def baseline_mask(time_s: np.ndarray, baseline_s: float) -> np.ndarray:
    """The samples of the baseline: the first ``baseline_s`` seconds of the log."""
    return time_s <= time_s[0] + baseline_s


def baseline_samples(time_s: np.ndarray, baseline_s: float) -> int:
    """How many samples :func:`baseline_mask` holds (time increases, so they are the first)."""
    return int(np.searchsorted(time_s, time_s[0] + baseline_s, side="right"))


def median(values: np.ndarray):
    """The median along the last axis (a partition, without np.median's overhead on short arrays)."""
    size = values.shape[-1]
    if size == 0:
        return float("nan")
    half = size // 2
    if size % 2:
        middle = np.partition(values, half, axis=-1)[..., half]
    else:
        both = np.partition(values, (half - 1, half), axis=-1)
        middle = 0.5 * (both[..., half - 1] + both[..., half])
    return float(middle) if values.ndim == 1 else middle


def noise_sd_gf(values: np.ndarray, floor=NOISE_FLOOR_GF):
    """Sensor noise (a standard deviation) of a stretch of samples, robust to spikes and drift;
    for a 2-D array, of each row.

    The scaled median absolute first difference, divided by sqrt(2) because a difference of
    two independent samples has twice the variance; at least ``floor`` (:data:`NOISE_FLOOR_GF`
    for forces in gf; a channel in other units gives its own, per row for a 2-D array).
    """
    values = np.asarray(values, dtype=float)
    if values.shape[-1] < 3:
        return (
            float(floor)
            if values.ndim == 1
            else np.broadcast_to(np.asarray(floor, dtype=float), values.shape[:1]).copy()
        )
    noise = np.maximum(MAD_TO_SD * median(np.abs(np.diff(values, axis=-1))) / np.sqrt(2.0), floor)
    return float(noise) if values.ndim == 1 else noise


QUIET_FLOOR_GF = 10.0  # a force's baseline may span this much (drift, a brushed cell) whatever its noise


def is_quiet(values: np.ndarray, noise_gf=None, floor=QUIET_FLOOR_GF):
    """Whether a baseline stretch is flat: its range is within twelve times its noise
    (Gaussian noise alone spans about six) or ``floor`` (10 gf for a force), whichever is
    larger; for a 2-D array, of each row (``floor`` per row, too)."""
    noise = noise_sd_gf(values) if noise_gf is None else noise_gf
    quiet = np.ptp(values, axis=-1) <= np.maximum(12.0 * np.asarray(noise), floor)
    return bool(quiet) if values.ndim == 1 else quiet
