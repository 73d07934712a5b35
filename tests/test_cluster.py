"""The solves of an analysis on Dask (flutterlab.cluster): the serial results, bitwise.

Most tests use an in-process LocalCluster (``processes=False``: inproc transport, no TCP), so that
they pass offline and under ``unshare -n``.  The real-cluster test starts ``dask scheduler`` and two
``dask worker`` processes on 127.0.0.1 (and nothing else), kills one worker in the middle of the
work and checks the result is complete and the serial one; it is skipped where loopback is down.
"""

import operator
import os
import socket
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from flutterlab import cluster
from flutterlab.errors import AnalysisInputError
from flutterlab.fem import read_model
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.flutter import direct, in_wind, in_wind_direct
from flutterlab.modes import Modes
from flutterlab.uncertainty import FlutterAnalysis, monte_carlo, point_std

DATA = Path(__file__).resolve().parents[1] / "data"
CANTILEVER = DATA / "models" / "cantilever_airfoil.json"
FULL_BRIDGE = DATA / "modes" / "full_bridge_modes.json"
BB3 = DATA / "derivatives" / "bb3_derivatives.csv"
direct_module = sys.modules["flutterlab.flutter.direct"]


@pytest.fixture(scope="module")
def model():
    return read_model(CANTILEVER)


@pytest.fixture(scope="module")
def inproc(inprocess_client):
    return inprocess_client


@pytest.fixture
def project_small_models(monkeypatch):
    """The projected path serves models from PROJECTED_DOF up; the 48-DOF cantilever goes its way
    too.  The choice is made when the problem is built and travels with it to the workers."""
    monkeypatch.setattr(direct_module, "PROJECTED_DOF", 0)


def assert_same_result(a, b):
    """Bitwise: the same roots on every branch, the same onsets after refinement."""
    pd.testing.assert_frame_equal(a.branches, b.branches, check_exact=True)
    pd.testing.assert_frame_equal(a.onsets, b.onsets, check_exact=True)
    assert a.critical.U == b.critical.U and a.critical.omega == b.critical.omega
    np.testing.assert_array_equal(a.critical.vector, b.critical.vector)
    assert a.problem.counts == b.problem.counts


def test_the_direct_sweep_on_dask_is_the_serial_one_dense(model, inproc):
    serial = direct(model, solver="dense")
    assert_same_result(serial, direct(model, solver="dense", client=inproc))


def test_the_direct_sweep_on_dask_is_the_serial_one_projected(model, inproc, project_small_models):
    serial = direct(model, solver="sparse")
    assert serial.problem.counts["projected"] > 0
    assert_same_result(serial, direct(model, solver="sparse", client=inproc))


def test_the_crossings_and_the_continuation_points_are_solved_on_the_workers(model, inproc):
    """Step 5 of the analysis (the refinement of every crossing, a Newton continuation each) is one
    task per crossing on the cluster, and step 3's continuation points one task per branch whose
    damping may touch zero unseen (two on the cantilever), not serial loops where direct() was called."""
    from distributed import get_task_stream

    with get_task_stream(inproc) as stream:
        result = direct(model, solver="dense", client=inproc)
    keys = [task["key"] for task in stream.data]
    assert len([k for k in keys if k.startswith("flutterlab-crossing")]) == len(result.onsets) > 0
    assert len([k for k in keys if k.startswith("flutterlab-continuation")]) == 2


def test_a_block_depends_on_nothing_solved_before(model, project_small_models):
    """The warm start stays inside a block: solving a block again, after others, gives the same."""
    problem = direct_module.direct_problem(model, solver="sparse")[0]
    K = np.geomspace(0.2, 2.0, 3 * direct_module.BLOCK_K)
    first, counts = problem.solve_block(K[:direct_module.BLOCK_K])
    problem.solve_block(K[direct_module.BLOCK_K:])
    again, counts_again = problem.solve_block(K[:direct_module.BLOCK_K])
    np.testing.assert_array_equal(first.lam, again.lam)
    assert counts == counts_again and problem.counts["projected"] == 0  # solve_block changes nothing


def test_one_way_to_get_a_client():
    with cluster.dask_client(None) as c:
        assert c is None
    with cluster.dask_client("serial", default="active") as c:
        assert c is None
    with pytest.raises(AnalysisInputError, match="client must be"):
        with cluster.dask_client("parallel", where="direct"):
            pass
    pool = cluster.Pool(None, 10)
    assert pool.map(lambda shared, item: shared + item, [1, 2]) == [11, 12] and pool.workers == 1


def assert_same_table(a, b, exact=True):
    """Bitwise, or (the modal p-k, whose serial path solves the branches of a speed as one batch)
    each root within 1e-12 of |lambda|: far inside the p-k tolerance of 1e-11."""
    if exact:
        pd.testing.assert_frame_equal(a, b, check_exact=True)
        assert a.attrs["onsets"] == b.attrs["onsets"]
        assert a.attrs["critical"].U == b.attrs["critical"].U
        return
    assert a["converged"].tolist() == b["converged"].tolist() and a["branch"].tolist() == b["branch"].tolist()
    scale = np.nanmax(np.hypot(a["sigma"], a["omega"]))
    for column in ("sigma", "omega"):
        np.testing.assert_allclose(b[column], a[column], rtol=0, atol=1e-12 * scale, equal_nan=True)
    assert len(a.attrs["onsets"]) == len(b.attrs["onsets"])
    assert b.attrs["critical"].U == pytest.approx(a.attrs["critical"].U, rel=1e-10)


def test_in_wind_direct_on_dask_is_the_serial_table(model, inproc):
    speeds = np.arange(60.0, 120.01, 10.0)
    serial = in_wind_direct(model, speeds, rho=1.25, n_branches=4)
    assert serial.attrs["critical"] is not None
    assert_same_table(serial, in_wind_direct(model, speeds, rho=1.25, n_branches=4, client=inproc))


def test_in_wind_on_dask_is_the_serial_table(inproc):
    modes = Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(BB3))
    speeds = np.arange(10.0, 72.01, 2.0)
    serial = in_wind(modes, speeds, rho=1.22, damping=0.003)
    assert serial.attrs["critical"] is not None
    assert_same_table(serial, in_wind(modes, speeds, rho=1.22, damping=0.003, client=inproc), exact=False)


# ------------------------------------------------------------------ a real cluster on 127.0.0.1

LOOPBACK = "127.0.0.1"
DASK = Path(sys.executable).with_name("dask")


def _free_ports(count):
    """Ports free on 127.0.0.1 now (bound to port 0, then released); skip where loopback is down."""
    sockets = []
    try:
        for _ in range(count):
            s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            s.bind((LOOPBACK, 0))
            sockets.append(s)
        # binding succeeds on a loopback that is down (unshare -n): a connection tells
        sockets[0].listen(1)
        with socket.create_connection((LOOPBACK, sockets[0].getsockname()[1]), timeout=5):
            pass
        return [s.getsockname()[1] for s in sockets]
    except OSError as error:
        pytest.skip(f"no loopback network ({error})")
    finally:
        for s in sockets:
            s.close()


@pytest.fixture
def real_cluster(tmp_path):
    """``dask scheduler`` and two ``dask worker --nthreads 1`` processes (no nanny: a killed worker
    stays dead), all bound to 127.0.0.1; yields (client, {worker address: process}).  Every
    process is terminated afterwards, whatever happened."""
    distributed = pytest.importorskip("distributed")
    if not DASK.exists():
        pytest.skip("no dask command next to this Python")
    port, *worker_ports = _free_ports(3)
    address = f"tcp://{LOOPBACK}:{port}"
    # the workers' BLAS as this process's (the same threads give the same round-off): the serial
    # reference is computed here
    env = {**os.environ, "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", ""),
           "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "")}
    env = {k: v for k, v in env.items() if v != ""}
    log = open(tmp_path / "cluster.log", "w")
    processes = []
    try:
        processes.append(subprocess.Popen([str(DASK), "scheduler", "--host", LOOPBACK, "--port", str(port),
                                           "--no-dashboard"], env=env, stdout=log, stderr=subprocess.STDOUT))
        workers = {}
        for worker_port in worker_ports:
            process = subprocess.Popen([str(DASK), "worker", address, "--nthreads", "1", "--host", LOOPBACK,
                                        "--worker-port", str(worker_port), "--no-nanny", "--no-dashboard",
                                        "--death-timeout", "60"],
                                       env=env, stdout=log, stderr=subprocess.STDOUT)
            processes.append(process)
            workers[f"tcp://{LOOPBACK}:{worker_port}"] = process
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=30)
            yield client, workers
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        log.close()


def _log_tail(tmp_path, lines=40) -> str:
    """The end of the cluster's log (scheduler and workers), for a failure's message."""
    log = tmp_path / "cluster.log"
    return "\n".join(log.read_text().splitlines()[-lines:]) if log.exists() else ""


def _kill_a_busy_worker(client, workers, prefix, timeout=60.0):
    """Once a first task named ``prefix...`` has finished, kill a worker that is running another."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        done = any(str(key).startswith(prefix) for keys in client.has_what().values() for key in keys)
        busy = [w for w, keys in client.processing().items() if any(str(k).startswith(prefix) for k in keys)]
        if done and busy:
            workers[busy[0]].kill()
            return busy[0]
        time.sleep(0.02)
    return None


def test_a_real_cluster_with_a_killed_worker_gives_the_serial_results(model, real_cluster, tmp_path):
    client, workers = real_cluster
    # a direct sweep, dense, on both workers
    assert_same_result(direct(model, solver="dense"), direct(model, solver="dense", client=client))
    # a Monte Carlo study
    d = FlutterDerivatives.from_csv(BB3)
    analysis = FlutterAnalysis(Modes.from_json(FULL_BRIDGE, d), rho=1.22, damping=0.003)
    std = point_std(d, cov=0.05)
    serial = monte_carlo(analysis, d, std, 8, seed=3, client="serial", progress=False)
    on_cluster = monte_carlo(analysis, d, std, 8, seed=3, client=client, progress=False)
    np.testing.assert_array_equal(serial.samples["U"].to_numpy(), on_cluster.samples["U"].to_numpy())
    # the sparse sweep, one worker killed in the middle: a grid of four blocks (direct.CONTINUATION_BLOCK_K
    # K each at most), so that a block is still running when the first has finished (the default grid is
    # two blocks now, which the two workers can finish together)
    from flutterlab.flutter.direct import CONTINUATION_BLOCK_K

    grid = np.geomspace(0.2, 3.0, 4 * CONTINUATION_BLOCK_K)
    reference = direct(model, solver="sparse", K=grid)
    assert len(reference.problem.blocks(grid)) == 4
    outcome = {}

    def solve():
        try:
            outcome["result"] = direct(model, solver="sparse", client=client, K=grid)
        except Exception as error:  # reported below, with the test's failure
            outcome["error"] = error

    thread = threading.Thread(target=solve)
    thread.start()
    killed = _kill_a_busy_worker(client, workers, "flutterlab-sweep")
    thread.join(timeout=120)
    assert not thread.is_alive(), "the sweep did not finish within 120 s of the kill"
    assert "error" not in outcome, f"{outcome.get('error')!r}: {outcome.get('error')}\n" + _log_tail(tmp_path)
    assert killed is not None, "no task was running when the first one finished"
    assert workers[killed].poll() is not None and len(client.nthreads()) == 1
    assert_same_result(reference, outcome["result"])  # complete: Dask re-ran the lost block elsewhere


def test_spread_tasks_whose_worker_dies_run_on_another(real_cluster, tmp_path):
    """Pool.map(spread=True) places its tasks round robin (the continuation points): a worker that dies
    with tasks placed on it leaves them to the other, with their items.  (Scattered to one worker each,
    as they were, the items were lost with it and Dask cancelled their tasks: CI saw it once, when the
    killed-worker test's kill landed after the continuation's scatter.)"""
    client, workers = real_cluster
    pool = cluster.Pool(client, time.sleep)  # each task: operator.call(time.sleep, seconds)
    outcome = {}

    def run():
        try:
            outcome["result"] = pool.map(operator.call, [0.5] * 6, name="flutterlab-spread", spread=True)
        except Exception as error:  # reported below
            outcome["error"] = error

    thread = threading.Thread(target=run)
    thread.start()
    killed = _kill_a_busy_worker(client, workers, "flutterlab-spread")
    thread.join(timeout=60)
    assert killed is not None and not thread.is_alive()
    assert "error" not in outcome, f"{outcome.get('error')!r}: {outcome.get('error')}\n" + _log_tail(tmp_path)
    assert outcome["result"] == [None] * 6 and len(client.nthreads()) == 1


def _worker_after(shared, seconds):
    import distributed

    time.sleep(seconds)
    return distributed.get_worker().address


def test_a_few_tasks_are_spread_over_the_workers_though_the_problem_is_on_one(inproc):
    """Dask queues a group of more than twice as many tasks as worker threads and balances it; a
    smaller group it sends where its data is.  With the shared problem on one worker (as the active
    memory manager leaves it), every task of such a group ran there while the other worker waited
    (the two re-solves of a sweep).  Pool.map spreads a group that small over the workers."""
    import distributed

    pool = cluster.Pool(inproc, np.arange(10.0))
    distributed.wait(pool._future)
    assert len(inproc.who_has([pool._future])[pool._future.key]) == 1
    assert len(set(pool.map(_worker_after, [0.3] * 4, name="flutterlab-few"))) == 2
    pool.release()


def test_a_large_problem_is_held_on_the_cluster_without_a_warning(inproc):
    """The problem is a task's result on purpose (recomputable when its worker is lost): Dask's warning
    about a large graph (the 7,834-DOF problem is 17 MB) is not the user's concern."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pool = cluster.Pool(inproc, np.zeros(3_000_000))  # 24 MB
        assert pool.map(lambda shared, i: shared.size + i, [1]) == [3_000_001]
    pool.release()


def test_the_local_cluster_s_workers_keep_glibc_s_mmap_threshold_off_small_arrays():
    """Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also pins glibc's mmap threshold
    at 128 KiB: the direct solver's dense blocks were then mapped and unmapped at every use, and 2 workers were
    slower than one process (cluster.WORKER_MALLOC).  The workers flutterlab starts carry both settings."""
    _free_ports(1)  # skip where loopback is down
    with cluster.dask_client("local", n_workers=1) as client:
        environments = client.run(lambda: {name: os.environ.get(name) for name in cluster.WORKER_MALLOC})
    assert list(environments.values()) == [cluster.WORKER_MALLOC]


def test_the_shared_problem_survives_the_loss_of_the_only_worker_holding_it(real_cluster, tmp_path):
    """The scheduler's active memory manager keeps one copy of data no task waits for (every 2 s by
    default): a broadcast problem soon lives on one worker only.  Killing that worker must not lose
    it: the pool's tasks still run, on the other worker, with the same problem."""
    client, workers = real_cluster
    shared = np.arange(1000.0)
    pool = cluster.Pool(client, shared)
    np.testing.assert_array_equal(pool.map(operator.add, [1.0, 2.0])[1], shared + 2.0)
    deadline = time.monotonic() + 30
    while len(client.who_has([pool._future])[pool._future.key]) != 1 and time.monotonic() < deadline:
        time.sleep(0.1)
    (holder,) = client.who_has([pool._future])[pool._future.key]
    workers[holder].kill()
    while len(client.nthreads()) != 1 and time.monotonic() < deadline:
        time.sleep(0.1)
    assert len(client.nthreads()) == 1, _log_tail(tmp_path)
    out = pool.map(operator.add, [3.0, 4.0], spread=True)
    np.testing.assert_array_equal(out[0], shared + 3.0)
    np.testing.assert_array_equal(out[1], shared + 4.0)


@pytest.mark.parametrize("analysis", ["direct", "in_wind_direct"])
def test_a_scheduler_that_does_not_answer_is_found_before_the_assembly(model, monkeypatch, analysis):
    """The client is connected first: a wrong address fails in a second, not after the model's assembly
    and natural modes (minutes on a large model)."""
    import dask
    import distributed  # noqa: F401 (its config defaults are registered on import: not inside config.set)

    pk_direct = sys.modules["flutterlab.flutter.pk_direct"]
    assembled = []
    monkeypatch.setattr(direct_module, "_problem", lambda *a, **k: assembled.append(1))
    monkeypatch.setattr(pk_direct, "assemble", lambda *a, **k: assembled.append(1))
    port = _free_ports(1)[0]
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}), pytest.raises(OSError, match=str(port)):
        if analysis == "direct":
            direct(model, client=f"tcp://127.0.0.1:{port}")
        else:
            in_wind_direct(model, [10.0, 20.0], client=f"tcp://127.0.0.1:{port}")
    assert not assembled
