"""The slip sensor's bit history against Python's own integers (arbitrary precision)."""

import numpy as np

from smds_cli.control.slip_sensor import history_words, new_history, pending, reading_ago, shift_in


def _as_int(row) -> int:
    return sum(int(word) << (64 * k) for k, word in enumerate(row))


def test_shift_in_is_an_integer_shift():
    rng = np.random.default_rng(2)
    words = history_words(200)  # 200 ms back: 4 words
    assert words == 4
    history = rng.integers(0, 2**63, (5, words), dtype=np.int64).astype(np.uint64) * np.uint64(2) + np.uint64(1)
    for count in (1, 7, 63, 64, 65, 130, 300):
        shifted = shift_in(history, count)
        for row, new in zip(history, shifted):
            assert _as_int(new) == (_as_int(row) << count) % 2 ** (64 * words)
    reading = np.array([True, False, True, False, True])
    once = shift_in(history, 1, reading)
    assert [_as_int(r) & 1 for r in once] == [1, 0, 1, 0, 1]


def test_readings_a_latency_ago_and_pending():
    history = new_history(3, 2, sensed=False)
    history = shift_in(history, 1, np.array([True, False, False]))  # bit 0: now
    history = shift_in(history, 70)  # that reading is now 70 ms old
    assert reading_ago(history, np.array([70, 70, 69])).tolist() == [True, False, False]
    assert pending(history, np.array([70, 70, 70])).tolist() == [True, False, False]
    assert pending(history, np.array([69, 69, 69])).tolist() == [False, False, False]
    sensed = new_history(2, 2, sensed=True)
    assert reading_ago(sensed, np.array([0, 127])).tolist() == [True, True]
