"""Work shared out to forked worker processes, in order, and stopped cleanly by Ctrl-C.

The analysis of a trial set and the benchmark split their work into independent batches. Each
batch runs in a worker process (fork: the workers share the parent's loaded modules and data)
and the results come back in batch order, so the number of workers never changes a number.
Workers ignore SIGINT and SIGTERM: Ctrl-C (or a second one) reaches the parent only, which
terminates every worker and re-raises, instead of leaving workers blocked on a pipe.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from typing import Any, TypeVar

Batch = TypeVar("Batch")
Result = TypeVar("Result")


def fork_available() -> bool:
    """Whether worker processes can be forked here (not on Windows, for example)."""
    return "fork" in multiprocessing.get_all_start_methods()


def default_workers(work: int, threshold: int) -> int:
    """One worker per core (at most 4) when there is at least ``threshold`` work, else none."""
    if work < threshold or not fork_available():
        return 1
    return max(1, min(4, os.cpu_count() or 1))


def _ignore_interrupts() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _call(job: tuple[Callable, object]) -> object:
    function, batch = job
    return function(batch)


def map_in_order(function: Callable[[Batch], Result], batches: Iterable[Batch], jobs: int) -> Iterator[Result]:
    """``function(batch)`` for every batch, in order: here when ``jobs`` is 1, else in ``jobs``
    forked workers (``function`` must be importable at module level)."""
    batches = list(batches)
    if jobs <= 1 or len(batches) <= 1:
        for batch in batches:
            yield function(batch)
        return
    pool = multiprocessing.get_context("fork").Pool(min(jobs, len(batches)), initializer=_ignore_interrupts)
    try:
        with _DeferredInterrupt() as interrupt:
            results = pool.imap(_call, [(function, batch) for batch in batches])
            for _ in batches:
                yield _next_result(results, interrupt)
    except BaseException:
        with _interrupts_ignored():  # a second Ctrl-C must not cut the clean-up short
            pool.terminate()  # Ctrl-C, SIGTERM or an error: no worker is left behind
            pool.join()
        raise
    pool.close()
    pool.join()


def _next_result(results, interrupt: _DeferredInterrupt):
    """The next result, waiting in short steps so that Ctrl-C is raised here, never inside the
    pool's locks (where it can leave them broken)."""
    while True:
        interrupt.check()
        try:
            return results.next(timeout=0.1)
        except multiprocessing.TimeoutError:
            continue


class _DeferredInterrupt:
    """While active (main thread only), Ctrl-C sets a flag that :meth:`check` turns into
    KeyboardInterrupt at a safe point."""

    def __init__(self) -> None:
        self.pending = False
        self.previous: Any = None  # the handler signal.signal returned

    def __enter__(self) -> _DeferredInterrupt:
        if threading.current_thread() is threading.main_thread():
            self.previous = signal.signal(signal.SIGINT, self._note)
        return self

    def __exit__(self, *exc) -> None:
        if self.previous is not None:
            signal.signal(signal.SIGINT, self.previous)

    def _note(self, signum, frame) -> None:
        self.pending = True

    def check(self) -> None:
        if self.pending:
            raise KeyboardInterrupt


@contextlib.contextmanager
def _interrupts_ignored() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
