"""Where a K of the direct sweep goes (issue 22; not a test): its parts against the floor, in one run.

For each model of benchmarks/bench_direct.py's families (``build(kind, size)``), one block of BLOCK_K
consecutive K from the middle of the default grid is solved as the sweep solves it
(``DirectProblem.solve``), with timers around its parts:

- assembly: ``M + A_ae(K)``, ``T(s)`` and the sparse matrices on their pattern (``SparsePencil``);
- factorizations: the sparse LUs (SuperLU), with their count per K;
- LU solves: the triangular solves with them (outside ARPACK's);
- ARPACK: shift-invert Arnoldi, its own solves included (the path below PROJECTED_DOF DOFs);
- small dense eig: the companion solves of the projected (Rayleigh-Ritz) problem and of the predictor;
- matching: the assignment of roots to the predicted branches;
- other: the rest (dense n x p products and orthogonalization of the projected basis, residuals,
  error estimates);

and the tracking of the block.  The floor is the benchmark's (one sparse LU of ``T(1.5 i)`` and one
solve), measured in the same process, the least of five.  CPU time (``time.process_time``): on a
machine shared with other work the wall clock measures the others.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_direct_parts.py [--quick] [kind size ...]
(default: cable-stayed 1, cable-stayed 4, multi-pylon 4 -- 244, about 1,000 and 7,834 DOFs; --quick the
first two; kinds and sizes as bench_direct.py's --one).
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

DEFAULT = [("cable-stayed", 1), ("cable-stayed", 4), ("multi-pylon", 4)]
PARTS = ("assembly", "factorizations", "LU solves", "ARPACK", "small dense eig", "matching", "other")


class _Timers:
    """CPU seconds per part, and the count of sparse LUs."""

    def __init__(self):
        self.seconds, self.factorizations, self._depth = dict.fromkeys(PARTS, 0.0), 0, 0

    def wrap(self, part, function):
        def timed(*args, **kwargs):
            # a part called inside another (ARPACK's LU solves) is counted once, in the outer one
            self._depth += 1
            start = time.process_time()
            try:
                return function(*args, **kwargs)
            finally:
                self._depth -= 1
                if self._depth == 0:
                    self.seconds[part] += time.process_time() - start
        return timed


def instrument() -> _Timers:
    """Timers around the direct solver's parts, installed in its modules for the rest of the process
    (the sparse LUs counted, every one, wherever they are factored: the sweep, Newton's polishing,
    the refinement of the crossings; a caller that wants the sweep's alone takes differences)."""
    modules = {name: importlib.import_module(f"flutterlab.flutter.{name}")
               for name in ("sparse", "projected", "arnoldi", "eigen", "predictor")}
    sparse = modules["sparse"]
    timers = _Timers()
    factorize = sparse.factorize

    class _LU:
        def __init__(self, lu):
            self._lu = lu

        def solve(self, b, trans="N"):
            return timers.wrap("LU solves", self._lu.solve)(b, trans=trans)

    def counted(matrix, *args, **kwargs):
        timers.factorizations += 1
        lu = timers.wrap("factorizations", factorize)(matrix, *args, **kwargs)
        return None if lu is None else _LU(lu)

    for name in ("sparse", "projected", "arnoldi", "eigen"):
        if hasattr(modules[name], "factorize"):
            modules[name].factorize = counted
    for name in ("mass_values", "coefficients", "T", "T_banded"):
        setattr(sparse.SparsePencil, name, timers.wrap("assembly", getattr(sparse.SparsePencil, name)))
    for name in ("projected", "predictor"):
        modules[name].companion_roots = timers.wrap("small dense eig", modules[name].companion_roots)
    for name in ("projected", "arnoldi"):
        modules[name].select_continuing = timers.wrap("matching", modules[name].select_continuing)
    modules["arnoldi"].spla.eigs = timers.wrap("ARPACK", modules["arnoldi"].spla.eigs)
    timers.factorize = factorize  # the uninstrumented one, for the floor
    return timers


def floor(problem, factorize, K: float, repeats: int = 5) -> float:
    """The benchmark's floor (CPU s): one sparse LU of ``T(1.5 i)`` at K and one solve, the least of
    ``repeats`` (``factorize``: :func:`flutterlab.flutter.sparse.factorize`, not the timed one), and
    of the two ways the solver factors T: SuperLU's own ordering, and the projected path's banded one
    (``P T P^T`` in the pencil's reverse Cuthill-McKee ordering, :data:`.projected.BANDED_OPTIONS`),
    10-25 % cheaper: a floor on the dearer LU would flatter the ratio."""
    from flutterlab.flutter.projected import BANDED_OPTIONS

    pencil = problem.pencil
    values = pencil.mass_values(float(K))
    rhs = np.ones(problem.n, dtype=complex)
    floors = []
    for _ in range(repeats):
        start = time.process_time()
        factorize(pencil.T(1.5j, values)).solve(rhs)
        floors.append(time.process_time() - start)
        start = time.process_time()
        order = pencil.banded_order()[0]
        factorize(pencil.T_banded(1.5j, values), BANDED_OPTIONS).solve(rhs[order])
        floors.append(time.process_time() - start)
    return min(floors)


def parts(kind: str, size: int) -> dict:
    """The parts of one block of K of the model's default sweep (CPU s per K) and its floor."""
    from bench_direct import build, damping_of

    import flutterlab.flutter  # noqa: F401
    from flutterlab.fem import assemble

    modules = {name: importlib.import_module(f"flutterlab.flutter.{name}")
               for name in ("direct", "tracking", "inputs")}
    direct = modules["direct"]
    model = build(kind, size)
    problem, _ = direct.direct_problem(model, damping=damping_of(kind))
    checked = modules["inputs"].direct_inputs(model, problem.rho, "consistent", damping_of(kind), "auto", 30)
    grid, _ = modules["inputs"].frequency_grid(None, checked.terms, checked.asm.B_ref)
    middle = len(grid) // 2 - direct.BLOCK_K // 2
    block = grid[middle:middle + direct.BLOCK_K]
    timers = instrument()
    factorize = timers.factorize

    start = time.process_time()
    eigen = problem.solve(block)
    total = time.process_time() - start
    start = time.process_time()
    modules["tracking"].track(eigen)
    tracking = time.process_time() - start

    lowest = floor(problem, factorize, block[0])
    n_K = len(block)
    seconds = {part: value / n_K for part, value in timers.seconds.items()}
    seconds["other"] = total / n_K - sum(v for p, v in seconds.items() if p != "other")
    return {"kind": kind, "size": size, "n": assemble(model).n, "per_K": total / n_K, "floor": lowest,
            "LUs_per_K": timers.factorizations / n_K, "parts": seconds, "tracking": tracking / n_K,
            "path": "projected" if problem.counts["projected"] else "Arnoldi"}


def main(models):
    print(f"{'model':>16} {'DOFs':>6} {'path':>9} {'s/K':>7} {'floor':>7} {'ratio':>6} {'LU/K':>5} "
          + " ".join(f"{p[:10]:>10}" for p in PARTS) + f" {'tracking':>9}")
    for kind, size in models:
        r = parts(kind, size)
        print(f"{kind + ' ' + str(size):>16} {r['n']:>6} {r['path']:>9} {r['per_K']:>7.4f} {r['floor']:>7.4f} "
              f"{r['per_K'] / r['floor']:>6.0f} {r['LUs_per_K']:>5.1f} "
              + " ".join(f"{r['parts'][p]:>10.4f}" for p in PARTS) + f" {r['tracking']:>9.4f}", flush=True)


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--quick"]
    chosen = [(args[i], int(args[i + 1])) for i in range(0, len(args), 2)] if args else \
        (DEFAULT[:2] if "--quick" in sys.argv else DEFAULT)
    main(chosen)
