"""How notebooks/_run.py and `flutterlab report` hand parameters to a notebook (flutterlab.app.notebook)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from flutterlab.app.notebook import default_results_dir, parameter_value, resolve_parameters

ROOT = Path(__file__).resolve().parents[1]


def test_path_parameters_resolve_against_the_callers_directory(tmp_path):
    given = {"derivatives_file": "mine.csv", "results_dir": "out", "modes_file": "/abs/modes.json",
             "B": 31.0, "deck_name": "mine.csv", "section_file": ""}
    resolved = resolve_parameters(given, tmp_path)
    assert resolved["derivatives_file"] == str(tmp_path / "mine.csv")
    assert resolved["results_dir"] == str(tmp_path / "out")
    assert resolved["modes_file"] == "/abs/modes.json"
    # only names ending in _file or _dir are paths; an empty path stays empty
    assert resolved["deck_name"] == "mine.csv" and resolved["B"] == 31.0 and resolved["section_file"] == ""


def test_results_go_next_to_the_executed_notebook():
    assert default_results_dir("/tmp/runs/my_run.ipynb") == Path("/tmp/runs/my_run_results")
    assert parameter_value("31") == 31 and parameter_value("null") is None and parameter_value("a b") == "a b"


def test_run_py_from_another_directory_leaves_the_books_results_alone(tmp_path):
    shutil.copy(ROOT / "data" / "derivatives" / "bb3_derivatives.csv", tmp_path / "mine.csv")
    results = ROOT / "results"
    before = {p.name: p.stat().st_mtime_ns for p in results.glob("*.csv")}
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    subprocess.run([sys.executable, str(ROOT / "notebooks" / "_run.py"),
                    str(ROOT / "notebooks" / "01_flutter_derivatives.ipynb"), "runs/first.ipynb",
                    "-p", "derivatives_file", "mine.csv"], cwd=tmp_path, env=env, check=True, timeout=600,
                   capture_output=True)
    assert (tmp_path / "runs" / "first.ipynb").exists()
    assert sorted(p.name for p in (tmp_path / "runs" / "first_results").glob("*.csv"))
    assert {p.name: p.stat().st_mtime_ns for p in results.glob("*.csv")} == before
