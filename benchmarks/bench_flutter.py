"""Benchmark of the flutter solvers (prints figures; not a test).

Figures, against the targets of issue 5:

1. the floor: one dense eigen-solve of the 2m x 2m companion matrix per reduced
   frequency (m = 30), numpy's batched ``eig`` over a stack of K;
2. a fixed-grid multi-mode sweep (m = 30) per K: aerodynamic assembly (one matrix
   product for the stack), the batched solve, tracking and the tidy table -- target
   within 1.5 x the floor;
3. a 30-mode default analysis (coarse sweep, refinement, Brent) -- target under 1 s;
4. the direct analysis of the 8-element cantilever -- target under 2 s.

The 30 modes are those of the cantilevered airfoil (Theodorsen derivatives) on a
48-element mesh.  Run:  .venv/bin/python benchmarks/bench_flutter.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.fem import assemble, Deck, modal, Model, read_model, Section
from flutterlab.flutter import direct, multimode
from flutterlab.flutter.analysis import solve_grid
from flutterlab.flutter.multimode import ModalProblem
from flutterlab.flutter.result import branch_table

ROOT = Path(__file__).resolve().parents[1]
E, G = 2.1e11, 8.1e10
SECTION = Section(E=E, G=G, area=1.0, I_vertical=2.1e12 / E, I_lateral=1.8e14 / E, J=4.1e11 / G,
                  mass=2.0e4, mass_inertia=5.44e6)


def cantilever(n_elements):
    deck = Deck(40.0, FlutterDerivatives.theodorsen(), wind=(0.0, 1.0, 0.0))
    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, 200.0, n_elements + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, deck=deck)
    model.fix(nodes[0], "all")
    return model


def best_of(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    m, n_K = 30, 200
    modes = modal(cantilever(48), m)
    K = np.geomspace(0.1, 3.0, n_K)

    # 1. floor: numpy's batched eig of the very companion matrices the sweep solves
    xi = np.full(m, 0.005)
    problem = ModalProblem(modes.omega, modes.generalized_mass, xi, modes.aero_terms(), modes.B_ref, 1.25)
    mass = problem.mass_stack(K)
    reduced = np.linalg.solve(mass, np.concatenate([problem.damping, problem.stiffness], 1).astype(complex))
    stack = np.zeros((n_K, 2 * m, 2 * m), dtype=complex)
    stack[:, :m], stack[:, m:, :m] = -reduced, np.eye(m)
    floor, _ = best_of(lambda: np.linalg.eig(stack))
    floor /= n_K

    # 2. fixed-grid sweep: assembly + solve + tracking + table, no refinement, no Brent
    sweep, tracked = best_of(lambda: solve_grid(problem, K, refine_grid=False))
    table, _ = best_of(lambda: branch_table(tracked, modes.B_ref, modes.labels))
    per_K = (sweep + table) / n_K
    full_fixed, result_fixed = best_of(lambda: multimode(modes, damping=0.005, K=K), repeat=3)

    # 3. default analysis, 30 modes
    default, result = best_of(lambda: multimode(modes, damping=0.005), repeat=3)

    # 4. direct, 8-element cantilever (the paper's model)
    model = read_model(ROOT / "data" / "models" / "cantilever_airfoil.json")
    t_direct, result_direct = best_of(lambda: direct(model), repeat=3)

    c = result.critical
    print(f"modes: {m} (cantilever airfoil, 48 elements); fixed grid: {n_K} values of K")
    print(f"1. floor, dense eig of the {2 * m}x{2 * m} companion matrix:  {floor * 1e3:7.3f} ms per K")
    print(f"2. fixed-grid sweep (assembly, solve, tracking, table): {per_K * 1e3:7.3f} ms per K "
          f"= {per_K / floor:.2f} x floor (target <= 1.5)")
    print(f"   whole multimode() on that grid (+ Brent on {len(result_fixed.onsets)} crossings): "
          f"{full_fixed:.3f} s")
    print(f"3. default 30-mode analysis (coarse + refinement + Brent):  {default:.3f} s (target < 1 s); "
          f"{result.branches['K'].nunique()} K solved, {len(result.onsets)} crossings; "
          f"U_f = {c.U:.4f} m/s, omega_f = {c.omega:.4f} rad/s")
    cd = result_direct.critical
    print(f"4. direct, 8-element cantilever ({assemble(model).n} DOFs):        {t_direct:.3f} s (target < 2 s); "
          f"U_f = {cd.U:.4f} m/s, omega_f = {cd.omega:.4f} rad/s (paper, Table 3: 99.12, 1.705)")


if __name__ == "__main__":
    main()
