"""Every notebook runs top to bottom on inputs other than its defaults (issue 11).

Each notebook is executed by papermill on an IPC kernel (as `make book` does, so this runs
under ``unshare -n``) with the input sets of ``tests/data/`` (``build_inputs.py`` there says how
each was made): derivative tables with a ``k`` or ``v`` abscissa, uneven or round reduced
velocities, reversed rows, comment lines and empty cells; one set whose section model does not
flutter in the measured range; a modes file and a section model of our own; other models, air
densities and damping ratios.  Each run writes into a temporary directory, and the test checks
that it completed and wrote its result tables there, and that no comparison with the paper was
made (those belong to the shipped data only).

Run by ``make inputs`` (part of ``make test``), not by ``make pytest``: about two minutes.
"""

import shutil
import sys
from pathlib import Path

import pandas as pd
import papermill
import pytest

REPOSITORY = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPOSITORY / "notebooks"
DATA = Path(__file__).resolve().parent / "data"
sys.path.insert(0, str(NOTEBOOKS))
from _kernels import IPCKernelManager  # noqa: E402

DERIVATIVES = REPOSITORY / "data" / "derivatives"

CASES = {
    "01 quasi-steady bluff deck, k abscissa, uneven Ured, rows reversed": (
        "01_flutter_derivatives", {"derivatives_file": DATA / "quasi_steady_bluff_k.csv", "deck_name": "bluff deck"},
        ["flutter_derivatives_measured.csv", "flutter_derivatives_theodorsen.csv"]),
    "01 Storebaelt perturbed, v abscissa, comment line, empty cell": (
        "01_flutter_derivatives", {"derivatives_file": DATA / "storebaelt_perturbed_v.csv"},
        ["flutter_derivatives_measured.csv", "flutter_derivatives_theodorsen.csv"]),
    "02 stiffer cantilever, other rho and damping": (
        "02_cantilever_airfoil", {"model_file": DATA / "cantilever_stiffer.json", "rho": 1.22, "damping": 0.005},
        ["cantilever_flutter.csv"]),
    "02 the paper's cantilever with six modes and rho = 1.0": (
        "02_cantilever_airfoil", {"rho": 1.0, "n_modes": 6}, ["cantilever_flutter.csv"]),
    "03 lighter deck, 1 % damping, other rho": (
        "03_three_span_cable_stayed", {"model_file": DATA / "three_span_lighter.json", "damping": 0.01, "rho": 1.22,
                                       "n_modes": 16, "n_K": 24},
        ["three_span_onsets.csv"]),
    "03 the cantilever as the model, no damping": (
        "03_three_span_cable_stayed", {"model_file": REPOSITORY / "data" / "models" / "cantilever_airfoil.json",
                                       "damping": 0.0, "n_modes": 8, "n_K": 24},
        ["three_span_onsets.csv"]),
    "03 the asymmetric bridge, its measured derivatives: the default grid within them": (
        "03_three_span_cable_stayed", {"model_file": REPOSITORY / "data" / "models" / "asymmetric_cable_stayed.json",
                                       "n_modes": 12, "n_K": 12},
        ["three_span_onsets.csv"]),
    "05 own 4-mode deck and section model; derivatives on round Ured: no flutter in range": (
        "05_full_bridge_iabse", {"modes_file": DATA / "four_mode_deck.json", "section_file": DATA / "four_mode_section.json",
                                 "derivatives_file": DATA / "quasi_steady_round_ured.csv",
                                 "section_derivatives_file": DATA / "quasi_steady_round_ured.csv"},
        ["full_bridge_combinations.csv", "full_bridge_section_models.csv", "full_bridge_sensitivity.csv"]),
    "05 benchmark bridge, Storebaelt perturbed (v), bluff deck as the alternative, rho = 1.25": (
        "05_full_bridge_iabse", {"derivatives_file": DATA / "storebaelt_perturbed_v.csv", "rho": 1.25,
                                 "alternative_derivatives_file": DATA / "quasi_steady_bluff_k.csv"},
        ["full_bridge_combinations.csv", "full_bridge_section_models.csv", "full_bridge_sensitivity.csv"]),
    "04 the asymmetric bridge with 20 modes, 0.5 % damping": (
        "04_asymmetric_cable_stayed", {"n_modes": 20, "damping": 0.005, "run_direct": False}, ["asymmetric_combinations.csv"]),
    "04 the three-span bridge as the model, its own regions (pylon modes among its 30)": (
        "04_asymmetric_cable_stayed", {"model_file": REPOSITORY / "data" / "models" / "three_span_cable_stayed.json",
                                       "main_span": [130.0, 515.0], "side_spans": {"LS": [0.0, 130.0], "SS": [515.0, 645.0]},
                                       "pylons": {"HP": 130.0, "LP": 515.0}, "run_direct": False},
        ["asymmetric_combinations.csv"]),
    "06 own 4-mode deck and section model, other derivatives: no benchmark step, nothing compared": (
        "06_in_wind_iabse", {"modes_file": DATA / "four_mode_deck.json", "section_file": DATA / "four_mode_section.json",
                             "derivatives_file": DATA / "storebaelt_perturbed_v.csv",
                             "alternative_derivatives_file": DATA / "quasi_steady_round_ured.csv", "rho": 1.25},
        ["in_wind_summary.csv", "in_wind_roots.csv"]),
    "07 own 4-mode deck, Storebaelt perturbed (v); round-Ured set as the second: no flutter in range": (
        "07_sensitivity", {"modes_file": DATA / "four_mode_deck.json", "derivatives_file": DATA / "storebaelt_perturbed_v.csv",
                           "alternative_derivatives_file": DATA / "quasi_steady_round_ured.csv", "rho": 1.25,
                           "cantilever_file": "", "three_span_file": "", "mc_samples": 20},
        ["sensitivity_elasticities.csv", "sensitivity_eight_vs_18.csv", "sensitivity_interpolation.csv",
         "sensitivity_monte_carlo.csv"]),
    "07 benchmark bridge, bluff deck (k) only, the cantilever kept, 1 % scatter": (
        "07_sensitivity", {"derivatives_file": DATA / "quasi_steady_bluff_k.csv", "alternative_derivatives_file": "",
                           "three_span_file": "", "mc_samples": 20, "coefficient_of_variation": 0.01},
        ["sensitivity_elasticities.csv", "sensitivity_interpolation.csv"]),
    "07 benchmark bridge and the asymmetric bridge as the third model, its measured derivatives": (
        "07_sensitivity", {"alternative_derivatives_file": "", "cantilever_file": "", "mc_samples": 10,
                           "three_span_file": REPOSITORY / "data" / "models" / "asymmetric_cable_stayed.json"},
        ["sensitivity_elasticities.csv"]),
    "08 own 4-mode deck and section model, Kaimal wind with a coefficient table, Storebaelt perturbed (v)": (
        "08_buffeting", {"modes_file": DATA / "four_mode_deck.json", "section_file": DATA / "four_mode_section.json",
                         "derivatives_file": DATA / "storebaelt_perturbed_v.csv",
                         "section_derivatives_file": DATA / "quasi_steady_bluff_k.csv",
                         "flat_plate_wind_file": DATA / "four_mode_wind.json", "section_wind_file": DATA / "four_mode_wind.json",
                         "bridge_wind_file": DATA / "four_mode_wind.json", "speeds": [10, 25, 40], "rho": 1.25},
        ["buffeting_midspan.csv", "buffeting_rms.csv"]),
    "99 an empty results directory": ("99_summary", {}, []),
    "99 one result table only": ("99_summary", {"copy": "table_1.csv"}, ["summary.csv"]),
}


def _run(notebook, parameters, results):
    parameters = {name: str(value) if isinstance(value, Path) else value for name, value in parameters.items()}
    parameters["results_dir"] = str(results)
    output = results / f"{notebook}.ipynb"
    papermill.execute_notebook(NOTEBOOKS / f"{notebook}.ipynb", output, parameters=parameters, cwd=str(NOTEBOOKS),
                               kernel_name="python3", progress_bar=False, kernel_manager_class=IPCKernelManager)
    return output


def _table_1(results):
    """A Table 1 result as notebook 02 writes it on its defaults (computed here, not copied)."""
    from flutterlab import paper
    from flutterlab.fem import modal, read_model

    modes = modal(read_model(REPOSITORY / "data" / "models" / "cantilever_airfoil.json"), 10)
    ours = paper.frequencies_by_label(modes, ["V-1", "T-1"])
    printed = paper.paper_table("table_1").set_index("shape").loc[["V-1", "T-1"], "paper"]
    tolerance = paper.half_unit_percent(printed.to_numpy(), 3)
    paper.save_result(paper.compare("Table 1", list(printed.index), "omega (rad/s)", printed.to_numpy(),
                                    ours.to_numpy(), tolerance, reason="half a unit of the printed third decimal"),
                      "table_1", results)


def _stiffer_cantilever_direct(results):
    """Notebook 02's direct row is the direct analysis of the given model, rho and damping."""
    from flutterlab.fem import read_model
    from flutterlab.flutter.direct import direct

    row = pd.read_csv(results / "cantilever_flutter.csv").set_index("analysis").loc["direct (all DOFs)"]
    expected = direct(read_model(DATA / "cantilever_stiffer.json"), rho=1.22, damping=0.005).critical
    assert row["U_f"] == pytest.approx(expected.U, rel=1e-9)
    assert row["omega_f"] == pytest.approx(expected.omega, rel=1e-9)


def _lighter_three_span_onsets(results):
    """Notebook 03's onsets are those of the direct analysis of the given model, grid and damping."""
    import numpy as np

    from flutterlab.fem import read_model
    from flutterlab.flutter.direct import direct

    onsets = pd.read_csv(results / "three_span_onsets.csv")
    result = direct(read_model(DATA / "three_span_lighter.json"), rho=1.22, damping=0.01,
                    K=np.geomspace(0.25, 4.0, 24), n_modes_for_damping=2)
    assert len(onsets) == len(result.onsets)
    np.testing.assert_allclose(onsets["U"], result.onsets["U"], rtol=1e-9)
    assert list(onsets["mode"]) == list(result.onsets["mode"])


def _asymmetric_in_notebook_03(results):
    """Notebook 03 on a model with measured derivatives: its onsets are the direct analysis on the paper's
    grid brought within their range (0.25 to the table's largest K)."""
    import numpy as np

    from flutterlab.fem import read_model
    from flutterlab.flutter.direct import direct

    model = read_model(REPOSITORY / "data" / "models" / "asymmetric_cable_stayed.json")
    K_max = model.decks[0].derivatives.K_range[1]
    assert K_max < 4.0  # the paper's grid would leave the table
    result = direct(model, rho=1.25, damping=0.003, K=np.geomspace(0.25, K_max, 12), n_modes_for_damping=2)
    onsets = pd.read_csv(results / "three_span_onsets.csv")
    assert len(onsets) == len(result.onsets) > 0
    np.testing.assert_allclose(onsets["U"], result.onsets["U"], rtol=1e-9)


def _derivative_table(path):
    """Notebook 01's measured table is the interpolant of the given file at the K it lists."""
    import numpy as np

    from flutterlab.derivatives import FlutterDerivatives

    def check(results):
        table = pd.read_csv(results / "flutter_derivatives_measured.csv", comment="#")
        expected = FlutterDerivatives.from_csv(path).evaluate(table["K"].to_numpy())
        # the CSV's 10 significant digits, at least (an 18-vector at a K the file gives)
        np.testing.assert_allclose(table.drop(columns="K").to_numpy(), expected, rtol=1e-9, atol=1e-12)
    return check


def _onset_or_none(row_U, expected):
    """A written U_f (NaN: none) against a critical state (None: no flutter), to the CSV's 10 digits."""
    if expected is None:
        assert pd.isna(row_U)
    else:
        assert row_U == pytest.approx(expected.U, rel=1e-9)


def _all_mode_combination(modes_file, derivatives_file, rho, damping):
    """Notebook 05's "all modes" combination is the multi-mode analysis of the given files, rho and damping."""
    from flutterlab.derivatives import FlutterDerivatives
    from flutterlab.flutter import multimode
    from flutterlab.modes import Modes

    def check(results):
        modes = Modes.from_json(modes_file, FlutterDerivatives.from_csv(derivatives_file))
        frame = pd.read_csv(results / "full_bridge_combinations.csv").set_index("combination")
        _onset_or_none(frame.loc[f"all {len(modes)} modes", "U_f"], multimode(modes, rho=rho, damping=damping).critical)
    return check


def _asymmetric_all_modes(results):
    """Notebook 04's all-mode combination with 20 modes and 0.5 % damping, recomputed on its default grid."""
    import numpy as np

    from flutterlab.fem import modal, read_model
    from flutterlab.flutter import multimode

    modes = modal(read_model(REPOSITORY / "data" / "models" / "asymmetric_cable_stayed.json"), 20)
    frame = pd.read_csv(results / "asymmetric_combinations.csv").set_index("combination")
    expected = multimode(modes, rho=1.25, damping=0.005, K=np.geomspace(0.2, 1.25, 36)).critical
    _onset_or_none(frame.loc["all 20 modes", "U_f"], expected)


def _sensitivity_onsets(modes_file, derivative_files, rho, damping, bridge=None):
    """Notebook 07's onsets (the U_f of its elasticity table) are the multi-mode analyses of the given bridge
    with each derivative set; a set that does not flutter has no rows."""
    from flutterlab.flutter import multimode
    from flutterlab.modes import Modes
    from flutterlab.paper import sensitivity_study

    def check(results):
        table = pd.read_csv(results / "sensitivity_elasticities.csv")
        sets, _ = sensitivity_study.read_sets(*derivative_files)
        for name, derivatives in sets.items():
            rows = table[table["analysis"] == f"{bridge or Path(modes_file).stem}, {name}"]
            expected = multimode(Modes.from_json(modes_file, derivatives), rho=rho, damping=damping).critical
            if expected is None:
                assert rows.empty, name
            else:
                assert rows["U_f"].to_numpy() == pytest.approx(expected.U, rel=1e-9), name
    return check


def _asymmetric_in_notebook_07(results):
    """Notebook 07's third model is the 30-mode analysis of the given model with 0.3 % Rayleigh damping at
    modes 1 and 2, on notebook 03's 36 K from 0.25 to 4 within its deck's measured derivatives (the
    asymmetric bridge's Storebaelt table ends at K = 1.26; the study stopped there on the paper's grid)."""
    import numpy as np

    from flutterlab.fem import modal, read_model
    from flutterlab.flutter import multimode

    model = read_model(REPOSITORY / "data" / "models" / "asymmetric_cable_stayed.json")
    lo, hi = model.decks[0].derivatives.K_range
    modes = modal(model, 30)
    w1, w2 = modes.omega[:2]
    a0, a1 = np.linalg.solve([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]], [0.003, 0.003])
    expected = multimode(modes, rho=1.25, damping=a0 / (2 * modes.omega) + a1 * modes.omega / 2,
                         K=np.geomspace(max(0.25, lo), min(4.0, hi), 36)).critical
    table = pd.read_csv(results / "sensitivity_elasticities.csv")
    rows = table[table["analysis"] == "asymmetric_cable_stayed, 30 modes"]
    assert not rows.empty and rows["U_f"].to_numpy() == pytest.approx(expected.U, rel=1e-9)


def _summary_of_one_table(results):
    """Notebook 99 on a directory holding one Table 1 (written by _table_1): its summary row, recomputed."""
    table = pd.read_csv(results / "table_1.csv")
    row = pd.read_csv(results / "summary.csv").set_index("table").loc["table_1"]
    assert row["values"] == len(table) == 2
    assert row["max_abs_difference_percent"] == pytest.approx(table["difference_percent"].abs().max(), rel=1e-9)
    assert row["held to paper"] == 2 and bool(row["within_tolerance"])


def _in_wind_of(modes_file, derivatives_file, rho, damping, case):
    """Notebook 06's p-k roots and onset of one case are ``in_wind`` of the given files, rho and damping, at
    the speeds of the K sweep (``speeds_for``)."""
    import numpy as np

    from flutterlab.derivatives import FlutterDerivatives
    from flutterlab.flutter import in_wind, multimode
    from flutterlab.flutter.pk import speeds_for
    from flutterlab.modes import Modes

    def check(results):
        modes = Modes.from_json(modes_file, FlutterDerivatives.from_csv(derivatives_file))
        expected = in_wind(modes, speeds_for(multimode(modes, rho=rho, damping=damping)), rho=rho, damping=damping)
        roots = pd.read_csv(results / "in_wind_roots.csv")
        roots = roots[roots["case"] == case].reset_index(drop=True)
        assert list(roots["mode"]) == list(expected["mode"]) and list(roots["outcome"]) == list(expected["outcome"])
        for column in ("U", "f_Hz", "damping_ratio"):
            np.testing.assert_allclose(roots[column], expected[column], rtol=1e-9, atol=1e-12, equal_nan=True)
        summary = pd.read_csv(results / "in_wind_summary.csv").set_index("case")
        _onset_or_none(summary.loc[case, "U_f p-k"], expected.attrs["critical"])
    return check


def _buffeting_of(modes_file, derivatives_file, wind_file, speeds, rho, damping, model):
    """Notebook 08's RMS of one model at every node is ``buffeting`` of the given files (the table continued
    by the quasi-steady derivatives of the wind file's coefficients, as the notebook states), rho and damping,
    at the given speeds below the model's limit."""
    import numpy as np

    import flutterlab
    from flutterlab.buffeting import stable_speeds
    from flutterlab.derivatives import FlutterDerivatives
    from flutterlab.modes import Modes
    from flutterlab.wind import read_wind

    def check(results):
        wind = read_wind(wind_file)
        derivatives = FlutterDerivatives.from_csv(derivatives_file, extrapolate="hold").extended_by(
            FlutterDerivatives.quasi_steady(wind.coefficients), ends="low_K")
        modes = Modes.from_json(modes_file, derivatives)
        below, _ = stable_speeds(modes, speeds, wind.coefficients, rho=rho, damping=damping)
        expected = flutterlab.buffeting(modes, below, wind=wind.turbulence, coefficients=wind.coefficients,
                                        admittance=wind.admittance, rho=rho, damping=damping).rms
        rms = pd.read_csv(results / "buffeting_rms.csv")
        rms = rms[rms["model"] == model].reset_index(drop=True)
        assert len(below) and len(rms) == len(expected)
        for column in ("U", "node", "p", "h", "alpha"):
            np.testing.assert_allclose(rms[column], expected[column], rtol=1e-9, atol=1e-15)
        midspan = pd.read_csv(results / "buffeting_midspan.csv")
        assert sorted(midspan.loc[midspan["model"] == model, "U"]) == sorted(np.unique(below))
    return check


#: Numbers checked on the runs: the notebook's parameters reach the analysis it reports.
NUMBERS = {
    "01 quasi-steady bluff deck, k abscissa, uneven Ured, rows reversed": _derivative_table(DATA / "quasi_steady_bluff_k.csv"),
    "01 Storebaelt perturbed, v abscissa, comment line, empty cell": _derivative_table(DATA / "storebaelt_perturbed_v.csv"),
    "02 stiffer cantilever, other rho and damping": _stiffer_cantilever_direct,
    "03 lighter deck, 1 % damping, other rho": _lighter_three_span_onsets,
    "03 the asymmetric bridge, its measured derivatives: the default grid within them": _asymmetric_in_notebook_03,
    "04 the asymmetric bridge with 20 modes, 0.5 % damping": _asymmetric_all_modes,
    "05 own 4-mode deck and section model; derivatives on round Ured: no flutter in range": _all_mode_combination(
        DATA / "four_mode_deck.json", DATA / "quasi_steady_round_ured.csv", 1.22, 0.003),
    "05 benchmark bridge, Storebaelt perturbed (v), bluff deck as the alternative, rho = 1.25": _all_mode_combination(
        REPOSITORY / "data" / "modes" / "full_bridge_modes.json", DATA / "storebaelt_perturbed_v.csv", 1.25, 0.003),
    "07 own 4-mode deck, Storebaelt perturbed (v); round-Ured set as the second: no flutter in range": _sensitivity_onsets(
        DATA / "four_mode_deck.json", [DATA / "storebaelt_perturbed_v.csv", DATA / "quasi_steady_round_ured.csv"],
        1.25, 0.003),
    "07 benchmark bridge, bluff deck (k) only, the cantilever kept, 1 % scatter": _sensitivity_onsets(
        REPOSITORY / "data" / "modes" / "full_bridge_modes.json", [DATA / "quasi_steady_bluff_k.csv"], 1.22, 0.003,
        bridge="IABSE"),
    "07 benchmark bridge and the asymmetric bridge as the third model, its measured derivatives":
        _asymmetric_in_notebook_07,
    "99 one result table only": _summary_of_one_table,
    "06 own 4-mode deck and section model, other derivatives: no benchmark step, nothing compared": _in_wind_of(
        DATA / "four_mode_deck.json", DATA / "storebaelt_perturbed_v.csv", 1.25, 0.003,
        "full bridge, storebaelt_perturbed_v"),
    "08 own 4-mode deck and section model, Kaimal wind with a coefficient table, Storebaelt perturbed (v)": _buffeting_of(
        DATA / "four_mode_deck.json", DATA / "storebaelt_perturbed_v.csv", DATA / "four_mode_wind.json", [10, 25, 40],
        1.25, 0.003, "full bridge"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_notebook_runs_on_other_inputs(case, tmp_path):
    notebook, parameters, expected = CASES[case]
    parameters = dict(parameters)
    if parameters.pop("copy", None):
        _table_1(tmp_path)
    output = _run(notebook, parameters, tmp_path)
    text = output.read_text(encoding="utf-8")
    for name in expected:
        table = pd.read_csv(tmp_path / name, comment="#")
        assert len(table) > 0, f"{case}: {name} is empty"
    if case in NUMBERS:
        NUMBERS[case](tmp_path)
    if notebook != "99_summary":
        assert "remarks on the shipped data off" in text, f"{case}: compared with the paper on other inputs"
        # the paper's Table 8 and Table 9's pattern beside another bridge's numbers
        assert "against MIDAS" not in text and "paper U/U(30)" not in text, f"{case}: the paper's tables shown"
        assert "FlutterlabWarning" not in text, f"{case}: warned"
        written = {path.name for path in tmp_path.glob("table_*.csv")}
        assert not written, f"{case}: wrote the paper's comparison tables {sorted(written)} on other inputs"
    elif not expected:
        assert "no result tables in" in text


def test_an_explicit_compare_false_turns_the_comparisons_off(tmp_path):
    """On the shipped data, compare=False runs the analysis without the paper's tables."""
    output = _run("01_flutter_derivatives", {"compare": False}, tmp_path)
    assert "off (compare=False)" in output.read_text(encoding="utf-8")
    assert (tmp_path / "flutter_derivatives_measured.csv").is_file()
    shutil.rmtree(tmp_path)
