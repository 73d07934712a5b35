r"""Where a branch's damping changes sign: the paper's step (4), then refined.

On a tracked branch, a sign change of ``sigma = Re(lambda)`` between ``K_{j-1}``
and ``K_j`` is first located by the paper's linear interpolation (step 4):

.. math::  K^f = \frac{\sigma_j K_{j-1} - \sigma_{j-1} K_j}{\sigma_j - \sigma_{j-1}},\qquad
           \omega^f = \frac{\sigma_j \omega_{j-1} - \sigma_{j-1} \omega_j}{\sigma_j - \sigma_{j-1}},
           \qquad U^f = B\,\omega^f / K^f,

and then refined by Newton's method on ``sigma(K)`` of the same branch, safeguarded by the
interval (:func:`refine`): the eigenvalue's derivative

.. math::  \frac{d\lambda}{dK} = -\frac{y^H \lambda^2 \frac{\partial A_{ae}}{\partial K} x}
           {y^H (2\lambda \tilde M + C) x}

(``x``, ``y`` the right and left eigenvectors; differentiating Eq. 14 at fixed lambda) gives the
step ``-sigma / Re(d lambda / dK)``; a step leaving the bracket of the sign change bisects it.
It converges quadratically from the interpolated K (three or four trial K, against seven to
eight for Brent's method to its K_TOLERANCE), and to a tighter tolerance
(:data:`NEWTON_K_TOLERANCE`).  Brent's method on the same function remains the fallback.  Each
trial K continues the one eigenpair of the branch: from the last trial, moved by its derivative,
else from the interval's end points (:func:`continue_pair`: Newton's method, one factorization
per step, from the eigenvalue interpolated in K; halving the step when Newton fails or leaves
the branch).  No trial re-solves the whole eigenproblem.  The refined value is independent of
the grid to the root finder's tolerance.

Only real crossings are refined: a damping within the solve's own error of zero is
set to zero before (``analysis``), so a neutral branch whose damping flips sign at
round-off makes none.

A crossing is an *onset* when the branch becomes unstable as the wind speed
increases (``d sigma / dU > 0`` across the interval) and a *restabilization*
otherwise.

A sign change of the tracked samples need not be a zero of one root's damping: where the
branch passes, between two grid points, from one root to another that it does not continue
(from ``sigma = -1.30`` at 10.8 rad/s to ``+0.13`` at 12.1 rad/s on a multi-pylon bridge), the
continued ``sigma(K)`` jumps across zero and the root finder ends on the jump, with ``|sigma|``
of the order of the jump.  Such a crossing is *unresolved* (kind ``"unresolved onset"`` or
``"unresolved restabilization"``): it keeps the paper's interpolation, it is never the critical
state, and the outcome's message says where it is (:func:`.result.summary_message`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .continuation import PencilNewton, polished_pair
from .eigen import newton_eigenpair, pair_error, problem_matrices
from .tracking import Tracked, mac_matrix

#: Tolerance of the refined reduced frequency (absolute, in K) of Brent's method (the fallback).
K_TOLERANCE = 1e-10
#: Newton's method on sigma(K) accepts a K once its step is below this (relative; the K after a
#: step below NEWTON_K_FINAL is accepted without another: its error is about the step squared).
NEWTON_K_TOLERANCE = 1e-13
NEWTON_K_FINAL = 1e-7
NEWTON_K_ITERATIONS = 12
#: ... and only where sigma is zero to this fraction of |lambda| (it reaches round-off): a
#: "crossing" where the continued branch jumps between two roots (a tracking discontinuity) has none,
#: and is left to Brent's method, which ends on the jump as before.
SIGMA_CONVERGED = 1e-9
#: A refined crossing whose |sigma| exceeds this fraction of |lambda| is no zero of one root's damping
#: but a jump of the continued branch between two roots (module docstring): unresolved.  A zero that
#: Brent's method brackets to K_TOLERANCE leaves |sigma| near |d sigma / dK| K_TOLERANCE, below 1e-9
#: |lambda| on every model shipped; the jumps seen leave 1e-2.
SIGMA_RESOLVED = 1e-6
#: The kind of an onset that is such a jump (:func:`unresolved`): what the tables and the verdict look for.
UNRESOLVED_ONSET = "unresolved onset"
#: SuperLU's options for the crossings' Newton (:func:`_pencil_newton`), which factorizes ``P T P^T`` in
#: the pencil's reverse Cuthill-McKee order: NATURAL keeps that order, equilibration and partial
#: pivoting stay on (without them, in the model's own order, the refinement lost accuracy on large
#: models).  Against SuperLU's own ordering (COLAMD), one LU of T at 7,834 / 15,862 DOFs (multi-pylon
#: bridges): L + U 101,409 / 208,264 nonzeros against 107,973 / 248,371, 10.5 / 21.7 ms against
#: 11.4 / 27.8 (CPU, least of 7); the crossings of a run 6.3 / 43.2 s against 6.2 / 45.9 (the same LU
#: counts; its solves cost about as much as before, and they are most of the rest).  The onsets moved
#: by at most 1.1e-9 relative: what they move by between OpenBLAS kernels with either ordering.
CROSSING_OPTIONS = {"permc_spec": "NATURAL"}
#: A Newton-continued eigenvector must correlate with the branch's by this much (MAC).
NEWTON_MAC = 0.9
#: Halvings of a continuation step before the continuation gives up.
CONTINUATION_HALVINGS = 6


@dataclass
class Crossing:
    branch: int
    kind: str  # "onset" or "restabilization"
    K_interp: float
    omega_interp: float
    U_interp: float
    K: float = np.nan
    omega: float = np.nan
    U: float = np.nan
    sigma: float = np.nan
    vector: np.ndarray | None = None
    interval: tuple[float, float] = (np.nan, np.nan)
    ends: tuple = ()  # ((lam0, x0), (lam1, x1)) at the interval's ends
    refined: bool = False
    jump_sigma: float = np.nan  # an unresolved crossing's: sigma where the root finder ended (a jump)

    @property
    def resolved(self) -> bool:
        """False for a jump of the tracked branch between two roots (:func:`unresolved`)."""
        return not self.kind.startswith("unresolved")


def sign_changes(sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(j, branch) of every interval [K_j, K_j+1] across which sigma changes sign.

    Exact zeros (numerically neutral points) carry no sign: a run ``-, 0, ..., 0, +``
    is one crossing, placed in the interval that ends on the first zero; ``-, 0, -``
    is none.
    """
    js, bs = [], []
    sign = np.sign(sigma)
    for b in range(sigma.shape[1]):
        nonzero = np.flatnonzero(sign[:, b])
        if nonzero.size < 2:
            continue
        flips = nonzero[:-1][sign[nonzero[:-1], b] != sign[nonzero[1:], b]]
        js.extend(flips.tolist())
        bs.extend([b] * flips.size)
    return np.asarray(js, dtype=int), np.asarray(bs, dtype=int)


def interpolated_crossings(tracked: Tracked, B_ref: float) -> list[Crossing]:
    """Every crossing of every branch (grid and local points), by the paper's linear interpolation."""
    crossings = []
    for b in range(tracked.lam.shape[1]):
        K, lam, vectors, _ = tracked.series(b)
        sigma, omega = lam.real, lam.imag
        U = B_ref * omega / K
        for j, _ in zip(*sign_changes(sigma[:, None])):
            if not (omega[j] > 0 and omega[j + 1] > 0):
                continue  # a root on the real axis does not oscillate: no flutter
            s0, s1 = sigma[j], sigma[j + 1]
            K_f = (s1 * K[j] - s0 * K[j + 1]) / (s1 - s0)
            w_f = (s1 * omega[j] - s0 * omega[j + 1]) / (s1 - s0)
            rising = (s1 - s0) * (U[j + 1] - U[j]) > 0
            crossings.append(
                Crossing(int(b), "onset" if rising else "restabilization", float(K_f), float(w_f),
                         float(B_ref * w_f / K_f), interval=(float(K[j]), float(K[j + 1])),
                         ends=((lam[j], vectors[j]), (lam[j + 1], vectors[j + 1])))
            )
    return crossings


def _pencil_newton(problem, K, lam_guess, reference):
    """Newton on the pencil's value arrays (:class:`.continuation.PencilNewton`) with
    :func:`.eigen.newton_eigenpair`'s iteration limit and residual check: ``((lam, x), newton)``,
    or ``(None, newton)``.  Its steps go on with a factorization while they shrink tenfold each
    (``reuse``, residual inverse iteration, as the sweep's): the three-span bridge's 23 crossings
    took 135 LUs instead of 221, their onsets within 1.2e-13 of plain Newton's."""
    pencil = problem.pencil
    mass_values = pencil.mass_values(float(K))
    newton = PencilNewton(pencil, mass_values, options=CROSSING_OPTIONS, banded=True)
    mats, norms = pencil.coefficients(float(K), mass_values)
    return polished_pair(newton, lam_guess, reference, mats, norms), newton


def _newton_on_branch(problem, K, lam_guess, reference, with_solver=False):
    """The branch's pair at K by Newton from ``lam_guess`` and the branch's ``reference`` vector, or
    None when Newton fails or leaves the branch (MAC below NEWTON_MAC); with ``with_solver`` also
    a :class:`.continuation.PencilNewton` holding a factorization near the pair (None for a problem
    without a pencil).

    The direct problem's T(lambda) is assembled from the pencil's value arrays (no sparse additions);
    where that Newton does not converge -- an eigenvalue determined only to round-off far above
    NEWTON_TOLERANCE, where the steps stagnate at random -- :func:`.eigen.newton_eigenpair`, as before.
    """
    reference = np.ascontiguousarray(reference, dtype=complex)  # the same bits from a view or a copy
    solver = None
    if hasattr(problem, "pencil"):
        pair, solver = _pencil_newton(problem, K, lam_guess, reference)
        if pair is None:
            pair = newton_eigenpair(*problem_matrices(problem, K), lam_guess, reference)
            if pair is not None and with_solver:
                solver.lu = None  # the left vector of the derivative: a factorization at the pair
    else:
        pair = newton_eigenpair(*problem_matrices(problem, K), lam_guess, reference)
    if pair is None or not pair[0].imag > 0:
        return None
    if mac_matrix(reference[:, None] / np.linalg.norm(reference), pair[1][:, None])[0, 0] < NEWTON_MAC:
        return None
    return (pair, solver) if with_solver else pair


def continue_pair(problem, start, end, K, depth=CONTINUATION_HALVINGS):
    """The branch's eigenpair at K in [K0, K1], continued from ``start = (K0, lam0, x0)``, ``end = (K1, ...)``.

    Newton from the eigenvalue interpolated linearly in K and the nearer end's vector;
    when it fails or its vector no longer correlates with the branch's (MAC below NEWTON_MAC),
    the step is halved: continue to the midpoint of the nearer end and K first.  Returns
    ``(lam, x)`` or None after CONTINUATION_HALVINGS halvings.
    """
    (K0, lam0, x0), (K1, lam1, x1) = start, end
    t = (K - K0) / (K1 - K0)
    near, far = (start, end) if t < 0.5 else (end, start)
    pair = _newton_on_branch(problem, K, lam0 + t * (lam1 - lam0), near[2])
    if pair is not None or depth == 0:
        return pair
    middle = 0.5 * (near[0] + K)
    step = continue_pair(problem, start, end, middle, depth - 1)
    if step is None:
        return None
    inner = (middle, step[0], step[1])
    return continue_pair(problem, *((inner, far) if middle < far[0] else (far, inner)), K, depth - 1)


def eigenvalue_derivative(problem, K, lam, x, solver) -> complex:
    r"""``d lambda / dK`` of the pair ``(lam, x)`` at K (module docstring): the left vector from the
    Newton solver's last factorization, ``dA_ae / dK`` from the pencil (a central difference)."""
    pencil = problem.pencil
    y = solver.left_vector(lam, x)
    mats, _ = pencil.coefficients(float(K), solver.mass_values)
    dmass = pencil.matrix(pencil.mass_derivative_values(float(K)))
    numerator = y.conj() @ (dmass @ x) * lam * lam
    denominator = y.conj() @ (2 * lam * (mats[0] @ x) + mats[1] @ x)
    return complex(-numerator / denominator)


def _newton_in_K(crossing, problem, found):
    """Newton's method on sigma(K) in the crossing's interval (module docstring): ``K_f`` with
    ``found[K_f]`` its pair, or None (the branch could not be continued: Brent's method then)."""
    K0, K1 = crossing.interval
    (lam0, vec0), (lam1, vec1) = crossing.ends
    start, end = (K0, lam0, vec0), (K1, lam1, vec1)
    low, high = (K0, lam0.real), (K1, lam1.real)  # the bracket: sigma changes sign between them
    K, last = crossing.K_interp, None
    if not K0 < K < K1:
        K = 0.5 * (K0 + K1)
    for _ in range(NEWTON_K_ITERATIONS):
        result = None
        if last is not None:  # from the last trial, moved along the branch by its derivative
            result = _newton_on_branch(problem, K, last[1] + last[3] * (K - last[0]), last[2], with_solver=True)
        if result is None:
            pair = continue_pair(problem, start, end, K)
            if pair is None:
                return None
            # the factorization for the derivative's left vector: at the pair itself
            result = _newton_on_branch(problem, K, pair[0], pair[1], with_solver=True)
            if result is None:
                return None
        (lam, x), solver = result
        found[K] = (lam, x)
        derivative = eigenvalue_derivative(problem, K, lam, x, solver)
        sigma = lam.real
        if sigma == 0:
            return K
        if np.sign(sigma) == np.sign(low[1]):
            low = (K, sigma)
        else:
            high = (K, sigma)
        step = -sigma / derivative.real if derivative.real != 0 else np.inf
        if abs(step) <= NEWTON_K_TOLERANCE * K:
            return K if abs(sigma) <= SIGMA_CONVERGED * abs(lam) else None
        lo, hi = sorted((low[0], high[0]))
        following = K + step
        if not lo < following < hi:
            following, step = 0.5 * (lo + hi), np.inf  # the step leaves the bracket: bisect
        last = (K, lam, x, derivative)
        if abs(step) <= NEWTON_K_FINAL * K:
            # the step is the error of K to first order: after it, what is left is about its square
            result = _newton_on_branch(problem, following, lam + derivative * step, x, with_solver=True)
            if result is not None and abs(result[0][0].real) <= SIGMA_CONVERGED * abs(result[0][0]):
                found[following] = result[0]
                return following
        K = following
    return None


def refine(crossing: Crossing, problem, B_ref: float) -> Crossing:
    """Newton's method on sigma(K) of ``crossing.branch`` in its interval (Brent's where it fails),
    by continuation; with a problem without a pencil (the multi-mode one), Brent's method."""
    K0, K1 = crossing.interval
    (lam0, vec0), (lam1, vec1) = crossing.ends
    start, end = (K0, lam0, vec0), (K1, lam1, vec1)
    found = {K0: (lam0, vec0), K1: (lam1, vec1)}

    class Lost(Exception):
        pass

    def branch_sigma(K):
        if K not in found:
            pair = continue_pair(problem, start, end, K)
            if pair is None:
                raise Lost
            found[K] = pair
        return found[K][0].real

    K_f = _newton_in_K(crossing, problem, found) if hasattr(problem, "pencil") else None
    try:
        if K_f is None:
            K_f = brentq(branch_sigma, K0, K1, xtol=K_TOLERANCE, rtol=4 * np.finfo(float).eps)
            branch_sigma(K_f)
    except Lost:
        # the branch could not be continued across its interval: the paper's interpolation stands
        crossing.K, crossing.omega, crossing.U = crossing.K_interp, crossing.omega_interp, crossing.U_interp
        crossing.vector = np.asarray(vec0 if abs(lam0.real) < abs(lam1.real) else vec1, dtype=complex)
        return crossing
    lam_f, vec_f = found[K_f]
    if abs(lam_f.real) > SIGMA_RESOLVED * abs(lam_f):
        return unresolved(crossing, float(lam_f.real))
    crossing.K, crossing.omega = float(K_f), float(lam_f.imag)
    crossing.U, crossing.sigma = float(B_ref * lam_f.imag / K_f), float(lam_f.real)
    crossing.vector, crossing.refined = np.asarray(vec_f, dtype=complex), True
    return crossing


def unresolved(crossing: Crossing, sigma_found: float) -> Crossing:
    """The crossing as a jump of the tracked branch between two roots (module docstring): the
    paper's interpolation, the kind ``"unresolved ..."``, ``sigma`` NaN (``sigma_found`` is the
    damping where the root finder ended, |sigma| far above zero, kept in ``jump_sigma``)."""
    (lam0, vec0), (lam1, vec1) = crossing.ends
    crossing.kind = f"unresolved {crossing.kind}"
    crossing.K, crossing.omega, crossing.U = crossing.K_interp, crossing.omega_interp, crossing.U_interp
    crossing.sigma, crossing.jump_sigma = np.nan, sigma_found
    crossing.vector = np.asarray(vec0 if abs(lam0.real) < abs(lam1.real) else vec1, dtype=complex)
    return crossing


def local_point(problem, start, end, K):
    """``(lam, x, error)`` of the branch at K by :func:`continue_pair`, or None."""
    pair = continue_pair(problem, start, end, K)
    if pair is None:
        return None
    return pair[0], pair[1], pair_error(*problem_matrices(problem, K), *pair)[1]
