r"""The flutter eigenproblem at fixed reduced frequency, and the K loop around it.

At a fixed reduced frequency ``K`` the equation of motion (13),
``M q'' + C q' + K_s q = omega^2 A_ae(K) q``, with ``q = Delta e^{lambda t}`` and
``omega^2 = -lambda^2`` (exact on the flutter boundary, where ``lambda = i omega``),
becomes the quadratic eigenproblem of Eq. (14):

.. math::  [\lambda^2 (M + A_{ae}(K)) + \lambda C + K_s]\,\Delta = 0 .

Eqs. (16)-(17) write it as a 2n x 2n generalized eigenproblem.  Factoring
``M + A_ae`` turns it into the standard (companion) problem

.. math::  \lambda \begin{bmatrix}\lambda\Delta\\ \Delta\end{bmatrix} =
    \begin{bmatrix} -(M+A_{ae})^{-1}C & -(M+A_{ae})^{-1}K_s \\ I & 0\end{bmatrix}
    \begin{bmatrix}\lambda\Delta\\ \Delta\end{bmatrix},

which numpy solves for a whole stack of K at once (:func:`companion_roots`, the dense
solver: every root, ``(2n)^3`` per K, for small models and as the reference).  Because
``A_ae`` is complex the 2n eigenvalues are not exact conjugate pairs.

Which roots are branches.  The multi-mode problem keeps the n oscillatory roots of lowest
frequency (:func:`solve_companion`; its followed modes are damped below OVERDAMPED_RATIO).  The direct problem has overdamped roots on the real axis (the
stiffness-proportional damping of the axial modes) and hundreds of stay and pylon roots: its
branches are the roots that continue the followed natural modes, matched by frequency and
shape to the reduced problem on those modes (:func:`.matching.select_continuing`), never chosen by an
oscillation threshold.  The sparse strategies (:mod:`.projected`, :mod:`.arnoldi`) compute only the roots near them.

Every root carries an error estimate (:func:`.sparse.error_estimate`): a damping within it of
zero is round-off and carries no sign (``analysis``).  Refinement uses Newton's method on one
eigenpair (:func:`newton_eigenpair`, one factorization per step, sparse for the direct
problem).  :func:`left_eigenvector` gives ``y^H T(lambda) = 0`` for sensitivity analyses.

This module keeps the eigen-solve apart from the K loop (:func:`sweep`): a problem with a
``solve(K)`` method (the direct one, dense or sparse) solves itself.
"""

from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ModelError
from .sparse import RESIDUAL_TOLERANCE, SolverError, backward_error, error_estimate, factorize

#: A root is oscillatory when omega exceeds this fraction of |lambda| (damping ratio below ~1).
OSCILLATORY = 1e-6
#: Structural modes damped beyond this ratio are kept in the equations but not followed as
#: branches: their roots approach the real axis and cannot flutter.
OVERDAMPED_RATIO = 0.5


@dataclass
class Eigen:
    """Eigen-solutions on a grid of reduced frequencies.

    ``lam`` (nK, n) complex eigenvalues ``sigma + i omega`` with ``omega > 0``;
    ``vectors`` (nK, n_dof, n) the matching ``Delta`` with unit 2-norm columns;
    ``error`` (nK, n) a bound on each eigenvalue's error (:func:`.sparse.error_estimate`),
    below which a damping is round-off (zeros when the solver gives none).
    Column order is the solver's, not a branch identity (see ``tracking``).
    """

    K: np.ndarray
    lam: np.ndarray
    vectors: np.ndarray
    error: np.ndarray | None = None

    def __post_init__(self):
        if self.error is None:
            self.error = np.zeros(self.lam.shape)

    def last_between(self, after: float, K: float) -> int | None:
        """The index of the last of these K (sorted) strictly between ``after`` and ``K``, or None:
        the anchor a block's K continues from (:meth:`.direct.DirectProblem.anchors`)."""
        inside = np.flatnonzero((self.K > after) & (self.K < K))
        return int(inside[-1]) if inside.size else None

    def take(self, index) -> "Eigen":
        return Eigen(self.K[index], self.lam[index], self.vectors[index], self.error[index])

    @staticmethod
    def concatenate(parts) -> "Eigen":
        return Eigen(
            np.concatenate([p.K for p in parts]),
            np.concatenate([p.lam for p in parts]),
            np.concatenate([p.vectors for p in parts]),
            np.concatenate([p.error for p in parts]),
        )


def companion_roots(mass, damping, stiffness) -> tuple[np.ndarray, np.ndarray]:
    """All 2n roots of Eq. (14), batched over the stack ``mass`` (nK, n, n): ``lam`` (nK, 2n),
    ``Delta`` (nK, n, 2n) with unit columns (the lower half of the companion eigenvector)."""
    mass = np.asarray(mass)
    n = mass.shape[-1]
    rhs = np.concatenate([damping, stiffness], axis=1).astype(mass.dtype)
    try:
        reduced = np.linalg.solve(mass, np.broadcast_to(rhs, mass.shape[:-2] + rhs.shape))
    except np.linalg.LinAlgError:
        raise ModelError(
            "M + A_ae is singular at some reduced frequency: the structure has DOFs without mass "
            "(condense them out or give them mass)"
        ) from None
    state = np.zeros(mass.shape[:-2] + (2 * n, 2 * n), dtype=reduced.dtype)
    state[..., :n, :] = -reduced
    state[..., n:, :n] = np.eye(n)
    lam, vec = np.linalg.eig(state)
    delta = vec[..., n:, :]
    delta /= np.linalg.norm(delta, axis=-2, keepdims=True)
    return lam, delta


def dense_errors(mass, damping, stiffness, lam, delta) -> np.ndarray:
    """:func:`.sparse.error_estimate` of the roots ``lam`` (nK, m), ``delta`` (nK, n, m), batched."""
    mass = np.asarray(mass)
    Mx = mass @ delta
    Cx = damping @ delta
    R = Mx * lam[:, None, :] ** 2 + Cx * lam[:, None, :] + stiffness @ delta
    derivative = np.abs(np.einsum("kij,kij->kj", delta.conj(), 2 * lam[:, None, :] * Mx + Cx))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(np.einsum("kij,kij->kj", delta.conj(), R)) / derivative


def solve_companion(mass, damping, stiffness, n_keep=None) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs of ``lambda^2 mass + lambda damping + stiffness`` (Eq. 14), batched.

    ``mass`` is (nK, n, n) complex (``M + A_ae(K)``); ``damping`` and ``stiffness``
    are (n, n) real, shared by every K.  Returns ``lam`` (nK, n_keep) sorted by
    increasing ``omega`` and ``Delta`` (nK, n, n_keep) with unit columns: the
    ``n_keep`` (default n) oscillatory roots (``omega > 0``) of lowest frequency.
    """
    mass = np.asarray(mass)
    n = mass.shape[-1]
    n_keep = n if n_keep is None else n_keep
    lam, delta = companion_roots(mass, damping, stiffness)
    # oscillatory roots (omega > 0) by increasing frequency first; then, only if too few, the
    # roots nearest to oscillating (overdamped pairs lie on the real axis)
    oscillatory = lam.imag > OSCILLATORY * np.abs(lam)
    key = np.where(oscillatory, lam.imag, np.finfo(float).max / 4 - lam.imag)
    keep = np.argsort(key, axis=-1)[..., :n_keep]
    lam = np.take_along_axis(lam, keep, axis=-1)
    delta = np.take_along_axis(delta, keep[..., None, :], axis=-1)
    return lam, delta


#: A sweep's progress bar appears only once the sweep has run this long (s): a run of a few
#: seconds or more shows it, a quick one never draws (issue 23; tqdm's ``delay``).
PROGRESS_DELAY = 2.0


def _progress(blocks, problem):
    """The blocks, with a tqdm bar over their K once the sweep has run PROGRESS_DELAY seconds:
    only for a problem whose ``progress`` is on (the direct one unless ``progress=False``, the
    command's ``--quiet``), over several blocks, and with stderr on a terminal (not in tests, logs
    or pipes)."""
    if not (getattr(problem, "progress", False) and len(blocks) > 1 and sys.stderr.isatty()):
        yield from blocks
        return
    from tqdm import tqdm

    with tqdm(total=sum(len(b) for b in blocks), desc=f"direct, {getattr(problem, 'n', '')} DOFs", unit=" K",
              leave=False, delay=PROGRESS_DELAY, file=sys.stderr) as bar:
        for block in blocks:
            yield block
            bar.update(len(block))


def _solve_block(problem, task):
    block, anchors = task
    return problem.solve_block(block, anchors)


def sweep(problem, K, chunk=None, pool=None, known=None) -> Eigen:
    """The K loop: solve Eq. (14) for each block of K.

    A problem with a ``solve(K_block) -> Eigen`` method (the direct problem, dense or sparse)
    solves itself; otherwise ``problem`` provides ``mass_stack(K) -> (nK, n, n)``,
    ``damping``, ``stiffness``, ``chunk`` (how many K to hold in memory at once) and
    ``n_branches`` (how many roots to follow, None for all), solved by :func:`solve_companion`.

    ``pool`` (a :class:`flutterlab.cluster.Pool` holding ``problem``): a problem with
    ``blocks(K)`` and ``solve_block(K_block) -> (Eigen, counts)`` (the direct one) has its
    blocks solved as the pool's tasks, on a cluster's workers, and gets their counts.

    ``known``: the roots of earlier sweeps (an :class:`Eigen`), which the direct problem's blocks may
    continue from (``problem.anchors(block, known)``: they travel with the block, serially as on a
    cluster, so that a block's roots are the same wherever it runs).
    """
    K = np.asarray(K, dtype=float)
    if pool is not None and hasattr(problem, "solve_block"):
        tasks = [(block, _anchors(problem, block, known)) for block in problem.blocks(K)]
        solved = pool.map(_solve_block, tasks, name="flutterlab-sweep")
        for _, counts in solved:
            problem.add_counts(counts)
        parts = [eigen for eigen, _ in solved]
        return Eigen.concatenate(parts) if len(parts) != 1 else parts[0]
    if chunk is None and hasattr(problem, "blocks"):
        blocks = problem.blocks(K)
    else:
        chunk = chunk or getattr(problem, "chunk", len(K)) or len(K)
        blocks = [K[start:start + chunk] for start in range(0, len(K), chunk)]
    parts = []
    for block in _progress(blocks, problem):
        if hasattr(problem, "solve"):
            parts.append(problem.solve(block, _anchors(problem, block, known)))
            continue
        mass = problem.mass_stack(block)
        lam, vec = solve_companion(mass, problem.damping, problem.stiffness,
                                   getattr(problem, "n_branches", None))
        parts.append(Eigen(block, lam, vec, dense_errors(mass, problem.damping, problem.stiffness, lam, vec)))
    return Eigen.concatenate(parts) if len(parts) != 1 else parts[0]


def _anchors(problem, block, known):
    return problem.anchors(block, known) if known is not None and hasattr(problem, "anchors") else None


def problem_matrices(problem, K: float):
    """``(M + A_ae(K), C, K_s)`` of a problem at one K: sparse for the direct problem, else dense."""
    if hasattr(problem, "matrices"):
        return problem.matrices(K)
    return problem.mass_stack(np.array([K]))[0], problem.damping, problem.stiffness


def _norm(matrix) -> float:
    return float(spla.norm(matrix) if sp.issparse(matrix) else np.linalg.norm(matrix))


def _solver(T):
    """A solve function for ``T u = b`` (and ``T^H u = b`` with ``adjoint=True``); None if singular."""
    if sp.issparse(T):
        lu = factorize(T)
        if lu is None:
            return None
        return lambda b, adjoint=False: lu.solve(b, trans="H" if adjoint else "N")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", la.LinAlgWarning)  # exactly singular: checked below
            lu = la.lu_factor(T, check_finite=False)
    except (ValueError, la.LinAlgError):
        return None
    if np.any(np.diag(lu[0]) == 0):
        return None
    return lambda b, adjoint=False: la.lu_solve(lu, b, trans=2 if adjoint else 0, check_finite=False)


def pair_error(mass, damping, stiffness, lam, x) -> tuple[float, float]:
    """``(backward error, eigenvalue error estimate)`` of one pair of Eq. (14) (see :mod:`.sparse`)."""
    mats, norms = (mass, damping, stiffness), tuple(_norm(m) for m in (mass, damping, stiffness))
    X = np.asarray(x).reshape(-1, 1)
    eta = backward_error(mats, norms, np.array([lam]), X)
    return float(eta[0]), float(error_estimate(mats, np.array([lam]), X)[0])


#: Newton's iteration on one eigenpair stops when the eigenvalue moves by less than this
#: (relative) or its backward error reaches round-off, and gives up after NEWTON_ITERATIONS steps.
NEWTON_TOLERANCE = 1e-13
NEWTON_ITERATIONS = 30
#: A step below this (relative) that no longer halves is round-off: Newton has converged.
STAGNATION = 1e-8
#: Where round-off determines a root more coarsely than STAGNATION, Newton's steps wander at that level
#: instead: a fine mesh's stiff axial and rotational DOFs make ``eps kappa`` of the low roots reach
#: 1e-7 (measured on the 4-pylon bridge meshed 32 times finer than the paper's: steps of 1e-9 to 5e-7
#: relative at random, backward error 1e-21, for all 30 iterations).  Newton has then converged once
#: WANDERING_STEPS steps in a row, each below WANDERING (relative), made no progress: none is below half
#: the least step before them.  A convergent iteration halves its least step in three steps unless it
#: converges linearly at a rate above 0.8 (a root of multiplicity two converges at 0.5).
WANDERING = 1e-6
WANDERING_STEPS = 3


def wandering(steps, scale) -> bool:
    """Newton's steps (their sizes, in order) wander at round-off: the last WANDERING_STEPS are each
    below ``WANDERING * scale`` and none is below half the least step before them."""
    if len(steps) <= WANDERING_STEPS:
        return False
    tail = steps[-WANDERING_STEPS:]
    least = min(steps[:-WANDERING_STEPS])
    return max(tail) < WANDERING * scale and min(tail) >= 0.5 * least


def newton_start(vector):
    """``(v, x)``: the start ``v`` of Ruhe's iteration and ``x = v / v^H v`` (so ``v^H x = 1``), or None
    for a zero or non-finite vector.  ``v`` is a contiguous copy: a column of the tracked vectors is a
    strided view, and BLAS sums a strided dot product in another order than a contiguous one, so the
    refined root would depend on where its start came from (serially a view, on a cluster's worker a
    copy) by a few units of round-off."""
    v = np.ascontiguousarray(vector, dtype=complex)
    norm = v.conj() @ v
    if not (np.isfinite(norm) and abs(norm) > 0):
        return None
    return v, v / norm


def newton_eigenpair(mass, damping, stiffness, lam, vector):
    r"""One eigenpair of ``T(lambda) = lambda^2 mass + lambda damping + stiffness`` near a guess.

    Newton's method on ``T(lambda) x = 0`` with the normalization ``v^H x = 1``
    (``v`` the starting vector), i.e. nonlinear inverse iteration
    (Ruhe, SIAM J. Numer. Anal. 10, 1973):

    .. math::  T(\lambda_k) u = T'(\lambda_k) x_k,\quad
               \lambda_{k+1} = \lambda_k - \frac{v^H x_k}{v^H u},\quad
               x_{k+1} = \frac{u}{v^H u},\qquad T'(\lambda) = 2\lambda\,\mathrm{mass} + \mathrm{damping}.

    One factorization per step (sparse LU when the matrices are sparse, dense LU otherwise)
    instead of a full eigen-decomposition: what makes refining a crossing of a large model
    cheap.  Converges quadratically near a simple eigenvalue; it stops when the step falls
    below NEWTON_TOLERANCE (relative) or stagnates at round-off.  Returns
    ``(lambda, x)`` with ``x`` of unit 2-norm, or None when it does not converge to a
    residual below :data:`.sparse.RESIDUAL_TOLERANCE`.
    """
    start = newton_start(vector)
    if start is None:
        return None
    v, x = start
    lam = complex(lam)
    previous, steps = np.inf, []
    for iteration in range(NEWTON_ITERATIONS):
        solve = _solver(lam * lam * mass + lam * damping + stiffness)
        if solve is None:
            break  # lam is (numerically) an eigenvalue already
        u = solve((2 * lam * mass + damping) @ x)
        denominator = v.conj() @ u
        if denominator == 0 or not np.isfinite(denominator):
            return None
        step = (v.conj() @ x) / denominator
        lam -= step
        x = u / denominator
        scale = max(abs(lam), 1.0)
        if abs(step) <= NEWTON_TOLERANCE * scale:
            break
        # stagnation at the attainable accuracy (round-off of the factorization): stop there
        if iteration >= 2 and abs(step) < STAGNATION * scale and abs(step) > 0.5 * previous:
            break
        steps.append(abs(step))
        if wandering(steps, scale):
            break
        previous = abs(step)
    if not np.all(np.isfinite(x)) or pair_error(mass, damping, stiffness, lam, x)[0] > RESIDUAL_TOLERANCE:
        return None
    return lam, x / np.linalg.norm(x)


#: Inverse-iteration steps for a left eigenvector (each one solve with the factorized T^H).
LEFT_ITERATIONS = 3


def left_null_vector(T, start=None) -> np.ndarray:
    """``y`` (unit 2-norm) with ``y^H T = 0`` for a (numerically) singular ``T``: inverse iteration
    with one LU of ``T^H`` (scipy.sparse's ``splu`` for a sparse T, LAPACK's for a dense one).

    The one implementation of a left eigenvector (:func:`left_eigenvector` is it at a problem's
    ``T(lambda)``; :func:`flutterlab.sensitivity.left_eigenvector` is this function).  ``start``
    defaults to a fixed non-special vector.
    """
    n = T.shape[0]
    b = np.exp(1j * np.arange(n)) if start is None else np.asarray(start, dtype=complex)
    scale = max(abs(T).max(), np.finfo(float).tiny)
    if sp.issparse(T):
        TH = sp.csc_matrix(T.conj().T)
        try:
            solve = spla.splu(TH).solve
        except RuntimeError:  # exactly singular: shift by a rounding-sized amount
            solve = spla.splu(TH + 1e-14 * scale * sp.identity(n, format="csc")).solve
    else:
        TH = np.asarray(T).conj().T
        lu = la.lu_factor(TH, check_finite=False)
        if np.any(np.diag(lu[0]) == 0):  # exactly singular: shift by a rounding-sized amount
            lu = la.lu_factor(TH + 1e-14 * scale * np.eye(n), check_finite=False)
        solve = lambda rhs: la.lu_solve(lu, rhs, check_finite=False)  # noqa: E731
    y = b / np.linalg.norm(b)
    for _ in range(LEFT_ITERATIONS):
        y = solve(y)
        y /= np.linalg.norm(y)
    return y


def left_eigenvector(problem, K: float, lam: complex, x=None) -> np.ndarray:
    r"""The left eigenvector ``y`` of Eq. (14) at ``(K, lambda)``: ``y^H T(lambda) = 0``, unit 2-norm.

    :func:`left_null_vector` of ``T(lambda)`` (sparse for the direct problem): inverse iteration
    with one factorization of ``T(lambda)^H``, from ``conj(x)`` when the right eigenvector ``x``
    is given (exact for a complex-symmetric T).  ``problem`` is the one a solver built
    (:class:`.direct.DirectProblem` or :class:`.multimode.ModalProblem`), ``lam`` a refined
    eigenvalue (e.g. ``result.critical`` gives K and ``omega``; ``sigma`` is 0 at an onset).
    For the sensitivity of lambda to a parameter p:
    ``d lambda / dp = -(y^H (dT/dp) x) / (y^H T'(lambda) x)`` with ``T' = 2 lambda Mt + C``.
    """
    mass, damping, stiffness = problem_matrices(problem, K)
    lam = complex(lam)
    start = None if x is None else np.conj(np.asarray(x, dtype=complex))
    y = left_null_vector(lam * lam * mass + lam * damping + stiffness, start)
    if not np.all(np.isfinite(y)):
        raise SolverError(f"left eigenvector at K = {K:.6g}, lambda = {lam:.6g}: T(lambda) cannot be factored")
    return y
