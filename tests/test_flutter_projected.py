"""The sparse solver's fast path (nonlinear Rayleigh-Ritz from the natural modes).

References are computed here: every root of the dense companion matrix of the same model (the
dense solver), polished by Newton's method, the shift-invert Arnoldi path of the same solver (the complete search near each
group of branches, forced by allowing no expansion), and the defining equation T(lambda) x = 0.
"""

import numpy as np
import pytest

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.fem import Deck, Model
from flutterlab.flutter import direct, projected
from flutterlab.flutter.direct import ACCURACY, direct_problem
from flutterlab.flutter.eigen import newton_eigenpair
from flutterlab.flutter.sparse import RESIDUAL_TOLERANCE, backward_error

from test_flutter_direct import SECTION, cantilever

GRID = np.geomspace(0.15, 5.0, 6)


@pytest.fixture(autouse=True)
def project_small_models(monkeypatch):
    """The fast path serves models from PROJECTED_DOF up; these small ones are solved its way too."""
    import sys

    monkeypatch.setattr(sys.modules["flutterlab.flutter.direct"], "PROJECTED_DOF", 0)


def viaduct(n_spans, per_span=10):
    """The airfoil deck continuous over ``n_spans`` spans of 200 m on piers that hold it
    vertically, laterally and in torsion: its span torsion modes are exactly degenerate."""
    deck = Deck(40.0, FlutterDerivatives.theodorsen(), wind=(0.0, 1.0, 0.0))
    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, 200.0 * n_spans, n_spans * per_span + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, up=(0.0, 0.0, 1.0), deck=deck)
    for i in range(0, len(nodes), per_span):
        model.fix(nodes[i], "uy uz rx")
    model.fix(nodes[0], "ux")
    return model


def _relative_gap(sparse, dense):
    return np.abs(sparse.lam - dense.lam) / np.abs(dense.lam)


@pytest.mark.parametrize("model, damping", [(cantilever(30), 0.005), (viaduct(3), 0.0)],
                         ids=["cantilever", "degenerate viaduct"])
def test_projected_roots_are_the_dense_roots(model, damping):
    sparse = direct_problem(model, damping=damping, solver="sparse")[0]
    dense = direct_problem(model, damping=damping, solver="dense")[0]
    found, roots = sparse.solve(GRID), dense.solve(GRID)
    # accuracy, not the path: which K fall back to Arnoldi is a matter of performance, reported
    # by benchmarks/bench_direct.py (a test on the count passed or failed with the BLAS kernel)
    assert sparse.counts["arpack"] + sparse.counts["projected"] == len(GRID)
    for j, K in enumerate(GRID):
        mats, norms = sparse.pencil.coefficients(K)
        assert np.all(backward_error(mats, norms, found.lam[j], found.vectors[j]) < RESIDUAL_TOLERANCE)
        # the reference: each dense root polished by Newton (the companion matrix's own roots
        # are off by up to 1e-8 on the cantilever: its norm is that of M^-1 K_s)
        reference = np.array([newton_eigenpair(*mats, roots.lam[j, b], roots.vectors[j, :, b])[0]
                              for b in range(roots.lam.shape[1])])
        # as sets: which of three equal torsion roots is "branch b" is a matter of labelling
        gaps = np.abs(found.lam[j][:, None] - reference[None, :])
        nearest = gaps.argmin(axis=1)
        distance = gaps.min(axis=1)
        # every grid root is as accurate as the solver promises (ACCURACY)
        assert np.all(distance < ACCURACY * np.abs(reference[nearest]))


def test_projected_and_arpack_paths_find_the_same_roots(monkeypatch):
    model = cantilever(30)
    fast = direct_problem(model, damping=0.005, solver="sparse")[0]
    roots = fast.solve(GRID)
    monkeypatch.setattr(projected, "PROJECTED_ITERATIONS", 0)  # every K falls back to Arnoldi
    complete = direct_problem(model, damping=0.005, solver="sparse")[0]
    reference = complete.solve(GRID)
    assert complete.counts["projected"] == 0 and complete.counts["arpack"] == len(GRID)
    assert _relative_gap(roots, reference).max() < 1e-8


def test_the_lus_of_a_projected_attempt_that_falls_back_are_counted(monkeypatch):
    """``problem.counts["factorizations"]`` holds every LU the projected path made, those of a K it
    gave up on (left to Arnoldi) too: each is counted where it is made (ShiftedSolves)."""
    made = []
    factor = projected.ShiftedSolves._factor

    def counted(self, shift):
        made.append(shift)
        return factor(self, shift)

    monkeypatch.setattr(projected.ShiftedSolves, "_factor", counted)
    monkeypatch.setattr(projected, "PROJECTED_ITERATIONS", 1)
    problem = direct_problem(cantilever(30), damping=0.005, solver="sparse")[0]
    problem.solve(GRID)
    assert problem.counts["arpack"] > 0  # some K gave up after one expansion
    assert problem.counts["factorizations"] == len(made) > 0


def test_two_branches_on_one_root_send_the_k_to_arnoldi(monkeypatch):
    """Each branch continues a root of its own: a projected solve that ends with two branches on one
    root (same eigenvalue, parallel vectors) has lost a root, and Arnoldi's complete search solves
    that K; a double root's two branches (independent vectors) are not one root twice."""
    from flutterlab.flutter.roots import one_root_twice

    rng = np.random.default_rng(0)
    X = rng.standard_normal((40, 3)) + 1j * rng.standard_normal((40, 3))
    lam = np.array([-0.1 + 2.0j, -0.1 + 2.0j, -0.2 + 3.0j])
    assert one_root_twice(lam, X) is None  # a double root, two independent vectors
    same = X.copy()
    same[:, 1] = (1 + 2j) * X[:, 0]
    assert one_root_twice(lam, same) == (0, 1)
    assert one_root_twice(lam * np.array([1, 1 + 1e-5, 1]), same) is None  # two roots

    checked = projected.checked_roots

    def onto_one_root(*args, **kwargs):
        lam, X, error = checked(*args, **kwargs)
        lam[1], X[:, 1] = lam[0], X[:, 0]  # as Newton carrying branch 1 onto branch 0's root
        return lam, X, error

    monkeypatch.setattr(projected, "checked_roots", onto_one_root)
    problem = direct_problem(cantilever(30), damping=0.005, solver="sparse")[0]
    eigen = problem.solve(GRID)
    assert problem.counts["projected"] == 0 and problem.counts["arpack"] == len(GRID)
    assert all(one_root_twice(lam, X) is None for lam, X in zip(eigen.lam, eigen.vectors))


def test_the_flutter_onset_of_a_degenerate_deck_is_the_dense_one():
    """Three identical spans: three torsion modes at one frequency, which the matching may
    permute from one expansion to the next; the onset is the dense solver's."""
    model = viaduct(3)
    K = np.geomspace(0.5, 1.2, 6)
    dense = direct(model, damping=0.005, K=K, solver="dense").critical
    sparse = direct(model, damping=0.005, K=K, solver="sparse")
    assert sparse.critical.U == pytest.approx(dense.U, rel=1e-8)
    assert sparse.critical.omega == pytest.approx(dense.omega, rel=1e-8)


@pytest.mark.parametrize("hermitian", [False, True], ids=["general", "hermitian C and K_s"])
def test_the_basis_grows_only_by_independent_directions(hermitian):
    model = cantilever(8)  # 48 DOFs: the 40 natural modes and 8 more span everything
    problem = direct_problem(model, damping=0.005, solver="sparse")[0]
    mats, norms = problem.pencil.coefficients(0.7)
    basis = problem.projected.basis[:, :40]  # the first 40 natural modes, orthonormal
    projection = projected.Projection(mats, norms, basis, [m @ basis for m in mats],
                                      (False, hermitian, hermitian))
    rng = np.random.default_rng(1)
    assert projection.expand(basis[:, :5]) == 0  # already in the basis
    added = projection.expand(rng.standard_normal((problem.n, 20)))
    assert added == problem.n - basis.shape[1] == projection.size - 40
    np.testing.assert_allclose(projection.V.conj().T @ projection.V, np.eye(problem.n), atol=1e-12)
    assert projection.expand(rng.standard_normal((problem.n, 3))) == 0
    # the kept reduced matrices are the projections of the matrices on the basis (a Hermitian
    # one's left block is its top block's adjoint, a general one's is formed from A^H)
    V = projection.V
    for matrix, reduced in zip(mats, projection.reduced):
        reference = V.conj().T @ (matrix @ V)
        np.testing.assert_allclose(reduced, reference, atol=1e-12 * abs(reference).max())


def test_the_starting_reduced_matrices_are_the_projections_at_each_K():
    """B^T (M + A_ae(K)) B from the aerodynamic bases' projections, formed once, is the projection
    of the assembled M + A_ae(K); C and K_s likewise."""
    problem = direct_problem(cantilever(8), damping=0.005, solver="sparse")[0]
    basis = problem.projected.basis
    mass, damping, stiffness, aero = problem.pencil.projected(basis)
    for K in (0.2, 0.7, 3.0):
        mats, _ = problem.pencil.coefficients(K)
        for reduced, matrix in zip((mass + np.tensordot(problem.pencil.aero_weights(K), aero, axes=1),
                                    damping, stiffness), mats):
            reference = basis.T @ (matrix @ basis)
            np.testing.assert_allclose(reduced, reference, rtol=0, atol=1e-13 * abs(reference).max())


def test_a_real_sparse_matrix_times_a_complex_block_is_scipys_product_bit_for_bit():
    from flutterlab.flutter.sparse import times

    problem = direct_problem(cantilever(8), damping=0.005, solver="sparse")[0]
    rng = np.random.default_rng(2)
    X = rng.standard_normal((problem.n, 7)) + 1j * rng.standard_normal((problem.n, 7))
    for matrix in problem.pencil.coefficients(0.7)[0]:  # Mt complex, C and K_s real
        for stored in (matrix.tocsc(), matrix.tocsr()):
            assert np.array_equal(times(stored, X), stored @ X)


def test_a_resolve_block_starts_warm_from_the_solved_end_of_its_interval():
    """A re-solve block's first K starts from the roots at the solved end of its interval (an
    anchor, :meth:`DirectProblem.anchors`), as the block's later K start from the K before: the
    same roots as a cold start, in fewer expansions."""
    problem = direct_problem(cantilever(30), damping=0.005, solver="sparse")[0]
    grid = problem.solve(GRID[:2])
    inside = np.geomspace(GRID[0], GRID[1], 4)[1:2]
    cold, cold_counts = problem.solve_block(inside)
    warm, counts = problem.solve_block(inside, problem.anchors(inside, grid))
    assert cold_counts["projected"] == counts["projected"] == 1
    assert counts["expansions"] < cold_counts["expansions"]
    assert _relative_gap(warm, cold).max() < ACCURACY


def _solved_with(monkeypatch, model, **constants):
    """``(problem, roots, calls)``: the sparse solver on GRID with these constants of :mod:`.projected`,
    and how many full Ritz eigs and local solves (:meth:`.projected.Projection.nearest_roots`) it took."""
    roots, nearest = projected.Projection.roots, projected.Projection.nearest_roots
    calls = {"eig": 0, "local": 0}

    def counted_roots(self, *args):
        calls["eig"] += 1
        return roots(self, *args)

    def counted_nearest(self, *args):
        found = nearest(self, *args)
        calls["local"] += found is not None
        return found

    with monkeypatch.context() as patched:  # undone on leaving: the next call starts from the defaults
        for name, value in constants.items():
            patched.setattr(projected, name, value)
        patched.setattr(projected.Projection, "roots", counted_roots)
        patched.setattr(projected.Projection, "nearest_roots", counted_nearest)
        problem = direct_problem(model, damping=0.005, solver="sparse")[0]
        found = problem.solve(GRID)
    assert problem.counts["projected"] == len(GRID)
    return problem, found, calls


def _assert_dense_roots(problem, found, model):
    """Every root within ACCURACY of the dense solver's, polished by Newton."""
    roots = direct_problem(model, damping=0.005, solver="dense")[0].solve(GRID)
    for j, K in enumerate(GRID):
        mats, _ = problem.pencil.coefficients(K)
        reference = np.array([newton_eigenpair(*mats, roots.lam[j, b], roots.vectors[j, :, b])[0]
                              for b in range(roots.lam.shape[1])])
        gaps = np.abs(found.lam[j][:, None] - reference[None, :])
        assert np.all(gaps.min(axis=1) < ACCURACY * np.abs(reference[gaps.argmin(axis=1)]))


def test_nearly_converged_roots_expand_by_their_corrections_instead_of_an_lu_each(monkeypatch):
    """A pending root whose corrected-vector estimate is below CORRECTED adds the correction its
    group's kept LU solved, not a Newton direction at its Ritz value: fewer LUs, the same roots."""
    model = cantilever(60)
    newton, newton_roots, _ = _solved_with(monkeypatch, model, CORRECTED=0.0, LOCAL_ROOTS=0)
    corrected, corrected_roots, _ = _solved_with(monkeypatch, model, LOCAL_ROOTS=0)
    assert corrected.counts["factorizations"] < newton.counts["factorizations"]
    assert _relative_gap(corrected_roots, newton_roots).max() < ACCURACY
    _assert_dense_roots(corrected, corrected_roots, model)


def test_a_tail_of_pending_roots_is_solved_on_the_small_problem_the_others_locked(monkeypatch):
    """When a few roots are left after a Newton expansion, Newton's method on the p x p problem
    solves them (the converged ones locked) instead of the full 2p x 2p eig: fewer eigs, the same
    roots.  (Not the same LUs: the two paths round differently, and which root needs one more Newton
    step depends on the BLAS kernel -- 27 against 28 under OPENBLAS_CORETYPE=Sandybridge.)"""
    model = cantilever(60)
    full, full_roots, full_calls = _solved_with(monkeypatch, model, LOCAL_ROOTS=0)
    local, local_roots, local_calls = _solved_with(monkeypatch, model)
    assert full_calls["local"] == 0 < local_calls["local"]
    assert local_calls["eig"] < full_calls["eig"]
    assert _relative_gap(local_roots, full_roots).max() < ACCURACY
    _assert_dense_roots(local, local_roots, model)
