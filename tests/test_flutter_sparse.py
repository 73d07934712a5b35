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


def test_a_search_for_most_roots_is_the_dense_solve(problem, monkeypatch):
    """k of at least a quarter of the 2n roots: every root of the dense companion matrix, nearest the
    shift first (ARPACK is not called: its restarts with nearly 2n vectors took minutes at 236 DOFs)."""
    import flutterlab.flutter.arnoldi as arnoldi

    n = problem.n
    k = int(np.ceil(arnoldi.DENSE_SEARCH_FRACTION * 2 * n))

    def no_arpack(*args, **kwargs):
        raise AssertionError("ARPACK called for a search of most roots")

    monkeypatch.setattr(arnoldi.spla, "eigs", no_arpack)
    roots = shift_invert(problem.pencil, K, 1.5j, k)
    mass, damping, stiffness = (m.toarray() for m in roots.mats)
    dense, _ = companion_roots(mass[None], damping, stiffness)
    assert len(roots.lam) == 2 * n
    distance = np.abs(roots.lam - 1.5j)
    assert np.all(np.diff(distance) >= 0)
    nearest = dense[0][np.argsort(np.abs(dense[0] - 1.5j))[:k]]
    assert np.all(np.abs(roots.lam[:k, None] - nearest[None, :]).min(axis=1) < 1e-12 * np.abs(roots.lam[:k]))
    followed = roots.lam[:k]
    assert np.all(backward_error(roots.mats, roots.norms, followed, roots.X[:, :k]) < RESIDUAL_TOLERANCE)
    monkeypatch.undo()
    # one below the quarter: ARPACK's search, the same roots
    fewer = shift_invert(problem.pencil, K, 1.5j, k - 1)
    assert np.all(np.abs(fewer.lam[:, None] - nearest[None, : k - 1]).min(axis=1) < 1e-9 * np.abs(fewer.lam))


def test_predictions_far_from_every_root_still_give_verified_roots():
    """A deck 10,000 times too wide (its width in the wrong unit) is still an input: it draws the
    plausibility warning, and the searches, whose predictions lie far from every root, end in verified
    roots (ARPACK's ArpackError escaped on some BLAS kernels)."""
    from flutterlab.errors import FlutterlabWarning
    from flutterlab.flutter import direct

    model = cantilever(8)
    model.decks[0].B *= 1e4
    for K in (0.1, 3.0):
        with pytest.warns(FlutterlabWarning, match="implausible"):
            result = direct(model, K=np.array([K, 1.1 * K]), solver="sparse", progress=False)
        assert np.isfinite(result.branches["omega"]).all()


def test_a_search_arpack_fails_is_solved_densely_or_named(monkeypatch):
    """ARPACK failing to converge: on a small model the dense companion solve takes the search (the
    same roots: the same onset), on a large one a flutterlab error names K and the shift."""
    import scipy.sparse.linalg as spla

    import flutterlab.flutter.arnoldi as arnoldi
    from flutterlab.flutter import direct
    from flutterlab.flutter.sparse import SolverError

    model = cantilever(8)
    grid = np.geomspace(0.3, 2.0, 12)
    reference = direct(model, K=grid, solver="sparse", progress=False).critical

    def failing(*args, **kwargs):
        raise spla.ArpackNoConvergence("ARPACK error -1: No convergence", np.empty(0), np.empty((0, 0)))

    monkeypatch.setattr(spla, "eigs", failing)
    dense = direct(model, K=grid, solver="sparse", progress=False).critical
    assert dense.mode == reference.mode
    assert dense.U == pytest.approx(reference.U, rel=1e-9) and dense.omega == pytest.approx(reference.omega, rel=1e-9)
    monkeypatch.setattr(arnoldi, "DENSE_SEARCH_DOF", 10)
    with pytest.raises(SolverError, match=r"sparse solve at K = .*: shift-invert Arnoldi found no \d+ roots near s ="):
        direct(model, K=grid, solver="sparse", progress=False)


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
