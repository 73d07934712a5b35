"""The ``flutterlab`` command: it reports what the library computes, and bad input ends in a message, not a traceback.

The numbers the command prints are checked against the library's own analysis of the
same files (the analyses themselves are tested against references in test_flutter_*).
"""

import io
import json
from pathlib import Path
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from flutterlab.app.command import main
from flutterlab.app.workflow import analyse, buffeting_inputs, read_inputs, verdict
from flutterlab.buffeting import buffeting, design_summary
from flutterlab.wind import StaticCoefficients, read_wind
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.flutter import direct, multimode
from flutterlab.fem import modal
from flutterlab.fem.io import read_model
from flutterlab.modes import Modes

from shipped import BB3, STOREBAELT
from shipped import CANTILEVER as AIRFOIL
from shipped import FULL_BRIDGE_MODES as MODES
from shipped import SECTION_MODEL as SECTION
from shipped import DATA

WIND_11C = DATA / "wind" / "iabse_tg31_11c_wind.json"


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
    # one numbering (issue 23): the branch named by its mode's number in the file, from 1, as check numbers it
    number = list(Modes.from_json(MODES, FlutterDerivatives.from_csv(STOREBAELT)).labels).index(expected.mode) + 1
    assert f"on the branch of mode {number} ({expected.mode})" in out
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


def test_use_takes_the_mode_numbers_check_prints(capsys):
    """One numbering: `check` numbers the modes from 1, and `--use 3,9` are its modes 3 and 9 (on
    main, 0-based indices: modes 4 and 10, silently)."""
    status, listing, _ = run(["check", MODES], capsys)
    assert status == 0
    labels = list(Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3)).labels)
    numbers = [labels.index("V-S-1") + 1, labels.index("T-S-1") + 1]
    for number in numbers:
        assert re.search(rf"^\s*{number}\s+{labels[number - 1]}\s", listing, re.M)
    by_number = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", ",".join(map(str, numbers))], capsys)
    by_label = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", "V-S-1,T-S-1"], capsys)
    assert by_number[0] == by_label[0] == 0
    assert printed_U(by_number[1]) == printed_U(by_label[1])
    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", "0,1"], capsys)
    assert status != 0 and "numbered from 1" in err and "Traceback" not in err


def test_flutter_on_a_model_runs_the_direct_analysis(capsys):
    status, out, err = run(["flutter", "--model", AIRFOIL], capsys)
    assert status == 0, err
    expected = direct(read_model(AIRFOIL)).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert "direct analysis" in out


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("quiet", [False, True])
def test_flutter_on_a_model_shows_the_sweep_progress_on_a_terminal_unless_quiet(monkeypatch, quiet):
    """Issue 23: a model's K sweep draws a tqdm bar on a terminal (here at once: the delay of a few
    seconds set to zero for this small model), none with --quiet; the results are the same."""
    from flutterlab.flutter import eigen

    monkeypatch.setattr(eigen, "PROGRESS_DELAY", 0.0)
    out, err = _Terminal(), _Terminal()
    monkeypatch.setattr(sys, "stdout", out)
    monkeypatch.setattr(sys, "stderr", err)
    status = main(["flutter", "--model", str(AIRFOIL)] + (["--quiet"] if quiet else []))
    assert status == 0, err.getvalue()
    assert ("DOFs" in err.getvalue()) is not quiet
    assert printed_U(out.getvalue()) == pytest.approx(direct(read_model(AIRFOIL), progress=False).critical.U, abs=5e-5)


def test_check_reads_each_kind_of_file(capsys):
    status, out, _ = run(["check", BB3, MODES, SECTION, AIRFOIL], capsys)
    assert status == 0
    lo, hi = FlutterDerivatives.from_csv(BB3).K_range
    assert f"from {lo:.5g} to {hi:.5g}" in out
    assert "12 modes" in out and "T-S-1" in out            # the modes file
    assert "section model, 3 modes" in out                 # the section file
    model = read_model(AIRFOIL)
    assert f"{len(model.nodes)} nodes" in out and "free DOFs" in out


def test_check_reads_wind_files_and_coefficient_tables(tmp_path, capsys):
    # the inputs of `flutterlab buffeting` were reported INVALID: "neither a model, a modes file nor a section model"
    wind_2a, own_wind = DATA / "wind" / "iabse_tg31_2a_wind.json", DATA.parent / "tests" / "data" / "four_mode_wind.json"
    table = own_wind.parent / "four_mode_coefficients.csv"
    status, out, _ = run(["check", wind_2a, own_wind, table], capsys)
    assert status == 0, out
    assert "INVALID" not in out
    for path in (wind_2a, own_wind):
        wind = read_wind(path)
        assert f"{path}: wind file, admittance {wind.admittance}" in out
        assert f"static coefficients ({wind.coefficients.source}): B = {wind.coefficients.B:g} m" in out
    assert "Cuy = 10, Cwy = 6.5, Cuz = 10, Cwz = 3" in out  # step 2a's coherence decays
    # the table at 0 deg: its rows' values there (0 deg is a row), and 2 deg either side: what from_csv gives
    coefficients = StaticCoefficients.from_csv(table, incidence=0.0)
    rows = pd.read_csv(table, comment="#").set_index("incidence")
    assert (coefficients.CD, coefficients.CL, coefficients.CM) == pytest.approx(tuple(rows.loc[0, ["CD", "CL", "CM"]]))
    assert f"{table}: static-coefficient table (CD, CL, CM against incidence), {len(rows)} incidences from " \
           f"{rows.index.min():g} to {rows.index.max():g} deg" in out
    assert f"at 0 deg: CD = {coefficients.CD:.4g}, CL = {coefficients.CL:.4g}" in out
    # and what is wrong, by file, line and column
    bad_table, bad_wind = tmp_path / "bad.csv", tmp_path / "bad.json"
    bad_table.write_text("incidence,CD,CL,CM\n-2,0.5,0.1,0.02\n0,abc,0.2,0.03\n")
    bad_wind.write_text(json.dumps({"turbulence": {"Iu": 0.1, "Iv": 0.05}}))
    status, out, _ = run(["check", bad_table, bad_wind], capsys)
    assert status == 1
    assert f"{bad_table}: INVALID: {bad_table}, line 3, column CD: 'abc' is not a number" in out
    assert f"{bad_wind}: INVALID: turbulence: unknown key 'Iv'" in out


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


#: What ``flutterlab check table.csv`` must not import: together they were most of its start-up
#: (issue 22, ``python -X importtime``: scipy.interpolate, pandas, then the solvers and buffeting).
HEAVY_FOR_CHECK = ("pandas", "scipy", "matplotlib", "flutterlab.flutter", "flutterlab.fem", "flutterlab.modes",
                   "flutterlab.buffeting", "flutterlab.app.workflow", "flutterlab.app.html_report")


def test_checking_a_table_imports_neither_the_solvers_nor_pandas_nor_scipy():
    """The command's own import path, in a fresh interpreter (what is loaded, not how long it takes)."""
    script = ("import json, sys\n"
              "from flutterlab.app.command import main\n"
              f"status = main(['check', {str(BB3)!r}])\n"
              "print(json.dumps([status, sorted(sys.modules)]))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    status, loaded = json.loads(done.stdout.splitlines()[-1])
    assert status == 0 and "flutterlab.derivatives" in loaded
    assert [m for m in loaded if m.split(".")[0] in HEAVY_FOR_CHECK or m.startswith(HEAVY_FOR_CHECK)] == []
    # numpy loads numpy.ma (about 15 ms) on the first np.unique: check counts its rows without it (issue 22)
    assert "numpy.ma" not in loaded


#: What ``flutterlab flutter --model`` (analytic derivatives, no --out) must not import: the buffeting run's
#: modules brought scipy.interpolate, about 0.1 s of the three-span bridge's 3.5 s (issue 23); the plot's,
#: the report's, the derivation's and the cluster's libraries are not on its path either.
HEAVY_FOR_FLUTTER = ("scipy.interpolate", "matplotlib", "sympy", "IPython", "papermill", "nbformat", "distributed",
                     "flutterlab.buffeting", "flutterlab.wind", "flutterlab.flutter.pk", "flutterlab.app.html_report",
                     "flutterlab.symbolic")


def test_a_flutter_run_on_a_model_imports_no_buffeting_no_plot_no_interpolation():
    """The command's own import path, in a fresh interpreter (what is loaded, not how long it takes)."""
    script = ("import contextlib, io, json, sys\n"
              "from flutterlab.app.command import main\n"
              "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
              f"    status = main(['flutter', '--model', {str(AIRFOIL)!r}])\n"
              "print(json.dumps([status, out.getvalue(), sorted(sys.modules)]))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    assert done.returncode == 0, done.stderr
    status, out, loaded = json.loads(done.stdout.splitlines()[-1])
    assert status == 0 and "critical: U = " in out and "flutterlab.flutter.direct" in loaded
    assert [m for m in loaded if m in HEAVY_FOR_FLUTTER or m.startswith(tuple(h + "." for h in HEAVY_FOR_FLUTTER))] == []


def test_the_command_runs_on_one_blas_thread_unless_the_user_chose():
    """From its own command line (argv None) the command sets one BLAS thread before numpy loads;
    a thread count the environment gives is kept."""
    script = ("import os, sys\n"
              f"sys.argv = ['flutterlab', 'check', {str(BB3)!r}]\n"
              "from flutterlab.app.command import main\n"
              "main()\n"
              "print(os.environ.get('OPENBLAS_NUM_THREADS'))\n")
    clean = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    for env, expected in ((clean, "1"), ({**clean, "OPENBLAS_NUM_THREADS": "3"}, "3")):
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=120)
        assert done.returncode == 0, done.stderr
        assert done.stdout.splitlines()[-1] == expected


def test_report_is_one_offline_html_page(tmp_path, capsys):
    # one report run (a kernel is the expensive part) with the buffeting inputs: the flutter part and the
    # buffeting section (issue 21) are both checked on this page
    page = tmp_path / "report.html"
    status, out, err = run(["report", "--quiet", "--section", SECTION, "--derivatives", STOREBAELT,
                            "-o", page, "--out", tmp_path / "tables", "--wind", WIND_11C, "-U", "15", "45",
                            "--U-ref", "30", "--factor", "1.2"], capsys)
    assert status == 0, err
    html = page.read_text(encoding="utf-8")
    expected = multimode(Modes.section_from_json(SECTION, FlutterDerivatives.from_csv(STOREBAELT))).critical
    assert f"U = {expected.U:.4f} m/s" in html
    # the answer first (issue 23): the verdict comes before the inputs, and nothing says how the page is made
    verdict = f"Flutter at U = {expected.U:.2f} m/s"
    assert verdict in html and html.index(verdict) < html.index("Inputs") < html.index("Flutter derivatives")
    assert "This page is written by" not in html
    assert "Traceback" not in html
    assert html.count("data:image/png;base64") >= 3          # derivatives, shapes, V-g: embedded
    assert "<script" not in html                              # nothing fetched from a CDN
    assert "In-wind response" in html and "p-k: flutter at" in html   # the p-k diagram ran
    assert "outside the table" in html and "Scanlan" in html          # ... with how its table reads
    participation = html[html.index("Participation of the structural modes"):html.index("In-wind response")]
    assert "omega (rad/s)" in participation and "phase (deg)" in participation  # units in the headers
    # one numbering (issue 23): a branch is named by its mode, never by its 0-based index
    assert f"on the branch of {expected.mode}" in html and "on branch" not in html and "(branch " not in html
    # ... and the onsets' table gives each its mode's number from 1 and its label, as the console does
    onsets = html[html.index("Every change of sign"):html.index("Flutter derivatives")]
    number = list(Modes.section_from_json(SECTION, FlutterDerivatives.from_csv(STOREBAELT)).labels).index(
        expected.mode) + 1
    assert re.search(rf">{number}</td>\s*<td[^>]*>{expected.mode}</td>", onsets), onsets[:2000]
    assert (tmp_path / "tables" / "branches.csv").exists()
    # the buffeting section: the library's RMS at the same inputs, as the page prints them (4 digits), the
    # flutter onset beside them and the design summary's margin
    wind = read_wind(WIND_11C)
    modes = buffeting_inputs(read_inputs(section_file=SECTION, derivatives_file=STOREBAELT, extrapolate="hold"),
                             wind)
    result = buffeting(modes, [15.0, 45.0], wind=wind.turbulence, coefficients=wind.coefficients,
                       admittance=wind.admittance)
    section = html[html.index("Buffeting response"):]
    for row in result.rms.itertuples():
        for value in (row.p, row.h, row.alpha, row.alpha * wind.coefficients.B / 2):
            assert f">{value:.4g}</td>" in section
    # ... and its expected extremes over 600 s, the library's (checked against Davenport's g from the
    # response spectrum's moments in test_cli_buffeting.py)
    assert "Expected extremes over 600 s" in section
    for row in result.peak().itertuples():
        for value in (row.p_max, row.p_min, row.h_max, row.h_min, row.alpha_max, row.alpha_min):
            assert f">{value:.4g}</td>" in section
    assert f"U_f = {expected.U:.4f} m/s" in section
    summary = design_summary(modes, 30.0, factor=1.2)
    assert f"U_f / U_ref = {summary.U_f:.4g} / 30 = {summary.margin:.3f}" in section
    assert (tmp_path / "tables" / "rms.csv").exists()


def test_a_models_report_shows_the_p_k_of_its_lowest_modes(tmp_path, capsys):
    """A finite-element model's in-wind table is the p-k of its 30 lowest modes (it said "not part of this
    report"): its onset is the direct analysis' to the truncation, which for the 48-DOF airfoil is nothing."""
    page = tmp_path / "report.html"
    status, _, err = run(["report", "--quiet", "--model", AIRFOIL, "-o", page], capsys)
    assert status == 0, err
    html = page.read_text(encoding="utf-8")
    section = html[html.index("In-wind response"):html.index("Buffeting response")]
    assert "not part of this report" not in section and "Scanlan" in section
    assert "the p-k combines its 30 lowest natural modes, each with the damping ratio of its Rayleigh damping" \
        in section
    from flutterlab.app import workflow

    onset = direct(read_model(AIRFOIL), **workflow.MODEL_DEFAULTS).critical
    pk = float(re.search(r"p-k: flutter at U = ([0-9.]+) m/s", section).group(1))
    assert pk == pytest.approx(onset.U, rel=1e-5)  # printed to 6 digits
    # the participation lists the modes of a mass-weighted share of at least 1e-3 and counts the others (their
    # phases are round-off's): the direct analysis' own participation, with the command's defaults
    share = direct(read_model(AIRFOIL), **workflow.MODEL_DEFAULTS).participation["mass_weighted"]
    left = int((share < 1e-3).sum())
    assert left > 0 and (share >= 1e-3).sum() >= 2
    table = html[html.index("Participation of the structural modes"):html.index("In-wind response")]
    assert table.count("<tr") == 1 + int((share >= 1e-3).sum())  # the header and one row per listed mode
    assert f"{left} more modes below 0.001 of the largest mass-weighted share" in table


def test_a_models_p_k_and_buffeting_share_one_eigen_solve(tmp_path, monkeypatch):
    """The report's in-wind section and its buffeting combine the same 30 modes of a model: computed once."""
    from types import SimpleNamespace

    from flutterlab.app import workflow

    wind = json.loads((DATA / "wind" / "iabse_tg31_2a_wind.json").read_text())
    wind["coefficients"].update(B=40.0, D=4.0)  # the airfoil's width
    (tmp_path / "wind.json").write_text(json.dumps(wind))
    solves = []
    monkeypatch.setattr(workflow, "modal", lambda *a, **k: solves.append(a) or modal(*a, **k))
    inputs = read_inputs(model_file=AIRFOIL, n_modes=12)  # as the report reads it, to name the modes
    modes, damping = workflow.in_wind_modes(inputs, SimpleNamespace(inputs={"damping": 0.005}))
    report = workflow.buffeting_report(inputs, tmp_path / "wind.json", speeds="20", damping=0.005)
    assert len(modes) == 30 and len(solves) == 2  # the report's 12, then the 30 for both analyses
    assert list(report.result.inputs["damping"]) == pytest.approx(list(damping), rel=1e-12)


def test_a_models_report_solves_its_sweep_on_the_cluster_asked_for_and_its_buffeting(tmp_path, capsys):
    page = tmp_path / "report.html"
    wind = json.loads((DATA / "wind" / "iabse_tg31_2a_wind.json").read_text())
    # per B = 31 m, of another deck than the airfoil's 40 m: the run warns, and goes on
    (tmp_path / "wind.json").write_text(json.dumps(wind))
    status, _, err = run(["report", "--quiet", "--model", AIRFOIL, "--damping", "0.005", "--cluster", "local",
                          "--workers", "2", "--wind", tmp_path / "wind.json", "-U", "20", "40", "-o", page], capsys)
    assert status == 0, err
    html = page.read_text(encoding="utf-8")
    assert "K sweep solved on a LocalCluster of 2 worker processes" in html
    assert f"{direct(read_model(AIRFOIL), damping=0.005).critical.U:.2f} m/s" in html
    # the buffeting of the model's 30 lowest modes, with its flutter analysis' Rayleigh damping
    section = html[html.index("Buffeting response"):html.index("Files")]
    assert "not part of this report" not in section and "RMS buffeting response" in section
    assert "0.005 to " in section and "over the 30 modes" in section
    # the warning as the console shows it, not with the flutterlab source file and line that raised it
    assert "flutterlab: warning: buffeting: the static coefficients are per B = 31 m" in section
    assert "FlutterlabWarning" not in html and "workflow.py" not in html
    # a cluster for modes is refused before a kernel starts
    status, _, err = run(["report", "--quiet", "--modes", MODES, "--derivatives", BB3, "--cluster", "local",
                          "-o", tmp_path / "r.html"], capsys)
    assert status == 1 and "--cluster applies to the direct analysis of a model" in err
    assert not (tmp_path / "r.html").exists()


def test_report_on_bad_input_fails_before_a_kernel_starts(tmp_path, capsys):
    status, _, err = run(["report", "--quiet", "--modes", tmp_path / "nothing.json", "--derivatives", BB3,
                          "-o", tmp_path / "r.html"], capsys)
    assert status == 1 and "nothing.json" in err
    assert not (tmp_path / "r.html").exists()
    # a deck node that the modes do not have: refused before the analysis and the buffeting, not after them
    status, _, err = run(["report", "--quiet", "--modes", MODES, "--derivatives", BB3, "--wind",
                          DATA / "wind" / "iabse_tg31_2a_wind.json", "--nodes", "999", "-o", tmp_path / "r.html"], capsys)
    assert status == 1 and "--nodes: no deck node '999'" in err
    assert "the report stopped in cell" not in err and not (tmp_path / "r.html").exists()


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


def printed_omega(out: str) -> float:
    return float(re.search(r"critical: U = [0-9.]+ m/s, omega = ([0-9.]+) rad/s", out).group(1))


def test_per_mode_damping_on_a_section_prints_each_ratio_and_the_analysis(capsys):
    """The issue's own example, ``--damping 0.003,0.005``, is two ratios: the three-DOF section takes
    three (one per mode, in the file's order) and two are refused with the count; with three, the
    printed ratios are the ones given and the printed onset (U to 4 decimals, omega to 4) is the
    library's with those ratios, not the file's single 0.003."""
    status, _, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT, "--damping", "0.003,0.005"],
                         capsys)
    assert status == 1 and "2 ratios for 3 selected modes" in err
    status, out, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT,
                            "--damping", "0.003,0.005,0.004"], capsys)
    assert status == 0, err
    modes = Modes.section_from_json(SECTION, FlutterDerivatives.from_csv(STOREBAELT))
    line = next(line for line in out.splitlines() if line.startswith("damping ratio per mode:"))
    printed = [float(x) / 100 for x in re.findall(r"\d+ [A-Z]-\d+ ([0-9.]+) %", line)]
    # printed to 3 significant digits of the percentage: 0.3, 0.5 and 0.4 % are exact
    assert printed == pytest.approx([0.003, 0.005, 0.004], rel=1e-12)
    expected = multimode(modes, damping=[0.003, 0.005, 0.004]).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert printed_omega(out) == pytest.approx(expected.omega, abs=5e-5)
    assert abs(expected.U - multimode(modes).critical.U) > 1e-3  # the file's 0.003 gives another onset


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

    from flutterlab.app.workflow import CSV_UNITS

    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--out", tmp_path], capsys)
    assert status == 0, err
    result = multimode(Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3)))
    assert "U (m/s)" in (tmp_path / "branches.csv").read_text(encoding="utf-8").splitlines()[0]
    for name, frame in (("branches", result.branches), ("onsets", result.onsets),
                        ("participation", result.participation)):
        written = pd.read_csv(tmp_path / f"{name}.csv").rename(columns={v: k for k, v in CSV_UNITS.items()})
        assert len(written) == len(frame), name
        numeric = [c for c in frame.columns if pd.api.types.is_numeric_dtype(frame[c])]
        assert numeric, name
        for column in numeric:
            np.testing.assert_allclose(written[column].to_numpy(dtype=float), frame[column].to_numpy(dtype=float),
                                       rtol=1e-9, atol=1e-12, err_msg=f"{name}.csv, {column}")


# --- issue 23: what the library lets a user choose, the command line lets them choose too -----------

def _eight_derivatives(tmp_path):
    """The Storebaelt table cut to the 8 usual derivatives, the most common wind-tunnel output."""
    import pandas as pd

    lines = [line for line in STOREBAELT.read_text(encoding="utf-8").splitlines() if not line.startswith("#")]
    from io import StringIO

    frame = pd.read_csv(StringIO("\n".join(lines)))
    keep = [frame.columns[0]] + ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]
    path = tmp_path / "eight.csv"
    frame[keep].to_csv(path, index=False)
    return path


def test_a_table_of_eight_derivatives_with_missing_zero(tmp_path, capsys):
    eight = _eight_derivatives(tmp_path)
    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", eight], capsys)
    assert status == 1 and "--missing zero" in err  # the hint names the option that exists
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", eight, "--missing", "zero"], capsys)
    assert status == 0, err
    expected = multimode(Modes.from_json(MODES, FlutterDerivatives.from_csv(eight, missing="zero"))).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    # the output says which derivatives the analysis took as zero (the ten not in the table)
    assert "taken as zero (--missing zero): H5, H6, P1, P2, P3, P4, P5, P6, A5, A6" in out
    status, out, _ = run(["check", eight, "--missing", "zero"], capsys)
    assert status == 0 and "INVALID" not in out


def test_the_K_grid_and_the_extrapolation_rule_reach_the_analysis(capsys):
    import numpy as np

    d = FlutterDerivatives.from_csv(STOREBAELT)
    lo, hi = d.K_range
    status, out, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT,
                            "--K", f"{float(lo)!r},{float(hi)!r},30"], capsys)
    assert status == 0, err
    K = np.geomspace(lo, hi, 30)
    expected = multimode(Modes.section_from_json(SECTION, d), K=K).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    # beyond the table: refused by default, held with --extrapolate hold
    wide = f"{0.5 * float(lo)!r},{float(hi)!r}"
    status, _, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT, "--K", wide], capsys)
    assert status == 1 and "--extrapolate hold" in err
    status, out, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT, "--K", wide,
                            "--extrapolate", "hold"], capsys)
    assert status == 0, err
    held = FlutterDerivatives.from_csv(STOREBAELT, extrapolate="hold")
    expected = multimode(Modes.section_from_json(SECTION, held), K=np.geomspace(0.5 * lo, hi, 41)).critical
    assert printed_U(out) == pytest.approx(expected.U, rel=1e-5)
    status, _, err = run(["flutter", "--section", SECTION, "--derivatives", STOREBAELT, "--K", "2,1"], capsys)
    assert status == 1 and "K_MIN" in err


def test_version_and_examples_in_the_help(capsys):
    from flutterlab import __version__

    with pytest.raises(SystemExit):
        main(["--version"])
    assert __version__ in capsys.readouterr().out
    for command in ("flutter", "report", "check"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        assert f"flutterlab {command} " in capsys.readouterr().out.split("example:")[1]


def _airfoil_with_table(tmp_path, K):
    """The cantilevered airfoil with its deck naming a CSV of the 8 usual derivatives (Theodorsen's, at
    the reduced frequencies ``K``; the other 10 are zero for a thin airfoil), as a user's model names its
    wind-tunnel table."""
    import numpy as np

    names = ["H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]
    values = FlutterDerivatives.theodorsen().evaluate(np.asarray(K))
    columns = [["H1", "H2", "H3", "H4", "H5", "H6", "P1", "P2", "P3", "P4", "P5", "P6",
                "A1", "A2", "A3", "A4", "A5", "A6"].index(name) for name in names]
    table = tmp_path / "eight.csv"
    table.write_text("K," + ",".join(names) + "\n" + "".join(
        f"{float(k)!r}," + ",".join(repr(float(v)) for v in row[columns]) + "\n" for k, row in zip(K, values)))
    data = json.loads(AIRFOIL.read_text())
    for deck in data["decks"].values():
        deck["derivatives"] = table.name
    model = tmp_path / "airfoil.json"
    model.write_text(json.dumps(data))
    return model


def test_the_table_rules_reach_the_tables_a_model_names(tmp_path, capsys):
    """--missing and --extrapolate apply to the derivative table a model's deck names, not only to a
    --derivatives file (issue 23: the 8-derivative table, the usual wind-tunnel output, is refused
    otherwise, and an extrapolation asked for was silently not applied)."""
    import numpy as np

    K_flutter = direct(read_model(AIRFOIL), progress=False).critical.K
    # measured only above the flutter frequency's K: the critical state lies below the table
    model = _airfoil_with_table(tmp_path, np.geomspace(1.3 * K_flutter, 4 * K_flutter, 8))
    status, _, err = run(["flutter", "--model", model, "--quiet"], capsys)
    assert status == 1 and "--missing zero" in err
    status, out, err = run(["check", model, "--missing", "zero"], capsys)
    assert status == 0 and "INVALID" not in out, out + err
    # within the table: no flutter, and the way to search further named with options that exist
    status, out, err = run(["flutter", "--model", model, "--missing", "zero", "--quiet"], capsys)
    assert status == 0, err
    assert "no flutter" in out and "not excluded" in out
    assert "--extrapolate hold (or linear) with --K KMIN,KMAX" in out
    # extrapolated on a grid reaching lower K: the library's result, with the caveat beside it
    grid = f"{0.5 * K_flutter!r},{4 * K_flutter!r}"
    status, out, err = run(["flutter", "--model", model, "--missing", "zero", "--extrapolate", "linear",
                            "--K", grid, "--quiet"], capsys)
    assert status == 0, err
    extrapolated = read_model(model, missing="zero", extrapolate="linear")
    assert extrapolated.decks[0].derivatives.extrapolate == "linear"
    expected = direct(extrapolated, K=np.geomspace(0.5 * K_flutter, 4 * K_flutter, 41), progress=False).critical
    assert printed_U(out) == pytest.approx(expected.U, abs=5e-5)
    assert expected.K < 1.3 * K_flutter
    assert "caution: the critical K" in out and "extrapolated derivatives" in out and "linear rule beyond" in out
    # the report's answer carries the same caveat
    inputs = read_inputs(model_file=model, missing="zero", extrapolate="linear")
    assert "**Caveat**: the critical K" in verdict(analyse(inputs, K=grid, progress=False), inputs)


def test_the_caveat_takes_each_decks_width():
    """A deck narrower than the first sees the analysis' K scaled by its width (K_deck = K B_deck / B_ref):
    the caveat compares the critical K with each table's range in the analysis' K."""
    from types import SimpleNamespace

    from flutterlab.app.workflow import Inputs, derivative_tables, extrapolated_at_critical

    table = FlutterDerivatives.from_csv(STOREBAELT, extrapolate="hold")
    lo, hi = table.K_range
    decks = [SimpleNamespace(B=30.0, derivatives=table, source="main.csv", name="main"),
             SimpleNamespace(B=15.0, derivatives=table, source="main.csv", name="approach"),
             SimpleNamespace(B=30.0, derivatives=FlutterDerivatives.theodorsen(), source="theodorsen", name="plate")]
    inputs = Inputs("model", DATA, model=SimpleNamespace(decks=decks))
    assert [(source, scale) for source, _, scale in derivative_tables(inputs)] == \
        [("main.csv", 1.0), ("main.csv", 2.0), ("theodorsen", 1.0)]
    # two decks that name one source (read once each, two objects) of one width: one table
    twins = [SimpleNamespace(B=20.0, derivatives=FlutterDerivatives.theodorsen(), source="theodorsen", name=name)
             for name in ("east", "west")]
    assert [(source, scale) for source, _, scale in derivative_tables(
        Inputs("model", DATA, model=SimpleNamespace(decks=twins)))] == [("theodorsen", 1.0)]
    at = lambda K: SimpleNamespace(critical=SimpleNamespace(K=K))  # noqa: E731
    assert extrapolated_at_critical(inputs, at(3 * lo)) is None  # within both decks' ranges (lo..hi, 2lo..2hi)
    caveat = extrapolated_at_critical(inputs, at(1.1 * hi))  # beyond the main deck's, within the approach's
    assert caveat is not None and f"{hi:.4g}" in caveat and f"{2 * hi:.4g}" not in caveat and "hold rule" in caveat
    assert extrapolated_at_critical(inputs, SimpleNamespace(critical=None)) is None


def test_the_reports_outcome_keeps_a_wrapped_sentence_in_one_paragraph():
    """The console wraps a message into lines; the report joins them again, and gives each of its
    parts (";" at a line's end) a paragraph: no sentence is cut into paragraphs mid-way."""
    from flutterlab.app.workflow import message_markdown

    message = ("no branch becomes unstable for K in [0.57, 1.26] (U from 20 to 2038 m/s);\n"
               "  but each branch is searched at its own speeds, the branch of V-A-1 from 20 to 45 m/s only:\n"
               "  flutter above 45 m/s is not excluded (to search higher: a derivative table that reaches lower K,\n"
               "  or an explicit extrapolation)")
    paragraphs = message_markdown(message).split("\n\n")
    assert paragraphs == [
        "no branch becomes unstable for K in [0.57, 1.26] (U from 20 to 2038 m/s);",
        "but each branch is searched at its own speeds, the branch of V-A-1 from 20 to 45 m/s only: flutter above "
        "45 m/s is not excluded (to search higher: a derivative table that reaches lower K, or an explicit "
        "extrapolation)"]
    assert message_markdown("flutter at U = 43.5 m/s") == "flutter at U = 43.5 m/s"


def test_every_hint_names_an_option_or_a_key_that_exists(tmp_path, capsys):
    """The hints of the two errors the issue found: each names something a user can give."""
    import inspect

    from flutterlab.app.command import build_parser
    from flutterlab.modes import Modes as ModesClass
    from flutterlab.modes.io import DECK_SAMPLES_KEYS

    options = {option for action in build_parser()._subparsers._group_actions[0].choices["flutter"]._actions
               for option in action.option_strings}
    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", _eight_derivatives(tmp_path)], capsys)
    named = set(re.findall(r"--[a-z-]+", err))
    assert named and named <= options, named - options
    # the stations out of order: the hint's deck_axis is a key of the modes file and a keyword
    data = json.loads(MODES.read_text(encoding="utf-8"))
    data["deck_nodes"][1], data["deck_nodes"][2] = data["deck_nodes"][2], data["deck_nodes"][1]
    for mode in data["modes"]:
        for name in ("h", "p", "alpha"):
            mode[name][1], mode[name][2] = mode[name][2], mode[name][1]
    swapped = tmp_path / "swapped.json"
    swapped.write_text(json.dumps(data), encoding="utf-8")
    status, _, err = run(["flutter", "--modes", swapped, "--derivatives", BB3], capsys)
    assert status == 1 and "deck_axis" in err
    assert "deck_axis" in DECK_SAMPLES_KEYS and "deck_axis" in inspect.signature(ModesClass.from_deck_samples).parameters
    # and following the hint works: the file with a deck axis reads and gives the original's result
    x = [node["x"] for node in data["deck_nodes"]]
    data["deck_axis"] = [1.0, 0.0, 0.0] if x[-1] > x[0] else [-1.0, 0.0, 0.0]
    swapped.write_text(json.dumps(data), encoding="utf-8")
    status, out, err = run(["flutter", "--modes", swapped, "--derivatives", BB3], capsys)
    assert status == 0, err
    assert printed_U(out) == pytest.approx(multimode(Modes.from_json(MODES, FlutterDerivatives.from_csv(BB3))).critical.U,
                                           abs=5e-5)


def test_the_damping_each_mode_actually_gets_is_printed(capsys):
    """Issue 23: "damping ratio = 0.005" for a model hid that Rayleigh damping through modes 1 and 2
    gives the other modes more.  The per-mode ratios printed are a0 / (2 w) + a1 w / 2 of the
    model's natural frequencies, with (a0, a1) solved here from the two fitted modes."""
    import numpy as np

    from flutterlab.fem import modal

    status, out, err = run(["flutter", "--model", AIRFOIL, "--damping", "0.005"], capsys)
    assert status == 0, err
    line = next(line for line in out.splitlines() if line.startswith("Rayleigh damping, per mode:"))
    printed = {int(n): float(x) for n, x in re.findall(r"(\d+) [A-Z]-\d+ ([0-9.]+) %", line)}
    omega = modal(read_model(AIRFOIL), 8).omega
    a0, a1 = np.linalg.solve([[1 / (2 * omega[0]), omega[0] / 2], [1 / (2 * omega[1]), omega[1] / 2]], [0.005, 0.005])
    for number, percent in printed.items():
        expected = 100 * (a0 / (2 * omega[number - 1]) + a1 * omega[number - 1] / 2)
        assert percent == pytest.approx(expected, rel=5e-3)  # printed to 3 significant digits
    assert len(printed) >= 6 and printed[3] > 0.9  # V-2 gets almost twice the ratio given


def test_check_counts_the_rows_gives_units_and_a_models_frequencies(capsys):
    """Issue 23: check said "8 reduced frequencies" of the 10-row BB3 table (two rows hold only
    H1, H4, A1, A4), gave no units, and showed no natural frequency of a model."""
    from flutterlab.fem import modal

    rows = [line for line in BB3.read_text(encoding="utf-8").splitlines()
            if line.strip() and not line.startswith("#")][1:]
    status, out, _ = run(["check", BB3, AIRFOIL, SECTION], capsys)
    assert status == 0
    assert f"{len(rows)} reduced frequencies (rows)" in out and "for some derivatives only" in out
    assert "omega (rad/s)" in out and "f (Hz)" in out
    for omega in modal(read_model(AIRFOIL), 8).omega:
        assert f"{omega:.5g}" in out


@pytest.mark.parametrize("wind, words", [
    ([0.5, 0.75 ** 0.5, 0.0], "up to 30 degrees off the normal to the deck (element 1)"),
    ([0.0, 0.75 ** 0.5, 0.5], "inclined up to 30 degrees to the deck's horizontal, normal to its 'up' (element 1)"),
])
def test_a_wind_off_the_normal_to_the_deck_is_said_and_gives_the_normal_winds_speeds(tmp_path, capsys, wind, words):
    """A skewed or inclined wind was taken without a word: each element takes the wind's direction
    normal to it, at the full speed U.  In plan that is the wind normal to the deck, so its speeds (the
    normal component's) are the shipped model's to the digit; inclined, the forces act in the wind's axes."""
    data = json.loads(AIRFOIL.read_text())
    data["decks"]["airfoil"]["wind"] = wind
    path = tmp_path / "wind_off_normal.json"
    path.write_text(json.dumps(data))
    for argv in (["check", path], ["flutter", "--model", path, "--K", "0.55,0.85,7"]):
        status, out, err = run(argv, capsys)
        assert status == 0, err
        assert f"wind of deck airfoil: {words}" in out
    status, normal, err = run(["flutter", "--model", AIRFOIL, "--K", "0.55,0.85,7"], capsys)
    assert status == 0 and "wind of deck" not in normal
    assert (printed_U(out) == printed_U(normal)) == (wind[2] == 0.0)


def test_the_verdict_without_flutter_gives_the_speed_every_branch_reached():
    from flutterlab.app.workflow import verdict

    d = FlutterDerivatives.from_csv(STOREBAELT)
    result = multimode(Modes.section_from_json(SECTION, d), K=[d.K_range[1] * 0.9, d.K_range[1]])
    assert result.critical is None
    reached = result.branches.groupby("branch")["U"].max().min()
    assert verdict(result).startswith(f"**No flutter found up to {reached:.1f} m/s**")


def test_check_and_flutter_number_the_modes_alike(tmp_path, capsys):
    """Issue 23: T-S-1 was "mode 9" in check and "branch 8" in flutter."""
    import pandas as pd

    _, checked, _ = run(["check", MODES], capsys)
    number = int(re.search(r"^\s*(\d+)\s+T-S-1\b", checked, re.M).group(1))
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--out", tmp_path], capsys)
    assert status == 0, err
    assert f"mode {number} (T-S-1)" in out
    onsets = pd.read_csv(tmp_path / "onsets.csv")
    assert set(onsets.loc[onsets["mode"] == "T-S-1", "mode_number"]) == {number}
    participation = pd.read_csv(tmp_path / "participation.csv")
    assert int(participation.loc[participation["label"] == "T-S-1", "mode"].iloc[0]) == number


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(supports=[]), ["mechanism", "move freely"]),
    (lambda d: d["decks"]["airfoil"].update(wind=[1, 0, 0]), ["the wind direction (1, 0, 0) is parallel to the deck axis"]),
])
def test_a_model_found_wrong_in_its_assembly_is_named_by_its_file(tmp_path, capsys, change, words):
    """What only the assembly finds (a mechanism, a deck's wind along its axis) names the model's file too."""
    data = json.loads(AIRFOIL.read_text())
    change(data)
    path = tmp_path / "broken_model.json"
    path.write_text(json.dumps(data))
    status, out, err = run(["flutter", "--model", path, "--quiet"], capsys)
    assert status == 1 and err.startswith(f"flutterlab flutter: error: {path}: "), err
    for word in words:
        assert word in err, err
    assert "np.float64" not in err


def test_no_flutter_on_extrapolated_derivatives_says_how_much_was_measured(tmp_path, capsys):
    """The Storebaelt table's rows at Ured 5..20 moved to Ured 10..10.3 (measured for K 0.61 to 0.63 only),
    held beyond: a search of K 0.1 to 2 finds no flutter, and says that 99 % of it (in log K) rests on
    extrapolated derivatives, and that only a --K reaching lower searches higher (the rule is given)."""
    lines = [line for line in Path(STOREBAELT).read_text().splitlines() if line and not line.startswith("#")]
    rows = [line.split(",") for line in lines[1:5]]
    narrow = tmp_path / "narrow.csv"
    narrow.write_text("\n".join([lines[0]] + [",".join([f"{10 + 0.1 * k:.1f}"] + row[1:]) for k, row in
                                                enumerate(rows)]) + "\n")
    status, out, err = run(["flutter", "--section", SECTION, "--derivatives", narrow, "--extrapolate", "hold",
                            "--K", "0.1,2"], capsys)
    assert status == 0, err
    assert "no flutter" in out and "(--extrapolate hold): on the command line, only --K KMIN,KMAX" in out
    measured = (2 * np.pi / 10.3, 2 * np.pi / 10.0)
    share = 1 - np.log(measured[1] / measured[0]) / np.log(2 / 0.1)
    assert (f"reach beyond the measured K of {narrow} ({measured[0]:.4g} to {measured[1]:.4g})" in out
            and f"{100 * share:.0f} % of that range (in log K) rests on derivatives extrapolated by the hold rule"
            in out), out


def test_an_out_directory_that_is_a_file_is_refused_before_the_analysis(tmp_path, capsys):
    taken = tmp_path / "results"
    taken.write_text("an earlier run's notes")
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--out", taken], capsys)
    assert status == 1 and out == "" and f"--out {taken}: a file of that name exists" in err, err


def test_a_models_damping_is_one_ratio(capsys):
    """--damping for a model is Rayleigh damping through modes 1 and 2: a list of ratios is refused in the
    command line's words, not as Python's pairs ((omega_1, xi_1), (omega_2, xi_2))."""
    status, out, err = run(["flutter", "--model", AIRFOIL, "--damping", "0.01,0.02", "--quiet"], capsys)
    assert status == 1 and "a model's damping is one ratio" in err and "omega_1" not in err, err


def test_check_says_what_a_model_without_mass_cannot_do(tmp_path, capsys):
    """A model without any mass is INVALID (no modes, no analysis); one with massless DOFs (no mass
    moment of inertia) has natural modes, and check says that `flutter --model` refuses it, as it does."""
    data = json.loads(AIRFOIL.read_text())
    section = data["sections"]["s1"]
    no_inertia = tmp_path / "no_inertia.json"
    no_inertia.write_text(json.dumps({**data, "sections": {"s1": {**section, "mass_inertia": 0}}}))
    massless = tmp_path / "massless.json"
    massless.write_text(json.dumps({**data, "sections": {"s1": {**section, "mass": 0, "mass_inertia": 0}}}))
    status, out, _ = run(["check", massless], capsys)
    assert status == 1 and f"{massless}: INVALID: none of its 48 DOFs has mass" in out
    status, out, _ = run(["check", tmp_path / "missing.json"], capsys)
    assert out.count("missing.json") == 1, out  # the file named once, at the head of its line
    status, out, _ = run(["check", no_inertia], capsys)
    assert status == 0 and "flutter --model: 8 of 48 DOFs have no mass (e.g. node 2 rx)" in out
    assert "the 8 lowest natural modes" in out
    status, _, err = run(["flutter", "--model", no_inertia, "--quiet"], capsys)
    assert status == 1 and "8 of 48 DOFs have no mass (e.g. node 2 rx)" in err


@pytest.mark.parametrize("use, words", [
    ("", ["--use '' names no mode"]),
    ("1,1", ["the mode selection names mode 'L-S-1' twice"]),
    ("1,L-S-1", ["the mode selection names mode 'L-S-1' twice"]),
    ("3,13", ["'3,13': 13 is no mode number", "there are 12 modes, numbered 1 to 12"]),
])
def test_a_mode_selection_is_refused_in_the_numbers_the_user_gave(capsys, use, words):
    """--use counts modes from 1, as check prints them: its errors never show Python's 0-based indices."""
    status, out, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", use], capsys)
    assert status == 1 and out == ""
    for word in words:
        assert word in err, err
    assert "[0" not in err and "0..11" not in err


def test_numbers_that_are_also_other_modes_labels_are_refused(tmp_path, capsys):
    """Labels "12" ... "1": --use 3 could be mode 3 (label "10") or the mode labelled "3"; labels "1" ... "12"
    in order mean the same either way."""
    data = json.loads(Path(MODES).read_text())
    reversed_labels, in_order = tmp_path / "reversed.json", tmp_path / "in_order.json"
    reversed_labels.write_text(json.dumps({**data, "labels": [str(12 - k) for k in range(12)]}))
    in_order.write_text(json.dumps({**data, "labels": [str(k + 1) for k in range(12)]}))
    status, out, err = run(["flutter", "--modes", reversed_labels, "--derivatives", BB3, "--use", "3,10"], capsys)
    assert status == 1 and "3 is mode number 3 (label '10') and the label of mode 10" in err, err
    status, out, err = run(["flutter", "--modes", in_order, "--derivatives", BB3, "--use", "3,9"], capsys)
    assert status == 0, err
    status, expected, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--use", "3,9"], capsys)
    assert printed_U(out) == printed_U(expected)


def test_a_models_sweep_on_a_cluster_prints_the_serial_results(capsys, inprocess_client):
    """--cluster local (worker processes) and --cluster ADDRESS (here an in-process scheduler's) give
    the serial run's output, with one line more saying where the sweep was solved."""
    serial = run(["flutter", "--model", AIRFOIL, "--damping", "0.005", "--quiet"], capsys)
    local = run(["flutter", "--model", AIRFOIL, "--damping", "0.005", "--quiet", "--cluster", "local",
                 "--workers", "2"], capsys)
    address = inprocess_client.scheduler.address
    remote = run(["flutter", "--model", AIRFOIL, "--damping", "0.005", "--quiet", "--cluster", address], capsys)
    assert serial[0] == local[0] == remote[0] == 0, (local[2], remote[2])
    where = {"K sweep solved on a LocalCluster of 2 worker processes": local[1],
             f"K sweep solved on the Dask scheduler at {address}": remote[1]}
    for line, out in where.items():
        assert line in out.splitlines()
        assert [kept for kept in out.splitlines() if kept != line] == serial[1].splitlines()


@pytest.mark.parametrize("options, message", [
    (["--cluster", "cluster.example"], "--cluster is 'local' or a Dask scheduler's address"),
    (["--workers", "2"], "give --cluster local too"),
    (["--cluster", "tcp://127.0.0.1:8786", "--workers", "2"], "--workers applies to --cluster local"),
    (["--cluster", "local", "--workers", "0"], "--workers must be at least 1"),
])
def test_cluster_options_that_cannot_work_are_refused_before_the_analysis(capsys, options, message):
    status, out, err = run(["flutter", "--model", AIRFOIL, "--quiet", *options], capsys)
    assert status != 0 and message in err and not out


def test_a_cluster_for_modes_is_refused(capsys):
    status, _, err = run(["flutter", "--modes", MODES, "--derivatives", BB3, "--cluster", "local"], capsys)
    assert status != 0 and "--cluster applies to the direct analysis of a model" in err
