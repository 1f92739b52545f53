"""Where many independent evaluations run (sweeps, tolerance studies, calibration starts): a
``concurrent.futures.Executor``.

* local processes on all cores by default (``ProcessPoolExecutor``), in chunks so that the per-task overhead
  (pickling, one round trip) is small beside the work, the chunks shrinking towards the end so that no
  worker idles long while the last one finishes (guided scheduling);
* in this process (``workers=1``), for debugging and tiny jobs;
* a Dask distributed cluster: an existing scheduler (``dask_scheduler="tcp://host:8786"``) or a local one
  started for the job (``dask_local=N`` workers); ``pip install "vsu[dask]"``. This is how a sweep too big
  for one machine runs: start ``dask scheduler`` and ``dask worker ADDRESS`` on every machine (each with vsu
  installed), and pass the scheduler's address.

Each evaluation is a pure function of its inputs, so results do not depend on which executor ran them or in
which order the chunks came back: :func:`map_chunks` yields them tagged with their index.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import logging
import math
import os
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from ...errors import AnalysisError, InputError
from ...interrupts import checkpoint, deferred_signals, worker_init

__all__ = ["SerialExecutor", "ExecutorInfo", "open_executor", "map_chunks", "chunk_size", "chunk_bounds",
           "default_workers", "capped_workers", "check_dask_address", "MAX_WORKERS_PER_CORE",
           "DASK_TIMEOUT_S"]

log = logging.getLogger(__name__)

#: chunks in flight per worker (enough to keep every worker busy, few enough to bound memory)
IN_FLIGHT_PER_WORKER = 4
#: most items in one chunk
MAX_CHUNK = 64
#: guided scheduling: each chunk is about the items left / (this x workers)
GUIDED_SHARE = 4


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class SerialExecutor(cf.Executor):
    """An executor that runs each task at once, in the calling process."""

    def submit(self, fn, /, *args, **kwargs) -> cf.Future:
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        checkpoint()  # an interrupt that landed in a compiled call
        return fut


@dataclass(frozen=True)
class ExecutorInfo:
    """An open executor and what it is.

    Attributes
    ----------
    executor : concurrent.futures.Executor
    workers : int
        Workers it runs on (threads or processes across the cluster for Dask).
    kind : str
        ``"serial"``, ``"processes"`` or ``"dask"``.
    description : str
        For the user: ``"2 local processes"``, ``"dask cluster at tcp://..."``.
    """

    executor: cf.Executor
    workers: int
    kind: str
    description: str


def _check_count(value, field: str) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InputError(field, value, "an integer >= 1")
    return value


#: local worker processes allowed per core: more only costs memory (each holds a copy of vsu)
MAX_WORKERS_PER_CORE = 4
#: how long the parent waits for its stopped workers to be gone [s]
STOP_TIMEOUT_S = 2.0
#: default time to connect to a Dask scheduler [s]
DASK_TIMEOUT_S = 10.0
_DASK_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx", "inproc")


def capped_workers(workers: int | None) -> tuple[int, str | None]:
    """The local processes to start for ``workers`` (default: all cores), at most
    :data:`MAX_WORKERS_PER_CORE` per core; and the warning that says so when capped (else None)."""
    cores = default_workers()
    if workers is None:
        return cores, None
    cap = MAX_WORKERS_PER_CORE * cores
    if workers <= cap:
        return workers, None
    return cap, (f"workers {workers} capped at {cap} processes ({MAX_WORKERS_PER_CORE} per core on the "
                 f"{cores} cores this process may use; more only cost memory)")


def check_dask_address(address) -> str:
    """A Dask scheduler address (``tcp://HOST:PORT``, ``HOST:PORT``; schemes tcp, tls, ws, wss, ucx,
    inproc), checked before any connection is tried."""
    import re

    allowed = "a Dask scheduler address SCHEME://HOST:PORT or HOST:PORT, e.g. tcp://10.0.0.5:8786"
    text = str(address).strip()
    m = re.fullmatch(r"(?:([a-z]+)://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.-]+)(?::([0-9]{1,5}))?", text)
    if m is None or (m.group(1) or "tcp") not in _DASK_SCHEMES:
        raise InputError("dask_scheduler", address, allowed)
    if m.group(1) != "inproc" and (m.group(3) is None or not 0 < int(m.group(3)) < 65536):
        raise InputError("dask_scheduler", address, allowed + " (a port from 1 to 65535)")
    return text


def _check_timeout(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value <= 3600:
        raise InputError("dask_timeout_s", value, "a time in seconds, > 0 and at most 3600", unit="s")
    return float(value)


@contextlib.contextmanager
def _dask_executor(dask_scheduler: str | None, dask_local: int | None, timeout_s: float, quiet: bool
                   ) -> Iterator[ExecutorInfo]:
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError("dask", dask_scheduler or dask_local, 'the Dask extra installed: pip install '
                         '"vsu[dask]"') from None
    if quiet:  # Dask's INFO lines, here and in the workers it starts (they read the variable)
        logging.getLogger("distributed").setLevel(logging.ERROR)
        os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "error")
    with contextlib.ExitStack() as stack:
        if dask_local is not None:
            cluster = stack.enter_context(LocalCluster(
                n_workers=dask_local, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                processes=True, silence_logs=logging.ERROR if quiet else logging.WARNING))
            client = stack.enter_context(Client(cluster))
            where = f"a local Dask cluster of {dask_local} workers"
        else:
            try:
                client = stack.enter_context(Client(dask_scheduler, timeout=timeout_s))
            except (OSError, TimeoutError) as exc:
                raise InputError("dask_scheduler", dask_scheduler,
                                 f"the address of a running Dask scheduler, reached within {timeout_s:g} s "
                                 f"({' '.join(str(exc).split()) or type(exc).__name__})") from None
            where = f"the Dask cluster at {dask_scheduler}"
        n = max(1, sum(client.nthreads().values()))
        yield ExecutorInfo(client.get_executor(), n, "dask", f"{where} ({n} threads)")


def _stop(pool: cf.ProcessPoolExecutor) -> None:
    """Stop ``pool`` now (an interrupt or an error): pending work cancelled, every worker killed and reaped
    within :data:`STOP_TIMEOUT_S`; the executor's own thread, which then finds its workers gone, is quiet."""
    import threading

    processes = list((getattr(pool, "_processes", None) or {}).values())  # the stdlib has no public list
    manager = getattr(pool, "_executor_manager_thread", None)
    previous = threading.excepthook

    def quiet(args) -> None:  # the manager's complaints about cancelled futures of workers we killed
        if args.thread is not manager:
            previous(args)

    threading.excepthook = quiet
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        with contextlib.suppress(Exception):
            p.kill()
    deadline = time.monotonic() + STOP_TIMEOUT_S
    for p in processes:
        with contextlib.suppress(Exception):
            p.join(max(0.0, deadline - time.monotonic()))
    if manager is not None:
        manager.join(max(0.0, deadline - time.monotonic()))


@contextlib.contextmanager
def _process_pool(n: int) -> Iterator[ExecutorInfo]:
    pool = cf.ProcessPoolExecutor(max_workers=n, initializer=worker_init, initargs=(os.getpid(),))
    with deferred_signals():  # the workers start (fork) with interrupts held back until worker_init
        pool.submit(int)
    try:
        yield ExecutorInfo(pool, n, "processes", f"{n} local processes")
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


@contextlib.contextmanager
def open_executor(workers: int | None = None, *, dask_scheduler: str | None = None,
                  dask_local: int | None = None, dask_timeout_s: float = DASK_TIMEOUT_S, quiet: bool = False,
                  notify: Callable[[str], None] | None = None) -> Iterator[ExecutorInfo]:
    """Open the executor a job asked for; closed (its workers stopped) on leaving the ``with`` block, at
    once on an interrupt or an error (pending work cancelled, workers killed and reaped).

    Parameters
    ----------
    workers : int, optional
        Local processes (default: all cores; 1 runs in this process; at most :data:`MAX_WORKERS_PER_CORE`
        per core, capped with a warning to ``notify``).
    dask_scheduler : str, optional
        Address of a running Dask scheduler (``tcp://10.0.0.5:8786``), checked before connecting.
    dask_local : int, optional
        Start a local Dask cluster of this many worker processes on the loopback address for the job.
    dask_timeout_s : float
        How long to try to reach ``dask_scheduler`` [s].
    quiet : bool
        Dask's logging silenced (errors only).
    notify : callable, optional
        Called with a warning (a capped ``workers``); default the log.
    """
    workers = _check_count(workers, "workers")
    dask_local = _check_count(dask_local, "dask_local")
    dask_timeout_s = _check_timeout(dask_timeout_s)
    if dask_scheduler is not None and dask_local is not None:
        raise InputError("dask_local", dask_local, "either a scheduler address or a local cluster, not both")
    if dask_scheduler is not None or dask_local is not None:
        if dask_scheduler is not None:
            dask_scheduler = check_dask_address(dask_scheduler)
        with _dask_executor(dask_scheduler, dask_local, dask_timeout_s, quiet) as info:
            yield info
        return
    n, warning = capped_workers(workers)
    if warning:
        (notify or log.warning)(warning)
    if n == 1:
        yield ExecutorInfo(SerialExecutor(), 1, "serial", "this process")
        return
    with _process_pool(n) as info:
        yield info


def chunk_size(n_items: int, workers: int) -> int:
    """Items of the next task when ``n_items`` are left (guided scheduling): about 1 / :data:`GUIDED_SHARE`
    of each worker's share, at most :data:`MAX_CHUNK`, at least 1; the chunks shrink towards the end."""
    return max(1, min(MAX_CHUNK, math.ceil(n_items / max(1, GUIDED_SHARE * workers))))


def chunk_bounds(n: int, workers: int, size: int | None) -> Iterator[tuple[int, int]]:
    """(start, stop) of every chunk of ``n`` items: ``size`` each, or guided (:func:`chunk_size`)."""
    start = 0
    while start < n:
        stop = min(n, start + (chunk_size(n - start, workers) if size is None else max(1, int(size))))
        yield start, stop
        start = stop


def map_chunks(info: ExecutorInfo, fn: Callable, items: Sequence, *args, size: int | None = None
               ) -> Iterator[tuple[int, object]]:
    """Run ``fn(chunk, *args)`` (which returns one result per item of ``chunk``) over ``items`` in chunks
    (``size`` items each, default guided: :func:`chunk_size`); yield ``(index in items, result)`` as chunks
    complete (completion order, not input order).

    At most :data:`IN_FLIGHT_PER_WORKER` chunks per worker are submitted at a time. An exception raised
    by ``fn`` propagates (the remaining chunks are cancelled).
    """
    chunks = chunk_bounds(len(items), info.workers, size)
    pending: dict[cf.Future, int] = {}
    window = max(1, IN_FLIGHT_PER_WORKER * info.workers)

    def submit_next() -> bool:
        chunk = next(chunks, None)
        if chunk is None:
            return False
        pending[info.executor.submit(fn, list(items[chunk[0]:chunk[1]]), *args)] = chunk[0]
        return True

    for _ in range(window):
        if not submit_next():
            break
    try:
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for fut in sorted(done, key=pending.__getitem__):  # in sweep order when several are back
                start = pending.pop(fut)
                try:
                    results = fut.result()
                except cf.BrokenExecutor as exc:
                    raise AnalysisError(f"a worker process died ({exc}; killed by the system, out of "
                                        "memory?); rerun, with fewer --workers if it recurs") from None
                for k, result in enumerate(results):
                    yield start + k, result
                submit_next()
                checkpoint()
    finally:
        for fut in pending:
            fut.cancel()
