"""Tests of flutterlab.modes: section models, sampled deck modes, FE projection, classification."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.sparse as sp

from flutterlab.modes import core as modes_core
from flutterlab.conventions import DERIVATIVE_NAMES, nodal_section_matrix
from flutterlab.errors import AnalysisInputError, FlutterlabError, ModeSelectionError
from flutterlab.fem import assemble, modal, Model, read_model
from flutterlab.modes import DeckShapes, Modes, station_gram, strip_integral

ROOT = Path(__file__).resolve().parents[1]
IABSE = Path("/work/shared/data/iabse")


def _data_file(name: str) -> Path:
    """The repository's copy in data/modes/, else the shared original."""
    local = ROOT / "data" / "modes" / name
    return local if local.exists() else IABSE / name


# ----------------------------------------------------------------------------- references


def eq1_section_basis(B: float) -> np.ndarray:
    """Section basis (18, 3, 3) written out from the paper's Eq. (1), independently of the package.

    With h = h0 exp(i omega t), K = B omega / U, a velocity term ``K X xdot / U`` of a force
    ``1/2 rho U^2 B^e [...]`` equals ``1/2 rho omega^2 B^(e+1) i X x`` and a displacement
    term ``K^2 X x / B`` equals ``1/2 rho omega^2 B^(e+1) X x``; alpha carries one more B.
    e = 1 for L and D, 2 for M.  Force = omega^2 rho sum_i FD_i basis_i q (Eq. 13).
    """
    h, p, a = 0, 1, 2
    # (derivative, force row, motion column, velocity term?)
    terms = [
        ("H1", 0, h, True), ("H2", 0, a, True), ("H3", 0, a, False),
        ("H4", 0, h, False), ("H5", 0, p, True), ("H6", 0, p, False),
        ("P1", 1, p, True), ("P2", 1, a, True), ("P3", 1, a, False),
        ("P4", 1, p, False), ("P5", 1, h, True), ("P6", 1, h, False),
        ("A1", 2, h, True), ("A2", 2, a, True), ("A3", 2, a, False),
        ("A4", 2, h, False), ("A5", 2, p, True), ("A6", 2, p, False),
    ]
    basis = np.zeros((18, 3, 3), dtype=complex)
    for name, row, col, velocity in terms:
        exponent = (2 if row == 2 else 1) + 1 + (1 if col == a else 0)
        basis[DERIVATIVE_NAMES.index(name), row, col] = 0.5 * B**exponent * (1j if velocity else 1.0)
    return basis


def _generated_section_basis():
    try:
        from flutterlab._generated import section_aero_basis
    except ImportError:
        return None
    return section_aero_basis


@pytest.fixture
def section_basis(monkeypatch):
    """The package's section basis; until the generated code exists, the Eq. (1) reference."""
    if _generated_section_basis() is None:
        monkeypatch.setattr(modes_core, "_section_basis", eq1_section_basis)
    return modes_core._section_basis


class ConstantDerivatives:
    """Flutter derivatives that do not depend on K (enough to exercise the bases)."""

    def __init__(self, values):
        self.values = np.asarray(values, dtype=float)

    def evaluate(self, K):
        return np.broadcast_to(self.values, np.shape(K) + (18,)).copy()


DERIVS = ConstantDerivatives(np.arange(1.0, 19.0))


# ----------------------------------------------------------------------------- section model


def test_generated_section_basis_matches_eq1():
    generated = _generated_section_basis()
    if generated is None:
        pytest.skip("flutterlab._generated.section_aero_basis not generated yet")
    for B in (1.0, 18.0, 31.0):
        np.testing.assert_allclose(generated(B), eq1_section_basis(B), rtol=1e-13, atol=0)


def test_section_3dof_matrices_equal_hand_built(section_basis):
    B, m, I = 31.0, 22740.0, 2.47e6
    modes = Modes.section(B, m, I, omega_h=0.63, omega_alpha=1.75, omega_p=0.33,
                          derivatives=DERIVS, mass_p=20000.0)
    np.testing.assert_array_equal(modes.omega, [0.63, 0.33, 1.75])
    np.testing.assert_array_equal(modes.generalized_mass, [m, 20000.0, I])
    assert modes.labels == ["V-1", "L-1", "T-1"]
    assert modes.B_ref == B
    (term,) = modes.aero_terms()
    np.testing.assert_allclose(term.basis, eq1_section_basis(B), rtol=1e-13)
    # the self-excited lift of a pure heave, from Eq. (1a) by hand: 1/2 rho B^2 omega^2 (H4 + i H1)
    rho, omega = 1.22, 0.7
    K = B * omega / 10.0
    force = omega**2 * term.dense(K, B, rho)
    H1, H4 = DERIVS.values[0], DERIVS.values[3]
    assert force[0, 0] == pytest.approx(0.5 * rho * B**2 * omega**2 * (H4 + 1j * H1), rel=1e-13)
    # the pitching moment of a pure rotation, Eq. (1c): 1/2 rho B^4 omega^2 (A3 + i A2)
    A2, A3 = DERIVS.values[13], DERIVS.values[14]
    assert force[2, 2] == pytest.approx(0.5 * rho * B**4 * omega**2 * (A3 + 1j * A2), rel=1e-13)
    assert modes.aero_terms("lumped")[0].basis == pytest.approx(term.basis)


def test_section_2dof_restricts_to_h_alpha(section_basis):
    B = 20.0
    modes = Modes.section(B, 1e4, 1e6, omega_h=1.0, omega_alpha=2.5, derivatives=DERIVS)
    assert modes.labels == ["V-1", "T-1"]
    np.testing.assert_array_equal(modes.generalized_mass, [1e4, 1e6])
    basis = modes.aero_terms()[0].basis
    assert basis.shape == (18, 2, 2)
    np.testing.assert_allclose(basis, eq1_section_basis(B)[:, [0, 2]][:, :, [0, 2]], rtol=1e-13)
    assert list(modes.table["dominant"]) == ["V", "T"]
    assert list(modes.table["symmetry"]) == ["", ""]


def test_section_coupling_scales_only_the_cross_terms(section_basis):
    B = 18.0
    full = Modes.section(B, 6400.0, 2e5, omega_h=2.47, omega_alpha=2.77, derivatives=DERIVS).aero_terms()[0].basis
    weak = Modes.section(B, 6400.0, 2e5, omega_h=2.47, omega_alpha=2.77, derivatives=DERIVS,
                         coupling=0.95).aero_terms()[0].basis
    np.testing.assert_allclose(np.diagonal(weak, axis1=1, axis2=2), np.diagonal(full, axis1=1, axis2=2), rtol=1e-15)
    np.testing.assert_allclose(weak[:, 0, 1], 0.95 * full[:, 0, 1], rtol=1e-15)
    np.testing.assert_allclose(weak[:, 1, 0], 0.95 * full[:, 1, 0], rtol=1e-15)
    with pytest.raises(FlutterlabError, match="coupling"):
        Modes.section(B, 1.0, 1.0, omega_h=1.0, omega_alpha=2.0, coupling=1.5)


def test_section_lateral_mass_defaults_to_mass(section_basis):
    modes = Modes.section(10.0, 5e3, 1e5, omega_h=1.0, omega_alpha=2.0, omega_p=0.5, derivatives=DERIVS)
    np.testing.assert_array_equal(modes.generalized_mass, [5e3, 5e3, 1e5])


def test_section_from_json_reads_iabse_section_model(section_basis):
    path = _data_file("section_model.json")
    raw = json.loads(path.read_text())
    modes = Modes.section_from_json(path, DERIVS)
    np.testing.assert_array_equal(modes.omega, [raw["omega"]["h"], raw["omega"]["p"], raw["omega"]["alpha"]])
    np.testing.assert_array_equal(modes.generalized_mass, [raw["mass"]["h"], raw["mass"]["p"], raw["mass"]["alpha"]])
    assert modes.B_ref == 31.0 and modes.metadata["rho"] == 1.22


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(B=-1.0), "B"),
        (dict(mass=0.0), "mass"),
        (dict(omega_alpha=float("nan")), "omega_alpha"),
        (dict(omega_p=-2.0), "omega_p"),
    ],
)
def test_section_rejects_bad_numbers(kwargs, message):
    args = dict(B=10.0, mass=1.0, inertia=1.0, omega_h=1.0, omega_alpha=2.0)
    args.update(kwargs)
    with pytest.raises(FlutterlabError, match=message):
        Modes.section(**args)


def test_modes_without_derivatives_have_no_aero_terms():
    modes = Modes.section(10.0, 1.0, 1.0, omega_h=1.0, omega_alpha=2.0)
    with pytest.raises(AnalysisInputError, match="no flutter derivatives"):
        modes.aero_terms()


# ----------------------------------------------------------------------------- selection


@pytest.fixture
def three_modes(section_basis):
    return Modes.section(30.0, 2e4, 2e6, omega_h=0.6, omega_alpha=1.7, omega_p=0.3, derivatives=DERIVS)


def test_select_by_index_and_label_slice_the_bases(three_modes):
    full = three_modes.aero_terms()[0].basis
    by_index = three_modes.select([2, 0])
    by_label = three_modes.select(["T-1", "V-1"])
    for chosen in (by_index, by_label):
        assert chosen.labels == ["T-1", "V-1"]
        np.testing.assert_array_equal(chosen.omega, [1.7, 0.6])
        np.testing.assert_array_equal(chosen.generalized_mass, [2e6, 2e4])
        np.testing.assert_array_equal(chosen.aero_terms()[0].basis, full[:, [2, 0]][:, :, [2, 0]])
        assert list(chosen.table.index) == [3, 1]  # the original mode numbers
    assert three_modes.select(None) is three_modes
    # a selection of a selection keeps pointing at the right rows of the bases
    again = by_index.select(["V-1"])
    np.testing.assert_array_equal(again.aero_terms()[0].basis, full[:, [0]][:, :, [0]])


def test_select_errors(three_modes):
    with pytest.raises(ModeSelectionError, match="V-1, L-1, T-1"):
        three_modes.select(["V-S-1"])
    with pytest.raises(ModeSelectionError, match="empty"):
        three_modes.select([])
    with pytest.raises(ModeSelectionError, match="out of range"):
        three_modes.select([3])
    with pytest.raises(ModeSelectionError, match="twice"):
        three_modes.select([0, "V-1"])
    with pytest.raises(ModeSelectionError):
        three_modes.select([1.5])


def test_unknown_aero_kind(three_modes):
    with pytest.raises(AnalysisInputError, match="consistent"):
        three_modes.aero_terms("exact")


# ----------------------------------------------------------------------------- strip integration


def _deck(s, h, p, alpha):
    h, p, alpha = (np.atleast_2d(np.asarray(v, dtype=float).T).T for v in (h, p, alpha))
    return DeckShapes(s=np.asarray(s, float), h=h, p=p, alpha=alpha, deck=np.zeros(len(s), dtype=int))


def test_linear_rule_is_exact_for_piecewise_linear_shapes():
    """int phi_r^T A phi_s for linear shapes on uneven stations against the closed form."""
    rng = np.random.default_rng(1)
    L = 120.0
    s = np.sort(np.concatenate([[0.0, L], rng.uniform(0, L, 9)]))
    # mode 1: h = 1 + s/L, p = 0, alpha = 0; mode 2: h = 0, p = 2 - s/L, alpha = s/L
    x = s / L
    deck = _deck(s, np.column_stack([1 + x, 0 * x]), np.column_stack([0 * x, 2 - x]), np.column_stack([0 * x, x]))
    A = rng.normal(size=(18, 3, 3)) + 1j * rng.normal(size=(18, 3, 3))
    basis = strip_integral(A, deck, "linear")
    # closed-form integrals over [0, L] of products of the components
    f = {  # component functions of each mode as polynomials in x
        (0, 0): np.polynomial.Polynomial([1, 1]), (0, 1): np.polynomial.Polynomial([0]),
        (0, 2): np.polynomial.Polynomial([0]), (1, 0): np.polynomial.Polynomial([0]),
        (1, 1): np.polynomial.Polynomial([2, -1]), (1, 2): np.polynomial.Polynomial([0, 1]),
    }
    expected = np.zeros((18, 2, 2), dtype=complex)
    for r in range(2):
        for q in range(2):
            for j in range(3):
                for k in range(3):
                    product = (f[r, j] * f[q, k]).integ()
                    expected[:, r, q] += A[:, j, k] * L * (product(1.0) - product(0.0))
    np.testing.assert_allclose(basis, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_trapezoid_exact_for_linear_integrands_and_second_order():
    A = eq1_section_basis(10.0)
    L = 100.0
    # a constant h against a linear alpha: the integrand is linear, the trapezoid rule exact
    s = np.array([0.0, 10.0, 35.0, 60.0, 100.0])
    deck = _deck(s, np.column_stack([np.ones(5), 0 * s]), np.zeros((5, 2)), np.column_stack([0 * s, s / L]))
    basis = strip_integral(A, deck, "trapezoid")
    np.testing.assert_allclose(basis[:, 0, 1], A[:, 0, 2] * L / 2, rtol=1e-13)
    np.testing.assert_allclose(basis[:, 1, 0], A[:, 2, 0] * L / 2, rtol=1e-13)

    # h = (s/L)^2: int h^2 ds = L/5; the trapezoid rule's error falls by 4 when the stations double
    # (a sine over whole half-waves would be integrated exactly on even stations: no test)
    def error(n):
        s = np.linspace(0, L, n + 1)
        shape = (s / L) ** 2
        deck = _deck(s, shape, 0 * s, 0 * s)
        return abs(strip_integral(A, deck, "trapezoid")[3, 0, 0] / A[3, 0, 0] - L / 5)

    ratios = [error(n) / error(2 * n) for n in (4, 8, 16)]
    assert all(ratio == pytest.approx(4.0, rel=0.05) for ratio in ratios)


def test_deck_samples_consistent_uses_the_rule_and_lumped_the_trapezoid(section_basis):
    s = np.linspace(0.0, 50.0, 6)
    h = np.column_stack([np.sin(np.pi * s / 50.0)])
    zeros = np.zeros_like(h)
    kwargs = dict(B=10.0, derivatives=DERIVS)
    linear = Modes.from_deck_samples([1.0], [1.0], s, h, zeros, zeros, integration="linear", **kwargs)
    trapezoid = Modes.from_deck_samples([1.0], [1.0], s, h, zeros, zeros, **kwargs)
    A = modes_core._section_basis(10.0)
    deck = linear.deck_shapes
    np.testing.assert_allclose(linear.aero_terms()[0].basis, strip_integral(A, deck, "linear"))
    np.testing.assert_allclose(linear.aero_terms("lumped")[0].basis, strip_integral(A, deck, "trapezoid"))
    np.testing.assert_allclose(trapezoid.aero_terms()[0].basis, strip_integral(A, deck, "trapezoid"))


def test_deck_samples_bad_input():
    s = np.linspace(0, 1, 5)
    good = np.ones((5, 1))
    with pytest.raises(FlutterlabError, match=r"h has shape \(4, 1\)"):
        Modes.from_deck_samples([1.0], [1.0], s, np.ones((4, 1)), good, good, B=1.0)
    with pytest.raises(FlutterlabError, match="same s"):
        Modes.from_deck_samples([1.0], [1.0], [0, 1, 1, 2, 3], good, good, good, B=1.0)
    with pytest.raises(FlutterlabError, match="generalized_mass"):
        Modes.from_deck_samples([1.0], [-1.0], s, good, good, good, B=1.0)
    with pytest.raises(FlutterlabError, match="give the stations once"):
        Modes.from_deck_samples([1.0], [1.0], None, good, good, good, B=1.0)
    with pytest.raises(FlutterlabError, match="give the stations once"):
        Modes.from_deck_samples([1.0], [1.0], s, good, good, good, B=1.0, s=s)
    with pytest.raises(FlutterlabError, match="alpha is missing"):
        Modes.from_deck_samples([1.0], [1.0], s, good, good, B=1.0)
    with pytest.raises(FlutterlabError, match="not finite"):
        bad = good.copy()
        bad[2, 0] = np.nan
        Modes.from_deck_samples([1.0], [1.0], s, good, bad, good, B=1.0)
    with pytest.raises(FlutterlabError, match="mass has 3 values for 5 stations"):
        Modes.from_deck_samples([1.0], [1.0], s, good, good, good, B=1.0, mass=[1, 2, 3], inertia=1.0)
    with pytest.raises(FlutterlabError, match="both mass and inertia"):
        Modes.from_deck_samples([1.0], [1.0], s, good, good, good, B=1.0, mass=1.0)
    with pytest.raises(AnalysisInputError, match="integration"):
        Modes.from_deck_samples([1.0], [1.0], s, good, good, good, B=1.0, integration="simpson")
    with pytest.raises(FlutterlabError, match="twice"):
        Modes.from_deck_samples([1.0, 2.0], [1.0, 1.0], s, *(np.ones((5, 2)),) * 3, B=1.0, labels=["a", "a"])


# ----------------------------------------------------------------------------- classification


def _sine_modes(s, L, B=20.0, **kwargs):
    """V-S-1, T-A-1, L-S-1, V-A-1, V-S-2 of a simply supported deck, deliberately not in that order."""
    sine = lambda k: np.sin(k * np.pi * s / L)  # noqa: E731
    zero = np.zeros_like(s)
    shapes = [  # (omega, h, p, alpha)
        (2.0, sine(1), zero, zero),
        (5.0, zero, zero, 0.1 * sine(2)),
        (1.0, zero, sine(1), zero),
        (3.0, sine(2), zero, zero),
        (4.0, sine(3), zero, zero),
    ]
    omega = [shape[0] for shape in shapes]
    h, p, alpha = (np.column_stack([shape[k] for shape in shapes]) for k in (1, 2, 3))
    return Modes.from_deck_samples(omega, np.ones(5), s, h, p, alpha, B=B, **kwargs)


def test_classification_of_sine_shapes():
    L = 300.0
    s = np.linspace(-L / 2, L / 2, 61) + L / 2  # symmetric stations
    modes = _sine_modes(s, L)
    assert modes.labels == ["V-S-1", "T-A-1", "L-S-1", "V-A-1", "V-S-2"]
    table = modes.table
    assert list(table.index) == [1, 2, 3, 4, 5]
    assert list(table["dominant"]) == ["V", "T", "L", "V", "V"]
    assert list(table["symmetry"]) == ["S", "A", "S", "A", "S"]
    np.testing.assert_allclose(table["mirror_correlation"], [1, -1, 1, -1, 1], atol=1e-12)
    np.testing.assert_allclose(table["f_Hz"], table["omega"] / (2 * np.pi))
    assert {"label", "omega", "f_Hz", "generalized_mass", "dominant", "symmetry"} <= set(table.columns)


def test_classification_on_uneven_but_mirrored_stations_interpolates():
    L = 200.0
    half = np.array([0.0, 7.0, 20.0, 41.0, 66.0, 80.0, 100.0])
    s = np.unique(np.concatenate([half, L - half]))
    s[3] += 0.05  # within SYMMETRY_STATION_TOLERANCE of a mirror image
    assert _sine_modes(s, L).labels == ["V-S-1", "T-A-1", "L-S-1", "V-A-1", "V-S-2"]


def test_classification_without_symmetric_stations_drops_symmetry():
    L = 300.0
    s = L * np.linspace(0, 1, 40) ** 1.5  # graded, not mirror-symmetric
    assert _sine_modes(s, L).labels == ["V-1", "T-1", "L-1", "V-2", "V-3"]


def test_classification_weighs_masses_when_known():
    """p = 1 m against alpha = 0.1 rad: the deck edge moves more, but the lateral mass dominates."""
    s = np.linspace(0, 100, 21)
    shape = np.sin(np.pi * s / 100)[:, None]
    args = ([1.0], [1.0], s, 0 * shape, shape, 0.1 * shape)
    geometric = Modes.from_deck_samples(*args, B=30.0)  # (B/2 * 0.1)^2 = 2.25 > 1
    weighted = Modes.from_deck_samples(*args, B=30.0, mass=1e4, inertia=1e5)  # 1e4 > 1e3
    assert geometric.table["dominant"].item() == "T"
    assert weighted.table["dominant"].item() == "L"


def test_classification_falls_back_to_geometry_on_a_massless_deck():
    """A spine without distributed mass (nodal masses elsewhere) is classified by h, p, B alpha / 2."""
    s = np.linspace(0, 100, 21)
    shape = np.sin(np.pi * s / 100)[:, None]
    modes = Modes.from_deck_samples([1.0], [1.0], s, 0 * shape, shape, 0.1 * shape, B=30.0,
                                    mass=0.0, inertia=0.0)
    assert modes.table["dominant"].item() == "T"
    assert modes.table["share_T"].item() == pytest.approx(2.25 / 3.25)


def test_stations_by_position_sorted_along_the_deck_axis():
    """xyz in scrambled order with deck_axis: s is the length along the sorted polyline."""
    x = np.array([0.0, 30.0, 10.0, 20.0, 40.0])
    xyz = np.column_stack([x, 0 * x, 0.75 * x])  # a straight ramp, length 1.25 x
    ones = np.ones((5, 1))
    modes = Modes.from_deck_samples([1.0], [1.0], xyz, ones, 0 * ones, 0 * ones, B=1.0, deck_axis=(1, 0, 0))
    np.testing.assert_allclose(modes.deck_shapes.s, 1.25 * x)
    explicit = Modes.from_deck_samples([1.0], [1.0], None, ones, 0 * ones, 0 * ones, B=1.0, xyz=xyz,
                                       deck_axis=(1, 0, 0))
    np.testing.assert_array_equal(explicit.deck_shapes.s, modes.deck_shapes.s)


def test_a_mode_that_does_not_move_the_deck_is_labelled_by_its_number():
    """E.g. a pylon mode: no V/L/T class, the label "mode-2", and the others' ordinals unaffected.

    (A real pylon mode moves the deck a little; an exactly zero shape is refused as a mistake.)"""
    s = np.linspace(0, 100, 21)
    sine = np.sin(np.pi * s / 100)
    h = np.column_stack([sine, 1e-12 * sine, np.sin(3 * np.pi * s / 100)])
    zero = np.zeros_like(h)
    modes = Modes.from_deck_samples([1.0, 2.0, 3.0], np.ones(3), s, h, zero, zero, B=10.0)
    assert modes.labels == ["V-S-1", "mode-2", "V-S-2"]
    assert modes.table.loc[2, "dominant"] == "" and np.isnan(modes.table.loc[2, "share_V"])


def test_user_labels_are_kept_with_the_classification():
    s = np.linspace(0, 100, 21)
    modes = _sine_modes(s, 100.0, labels=["a", "b", "c", "d", "e"])
    assert modes.labels == ["a", "b", "c", "d", "e"]
    assert list(modes.table["class_label"]) == ["V-S-1", "T-A-1", "L-S-1", "V-A-1", "V-S-2"]


# ----------------------------------------------------------------------------- the IABSE full bridge


@pytest.fixture(scope="module")
def iabse_raw():
    return json.loads(_data_file("full_bridge_modes.json").read_text())


def test_from_json_reads_the_iabse_full_bridge(iabse_raw):
    modes = Modes.from_json(_data_file("full_bridge_modes.json"))
    raw_modes = iabse_raw["modes"]
    assert len(modes) == 12
    np.testing.assert_array_equal(modes.omega, [m["omega"] for m in raw_modes])
    np.testing.assert_array_equal(modes.generalized_mass, [m["generalized_mass"] for m in raw_modes])
    np.testing.assert_array_equal(modes.deck_shapes.alpha[:, 8], raw_modes[8]["alpha"])
    assert modes.B_ref == 31.0 and modes.metadata["damping_ratio"] == 0.003
    # s is the length along the deck polyline: a little more than the 2696 m in x
    assert 2696.0 < modes.deck_shapes.s[-1] < 2697.0


def test_a_modes_file_may_give_one_damping_ratio_per_mode(iabse_raw, tmp_path):
    """``"damping_ratio"``: one ratio, or one per mode in the file's order (data/modes/README.md); a
    selection of modes keeps theirs, and the analysis uses them as if they were passed as ``damping``."""
    from flutterlab import FlutterDerivatives, multimode
    from flutterlab.errors import ModesDataError

    ratios = [0.003] * 12
    ratios[3], ratios[5] = 0.02, 0.01
    path = tmp_path / "per_mode.json"
    path.write_text(json.dumps(dict(iabse_raw, damping_ratio=ratios)))
    modes = Modes.from_json(path)
    assert modes.damping_ratio == ratios
    assert modes.select([1, 3, 5]).damping_ratio == [ratios[1], ratios[3], ratios[5]]
    fd = FlutterDerivatives.from_csv(ROOT / "data" / "derivatives" / "bb3_derivatives.csv")
    given = multimode(Modes.from_json(path, fd)).critical
    passed = multimode(Modes.from_json(_data_file("full_bridge_modes.json"), fd), damping=ratios).critical
    assert given.U == passed.U and given.mode == passed.mode
    for bad, message in ((ratios[:11], "damping_ratio has 11 values, one per mode needs 12"),
                         (ratios[:5] + ["x"] + ratios[6:], r"damping_ratio\[5\] must be a finite number, got text 'x'"),
                         (ratios[:5] + [-0.01] + ratios[6:], r"damping_ratio\[5\] = -0.01: a damping ratio cannot be negative"),
                         ([0.3] * 12, r"every ratio is above 0.2 .*almost surely percentages")):
        path.write_text(json.dumps(dict(iabse_raw, damping_ratio=bad)))
        with pytest.raises(ModesDataError, match=message):
            Modes.from_json(path)
    # one large ratio among them is the analysis' rule too (a Rayleigh fit overdamps the highest modes):
    # the file reads, and multimode takes it, as it takes the same list passed as damping
    high = ratios[:11] + [0.5]
    path.write_text(json.dumps(dict(iabse_raw, damping_ratio=high)))
    assert Modes.from_json(path).damping_ratio == high
    multimode(Modes.from_json(_data_file("full_bridge_modes.json"), fd), damping=high)


def test_iabse_generalized_masses_belong_to_the_shapes(iabse_raw):
    """For V and L modes M_j / int(h^2 + p^2) is the deck's mass per metre, 22740 kg/m of section_model.json."""
    modes = Modes.from_json(_data_file("full_bridge_modes.json"))
    deck = modes.deck_shapes
    for r, row in enumerate(modes.table.itertuples()):
        if row.dominant == "T":
            continue
        integral = np.trapezoid(deck.h[:, r] ** 2 + deck.p[:, r] ** 2, deck.s)
        assert row.generalized_mass / integral == pytest.approx(22740.0, rel=0.005)
    # the piecewise-linear rule does not reproduce them: the source lumped its masses at the nodes,
    # which is why "trapezoid" is the default for sampled modes (book/modes.md)
    W = station_gram(deck.s, deck.deck, "linear")
    highest_vertical = 11
    linear = deck.h[:, highest_vertical] @ W @ deck.h[:, highest_vertical]
    assert modes.generalized_mass[highest_vertical] / linear > 1.05 * 22740.0


def test_iabse_classification_agrees_with_mirrored_node_pairs(iabse_raw):
    """Independent check: the largest of |h|, |p|, B/2 |alpha|, and the sign pattern at nodes x, -x."""
    modes = Modes.from_json(_data_file("full_bridge_modes.json"))
    x = np.array([node["x"] for node in iabse_raw["deck_nodes"]])
    pairs = [(i, int(np.flatnonzero(x == -x[i])[0])) for i in range(len(x)) if x[i] > 0 and np.any(x == -x[i])]
    B = iabse_raw["B"]
    for row, entry in zip(modes.table.itertuples(), iabse_raw["modes"]):
        amplitudes = [np.abs(entry["h"]).max(), np.abs(entry["p"]).max(), B / 2 * np.abs(entry["alpha"]).max()]
        component = ("h", "p", "alpha")[int(np.argmax(amplitudes))]
        assert row.dominant == "VLT"[int(np.argmax(amplitudes))]
        f = np.asarray(entry[component])
        left, right = f[[j for _, j in pairs]], f[[i for i, _ in pairs]]
        expected = "S" if np.abs(left - right).sum() < np.abs(left + right).sum() else "A"
        assert row.symmetry == expected
    # what the data show by eye: lateral first, the lowest vertical mode antisymmetric, then torsion S and A
    assert modes.labels[:4] == ["L-S-1", "V-A-1", "V-S-1", "L-A-1"]
    assert modes.labels[8] == "T-S-1" and modes.labels[10] == "T-A-1"


def test_iabse_aero_terms_are_symmetric_for_a_symmetric_section_basis(section_basis):
    """With only H4 (a real, diagonal L-h coupling) the modal basis is the Gram matrix of h: symmetric."""
    modes = Modes.from_json(_data_file("full_bridge_modes.json"), DERIVS)
    basis = modes.aero_terms()[0].basis
    assert basis.shape == (18, 12, 12)
    H4 = basis[DERIVATIVE_NAMES.index("H4")]
    np.testing.assert_allclose(H4, H4.T, atol=1e-12 * np.abs(H4).max())
    deck = modes.deck_shapes
    gram = np.trapezoid(deck.h[:, :, None] * deck.h[:, None, :], deck.s, axis=0)
    np.testing.assert_allclose(H4, 0.5 * 31.0**2 * gram, rtol=1e-10, atol=1e-8 * np.abs(H4).max())


def _write(tmp_path, data) -> Path:
    path = tmp_path / "modes.json"
    path.write_text(json.dumps(data))
    return path


def test_from_json_errors_name_file_and_entry(tmp_path, iabse_raw):
    data = json.loads(json.dumps(iabse_raw))
    data["modes"][3]["h"] = data["modes"][3]["h"][:-1]
    with pytest.raises(FlutterlabError, match=r"modes\.json: modes\[3\]\.h has 70 values, deck_nodes has 71"):
        Modes.from_json(_write(tmp_path, data))
    data = json.loads(json.dumps(iabse_raw))
    data["modes"][5]["omega"] = -1.0
    with pytest.raises(FlutterlabError, match=r"modes\[5\]\.omega = -1.0 must be positive"):
        Modes.from_json(_write(tmp_path, data))
    data = json.loads(json.dumps(iabse_raw))
    del data["deck_nodes"][2]["z"]
    with pytest.raises(FlutterlabError, match=r"deck_nodes\[2\]: missing 'z'"):
        Modes.from_json(_write(tmp_path, data))
    data = json.loads(json.dumps(iabse_raw))
    data["modes"][0]["p"][4] = "x"
    with pytest.raises(FlutterlabError, match=r"modes\[0\]: p\[4\]"):
        Modes.from_json(_write(tmp_path, data))
    bad = tmp_path / "broken.json"
    bad.write_text("{not json")
    with pytest.raises(FlutterlabError, match="broken.json: not valid JSON"):
        Modes.from_json(bad)
    with pytest.raises(FlutterlabError, match="cannot read"):
        Modes.from_json(tmp_path / "absent.json")
    with pytest.raises(FlutterlabError, match=r"omega: missing 'alpha'"):
        Modes.section_from_json(_write(tmp_path, {"B": 1.0, "mass": {"h": 1, "alpha": 1}, "omega": {"h": 1}}))


# ----------------------------------------------------------------------------- FE projection


class FakeAssembly:
    """A straight deck of n_nodes nodes along x, ends pinned: the interface of flutterlab.fem's assembly."""

    def __init__(self, n_nodes=6, length=50.0, B=12.0, seed=0):
        rng = np.random.default_rng(seed)
        self.n_nodes, self.B = n_nodes, B
        self.x = np.linspace(0.0, length, n_nodes)
        self.n_full = 6 * n_nodes
        # the reduced DOFs: all but ux, uy, uz of the two end nodes
        fixed = [0, 1, 2, 6 * (n_nodes - 1), 6 * (n_nodes - 1) + 1, 6 * (n_nodes - 1) + 2]
        self.free = np.setdiff1d(np.arange(self.n_full), fixed)
        n = self.free.size
        self.bases = {
            kind: [sp.random(n, n, density=0.2, random_state=seed + k + i, format="csr")
                   + 1j * sp.random(n, n, density=0.2, random_state=seed + 50 + k + i, format="csr")
                   for i in range(18)]
            for k, kind in enumerate(("consistent", "lumped"))
        }
        self.calls = {"consistent": 0, "lumped": 0}
        self.rng = rng

    def aero_terms(self, kind):
        from flutterlab.aero import AeroTerm

        self.calls[kind] += 1
        return [AeroTerm(DERIVS, self.B, self.bases[kind])]

    def deck_stations(self):
        return pd.DataFrame({"node": np.arange(self.n_nodes), "x": self.x, "y": 0.0, "z": 0.0,
                             "s": self.x, "deck": 0})

    def deck_section_matrix(self, node):
        return nodal_section_matrix((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))

    def expand(self, shapes):
        full = np.zeros((self.n_full, shapes.shape[1]))
        full[self.free] = shapes
        return full

    def dof_index(self, node, dof):
        assert dof == "ux"
        return 6 * int(node)


def test_from_assembly_projects_once_per_kind_and_matches_dense():
    asm = FakeAssembly()
    n = asm.free.size
    phi = asm.rng.normal(size=(n, 4))
    modes = Modes.from_assembly(asm, [1.0, 2.0, 3.0, 4.0], phi)
    assert modes.B_ref == asm.B
    np.testing.assert_array_equal(modes.generalized_mass, np.ones(4))
    for kind in ("consistent", "lumped"):
        basis = modes.aero_terms(kind)[0].basis
        dense = np.stack([phi.T @ A.toarray() @ phi for A in asm.bases[kind]])
        np.testing.assert_allclose(basis, dense, rtol=1e-12, atol=1e-12 * np.abs(dense).max())
    modes.aero_terms("consistent")
    modes.select([1, 3]).aero_terms("consistent")
    assert asm.calls == {"consistent": 1, "lumped": 1}


def test_from_assembly_deck_shapes_follow_the_sign_convention():
    """A shape with uz = +1 everywhere is h = -1 (h is down); ux-rotation +1 is alpha = +1 for wind +y."""
    asm = FakeAssembly()
    full = np.zeros((asm.n_full, 2))
    full[2::6, 0] = np.sin(np.pi * asm.x / asm.x[-1])  # uz up, vanishing at the pinned ends
    full[3::6, 1] = np.sin(2 * np.pi * asm.x / asm.x[-1])  # rx
    phi = full[asm.free]
    modes = Modes.from_assembly(asm, [1.0, 2.0], phi)
    np.testing.assert_allclose(modes.deck_shapes.h[:, 0], -np.sin(np.pi * asm.x / asm.x[-1]), atol=1e-15)
    S = nodal_section_matrix((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    np.testing.assert_allclose(modes.deck_shapes.alpha[:, 1], S[2, 3] * full[3::6, 1], atol=1e-15)
    assert modes.labels == ["V-S-1", "T-A-1"]


# ----------------------------------------------------------------------------- plot


def test_plot_returns_a_figure_with_three_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = _sine_modes(np.linspace(0, 100, 21), 100.0)
    fig = modes.plot(["V-S-1", "T-A-1"])
    assert isinstance(fig, matplotlib.figure.Figure)
    assert len(fig.axes) == 3
    assert [line.get_label() for line in fig.axes[0].get_lines() if not line.get_label().startswith("_")] == [
        "V-S-1", "T-A-1"]
    plt.close(fig)
    section = Modes.section(10.0, 1.0, 1.0, omega_h=1.0, omega_alpha=2.0)
    fig = section.plot()
    assert len(fig.axes) == 1 and len(fig.axes[0].patches) == 6  # 2 modes x (h, p, alpha)
    plt.close(fig)


# ----------------------------------------------------------------------------- with flutterlab.fem


def _simply_supported_deck(n_elements=30, L=300.0, B=20.0):
    from flutterlab import Deck, Model, Section

    section = dict(E=2.1e11, G=8.1e10, area=1.0, I_vertical=2.0, I_lateral=30.0, J=4.0,
                   mass=1.5e4, mass_inertia=8e5)
    model = Model()
    deck = Deck(B, DERIVS, wind=(0.0, 1.0, 0.0))
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, L, n_elements + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, Section(**section), deck=deck)
    model.fix(nodes[0], "ux uy uz rx")
    model.fix(nodes[-1], "uy uz rx")
    return model, section, L


def test_modal_of_a_simply_supported_deck_is_classified_like_the_closed_form():
    """Labels against the closed-form spectrum: (n pi/L)^2 sqrt(EI/m) in bending, (n pi/L) sqrt(GJ/I_m) in torsion."""
    from flutterlab import modal

    model, p, L = _simply_supported_deck()
    modes = modal(model, 8)
    analytic = []
    for n in range(1, 6):
        sym = "S" if n % 2 else "A"
        analytic.append(((n * np.pi / L) ** 2 * np.sqrt(p["E"] * p["I_vertical"] / p["mass"]), "V", sym))
        analytic.append(((n * np.pi / L) ** 2 * np.sqrt(p["E"] * p["I_lateral"] / p["mass"]), "L", sym))
        analytic.append((n * np.pi / L * np.sqrt(p["G"] * p["J"] / p["mass_inertia"]), "T", sym))
    analytic.sort()
    counts, expected = {}, []
    for _, kind, sym in analytic[:8]:
        counts[kind, sym] = counts.get((kind, sym), 0) + 1
        expected.append(f"{kind}-{sym}-{counts[kind, sym]}")
    assert modes.labels == expected
    np.testing.assert_allclose(modes.omega, [w for w, _, _ in analytic[:8]], rtol=0.01)


def test_fe_lumped_projection_equals_the_trapezoid_on_its_own_deck_shapes():
    """Lumped FE forces (half of each strip to each node) projected on the modes are the trapezoidal
    strip integral of the deck shapes: FE assembly + conventions and Modes' quadrature agree."""
    from flutterlab import modal

    model, _, _ = _simply_supported_deck(n_elements=12)
    modes = modal(model, 6)
    deck = modes.deck_shapes
    external = Modes.from_deck_samples(modes.omega, modes.generalized_mass, deck.s, deck.h, deck.p, deck.alpha,
                                       B=20.0, derivatives=DERIVS)
    fe = modes.aero_terms("lumped")[0].basis
    np.testing.assert_allclose(external.aero_terms("lumped")[0].basis, fe, atol=1e-12 * np.abs(fe).max())
    assert modes.B_ref == 20.0


def test_a_model_without_deck_has_modes_but_no_aerodynamics():
    from flutterlab import Model, Section, modal

    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, 10.0, 6)]
    section = Section(E=2e11, G=8e10, area=0.01, I_vertical=1e-4, I_lateral=2e-4, J=1e-4, mass=80.0,
                      mass_inertia=1.0)
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, section)
    model.fix(nodes[0])
    assert modal(model, 3).labels == ["mode-1", "mode-2", "mode-3"]
    asm = assemble(model)
    from flutterlab.fem import natural_modes

    omega, shapes = natural_modes(asm, 3)
    modes = Modes.from_assembly(asm, omega, shapes)
    assert modes.B_ref is None and modes.aero_terms() == []


def test_a_cantilever_has_no_symmetric_or_antisymmetric_modes():
    """Mirror-image stations do not make a structure symmetric: a cantilever's modes are
    labelled V-1, T-1, V-2 ... as in the paper's Table 1, without S or A."""
    from pathlib import Path

    from flutterlab import Model, modal

    model = read_model(Path(__file__).resolve().parents[1] / "data/models/cantilever_airfoil.json")
    labels = modal(model, 8).labels
    assert labels == ["V-1", "T-1", "V-2", "T-2", "L-1", "T-3", "V-3", "T-4"]


def test_relabel_keeps_the_modes_and_changes_the_names():
    model = read_model(Path(__file__).resolve().parents[1] / "data" / "models" / "three_span_cable_stayed.json")
    modes = modal(model, 4)
    table = pd.DataFrame({"label": ["a", "b", "c", "d"], "symmetry": ["S", "", "A", "S"]})
    renamed = modes.relabel(table)
    assert renamed.labels == ["a", "b", "c", "d"]
    assert list(renamed.table["symmetry"]) == ["S", "", "A", "S"]
    np.testing.assert_array_equal(renamed.omega, modes.omega)
    np.testing.assert_allclose(renamed.select(["c"]).aero_terms()[0].basis, modes.select([2]).aero_terms()[0].basis)
    with pytest.raises(FlutterlabError, match="twice"):
        modes.relabel(pd.DataFrame({"label": ["a", "a", "c", "d"]}))
    with pytest.raises(ModeSelectionError, match="rows"):
        modes.relabel(pd.DataFrame({"label": ["a"]}))
