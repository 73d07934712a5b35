"""The continuation strategy of the sparse direct solver below PROJECTED_DOF, and the refinement of
the crossings by Newton's method on sigma(K) (flutterlab.flutter.continuation, .onset).

References are independent of the code tested: the dense companion solve of the same matrices
(every root), the Arnoldi strategy's complete search, Eq. (14) itself (residuals), a finite
difference of lambda in K for the eigenvalue's derivative, and Brent's method to a tight
tolerance for the refined onsets.  Each check that sends a K back to Arnoldi is made to fail on
purpose, once each, and the K must come out as Arnoldi's.
"""

import sys

import numpy as np
import pytest

from flutterlab.flutter import continuation, direct
from flutterlab.flutter.continuation import ContinuationStrategy, PencilNewton
from flutterlab.flutter.direct import direct_problem
from flutterlab.flutter.eigen import companion_roots, newton_eigenpair, pair_error
from flutterlab.flutter.sparse import ERROR_SAFETY, RESIDUAL_TOLERANCE, backward_error

from test_flutter_direct import MODEL, cantilever

onset = sys.modules["flutterlab.flutter.onset"]
direct_module = sys.modules["flutterlab.flutter.direct"]
#: Consecutive K of one block, as the default grid spaces them (about 10 % apart).
BLOCK = np.geomspace(0.5, 1.0, 8)
#: The default grid of the three-span bridge (B = 31 m): 41 K over a factor of 60, steps of 10.8 %.
GRID = np.geomspace(np.pi / 30, 2 * np.pi, 41)


@pytest.fixture(scope="module")
def problem():
    return direct_problem(cantilever(20), damping=0.005, solver="sparse")[0]


def block_inputs(problem, K):
    lam_p, y_p = problem.predictor.predict(K)
    shapes = np.stack([problem.predictor.shapes_of(y_p[j:j + 1])[0] for j in range(len(K))])
    return lam_p, shapes


def arnoldi_roots(problem, K):
    lam_p, shapes = block_inputs(problem, K)
    return [problem.arnoldi.solve(k, lam_p[j], shapes[j]) for j, k in enumerate(K)]


def test_the_problem_below_projected_dof_continues(problem):
    assert problem.n < direct_module.PROJECTED_DOF
    assert problem.continuing and not problem.projecting
    # <= CONTINUATION_BLOCK_K, even, and two: a pool of two workers solves them side by side
    assert [len(b) for b in problem.blocks(np.geomspace(0.1, 6.0, 41))] == [21, 20]


def test_continued_roots_are_arnoldis_and_the_dense_ones(problem):
    eigen, counts = problem.solve_block(BLOCK)
    assert counts["arpack"] == 1 and counts["continued"] == len(BLOCK) - 1  # only the block's first K searched
    reference = arnoldi_roots(problem, BLOCK)
    for j, k in enumerate(BLOCK):
        lam = eigen.lam[j]
        np.testing.assert_allclose(lam, reference[j][0], rtol=1e-10, atol=0)
        mats, norms = problem.pencil.coefficients(k)
        assert np.all(backward_error(mats, norms, lam, eigen.vectors[j]) < RESIDUAL_TOLERANCE)
        # every root is one of the dense companion solve's, to that solve's accuracy: its backward
        # error eps ||companion|| ~ eps omega_max^2 is about 1e-8 of the lowest roots here
        dense, _ = companion_roots(mats[0].toarray()[None], mats[1].toarray(), mats[2].toarray())
        nearest = np.abs(lam[:, None] - dense[0][None, :]).min(axis=1)
        assert np.all(nearest < 1e-7 * np.abs(lam))
        # honest error estimates: the two solvers differ by no more than their errors (or round-off)
        difference = np.abs(lam - reference[j][0])
        assert np.all(difference <= np.maximum(10 * (eigen.error[j] + reference[j][2]), 1e-12 * np.abs(lam)))


def test_pencil_newton_is_newton_eigenpair(problem):
    k = 0.8
    lam_p, shapes = block_inputs(problem, np.array([k]))
    exact = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    mass_values = problem.pencil.mass_values(k)
    mats, _ = problem.pencil.coefficients(k, mass_values)
    for b in (0, 3, 7):
        start = exact[0][b] * (1 + 3e-4j)
        ours = PencilNewton(problem.pencil, mass_values).solve(start, exact[1][:, b])
        theirs = newton_eigenpair(*mats, start, exact[1][:, b])
        assert ours[0] == pytest.approx(theirs[0], rel=1e-12)
        assert ours[0] == pytest.approx(exact[0][b], rel=1e-11)
        assert ours[2] <= 3  # quadratic convergence from a start 3e-4 off: the third step is not taken


def test_newton_on_its_kept_factorization_reaches_the_polished_root(problem):
    """``reuse=True`` (the sweep's): after each factorization the steps keep it (residual inverse
    iteration) while they shrink tenfold.  From starts 3e-4 to 3e-2 off every root at K = 0.8 -- some
    of them nearer another root than their own after the first step, where the kept LU's iteration
    stalls at 1e-8 and must factorize again -- the root is newton_eigenpair's polished one (SuperLU's
    own ordering, to 1e-13) as closely as plain Newton's to the same tolerance is, in fewer LUs."""
    k = 0.8
    lam_p, shapes = block_inputs(problem, np.array([k]))
    exact = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    mass_values = problem.pencil.mass_values(k)
    mats, norms = problem.pencil.coefficients(k, mass_values)
    factorizations = {"plain": 0, "kept": 0}
    for b in range(len(exact[0])):
        reference, x = newton_eigenpair(*mats, exact[0][b], exact[1][:, b])
        # what the root is determined to: its own error estimate (about 1e-11 on the most damped
        # and on the slowest roots here, where Newton from the reference itself moves it as much)
        determined = max(continuation.SWEEP_TOLERANCE * abs(reference), pair_error(*mats, reference, x)[1])
        for offset in (3e-4j, 1e-2, 3e-2j):
            start = reference * (1 + offset)
            plain, kept = PencilNewton(problem.pencil, mass_values), PencilNewton(problem.pencil, mass_values)
            theirs = plain.solve(start, exact[1][:, b], tolerance=continuation.SWEEP_TOLERANCE)
            ours = kept.solve(start, exact[1][:, b], tolerance=continuation.SWEEP_TOLERANCE, reuse=True)
            # as near as the root is determined, or as plain Newton comes
            assert abs(ours[0] - reference) <= ERROR_SAFETY * max(determined, abs(theirs[0] - reference))
            assert backward_error(mats, norms, np.array([ours[0]]), ours[1][:, None])[0] < RESIDUAL_TOLERANCE
            assert kept.factorizations <= plain.factorizations
            if offset == 3e-4j and abs(theirs[0] - reference) <= determined == continuation.SWEEP_TOLERANCE * abs(reference):
                # one LU where the tolerance is attainable: the steps after it converge on it
                assert (kept.factorizations, plain.factorizations) == (1, 2)
            factorizations["plain"] += plain.factorizations
            factorizations["kept"] += kept.factorizations
    assert factorizations["kept"] < 0.7 * factorizations["plain"]  # measured: 159 against 240


def test_the_continued_roots_are_polished_as_newton_eigenpair_polishes(problem):
    """checked_roots' refinement of a continued root (ContinuationStrategy.polisher: the pencil's arrays,
    the kept LU) lands where newton_eigenpair does from the same start, to what the root is determined."""
    k = 0.8
    lam_p, shapes = block_inputs(problem, np.array([k]))
    exact = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    mass_values = problem.pencil.mass_values(k)
    mats, norms = problem.pencil.coefficients(k, mass_values)
    polish = problem.continuation.polisher(mass_values, mats, norms)
    from flutterlab.flutter.eigen import left_eigenvector

    for b in range(len(exact[0])):
        start = exact[0][b] * (1 + 1e-7j)  # a root off by more than the sweep's tolerance
        ours, theirs = polish(start, exact[1][:, b]), newton_eigenpair(*mats, start, exact[1][:, b])
        # what the root is determined to: each pair's own error, first order, with the left vector
        # (|y^H T x| / |y^H T' x|, the Newton step of the two-sided iteration).  The one-sided
        # estimate (pair_error) is exact only for a complex-symmetric T: on these aerodynamically
        # coupled roots it read 5-13 times too small, and the two Newtons landed 1.8e-11 apart against
        # its 1.3e-12 under another BLAS kernel
        def two_sided(pair):
            lam, x = pair
            y = left_eigenvector(problem, k, lam, x)
            residual = lam * lam * (mats[0] @ x) + lam * (mats[1] @ x) + mats[2] @ x
            return abs(y.conj() @ residual) / abs(y.conj() @ (2 * lam * (mats[0] @ x) + mats[1] @ x))

        conditioned = two_sided(ours) + two_sided(theirs)
        determined = max(1e-13 * abs(theirs[0]), pair_error(*mats, *theirs)[1], conditioned)
        assert abs(ours[0] - theirs[0]) <= ERROR_SAFETY * determined
        assert backward_error(mats, norms, np.array([ours[0]]), ours[1][:, None])[0] < RESIDUAL_TOLERANCE


def previous_state(problem, k):
    """The strategy's state after solving k by Arnoldi (what the next K continues from)."""
    lam_p, shapes = block_inputs(problem, np.array([k]))
    lam, X, _ = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    return {"K": k, "lam": lam, "X": X, "lam_p": lam_p[0], "shapes_p": shapes[0], "drift": lam - lam_p[0],
            "order": None, "cost": continuation.match_cost(lam, X, lam_p[0], shapes[0]), "slope": None}


def continue_once(problem, state, k):
    lam_p, shapes = block_inputs(problem, np.array([k]))
    strategy = problem.continuation
    return strategy.continued(k, lam_p[0], shapes[0], state), strategy


def test_a_start_on_another_branch_root_is_refused(problem):
    """One branch started beyond another's start, with its vector: Newton lands on the other's root,
    which is nearer the other's start than its own (the jump Arnoldi's complete search exists for)."""
    state = previous_state(problem, BLOCK[0])
    lam_p, shapes = block_inputs(problem, BLOCK[1:2])
    start, _, order = problem.continuation.starts(BLOCK[1], lam_p[0], shapes[0], dict(state))
    one, two = 5, 6
    root_two = arnoldi_roots(problem, BLOCK[1:2])[0][0][two]
    state["drift"][order[one]] += start[two] + 0.5 * (start[two] - root_two) - start[one]
    state["X"][:, order[one]] = state["X"][:, order[two]]
    found, strategy = continue_once(problem, state, BLOCK[1])
    assert found is None
    assert strategy.failure.startswith("root far from its start")


def test_two_branches_on_one_root_are_refused():
    lam = np.array([1j, 2j, 2j * (1 + 1e-12)])
    X = np.eye(4, 3, dtype=complex)
    X[:, 2] = X[:, 1]
    why = ContinuationStrategy.unsafe(lam, X, X, lam, X)
    assert why.startswith("two branches on one root (branches 1 and 2")


def test_a_shape_that_leaves_its_start_is_refused(problem):
    state = previous_state(problem, BLOCK[0])
    b = 4
    rng = np.random.default_rng(1)
    state["X"][:, b] = rng.standard_normal(problem.n)  # the root's value, another shape
    state["X"][:, b] /= np.linalg.norm(state["X"][:, b])
    found, strategy = continue_once(problem, state, BLOCK[1])
    assert found is None
    assert strategy.failure.startswith(("shape left its start", "root far from its start",
                                        "Newton did not converge"))


@pytest.mark.parametrize("setting, why", [
    (("NEWTON_ITERATIONS", 1), "Newton did not converge"),
    (("RESIDUAL_TOLERANCE", 0.0), "backward error"),
    (("PREDICTED_MAC", 1.5), "predicted order"),
    (("SAFE_COST", -1.0), "losing its prediction"),
])
def test_each_check_sends_the_k_to_arnoldi(problem, monkeypatch, setting, why):
    state = previous_state(problem, BLOCK[0])
    if setting[0] == "SAFE_COST":
        state["cost"] = np.zeros_like(state["cost"])  # every branch matched perfectly before: now worse
    if setting[0] == "NEWTON_ITERATIONS":
        monkeypatch.setattr(PencilNewton.solve, "__defaults__", (1, PencilNewton.solve.__defaults__[1]))
    else:
        monkeypatch.setattr(continuation, *setting)
    found, strategy = continue_once(problem, state, BLOCK[1])
    assert found is None and strategy.failure.startswith(why)
    # ... and the whole block is then Arnoldi's, K by K, bitwise
    if setting[0] == "SAFE_COST":
        return  # costs are never all zero inside a block: the block itself does not take this path
    eigen, counts = problem.solve_block(BLOCK[:3])
    assert counts["arpack"] == 3 and counts["continued"] == 0
    for j, found in enumerate(arnoldi_roots(problem, BLOCK[:3])):
        np.testing.assert_array_equal(eigen.lam[j], found[0])


@pytest.fixture(scope="module")
def three_span():
    from flutterlab.fem import read_model

    return direct_problem(read_model(MODEL.parent / "three_span_cable_stayed.json"), solver="sparse")[0]


def test_a_prediction_that_moves_to_another_root_takes_that_root(three_span):
    """Three-span bridge, no structural damping, K = 1.10 -> 1.22 -> 1.35 of the default grid: the
    prediction of branch 1 lies between two roots 2 rad/s apart, and the Arnoldi search's matching
    moves the branch from one to the other at 1.22 (the continued root is losing its prediction).
    Newton from the prediction itself finds the other root, which the block takes (and continues
    from at 1.35) instead of an Arnoldi search: the roots are Arnoldi's at every K."""
    K = GRID[23:26]
    reference = arnoldi_roots(three_span, K)
    # the reference's branch 1 changes root at 1.22: far more than a continued root may move
    assert abs(reference[1][0][1] - reference[0][0][1]) > continuation.MAX_MOVE * abs(reference[1][0][1])
    eigen, counts = three_span.solve_block(K)
    assert counts["arpack"] == 1 and counts["continued"] == 2  # before: K = 1.22 searched ("losing its prediction")
    for j in range(len(K)):
        np.testing.assert_allclose(eigen.lam[j], reference[j][0], rtol=1e-10, atol=0)


def test_a_moved_prediction_is_taken_only_nearer_and_better(three_span, monkeypatch):
    """moved_prediction takes the root Newton finds from the prediction only within SAFE_COST of it,
    matching better than the continued root, and not the continued root itself; else the K goes to
    Arnoldi."""
    K = GRID[23:25]
    k = float(K[1])
    lam_p, shapes = block_inputs(three_span, K)
    reference = arnoldi_roots(three_span, K)[1]
    strategy = three_span.continuation
    newton = PencilNewton(three_span.pencil, three_span.pencil.mass_values(k))
    b, moved_to = 1, reference[0][1]
    cost = continuation.match_cost(reference[0][b:b + 1], reference[1][:, b:b + 1], lam_p[1][b:b + 1],
                                   shapes[1][:, b:b + 1])[0]
    found = strategy.moved_prediction(newton, lam_p[1][b], shapes[1][:, b], moved_to * 1.01, cost + 0.01)
    assert found is not None and found[0] == pytest.approx(moved_to, rel=1e-11)
    for lam, cost_continued in ((moved_to * 1.01, cost - 0.01), (moved_to, cost + 0.01)):  # worse, or the same root
        assert strategy.moved_prediction(newton, lam_p[1][b], shapes[1][:, b], lam, cost_continued) is None
    # within 4.2 % of the prediction (and the root left at 6.9 %): beyond SAFE_COST = 3 %, Arnoldi's
    monkeypatch.setattr(continuation, "SAFE_COST", 0.03)
    eigen, counts = three_span.solve_block(K)
    assert counts["arpack"] == 2 and strategy.failures[0][1] == f"losing its prediction (branch {b})"
    np.testing.assert_array_equal(eigen.lam[1], reference[0])


def test_the_root_a_prediction_left_stays_a_candidate_of_the_matching():
    lam_p = np.array([1j, 2j])
    X = np.eye(3, 2, dtype=complex)
    lam = np.array([1.1j, 2j])  # branch 0 moved to a root 10 % from its prediction ...
    assert ContinuationStrategy.unsafe(lam, X, X, lam_p, X) == ""
    left = [(1.01j, X[:, 0])]  # ... leaving one 1 % from it, with the same shape: the matching takes that
    assert ContinuationStrategy.unsafe(lam, X, X, lam_p, X, left) == "not the prediction's matching"


def test_eigenvalue_derivative_is_the_finite_difference(problem):
    k, h = 0.8, 1e-5
    lam_p, shapes = block_inputs(problem, np.array([k]))
    lam, X, _ = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    b = int(np.argmax(np.abs(lam.real)))  # the most aerodynamically damped branch
    (pair, solver) = onset._newton_on_branch(problem, k, lam[b], X[:, b], with_solver=True)
    derivative = onset.eigenvalue_derivative(problem, k, pair[0], pair[1], solver)
    plus = onset._newton_on_branch(problem, k + h, pair[0] + derivative * h, pair[1])
    minus = onset._newton_on_branch(problem, k - h, pair[0] - derivative * h, pair[1])
    central = (plus[0] - minus[0]) / (2 * h)
    assert abs(derivative - central) < 1e-6 * abs(central)


class WithoutPencil:
    """The same problem without its pencil: onset.refine then uses Brent's method (the reference)."""

    def __init__(self, problem):
        self.matrices, self.B_ref = problem.matrices, problem.B_ref


def test_newton_in_k_onsets_are_brents_to_a_tight_tolerance(monkeypatch):
    model = cantilever(20)
    grid = np.geomspace(0.3, 2.0, 12)
    result = direct(model, damping=0.005, K=grid, solver="sparse")
    assert len(result.onsets) >= 1
    problem = result.problem
    from flutterlab.flutter.analysis import solve_grid

    crossings = onset.interpolated_crossings(solve_grid(problem, grid, False), problem.B_ref)
    monkeypatch.setattr(onset, "K_TOLERANCE", 1e-15)
    trials = []
    original = onset.continue_pair
    monkeypatch.setattr(onset, "continue_pair", lambda *a, **k: trials.append(1) or original(*a, **k))
    for crossing in crossings:
        newton = onset.refine(onset.Crossing(**{**crossing.__dict__}), problem, problem.B_ref)
        brent = onset.refine(onset.Crossing(**{**crossing.__dict__}), WithoutPencil(problem), problem.B_ref)
        assert newton.refined and brent.refined
        # sigma(K) is known to the eigenvalue's accuracy (a few 1e-13 of |lambda| here), which sets
        # how well any two root finders on it can agree: to a few 1e-12 in U
        assert newton.U == pytest.approx(brent.U, rel=1e-11)
        assert newton.omega == pytest.approx(brent.omega, rel=1e-11)
        # sigma is zero to the refined pair's own error (ERROR_SAFETY times its estimate)
        lam = newton.sigma + 1j * newton.omega
        error = pair_error(*problem.matrices(newton.K), lam, newton.vector)[1]
        assert abs(newton.sigma) <= max(ERROR_SAFETY * error, 1e-13 * newton.omega)
    np.testing.assert_allclose(np.sort(result.onsets["U"]), np.sort([
        onset.refine(onset.Crossing(**{**c.__dict__}), problem, problem.B_ref).U for c in crossings]), rtol=1e-11)


def test_the_onsets_agree_with_the_dense_solvers():
    model = cantilever(30)
    grid = np.geomspace(0.3, 2.0, 20)  # steps of 10.5 %, as the default grid's: continued
    dense = direct(model, damping=0.005, K=grid, solver="dense")
    sparse = direct(model, damping=0.005, K=grid, solver="sparse")
    assert sparse.problem.counts["continued"] > 0
    columns = ["branch", "mode", "kind"]
    assert sparse.onsets[columns].equals(dense.onsets[columns])
    np.testing.assert_allclose(sparse.onsets["U"], dense.onsets["U"], rtol=1e-10)
    np.testing.assert_allclose(sparse.onsets["omega"], dense.onsets["omega"], rtol=1e-10)


def test_a_resolve_block_continues_from_the_solved_end_of_its_interval(problem):
    """A re-solve's K subdivide an interval of the grid whose ends are solved: its block continues
    from the lower end (an anchor) instead of searching its first K, and finds the same roots."""
    grid = problem.solve(BLOCK[:2])  # the two ends of an interval, each solved cold
    inside = np.geomspace(BLOCK[0], BLOCK[1], 5)[1:-1]
    cold, cold_counts = problem.solve_block(inside)
    anchors = problem.anchors(inside, grid)
    assert np.array_equal(anchors.K, BLOCK[:1])
    warm, counts = problem.solve_block(inside, anchors)
    assert cold_counts["arpack"] == 1 and counts["arpack"] == 0 and counts["continued"] == len(inside)
    np.testing.assert_allclose(warm.lam, cold.lam, rtol=1e-10, atol=0)
    reference = arnoldi_roots(problem, inside)
    for j in range(len(inside)):
        np.testing.assert_allclose(warm.lam[j], reference[j][0], rtol=1e-10, atol=0)


def test_each_subdivided_interval_of_a_resolve_block_starts_from_its_own_end(problem):
    """A block joining the subdivisions of two intervals far apart continues each from the lower
    end of its own interval, never across the gap (MAX_K_STEP), and only from the nearest end."""
    grid = problem.solve(np.array([BLOCK[0], BLOCK[1], BLOCK[5], BLOCK[6]]))
    block = np.concatenate([np.geomspace(BLOCK[0], BLOCK[1], 4)[1:-1], np.geomspace(BLOCK[5], BLOCK[6], 4)[1:-1]])
    anchors = problem.anchors(block, grid)
    assert np.array_equal(anchors.K, [BLOCK[0], BLOCK[5]])
    warm, counts = problem.solve_block(block, anchors)
    assert counts["arpack"] == 0
    reference = arnoldi_roots(problem, block)
    for j in range(len(block)):
        np.testing.assert_allclose(warm.lam[j], reference[j][0], rtol=1e-10, atol=0)
    # no anchor where the block's own K before is nearer, none below the lowest solved K
    assert problem.anchors(np.array([BLOCK[0] / 2]), grid) is None
    assert problem.anchors(np.geomspace(BLOCK[0], BLOCK[1], 4)[1:-1], grid).K.tolist() == [BLOCK[0]]


@pytest.mark.parametrize("relative", [1e-11, 1e-10])
def test_newton_stops_where_round_off_makes_its_steps_wander(problem, relative):
    """Each LU of ``T(lambda) + E`` with ``||E|| = relative ||T||`` fresh (a backward-stable LU of a model
    whose stiff DOFs make its roots sensitive, as a fine mesh does): the steps wander at ~1e-7 of the
    root, above STAGNATION; Newton stops there (:func:`.eigen.wandering`) instead of taking all its
    factorizations and giving up (which sent each crossing of such a model to a second Newton)."""
    import scipy.sparse.linalg as spla

    k = 0.8
    lam_p, shapes = block_inputs(problem, np.array([k]))
    exact = problem.arnoldi.solve(k, lam_p[0], shapes[0])
    mass_values = problem.pencil.mass_values(k)
    mats, _ = problem.pencil.coefficients(k, mass_values)
    rng = np.random.default_rng(0)
    for b in (0, 3):
        newton = PencilNewton(problem.pencil, mass_values)

        def perturbed(lam, newton=newton):
            T = (lam * lam * mats[0] + lam * mats[1] + mats[2]).tocsc()
            E = T.copy()
            E.data = rng.normal(size=E.nnz) + 1j * rng.normal(size=E.nnz)
            newton.lu = spla.splu((T + relative * np.linalg.norm(T.data) / np.linalg.norm(E.data) * E).tocsc())
            newton.factorizations += 1
            return newton.lu

        newton.factorize = perturbed
        lam, _, _ = newton.solve(exact[0][b] * (1 + 1e-4j), exact[1][:, b], iterations=30)
        assert newton.factorizations <= 10
        assert abs(lam - exact[0][b]) <= 1e-6 * abs(exact[0][b])
