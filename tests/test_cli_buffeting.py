"""``flutterlab buffeting``: what it prints and writes is the library's analysis of the same files, and bad input
ends in a message naming the file and key (the analysis itself is tested against references in test_buffeting_*)."""

import json
from pathlib import Path
import re

import numpy as np
import pandas as pd
import pytest

import flutterlab
from flutterlab import FlutterDerivatives, Modes
from flutterlab.app.command import main
from flutterlab.buffeting import design_summary
from flutterlab.fem import modal, read_model
from flutterlab.wind import read_wind

from shipped import BB3, DATA, FULL_BRIDGE_MODES, SECTION_MODEL, STOREBAELT, THREE_SPAN

WIND_2A = DATA / "wind" / "iabse_tg31_2a_wind.json"
WIND_11C = DATA / "wind" / "iabse_tg31_11c_wind.json"


def run(argv, capsys):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def _library(modes_path, table, wind_path, speeds, reader=Modes.from_json, **options):
    wind = read_wind(wind_path)
    fd = FlutterDerivatives.from_csv(table, extrapolate="hold").extended_by(
        FlutterDerivatives.quasi_steady(wind.coefficients), ends="low_K")
    modes = reader(modes_path, fd)
    return modes, flutterlab.buffeting(modes, speeds, wind=wind.turbulence, coefficients=wind.coefficients,
                                       admittance=wind.admittance, **options)


def _printed_table(out, heading, columns):
    """The numbers of the table printed under ``heading``: its rows of ``columns`` cells, the first a speed."""
    block = out.split(heading)[1].splitlines()[2:]
    rows = []
    for line in block:
        cells = line.split()
        if len(cells) != columns or not re.match(r"^[0-9.]+$", cells[0]):
            break
        rows.append([float(c) for c in cells])
    return np.array(rows)


def _printed(out, node):
    """The rows of the printed RMS of ``node``: U, p, h, alpha."""
    return _printed_table(out, f"RMS buffeting response at node {node} ", 5)[:, :4]


def test_full_bridge_prints_the_rms_at_the_chosen_nodes_and_writes_tables_and_plots(tmp_path, capsys):
    status, out, err = run(["buffeting", "--modes", FULL_BRIDGE_MODES, "--derivatives", BB3, "--wind", WIND_2A,
                            "-U", 15, 30, 45, "--nodes", "26,36", "--out", tmp_path], capsys)
    assert status == 0, err
    _, expected = _library(FULL_BRIDGE_MODES, BB3, WIND_2A, [15, 30, 45])
    for node in (26, 36):
        printed = _printed(out, node)
        ours = expected.rms[expected.rms["node"] == node][["U", "p", "h", "alpha"]].to_numpy()
        assert printed.shape == (3, 4)
        np.testing.assert_allclose(printed, ours, rtol=6e-4)   # four significant digits printed
    assert "quasi-steady derivatives" in out and "admittance davenport" in out
    assert f"coherence on {expected.inputs['subdivisions']} sub-intervals between deck nodes" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mean.csv", "peak.csv", "rms.csv", "rms.png",
                                                          "spectra.png"]
    table = pd.read_csv(tmp_path / "rms.csv")
    assert list(table.columns) == ["U (m/s)", "node", "x (m)", "s (m)", "p (m)", "h (m)", "alpha (rad)"]
    np.testing.assert_allclose(table["h (m)"], expected.rms["h"], rtol=1e-9)
    assert (tmp_path / "spectra.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the expected extremes over 600 s, mean +/- g sigma: g Davenport's of the up-crossing rate
    # nu = sqrt(m2 / m0), here from the moments of the node's response spectrum (the result takes them from
    # the modal spectra), sigma and the mean from the library's tables
    peak = pd.read_csv(tmp_path / "peak.csv")
    assert list(peak.columns[:6]) == ["U (m/s)", "node", "x (m)", "s (m)", "p max (m)", "p min (m)"]
    for node in (26, 36):
        spectra = expected.spectra(node)
        printed = _printed_extremes(out, node)
        for k, U in enumerate((15, 30, 45)):
            at = spectra[spectra["U"] == U]
            f, S = at["f_Hz"].to_numpy(), at["S_h"].to_numpy()
            m0 = np.sum(0.5 * (S[1:] + S[:-1]) * np.diff(f)) + S[0] * f[0]
            m2 = np.sum(0.5 * ((f**2 * S)[1:] + (f**2 * S)[:-1]) * np.diff(f)) + f[0] ** 2 * S[0] * f[0]
            nT = np.sqrt(m2 / m0) * 600.0
            g = np.sqrt(2 * np.log(nT)) + 0.5772156649 / np.sqrt(2 * np.log(nT))
            row = (expected.rms["U"] == U) & (expected.rms["node"] == node)
            mean, sigma = expected.mean.loc[row, "h"].iloc[0], expected.rms.loc[row, "h"].iloc[0]
            np.testing.assert_allclose(printed[k, [3, 4]], [mean - g * sigma, mean + g * sigma], rtol=6e-4)
            in_file = peak[(peak["U (m/s)"] == U) & (peak["node"] == node)]
            np.testing.assert_allclose(in_file[["h min (m)", "h max (m)"]].to_numpy()[0],
                                       [mean - g * sigma, mean + g * sigma], rtol=1e-9)


def _printed_extremes(out, node):
    """The rows of the printed extremes of ``node``: U, p min, p max, h min, h max, alpha min, alpha max."""
    return _printed_table(out, f"expected extremes at node {node} over 600 s", 7)


def test_midspan_by_default_and_a_coefficient_table_replaces_the_wind_files(tmp_path, capsys):
    status, out, err = run(["buffeting", "--modes", FULL_BRIDGE_MODES, "--derivatives", BB3, "--wind", WIND_2A,
                            "-U", 30], capsys)
    assert status == 0, err
    # s, the length along the deck from its first node: the chords between the file's nodes 1 to 36
    xyz = np.array([[n["x"], n["y"], n["z"]] for n in json.loads(Path(FULL_BRIDGE_MODES).read_text())["deck_nodes"]])
    s_36 = np.linalg.norm(np.diff(xyz[:36], axis=0), axis=1).sum()
    assert f"at node 36 (x = 0 m, s = {s_36:g} m along the deck)" in out and "node 26" not in out
    # a table linear in incidence through the benchmark's values at 0 deg: the same run
    c = read_wind(WIND_2A).coefficients
    table = tmp_path / "bb3.csv"
    rows = [f"{a},{c.CD + c.dCD * np.radians(a):.15g},{c.CL + c.dCL * np.radians(a):.15g},{c.CM + c.dCM * np.radians(a):.15g}"
            for a in (-2, -1, 0, 1, 2)]
    table.write_text("# D = 4\nincidence,CD,CL,CM\n" + "\n".join(rows) + "\n")
    status, out_table, err = run(["buffeting", "--modes", FULL_BRIDGE_MODES, "--derivatives", BB3, "--wind", WIND_2A,
                                  "--coefficients", table, "-U", 30], capsys)
    assert status == 0, err
    assert "bb3.csv at 0 deg" in out_table and "B = 31 m" in out_table  # B from the modes, D from the table
    np.testing.assert_allclose(_printed(out_table, 36), _printed(out, 36), rtol=1e-3)


def test_kaimal_spectra_print_the_constants_used(tmp_path, capsys):
    """A wind file without Au, Aw takes the defaults (flutterlab.wind.Turbulence): the output says which."""
    from flutterlab.wind import Turbulence

    data = json.loads(WIND_11C.read_text())
    data["turbulence"]["spectrum"] = "kaimal"
    path = tmp_path / "kaimal.json"
    path.write_text(json.dumps(data))
    status, out, err = run(["buffeting", "--section", SECTION_MODEL, "--derivatives", STOREBAELT, "--wind", path,
                            "-U", 15], capsys)
    defaults = Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0, spectrum="kaimal")
    assert status == 0 and f"kaimal spectra (Au = {defaults.Au:g}, Aw = {defaults.Aw:g})" in out, err


def test_subdivisions_choose_how_the_coherence_is_integrated(capsys):
    # 1: the coherence at the nodes only, as wawi and the benchmark's plain loop sample it
    status, out, err = run(["buffeting", "--modes", FULL_BRIDGE_MODES, "--derivatives", BB3, "--wind", WIND_2A,
                            "-U", 15, "--subdivisions", 1], capsys)
    assert status == 0, err
    _, nodes_only = _library(FULL_BRIDGE_MODES, BB3, WIND_2A, [15], subdivisions=1)
    _, default = _library(FULL_BRIDGE_MODES, BB3, WIND_2A, [15])
    printed = _printed(out, 36)
    np.testing.assert_allclose(printed, nodes_only.rms[nodes_only.rms["node"] == 36][["U", "p", "h", "alpha"]]
                               .to_numpy(), rtol=6e-4)
    assert "coherence at the deck nodes only" in out
    # and the option changes the answer (the lateral RMS at 15 m/s by about 6 %, book: buffeting)
    assert abs(printed[0, 1] / default.rms[default.rms["node"] == 36]["p"].iloc[0] - 1) > 1e-2


def test_section_with_the_design_summary(capsys):
    status, out, err = run(["buffeting", "--section", SECTION_MODEL, "--derivatives", STOREBAELT, "--wind", WIND_11C,
                            "-U", 15, 45, "--U-ref", 50, "--factor", 1.5, "--thresholds", "0,0.005"], capsys)
    assert status == 0, err
    modes, expected = _library(SECTION_MODEL, STOREBAELT, WIND_11C, [15, 45], reader=Modes.section_from_json)
    np.testing.assert_allclose(_printed(out, 0), expected.rms[["U", "p", "h", "alpha"]].to_numpy(), rtol=6e-4)
    summary = design_summary(modes, 50.0, factor=1.5)
    assert f"U_f / U_ref = {summary.U_f:.4g} / 50 = {summary.margin:.3f}" in out
    assert ("NOT MET" in out) == (not summary.met)
    for row in summary.crossings.itertuples():
        assert f"{row.direction} {100 * row.threshold:g} % at U = {row.U:.2f} m/s" in out


def _wind_on(tmp_path, B, D):
    """Step 2a's wind file with its static coefficients referred to another deck's width and depth."""
    data = json.loads(WIND_2A.read_text())
    data["coefficients"].update(B=B, D=D)
    path = tmp_path / "wind.json"
    path.write_text(json.dumps(data))
    return path


def test_a_model_combines_its_lowest_modes_damped_as_its_flutter_analysis(tmp_path, capsys):
    wind_path = _wind_on(tmp_path, 18.0, 2.5)  # the three-span deck's width
    status, out, err = run(["buffeting", "--model", THREE_SPAN, "--wind", wind_path, "-U", 10, 20,
                            "--damping", 0.005], capsys)
    assert status == 0, err
    modes = modal(read_model(THREE_SPAN), 30)
    # the direct analysis' Rayleigh damping, C = a0 M + a1 K: 0.5 % at modes 1 and 2, a0 / (2 w) + a1 w / 2 at each
    w1, w2 = modes.omega[:2]
    a0, a1 = np.linalg.solve([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]], [0.005, 0.005])
    wind = read_wind(wind_path)
    expected = flutterlab.buffeting(modes, [10, 20], wind=wind.turbulence, coefficients=wind.coefficients,
                                    admittance=wind.admittance, damping=a0 / (2 * modes.omega) + a1 * modes.omega / 2)
    node = int(out.split("RMS buffeting response at node ")[1].split()[0])  # midspan, by default
    ours = expected.rms[expected.rms["node"] == node][["U", "p", "h", "alpha"]].to_numpy()
    np.testing.assert_allclose(_printed(out, node), ours, rtol=6e-4)  # four significant digits printed
    assert "its 30 lowest natural modes" in out and "direct analysis" not in out
    assert "the Rayleigh damping of the model's flutter analysis, 0.005 at modes 1 and 2 (caller)" in out
    # its deck's derivatives are Theodorsen's, defined at every K: nothing is continued
    assert "quasi-steady derivatives" not in out


def _edited_model(tmp_path, edit):
    data = json.loads(THREE_SPAN.read_text())
    edit(data)
    path = tmp_path / "bridge.json"
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize("edit, words", [
    # a deck may leave its derivatives out for its natural modes only
    (lambda d: d["decks"]["deck"].pop("derivatives"), ["deck 'deck' has no flutter derivatives"]),
    # found in assembling the model: the file is named, as `flutterlab flutter --model` names it
    (lambda d: d["supports"].clear(), ["mechanism"]),
])
def test_a_models_mistakes_name_its_file(tmp_path, capsys, edit, words):
    path = _edited_model(tmp_path, edit)
    status, out, err = run(["buffeting", "--model", path, "--wind", _wind_on(tmp_path, 18.0, 2.5), "-U", 10,
                            "--damping", 0.005], capsys)
    assert status == 1 and "Traceback" not in err and out == ""
    assert err.startswith(f"flutterlab buffeting: error: {path}: ")
    for word in words:
        assert word in err, err


@pytest.mark.parametrize("damping, words", [
    (None, ["has no damping", "its structural damping is zero and the wind does not damp it",
            "give a structural damping ratio"]),
    ("0.005,0.004", ["a model's damping is one ratio"]),
])
def test_a_models_damping_is_one_rayleigh_ratio_and_not_none(tmp_path, capsys, damping, words):
    # the paper's default of no structural damping leaves the pylons' modes, which move no deck, undamped
    argv = ["buffeting", "--model", THREE_SPAN, "--wind", _wind_on(tmp_path, 18.0, 2.5), "-U", 10]
    status, out, err = run(argv + ([] if damping is None else ["--damping", damping]), capsys)
    assert status == 1 and "Traceback" not in err
    for word in words:
        assert word in err, err


@pytest.mark.parametrize("change, words", [
    ({"-U": ["15", "90"]}, ["flutter onset U_f = 72.19 m/s"]),
    ({"-U": ["-3"]}, ["positive wind speeds"]),
    ({"--nodes": ["7"]}, ["no deck node '7'"]),
    ({"--wind": "BROKEN"}, ["broken.json", "turbulence", "unknown key 'Iv'"]),
    ({"--wind": "BARE"}, ["bare.json", "no 'coefficients'"]),
    ({"--coefficients": "MISSING"}, ["missing.csv", "no such file"]),
    ({"--thresholds": "0,half"}, ["--thresholds"]),
    ({"--subdivisions": "0"}, ["--subdivisions 0", ">= 1"]),
    ({"--U-ref": "-45"}, ["--U-ref = -45 m/s must be positive"]),
    ({"--factor": "0"}, ["--factor = 0 must be positive"]),
    ({"--thresholds": "0,0.5"}, ["--thresholds: 0.5 is not a plausible damping ratio", "for 0.5 %, give 0.005"]),
    ({"--use": ""}, ["--use '' names no mode", "leave --use out"]),
    ({"--use": "1,4"}, ["'1,4': 4 is no mode number", "there are 3 modes, numbered 1 to 3"]),
    ({"--duration": "0"}, ["--duration 0: the duration of the expected extremes must be a positive number of seconds"]),
    ({"--duration": "ten"}, ["--duration ten: the duration of the expected extremes"]),
])
def test_bad_input_exits_1_with_the_message(tmp_path, capsys, change, words):
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps({"turbulence": {"Iu": 0.1, "Iv": 0.05}}))
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps({"turbulence": {"Iu": 0.1, "Iw": 0.05, "Lux": 200, "Lwx": 20}}))
    files = {"BROKEN": broken, "BARE": bare, "MISSING": tmp_path / "missing.csv"}
    options = {"--section": SECTION_MODEL, "--derivatives": STOREBAELT, "--wind": WIND_11C, "-U": ["15"],
               "--U-ref": "40"}
    options.update(change)
    argv = ["buffeting"]
    for key, value in options.items():
        argv += [key] + ([files.get(v, v) for v in value] if isinstance(value, list) else [files.get(value, value)])
    status, out, err = run(argv, capsys)
    assert status == 1, out
    assert "Traceback" not in err
    for word in words:
        assert word in err, err
    if {"--U-ref", "--factor", "--thresholds", "--use", "--subdivisions", "--nodes", "--duration"} & set(change):
        assert out == ""  # the options are refused before the analysis runs, not after it printed its results
