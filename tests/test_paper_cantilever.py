"""flutterlab.paper.cantilever: notebook 02's analyses against independent references.

The references are closed forms (the Euler-Bernoulli cantilever, the torsion chain of
``torsion_frequencies``, the scaling of frequencies with stiffness and inertia), another solver
of the same problem (Scanlan's two-mode determinant, weighted by the modes' overlap, for the
two-mode analysis; Kloppel's k-method for Scanlan's section) and the coverage of the paper's tables
declared in data/paper/coverage.csv, never numbers this code printed before.
"""

import numpy as np
import pandas as pd
import pytest

from flutterlab import paper
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.flutter import classical
from flutterlab.paper import cantilever

MODEL = paper.shipped(cantilever.SHIPPED)
COVERAGE = pd.read_csv(paper.PAPER_TABLES / "coverage.csv", comment="#", keep_default_na=False)


@pytest.fixture(scope="module")
def study():
    return cantilever.load(MODEL)


@pytest.fixture(scope="module")
def foreign():
    return cantilever.load(MODEL, rho=1.0, n_modes=6)


def _declared(name):
    rows = COVERAGE[(COVERAGE["table"] == name) & (COVERAGE["status"] == "compared")]
    return set(zip(rows["item"], rows["quantity"]))


def test_the_comparison_is_on_for_the_paper_inputs_only(study, foreign):
    assert study.compare
    assert not foreign.compare
    assert not cantilever.load(MODEL, damping=0.01).compare
    assert cantilever.load(MODEL, rho=1.0, compare=True).compare


def test_the_description_names_a_missing_fundamental_mode_in_words(study):
    """With two modes the cantilever has no lateral one among them: the description says so in words
    (it printed "fundamental modes L None, V V-1, T T-1"); with the paper's ten it names all three."""
    two = repr(cantilever.load(MODEL, n_modes=2).describe())
    assert "None" not in two and "L none among these modes, V V-1, T T-1" in two
    assert "none" not in repr(study.describe())


def test_nothing_about_the_paper_on_other_inputs(foreign, tmp_path):
    for method in (foreign.printed_properties, foreign.inertia_misprint, foreign.torsion_chain,
                   foreign.not_reproduced):
        assert method() is None
    assert paper.reproduce(foreign.compare, "table_1", foreign.table_1_rows, tmp_path) is None
    assert not list(tmp_path.iterdir())
    # the paper's columns are not shown beside the analyses of another input
    assert "paper U" not in foreign.multimode_table().frame.columns


def test_section_properties_are_read_from_the_model(study):
    assert study.B == pytest.approx(40.0)
    assert study.span == pytest.approx(200.0)
    assert study.n_elements == 8
    assert study.fundamental == {"L": "L-1", "V": "V-1", "T": "T-1"}


def test_first_bending_frequency_is_the_euler_bernoulli_cantilever(study):
    section = study.section
    closed_form = 1.875104068711961**2 * np.sqrt(section.E * section.I_vertical / (study.m * study.span**4))
    row = study.table_1_rows().set_index("item").loc["V-1"]
    assert row["this_work"] == pytest.approx(closed_form, rel=1e-4)


def test_torsion_rows_are_the_consistent_chain(study):
    chain = study.torsion_chain().frame.set_index("mode")
    expected = paper.torsion_frequencies(study.GJ, study.I_m, study.span, 4, 8, "consistent")
    np.testing.assert_allclose(chain["FE"], expected, rtol=1e-4)
    # the table shows the closed forms of torsion_frequencies, rounded to four digits
    np.testing.assert_allclose(chain["lumped, 8 el."],
                               paper.torsion_frequencies(study.GJ, study.I_m, study.span, 4, 8, "lumped"), atol=5e-5)


def test_printed_properties_scale_the_frequencies_by_root_ten(study):
    frame = study.printed_properties().frame.set_index("mode")
    ratio = frame["as printed"] / frame["model file (corrected)"]
    # I_m / 10 raises the torsional frequency by sqrt(10); I_lateral / 10 lowers the lateral one by it
    assert ratio["T-1"] == pytest.approx(np.sqrt(10), rel=1e-3)
    assert ratio["L-1"] == pytest.approx(1 / np.sqrt(10), rel=1e-3)
    assert ratio["V-1"] == pytest.approx(1.0, abs=1e-4)


def test_table_1_rows_are_the_declared_ones_within_their_tolerances(study):
    rows = study.table_1_rows()
    assert set(zip(rows["item"], rows["quantity"])) == _declared("table_1")
    held = rows[rows["check"] == "paper"]
    assert list(held["item"]) == list(cantilever.PRINTED_1)
    # held to half a unit of the printed third decimal, recomputed here from the printed value
    np.testing.assert_allclose(held["tolerance_percent"], 100 * 0.0005 / held["paper"])
    assert (held["difference_percent"].abs() <= held["tolerance_percent"]).all()
    closed = rows[rows["check"] == "independent"].set_index("item")
    assert list(closed.index) == list(cantilever.INDEPENDENT_1)
    # L-1 against the Euler-Bernoulli continuum, computed here: (1.8751)^2 sqrt(EI / (m L^4))
    EI = study.section.E * study.section.I_lateral
    assert closed.loc["L-1", "reference"] == pytest.approx(1.8751040687**2 * np.sqrt(EI / (study.m * 200.0**4)),
                                                           rel=1e-9)  # the root's 10 digits
    np.testing.assert_allclose(rows["this_work"], paper.frequencies_by_label(study.modes, rows["item"]))
    noted = rows[rows["note"] != ""]["item"]
    assert set(noted) == set(cantilever.NOTES_1)


def test_two_mode_onset_is_scanlans_determinant_weighted_by_the_overlap(study):
    """Two modes by the multi-mode method = the classical two-mode k-method with the modal overlap c."""
    omega_V, omega_T = study.fundamental_frequencies
    c = abs(paper.modal_coupling(study.modes, "V-1", "T-1"))
    U, omega, _ = classical.scanlan_two_mode(study.B, study.m, study.I_m, omega_V, omega_T,
                                             FlutterDerivatives.theodorsen(), rho=study.rho, coupling=c)
    critical = study.two_modes.critical
    assert critical.U == pytest.approx(U, rel=2e-4)
    assert critical.omega == pytest.approx(omega, rel=2e-4)


def test_table_2_rows_are_the_declared_ones_within_their_tolerances(study):
    rows = study.table_2_rows()
    assert set(zip(rows["item"], rows["quantity"])) == _declared("table_2")
    held = rows[rows["check"] == "paper"]
    assert set(held["item"]) == {"2 modes", "4 modes", "7 modes"} and set(held["quantity"]) == {
        "U_f (m/s), refined", "omega_f (rad/s), refined"}
    # half a unit of the printed digits (2 decimals for U, 3 for omega) plus the interpolation allowance
    half = np.where(held["quantity"].str.startswith("U"), 0.005, 0.0005) / held["paper"] * 100
    allowance = np.where(held["quantity"].str.startswith("U"), *cantilever.INTERPOLATION_ALLOWANCE)
    np.testing.assert_allclose(held["tolerance_percent"], half + allowance)
    assert (held["difference_percent"].abs() <= held["tolerance_percent"]).all()
    assert set(rows.loc[rows["check"] != "paper", "check"]) == {"regression"}
    # the onset converges with the number of modes: seven modes are the direct analysis to 0.01 %
    seven = study.multimode_results[7].critical.U
    assert seven == pytest.approx(study.direct_result.critical.U, rel=1e-4)


def test_scanlans_section_is_kloppels_flat_plate():
    """Simiu and Scanlan's determinant with Theodorsen's derivatives and Kloppel's k-method are one
    flat plate: the estimates agree, computed by the two independent routes."""
    estimates = cantilever.classical_estimates(40.0, 2e4, 5.44e6, 0.888, 2.152, 1.25)
    assert estimates["Simiu-Scanlan U"] == pytest.approx(estimates["Kloppel"], rel=2e-3)
    assert estimates["Selberg"] == pytest.approx(classical.selberg(40.0, 2e4, 5.44e6, 0.888, 2.152, rho=1.25))


def test_table_3_rows_are_the_declared_ones_within_their_tolerances(study):
    rows = study.table_3_rows()
    assert set(zip(rows["item"], rows["quantity"])) == _declared("table_3")
    held = rows[rows["check"] == "paper"]
    assert set(held["item"]) == set(cantilever.PAPER_ROWS_3)
    assert (held["difference_percent"].abs() <= held["tolerance_percent"]).all()
    # the classical rows are our formulas' values, recorded; the paper's are shown, 0.1-5 % off
    assert set(rows.loc[rows["check"] != "paper", "check"]) == {"regression"}


def test_not_reproduced_are_the_other_rows_of_table_3(study):
    shown = study.not_reproduced().frame
    printed = paper.paper_table("table_3")
    assert len(shown) + len(cantilever.TABLE_3_ROWS) == len(printed)
    assert not any((r, m) in cantilever.TABLE_3_ROWS for r, m in zip(shown["reference"], shown["method"]))


def test_flutter_rows_name_every_analysis(foreign, study):
    rows = foreign.flutter_rows()
    assert list(rows["analysis"]) == ["first 2 modes", "first 3 modes", "first 4 modes", "direct (all DOFs)"]
    assert list(rows.columns[:3]) == ["analysis", "U_f", "omega_f"]
    # the analyses run at the given air density: thinner air flutters later
    assert rows["U_f"].iloc[-1] > 1.05 * study.direct_result.critical.U
