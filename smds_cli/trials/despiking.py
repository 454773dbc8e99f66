"""Spikes and dropouts: one-sample glitches replaced by the median of their five neighbours.

A load cell's reading can jump for a sample (electrical noise, a loose wire) or drop to zero; a
detector that took such a sample at its word would put a lift-off or a saturation there. A sample
more than ``SPIKE_SD`` noise SDs (at least ``SPIKE_MIN_GF``) from the running median of five is
replaced by that median and counted; a run of three or more samples is no spike.
"""

from __future__ import annotations

import numpy as np

SPIKE_SD = 8.0
SPIKE_MIN_GF = 5.0


def running_median5(values: np.ndarray) -> np.ndarray:
    """The median of each sample and its four nearest neighbours along the last axis (edges
    repeated), by a min/max network: med3(e, max(min(a, b), min(c, d)), min(max(a, b), max(c, d)))."""
    first, last = values[..., :1], values[..., -1:]
    padded = np.concatenate((first, first, values, last, last), axis=-1)
    size = padded.shape[-1]
    a, b, c, d, e = (padded[..., k : size - 4 + k] for k in range(5))
    low = np.maximum(np.minimum(a, b), np.minimum(c, d))
    high = np.minimum(np.maximum(a, b), np.maximum(c, d))
    return np.maximum(np.minimum(e, low), np.minimum(np.maximum(e, low), high))


def despiked(values: np.ndarray, noise_gf, floor=SPIKE_MIN_GF) -> tuple[np.ndarray, np.ndarray | int]:
    """The samples with spikes and dropouts (more than ``SPIKE_SD`` noise SDs, at least
    ``floor`` (``SPIKE_MIN_GF`` for forces), from their running median) replaced by that
    median, and how many were; rows of a 2-D array each with their own noise (and floor).

    A sample that far from its running median is that far from three of its four neighbours,
    so from one next to it: without such a step anywhere, there is no spike to look for. The
    window repeats the first and last values, so those two samples are never spikes."""
    limit = np.maximum(SPIKE_SD * np.asarray(noise_gf, dtype=float), floor)
    limit = limit[..., None] if values.ndim > 1 else limit
    if not (np.abs(np.diff(values, axis=-1)) > limit).any():
        return values, (np.zeros(values.shape[0], dtype=int) if values.ndim > 1 else 0)
    median = running_median5(values)
    spikes = np.abs(values - median) > limit
    counts = spikes.sum(axis=-1)
    cleaned = np.where(spikes, median, values) if counts.any() else values
    return cleaned, (counts if values.ndim > 1 else int(counts))
