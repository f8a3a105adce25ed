"""Where runs go: many independent runs cut into chunks and sent to this process, a local pool of
processes, a pool of threads, or a Dask cluster, with the results put back in input order.

    map_tasks(fn, tasks, ...)     [fn(*t) for t in tasks] on this process, a process pool, threads or Dask
    run_chunks(chunk_fn, ...)     one batch of trajectories cut into chunks, their summaries stacked
    run_threads(fn, jobs, ...)    [fn(**job) for job in jobs] on threads (for kernels that release the GIL)
    check_vary, check_run_options, first_event, raise_non_finite
                                  what a batch of compiled trajectories shares: the columns varied
                                  per trajectory, when a trajectory stops, its first event

Every run is computed by the same code whatever runs it, so the result is the same, to the last bit,
on any of them. A text progress bar (tqdm) is shown on an interactive terminal or in a Jupyter
kernel, unless the environment variable `VARP_BATCH` is set (the Makefile sets it for `make test`
and `make figures`); `progress=True/False` overrides.

A batch of trajectories records two events per trajectory, as row indices of the run (-1: never):

    reached    within `arrival_radius` of the target (source 0)
    collided   within `collision_radius` of an obstacle (sources 1, 2, ...)

and its outcome is the first that happened, collisions winning ties, or `timed_out`.
"""

from __future__ import annotations

import atexit
import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from multiprocessing import get_context

import numpy as np
import pandas as pd

from .checks import check_memory, nonnegative, positive_int
from .potentials import check_magnitudes, slope_columns

OUTCOMES = ("timed_out", "reached", "collided")
STOPPABLE = ("reached", "collided")
#: What a compiled loop writes into a trajectory's minimum-distance column when its state stopped
#: being finite (a distance is never negative, so it cannot be mistaken for one).
NON_FINITE = -2.0


_POOLS: dict = {}


def _worker_init():
    """In a pool's worker: leave Ctrl-C (SIGINT) to the parent, which cancels the sweep; otherwise an
    interrupt or a Jupyter kernel's shutdown prints a traceback from every idle worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of `workers` processes, kept for the next sweep (starting one takes a second)."""
    pool = _POOLS.get(workers)
    if pool is None:
        # spawn, not fork: forking a process that runs threads (a Jupyter kernel, a Dask client)
        # can deadlock the child.
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                                   initializer=_worker_init)
        _POOLS[workers] = pool
    return pool


@atexit.register
def _shutdown_pools():
    for pool in _POOLS.values():
        pool.shutdown(wait=False, cancel_futures=True)
    _POOLS.clear()


def show_progress(progress=None) -> bool:
    """Whether a progress bar is shown: `progress` if given, else on a terminal or in a Jupyter
    kernel, never when the environment variable VARP_BATCH is set (make test, make figures).

    >>> show_progress(False)
    False
    >>> show_progress("yes")
    Traceback (most recent call last):
    ...
    ValueError: progress must be None, True or False, got 'yes'
    """
    if progress is not None:
        if not isinstance(progress, bool):
            raise ValueError(f"progress must be None, True or False, got {progress!r}")
        return progress
    if os.environ.get("VARP_BATCH"):
        return False
    try:
        if sys.stderr is not None and sys.stderr.isatty():
            return True
    except (AttributeError, ValueError):
        pass
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None
    return shell is not None and hasattr(shell, "kernel")


def check_scheduler(scheduler):
    """A Dask scheduler's address as a notebook's `scheduler` parameter takes it: None (run here) or
    text such as "tcp://10.0.0.5:8786", checked before anything runs.

    >>> check_scheduler("tcp://10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    >>> check_scheduler("")
    Traceback (most recent call last):
    ...
    ValueError: scheduler must be the address of a Dask scheduler (text) or None, got ''
    """
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ValueError(f"scheduler must be the address of a Dask scheduler (text) or None, got {scheduler!r}")
    return scheduler


def dask_client(scheduler):
    """None for no scheduler, else a `dask.distributed.Client` of the scheduler at that address.

    >>> print(dask_client(None))
    None
    """
    if check_scheduler(scheduler) is None:
        return None
    from distributed import Client

    return Client(scheduler)


def map_tasks(fn, tasks: list, *, client=None, workers: int = 2, progress: bool | None = None,
              sizes: list | None = None, label: str = "tasks", unit: str = "task", threads: bool = False) -> list:
    """[fn(*t) for t in tasks], run on this process (workers=1), a local process pool, local threads
    (`threads`) or a Dask client, and returned in the order of `tasks` whichever finishes first.

    `fn` must be a module-level function (it is pickled to the workers). `sizes` weighs each task in
    the progress bar (trajectories per chunk, say). `threads` runs the local workers as threads of
    this process instead: for a compiled loop that releases the GIL (`nogil=True`), which then
    needs no worker to start, import varp and load numba's cache (some 3 s of CPU each).

    >>> map_tasks(pow, [(2, 3), (3, 2)], workers=1, progress=False)
    [8, 9]
    """
    workers = positive_int("workers", workers)
    if client is not None and not callable(getattr(client, "submit", None)):
        raise ValueError(f"client must be a dask.distributed.Client (or None), got {client!r}")
    from tqdm import tqdm

    sizes = [1] * len(tasks) if sizes is None else list(sizes)
    results = [None] * len(tasks)
    bar = tqdm(total=sum(sizes), desc=label, unit=unit, disable=not show_progress(progress),
               file=sys.stderr, dynamic_ncols=True, mininterval=0.5)
    futures = threads_pool = None
    try:
        if client is not None:
            from distributed import as_completed as dask_completed

            futures = [client.submit(fn, *t, pure=False) for t in tasks]
            index = {f.key: k for k, f in enumerate(futures)}
            for fut in dask_completed(futures):
                k = index[fut.key]
                results[k] = fut.result()
                bar.update(sizes[k])
        elif workers == 1 or len(tasks) <= 1:
            for k, t in enumerate(tasks):
                results[k] = fn(*t)
                bar.update(sizes[k])
        else:
            if threads:
                pool = threads_pool = ThreadPoolExecutor(max_workers=workers)   # this sweep's own
            else:
                pool = _pool(workers)                                           # kept for the next
            futures = {pool.submit(fn, *t): k for k, t in enumerate(tasks)}
            for fut in as_completed(futures):
                k = futures[fut]
                results[k] = fut.result()
                bar.update(sizes[k])
    except BaseException:
        # Interrupted or failed: drop the tasks not yet started, so the next sweep does not queue
        # behind them (a task already running finishes on its worker and is discarded).
        if futures is not None:
            if client is not None:
                client.cancel(list(futures))
            else:
                for fut in futures:
                    fut.cancel()
        raise
    finally:
        bar.close()
        if threads_pool is not None:
            threads_pool.shutdown(wait=True, cancel_futures=True)
    return results


def run_chunks(chunk_fn, per_trajectory: tuple, shared: tuple, warm: tuple, *, client, workers: int,
             chunk_size, progress, label: str) -> np.ndarray:
    """Run chunk_fn(*slices, *shared) over chunks of the per-trajectory arrays (see `map_tasks`);
    the chunks' summaries are stacked in input order.

    `warm` are the arguments of a one-step run, made here before the workers start so that numba
    compiles (or loads its cache) once, before the threads (or a Dask cluster's workers) call it.
    Locally the chunks run on `workers` threads (the compiled chunks release the GIL); on a Dask
    client, on its workers.

    >>> scaled = lambda x, s: (x * s)[:, None]          # one summary row per trajectory
    >>> run_chunks(scaled, (np.arange(5.0),), (10.0,), (np.zeros(1), 10.0), client=None, workers=1,
    ...            chunk_size=2, progress=False, label="test").ravel().tolist()
    [0.0, 10.0, 20.0, 30.0, 40.0]
    """
    n = per_trajectory[0].shape[0]
    if chunk_size is None:
        # about 8 chunks per worker (16 in this process), so that the progress bar moves and the
        # pool balances trajectories that stop early against ones that run to the end
        pieces = 8 * max(2, workers if client is None else _dask_threads(client))
        chunk_size = max(1, min(2000, -(-n // pieces)))
    bounds = [(a, min(n, a + chunk_size)) for a in range(0, n, chunk_size)]
    tasks = [tuple(arr[a:b] for arr in per_trajectory) + shared for a, b in bounds]
    if client is not None or (workers > 1 and len(tasks) > 1):
        chunk_fn(*warm)
    results = map_tasks(chunk_fn, tasks, client=client, workers=workers, progress=progress,
                        sizes=[b - a for a, b in bounds], label=label, unit="traj", threads=True)
    return np.concatenate(results, axis=0)


def _dask_threads(client) -> int:
    try:
        return int(sum(client.nthreads().values()))
    except Exception:  # noqa: BLE001 - a client that cannot say how big it is gets the default
        return 2


def run_threads(fn, jobs, workers: int = 2) -> list:
    """[fn(**job) for job in jobs] on `workers` threads, in the order of `jobs`.

    For compiled kernels that release the GIL (`nogil=True`), threads share the work without the
    cost of starting processes; each run is independent and deterministic, so the results do not
    depend on `workers`.

    >>> run_threads(lambda a, b: a + b, [{"a": 1, "b": 2}, {"a": 3, "b": 4}])
    [3, 7]
    """
    jobs = list(jobs)
    workers = positive_int("workers", workers)
    if workers == 1 or len(jobs) < 2:
        return [fn(**job) for job in jobs]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(lambda job: fn(**job), jobs))


# --------------------------------------------------------------------------------------------------
# what a batch of trajectories shares: the varied columns, when to stop, the first event
# --------------------------------------------------------------------------------------------------

def check_vary(vary, allowed: tuple, model: str) -> tuple[dict, int]:
    """The varied columns as equal-length 1-D float arrays (scalars broadcast), and their length.

    >>> vary, n = check_vary({"alpha": [1, 2, 3], "h": 0.1}, ("alpha", "h"), "Kelly")
    >>> {name: arr.tolist() for name, arr in vary.items()}, n
    ({'alpha': [1.0, 2.0, 3.0], 'h': [0.1, 0.1, 0.1]}, 3)
    >>> check_vary({"beta": [1]}, ("alpha", "h"), "Kelly")
    Traceback (most recent call last):
    ...
    ValueError: vary: 'beta' is not a column a Kelly batch can vary; known: alpha, h
    """
    if vary is None:
        return {}, 1
    if not isinstance(vary, dict):
        raise ValueError(f"vary must be a dict {{column: values}}, got {vary!r}")
    out = {}
    for name, values in vary.items():
        if name not in allowed:
            raise ValueError(f"vary: {name!r} is not a column a {model} batch can vary; "
                             f"known: {', '.join(allowed)}")
        try:
            arr = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"vary[{name!r}] must be numbers, got {values!r}") from None
        if arr.ndim > 1:
            raise ValueError(f"vary[{name!r}] must be a 1-D array (one value per trajectory), "
                             f"got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            bad = arr[~np.isfinite(arr)].ravel()[0]
            raise ValueError(f"vary[{name!r}] must be finite, got {float(bad)!r}")
        out[name] = arr
    lengths = {name: arr.size for name, arr in out.items() if arr.ndim == 1}
    if any(v == 0 for v in lengths.values()):
        raise ValueError(f"vary: empty array for {[k for k, v in lengths.items() if v == 0]}")
    if len(set(lengths.values())) > 1:
        raise ValueError(f"vary: the arrays must have one length (one value per trajectory), got {lengths}")
    n = next(iter(lengths.values()), 1)
    return {name: np.broadcast_to(arr, (n,)).astype(float) for name, arr in out.items()}, n


def check_run_options(stop_on, workers, chunk_size, client, progress, arrival_radius,
                       collision_radius) -> tuple:
    """The run options of a batch, checked: (stop_on as a tuple, workers, chunk_size, the two radii).

    >>> check_run_options("reached", 2, None, None, False, 0.1, 0.05)
    (('reached',), 2, None, 0.1, 0.05)
    >>> check_run_options("stopped", 2, None, None, False, 0.1, 0.05)
    Traceback (most recent call last):
    ...
    ValueError: stop_on: unknown outcome 'stopped'; a trajectory can stop when 'reached' or 'collided'
    """
    if isinstance(stop_on, str):
        stop_on = (stop_on,)
    try:
        stop_on = tuple(stop_on)
    except TypeError:
        raise ValueError(f"stop_on must be a sequence of outcome names, got {stop_on!r}") from None
    for name in stop_on:
        if name not in STOPPABLE:
            raise ValueError(f"stop_on: unknown outcome {name!r}; a trajectory can stop when "
                             f"{' or '.join(repr(s) for s in STOPPABLE)}")
    workers = positive_int("workers", workers)
    if chunk_size is not None:
        chunk_size = positive_int("chunk_size", chunk_size)
    if client is not None and not callable(getattr(client, "submit", None)):
        raise ValueError(f"client must be a dask.distributed.Client (or None), got {client!r}")
    show_progress(progress)
    arrival_radius = nonnegative("arrival_radius", arrival_radius)
    collision_radius = nonnegative("collision_radius", collision_radius)
    return stop_on, workers, chunk_size, arrival_radius, collision_radius


def column(vary: dict, name: str, default: float, n: int) -> np.ndarray:
    """The column `name` of `vary`, or `default` repeated n times where it is not varied.

    >>> column({"alpha": np.array([1.0, 2.0])}, "h", 0.01, 2).tolist()
    [0.01, 0.01]
    """
    return vary[name] if name in vary else np.full(n, float(default))


def check_batch_memory(n: int, sources: int, columns: int) -> None:
    """Refuse a batch of n trajectories whose per-trajectory arrays (source tables of `columns` numbers
    per source, initial states, summaries and the result table) would not fit in memory.

    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"VARP_MEMORY_LIMIT": "1G"}):
    ...     check_batch_memory(10 ** 9, 3, 8)
    Traceback (most recent call last):
    ...
    ValueError: trajectories = 1000000000 would need 1.28 TiB for their source tables, states and summary rows, more than the limit of 1 GiB (VARP_MEMORY_LIMIT)
    """
    check_memory("trajectories", n, n * (sources * columns + 64) * 8 * 2,
                 "their source tables, states and summary rows")


def target_terms(vary: dict, target, n: int, where: str):
    """The target's slope coefficients (k_a, l_a, k_r, l_r) per trajectory (`potentials.slope_columns`),
    from its columns Ca_T, la_T, Cr_T, lr_T where `vary` changes them, checked as a `Source` is.

    >>> from varp.potentials import Source
    >>> target = Source((0.0, 0.0), Ca=1.0, la=2.0)
    >>> [c.tolist() for c in target_terms({"Ca_T": np.array([1.0, 4.0])}, target, 2, "fig08")]
    [[0.5, 2.0], [2.0, 2.0], [0.0, 0.0], [1.0, 1.0]]
    """
    Ca, la, Cr, lr = (column(vary, f"{c}_T", getattr(target, c), n) for c in ("Ca", "la", "Cr", "lr"))
    check_magnitudes(Ca, la, Cr, lr, names=("Ca_T", "la_T", "Cr_T", "lr_T"), where=f"{where}: ")
    return slope_columns(Ca, la, Cr, lr)


def frame(vary: dict, n: int):
    """The varied columns as a table of n rows, the first columns of a batch's result.

    >>> frame({"alpha": np.array([1.0, 2.0])}, 2)
       alpha
    0    1.0
    1    2.0
    """
    return pd.DataFrame({name: arr for name, arr in vary.items()}, index=pd.RangeIndex(n))


def first_event(arrival, collision) -> np.ndarray:
    """The first event of each trajectory: collided (ties included), reached, or timed_out.

    >>> first_event(np.array([5, -1, 3, -1]), np.array([5, 4, -1, -1])).tolist()
    ['collided', 'collided', 'reached', 'timed_out']
    """
    collided = (collision >= 0) & ((arrival < 0) | (collision <= arrival))
    reached = (arrival >= 0) & ~collided
    return np.where(collided, "collided", np.where(reached, "reached", "timed_out")).astype(object)


def raise_non_finite(model: str, summary: np.ndarray, vary: dict, min_col: int, last_col: int):
    """Raise a ValueError naming the first trajectory whose summary marks it non-finite (NON_FINITE).

    >>> summary = np.array([[0.3, 10.0], [NON_FINITE, 7.0]])      # minimum distance, last step
    >>> raise_non_finite("Kelly", summary, {"alpha": np.array([1.0, 50.0])}, 0, 1)
    Traceback (most recent call last):
    ...
    ValueError: Kelly: trajectory 1 (alpha=50.0) became non-finite at step 7; the step size h is probably too large (1 trajectories affected)
    """
    bad = np.flatnonzero(summary[:, min_col] == NON_FINITE)
    if bad.size:
        i = int(bad[0])
        shown = ", ".join(f"{k}={float(v[i])!r}" for k, v in vary.items()) or "the set-up itself"
        raise ValueError(f"{model}: trajectory {i} ({shown}) became non-finite at step "
                         f"{int(summary[i, last_col])}; the step size h is probably too large "
                         f"({bad.size} trajectories affected)")
