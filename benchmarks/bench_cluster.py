"""Serial against 2 Dask worker processes on the multi-pylon bridge (issue 22; not a test).

The smallest multi-pylon model of bench_direct.py (4 pylons at r = 16, 7,834 DOFs), solved by
``direct`` serially and with a LocalCluster of 2 single-threaded worker processes started before the clock
(``flutterlab.cluster.local_cluster``, as ``client="local"`` starts them), in the same run, the two
alternating ``repeats`` times; prints each pair's times and ratio and the median pair, and checks
that the results are the same bitwise.  The times and the ratio land in the row of that size of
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
                       "pairs_s": [[round(s, 2), round(c, 2)] for s, c in pairs],
                       "command": f"OPENBLAS_NUM_THREADS={machine()['OPENBLAS_NUM_THREADS']} .venv/bin/python "
                                  f"benchmarks/bench_cluster.py {n_pylons} {workers} {repeats}"})


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
