"""The helpers of the example notebooks (flutterlab.paper) against independent references.

References: the eigenproblem of a uniform torsion chain solved numerically here (scipy), the
clamped-free beam's first eigenfunction (cos b cosh b = -1), Theodorsen's flat plate through
flutterlab.flutter.classical (Bisplinghoff, Ashley and Halfman 1955), and Ge and Tanaka's (2000)
torsional frequencies as printed in Table 1 of the paper (Vu et al., section 4.1.1).
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.linalg as la
from scipy.integrate import quad
from scipy.optimize import brentq

from flutterlab import paper
from flutterlab.flutter import classical
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import AnalysisInputError, FlutterlabError, ModeSelectionError
from flutterlab.fem import Deck, modal, Model, read_model, Section
from flutterlab.flutter import multimode
from flutterlab.modes import Modes

from shipped import turned_in_plan

DATA = Path(__file__).resolve().parents[1] / "data"
AIRFOIL = DATA / "models" / "cantilever_airfoil.json"
FULL_BRIDGE = DATA / "modes" / "full_bridge_modes.json"
STOREBAELT = DATA / "derivatives" / "storebaelt_derivatives.csv"
# the cantilevered airfoil (section 4.1.1, corrected inertia; data/models/build_cantilever_airfoil.py)
GJ, I_M, SPAN, WIDTH, MASS = 4.1e11, 5.44e6, 200.0, 40.0, 2.0e4


@pytest.fixture(scope="module")
def airfoil_modes():
    return modal(read_model(AIRFOIL), 10)


@pytest.fixture(scope="module")
def full_bridge():
    return Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(STOREBAELT))


# ------------------------------------------------------------------------- torsion closed forms

def torsion_chain(n_elements, lumped):
    """Numerical frequencies of the clamped-free chain of linear torsion elements (independent of examples)."""
    h = SPAN / n_elements
    n = n_elements + 1
    K, M = np.zeros((n, n)), np.zeros((n, n))
    k_e = GJ / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m_e = I_M * h * (np.diag([0.5, 0.5]) if lumped else np.array([[2.0, 1.0], [1.0, 2.0]]) / 6)
    for e in range(n_elements):
        K[e:e + 2, e:e + 2] += k_e
        M[e:e + 2, e:e + 2] += m_e
    return np.sqrt(la.eigh(K[1:, 1:], M[1:, 1:], eigvals_only=True))


@pytest.mark.parametrize("mass, lumped", [("consistent", False), ("lumped", True)])
def test_discrete_torsion_closed_forms_equal_the_chain_eigenproblem(mass, lumped):
    for N in (3, 8, 13):
        closed = paper.torsion_frequencies(GJ, I_M, SPAN, N, n_elements=N, mass=mass)
        np.testing.assert_allclose(closed, torsion_chain(N, lumped), rtol=1e-10)


def test_consistent_is_an_upper_and_lumped_a_lower_bound_converging_as_h_squared():
    continuum = paper.torsion_frequencies(GJ, I_M, SPAN, 4)
    np.testing.assert_allclose(continuum[0], np.pi / 2 * np.sqrt(GJ / (I_M * SPAN**2)), rtol=1e-14)
    errors = {}
    for mass in ("consistent", "lumped"):
        values = [paper.torsion_frequencies(GJ, I_M, SPAN, 4, n_elements=N, mass=mass) for N in (8, 16, 32)]
        sign = 1 if mass == "consistent" else -1
        assert all(np.all(sign * (v - continuum) > 0) for v in values)
        errors[mass] = [abs(v[0] - continuum[0]) for v in values]
        ratios = np.array(errors[mass][:-1]) / np.array(errors[mass][1:])
        np.testing.assert_allclose(ratios, 4.0, rtol=0.01)  # O(h^2)


def test_the_fe_torsion_modes_of_the_airfoil_are_the_consistent_chain(airfoil_modes):
    fe = paper.frequencies_by_label(airfoil_modes, ["T-1", "T-2", "T-3", "T-4"]).to_numpy()
    closed = paper.torsion_frequencies(GJ, I_M, SPAN, 4, n_elements=8, mass="consistent")
    np.testing.assert_allclose(fe, closed, rtol=1e-9)


def test_ge_and_tanakas_torsion_frequencies_are_the_lumped_chain():
    printed = np.array([2.152, 6.372, 10.350, 13.930])  # Ge and Tanaka (2000), the paper's Table 1
    lumped = paper.torsion_frequencies(GJ, I_M, SPAN, 4, n_elements=8, mass="lumped")
    np.testing.assert_allclose(lumped, printed, rtol=6e-4)
    consistent = paper.torsion_frequencies(GJ, I_M, SPAN, 4, n_elements=8, mass="consistent")
    assert np.all(np.abs(consistent / printed - 1)[1:] > 0.02)  # the consistent chain is not theirs


def test_torsion_frequencies_refuse_bad_input():
    with pytest.raises(AnalysisInputError, match="GJ"):
        paper.torsion_frequencies(-1.0, I_M, SPAN, 2)
    with pytest.raises(AnalysisInputError, match="mass="):
        paper.torsion_frequencies(GJ, I_M, SPAN, 2, n_elements=8, mass="diagonal")
    with pytest.raises(AnalysisInputError, match="n_elements"):
        paper.torsion_frequencies(GJ, I_M, SPAN, 4, n_elements=3, mass="lumped")
    with pytest.raises(AnalysisInputError, match="n_modes"):
        paper.torsion_frequencies(GJ, I_M, SPAN, 0)


# ------------------------------------------------------------------------- labels, coupling, scaling

def test_frequencies_by_label_follow_the_asked_order(airfoil_modes):
    omega = paper.frequencies_by_label(airfoil_modes, ["T-4", "V-1"])
    assert list(omega.index) == ["T-4", "V-1"]
    assert omega["V-1"] == airfoil_modes.omega[0]
    assert omega["T-4"] == airfoil_modes.omega[airfoil_modes.labels.index("T-4")]
    with pytest.raises(ModeSelectionError, match="T-9.*compute more modes"):
        paper.frequencies_by_label(airfoil_modes, ["V-1", "T-9"])


def test_a_section_model_has_coupling_one():
    section = Modes.section(B=WIDTH, mass=MASS, inertia=I_M, omega_h=0.9, omega_alpha=2.16,
                            derivatives=FlutterDerivatives.theodorsen())
    assert paper.modal_coupling(section, "V-1", "T-1") == pytest.approx(1.0, rel=1e-12)


def test_two_mode_scanlan_with_the_modal_coupling_is_the_two_mode_analysis(airfoil_modes):
    c = paper.modal_coupling(airfoil_modes, "V-1", "T-1")
    U, omega, _ = classical.scanlan_two_mode(WIDTH, MASS, I_M, airfoil_modes.omega[0], airfoil_modes.omega[1],
                                             FlutterDerivatives.theodorsen(), rho=1.25, coupling=abs(c))
    two = multimode(airfoil_modes, use=["V-1", "T-1"]).critical
    assert U == pytest.approx(two.U, rel=1e-7) and omega == pytest.approx(two.omega, rel=1e-7)


def test_a_section_with_coupling_is_the_k_method_with_that_coupling():
    """Independent reference: Scanlan's determinant with the cross terms times c (classical.py)."""
    theodorsen = FlutterDerivatives.theodorsen()
    for c in (1.0, 0.95):
        U, omega, _ = classical.scanlan_two_mode(18.0, 6400.0, 2e5, 2.471, 2.768, theodorsen, rho=1.25, coupling=c)
        section = Modes.section(18.0, 6400.0, 2e5, 2.471, 2.768, derivatives=theodorsen, coupling=c)
        two = multimode(section, rho=1.25, K=np.geomspace(0.25, 4.0, 36)).critical
        assert two.U == pytest.approx(U, rel=1e-6) and two.omega == pytest.approx(omega, rel=1e-6)


def _two_dof(xi, c=0.95):
    section = Modes.section(18.0, 6400.0, 2e5, 2.471, 2.768, derivatives=FlutterDerivatives.theodorsen(),
                            coupling=c)
    return multimode(section, rho=1.25, damping=xi, K=np.geomspace(0.25, 4.0, 36))


def test_onsets_against_damping_rise_with_damping_and_match_single_runs():
    frame = paper.onsets_against_damping({"2-DOF": _two_dof}, [0.0, 0.0015, 0.003])
    assert list(frame.columns) == ["damping %", "U 2-DOF", "omega 2-DOF"]
    assert frame["damping %"].tolist() == pytest.approx([0.0, 0.15, 0.3])
    assert np.all(np.diff(frame["U 2-DOF"]) > 0)
    assert frame["U 2-DOF"].iloc[-1] == pytest.approx(_two_dof(0.003).critical.U, rel=1e-12)
    with pytest.raises(AnalysisInputError, match="damping"):
        paper.onsets_against_damping({"2-DOF": _two_dof}, [-0.001])


def test_solve_for_speed_inverts_the_onset():
    xi = paper.solve_for_speed(_two_dof, 46.0, (0.0, 0.003))
    assert _two_dof(xi).critical.U == pytest.approx(46.0, abs=1e-3)
    with pytest.raises(AnalysisInputError, match="do not enclose"):
        paper.solve_for_speed(_two_dof, 80.0, (0.0, 0.003))


def continuum_coupling():
    """First clamped-free bending eigenfunction against sin(pi x / 2L), by quadrature."""
    b = brentq(lambda x: np.cos(x) * np.cosh(x) + 1, 1.5, 2.5)
    s = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))  # free-end conditions

    def bending(x):
        return np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))

    def torsion(x):
        return np.sin(np.pi * x / 2)

    def integral(f):
        return quad(f, 0.0, 1.0, epsabs=1e-13)[0]

    return integral(lambda x: bending(x) * torsion(x)) / np.sqrt(
        integral(lambda x: bending(x) ** 2) * integral(lambda x: torsion(x) ** 2))


def airfoil(n_elements):
    E, G = 2.1e11, 8.1e10
    section = Section(E=E, G=G, area=1.0, I_vertical=2.1e12 / E, I_lateral=1.8e14 / E, J=GJ / G,
                      mass=MASS, mass_inertia=I_M)
    deck = Deck(WIDTH, FlutterDerivatives.theodorsen(), wind=(0.0, 1.0, 0.0), name="airfoil")
    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, SPAN, n_elements + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, section, up=(0.0, 0.0, 1.0), deck=deck)
    model.fix(nodes[0], "all")
    return model


def test_modal_coupling_converges_to_the_continuum_overlap():
    reference = continuum_coupling()
    errors = [abs(abs(paper.modal_coupling(modal(airfoil(N), 2), 0, 1)) - reference) for N in (8, 16, 32)]
    # O(h^4): the torsion modes are exact at the nodes, the cubic bending shapes converge as h^4
    np.testing.assert_allclose(np.array(errors[:-1]) / np.array(errors[1:]), 16.0, rtol=0.05)
    assert errors[-1] < 1e-8


def test_modal_coupling_refuses_a_mode_without_rotation(airfoil_modes):
    with pytest.raises(ModeSelectionError, match="no vertical motion|no rotation"):
        paper.modal_coupling(airfoil_modes, "V-1", "V-2")


def test_scaled_sections_change_what_they_say(airfoil_modes):
    model = read_model(AIRFOIL)
    same_ratio = modal(paper.with_scaled_sections(model, J=0.1, mass_inertia=0.1), 4)
    np.testing.assert_allclose(same_ratio.omega, airfoil_modes.omega[:4], rtol=1e-7)
    softer = modal(paper.with_scaled_sections(model, J=0.25), 2)
    assert softer.omega[1] == pytest.approx(airfoil_modes.omega[1] / 2, rel=1e-7)  # torsion ~ sqrt(GJ)
    assert softer.omega[0] == pytest.approx(airfoil_modes.omega[0], rel=1e-7)
    with pytest.raises(AnalysisInputError, match="unknown section properties"):
        paper.with_scaled_sections(model, GJ=0.1)
    with pytest.raises(AnalysisInputError, match="positive"):
        paper.with_scaled_sections(model, J=0.0)


def test_the_flutter_speed_fixes_the_inertia_that_the_frequencies_cannot():
    """GJ/10 with the printed I_m has the same frequencies; Theodorsen's plate then flutters at about half."""
    heavy = classical.kloppel_thiele(WIDTH, MASS, I_M, 0.888, 2.152, rho=1.25)[0]
    light = classical.kloppel_thiele(WIDTH, MASS, I_M / 10, 0.888, 2.152, rho=1.25)[0]
    assert 0.45 < light / heavy < 0.55


# ------------------------------------------------------------------------- mode combinations

def test_table_9_combinations_of_the_full_bridge(full_bridge):
    combinations = paper.mode_combinations(full_bridge)
    assert combinations["first 2 modes"] == ["L-S-1", "V-A-1"]
    assert combinations["fundamental lateral + torsional"] == ["L-S-1", "T-S-1"]
    assert combinations["fundamental vertical + torsional"] == ["V-S-1", "T-S-1"]
    assert combinations["fundamental lateral + vertical + torsional"] == ["L-S-1", "V-S-1", "T-S-1"]
    assert all("-S-" in label for label in combinations["symmetric modes"])
    assert all("-A-" in label for label in combinations["antisymmetric modes"])
    assert len(combinations["symmetric modes"]) + len(combinations["antisymmetric modes"]) == 12
    assert combinations["all 12 modes"] == full_bridge.labels


def test_combination_table_states_no_flutter_in_words(full_bridge):
    combinations = {"vertical only": ["V-S-1", "V-A-1"], "vertical + torsional": ["V-S-1", "T-S-1"]}
    results = paper.run_combinations(full_bridge, combinations, rho=1.22, damping=0.003)
    table = paper.combination_table(full_bridge, combinations, results)
    assert list(table["modes"]) == ["3,2", "3,9"]
    none, some = table.iloc[0], table.iloc[1]
    assert np.isnan(none["U_f"]) and none["outcome"].startswith("no flutter found: every branch searched up to")
    reached = results["vertical only"].branches.groupby("branch")["U"].max().min()
    assert f"up to {reached:.4g} m/s" in none["outcome"]
    assert some["outcome"] == "flutter" and some["U_f"] == results["vertical + torsional"].critical.U


# ------------------------------------------------------------------------- derivatives

def test_piecewise_linear_passes_through_the_points_and_is_straight_between():
    measured = FlutterDerivatives.from_csv(STOREBAELT)
    linear = paper.piecewise_linear(measured)
    for index, name in ((0, "H1"), (13, "A2"), (8, "P3")):
        K, values = measured.measured(name)
        ured = 2 * np.pi / K
        np.testing.assert_allclose(linear.evaluate(K)[:, index], values, rtol=1e-12, atol=1e-12)
        third = ured[:-1] + (ured[1:] - ured[:-1]) / 3.1
        expected = values[:-1] + (values[1:] - values[:-1]) / 3.1
        scale = np.abs(np.diff(values)).max()
        np.testing.assert_allclose(linear.evaluate(2 * np.pi / third)[:, index], expected, atol=2e-3 * scale)
    assert linear.K_range == pytest.approx(measured.K_range)
    with pytest.raises(AnalysisInputError, match="analytic"):
        paper.piecewise_linear(FlutterDerivatives.theodorsen())


@pytest.mark.parametrize("scheme", ["pchip", "spline in K"])
def test_reinterpolated_follows_the_scheme_between_the_points(scheme):
    from scipy.interpolate import PchipInterpolator, make_interp_spline

    measured = FlutterDerivatives.from_csv(STOREBAELT)
    other = paper.reinterpolated(measured, scheme)
    for index, name in ((2, "H3"), (13, "A2")):
        K, values = measured.measured(name)
        ured = 2 * np.pi / K
        if scheme == "pchip":
            reference = PchipInterpolator(ured, values)
        else:
            in_K = make_interp_spline(K[::-1], values[::-1], k=3)
            reference = lambda u: in_K(2 * np.pi / u)  # noqa: E731
        between = ured[:-1] + (ured[1:] - ured[:-1]) / 3.1
        scale = np.abs(np.diff(values)).max()
        np.testing.assert_allclose(other.evaluate(K)[:, index], values, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(other.evaluate(2 * np.pi / between)[:, index], reference(between), atol=1e-3 * scale)
    with pytest.raises(AnalysisInputError, match="scheme"):
        paper.reinterpolated(measured, "akima")


# ------------------------------------------------------------------------- summary of results

def test_summary_counts_differences_and_names_missing_tables(tmp_path):
    good = paper.compare("Table 1", ["a", "b"], "omega", [1.0, 2.0], [1.001, 2.1], [0.5, 6.0],
                          ["", "the paper's element differs"], reason="the test's own bounds")
    paper.save_result(good, "table_1", tmp_path)
    summary, differences, missing = paper.summarize_results(tmp_path, expected=["table_1", "table_2"])
    row = summary.iloc[0]
    assert (row["table"], row["values"], row["above_1_percent"], row["within_tolerance"]) == ("table_1", 2, 1, True)
    assert row["max_abs_difference_percent"] == pytest.approx(5.0)
    assert list(differences["item"]) == ["b"] and differences["note"].iloc[0] == "the paper's element differs"
    assert missing == ["table_2"]


def test_summary_of_an_empty_or_absent_folder(tmp_path):
    summary, differences, missing = paper.summarize_results(tmp_path / "nowhere")
    assert summary.empty and differences.empty
    # Table 9 is expected too: its rows are regression rows (its derivatives are unpublished), not absent
    assert missing == paper.expected_tables() and "table_9" in missing and "table_1" in missing


def test_summary_refuses_a_malformed_table(tmp_path):
    pd.DataFrame({"x": [1]}).to_csv(tmp_path / "table_1.csv", index=False)
    with pytest.raises(FlutterlabError, match="table_1.csv: columns"):
        paper.summarize_results(tmp_path)
    frame = paper.compare("Table 1", ["a"], "omega", [1.0], [1.0], 0.1, reason="the test's own bound")
    frame["paper"] = ["one"]
    frame.to_csv(tmp_path / "table_1.csv", index=False)
    with pytest.raises(FlutterlabError, match="row 2, column paper"):
        paper.summarize_results(tmp_path)


# ------------------------------------------------------------------------- region labels (Table 8)

THREE_SPAN = DATA / "models" / "three_span_cable_stayed.json"


def test_region_labels_of_a_symmetric_bridge_are_its_classification():
    """On the symmetric three-span bridge the main-span modes get the labels of the symmetry-based
    classification (flutterlab.modes.classification, an independent route): prefix-free, same S/A."""
    model = read_model(THREE_SPAN)
    modes = modal(model, 8)
    table = paper.region_labels(modes, model, main_span=(130.0, 515.0),
                                   side_spans={"SS": (0.0, 130.0), "LS": (515.0, 645.0)},
                                   pylons={"HP": 130.0, "LP": 515.0})
    main = table[table["region"] == ""]
    assert len(main) >= 5
    assert list(main["label"]) == [modes.labels[m - 1] for m in main.index]
    assert set(main["symmetry"]) <= {"S", "A"}
    shares = table.filter(like="energy_").sum(axis=1)
    np.testing.assert_allclose(shares, 1.0, rtol=1e-12)


ASYMMETRIC = DATA / "models" / "asymmetric_cable_stayed.json"


@pytest.mark.parametrize("model_file, n_modes, spans", [
    # its first 8 (modes 11 and 12, the side spans' torsion, have one frequency: which combination of the two
    # the eigensolver returns, and so their labels, is round-off's, whatever the direction)
    (THREE_SPAN, 8, dict(main_span=(130.0, 515.0), side_spans={"SS": (0.0, 130.0), "LS": (515.0, 645.0)},
                          pylons={"HP": 130.0, "LP": 515.0})),
    # notebook 04's regions; its pylon modes (HP-L-A-1, LP-L-A-1, ...) move across the bridge
    (ASYMMETRIC, 30, dict(main_span=(282.0, 792.0), side_spans={"LS": (0.0, 282.0), "SS": (792.0, 1004.0)},
                          pylons={"HP": 282.0, "LP": 792.0})),
])
def test_region_labels_are_by_the_deck_whatever_its_direction_in_plan(tmp_path, model_file, n_modes, spans):
    """The spans are given along the deck, and a pylon mode's letter by its motion across or along the deck:
    laid along y, every deck node was in the side span starting at 0 (x = 0 at all of them) and no node on a
    pylon, and a pylon swaying across the bridge was called V (its motion along global x)."""
    along_x, along_y = read_model(model_file), read_model(turned_in_plan(model_file, tmp_path))
    tables = [paper.region_labels(modal(model, n_modes), model, **spans) for model in (along_x, along_y)]
    assert list(tables[1]["label"]) == list(tables[0]["label"])
    shares = [table.filter(like="energy_") for table in tables]
    np.testing.assert_allclose(shares[1], shares[0], rtol=0, atol=1e-6)
    if model_file == ASYMMETRIC:
        assert {"HP-L-A-1", "LP-L-A-1"} <= set(tables[1]["label"])


def test_region_labels_need_fe_shapes(full_bridge):
    with pytest.raises(ModeSelectionError, match="FE shapes"):
        paper.region_labels(full_bridge, None, (0, 1), {}, {})
