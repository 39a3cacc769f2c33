"""Where chunks run: in this process (side by side on threads, the default, or one at a time),
in local worker processes, or on a Dask cluster.

Each backend maps :func:`~isodesign.study.chunks.run_chunk` over tasks and yields results
as they finish, keeping at most a few tasks per worker in flight so memory stays bounded.
Order does not matter: the merge sorts by chunk index, so every backend writes the same bytes.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import forkserver
from typing import Any, Protocol

from isodesign.errors import ConfigError

BACKENDS = ("threads", "serial", "process", "dask")
DEFAULT_BACKEND = "threads"
"""The backend of ``isodesign run`` and :func:`~isodesign.study.runner.run_study` unless told."""
CONNECT_TIMEOUT = "5s"
"""How long to wait for a Dask scheduler given by address."""
IN_FLIGHT_PER_WORKER = 2
"""Tasks submitted ahead per worker: enough to keep workers busy, few enough to bound memory."""


class Backend(Protocol):
    """Runs a function over tasks; results in completion order."""

    name: str
    workers: int
    address: str | None

    def map_unordered(
        self, function: Callable[[Any], Any], tasks: Iterable[Any]
    ) -> Iterator[Any]: ...

    def close(self) -> None: ...


class SerialBackend:
    """Everything in this process, one chunk at a time (its kernels on threads)."""

    name = "serial"

    def __init__(self) -> None:
        self.workers = 1
        self.address: str | None = None

    def map_unordered(self, function: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        for task in tasks:
            yield function(task)

    def close(self) -> None:
        return None


class ThreadBackend:
    """Chunks side by side on threads of this process.

    A chunk spends its time in compiled kernels and NumPy, which release the interpreter
    lock, so chunks on threads share the cores with no process to start and no results to
    pickle, and the Python and NumPy parts of a chunk, which a single chunk runs on one core,
    overlap too. Each thread's kernels get their share of the kernel threads
    (:func:`~isodesign.native.threads_per_call`), so the cores are not oversubscribed; a single
    chunk runs on the calling thread with all of them.

    Args:
        workers: Number of threads.
    """

    name = "threads"

    def __init__(self, workers: int):
        from concurrent.futures import ThreadPoolExecutor

        self.workers = workers
        self.address: str | None = None
        # its threads start with the first task, not here (a fork may follow)
        self._pool = ThreadPoolExecutor(workers, thread_name_prefix="isodesign-chunk")

    def map_unordered(self, function: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        from isodesign.native import default_threads, threads_per_call

        todo = list(tasks)
        if len(todo) < 2 or self.workers < 2:
            yield from map(function, todo)
            return
        share = max(1, default_threads() // self.workers)

        def shared(task: Any) -> Any:
            with threads_per_call(share):
                return function(task)

        yield from _bounded(lambda task: self._pool.submit(shared, task), todo, 2 * self.workers)

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


def _bounded(
    submit: Callable[[Any], Future[Any]],
    tasks: Iterable[Any],
    limit: int,
) -> Iterator[Any]:
    pending: set[Future[Any]] = set()
    iterator = iter(tasks)
    exhausted = False
    while True:
        while not exhausted and len(pending) < limit:
            try:
                pending.add(submit(next(iterator)))
            except StopIteration:
                exhausted = True
        if not pending:
            return
        done, pending = wait(pending, return_when=FIRST_COMPLETED)
        for future in done:
            yield future.result()


WORKER_PRELOAD = (
    "isodesign.study.chunks",
    "isodesign.dynamics.compiled",
    "isodesign.analysis.isotropy",
)
"""Modules the fork server imports once, so every worker starts with them loaded."""


WORKER_THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""One BLAS thread per worker process: the workers already fill the cores (as Dask does)."""


@contextlib.contextmanager
def _environment(values: dict[str, str]) -> Iterator[None]:
    saved = {key: os.environ.get(key) for key in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


class ProcessBackend:
    """Local worker processes forked from a clean ``forkserver`` process.

    The fork server is a fresh, single-threaded interpreter (no inherited threads, CasADi or
    BLAS state of the caller) that has imported :data:`WORKER_PRELOAD` with
    :data:`WORKER_THREADS` set; forking workers from it avoids paying the imports once per
    worker as ``spawn`` would. (A fork server already running in this process is reused.)

    Args:
        workers: Number of processes.
    """

    name = "process"

    def __init__(self, workers: int):
        self.workers = workers
        self.address: str | None = None
        context = multiprocessing.get_context("forkserver")
        with _environment(WORKER_THREADS):
            context.set_forkserver_preload(list(WORKER_PRELOAD))
            forkserver.ensure_running()
        self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)

    def map_unordered(self, function: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        return _bounded(
            lambda task: self._pool.submit(function, task),
            tasks,
            IN_FLIGHT_PER_WORKER * self.workers,
        )

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskBackend:
    """A dask.distributed cluster: the one at ``scheduler``, or a LocalCluster started here.

    Args:
        workers: Worker processes of the LocalCluster (ignored with ``scheduler``).
        scheduler: Scheduler address, e.g. ``tcp://127.0.0.1:8786``.
    """

    name = "dask"

    def __init__(self, workers: int, scheduler: str | None):
        from distributed import Client, LocalCluster

        self._cluster = None
        if scheduler is None:
            self._cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            )
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(scheduler, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError, ValueError) as error:  # ValueError: bad address
                raise ConfigError(
                    f"cannot connect to the Dask scheduler {scheduler!r}: {error}",
                    key="--scheduler",
                ) from None
        self.address = self._client.scheduler.address
        self.workers = max(1, sum(self._client.nthreads().values())) if scheduler else workers

    def map_unordered(self, function: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        from distributed import as_completed

        limit = IN_FLIGHT_PER_WORKER * self.workers
        iterator = iter(tasks)
        pending = as_completed()
        for count, task in enumerate(iterator, start=1):
            pending.add(self._client.submit(function, task, pure=False))
            if count >= limit:
                break
        for future in pending:
            result = future.result()
            future.release()
            task = next(iterator, None)
            if task is not None:
                pending.add(self._client.submit(function, task, pure=False))
            yield result

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_backend(name: str, workers: int | None = None, scheduler: str | None = None) -> Backend:
    """The backend ``name`` (one of :data:`BACKENDS`).

    Args:
        name: ``threads``, ``serial``, ``process`` or ``dask``.
        workers: Worker count (default: the CPU count; serial uses one).
        scheduler: Dask scheduler address (dask only).

    Raises:
        ConfigError: An unknown backend, a worker count below 1, or a scheduler address
            given to a backend other than dask.
    """
    check_backend_options(name, workers, scheduler)
    count = workers or os.cpu_count() or 1
    if name == "serial":
        return SerialBackend()
    if name == "threads":
        return ThreadBackend(count)
    if name == "process":
        return ProcessBackend(count)
    return DaskBackend(count, scheduler)


def check_backend_options(name: str, workers: int | None, scheduler: str | None) -> None:
    """Validate backend options without starting anything (see :func:`make_backend`)."""
    if name not in BACKENDS:
        raise ConfigError(
            f"unknown backend {name!r} (choose {', '.join(BACKENDS)})", key="--backend"
        )
    if workers is not None and workers < 1:
        raise ConfigError(f"must be >= 1, got {workers}", key="--workers")
    if scheduler is not None and name != "dask":
        raise ConfigError("a scheduler address needs --backend dask", key="--scheduler")
