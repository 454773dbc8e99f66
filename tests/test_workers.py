"""Worker processes: results in batch order whatever the number of workers, errors and Ctrl-C
stop every worker (the truth here is the plain in-process map)."""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time

import pytest

from smds_cli.workers import default_workers, fork_available, map_in_order

needs_fork = pytest.mark.skipif(not fork_available(), reason="worker processes need fork")


def _square_with_pid(batch: int) -> tuple[int, int]:
    return batch * batch, os.getpid()


def _fail_on_three(batch: int) -> int:
    if batch == 3:
        raise ValueError("batch 3 is bad")
    return batch


def _slow(batch: int) -> int:
    time.sleep(0.5)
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
def test_ctrl_c_while_waiting_stops_the_workers_and_is_raised_once():
    timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT))
    previous = signal.getsignal(signal.SIGINT)
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        list(map_in_order(_slow, range(20), jobs=2))
    timer.join()
    assert time.monotonic() - started < 4  # 20 batches of 0.5 s on 2 workers would take 5 s
    assert multiprocessing.active_children() == []
    assert signal.getsignal(signal.SIGINT) is previous  # the handler is given back


def test_default_workers_only_for_enough_work():
    assert default_workers(10, threshold=100) == 1
    expected = max(1, min(4, os.cpu_count() or 1)) if fork_available() else 1
    assert default_workers(100, threshold=100) == expected
