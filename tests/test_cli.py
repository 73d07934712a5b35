"""The ``flutterlab`` command: it reports what the library computes, and bad input ends in a message, not a traceback.

The numbers the command prints are checked against the library's own analysis of the
same files (the analyses themselves are tested against references in test_flutter_*).
"""

import json
import os
import re
import subprocess
import sys

import pytest

from flutterlab.cli import main
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.flutter import direct, multimode
from flutterlab.fem.io import read_model
from flutterlab.modes import Modes

from shipped import BB3, STOREBAELT
from shipped import CANTILEVER as AIRFOIL
from shipped import FULL_BRIDGE_MODES as MODES
from shipped import SECTION_MODEL as SECTION


def run(argv, capsys):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def printed_U(out: str) -> float:
    return float(re.search(r"critical: U = ([0-9.]+) m/s", out).group(1))


def test_flutter_on_modes_prints_the_critical_state_and_writes_the_tables(tmp_path, capsys):
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", STOREBAELT, "--out", tmp_path], capsys)
    assert status == 0, err
    expected = multimode(Modes.from_json(MODES, FlutterDerivatives.from_csv(STOREBAELT))).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert f"branch {expected.branch} ({expected.mode})" in out
    # the file's rho and damping were used, and the output says so
    assert "rho = 1.22 kg/m^3" in out and "damping ratio = 0.003" in out
    assert "participating modes" in out and "onset" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["branches.csv", "onsets.csv", "participation.csv", "v-g.png"]
    assert (tmp_path / "v-g.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_flutter_options_reach_the_analysis(capsys):
    status, out, _ = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", "V-S-1,T-S-1",
                          "--rho", "1.25", "--damping", "0.005"], capsys)
    assert status == 0
    modes = Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3))
    expected = multimode(modes, use=["V-S-1", "T-S-1"], rho=1.25, damping=0.005)
    assert printed_U(out) == pytest.approx(expected.critical.U, abs=5e-5)
    assert "overrides 1.22" in out and "overrides 0.003" in out


def test_flutter_on_a_model_runs_the_direct_analysis(capsys):
    status, out, err = run(["flutter", "--model", AIRFOIL], capsys)
    assert status == 0, err
    expected = direct(read_model(AIRFOIL)).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert "direct analysis" in out


def test_check_reads_each_kind_of_file(capsys):
    status, out, _ = run(["check", BB3, MODES, SECTION, AIRFOIL], capsys)
    assert status == 0
    lo, hi = FlutterDerivatives.from_csv(BB3).K_range
    assert f"from {lo:.5g} to {hi:.5g}" in out
    assert "12 modes" in out and "T-S-1" in out            # the modes file
    assert "section model, 3 modes" in out                 # the section file
    model = read_model(AIRFOIL)
    assert f"{len(model.nodes)} nodes" in out and "free DOFs" in out


def test_bad_input_exits_non_zero_with_the_message(tmp_path, capsys):
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps({"B": 31.0, "deck_nodes": [], "modes": []}))
    status, _, err = run(["flutter", "--modes", broken, "--derivatives", BB3], capsys)
    assert status == 1 and "broken.json" in err and "'modes' is empty" in err
    status, _, err = run(["flutter", "--modes", MODES], capsys)
    assert status == 1 and "--derivatives" in err
    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", "T-S-9"], capsys)
    assert status == 1 and "T-S-9" in err
    status, out, _ = run(["check", tmp_path / "missing.csv", BB3], capsys)
    assert status == 1 and "INVALID" in out and "bb3_derivatives.csv: flutter-derivative table" in out


def test_the_module_runs_as_a_command_without_traceback(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("K,H1\n0.5,abc\n")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-m", "flutterlab", "flutter", "--section", str(SECTION),
                           "--derivatives", str(bad)], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 1
    assert "bad.csv" in done.stderr and "Traceback" not in done.stderr + done.stdout
    help_text = subprocess.run([sys.executable, "-m", "flutterlab", "--help"], capture_output=True, text=True,
                               env=env, timeout=120)
    assert help_text.returncode == 0 and "report" in help_text.stdout and "check" in help_text.stdout


def test_report_is_one_offline_html_page(tmp_path, capsys):
    page = tmp_path / "report.html"
    status, out, err = run(["report", "--quiet", "--section", SECTION, "--derivatives", STOREBAELT,
                            "-o", page, "--out", tmp_path / "tables"], capsys)
    assert status == 0, err
    html = page.read_text(encoding="utf-8")
    expected = multimode(Modes.section_from_json(SECTION, FlutterDerivatives.from_csv(STOREBAELT))).critical
    assert f"U = {expected.U:.4f} m/s" in html
    assert "Traceback" not in html
    assert html.count("data:image/png;base64") >= 3          # derivatives, shapes, V-g: embedded
    assert "<script" not in html                              # nothing fetched from a CDN
    assert "In-wind response" in html and "p-k: flutter at" in html   # the p-k diagram ran
    assert (tmp_path / "tables" / "branches.csv").exists()


def test_report_on_bad_input_fails_before_a_kernel_starts(tmp_path, capsys):
    status, _, err = run(["report", "--quiet", "--modes", tmp_path / "nothing.json", "--derivatives", BB3,
                          "-o", tmp_path / "r.html"], capsys)
    assert status == 1 and "nothing.json" in err
    assert not (tmp_path / "r.html").exists()


# --- issue 24: the command's other paths, with the numbers they print ---------------------------------

def test_one_damping_ratio_per_mode_reaches_the_analysis(capsys):
    modes = Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3))
    ratios = [0.003 + 0.0005 * r for r in range(len(modes.omega))]
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", BB3,
                            "--damping", ",".join(f"{x:g}" for x in ratios)], capsys)
    assert status == 0, err
    expected = multimode(modes, damping=ratios).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    # and it is not the analysis with the file's single ratio
    assert abs(expected.U - multimode(modes).critical.U) > 1e-3


def test_a_models_derivatives_replaced_from_the_command_line(capsys):
    status, out, err = run(["flutter", "--model", AIRFOIL, "--derivatives", STOREBAELT], capsys)
    assert status == 0, err
    model = read_model(AIRFOIL)
    for deck in model.decks:
        deck.derivatives = FlutterDerivatives.from_csv(STOREBAELT)
    expected = direct(model).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert abs(expected.U - direct(read_model(AIRFOIL)).critical.U) > 1.0  # Theodorsen's is another speed
    assert "replace those the model's decks name" in out


def test_a_section_model_from_the_command_line(capsys):
    status, out, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT], capsys)
    assert status == 0, err
    expected = multimode(Modes.section_from_json(SECTION, FlutterDerivatives.from_csv(STOREBAELT))).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)


def test_what_out_writes_is_the_analysis(tmp_path, capsys):
    import numpy as np
    import pandas as pd

    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--out", tmp_path], capsys)
    assert status == 0, err
    result = multimode(Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3)))
    for name, frame in (("branches", result.branches), ("onsets", result.onsets),
                        ("participation", result.participation)):
        written = pd.read_csv(tmp_path / f"{name}.csv")
        assert len(written) == len(frame), name
        numeric = [c for c in frame.columns if pd.api.types.is_numeric_dtype(frame[c])]
        assert numeric, name
        for column in numeric:
            np.testing.assert_allclose(written[column].to_numpy(dtype=float), frame[column].to_numpy(dtype=float),
                                       rtol=1e-9, atol=1e-12, err_msg=f"{name}.csv, {column}")
