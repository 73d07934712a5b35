"""The benchmarks' own bookkeeping (benchmarks/bench_direct.py): what the scaling table and the
performance page report is counted from the run it describes.

The benchmark times the direct solver by wrapping its functions; a wrapper that no longer fits what it
wraps breaks the scaling run only when the run reaches it (the re-solves' anchors did, unnoticed until
the next scaling run).  So one small run, in a process of its own (the timers stay installed in the
modules they wrap), is checked against the solver run here.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT / "benchmarks"


@pytest.fixture(scope="module")
def report():
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    out = subprocess.run([sys.executable, str(BENCHMARKS / "bench_direct.py"), "--one", "cable-stayed", "1", "sparse"],
                         capture_output=True, text=True, env=env, cwd=ROOT, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout)


def test_every_K_the_sweep_solved_is_counted_once_with_the_path_that_solved_it(report):
    paths = report["paths"]
    assert report["n_K"] == paths["continued"] + paths["arpack"] + paths["projected"]
    # each Arnoldi search is listed with its K (the record says where the sweep searched)
    assert len(report["arnoldi_K"]) == paths["arpack"] > 0
    assert report["arnoldi_K"] == sorted(report["arnoldi_K"])


def test_the_parts_of_a_K_add_up_to_no_more_than_its_cost_and_the_floor_is_a_real_LU(report):
    measured = {part: seconds for part, seconds in report["parts"].items() if part != "other"}
    assert all(seconds >= 0 for seconds in measured.values())
    assert sum(measured.values()) <= report["per_K"] * (1 + 1e-9)
    assert 0 < report["floor"] < report["per_K"]


def test_the_benchmarked_flutter_speed_is_the_solvers(report):
    sys.path.insert(0, str(BENCHMARKS))
    try:
        from bench_direct import build, damping_of
    finally:
        sys.path.remove(str(BENCHMARKS))
    from flutterlab.flutter import direct

    result = direct(build("cable-stayed", 1), damping=damping_of("cable-stayed"), progress=False)
    # the refinement resolves K to 1e-10 (onset.K_TOLERANCE); another process may round differently
    assert report["U"] == pytest.approx(result.critical.U, rel=1e-9)
    assert report["n"] == result.problem.n
