"""The eigen-solve of Eq. (14): the batched companion form and Newton's single-pair refinement."""

import io
import sys

import numpy as np
import pytest
from test_flutter_direct import cantilever

from flutterlab.flutter.eigen import newton_eigenpair, solve_companion, sweep
from flutterlab.flutter import eigen as eigen_module


def random_pencil(n, seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    mass = a @ a.T + n * np.eye(n) + 0.1j * rng.normal(size=(n, n))
    b = rng.normal(size=(n, n))
    stiffness = b @ b.T + n * np.eye(n)
    damping = 0.01 * np.eye(n)
    return mass, damping, stiffness


@pytest.mark.parametrize("seed", range(3))
def test_companion_roots_satisfy_the_quadratic_eigenproblem(seed):
    mass, damping, stiffness = random_pencil(12, seed)
    lam, delta = solve_companion(mass[None], damping, stiffness)
    for l, x in zip(lam[0], delta[0].T):
        residual = (l * l * mass + l * damping + stiffness) @ x
        assert np.linalg.norm(residual) < 1e-9 * np.linalg.norm(stiffness)
    assert np.all(lam[0].imag > 0) and np.all(np.diff(lam[0].imag) >= 0)


@pytest.mark.parametrize("seed", range(3))
def test_newton_converges_to_the_nearest_eigenpair_from_a_perturbed_guess(seed):
    mass, damping, stiffness = random_pencil(12, seed)
    lam, delta = solve_companion(mass[None], damping, stiffness)
    rng = np.random.default_rng(seed + 10)
    for b in (0, 5, 11):
        guess_lam = lam[0, b] * (1 + 1e-3)
        guess_vec = delta[0, :, b] + 1e-3 * rng.normal(size=12)
        refined_lam, refined_vec = newton_eigenpair(mass, damping, stiffness, guess_lam, guess_vec)
        assert refined_lam == pytest.approx(lam[0, b], rel=1e-11)
        assert abs(np.vdot(refined_vec, delta[0, :, b])) == pytest.approx(1.0, abs=1e-9)


def test_newton_reports_failure_instead_of_a_wrong_answer():
    mass, damping, stiffness = random_pencil(6, 0)
    # a zero starting vector cannot be normalized: no answer rather than nonsense
    assert newton_eigenpair(mass, damping, stiffness, 1j, np.zeros(6)) is None


class _Terminal(io.StringIO):
    """A captured stderr that says it is a terminal."""

    def isatty(self):
        return True


@pytest.fixture(scope="module")
def small_direct_problem():
    from flutterlab.flutter.direct import direct_problem

    problem, _ = direct_problem(cantilever(2), damping=0.01, solver="dense")
    return problem


@pytest.mark.parametrize("progress, terminal, chunk, K, shown", [
    (True, True, 1, [0.2, 0.5, 1.0], True),  # a sweep on a terminal: the bar
    (True, False, 1, [0.2, 0.5, 1.0], False),  # stderr redirected to a file or a pipe (a log, CI): no bar
    (False, True, 1, [0.2, 0.5, 1.0], False),  # progress=False (the command's --quiet): no bar
    (True, True, None, [0.5], False),  # one block: nothing to show progress over
])
def test_direct_sweep_shows_a_progress_bar_only_over_several_blocks_on_a_terminal(
        small_direct_problem, monkeypatch, progress, terminal, chunk, K, shown):
    problem = small_direct_problem
    K = np.array(K)
    quiet = sweep(problem, K, chunk=chunk)
    stderr = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", stderr)
    monkeypatch.setattr(problem, "progress", progress)
    monkeypatch.setattr(eigen_module, "PROGRESS_DELAY", 0.0)  # draw at once: this sweep takes milliseconds
    eigen = sweep(problem, K, chunk=chunk)
    bar = f"direct, {problem.n} DOFs"
    assert (bar in stderr.getvalue()) is shown
    if shown:
        assert f"0/{len(K)}" in stderr.getvalue()  # tqdm's first render: no K solved yet
    else:
        assert stderr.getvalue() == ""
    # the bar only reports: the roots are those of the quiet sweep
    np.testing.assert_array_equal(eigen.lam, quiet.lam)


def test_a_quick_sweep_draws_no_bar_on_a_terminal(small_direct_problem, monkeypatch):
    """The bar waits PROGRESS_DELAY seconds (issue 23: on runs longer than a few seconds): a sweep
    that ends before draws nothing."""
    problem = small_direct_problem
    stderr = _Terminal()
    monkeypatch.setattr(sys, "stderr", stderr)
    monkeypatch.setattr(problem, "progress", True)
    monkeypatch.setattr(eigen_module, "PROGRESS_DELAY", 3600.0)
    sweep(problem, np.array([0.2, 0.5, 1.0]), chunk=1)
    assert stderr.getvalue() == ""


def test_newton_gives_the_same_bits_from_a_strided_start_as_from_a_contiguous_one():
    """A branch's vector at a grid point is a column of the tracked stack (a strided view) where the
    analysis runs, and a contiguous copy on a cluster's worker: the refined root must not depend on
    which (BLAS sums a strided dot product in another order), or a crossing refined on a worker would
    differ from the serial one in its last bits."""
    mass, damping, stiffness = random_pencil(300, 4)
    lam, delta = solve_companion(mass[None], damping, stiffness, n_keep=5)
    tracked = np.repeat(delta[0][:, :, None] + 1e-4 * np.cos(np.arange(300))[:, None, None], 7, axis=2)
    start = tracked[:, 2, 3]  # as the tracking's vectors[j][:, b]: strided by 7 * 5 elements
    assert not start.flags.c_contiguous
    guess = lam[0, 2] * (1 + 1e-4)
    from_view = newton_eigenpair(mass, damping, stiffness, guess, start)
    from_copy = newton_eigenpair(mass, damping, stiffness, guess, np.array(start, order="C"))
    assert from_view[0] == from_copy[0]
    np.testing.assert_array_equal(from_view[1], from_copy[1])


def _round_off_of_a_stiff_model(monkeypatch, relative=1e-12, seed=0):
    """A 2-DOF pencil with a DOF 1e5 times stiffer than the low root's, and ``eigen._solver`` replaced by
    one that solves with ``T + E``, ``||E|| = relative ||T||`` fresh at every factorization: a backward-
    stable LU of a model whose stiff DOFs make the low root sensitive (``eps kappa``), as a fine mesh
    does.  Returns the pencil, its exact low root and the list the factorizations are counted in."""
    mass, damping, stiffness = np.eye(2), 0.02 * np.eye(2), np.diag([1.0, 1e5])
    stiffness[0, 1] = stiffness[1, 0] = 10.0
    lam, delta = solve_companion(mass[None], damping, stiffness)
    low = int(np.argmin(np.abs(lam[0])))
    rng = np.random.default_rng(seed)
    exact_solver, factorizations = eigen_module._solver, []

    def perturbed(T):
        factorizations.append(1)
        E = rng.normal(size=T.shape) + 1j * rng.normal(size=T.shape)
        return exact_solver(T + relative * np.linalg.norm(T) / np.linalg.norm(E) * E)

    monkeypatch.setattr(eigen_module, "_solver", perturbed)
    return (mass, damping, stiffness), (lam[0, low], delta[0, :, low]), factorizations


@pytest.mark.parametrize("seed", range(3))
def test_newton_stops_where_round_off_makes_its_steps_wander(monkeypatch, seed):
    # the root is then determined to |E| ||K|| / |x^H T' x| ~ 5e-8 relative, above STAGNATION: the steps
    # wander at that level, and each further factorization is wasted (all 30 were taken)
    pencil, (lam, x), factorizations = _round_off_of_a_stiff_model(monkeypatch, seed=seed)
    refined_lam, refined_vec = newton_eigenpair(*pencil, lam * (1 + 1e-3), x + 1e-3)
    assert len(factorizations) <= 10
    assert abs(refined_lam - lam) <= 1e-6 * abs(lam)
    assert abs(np.vdot(refined_vec, x / np.linalg.norm(x))) == pytest.approx(1.0, abs=1e-9)


def test_wandering_steps_are_told_from_converging_ones():
    from flutterlab.flutter.eigen import WANDERING, wandering

    assert not wandering([1e-3, 1e-6, 1e-12], 1.0)                      # quadratic
    assert not wandering([0.75 ** k * 1e-7 for k in range(20)], 1.0)    # linear: halves in three steps
    assert not wandering([0.5 ** k * 1e-7 for k in range(20)], 1.0)     # a double root's rate
    assert wandering([2e-8, 1e-8, 1.5e-8, 7e-8, 4e-8], 1.0)             # the fine-meshed bridge's steps
    assert not wandering([2e-8, 0.9e-8, 1.5e-8, 7e-8], 1.0)             # halved within the last three
    assert not wandering([0.5 * WANDERING, 2 * WANDERING, WANDERING, 3 * WANDERING, WANDERING], 1.0)  # too large
    assert wandering([2e-2, 1e-2, 1.5e-2, 7e-2, 4e-2], 1e5)             # relative to the root's size
