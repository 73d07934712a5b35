"""Serial against 2 Dask worker processes on the multi-pylon bridge (issue 22; not a test).

The smallest multi-pylon model of bench_direct.py (4 pylons at r = 16, 7,834 DOFs), solved by
``direct`` serially and with a LocalCluster of 2 single-threaded worker processes started before the clock
(``flutterlab.cluster.local_cluster``, as ``client="local"`` starts them), in the same run, the two
alternating ``repeats`` times; prints each pair's times and ratio and the median pair, and checks
that the results are the same bitwise; then one more run on the workers, phase by phase (:func:`phases`:
where the two-worker run's time goes).  The times and the ratio land in the row of that size of
benchmarks/results/direct_scaling.csv (columns serial_wall_s, wall_2_workers_s, speedup_2_workers; the
others are bench_direct.py --scaling's), with the run's provenance in direct_scaling.json.  It needs
both cores: run it on an otherwise idle machine.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_cluster.py [n_pylons [workers [repeats]]]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def phases(client, model) -> list[dict]:
    """One more run on the cluster, task by task (``client.get_task_stream()``): per phase (the tasks of
    one ``Pool.map``, by key), its tasks, when its first started and its last ended (s from the call),
    the workers' compute seconds in it, and how long the first worker to finish waited for the last
    task; the gaps between phases are what ran where ``direct`` was called."""
    from flutterlab.flutter import direct

    client.get_task_stream()  # the stream so far, dropped
    start = time.time()
    direct(model, client=client)
    wall = time.time() - start
    tasks = {}
    for record in client.get_task_stream():
        key = str(record["key"])
        phase = key.rsplit("-", 1)[0] if key.startswith("flutterlab-") else key.split("-", 1)[0]
        for step in record["startstops"]:
            if step["action"] == "compute":
                tasks.setdefault(phase, []).append((step["start"] - start, step["stop"] - start, record["worker"]))
    rows, seen = [], {}
    for phase, spans in sorted(tasks.items(), key=lambda item: min(s for s, _, _ in item[1])):
        name = phase.split("-")[1] if phase.startswith("flutterlab-") else phase
        seen[name] = seen.get(name, 0) + 1
        name = name if seen[name] == 1 else f"{name} {seen[name]}"  # the sweep, then its re-solves
        last_end = {}
        for _, stop, worker in spans:
            last_end[worker] = max(last_end.get(worker, 0.0), stop)
        first, last = min(s for s, _, _ in spans), max(e for _, e, _ in spans)
        rows.append({"phase": name, "tasks": len(spans),
                     "start_s": round(first, 2), "end_s": round(last, 2),
                     "compute_s": round(sum(e - s for s, e, _ in spans), 2),
                     "end_wait_s": round(last - min(last_end.values()), 2) if len(last_end) > 1 else round(last - first, 2)})
    print(f"one more run, task by task: {wall:.1f} s")
    print(f"  {'phase':<14} {'tasks':>5} {'start s':>8} {'end s':>7} {'compute s':>9} {'end wait s':>10}")
    for row in rows:
        print(f"  {row['phase']:<14} {row['tasks']:>5} {row['start_s']:>8.2f} {row['end_s']:>7.2f} "
              f"{row['compute_s']:>9.2f} {row['end_wait_s']:>10.2f}")
    return [{"wall_s": round(wall, 2)}] + rows


def main(n_pylons: int = 4, workers: int = 2, repeats: int = 3):
    from distributed import Client

    from flutterlab.cluster import local_cluster

    from flutterlab.fem import assemble
    from flutterlab.flutter import direct
    from multi_pylon import multi_pylon

    model = multi_pylon(n_pylons, 16)
    print(f"multi-pylon bridge, {n_pylons} pylons: {assemble(model).n} DOFs")
    # serial and cluster runs alternate: a shared machine's speed drifts by 10-20 % within minutes
    # (the same serial run took 42.7-48.5 s in one hour), so each ratio is of two neighbouring runs
    pairs = []
    with local_cluster(workers) as cluster, Client(cluster) as client:
        for _ in range(repeats):
            start = time.perf_counter()
            serial = direct(model)
            t_serial = time.perf_counter() - start
            start = time.perf_counter()
            distributed = direct(model, client=client)
            t_cluster = time.perf_counter() - start
            pairs.append((t_serial, t_cluster))
            print(f"serial {t_serial:7.1f} s, {workers} worker processes {t_cluster:7.1f} s: "
                  f"speed-up {t_serial / t_cluster:.2f}x  {serial.problem.counts}", flush=True)
        timeline = phases(client, model)
    ratios = sorted(s / c for s, c in pairs)
    t_serial, t_cluster = pairs[[s / c for s, c in pairs].index(ratios[len(ratios) // 2])]
    print(f"median of {repeats}: serial {t_serial:.1f} s, {workers} workers {t_cluster:.1f} s, "
          f"speed-up {t_serial / t_cluster:.2f}x (range {ratios[0]:.2f}-{ratios[-1]:.2f}x)")
    same = (serial.branches.equals(distributed.branches) and serial.critical.U == distributed.critical.U
            and np.array_equal(serial.critical.vector, distributed.critical.vector))
    print(f"U_f = {serial.critical.U:.6f} m/s; the same result bitwise: {same}")
    if not same:
        raise SystemExit("2 workers did not give the serial result bitwise: nothing recorded")
    import datetime

    from bench_direct import RESULTS, SCALING_COLUMNS, commit, machine, merge_rows, record_provenance

    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    n = assemble(model).n
    merge_rows(RESULTS / "direct_scaling.csv",
               [{"kind": "multi-pylon", "size": n_pylons, "DOFs": n, "serial_wall_s": t_serial,
                 "wall_2_workers_s": t_cluster, "speedup_2_workers": t_serial / t_cluster}], SCALING_COLUMNS)
    record_provenance(RESULTS / "direct_scaling.json", f"bench_cluster multi-pylon {n_pylons} ({n} DOFs)",
                      {"commit": commit(), "date": stamp, "workers": workers,
                       "pairs_s": [[round(s, 2), round(c, 2)] for s, c in pairs], "phases": timeline,
                       "command": f"OPENBLAS_NUM_THREADS={machine()['OPENBLAS_NUM_THREADS']} .venv/bin/python "
                                  f"benchmarks/bench_cluster.py {n_pylons} {workers} {repeats}"})


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
