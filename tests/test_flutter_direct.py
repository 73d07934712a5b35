"""Direct (full-order) and multi-mode analysis of the cantilevered thin airfoil.

Reference: Vu et al. (the paper), section 4.1.1, Table 2 (multi-mode, 'Present') and
Table 3 (direct), after Ge and Tanaka (2000).  The model is data/models/cantilever_airfoil.json
(eight space beams; the properties that reproduce the paper's Table 1, see
data/models/build_cantilever_airfoil.py: vertical EI = 2.1e12 N m^2, lateral EI = 1.8e14,
GJ = 4.1e11, m = 2e4 kg/m, I_m = 5.44e6 kg m^2/m), Theodorsen derivatives, rho = 1.25,
zero structural damping.
"""

from pathlib import Path

import numpy as np
import pytest

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import AnalysisInputError, ModelError
from flutterlab.fem import Deck, modal, Model, read_model, Section
from flutterlab.flutter import direct, multimode
from flutterlab.flutter.direct import ACCURACY, rayleigh_coefficients, rayleigh_modal_ratios

from shipped import THREE_SPAN, turned_in_plan

MODEL = Path(__file__).resolve().parents[1] / "data" / "models" / "cantilever_airfoil.json"
#: Table 2, 'Present' columns: modes combined -> (U_f m/s, omega_f rad/s).
TABLE_2 = {2: (98.74, 1.708), 3: (98.74, 1.708), 4: (98.93, 1.706), 7: (99.12, 1.705)}
#: Table 3, 'Present, Direct'.
TABLE_3_DIRECT = (99.12, 1.705)

E, G = 2.1e11, 8.1e10
SECTION = Section(E=E, G=G, area=1.0, I_vertical=2.1e12 / E, I_lateral=1.8e14 / E, J=4.1e11 / G,
                  mass=2.0e4, mass_inertia=5.44e6)


def cantilever(n_elements=8, axis=(1.0, 0.0, 0.0), wind=(0.0, 1.0, 0.0), derivatives=None):
    """The airfoil of the paper along ``axis``, clamped at the origin, wind ``wind``."""
    deck = Deck(40.0, derivatives or FlutterDerivatives.theodorsen(), wind=wind, name="airfoil")
    model = Model()
    axis = np.asarray(axis, dtype=float)
    nodes = [model.add_node(*(s * axis)) for s in np.linspace(0.0, 200.0, n_elements + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, up=(0.0, 0.0, 1.0), deck=deck)
    model.fix(nodes[0], "all")
    return model


@pytest.fixture(scope="module")
def model():
    return read_model(MODEL)


@pytest.fixture(scope="module")
def direct_result(model):
    return direct(model)


@pytest.fixture(scope="module")
def modes(model):
    return modal(model, 48)  # every mode of the 48-DOF model


#: The paper locates each onset by linear interpolation between the two points of its K grid around
#: the sign change (its step 4), on a grid it does not publish; we refine the onset to 1e-10 in K.
#: Assumed: its grid is no coarser than PAPER_GRID_STEP in K.
PAPER_GRID_STEP = 0.1


def _interpolation_effect(modes, use):
    """``(dU, domega)`` (relative, positive): how far the paper's step 4 on a uniform grid of
    PAPER_GRID_STEP moves this analysis' onset from the refined one -- the tolerance, computed."""
    K = np.arange(PAPER_GRID_STEP, 3.0 + 1e-12, PAPER_GRID_STEP)
    result = multimode(modes, use=use, K=K)
    onset = result.onsets[result.onsets["kind"] == "onset"].sort_values("U").iloc[0]
    return abs(onset["U_interp"] / onset["U"] - 1), abs(onset["omega_interp"] / onset["omega"] - 1)


def _printed(value, decimals):
    """Half a unit of the last digit printed, relative."""
    return 0.5 * 10.0 ** -decimals / abs(value)


def test_direct_reproduces_table_3(direct_result, modes):
    c = direct_result.critical
    dU, domega = _interpolation_effect(modes, None)
    assert c.U == pytest.approx(TABLE_3_DIRECT[0], rel=dU + _printed(TABLE_3_DIRECT[0], 2))
    assert c.omega == pytest.approx(TABLE_3_DIRECT[1], rel=domega + _printed(TABLE_3_DIRECT[1], 3))
    assert c.mode == modes.labels[1]  # the branch of mode 2 (T-1 in Table 1) goes unstable


@pytest.mark.parametrize("n", [2, 4, 7])
def test_multimode_reproduces_table_2(modes, n):
    c = multimode(modes, use=list(range(n))).critical
    dU, domega = _interpolation_effect(modes, list(range(n)))
    assert c.U == pytest.approx(TABLE_2[n][0], rel=dU + _printed(TABLE_2[n][0], 2))
    assert c.omega == pytest.approx(TABLE_2[n][1], rel=domega + _printed(TABLE_2[n][1], 3))


def test_table_2s_three_mode_row_is_its_two_mode_onset(modes):
    """The paper's 3-mode onset equals its 2-mode one to the printed digit, though V-2 moves the
    refined onset by +0.26 %: the explanation, tested -- V-2's effect is absent from the paper's
    value, which is our 2-mode onset within the interpolation's tolerance, and our 3-mode onset
    differs from it by more than that."""
    two = multimode(modes, use=[0, 1]).critical
    three = multimode(modes, use=[0, 1, 2]).critical
    dU, domega = _interpolation_effect(modes, [0, 1])
    assert two.U == pytest.approx(TABLE_2[3][0], rel=dU + _printed(TABLE_2[3][0], 2))
    assert two.omega == pytest.approx(TABLE_2[3][1], rel=domega + _printed(TABLE_2[3][1], 3))
    assert three.U / two.U - 1 > dU


def test_direct_equals_multimode_with_all_modes(modes, direct_result):
    full = multimode(modes).critical
    c = direct_result.critical
    assert full.U == pytest.approx(c.U, rel=1e-7)
    assert full.omega == pytest.approx(c.omega, rel=1e-7)
    assert full.K == pytest.approx(c.K, abs=1e-8)


def test_flutter_speed_converges_with_the_number_of_modes(modes, direct_result):
    U_all = direct_result.critical.U
    errors = [abs(multimode(modes, use=list(range(n))).critical.U - U_all) for n in (2, 3, 4, 7, 12)]
    assert all(a > b for a, b in zip(errors, errors[1:]))
    assert errors[-1] < 1e-5 * U_all


def test_two_mode_participation_is_vertical_and_torsional(modes):
    p = multimode(modes, use=[0, 1]).participation
    assert (p["amplitude"] > 0.05).all()


def test_participation_of_the_direct_critical_vector(direct_result, modes):
    p = direct_result.participation.sort_values("amplitude", ascending=False)
    # the first vertical and the first torsional mode (Table 1: modes 1 and 2) carry the flutter
    assert set(p["label"].iloc[:2]) == set(modes.labels[:2])
    assert p["energy_share"].iloc[:2].sum() > 0.99


@pytest.mark.parametrize("axis, wind", [
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # wind from the other side
    ((0.0, 1.0, 0.0), (1.0, 0.0, 0.0)),  # built along y
    ((0.0, 1.0, 0.0), (-1.0, 0.0, 0.0)),
    ((0.0, -1.0, 0.0), (1.0, 0.0, 0.0)),  # along -y
])
def test_orientation_and_wind_side_do_not_change_the_flutter_speed(direct_result, axis, wind):
    c = direct(cantilever(8, axis, wind)).critical
    assert c.U == pytest.approx(direct_result.critical.U, rel=1e-8)
    assert c.omega == pytest.approx(direct_result.critical.omega, rel=1e-8)


def test_consistent_and_lumped_converge_together_with_mesh_refinement():
    U = {"consistent": [], "lumped": []}
    for n in (4, 8, 16, 32):
        m = modal(cantilever(n), 6)
        for kind in U:
            U[kind].append(multimode(m, aero=kind).critical.U)
    gaps = np.abs(np.subtract(U["consistent"], U["lumped"]))
    # the lumped formulation's error is second order in the element length: gap / 4 per halving
    np.testing.assert_allclose(gaps[:-1] / gaps[1:], 4.0, rtol=0.05)
    # Richardson-extrapolated limits of the two formulations agree
    limit = {kind: u[-1] + (u[-1] - u[-2]) / 3 for kind, u in U.items()}
    assert limit["consistent"] == pytest.approx(limit["lumped"], rel=1e-5)
    assert gaps[-1] < 1e-3 * U["consistent"][-1]


def test_direct_lumped_is_close_to_consistent(model, direct_result):
    lumped = direct(model, aero="lumped").critical
    assert lumped.U == pytest.approx(direct_result.critical.U, rel=1e-2)
    assert lumped.U != direct_result.critical.U


def test_rayleigh_damping_gives_the_two_fitted_ratios(model, modes):
    omega = modes.omega
    result = direct(model, rho=0.0, damping=0.01, K=[0.5, 1.0], n_modes_for_damping=2)
    b = result.branches[result.branches["K"] == 1.0].set_index("mode").loc[modes.labels[:2]]
    np.testing.assert_allclose(b["damping_ratio"].iloc[:2], 0.01, rtol=1e-6)
    np.testing.assert_allclose(b["omega"].iloc[:2], omega[:2] * np.sqrt(1 - 0.01**2), rtol=1e-6)
    a0, a1 = rayleigh_coefficients([(1.0, 0.02), (3.0, 0.02)])
    assert a0 / 2 + a1 / 2 == pytest.approx(0.02) and a0 / 6 + 3 * a1 / 2 == pytest.approx(0.02)
    # pairs given explicitly: the same as the ratio fitted at modes 1 and 2
    pairs = direct(model, rho=0.0, damping=((omega[0], 0.01), (omega[1], 0.01)), K=[0.5, 1.0])
    np.testing.assert_allclose(pairs.branches["damping_ratio"], result.branches["damping_ratio"], rtol=1e-8)


def test_direct_with_rayleigh_damping_equals_multimode_with_its_modal_ratios(model, modes):
    a0, a1 = rayleigh_coefficients([(modes.omega[0], 0.005), (modes.omega[1], 0.005)])
    xi = a0 / (2 * modes.omega) + a1 * modes.omega / 2
    d = direct(model, damping=0.005).critical
    m = multimode(modes, damping=xi).critical
    assert d.U == pytest.approx(m.U, rel=1e-7)
    # what a modal analysis of the model's modes (its buffeting) is damped by: these ratios, of a selection too
    np.testing.assert_allclose(rayleigh_modal_ratios(0.005, modes), xi, rtol=1e-12)
    np.testing.assert_allclose(rayleigh_modal_ratios(0.005, modes, omega=modes.omega[2:4]), xi[2:4], rtol=1e-12)
    np.testing.assert_allclose(rayleigh_modal_ratios(((modes.omega[0], 0.005), (modes.omega[1], 0.005)), modes), xi,
                               rtol=1e-12)


def test_direct_bad_input(model):
    undecked = Model()
    a, b = undecked.add_node(0, 0, 0), undecked.add_node(25, 0, 0)
    undecked.add_beam(a, b, SECTION)
    undecked.fix(a, "all")
    with pytest.raises(ModelError, match="no deck"):
        direct(undecked)
    with pytest.raises(AnalysisInputError, match="air density"):
        direct(model, rho=-1.25)
    with pytest.raises(AnalysisInputError, match="damping"):
        direct(model, damping=-0.01)
    with pytest.raises(AnalysisInputError, match="positive"):
        direct(model, K=[0.0, 1.0])
    with pytest.raises(AnalysisInputError, match="two pairs"):
        direct(model, damping=[0.01, 0.02])
    with pytest.raises(AnalysisInputError, match="n_modes_for_damping"):
        direct(model, damping=0.01, n_modes_for_damping=1)
    with pytest.raises(AnalysisInputError, match="negative"):
        rayleigh_coefficients([(1.0, 0.05), (10.0, 0.001)])


STOREBAELT = Path(__file__).resolve().parents[1] / "data" / "derivatives" / "storebaelt_derivatives.csv"


def _sorted_roots(result):
    """(K, sigma, omega) of every branch, in an order that does not depend on branch numbering."""
    b = result.branches.sort_values(["K", "omega"])
    return b[["K", "sigma", "omega"]].to_numpy()


@pytest.mark.parametrize("axis, wind", [
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # wind from the other side
    ((0.0, 1.0, 0.0), (-1.0, 0.0, 0.0)),  # rotated in plan by 90 degrees
    ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),  # built the other way along x
])
def test_invariance_holds_with_all_18_measured_derivatives(axis, wind):
    """Theodorsen's derivatives leave the lateral and cross terms zero; measured ones do not.

    With the Storebaelt set (all 18 measured, IABSE TG3.1) every eigenvalue at every K must
    be the same for the bridge rotated in plan, built the other way, or with the wind from
    the other side: a sign error in any P, H5, H6, A5 or A6 term would break it.
    """
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    K = np.linspace(0.3, 1.2, 7)
    reference = multimode(modal(cantilever(8, derivatives=fd), 6), rho=1.25, K=K)
    turned = multimode(modal(cantilever(8, axis, wind, derivatives=fd), 6), rho=1.25, K=K)
    # ARPACK's mode shapes are accurate to about 1e-8, which bounds the agreement (measured:
    # at most 7e-9 rad/s); zeroing the lateral and cross terms moves roots by about 0.15 rad/s
    np.testing.assert_allclose(_sorted_roots(turned), _sorted_roots(reference), rtol=0, atol=1e-7)
    # ... and the lateral and cross derivatives do act: without them the roots move
    zero_lateral = FlutterDerivatives.from_frame(
        fd.at(np.geomspace(*fd.K_range, 12)).assign(**{n: 0.0 for n in ("P1", "P2", "P3", "P4", "P5", "P6",
                                                                        "H5", "H6", "A5", "A6")})
        .rename_axis("K").reset_index())
    without = multimode(modal(cantilever(8, derivatives=zero_lateral), 6), rho=1.25, K=K)
    assert np.max(np.abs(_sorted_roots(without)[:, 1:] - _sorted_roots(reference)[:, 1:])) > 1e-2


def test_direct_invariance_with_all_18_measured_derivatives():
    """The same without modal truncation: the full-order roots agree to round-off."""
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    K = np.linspace(0.3, 1.2, 5)
    reference = _sorted_roots(direct(cantilever(8, derivatives=fd), rho=1.25, K=K))
    for axis, wind in (((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)), ((0.0, -1.0, 0.0), (1.0, 0.0, 0.0))):
        turned = _sorted_roots(direct(cantilever(8, axis, wind, derivatives=fd), rho=1.25, K=K))
        # to the accuracy direct promises for each root, ACCURACY |lambda|, so two solves may
        # differ by twice that (a 1e-9 test on the damping alone passed or failed with the BLAS
        # kernel: issue 19)
        np.testing.assert_array_equal(turned[:, 0], reference[:, 0])
        magnitude = np.hypot(reference[:, 1], reference[:, 2])
        assert np.all(np.abs(turned[:, 1:] - reference[:, 1:]) <= 2 * ACCURACY * magnitude[:, None])


def test_a_cable_stayed_bridge_turned_in_plan_has_the_same_roots(tmp_path):
    """The three-span bridge laid along y (its supports, element references and wind turned with it):
    the same natural frequencies and multi-mode roots, through the stays' geometric stiffness, the pylons
    and the supports' global DOFs, which the cantilever's invariance tests do not have."""
    K = np.geomspace(0.4, 1.2, 5)
    modes = [modal(read_model(path), 12) for path in (THREE_SPAN, turned_in_plan(THREE_SPAN, tmp_path))]
    np.testing.assert_allclose(modes[1].omega, modes[0].omega, rtol=1e-10)
    assert list(modes[1].labels) == list(modes[0].labels)
    roots = [_sorted_roots(multimode(m, rho=1.25, K=K)) for m in modes]
    np.testing.assert_allclose(roots[1], roots[0], rtol=0, atol=1e-7)  # ARPACK's shapes, as above


# --- issue 9: which roots are branches, and round-off crossings ----------------------------------------

def _rayleigh_modal_ratios(modes, damping):
    if damping == 0:
        return 0.0
    a0, a1 = rayleigh_coefficients([(modes.omega[0], damping), (modes.omega[1], damping)])
    return a0 / (2 * modes.omega) + a1 * modes.omega / 2


#: a fixed grid around the torsional branch's onset (K about 0.69), coarse enough to keep the test fast
ONSET_GRID = np.geomspace(0.55, 0.85, 5)


@pytest.mark.parametrize("n_elements, damping", [(n, d) for n in (8, 50) for d in (0.0, 0.005, 0.02)]
                         + [(400, 0.005)])
def test_branches_continue_the_natural_modes_whatever_the_mesh_and_damping(n_elements, damping):
    """Issue 9: with damping 0.005 on 50 elements direct followed overdamped real roots of the
    stiffness-damped axial modes (sigma about -306, omega about 0.005 rad/s) and found no flutter.

    Reference: the multi-mode analysis on the first 12 modes with the same Rayleigh ratios (the
    modal truncation error is below 1e-5 here, see test_flutter_speed_converges_...)."""
    model = cantilever(n_elements)
    result = direct(model, damping=damping, K=ONSET_GRID)
    modes = modal(model, 12)
    reference = multimode(modes, damping=_rayleigh_modal_ratios(modes, damping), K=ONSET_GRID).critical
    c = result.critical
    assert c is not None, result.message
    assert c.mode == modes.labels[1]  # T-1
    assert c.U == pytest.approx(reference.U, rel=2e-5)
    assert c.omega == pytest.approx(reference.omega, rel=2e-5)
    # every followed branch oscillates: its still-air frequency is a natural one
    still_air = result.branches[result.branches["K"] == ONSET_GRID[-1]]
    assert (still_air["omega"] > 0.5 * modes.omega[0]).all()


def test_a_neutral_branch_makes_no_crossing_from_round_off():
    """Issue 9: on 100 elements (600 DOFs) the lateral branches have no aerodynamic damping
    (Theodorsen: no drag derivatives); their damping ratio sat at round-off (about 1e-8 with
    the dense solver), flipped sign, and was refined as a crossing for minutes.  A crossing is
    real only when sigma changes sign by more than the solve's own error."""
    model = cantilever(100)
    result = direct(model, K=np.geomspace(0.6, 1.2, 4))
    lateral = result.branches[result.branches["mode"].str.startswith("L")]
    assert len(lateral) > 0
    np.testing.assert_array_equal(lateral["sigma"], 0.0)
    assert set(result.onsets["mode"]) == {"T-1"}


def test_refinement_never_re_solves_the_whole_eigenproblem(monkeypatch):
    """Brent's trials continue the one eigenpair (Newton); only the grid is fully solved."""
    import flutterlab.flutter.direct  # noqa: F401
    import sys

    problem_class = sys.modules["flutterlab.flutter.direct"].DirectProblem
    solved = []
    original = problem_class.solve
    monkeypatch.setattr(problem_class, "solve", lambda self, K, anchors=None: solved.extend(K) or original(self, K, anchors))
    grid = np.geomspace(0.4, 2.0, 9)
    result = direct(cantilever(8), K=grid)
    assert len(result.onsets) >= 1
    np.testing.assert_array_equal(np.sort(solved), grid)


def test_sparse_and_dense_solvers_agree():
    model = cantilever(30)
    grid = np.geomspace(0.3, 2.0, 12)
    dense = direct(model, damping=0.005, K=grid, solver="dense")
    sparse = direct(model, damping=0.005, K=grid, solver="sparse")
    assert sparse.critical.U == pytest.approx(dense.critical.U, rel=1e-8)
    assert sparse.critical.omega == pytest.approx(dense.critical.omega, rel=1e-8)
    columns = ["branch", "mode", "kind"]
    assert sparse.onsets[columns].equals(dense.onsets[columns])
    np.testing.assert_allclose(sparse.onsets["U"], dense.onsets["U"], rtol=1e-8)


def test_solver_choice_is_checked(model):
    with pytest.raises(AnalysisInputError, match="solver"):
        direct(model, solver="arpack")
    with pytest.raises(AnalysisInputError, match="dense"):
        direct(model, solver="sparse", n_branches=None)


def test_the_three_span_direct_onset_is_its_30_mode_analysis_at_reduced_damping():
    """Notebook 03 sweeps the damping with 30 modes in place of the (slower) direct analysis.

    The proxy must hold away from the 0.3 % at which the notebook checks it: at 0.15 %, on a
    few K around state 1, the direct onset and the 30-mode one with the same Rayleigh
    ratios agree to 1e-5, and the onset is lower than at 0.3 % (50.58 m/s in the notebook).
    """
    model = read_model(MODEL.parent / "three_span_cable_stayed.json")
    modes = modal(model, 30)
    xi, K = 0.0015, np.geomspace(0.85, 1.2, 5)
    d = direct(model, rho=1.25, damping=xi, K=K, n_modes_for_damping=2).critical
    a0, a1 = rayleigh_coefficients([(modes.omega[0], xi), (modes.omega[1], xi)])
    proxy = multimode(modes, rho=1.25, damping=a0 / (2 * modes.omega) + a1 * modes.omega / 2, K=K).critical
    assert d.mode == proxy.mode
    assert d.U == pytest.approx(proxy.U, rel=1e-5) and d.omega == pytest.approx(proxy.omega, rel=1e-5)
    assert d.U < 50.0


@pytest.mark.parametrize("n_K", [1, 2, 3, 7, 8, 9, 16, 17, 41, 44, 48, 49, 100])
def test_the_sweep_is_cut_into_even_blocks_of_at_most_block_k(model, n_K):
    """The blocks (the tasks of a cluster, the same serially) cover the grid in order, hold at most
    BLOCK_K each, are as few as that allows, and differ in size by one K at most: no round of a
    cluster waits for one worker's full block while the others solve a block of one K.  A re-solve
    of 3 K is two blocks (above PROJECTED_DOF), so that two workers share it.  Below PROJECTED_DOF
    (continuing) at most CONTINUATION_BLOCK_K each, as few as that allows but two from
    CONTINUATION_SPLIT_K + 1 K (a pool of two workers gets one each), and never more than 16 K per
    block made (each block's first K is an Arnoldi search)."""
    from flutterlab.flutter.direct import (BLOCK_K, CONTINUATION_BLOCK_K, CONTINUATION_SPLIT_K, MIN_BLOCKS,
                                           direct_problem)

    problem, _ = direct_problem(model, solver="sparse", n_branches=2)
    K = np.geomspace(0.1, 2.0, n_K)
    for continuing, size in ((False, BLOCK_K), (True, CONTINUATION_BLOCK_K)):
        problem.continuing = continuing
        blocks = problem.blocks(K)
        np.testing.assert_array_equal(np.concatenate(blocks), K)
        sizes = [len(b) for b in blocks]
        fewest = -(-n_K // size)
        if continuing:
            fewest = max(fewest, 2 if n_K > CONTINUATION_SPLIT_K else 1)
            assert len(blocks) <= -(-n_K // 16) and (len(blocks) >= 2) == (n_K > 16)
        else:
            fewest = max(fewest, min(n_K, MIN_BLOCKS))
        assert max(sizes) <= size and len(blocks) == fewest
        assert max(sizes) - min(sizes) <= 1


@pytest.mark.filterwarnings("ignore:air density")
@pytest.mark.filterwarnings("ignore:direct. mass ratio")
@pytest.mark.filterwarnings("ignore:direct. inertia ratio")
def test_a_double_natural_frequency_keeps_both_its_branches():
    """The three-span bridge has two pairs of modes of one frequency each (T-S-2 and T-A-2,
    T-S-5 and T-A-4, 1e-12 apart).  In thin air nothing parts them, and the Arnoldi search, from
    one start vector, found one root of each pair: the other branch took the mirror root
    -2.44i of V-S-1 and a root of 20.9 rad/s.  Reference: the dense solver (every root of the
    companion problem); a missed root is off by its whole size, the dense roots are accurate to
    about 5e-9 here."""
    model = read_model(MODEL.parent / "three_span_cable_stayed.json")
    omega = modal(model, 30).omega
    assert np.min(np.diff(np.sort(omega)) / omega[1:]) < 1e-9  # the double frequencies
    K = np.geomspace(1.0, 1.2, 3)
    results = [direct(model, rho=1e-3, damping=0.005, K=K, solver=solver) for solver in ("dense", "sparse")]
    roots = [r.branches.sort_values(["K", "omega"]) for r in results]
    assert (roots[1]["omega"] > 0).all()
    np.testing.assert_allclose(roots[1]["omega"], roots[0]["omega"], rtol=1e-7)
    np.testing.assert_allclose(roots[1]["sigma"], roots[0]["sigma"], rtol=1e-7, atol=1e-7 * omega.max())
    assert roots[1]["mode"].tolist() == roots[0]["mode"].tolist()


def test_a_poor_prediction_is_not_taken_for_a_missed_root(monkeypatch):
    """The other side of _recover_missed: a branch whose chosen root correlates below MISSED_MAC with
    its prediction gets a search of its own, and when that search finds only another branch's root
    with the same vector (a poor prediction, not a missed double root), the assignment's choice
    stands.  Made by giving branch b the prediction of branch a: b's own search lands on a's root."""
    import sys

    from flutterlab.flutter.direct import direct_problem

    arnoldi_module = sys.modules["flutterlab.flutter.arnoldi"]
    problem = direct_problem(read_model(MODEL.parent / "three_span_cable_stayed.json"), damping=0.005,
                             solver="sparse")[0]
    k = 1.0
    lam_p, y_p = problem.predictor.predict(np.array([k]))
    shapes = problem.predictor.shapes_of(y_p)[0]
    lam, X, _ = problem.arnoldi.solve(k, lam_p[0], shapes)
    unit = shapes / np.linalg.norm(shapes, axis=0)
    correlation = np.abs(unit.conj().T @ X) ** 2  # [prediction, root]
    assert np.all(np.diag(correlation) >= arnoldi_module.MISSED_MAC)  # nothing missed as solved
    a, b = next((a, b) for a in range(len(lam)) for b in range(len(lam))
                if a != b and correlation[a, b] < arnoldi_module.MISSED_MAC)
    lam_p_b, shapes_b = lam_p[0].copy(), shapes.copy()
    lam_p_b[b], shapes_b[:, b] = lam_p_b[a], shapes_b[:, a]
    searches = []
    original = arnoldi_module.shift_invert

    def spy(pencil, K, shift, count, v0=None):
        found = original(pencil, K, shift, count, v0)
        searches.append(found)
        return found

    monkeypatch.setattr(arnoldi_module, "shift_invert", spy)
    lam_out, X_out = problem.arnoldi._recover_missed(k, lam_p_b, shapes_b, lam, X)
    assert len(searches) == 1  # branch b's own search, and no other
    own = searches[0]
    assert np.min(np.abs(own.lam - lam[a])) <= 1e-7 * abs(lam[a])  # it found a's root
    np.testing.assert_array_equal(lam_out, lam)
    np.testing.assert_array_equal(X_out, X)
