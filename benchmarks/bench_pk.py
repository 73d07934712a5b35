"""Benchmark of the p-k method (prints figures; not a test).

1. the floor: the dense eigen-solves the modal p-k cannot avoid, one batched ``eig`` of the
   2m x 2m real companion matrix per root and iteration (m = 12, the IABSE full bridge), for as
   many root-iterations as the analysis below needed;
2. ``in_wind`` on the full bridge (BB3 derivatives), 66 speeds, all 12 branches, with the
   continuation, branch picking, onset refinement and table -- its ratio to the floor;
3. the same analysis following one branch (``follow="T-S-1"``);
4. the K sweep (``multimode``) of the same modes, for scale;
5. the full-order p-k (``in_wind_direct``) of the 8-element cantilever, 31 speeds, 7 branches,
   against ``direct``.

Run:  .venv/bin/python benchmarks/bench_pk.py   (timings on a shared machine are noisy: read ratios)
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from flutterlab import paper
from flutterlab.fem import Model, read_model
from flutterlab.flutter import direct, in_wind, in_wind_direct, multimode

ROOT = Path(__file__).resolve().parents[1]


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main():
    modes = paper.iabse.benchmark_modes("2a")
    speeds = np.arange(10.0, 75.01, 1.0)
    options = dict(rho=paper.iabse.RHO, damping=paper.iabse.DAMPING)
    t_pk, table = timed(lambda: in_wind(modes, speeds, **options))
    iterations = int(table["iterations"].sum())
    m = len(modes)
    rng = np.random.default_rng(0)
    stack = rng.standard_normal((iterations, 2 * m, 2 * m))
    t_floor, _ = timed(lambda: [np.linalg.eig(stack[i:i + m]) for i in range(0, iterations, m)])
    t_one, _ = timed(lambda: in_wind(modes, speeds, follow="T-S-1", **options))
    t_sweep, _ = timed(lambda: multimode(modes, **options))
    print(f"full bridge, {m} modes, {len(speeds)} speeds: {iterations} root-iterations")
    print(f"  floor (batched eig, {m} per call):   {t_floor:8.3f} s")
    print(f"  in_wind, all branches:               {t_pk:8.3f} s  ({t_pk / t_floor:.1f} x the floor)")
    print(f"  in_wind, follow T-S-1 only:          {t_one:8.3f} s")
    print(f"  multimode (K sweep), for scale:      {t_sweep:8.3f} s")
    model = read_model(ROOT / "data" / "models" / "cantilever_airfoil.json")
    t_direct_pk, _ = timed(lambda: in_wind_direct(model, np.arange(40.0, 130.01, 3.0), rho=1.25, n_branches=7))
    t_direct, _ = timed(lambda: direct(model, rho=1.25))
    print("cantilever, 48 DOFs:")
    print(f"  in_wind_direct, 31 speeds, 7 branches: {t_direct_pk:6.3f} s")
    print(f"  direct (K sweep), for scale:           {t_direct:6.3f} s")


if __name__ == "__main__":
    main()
