"""The slip sensor: every ms it reads whether the object slides faster than ``slip_speed_mm_s``;
the controller sees a reading a latency later. Each episode's readings are kept as bits (bit j is
the reading j ms ago) in a few 64-bit words, enough for the scenario's longest latency, so that
the hold's loop shifts them in and reads them for every episode at once.
"""

from __future__ import annotations

import numpy as np

WORD_BITS = 64
ALL_ONES = np.uint64(0xFFFFFFFFFFFFFFFF)


def history_words(longest_latency_ms: int) -> int:
    """Words that keep the readings from now back to the longest latency."""
    return int(longest_latency_ms) // WORD_BITS + 1


def new_history(count: int, words: int, sensed: bool) -> np.ndarray:
    """Histories for ``count`` episodes whose past readings are all ``sensed`` (a lift that was
    slipping until lift-off) or all clear."""
    return np.full((count, words), ALL_ONES if sensed else np.uint64(0), dtype=np.uint64)


def shift_in(history: np.ndarray, count: int, reading: np.ndarray | None = None) -> np.ndarray:
    """The histories after ``count`` more ms of clear readings (the newest one ``reading`` instead
    when given, for count 1)."""
    words = history.shape[1]
    whole, part = divmod(count, WORD_BITS)
    shifted = np.zeros_like(history)
    if whole < words:
        moved = history[:, : words - whole]
        if part:
            carry = np.zeros_like(moved)
            carry[:, 1:] = moved[:, :-1] >> np.uint64(WORD_BITS - part)
            moved = (moved << np.uint64(part)) | carry
        shifted[:, whole:] = moved
    if reading is not None:
        shifted[:, 0] |= reading.astype(np.uint64)
    return shifted


def reading_ago(history: np.ndarray, ms: np.ndarray) -> np.ndarray:
    """Each episode's reading ``ms`` ago (its latency), as booleans."""
    word, bit = np.divmod(ms, WORD_BITS)
    values = history[np.arange(history.shape[0]), word]
    return ((values >> bit.astype(np.uint64)) & np.uint64(1)).astype(bool)


def pending(history: np.ndarray, ms: np.ndarray) -> np.ndarray:
    """Whether any reading from now back to ``ms`` ago is set: one the controller will still see."""
    word, bit = np.divmod(ms, WORD_BITS)
    columns = np.arange(history.shape[1])[None, :]
    full = columns < word[:, None]
    partial_mask = (np.uint64(2) << bit.astype(np.uint64)) - np.uint64(1)  # bits 0..bit
    partial_mask = np.where(bit == WORD_BITS - 1, ALL_ONES, partial_mask)
    masks = np.where(full, ALL_ONES, np.where(columns == word[:, None], partial_mask[:, None], np.uint64(0)))
    return np.any(history & masks.astype(np.uint64), axis=1)
