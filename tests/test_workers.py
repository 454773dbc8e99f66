"""Worker processes: results in batch order whatever the number of workers, errors and Ctrl-C
stop every worker (the truth here is the plain in-process map)."""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from pathlib import Path

import pytest

from smds_cli.workers import default_workers, fork_available, map_in_order

needs_fork = pytest.mark.skipif(not fork_available(), reason="worker processes need fork")


def _square_with_pid(batch: int) -> tuple[int, int]:
    return batch * batch, os.getpid()


def _fail_on_three(batch: int) -> int:
    if batch == 3:
        raise ValueError("batch 3 is bad")
    return batch


MARKS: list[Path] = []  # the folder where _slow marks each batch it finishes (forked workers inherit it)


def _slow(batch: int) -> int:
    time.sleep(0.5)
    if MARKS:
        (MARKS[0] / str(batch)).touch()
    return batch


def test_one_job_runs_here_in_order():
    results = list(map_in_order(_square_with_pid, range(6), jobs=1))
    assert [square for square, _ in results] == [0, 1, 4, 9, 16, 25]
    assert {pid for _, pid in results} == {os.getpid()}


@needs_fork
def test_workers_return_the_same_results_in_batch_order():
    results = list(map_in_order(_square_with_pid, range(12), jobs=2))
    assert [square for square, _ in results] == [b * b for b in range(12)]
    assert os.getpid() not in {pid for _, pid in results}
    assert multiprocessing.active_children() == []


@needs_fork
def test_an_error_in_a_worker_reaches_the_caller_and_no_worker_is_left():
    with pytest.raises(ValueError, match="batch 3 is bad"):
        list(map_in_order(_fail_on_three, range(8), jobs=2))
    assert multiprocessing.active_children() == []


@needs_fork
def test_ctrl_c_while_waiting_stops_the_workers_and_is_raised_once(tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "MARKS", [tmp_path])
    timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT))
    previous = signal.getsignal(signal.SIGINT)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        list(map_in_order(_slow, range(20), jobs=2))
    timer.join()
    # Counted, not timed (a loaded machine must not fail it): 20 batches of 0.5 s sleep on 2
    # workers need 5 s; stopped 0.2 s in, the workers finished at most a few of them.
    assert len(list(tmp_path.iterdir())) < 20
    assert multiprocessing.active_children() == []
    assert signal.getsignal(signal.SIGINT) is previous  # the handler is given back


def test_default_workers_only_for_enough_work():
    assert default_workers(10, threshold=100) == 1
    expected = max(1, min(4, os.cpu_count() or 1)) if fork_available() else 1
    assert default_workers(100, threshold=100) == expected
