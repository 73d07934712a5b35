"""The sparse eigen-solver of Eq. (14) (shift-invert Arnoldi), its residual check and left eigenvectors.

References are computed here: the dense companion solve of the same matrices, the defining
equations T(lambda) x = 0 and y^H T(lambda) = 0, and a finite difference of lambda in rho
against the first-order sensitivity formula that the left eigenvector gives.
"""

import numpy as np
import pytest

from flutterlab.flutter.direct import direct_problem
from flutterlab.flutter.eigen import companion_roots, left_eigenvector, newton_eigenpair
from flutterlab.flutter.arnoldi import shift_invert
from flutterlab.flutter.sparse import RESIDUAL_TOLERANCE, backward_error

from test_flutter_direct import cantilever

K = 0.7


@pytest.fixture(scope="module")
def problem():
    return direct_problem(cantilever(8), damping=0.005, solver="sparse")[0]


def test_shift_invert_finds_the_dense_roots_nearest_the_shift(problem):
    roots = shift_invert(problem.pencil, K, 1.5j, 12)
    lam, X, mats, norms = roots.lam, roots.X, roots.mats, roots.norms
    mass, damping, stiffness = (m.toarray() for m in mats)
    dense, _ = companion_roots(mass[None], damping, stiffness)
    nearest = dense[0][np.argsort(np.abs(dense[0] - 1.5j))[:12]]
    gaps = np.abs(lam[:, None] - nearest[None, :]).min(axis=1)
    assert np.all(gaps < 1e-9 * np.abs(lam))
    assert np.abs(nearest - 1.5j).max() == pytest.approx(np.abs(lam - 1.5j).max(), rel=1e-9)
    assert np.all(backward_error(mats, norms, lam, X) < RESIDUAL_TOLERANCE)


def test_every_root_of_the_sweep_satisfies_eq_14(problem):
    eigen = problem.solve(np.array([0.4, K, 1.6]))
    assert eigen.lam.shape == (3, problem.n_branches)
    for j, k in enumerate(eigen.K):
        mats, norms = problem.pencil.coefficients(k)
        assert np.all(backward_error(mats, norms, eigen.lam[j], eigen.vectors[j]) < RESIDUAL_TOLERANCE)


def test_left_eigenvector_and_the_sensitivity_it_gives(problem):
    eigen = problem.solve(np.array([K]))
    lam, x = eigen.lam[0, 1], eigen.vectors[0, :, 1]  # the torsional branch
    mt, c, ks = problem.matrices(K)
    y = left_eigenvector(problem, K, lam, x)
    T = lam * lam * mt + lam * c + ks
    assert np.linalg.norm(T.conj().T @ y) < 1e-10 * np.linalg.norm(T.toarray())
    # d lambda / d rho = -(y^H lambda^2 A x) / (y^H T'(lambda) x), A = (Mt - M) / rho
    aero = (mt - problem.asm.M) / problem.rho
    predicted = -(y.conj() @ (lam * lam * (aero @ x))) / (y.conj() @ ((2 * lam * mt + c) @ x))
    h = 1e-4 * problem.rho
    moved = []
    for sign in (1, -1):
        mass = mt + sign * h * aero
        moved.append(newton_eigenpair(mass, c, ks, lam, x)[0])
    finite_difference = (moved[0] - moved[1]) / (2 * h)
    assert finite_difference == pytest.approx(predicted, rel=1e-6)


def test_sparse_direct_matches_dense_on_the_paper_cantilever():
    from flutterlab.flutter import direct

    model = cantilever(8)
    dense, sparse = (direct(model, solver=s).critical for s in ("dense", "sparse"))
    assert sparse.U == pytest.approx(dense.U, rel=1e-8)
    assert sparse.omega == pytest.approx(dense.omega, rel=1e-8)
    assert sparse.mode == dense.mode


def test_the_banded_ordering_is_a_symmetric_permutation_and_its_lu_solves_with_T():
    """``T_banded`` is ``P T P^T`` gathered from the pencil's values (compared with scipy's indexing),
    and ``ReorderedLU`` solves with T itself: against SuperLU's default LU of T, to the conditioning."""
    from flutterlab.flutter.direct import direct_problem
    from flutterlab.flutter.sparse import ReorderedLU, factorize

    from test_flutter_direct import cantilever

    problem = direct_problem(cantilever(30), damping=0.005, solver="sparse")[0]
    pencil = problem.pencil
    values = pencil.mass_values(0.7)
    shift = 0.02 + 1.3j
    order = pencil.banded_order()[0]
    assert np.array_equal(np.sort(order), np.arange(pencil.n))
    T = pencil.T(shift, values)
    banded = pencil.T_banded(shift, values)
    assert abs(banded - T[order][:, order]).max() == 0
    B = np.random.default_rng(3).standard_normal((pencil.n, 4)) + 0j
    x = ReorderedLU(factorize(banded, {"permc_spec": "NATURAL"}), order).solve(B)
    reference = factorize(T).solve(B)
    # both are backward stable: they differ by about cond(T) eps
    condition = np.linalg.cond(T.toarray())
    assert np.linalg.norm(x - reference) <= 100 * condition * np.finfo(float).eps * np.linalg.norm(reference)
    assert np.linalg.norm(T @ x - B) <= 1e-12 * abs(T).max() * np.linalg.norm(x)


@pytest.mark.parametrize("trans", ["T", "H"])
def test_the_reordered_lu_solves_with_the_transpose_and_the_adjoint(trans):
    """``ReorderedLU.solve(B, trans)`` solves ``T^T y = B`` and ``T^H y = B`` (the crossings' left
    eigenvectors), checked by the residual of the defining equation."""
    from flutterlab.flutter.sparse import ReorderedLU, factorize

    pencil = direct_problem(cantilever(30), damping=0.005, solver="sparse")[0].pencil
    values = pencil.mass_values(0.7)
    shift = 0.02 + 1.3j
    order = pencil.banded_order()[0]
    T = pencil.T(shift, values)
    adjoint = T.T if trans == "T" else T.conj().T
    B = np.random.default_rng(5).standard_normal((pencil.n, 3)) + 1j
    y = ReorderedLU(factorize(pencil.T_banded(shift, values), {"permc_spec": "NATURAL"}), order).solve(B, trans=trans)
    assert np.linalg.norm(adjoint @ y - B) <= 1e-12 * abs(T).max() * np.linalg.norm(y)
