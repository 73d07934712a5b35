"""Benchmark of the direct (full-order) flutter solver at a real bridge's scale (issue 9; not a test).

Three families of models, each grown as a real bridge grows where it can be:

- "deck": uniform decks (the airfoil section of Table 1 continuous over 1, 5 and 17 spans of 200 m,
  5 m elements, on piers holding the deck vertically, laterally and in torsion);
- "cable-stayed": the three-span bridge of data/models/build_three_span.py with its deck and pylons
  meshed r = 1, 4, 16 times finer (the stays on the same anchors with the same tensions);
- "multi-pylon": the multi-pylon cable-stayed bridge of benchmarks/multi_pylon.py, N = 4, 8, 12
  pylons (the three-span model's deck, pylons and stay fans, main spans 385 to 424 m) at r = 16,
  7,834 to 23,890 DOFs; N = 2 is the cable-stayed r = 16 model, whose row the scaling fit reuses.

The 24,000-DOF case is the 12-pylon bridge.  The 100-span viaduct (23,702 DOFs) is no longer run:
it is not a sensible flutter model (its 30 lowest modes are all vertical and axial pass-band
modes, no torsion; the piers' torsional bearings make the 17-span deck's torsion modes 17-fold
degenerate), and the cable-stayed mesh is not refined beyond r = 16: pylon elements of 0.3 m
(r = 96) make ||K_s|| / ||M|| so large that round-off alone moves the low eigenvalues by about
1e-3 (eps ||K_s|| / (||M|| omega)), with any solver; a 24,000-DOF bridge has more members, not
shorter ones.

For each size it prints: DOFs, the solver, the number of K solved in full, time per K of the
sweep, the floor (one sparse LU of T(s) and one solve at the same size, measured in the same run),
the total time of the default ``direct`` run, peak memory (the process's maximum resident set, each
size in its own process), and U_f, omega_f.  Then the fitted exponent of the cost per K against
DOFs; the agreement with the dense solver where both run (on a short grid around the onset above
1,000 DOFs: the dense solve costs (2n)^3 per K); and the convergence of multimode with 30, 60 and
120 modes to direct on the largest cable-stayed model of the quick set.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_direct.py [--quick]
(--quick stops at about 4,500 DOFs.)  One size:  ... bench_direct.py --one multi-pylon 12 sparse
(kinds: deck <spans>, cable-stayed <r>, multi-pylon <pylons>).
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

#: (kind, size): uniform decks by spans, cable-stayed by mesh refinement factor, multi-pylon by pylons.
SIZES = [("deck", 1), ("deck", 5), ("deck", 17),
         ("cable-stayed", 1), ("cable-stayed", 4), ("cable-stayed", 16),
         ("multi-pylon", 4), ("multi-pylon", 8), ("multi-pylon", 12)]
#: The multi-pylon bridge's mesh: the finest cable-stayed one, never finer.
MULTI_PYLON_REFINEMENT = 16
#: Rows of another kind that are a family's member too: multi_pylon(2, r) is the cable-stayed model at r.
SAME_MODEL = {("cable-stayed", MULTI_PYLON_REFINEMENT): ("multi-pylon", 2)}
#: Elements per 200 m span of the uniform deck (5 m elements).
PER_SPAN = 40
QUICK_LIMIT = 4_500
DENSE_LIMIT = 1_500
DAMPING = 0.005


def viaduct(n_spans: int):
    """A uniform deck continuous over ``n_spans`` spans of 200 m (the airfoil's section, Table 1),
    on piers holding it vertically, laterally and in torsion; 5 m elements, so that the model grows
    by spans, as a real bridge does, not by an ever finer mesh of one span."""
    from bench_flutter import SECTION

    from flutterlab.derivatives import FlutterDerivatives

    from flutterlab.fem import assemble, read_model
    from flutterlab.fem import Deck, Model

    deck = Deck(40.0, FlutterDerivatives.theodorsen(), wind=(0.0, 1.0, 0.0))
    model = Model()
    n_elements = n_spans * PER_SPAN
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, 200.0 * n_spans, n_elements + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, up=(0.0, 0.0, 1.0), deck=deck)
    for i in range(0, n_elements + 1, PER_SPAN):
        model.fix(nodes[i], "uy uz rx")
    model.fix(nodes[0], "ux")
    return model


def build(kind: str, size: int):
    """The model of one size: a viaduct of ``size`` spans, the three-span bridge meshed ``size``
    times finer, or a bridge of ``size`` pylons."""
    from multi_pylon import multi_pylon, three_span

    if kind == "deck":
        return viaduct(size)
    if kind == "multi-pylon":
        return multi_pylon(size, MULTI_PYLON_REFINEMENT)
    if kind != "cable-stayed":
        raise ValueError(f"unknown kind {kind!r}; use deck, cable-stayed or multi-pylon")
    if size == 1:
        from flutterlab.fem import read_model

        return read_model(ROOT / "data" / "models" / "three_span_cable_stayed.json")
    # the two-pylon bridge is the three-span one (to round-off at size 1), its stays' tensions
    # those of the r = 1 anchor spacing at every refinement
    return multi_pylon(2, size, main_spans=[three_span().MAIN_SPAN])


def damping_of(kind):
    return DAMPING if kind == "deck" else 0.003


def one(kind: str, size: int, solver: str, grid=None) -> dict:
    """One run in this process: the figures as a dict (printed as JSON by --one).

    The sweep's parts are timed by benchmarks/bench_direct_parts.py's timers, in CPU seconds
    (``time.process_time``: on a shared machine the wall clock measures the others too), and
    counted only inside ``DirectProblem.solve`` (the sweep's blocks, re-solves included); the
    tracking is every call of ``tracking.track`` in the run.  ``floor`` is one sparse LU of T(1.5 i)
    and one solve (CPU, the least of five), in the same process after the run.
    """
    import flutterlab.flutter  # noqa: F401
    from bench_direct_parts import PARTS, floor, instrument

    from flutterlab.fem import assemble
    from flutterlab.flutter import direct

    module = sys.modules["flutterlab.flutter.direct"]
    analysis = sys.modules["flutterlab.flutter.analysis"]
    timers = instrument()
    model = build(kind, size)
    solved = {"K": 0, "wall": 0.0, "cpu": 0.0, "LUs": 0, "tracking": 0.0, "parts": dict.fromkeys(PARTS, 0.0)}
    original, track = module.DirectProblem.solve, analysis.track

    def timed(self, K, *args, **kwargs):
        before, lus = dict(timers.seconds), timers.factorizations
        start, cpu = time.perf_counter(), time.process_time()
        out = original(self, K, *args, **kwargs)
        solved["wall"] += time.perf_counter() - start
        solved["cpu"] += time.process_time() - cpu
        solved["K"] += len(K)
        solved["LUs"] += timers.factorizations - lus
        for part in PARTS:
            solved["parts"][part] += timers.seconds[part] - before[part]
        solved["problem"] = self
        return out

    def timed_track(*args, **kwargs):
        cpu = time.process_time()
        try:
            return track(*args, **kwargs)
        finally:
            solved["tracking"] += time.process_time() - cpu

    # where the sweep searched by shift-invert Arnoldi: on a projected model, the K whose projection did
    # not converge (each costs its projected iterations and then the search); on a small model, each
    # block's first K and the continuation's fallbacks
    arnoldi_strategy = sys.modules["flutterlab.flutter.arnoldi"].ArnoldiStrategy
    searched = arnoldi_strategy.solve

    def logged_search(self, K, *args, **kwargs):
        solved["arnoldi_K"].append(float(K))
        return searched(self, K, *args, **kwargs)

    solved["arnoldi_K"] = []
    module.DirectProblem.solve, analysis.track, arnoldi_strategy.solve = timed, timed_track, logged_search
    start, cpu = time.perf_counter(), time.process_time()
    result = direct(model, damping=damping_of(kind), solver=solver, K=grid, progress=False)
    total, total_cpu = time.perf_counter() - start, time.process_time() - cpu
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    c = result.critical
    onsets = result.onsets
    n_K = solved["K"]
    parts = {part: value / n_K for part, value in solved["parts"].items()}
    parts["other"] = solved["cpu"] / n_K - sum(v for p, v in parts.items() if p != "other")
    return {
        "kind": kind, "size": size, "solver": solver, "n": assemble(model).n, "n_K": n_K,
        "per_K": solved["cpu"] / n_K, "wall_per_K": solved["wall"] / n_K, "LUs_per_K": solved["LUs"] / n_K,
        "parts": parts, "tracking_per_K": solved["tracking"] / n_K,
        "floor": floor(solved["problem"], timers.factorize, 0.5), "total": total, "total_cpu": total_cpu,
        "peak_MB": peak,
        "U": None if c is None else c.U, "omega": None if c is None else c.omega,
        "K_f": None if c is None else c.K,
        "unstable": sorted(set(onsets.loc[onsets["kind"] == "onset", "mode"])),
        "onsets": [{name: (value.item() if hasattr(value, "item") else value) for name, value in row.items()}
                   for row in onsets.to_dict("records")],
        "message": result.message,
        "paths": result.problem.counts,
        "arnoldi_K": sorted(solved["arnoldi_K"]),
    }


def run_child(*args) -> dict:
    out = subprocess.run([sys.executable, __file__, "--one", *map(str, args)], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def multimode_by_count(modes, counts, zeta):
    """multimode on the first m of ``modes`` for each m in ``counts``, with the Rayleigh damping
    that gives ``zeta`` at the first two modes (as ``direct``): [(m, critical state or None)]."""
    from flutterlab.flutter import multimode
    from flutterlab.flutter.direct import rayleigh_coefficients

    a0, a1 = rayleigh_coefficients([(modes.omega[0], zeta), (modes.omega[1], zeta)])
    rows = []
    for m in counts:
        selected = modes.select(list(range(m)))
        xi = a0 / (2 * selected.omega) + a1 * selected.omega / 2
        rows.append((m, multimode(selected, damping=xi).critical))
    return rows


def convergence(kind, size, reference):
    """multimode with 2, 30, 60, 120 modes against direct (same Rayleigh ratios)."""
    from flutterlab.fem import modal

    rows = multimode_by_count(modal(build(kind, size), 120), (2, 30, 60, 120), damping_of(kind))
    return [(m, c.U, c.omega, (c.U - reference["U"]) / reference["U"]) for m, c in rows]


def print_row(r):
    print(f"{r['kind']:>14} {r['n']:>6} {r['solver']:>6} {r['n_K']:>4} {r['per_K']:>8.4f} {r['floor']:>8.4f} "
          f"{r['total']:>8.2f} {r['peak_MB']:>8.0f} {r['U']:>10.4f} {r['omega']:>8.5f}", flush=True)


def families(rows):
    """Rows by kind, each family with the rows of other kinds that are its members (SAME_MODEL)."""
    out = {}
    for r in rows:
        out.setdefault(r["kind"], []).append(r)
        alias = SAME_MODEL.get((r["kind"], r["size"]))
        if alias is not None:
            out.setdefault(alias[0], []).append(r)
    return {kind: sorted(mine, key=lambda r: r["n"]) for kind, mine in out.items()}


def print_exponents(rows):
    for kind, mine in families(rows).items():
        if len(mine) >= 2:
            slope = np.polyfit(np.log([r["n"] for r in mine]), np.log([r["per_K"] for r in mine]), 1)[0]
            print(f"{kind}: cost per K ~ DOFs^{slope:.2f} over {mine[0]['n']}-{mine[-1]['n']} DOFs (target <= 1.3)")


def main(quick: bool):
    """The sizes up to QUICK_LIMIT, the comparisons, then (unless quick) the largest sizes."""
    from flutterlab.fem import assemble

    header = (f"{'model':>14} {'DOFs':>6} {'solver':>6} {'K':>4} {'s/K':>8} {'floor':>8} {'total s':>8} "
              f"{'peak MB':>8} {'U_f':>10} {'omega_f':>8}")
    sizes = [(kind, size, assemble(build(kind, size)).n) for kind, size in SIZES]
    print(header)
    rows = []
    for kind, size, n in sizes:
        if n <= QUICK_LIMIT:
            rows.append(run_child(kind, size, "sparse"))
            print_row(rows[-1])
    print_exponents(rows)
    print("\nagreement with the dense solver")
    for r in rows:
        if r["n"] > DENSE_LIMIT:
            continue
        grid = None if r["n"] < 1000 else np.geomspace(0.97 * r["K_f"], 1.03 * r["K_f"], 3)
        extra = "" if grid is None else " (3 K around the onset)"
        s = r if grid is None else run_child(r["kind"], r["size"], "sparse", *grid)
        d = run_child(r["kind"], r["size"], "dense", *([] if grid is None else grid))
        print(f"{r['kind']:>14} {r['n']:>6}{extra}: dense {d['per_K']:.3f} s/K, sparse {s['per_K']:.4f} s/K; "
              f"U_f rel. diff {abs(s['U'] - d['U']) / d['U']:.1e}, omega_f {abs(s['omega'] - d['omega']) / d['omega']:.1e}; "
              f"unstable: {'same' if s['unstable'] == d['unstable'] else (s['unstable'], d['unstable'])}", flush=True)
    large = max((r for r in rows if r["kind"] == "cable-stayed"), key=lambda r: r["n"])
    print(f"\nmultimode against direct, {large['kind']} {large['n']} DOFs (direct U_f = {large['U']:.4f} m/s)")
    print(f"{'modes':>6} {'U_f':>10} {'omega_f':>8} {'rel. diff':>10}")
    for m, U, w, e in convergence(large["kind"], large["size"], large):
        print(f"{m:>6} {U:>10.4f} {w:>8.5f} {e:>10.2e}", flush=True)
    if quick:
        return
    print("\n" + header)
    for kind, size, n in sizes:
        if n > QUICK_LIMIT:
            rows.append(run_child(kind, size, "sparse"))
            print_row(rows[-1])
    print_exponents(sorted(rows, key=lambda r: r["n"]))


#: The scaling run (issue 22): the multi-pylon family at r = 16, by pylons (7,834 to 39,946 DOFs).
SCALING_PYLONS = (4, 8, 12, 20)
RESULTS = ROOT / "benchmarks" / "results"
#: One row per size: what bench_direct.py --scaling measures, and bench_cluster.py's columns, empty
#: until it runs (serial against 2 worker processes needs both cores: never under another's timing).
SCALING_COLUMNS = ["kind", "size", "DOFs", "solver", "n_K", "projected_K", "arpack_K", "LUs_per_K",
                   "cpu_per_K_s", "wall_per_K_s", "floor_s", "ratio_to_floor",
                   "assembly_s", "factorization_s", "lu_solves_s", "small_eig_s", "matching_s", "arpack_s",
                   "dense_other_s", "projected_solves_s", "tracking_s",
                   "total_wall_s", "total_cpu_s", "peak_rss_MB", "U_f", "omega_f", "K_f",
                   "serial_wall_s", "wall_2_workers_s", "speedup_2_workers", "commit", "date"]
#: bench_direct_parts.py's parts -> the CSV's per-K columns (CPU s per K of the sweep).
PART_COLUMNS = {"assembly": "assembly_s", "factorizations": "factorization_s", "LU solves": "lu_solves_s",
                "small dense eig": "small_eig_s", "matching": "matching_s", "ARPACK": "arpack_s",
                "other": "dense_other_s"}


def commit() -> str:
    """The worktree's commit, with "+dirty" when flutterlab/ or benchmarks/ differ from it (or
    $BENCH_COMMIT: a run from an exported copy of a commit, which has no git)."""
    import os

    if os.environ.get("BENCH_COMMIT"):
        return os.environ["BENCH_COMMIT"]
    head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    dirty = subprocess.run(["git", "status", "--porcelain", "flutterlab", "benchmarks/*.py"], cwd=ROOT,
                           capture_output=True, text=True)
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def machine() -> dict:
    """CPU model, cores, memory and the BLAS settings of this machine and run."""
    import os
    import platform

    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    memory = next((int(line.split()[1]) / 2**20 for line in Path("/proc/meminfo").read_text().splitlines()
                   if line.startswith("MemTotal")), None)
    import numpy
    import scipy

    return {"cpu": cpu, "cores": os.cpu_count(), "memory_GB": None if memory is None else round(memory, 1),
            "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", "unset (detected)"),
            "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "unset"),
            "python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "system": platform.platform()}


def csv_row(r: dict, stamp: str, version: str) -> dict:
    """The scaling CSV's row of one ``one`` result."""
    row = {"kind": r["kind"], "size": r["size"], "DOFs": r["n"], "solver": r["solver"], "n_K": r["n_K"],
           "projected_K": r["paths"]["projected"], "arpack_K": r["paths"]["arpack"],
           "LUs_per_K": r["LUs_per_K"], "cpu_per_K_s": r["per_K"], "wall_per_K_s": r["wall_per_K"],
           "floor_s": r["floor"], "ratio_to_floor": r["per_K"] / r["floor"],
           "projected_solves_s": sum(r["parts"][p] for p in ("LU solves", "small dense eig", "matching", "other")),
           "tracking_s": r["tracking_per_K"], "total_wall_s": r["total"], "total_cpu_s": r["total_cpu"],
           "peak_rss_MB": r["peak_MB"], "U_f": r["U"], "omega_f": r["omega"], "K_f": r["K_f"],
           "commit": version, "date": stamp}
    row.update({column: r["parts"][part] for part, column in PART_COLUMNS.items()})
    return row


def merge_rows(path: Path, rows: list, columns: list, key=("kind", "DOFs")) -> "pd.DataFrame":
    """Write ``rows`` into the CSV at ``path``, replacing the rows with the same key and keeping the
    columns they do not set (another benchmark's); sorted by DOFs."""
    import pandas as pd

    old = pd.read_csv(path, keep_default_na=False).to_dict("records") if path.exists() else []
    merged = {tuple(str(r[k]) for k in key): r for r in old}
    for row in rows:
        index = tuple(str(row[k]) for k in key)
        merged[index] = {**merged.get(index, {}), **row}
    table = pd.DataFrame(list(merged.values())).replace("", np.nan)
    for column in columns:
        if column not in table:
            table[column] = np.nan
    table = table[columns + [c for c in table.columns if c not in columns]].sort_values(list(key))
    path.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(path, index=False, float_format="%.6g")
    return table


def record_provenance(path: Path, name: str, entry: dict):
    """Add one run's provenance (commit, date, command) under ``name`` to the JSON at ``path``, with the
    machine's description."""
    record = json.loads(path.read_text()) if path.exists() else {"runs": {}}
    record["machine"] = machine()
    record["runs"][name] = entry
    path.write_text(json.dumps(record, indent=2, sort_keys=True) + "\n")


def scaling(pylons):
    """The scaling run: each size of the multi-pylon family in its own process, one after the other;
    each result lands in benchmarks/results/direct_scaling.csv (its onsets in
    direct_scaling_onsets.csv) as soon as it is measured, with its provenance in direct_scaling.json."""
    import datetime

    import pandas as pd

    version = commit()
    for n_pylons in pylons:
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
        r = run_child("multi-pylon", n_pylons, "sparse")
        row = csv_row(r, stamp, version)
        table = merge_rows(RESULTS / "direct_scaling.csv", [row], SCALING_COLUMNS)
        onsets = pd.DataFrame(r["onsets"]).assign(kind_model=r["kind"], DOFs=r["n"])
        path = RESULTS / "direct_scaling_onsets.csv"
        if path.exists():
            old = pd.read_csv(path)
            onsets = pd.concat([old[old["DOFs"] != r["n"]], onsets], ignore_index=True)
        onsets.sort_values(["DOFs", "U"]).to_csv(path, index=False, float_format="%.15g")
        record_provenance(RESULTS / "direct_scaling.json", f"multi-pylon {n_pylons} ({r['n']} DOFs)",
                          {"commit": version, "date": stamp, "arnoldi_K": r["arnoldi_K"],
                           "command": "OPENBLAS_NUM_THREADS=" + machine()["OPENBLAS_NUM_THREADS"]
                           + " .venv/bin/python benchmarks/bench_direct.py --scaling " + str(n_pylons)})
        print(f"multi-pylon {n_pylons:>2} pylons, {r['n']:>6} DOFs: {r['n_K']} K, {r['per_K']:.3f} CPU s/K "
              f"({r['LUs_per_K']:.1f} LUs), floor {r['floor']:.4f} s ({r['per_K'] / r['floor']:.0f}x), "
              f"total {r['total']:.0f} s, peak {r['peak_MB']:.0f} MB, U_f {r['U']}, "
              f"Arnoldi at K = {', '.join(f'{k:.4g}' for k in r['arnoldi_K']) or 'none'}", flush=True)
    family = table[table["kind"] == "multi-pylon"]
    if len(family) >= 2:
        slope = np.polyfit(np.log(family["DOFs"]), np.log(family["cpu_per_K_s"]), 1)[0]
        print(f"cost per K ~ DOFs^{slope:.2f} over {family['DOFs'].min()}-{family['DOFs'].max()} DOFs")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--scaling":
        scaling([int(a) for a in sys.argv[2:]] or SCALING_PYLONS)
    elif len(sys.argv) > 1 and sys.argv[1] == "--one":
        kind, size, solver, *grid = sys.argv[2:]
        print(json.dumps(one(kind, int(size), solver, [float(k) for k in grid] or None)))
    else:
        main("--quick" in sys.argv)
