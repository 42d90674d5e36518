"""Where a sweep's cases run: in this process, in a local process pool, or on a Dask cluster.

An executor is opened once and may serve several sweeps in turn (the envelope search runs a
sweep per stage): its worker processes, and the compiled model each has loaded, live until it
closes, so a stage pays no pool start-up and no model load. Each yields a case's
:class:`~loadcalc.loads.outcome.Outcome` as it finishes.

- :class:`InProcess`: the cases one after another in this process.
- :class:`LocalPool`: ``workers`` processes started from a forkserver that has the heavy
  modules imported. A worker that dies (killed, out of memory, a crash) breaks the pool: the
  cases it took down run again in a new pool, and a case lost twice runs alone, so that a case
  that kills its worker every time is recorded as failed and the rest go on.
- :class:`DaskCluster`: the cases as tasks of one ``distributed.Client`` to ``address``.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.outcome import Outcome
from loadcalc.sweep.worker import Task, run_task, watch_parent

_PRELOAD = ["numpy", "h5py", "loadcalc.pipeline.case", "loadcalc.sweep.worker"]


def _context():
    """Worker processes start from a server that has the heavy modules imported already
    ("forkserver"; "spawn" where there is none): no fork of this process, whose threads (the
    progress bar) must not be copied mid-lock."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(_PRELOAD)
        return context
    return multiprocessing.get_context("spawn")


class InProcess:
    """The cases one after another in this process (no pool)."""

    def __enter__(self) -> InProcess:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def outcomes(self, tasks: list[Task]) -> Iterator[Outcome]:
        for task in tasks:
            yield run_task(task)


def _died(task: Task) -> Outcome:
    return Outcome(
        task.case.name,
        task.case.index,
        False,
        "its worker process died (killed, out of memory or crashed), also when run alone",
        0.0,
        None,
        (),
        None,
        (),
        None,
    )


class LocalPool:
    """``workers`` local processes kept across the sweeps this executor serves."""

    def __init__(self, workers: int):
        self.workers = max(1, int(workers))
        self._pool: ProcessPoolExecutor | None = None
        self.pools_started = 0  # how many pools this executor has started (one unless lost)

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc) -> None:
        self._close(wait=exc[0] is None)

    def _new(self, workers: int) -> ProcessPoolExecutor:
        self.pools_started += 1
        return ProcessPoolExecutor(
            max_workers=workers,
            mp_context=_context(),
            initializer=watch_parent,
            initargs=(os.getpid(),),
        )

    def _shared(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = self._new(self.workers)
        return self._pool

    def worker_pids(self) -> frozenset[int]:
        """The process ids of the open pool's workers (none before the first case)."""
        return frozenset(self._pool._processes or ()) if self._pool is not None else frozenset()

    def _close(self, wait: bool = True) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=wait, cancel_futures=not wait)
            self._pool = None

    def outcomes(self, tasks: list[Task]) -> Iterator[Outcome]:
        pending = list(tasks)
        tries: dict[int, int] = {}  # pool losses a case was part of, by id
        while pending:
            # a case lost with its pool twice runs alone: if its worker dies again, it is the one
            suspects = [t for t in pending if tries.get(id(t), 0) >= 2]
            batch = suspects[:1] or pending
            pool = self._new(1) if suspects else self._shared()
            lost: list[Task] = []
            futures = {pool.submit(run_task, t): t for t in batch}
            try:
                for future in as_completed(futures):
                    try:
                        yield future.result()
                    except BrokenProcessPool:  # a worker died (killed, out of memory, a crash)
                        lost.append(futures[future])
            except BaseException:  # interrupted: drop the queued cases, do not wait for them
                pool.shutdown(wait=False, cancel_futures=True)
                if pool is self._pool:
                    self._pool = None
                raise
            if suspects:
                pool.shutdown(wait=True)
            elif lost:  # a broken pool takes no more work: the next batch starts a new one
                self._close()
            ran = {id(t) for t in batch} - {id(t) for t in lost}
            pending = [t for t in pending if id(t) not in ran]
            for t in lost:
                tries[id(t)] = tries.get(id(t), 0) + 1
            if lost and suspects:
                pending.remove(lost[0])
                yield _died(lost[0])


class DaskCluster:
    """The cases as tasks of one Dask client to the scheduler at ``address``."""

    def __init__(self, address: str):
        self.address = address
        self._client = None

    def __enter__(self) -> DaskCluster:
        try:
            from distributed import Client
        except ImportError:  # pragma: no cover - the cluster extra is not installed
            raise ConfigError(
                [
                    Issue(
                        "--scheduler",
                        self.address,
                        "needs dask.distributed: pip install 'loadcalc[cluster]'",
                    )
                ]
            ) from None
        self._client = Client(self.address)
        return self

    def __exit__(self, *exc) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None

    def outcomes(self, tasks: list[Task]) -> Iterator[Outcome]:
        from distributed import as_completed as dask_completed

        futures = self._client.map(run_task, tasks, pure=False)
        try:
            for future in dask_completed(futures):
                yield future.result()
        except BaseException:
            self._client.cancel(futures)
            raise


Executor = InProcess | LocalPool | DaskCluster


def open_executor(
    workers: int = 1, scheduler: str | None = None, pool: bool | None = None
) -> Executor:
    """The executor for ``workers`` local processes (in this process when ``pool`` is False;
    by default a pool only for more than one worker), or for a Dask ``scheduler``; use it as a
    context manager, across as many sweeps as it should serve."""
    if scheduler:
        return DaskCluster(scheduler)
    if workers > 1 if pool is None else pool:
        return LocalPool(workers)
    return InProcess()
