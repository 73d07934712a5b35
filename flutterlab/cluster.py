"""Where the independent solves of an analysis run: this process, or the workers of a Dask cluster.

The one way flutterlab gets a ``dask.distributed.Client`` (:func:`dask_client`) and maps a function
over independent items with data that is sent once (:class:`Pool`): the K sweep of
:func:`flutterlab.flutter.direct`, the p-k branches of ``in_wind`` / ``in_wind_direct`` and the
studies of :mod:`flutterlab.uncertainty` all go through it.

``client`` is, everywhere:

- a ``distributed.Client`` -- any cluster, e.g. ``Client("tcp://scheduler:8786")``;
- an address string ``"tcp://host:port"`` (a Client is opened on it for the call);
- ``"local"`` -- a ``LocalCluster`` of ``n_workers`` single-threaded worker *processes* for the
  call (processes of one thread each: SuperLU and LAPACK release the GIL, but a problem's counters
  and caches would be shared by the threads of one process);
- ``"serial"`` -- this process, no Dask;
- ``None`` -- the caller's default: serial for one analysis (``direct``, ``in_wind``), the active
  client or else a LocalCluster for a study.

``distributed`` is imported only when a cluster is used.
"""

from __future__ import annotations

import contextlib
import uuid
import warnings

from .errors import AnalysisInputError

__all__ = ["dask_client", "local_cluster", "Pool", "CHOICES", "WORKER_MALLOC"]

#: What ``client`` may be besides a Client or an address.
CHOICES = ("serial", "local")

#: glibc's allocator settings of the worker processes flutterlab starts.  Dask's nanny starts each worker
#: with MALLOC_TRIM_THRESHOLD_=65536, to hand freed memory back to the system; setting any of these
#: variables also fixes glibc's mmap threshold at 128 KiB, so every array of the direct solver's dense
#: n x p work above that size is mapped, zeroed and unmapped again: one block of 8 K of the 7,834-DOF
#: multi-pylon bridge took 28.7 s instead of 11.8 s in a plain process with Dask's setting alone, 16.2 s
#: with the mmap threshold at glibc's largest (32 MiB), 12.2 s with both below (2 workers were slower
#: than one process before).  A worker still returns its free heap above 64 MiB.
WORKER_MALLOC = {"MALLOC_TRIM_THRESHOLD_": str(64 * 2**20), "MALLOC_MMAP_THRESHOLD_": str(32 * 2**20)}


def _check(client, where):
    if client is None or not isinstance(client, str):
        return
    if client in CHOICES or client.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        return
    raise AnalysisInputError(
        f"{where}: client must be a dask Client, a scheduler address ('tcp://host:8786'), "
        f"'local', 'serial' or None, got {client!r}")


def _active_client():
    from distributed import get_client

    try:
        return get_client()
    except ValueError:  # no client active
        return None


@contextlib.contextmanager
def dask_client(client=None, n_workers=None, default="serial", where="flutterlab"):
    """The Client to use for the duration of a ``with`` block, or None for serial.

    ``client`` as the module docstring says; ``default`` what None means: ``"serial"`` (one
    analysis) or ``"active"`` (a study: the active client, else a LocalCluster of ``n_workers``
    worker processes started for the block).
    """
    _check(client, where)
    if client is None:
        client = default
    if isinstance(client, str) and client == "serial":
        yield None
        return
    if isinstance(client, str) and client == "active":
        active = _active_client()
        if active is not None:
            yield active
            return
        client = "local"
    from distributed import Client, LocalCluster

    if isinstance(client, str) and client == "local":
        with local_cluster(n_workers) as cluster, Client(cluster) as local:
            yield local
        return
    if isinstance(client, str):  # an address
        with Client(client) as remote:
            yield remote
        return
    yield client


#: What every worker of :func:`local_cluster` imports as it starts (``dask worker --preload ...`` on a
#: cluster of your own): unpickling the first problem otherwise imports numpy, scipy, pandas and
#: flutterlab inside the first analysis (1.4 s of the first scatter to two workers, measured on the
#: 7,834-DOF bridge, against 0.04 s for the problem itself).
PRELOAD = ("flutterlab.flutter.direct",)


def local_cluster(n_workers=None, **options):
    """A ``distributed.LocalCluster`` of ``n_workers`` single-threaded worker processes (None: one per core)
    whose allocator is set as :data:`WORKER_MALLOC` says; ``options`` go to ``LocalCluster``."""
    import dask
    from distributed import LocalCluster

    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **WORKER_MALLOC}
    # no dashboard; the scheduler's HTTP server (health checks) on a free port of the loopback, not on
    # 8787, which a second cluster on the machine would find taken
    # each worker imports the solvers as it starts (PRELOAD), not inside the first analysis
    settings = {"n_workers": n_workers, "threads_per_worker": 1, "processes": True, "dashboard_address": None,
                "scheduler_kwargs": {"dashboard_address": "127.0.0.1:0"}, "preload": list(PRELOAD), **options}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}):
        return LocalCluster(**settings)


def threads(client) -> int:
    """Worker threads of a cluster (1 for serial)."""
    if client is None:
        return 1
    return max(sum(client.nthreads().values()), 1)


def _apply(function, shared, item):
    return function(shared, item)


def _held(shared):
    return shared


def _gathered(futures) -> list:
    """The futures' results in their order, each fetched as soon as its task ends: a block of the
    7,834-DOF sweep returns 15 MB of eigenvectors, and ``client.gather`` fetched all 165 MB only after
    the last block, 0.2 s while both workers waited.  A task's error is raised as gather raises it."""
    from distributed import as_completed

    where = {future.key: i for i, future in enumerate(futures)}
    results = [None] * len(futures)
    for future, result in as_completed(futures, with_results=True):
        results[where[future.key]] = result
    return results


class Pool:
    """``function(shared, item)`` for each item, serially or on a cluster's workers.

    ``shared`` (a problem: a model and its assembled matrices) is the result of a task of its own,
    which the scheduler holds with its data: the workers fetch it where they need it and keep it for
    every ``map``; each item travels with its task, each result back.  Results keep the order of the
    items.  A task lost with a worker is recomputed by Dask on another one, and so is ``shared``
    when the worker holding it is lost.  (Scattered data cannot be recomputed, and a broadcast does
    not keep it everywhere: the scheduler's active memory manager drops the replicas no task waits
    for, every 2 s by default, so a killed worker could take the only copy and Dask cancelled the
    analysis, "lost scattered data".)  Serially (``client=None``) the same function runs on the
    same items in order, in this process.
    """

    def __init__(self, client, shared):
        self.client, self.shared = client, shared
        self._future = None
        if client is not None:
            with warnings.catch_warnings():
                # "large object in the task graph" (older distributed), "Sending large graph of size
                # 17 MiB" (distributed 2026, the 7,834-DOF problem): here on purpose, it is what makes
                # the problem recomputable when the worker holding it is lost
                warnings.filterwarnings("ignore", message=".*[Ll]arge object.*")
                warnings.filterwarnings("ignore", message="Sending large graph", category=UserWarning)
                self._future = client.submit(_held, shared, key=f"{type(shared).__name__}-{uuid.uuid4().hex}",
                                             pure=False)

    @property
    def workers(self) -> int:
        return threads(self.client)

    def map(self, function, items, name="flutterlab", spread=None):
        """``[function(shared, item) for item in items]``; on a cluster one task per item, its key
        ``name-<call>-<index>`` (what a dashboard or a test watching the scheduler sees).

        ``spread``: the tasks are placed on the workers round robin (a loose restriction: a task
        whose worker is gone runs on another); by default (None) when there are at most twice as many
        tasks as worker threads.  Dask queues a larger group of tasks and hands them to the workers as
        they free up; a smaller one it sends where its data is, and the shared problem is soon on one
        worker only (the active memory manager drops the copies no task waits for): the two re-solves
        of the 7,834-DOF sweep then ran on one worker, one after the other, while the other waited
        4.3 s, and the four continuation tasks likewise.  The items still travel inside their tasks:
        scattered to one worker each (as they were), an item was lost with its worker, and Dask
        cancelled its task ("lost dependencies") instead of running it elsewhere."""
        items = list(items)
        if self.client is None:
            return [function(self.shared, item) for item in items]
        if spread is None:
            spread = len(items) <= 2 * self.workers
        call = uuid.uuid4().hex[:12]
        keys = [f"{name}-{call}-{i}" for i in range(len(items))]
        if spread:
            workers = sorted(self.client.nthreads())
            futures = [self.client.submit(_apply, function, self._future, item, key=key,
                                          workers=[workers[i % len(workers)]], allow_other_workers=True)
                       for i, (item, key) in enumerate(zip(items, keys))]
        else:
            futures = self.client.map(_apply, [function] * len(items), [self._future] * len(items), items, key=keys)
        return _gathered(futures)

    def release(self):
        if self._future is not None:
            self._future.release()
            self._future = None
