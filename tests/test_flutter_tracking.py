"""Branch tracking: branches keep their identity where their frequencies cross.

The case is built to cross: two *uncoupled* section DOFs (no H2, H3, A1, A4), with an
aerodynamic mass on h that grows with K (H4 = -c K), so the vertical frequency
rises through the torsional one at K = 1; the torsional branch alone has
aerodynamic damping that changes sign (A2 = a (K0 - K)) at K0 = 0.9.  The exact
answer is in closed form: lambda_alpha = i omega_alpha / sqrt(1 + 8 i rho A2 / I) (B = 2),
zero real part exactly at K0 with omega = omega_alpha, U = B omega_alpha / K0.
"""

import numpy as np
import pytest
import scipy.linalg as la

from flutterlab.conventions import DERIVATIVE_NAMES
from flutterlab.flutter import multimode
from flutterlab.flutter.eigen import solve_companion
from flutterlab.flutter.tracking import mac_matrix
from flutterlab.modes import Modes

INDEX = {name: i for i, name in enumerate(DERIVATIVE_NAMES)}
OMEGA_H, OMEGA_ALPHA, K0 = 1.0, 1.2, 0.9
H4_SLOPE = (1 / 1.44 - 1) / 2  # 1 + 2 H4 = (omega_h / omega_alpha)^2 at K = 1: frequencies cross


class Designed:
    """Duck-typed flutter derivatives: H1, H4 on h, A2 on alpha only (uncoupled)."""

    K_range = (0.0, np.inf)
    extrapolate = "raise"

    def evaluate(self, K):
        K = np.asarray(K, dtype=float)
        out = np.zeros(K.shape + (18,))
        out[..., INDEX["H1"]] = -0.02
        out[..., INDEX["H4"]] = H4_SLOPE * K
        out[..., INDEX["A2"]] = 0.01 * (K0 - K)
        return out


@pytest.fixture(scope="module")
def crossing():
    modes = Modes.section(B=2.0, mass=1.0, inertia=1.0, omega_h=OMEGA_H, omega_alpha=OMEGA_ALPHA,
                          derivatives=Designed())
    return multimode(modes, rho=1.0, K=np.linspace(0.3, 2.0, 35))


def test_the_case_really_crosses(crossing):
    b = crossing.branches
    at = lambda K: b[np.isclose(b["K"], K)].set_index("mode")["omega"]  # noqa: E731
    assert at(2.0)["V-1"] > at(2.0)["T-1"] and at(0.3)["V-1"] < at(0.3)["T-1"]


def test_branches_keep_their_mode_through_the_crossing(crossing):
    b = crossing.branches
    torsion = b[b["mode"] == "T-1"]
    # the torsional branch follows its closed form on the whole grid, never jumping to h's
    exact = 1j * OMEGA_ALPHA / np.sqrt(1 + 8j * 0.01 * (K0 - torsion["K"].to_numpy()))
    np.testing.assert_allclose(torsion["omega"], exact.imag, rtol=1e-10)
    np.testing.assert_allclose(torsion["sigma"], exact.real, atol=1e-12)
    vertical = b[b["mode"] == "V-1"]
    exact_h = 1j * OMEGA_H / np.sqrt(1 + 2 * (H4_SLOPE * vertical["K"].to_numpy() - 0.02j))
    np.testing.assert_allclose(vertical["omega"], exact_h.imag, rtol=1e-10)


def test_one_onset_on_the_right_branch_at_the_exact_point(crossing):
    onsets = crossing.onsets
    assert len(onsets) == 1  # sort-order tracking would add spurious crossings at K = 1
    c = crossing.critical
    assert c.mode == "T-1"
    assert c.K == pytest.approx(K0, abs=1e-8)
    assert c.omega == pytest.approx(OMEGA_ALPHA, rel=1e-8)
    assert c.U == pytest.approx(2.0 * OMEGA_ALPHA / K0, rel=1e-8)


def test_sorting_by_frequency_would_have_swapped_them():
    """The naive alternative: at the crossing the lowest-frequency eigenvector changes DOF."""
    modes = Modes.section(B=2.0, mass=1.0, inertia=1.0, omega_h=OMEGA_H, omega_alpha=OMEGA_ALPHA,
                          derivatives=Designed())
    term = modes.aero_terms()[0]
    K = np.array([0.6, 1.6])
    mass = np.eye(2) + term.dense(K, 2.0, 1.0)
    lam, vec = solve_companion(mass, np.zeros((2, 2)), np.diag([OMEGA_H**2, OMEGA_ALPHA**2]))
    lowest = np.abs(vec[:, :, 0])  # column 0 = lowest omega
    assert np.argmax(lowest[0]) != np.argmax(lowest[1])


def test_eigen_solve_is_the_generalized_problem_of_eqs_16_17():
    rng = np.random.default_rng(4)
    n = 5
    M = np.diag(rng.uniform(1, 2, n))
    A = 0.05 * (rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n)))
    C = np.diag(rng.uniform(0.0, 0.1, n))
    Ks = np.diag(rng.uniform(1, 9, n))
    lam, vec = solve_companion((M + A)[None], C, Ks)
    P = np.block([[C, Ks], [np.eye(n), np.zeros((n, n))]])
    Q = np.block([[-M - A, np.zeros((n, n))], [np.zeros((n, n)), np.eye(n)]])
    reference = la.eigvals(P, Q)
    reference = np.sort_complex(reference[np.argsort(-reference.imag)[:n]])
    np.testing.assert_allclose(np.sort_complex(lam[0]), reference, rtol=1e-10)
    # each pair satisfies Eq. (14)
    for j in range(n):
        residual = (lam[0, j] ** 2 * (M + A) + lam[0, j] * C + Ks) @ vec[0, :, j]
        assert np.linalg.norm(residual) < 1e-10 * np.linalg.norm(Ks)
    assert np.all(lam[0].imag > 0)


@pytest.mark.parametrize("layout", ["C", "F"])
def test_mac_is_the_squared_modulus_of_the_inner_product_of_unit_vectors(layout):
    """Against the definition, one pair at a time, for stacks (the tracking's) and single matrices,
    C-ordered (the real-view product) or not (the complex one)."""
    rng = np.random.default_rng(11)
    left = rng.standard_normal((3, 40, 5)) + 1j * rng.standard_normal((3, 40, 5))
    right = rng.standard_normal((3, 40, 4)) + 1j * rng.standard_normal((3, 40, 4))
    left, right = (v / np.linalg.norm(v, axis=1, keepdims=True) for v in (left, right))
    left, right = (np.asarray(v, order=layout) for v in (left, right))
    mac = mac_matrix(left, right)
    assert mac.shape == (3, 5, 4)
    for k in range(3):
        for b in range(5):
            for c in range(4):
                assert mac[k, b, c] == pytest.approx(abs(np.vdot(left[k, :, b], right[k, :, c])) ** 2, rel=1e-13)
    np.testing.assert_allclose(mac_matrix(left[1], right[1]), mac[1], rtol=1e-13)


def test_mac_is_one_for_parallel_and_zero_for_orthogonal_vectors():
    e = np.eye(3, dtype=complex)
    v = np.stack([e[:, 0] * np.exp(0.7j), e[:, 1]], axis=1)
    mac = mac_matrix(v, e)
    np.testing.assert_allclose(mac, [[1, 0, 0], [0, 1, 0]], atol=1e-15)
