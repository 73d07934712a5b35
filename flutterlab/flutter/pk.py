r"""In-wind frequencies and damping below flutter: the p-k method on modal coordinates.

The K sweep (Eqs. 14-17) writes the self-excited forces as a complex mass,
``lambda^2 (M + A_ae(K))``: exact on the flutter boundary (``lambda = i omega``),
not the aeroelastic damping of the bridge below it.  Bridge engineers compare
damping against wind speed with free-decay tests, which is what Scanlan's form of
the forces gives (Eq. 1: aerodynamic damping on the velocity, aerodynamic
stiffness on the displacement).

**The split.**  The modal aerodynamic matrix of the K sweep,
``A_ae(K) = rho sum_i FD_i(K) [A_i]`` (:class:`flutterlab.aero.AeroTerm`,
``Modes.aero_terms``), gives the force ``omega^2 A_ae q`` for the harmonic motion
``q e^{i omega t}`` (Eq. 13).  Each derivative's basis is real (the displacement
derivatives H3, H4, ...) or imaginary (the velocity derivatives H1, H2, ..., whose
``i`` is ``d/dt / omega``), and the derivatives are real, so with ``i omega q = q'``

.. math::  \omega^2 A_{ae} q = \underbrace{\omega^2\,\mathrm{Re}\,A_{ae}}_{K_{ae}}\,q
           + \underbrace{\omega\,\mathrm{Im}\,A_{ae}}_{C_{ae}}\,\dot q ,
           \qquad \omega = K U / B_{ref},

and the p-k equation is the real quadratic eigenproblem

.. math::  [\lambda^2 M + \lambda (C - C_{ae}(U, K)) + (K_s - K_{ae}(U, K))]\,y = 0 .

**The iteration.**  For a branch at wind speed U, guess ``omega``, set
``K = B_ref omega / U``, solve, take the root ``lambda = sigma + i omega'`` that
continues the branch (eigenvector correlation and eigenvalue proximity, as the K
sweep's tracking: :func:`flutterlab.flutter.tracking.continue_branch`) and repeat
until ``|omega' - omega| <= PK_TOLERANCE * omega``: secant steps on
``g(omega) = omega' - omega``, the trials kept inside the derivatives' measured range.
Where the secant has not converged in ``SECANT_STEPS`` steps, or converged onto another
branch's root, a safeguarded search decides (:func:`_bracketed`): the branch's own root
is followed in frequency (from its last speed to U at a fixed K, then from neighbour to
neighbour of a frequency grid), and Brent's method finds ``g = 0`` where g changes sign.
Each root's ``outcome`` says what it is: ``converged``; ``outside the table`` (g still
points beyond the measured range at its end: the root needs a K the table does not
have, under ``extrapolate="raise"``); ``overdamped`` (``omega' < omega`` wherever the
branch's root oscillates: no p-k root exists -- the heavily damped heave branch of a
streamlined deck, whose two fixed points merge and vanish near a damping ratio of 0.7,
while the K sweep's form of the same branch stays oscillatory); ``lost`` (the only
fixed point found is another branch's); ``not converged`` (none of these), with the
reason in ``status``, never silently.

**Why the two forms agree at the onset.**  At ``lambda = i omega`` (``sigma = 0``),
``lambda^2 M + lambda (C - C_ae) + K_s - K_ae = -omega^2 (M + A_ae) + i omega C + K_s``,
the K sweep's matrix at the same K: a neutral p-k root is a K-sweep root, and the
flutter speeds coincide (:func:`in_wind` refines the p-k onset so that this is a check
of both solvers).  Below the onset the K sweep multiplies the forces by ``-lambda^2``
where the p-k form has ``omega^2`` and ``lambda omega``: the same where
``sigma = 0``, different damping elsewhere.

Branches are followed in increasing U, each U starting from the previous one's
roots (linearly extrapolated), all branches of one U solved as one batch: the
continuity of a branch needs its predecessor, so U itself is not batched.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from .. import _validate
from ..cluster import Pool, dask_client
from ..errors import AnalysisInputError
from . import inputs
from .analysis import ZERO_DAMPING_RATIO
from .eigen import OSCILLATORY, OVERDAMPED_RATIO
from .multimode import ModalProblem
from .onset import sign_changes
from .result import CriticalState, limiting_branch
from .tracking import continue_branch, mac_matrix

#: A p-k root is converged when the frequency of the derivatives and of the root agree to this (relative).
PK_TOLERANCE = 1e-11
#: Iterations allowed per root and wind speed.
PK_ITERATIONS = 60
#: Secant steps before a root is found by the bracketed search (the secant takes 3-6 where it converges).
SECANT_STEPS = 20
#: The bracketed search scans g on this many frequencies ...
SCAN_POINTS = 48
#: ... from and to these multiples of |lambda| of the branch's last root (a factor of 1.12 between
#: neighbours: two fixed points closer than that, near a fold, may be missed and are then reported)
SCAN_RANGE = (0.02, 4.0)
#: A fixed point of the bracketed search belongs to the branch when its mode shape correlates with the
#: branch's last one by this much (the MAC of a mode with a different one is near 0).
BRANCH_MAC = 0.5
#: ... and moves between neighbouring frequencies of the scan (or speeds of its first pick) by at most
#: this fraction of |lambda|: a root continuing moves by a fraction like the step (12 %, more near the
#: real axis, where a pair meets as a square root), a jump to another mode's root by their distance
STEP_JUMP = 0.5
#: Steps in U of the bracketed search's first pick (from the branch's last speed, at a fixed frequency).
U_STEPS = 8
#: The outcome of a root (the ``outcome`` column), the first words of its ``status``.
OUTSIDE, OVERDAMPED, NOT_CONVERGED, LOST = ("outside the table: ", "overdamped: ", "not converged: ", "lost: ")
OUTCOMES = {"converged": "converged", OUTSIDE: "outside the table", OVERDAMPED: "overdamped",
            NOT_CONVERGED: "not converged", LOST: "lost"}
#: The refined p-k onset: Brent's method on sigma(U), to this relative tolerance in U.
U_TOLERANCE = 1e-11
#: Two branches whose roots agree to this (relative) have collapsed onto one root.
SAME_ROOT = 1e-7

COLUMNS = ["U", "branch", "mode", "omega", "f_Hz", "sigma", "damping_ratio", "log_decrement", "K",
           "converged", "iterations", "outcome", "status"]
#: The columns of ``table.attrs["searched"]``: per branch, the speeds at which it has a p-k result.
SEARCHED_COLUMNS = ["branch", "mode", "U_min", "U_max", "converged", "outside the table", "overdamped",
                    "not converged", "lost"]
ONSET_COLUMNS = ["branch", "mode", "kind", "U", "omega", "f_Hz", "K", "U_interp", "sigma"]


class _MeasuredRange:
    """Where the decks' derivatives are measured, in the analysis' K, for extrapolate="raise"."""

    def __init__(self, terms, B_ref):
        self.ranges = [(lo, hi, getattr(t.derivatives, "extrapolate", "raise"))
                       for t, (lo, hi) in zip(terms, inputs.deck_ranges(terms, B_ref))]

    def outside(self, K) -> np.ndarray:
        """Which K leave a deck's measured range under extrapolate="raise"."""
        out = np.zeros(np.shape(K), dtype=bool)
        for lo, hi, policy in self.ranges:
            if policy == "raise":
                out |= (K < lo * (1 - 1e-12)) | (K > hi * (1 + 1e-12))
        return out

    def omega_bounds(self, U, B_ref):
        """``(lo, hi)`` (N,): the frequencies at the speeds U whose K the measured range covers."""
        U = np.asarray(U, dtype=float)
        lo, hi = np.zeros_like(U), np.full_like(U, np.inf)
        for K_lo, K_hi, policy in self.ranges:
            if policy == "raise":
                lo, hi = np.maximum(lo, K_lo * U / B_ref), np.minimum(hi, K_hi * U / B_ref)
        return lo, hi

    def reason(self, K) -> str:
        lo, hi = self.limits()
        return f"K = {K:.4g} outside the derivatives' measured range [{lo:.4g}, {hi:.4g}] (extrapolate='raise')"

    def limits(self):
        return max(r[0] for r in self.ranges), min(r[1] for r in self.ranges)

    def beyond(self, side) -> str:
        """Why a branch has no root at a speed whose fixed point lies beyond the ``side`` ("lo"/"hi") end."""
        lo, hi = self.limits()
        K, where = (hi, "above") if side == "hi" else (lo, "below")
        return (f"the root needs K {where} the derivatives' measured range [{lo:.4g}, {hi:.4g}] "
                f"(Im lambda {'>' if side == 'hi' else '<'} omega at K = {K:.4g}; extrapolate='raise')")


def aeroelastic_matrices(problem, U, omega):
    """``(C_ae, K_ae)`` (N, n, n): Scanlan's velocity and displacement parts of the modal self-excited
    forces at (U, omega) (N,) (module docstring): ``C_ae = omega Im A_ae``, ``K_ae = omega^2 Re A_ae``
    with ``A_ae(K = B_ref omega / U)`` of a :class:`ModalProblem` (the buffeting transfer function uses
    the same split)."""
    U, omega = np.asarray(U, dtype=float), np.asarray(omega, dtype=float)
    K = problem.B_ref * omega / U
    aero = problem.mass_stack(K) - problem.mass  # A_ae(K), (N, n, n)
    w = omega[:, None, None]
    return w * aero.imag, w**2 * aero.real


class _PKProblem:
    """The modal matrices of the p-k equation at given (U, omega), batched over roots."""

    def __init__(self, problem: ModalProblem, terms):
        self.problem = problem
        self.B_ref = problem.B_ref
        self.mass_inv = np.linalg.inv(problem.mass)
        self.n = problem.mass.shape[0]
        self.mass_sqrt = np.sqrt(np.diag(problem.mass))
        self.measured = _MeasuredRange(terms, problem.B_ref)

    def solve(self, U, omega0, ref_vec, ref_lam, predicted, tol, max_iter):
        return _iterate(self, U, omega0, ref_vec, ref_lam, predicted, tol, max_iter)

    def bracketed(self, U, ref_vec, ref_lam, predicted, tol, U_ref=None):
        """One branch's root at U by the bracketed search (:func:`_bracketed`)."""
        lo, hi = self.measured.omega_bounds(np.array([U]), self.B_ref)
        return _bracketed(self, U, ref_vec, ref_lam, predicted, tol, lo[0], hi[0], U_ref)

    def coordinates(self, vector):
        """Modal coordinates y of a vector in the solver's (mass-weighted) coordinates."""
        return vector / self.mass_sqrt

    @staticmethod
    def mac(a, b) -> float:
        return float(mac_matrix(a[:, None], b[:, None])[0, 0])

    def roots(self, U, omega):
        """All oscillatory roots (N, 2n) and shapes (N, n, 2n) of the p-k equation at (U, omega)."""
        C_ae, K_ae = aeroelastic_matrices(self.problem, U, omega)
        damping = self.problem.damping - C_ae        # C - C_ae
        stiffness = self.problem.stiffness - K_ae    # K_s - K_ae
        n = self.n
        state = np.zeros((len(omega), 2 * n, 2 * n))
        state[:, :n, :n] = -self.mass_inv @ damping
        state[:, :n, n:] = -self.mass_inv @ stiffness
        state[:, n:, :n] = np.eye(n)
        lam, vec = np.linalg.eig(state)
        lam = lam.astype(complex)
        # y is the lower half of [lambda y; y]; branches are told apart in mass-weighted modal
        # coordinates sqrt(M_r) y_r, where a mode's share does not depend on its shape's scaling
        shapes = self.mass_sqrt[None, :, None] * vec[:, n:, :].astype(complex)
        shapes /= np.linalg.norm(shapes, axis=1, keepdims=True)
        oscillatory = lam.imag > OSCILLATORY * np.abs(lam)
        return lam, shapes, oscillatory


def _pick(lam, shapes, oscillatory, ref_vec, ref_lam, predicted):
    """The oscillatory candidate that continues each branch (cost of tracking.continue_branch)."""
    picked_lam = np.full(len(lam), np.nan + 0j)
    picked_vec = np.full((len(lam), shapes.shape[1]), np.nan + 0j)
    for i in range(len(lam)):
        ok = np.flatnonzero(oscillatory[i])
        if ok.size == 0:
            continue
        j = ok[continue_branch(ref_vec[i], predicted[i], ref_lam[i], lam[i, ok], shapes[i][:, ok])]
        picked_lam[i], picked_vec[i] = lam[i, j], shapes[i][:, j]
    return picked_lam, picked_vec


def _next_omega(w, g, w_previous, g_previous):
    """A secant step on ``g(omega) = omega'(omega) - omega``; the fixed-point step ``omega <- omega'``
    where the secant is undefined (first step) or jumps by more than half the frequency."""
    with np.errstate(divide="ignore", invalid="ignore"):
        secant = w - g * (w - w_previous) / (g - g_previous)
    use = np.isfinite(secant) & (secant > 0) & (np.abs(secant - w) < 0.5 * w)
    return np.where(use, secant, w + g)


def _residual(pk, U, omega, ref_vec, ref_lam, predicted, same_branch=False):
    """``g(omega) = Im lambda(omega) - omega`` of the root continuing each branch, with that root and
    its vector; a branch without an oscillatory root (its pair on the real axis) has ``Im lambda = 0``,
    so that g stays continuous where the branch becomes overdamped.  ``same_branch``: a picked root
    whose shape correlates with the branch's by less than ``BRANCH_MAC`` is another mode's (the
    branch's own pair is then on the real axis): none (NaN, ``Im lambda = 0``) either."""
    cand, shapes, osc = pk.roots(U, omega)
    lam, vec = _pick(cand, shapes, osc, ref_vec, ref_lam, predicted)
    if same_branch:
        with np.errstate(invalid="ignore"):
            mac = np.abs(np.sum(ref_vec.conj() * vec, axis=1)) ** 2 / (
                np.sum(np.abs(ref_vec) ** 2, axis=1) * np.sum(np.abs(vec) ** 2, axis=1))
        lam = np.where(mac >= BRANCH_MAC, lam, np.nan + 0j)
    return np.where(np.isfinite(lam), lam.imag, 0.0) - omega, lam, vec


def _iterate(pk: _PKProblem, U, omega0, ref_vec, ref_lam, predicted, tol, max_iter):
    """The p-k iteration for N roots at once (``U`` (N,), ``omega0`` (N,) starting frequencies).

    Secant steps on ``g(omega) = Im lambda(omega) - omega`` (module docstring), the trial
    frequencies kept inside the derivatives' measured range; a root that has not converged in
    ``min(max_iter, SECANT_STEPS)`` steps is reported so, and its caller finds it by the bracketed
    search (:func:`_resolve`), which needs the speed of the branch's last root.
    Returns ``lam`` (N,), ``vec`` (N, n) in mass-weighted modal coordinates, ``iterations`` (N,),
    ``status`` (list of N str, "" when converged).
    """
    N = len(U)
    omega_lo, omega_hi = pk.measured.omega_bounds(U, pk.B_ref)
    omega = np.clip(np.asarray(omega0, dtype=float), omega_lo, omega_hi)
    lam = np.full(N, np.nan + 0j)
    vec = np.full((N, pk.n), np.nan + 0j)
    iterations = np.zeros(N, dtype=int)
    status = ["" for _ in range(N)]
    active = np.ones(N, dtype=bool)
    previous = np.full(N, np.nan)   # the previous trial omega ...
    g_previous = np.full(N, np.nan)  # ... and its residual omega' - omega
    for step in range(1, min(max_iter, SECANT_STEPS) + 1):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        g, l, v = _residual(pk, U[idx], omega[idx], ref_vec[idx], ref_lam[idx], predicted[idx])
        iterations[idx] = step
        lam[idx], vec[idx] = l, v
        done = np.isfinite(l) & (np.abs(g) <= tol * omega[idx])
        active[idx[done]] = False
        idx, g = idx[~done], g[~done]
        # a trial beyond the measured range is evaluated at its end; where g still points outwards
        # there, the fixed point lies beyond the table (g changes sign between the end and the
        # fixed point, none inside -- unless g changes sign twice inside, which this does not see)
        high = (omega[idx] >= omega_hi[idx]) & (g > 0)
        low = (omega[idx] <= omega_lo[idx]) & (g < 0)
        for i, side in [(i, "hi") for i in idx[high]] + [(i, "lo") for i in idx[low]]:
            lam[i], vec[i], active[i] = np.nan, np.nan, False
            status[i] = OUTSIDE + pk.measured.beyond(side)
        keep = ~(high | low)
        idx, g = idx[keep], g[keep]
        w = omega[idx]
        omega[idx] = np.clip(_next_omega(w, g, previous[idx], g_previous[idx]), omega_lo[idx], omega_hi[idx])
        previous[idx], g_previous[idx] = w, g
    for i in np.flatnonzero(active):
        lam[i], vec[i] = np.nan, np.nan
        status[i] = NOT_CONVERGED + f"{SECANT_STEPS} secant steps on Im lambda - omega (tolerance {tol:.0e})"
    return lam, vec, iterations, status


def _bracketed(pk, U, ref_vec, ref_lam, predicted, tol, omega_lo, omega_hi, U_ref=None):
    """One branch's fixed point ``g(omega) = Im lambda(omega) - omega = 0`` at U by a safeguarded search.

    The branch's root is followed along ``SCAN_POINTS`` frequencies (geometric, from ``SCAN_RANGE[0]``
    to ``SCAN_RANGE[1]`` times ``|lambda|`` of its last root, within the measured range): picked by
    tracking's cost at the frequency nearest the predicted one, then continued from neighbour to
    neighbour, up and down, until it leaves the oscillatory range (its pair on the real axis, or the
    continuing root correlating with it by less than ``BRANCH_MAC`` or moving by more than
    ``STEP_JUMP |lambda|``: another mode's root; ``Im lambda = 0`` there).  Along
    that continuous g, Brent's method in every interval where it changes sign; of the fixed points
    (``|g| <= tol omega``) the one that continues the branch.  With ``U_ref``, the speed of the
    branch's last root, the first pick follows that root from ``U_ref`` to U in ``U_STEPS`` steps at
    a fixed K instead.

    Without a fixed point the status says why: g > 0 at the table's upper end or < 0 at its lower end
    (the root needs a K outside the measured range), g < 0 wherever the branch's root oscillates
    (``Im lambda < omega``: no oscillatory p-k root, the branch is overdamped at this U -- the heavily
    damped heave branch of a streamlined deck past the fold where its two fixed points merge), or
    neither.  Returns ``(lam, vec, evaluations, status)``.
    """
    scale = abs(ref_lam)
    lo, hi = max(omega_lo, SCAN_RANGE[0] * scale), min(omega_hi, SCAN_RANGE[1] * scale)
    nan_vec = np.full(pk.n, np.nan + 0j)
    if not lo < hi:  # the measured range lies entirely beyond the frequencies scanned
        return np.nan + 0j, nan_vec, 0, OUTSIDE + pk.measured.beyond("lo" if omega_lo > hi else "hi")
    grid = np.geomspace(lo, hi, SCAN_POINTS)
    cand, shapes, osc = pk.roots(np.full(SCAN_POINTS, U), grid)
    L = np.full(SCAN_POINTS, np.nan + 0j)
    V = np.full((SCAN_POINTS, pk.n), np.nan + 0j)

    def follow(j, vec, lam_pred, lam_ref, cand_j, shapes_j, osc_j, strict=True):
        ok = np.flatnonzero(osc_j)
        if ok.size == 0:
            return np.nan + 0j, nan_vec
        c = ok[continue_branch(vec, lam_pred, lam_ref, cand_j[ok], shapes_j[:, ok])]
        if strict and (pk.mac(vec, shapes_j[:, c]) < BRANCH_MAC or abs(cand_j[c] - lam_ref) > STEP_JUMP * abs(lam_ref)):
            return np.nan + 0j, nan_vec
        return cand_j[c], shapes_j[:, c]

    if U_ref is None:
        start = predicted.imag if predicted.imag > 0 else ref_lam.imag
        j0 = int(np.argmin(np.abs(np.log(grid / max(start, 1e-300)))))
        L[j0], V[j0] = follow(j0, ref_vec, predicted, ref_lam, cand[j0], shapes[j0], osc[j0])
    else:
        # the branch's own root at the grid frequency nearest its last one, followed from that
        # root's speed to U at this grid point's K (the matrices are continuous in U there, and
        # the K stays in the measured range): the picked root is then the branch's, not another
        # that shares its mass-weighted shape
        j0 = int(np.argmin(np.abs(np.log(grid / ref_lam.imag))))
        path = np.linspace(U_ref, U, U_STEPS + 1)[1:]
        c_p, s_p, o_p = pk.roots(path, grid[j0] * path / U)
        lam_j, vec_j = ref_lam, ref_vec
        for step in range(U_STEPS):
            lam_j, vec_j = follow(j0, vec_j, lam_j, lam_j, c_p[step], s_p[step], o_p[step])
            if not np.isfinite(lam_j):
                break
        L[j0], V[j0] = lam_j, vec_j
    for steps in (range(j0 + 1, SCAN_POINTS), range(j0 - 1, -1, -1)):
        for j in steps:
            prev = j - 1 if j > j0 else j + 1
            if not np.isfinite(L[prev]):
                break
            L[j], V[j] = follow(j, V[prev], L[prev], L[prev], cand[j], shapes[j], osc[j])
    G = np.where(np.isfinite(L), L.imag, 0.0) - grid
    evaluations = SCAN_POINTS
    found = []
    for j in np.flatnonzero((np.sign(G[:-1]) * np.sign(G[1:]) <= 0) & np.isfinite(L[:-1]) & np.isfinite(L[1:])):
        def g_at(w, j=j):  # the root continuing the grid point's below w
            c, sh, o = pk.roots(np.array([U]), np.array([w]))
            lam, vec = follow(j, V[j], L[j], L[j], c[0], sh[0], o[0], strict=False)
            return (lam.imag if np.isfinite(lam) else 0.0) - w, lam, vec
        if G[j] == 0:
            w = grid[j]
        else:
            try:
                w, info = brentq(lambda x: g_at(x)[0], grid[j], grid[j + 1], rtol=max(tol / 4, 4e-16),
                                 xtol=1e-300, full_output=True, disp=False)
            except ValueError:
                continue
            evaluations += info.function_calls
        g, lam, vec = g_at(w)
        evaluations += 1
        if np.isfinite(lam) and abs(g) <= tol * w:
            found.append((lam, vec))
    if found:
        lams = np.array([f[0] for f in found])
        vecs = np.array([f[1] for f in found]).T
        best = continue_branch(ref_vec, predicted, ref_lam, lams, vecs)
        return lams[best], vecs[:, best], evaluations, ""
    own = np.isfinite(L)
    if not own.any() and (omega_lo >= lo or omega_hi <= hi):
        # the branch's root was not found where the table lets the search look: that says nothing of
        # the frequencies beyond the table, where its fixed point may lie
        return np.nan + 0j, nan_vec, evaluations, OUTSIDE + pk.measured.beyond("lo" if omega_lo >= lo else "hi")
    if own[-1] and omega_hi <= hi and G[-1] > 0:
        return np.nan + 0j, nan_vec, evaluations, OUTSIDE + pk.measured.beyond("hi")
    if own[0] and omega_lo >= lo and G[0] < 0:
        return np.nan + 0j, nan_vec, evaluations, OUTSIDE + pk.measured.beyond("lo")
    if np.all(G[own] < 0) and not (own[0] and own[-1]):
        return (np.nan + 0j, nan_vec, evaluations,
                OVERDAMPED + f"Im lambda < omega wherever the branch's root oscillates (omega from {lo:.4g} to "
                f"{hi:.4g} rad/s scanned): no oscillatory p-k root continues this branch at this speed")
    return (np.nan + 0j, nan_vec, evaluations,
            NOT_CONVERGED + f"no fixed point Im lambda = omega of this branch found from {lo:.4g} to "
            f"{hi:.4g} rad/s ({SCAN_POINTS} frequencies and Brent's method where Im lambda - omega changes sign)")


def as_speeds(U) -> np.ndarray:
    if _validate.ndim(U) > 1:
        raise AnalysisInputError(f"U must be a 1-D array of wind speeds in m/s, got shape {_validate.shape(U)}")
    speeds = _validate.numbers_array(np.atleast_1d(U) if not isinstance(U, (list, tuple)) else list(U), "U",
                                     "wind speeds", AnalysisInputError).ravel()
    if speeds.size == 0:
        raise AnalysisInputError("U is empty: give at least one wind speed")
    bad = np.flatnonzero(~np.isfinite(speeds) | (speeds <= 0))
    if bad.size:
        raise AnalysisInputError(
            f"wind speeds must be finite and positive (the p-k derivatives need K = B omega / U); "
            f"U[{int(bad[0])}] = {speeds[bad[0]]!r}"
        )
    return np.unique(speeds)


def iteration_settings(tol, max_iter, where) -> None:
    """The p-k iteration's ``tol`` (a positive relative frequency change) and ``max_iter`` (a positive integer)."""
    tol = _validate.number(tol, "tol", where, AnalysisInputError)
    if not 0 < tol < 1:
        raise AnalysisInputError(f"{where}: tol = {tol:g} must lie between 0 and 1 (a relative change of frequency)")
    if not (_validate.is_integer(max_iter) and max_iter >= 1):
        raise AnalysisInputError(f"{where}: max_iter must be a positive integer, got {_validate.show(max_iter)}")


class _Branches:
    """Each branch's last converged roots (for continuation in U), from the still-air modes."""

    def __init__(self, omega, xi, shapes, follow=None):
        """``omega``, ``xi`` (m,) of the natural modes, ``shapes`` (n, m) their vectors; ``follow``
        the indices of the modes to follow (default: all damped below OVERDAMPED_RATIO)."""
        self.index = np.flatnonzero(xi < OVERDAMPED_RATIO) if follow is None else np.asarray(follow, dtype=int)
        if self.index.size == 0:
            self.index = np.array([int(np.argmin(xi))])
        b = self.index
        # still air: the damped structural modes
        lam0 = omega[b] * (-xi[b] + 1j * np.sqrt(np.maximum(1 - xi[b] ** 2, 0.0)))
        self.history = [[(0.0, l, np.asarray(shapes[:, r], dtype=complex))] for l, r in zip(lam0, b)]

    def reference(self, k, U):
        """(vector, lam, predicted lam) of branch k at U: its last root, extrapolated in U."""
        points = self.history[k]
        U1, lam1, vec1 = points[-1]
        if len(points) >= 2 and U > U1:
            U0, lam0, _ = points[-2]
            predicted = lam1 + (U - U1) / (U1 - U0) * (lam1 - lam0)
        else:
            predicted = lam1
        return vec1, lam1, predicted

    def add(self, k, U, lam, vec):
        self.history[k].append((U, lam, vec))


def _solve_speeds(pk, speeds, branches, tol, max_iter):
    """Every branch at every speed, in increasing U; rows of the result table."""
    n_b = len(branches.index)
    rows = []
    for U in speeds:
        refs = [branches.reference(k, U) for k in range(n_b)]
        ref_vec = np.array([r[0] for r in refs])
        ref_lam = np.array([r[1] for r in refs])
        predicted = np.array([r[2] for r in refs])
        start = np.where(predicted.imag > 0, predicted.imag, np.abs(ref_lam))
        lam, vec, its, status = pk.solve(np.full(n_b, U), start, ref_vec, ref_lam, predicted, tol, max_iter)
        status = _resolve(pk, U, lam, vec, its, status, ref_vec, ref_lam, predicted, tol,
                          [branches.history[k][-1][0] for k in range(n_b)])
        for k in range(n_b):
            if not status[k]:
                branches.add(k, U, lam[k], vec[k])
            rows.append((U, k, lam[k], its[k], status[k]))
    return rows


def _follow_branch(pk, task):
    """One branch over the speeds from its history, alone: ``[(lam, vec, iterations, status)]``.

    What :func:`_solve_speeds` does for this branch, as long as no other branch collapses onto it
    (:func:`_solve_speeds_pool` checks that afterwards, serially)."""
    history, speeds, tol, max_iter = task
    branch = _Branches.__new__(_Branches)
    branch.history = [list(history)]
    out = []
    for U in speeds:
        ref_vec, ref_lam, predicted = branch.reference(0, U)
        start = predicted.imag if predicted.imag > 0 else abs(ref_lam)
        lam, vec, its, status = pk.solve(np.array([U]), np.array([start]), ref_vec[None], np.array([ref_lam]),
                                         np.array([predicted]), tol, max_iter)
        status = _resolve(pk, U, lam, vec, its, status, ref_vec[None], np.array([ref_lam]), np.array([predicted]),
                          tol, [branch.history[0][-1][0]])
        if not status[0]:
            branch.add(0, U, lam[0], vec[0])
        out.append((lam[0], vec[0], int(its[0]), status[0]))
    return out


def _solve_speeds_pool(pool, pk, speeds, branches, tol, max_iter):
    """:func:`_solve_speeds` with each branch followed over every speed as one task on the pool's
    workers, then the speeds walked in increasing U here: where a branch collapsed onto another's
    root (:func:`_collapsed`, the only coupling of the branches) it is marked lost at that speed as
    serially, and followed again from its history without that root (a new task)."""
    n_b = len(branches.index)
    tasks = [(branches.history[k], speeds, tol, max_iter) for k in range(n_b)]
    results = pool.map(_follow_branch, tasks, name="flutterlab-pk")
    rows = []
    for i, U in enumerate(speeds):
        ref_vec = np.array([branches.reference(k, U)[0] for k in range(n_b)])
        lam = np.array([results[k][i][0] for k in range(n_b)])
        vec = np.array([results[k][i][1] for k in range(n_b)])
        status = [results[k][i][3] for k in range(n_b)]
        checked = _collapsed(pk, lam, vec, ref_vec, status)
        lost = [k for k in range(n_b) if checked[k] and not status[k]]
        if lost:  # as serially: the bracketed search for the lost branches, here
            refs = [branches.reference(k, U) for k in range(n_b)]
            its = np.array([results[k][i][2] for k in range(n_b)])
            checked = _resolve(pk, U, lam, vec, its, checked, ref_vec, np.array([r[1] for r in refs]),
                                    np.array([r[2] for r in refs]), tol,
                                    [branches.history[k][-1][0] for k in range(n_b)])
            for k in lost:
                results[k][i] = (lam[k], vec[k], int(its[k]), checked[k])
        for k in range(n_b):
            if not checked[k]:
                branches.add(k, U, lam[k], vec[k])
            rows.append((U, k, lam[k], results[k][i][2], checked[k]))
        if lost and i + 1 < len(speeds):
            again = pool.map(_follow_branch, [(branches.history[k], speeds[i + 1:], tol, max_iter) for k in lost],
                             name="flutterlab-pk")
            for k, follow in zip(lost, again):
                results[k] = results[k][:i + 1] + follow
    return rows


def _resolve(pk, U, lam, vec, its, status, ref_vec, ref_lam, predicted, tol, U_ref):
    """The roots the secant iteration left, and the branches that converged onto another's root,
    found by the bracketed search, which follows the branch's own root (:func:`_bracketed`): the
    secant jumps to another root where the branch's own leaves the oscillatory range (a heave branch
    past its fold, whose mass-weighted shape the coupled flutter root shares), and cannot tell a root
    beyond the measured range or an overdamped branch from slow convergence.  ``lam``, ``vec``,
    ``its`` are updated in place; returns the statuses, checked for collapsed roots.  (The full-order
    p-k has no bracketed search: its statuses stay as its Newton iteration left them.)"""
    search = getattr(pk, "bracketed", None)
    status = list(status)
    for kind in ("not converged", "lost"):
        if kind == "lost":
            status = _collapsed(pk, lam, vec, ref_vec, status)
        todo = [k for k in range(len(status)) if outcome(status[k]) == kind]
        if search is None or not todo:
            continue
        for k in todo:
            lam[k], vec[k], n, status[k] = search(U, ref_vec[k], ref_lam[k], predicted[k], tol, U_ref[k])
            its[k] += n
    return _collapsed(pk, lam, vec, ref_vec, status)


def _collapsed(pk, lam, vec, ref_vec, status):
    """Flag a branch that converged onto another branch's root (the one that correlates less)."""
    status = list(status)
    good = [k for k in range(len(lam)) if not status[k]]
    for a_i, a in enumerate(good):
        for b in good[a_i + 1:]:
            if status[a] or status[b]:
                continue
            if abs(lam[a] - lam[b]) <= SAME_ROOT * abs(lam[a]):
                mac_a, mac_b = pk.mac(ref_vec[a], vec[a]), pk.mac(ref_vec[b], vec[b])
                loser, winner = (a, b) if mac_a < mac_b else (b, a)
                status[loser] = LOST + f"converged onto the root of branch {winner} (refine U)"
    return status


def outcome(status) -> str:
    """The outcome of a root from its status: "converged", "outside the table" (its K leaves the
    measured range), "overdamped" (no oscillatory root continues the branch), "lost" (it converged
    onto another branch's root) or "not converged"."""
    if not status or status == "converged":
        return "converged"
    for prefix, name in OUTCOMES.items():
        if status.startswith(prefix):
            return name
    return "not converged"


def searched(table) -> pd.DataFrame:
    """Per branch (:data:`SEARCHED_COLUMNS`): the lowest and highest speed at which it has a p-k
    result -- a converged root, or none because it is overdamped there (no oscillatory root can
    flutter) -- and how many of its speeds had each outcome.  Its onset can only be found there: a
    torsional branch of high frequency leaves a table that stops at a moderate reduced velocity
    first at low speed, a heave branch of low frequency at high speed."""
    rows = []
    for (k, mode), rows_k in table.groupby(["branch", "mode"], sort=True):
        ok = rows_k[rows_k["outcome"].isin(["converged", "overdamped"])]["U"]
        counts = rows_k["outcome"].value_counts()
        rows.append({"branch": int(k), "mode": mode, "U_min": float(ok.min()) if len(ok) else np.nan,
                     "U_max": float(ok.max()) if len(ok) else np.nan,
                     **{name: int(counts.get(name, 0)) for name in SEARCHED_COLUMNS[4:]}})
    return pd.DataFrame(rows, columns=SEARCHED_COLUMNS)


def _table(rows, labels, B_ref):
    U = np.array([r[0] for r in rows])
    branch = np.array([r[1] for r in rows], dtype=int)
    lam = np.array([r[2] for r in rows], dtype=complex)
    converged = np.array([not r[4] for r in rows])
    lam = np.where(converged, lam, complex(np.nan, np.nan))
    sigma, omega = lam.real, lam.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        table = pd.DataFrame({
            "U": U,
            "branch": branch,
            "mode": [labels[b] for b in branch],
            "omega": omega,
            "f_Hz": omega / (2 * np.pi),
            "sigma": sigma,
            "damping_ratio": -sigma / np.abs(lam),
            "log_decrement": -2 * np.pi * sigma / omega,
            "K": B_ref * omega / U,
            "converged": converged,
            "iterations": np.array([r[3] for r in rows], dtype=int),
            "outcome": [outcome(r[4]) for r in rows],
            "status": ["converged" if not r[4] else r[4] for r in rows],
        })
    return table.sort_values(["branch", "U"], ignore_index=True)


def _refine_onset(pk, branches_at, k, U0, U1, tol, max_iter):
    """Brent's method on sigma(U) of branch k between two converged speeds; (U, lam, vec) or None."""
    (lam0, vec0), (lam1, vec1) = branches_at(U0), branches_at(U1)
    found = {U0: (lam0, vec0), U1: (lam1, vec1)}

    def sigma(U):
        if U in found:
            return found[U][0].real
        t = (U - U0) / (U1 - U0)
        predicted = lam0 + t * (lam1 - lam0)
        ref_lam, ref_vec = (lam0, vec0) if t < 0.5 else (lam1, vec1)
        lam, vec, _, status = pk.solve(np.array([U]), np.array([predicted.imag]), ref_vec[None],
                                       np.array([ref_lam]), np.array([predicted]), tol, max_iter)
        if status[0]:
            raise _NotConverged(status[0])
        found[U] = (lam[0], vec[0])
        return lam[0].real

    try:
        U_f = brentq(sigma, U0, U1, xtol=U_TOLERANCE * U0, rtol=4 * np.finfo(float).eps)
        sigma(U_f)
    except (_NotConverged, ValueError):  # a trial root lost, or an end point only numerically zero
        return None
    return (U_f,) + found[U_f]


class _NotConverged(Exception):
    pass


def _onsets(pk, table, rows_vec, labels, tol, max_iter):
    """Every sign change of sigma along every branch between converged speeds, refined by Brent."""
    records = []
    for k, rows in table.groupby("branch", sort=True):
        rows = rows[rows["converged"]].sort_values("U")
        U, sigma, omega = rows["U"].to_numpy(), rows["sigma"].to_numpy(), rows["omega"].to_numpy()
        # a neutral branch (no aerodynamic damping, no structural damping) carries no sign: as the
        # K sweep's cleaning, a damping ratio below ZERO_DAMPING_RATIO is zero, not a crossing
        sigma = np.where(np.abs(sigma) <= ZERO_DAMPING_RATIO * np.hypot(sigma, omega), 0.0, sigma)
        for j in sign_changes(sigma[:, None])[0]:
            at = lambda speed: rows_vec[(k, speed)]  # noqa: E731 - the converged (lam, vec) at a speed
            # a run of speeds on the onset itself (sigma numerically zero, no sign: sign_changes ends
            # the interval on its first zero) is bracketed by the next speed with a sign, so that
            # Brent's end points have opposite signs
            end = j + 1 + int(np.argmax(sigma[j + 1:] != 0))
            refined = _refine_onset(pk, at, k, U[j], U[end], tol, max_iter)
            s0, s1 = sigma[j], sigma[j + 1]
            U_interp = (s1 * U[j] - s0 * U[j + 1]) / (s1 - s0)
            kind = "onset" if s1 > s0 else "restabilization"
            if refined is None:
                U_f, lam = np.nan, np.nan + 0j
            else:
                U_f, lam = refined[0], refined[1]
            records.append({
                "branch": int(k), "mode": labels[k], "kind": kind, "U": U_f, "omega": lam.imag,
                "f_Hz": lam.imag / (2 * np.pi), "K": pk.B_ref * lam.imag / U_f, "U_interp": U_interp,
                "sigma": lam.real, "_vector": None if refined is None else pk.coordinates(refined[2]),
            })
    onsets = pd.DataFrame(records, columns=ONSET_COLUMNS + ["_vector"])
    if len(onsets):
        onsets = onsets.sort_values("U", ignore_index=True)
    return onsets


def _critical(onsets):
    if onsets.empty:
        return None
    first = onsets[(onsets["kind"] == "onset") & np.isfinite(onsets["U"].astype(float))]
    if first.empty:
        return None
    c = first.iloc[0]
    return CriticalState(float(c.U), float(c.omega), float(c.K), int(c.branch), str(c["mode"]),
                         float(c.U_interp), np.nan, np.nan, c["_vector"])


def _message(table, critical, speeds, method="p-k"):
    """The outcome in plain words: the onset, or that none was found and up to which speed that holds
    on every branch (as :func:`flutterlab.flutter.result.summary_message` says it for the K sweep);
    the roots without a p-k value, counted by why."""
    where = f"U from {speeds[0]:.4g} to {speeds[-1]:.4g} m/s ({len(speeds)} speeds)"
    counts = table["outcome"].value_counts()
    missing = [f"{counts[name]} {name}" for name in ("outside the table", "overdamped", "lost", "not converged")
               if counts.get(name, 0)]
    note = "" if not missing else (f"; {len(table) - int(counts.get('converged', 0))} of {len(table)} roots "
                                   f"without a p-k value: {', '.join(missing)} (the outcome column)")
    if critical is not None:
        return (f"{method}: flutter at U = {critical.U:.6g} m/s, omega = {critical.omega:.6g} rad/s, "
                f"K = {critical.K:.6g} on the branch of {critical.mode}; searched {where}{note}")
    ranges = searched(table)
    limiting = limiting_branch(ranges)
    head = f"{method}: no branch becomes unstable for {where}{note}"
    if limiting is None:
        return head + ";\n  no branch has a p-k root at any of these speeds"
    high = float(limiting["U_max"])
    if high >= speeds[-1]:
        return head
    above = table[(table["branch"] == limiting["branch"]) & (table["U"] > high)]["outcome"]
    remedy = ("a derivative table that reaches lower K, or an explicit extrapolation"
              if (above == "outside the table").any() else "more speeds, closer together")
    # on three lines, so that neither a console nor a notebook page has to scroll sideways
    return (f"{head};\n  but each branch has p-k roots at its own speeds, the branch of {limiting['mode']} from "
            f"{limiting['U_min']:.4g} to {high:.4g} m/s only:\n  flutter above {high:.4g} m/s is not excluded "
            f"(to search higher: {remedy})")


def onset_table(table) -> pd.DataFrame:
    """The onsets of an :func:`in_wind` table (its ``attrs["onsets"]``) as a DataFrame."""
    return pd.DataFrame(table.attrs.get("onsets", []), columns=ONSET_COLUMNS)


def speeds_for(result, n: int = 61, beyond: float = 1.1) -> np.ndarray:
    """A wind-speed grid for :func:`in_wind` from a K sweep (:class:`FlutterResult`) of the same modes.

    ``n`` speeds from ``U_max / (n - 1)`` to ``U_max``, where ``U_max`` is ``beyond`` times the K
    sweep's flutter speed, or the largest speed it searched when it found no flutter.
    """
    U_max = beyond * result.critical.U if result.critical is not None else result.U_searched[1]
    return np.linspace(U_max / (n - 1), U_max, n)


def _followed(modes, follow):
    """Indices (into the selected modes) of the modes named by ``follow`` (labels or indices)."""
    if follow is None:
        return None
    if isinstance(follow, (str, int, np.integer)):
        follow = [follow]
    labels = list(modes.labels)
    index = []
    for item in follow:
        if isinstance(item, str):
            if item not in labels:
                raise AnalysisInputError(f"follow: no mode labelled {item!r} among {labels}")
            index.append(labels.index(item))
        elif isinstance(item, (int, np.integer)) and 0 <= item < len(labels):
            index.append(int(item))
        else:
            raise AnalysisInputError(f"follow: {item!r} is neither a label nor an index from 0 to {len(labels) - 1}")
    if not index:
        raise AnalysisInputError("follow is empty: name at least one mode whose branch to follow")
    return sorted(set(index))


def in_wind(modes, U, use=None, rho=None, damping=None, aero="consistent", follow=None,
            tol=PK_TOLERANCE, max_iter=PK_ITERATIONS, client=None, n_workers=None) -> pd.DataFrame:
    """In-wind frequencies and damping of every branch at the wind speeds ``U``: the p-k method.

    ``modes``, ``use``, ``rho``, ``damping`` and ``aero`` as for :func:`multimode` (None: the values the
    modes carry, from their file, else the defaults; ``.attrs["inputs"]`` says which); ``follow`` the
    modes (labels or indices among those used) whose branches to follow, default all (every mode
    stays in the equations; each followed branch costs one eigen-solve per iteration).  ``U`` is
    sorted and its duplicates dropped: the branches are continued in increasing U, so the speeds
    should be close enough to follow them (as the K sweep's grid).  One row per
    (branch, U): ``U``, ``branch`` (0-based, one per structural mode damped below
    ``OVERDAMPED_RATIO``), ``mode`` (the label of the natural mode the branch continues),
    ``omega`` (rad/s), ``f_Hz``, ``sigma`` (real part of the root), ``damping_ratio``
    ``-sigma/|lambda|`` (structural plus aerodynamic), ``log_decrement`` ``-2 pi sigma / omega``,
    ``K = B_ref omega / U``, ``converged``, ``iterations``, ``outcome`` (:func:`outcome`:
    "converged", "outside the table", "overdamped", "lost" or "not converged"; module docstring),
    ``status`` (why a root has no value; NaN values then).  Converged means
    ``|omega' - omega| <= tol omega`` between the root's frequency and the derivatives'.

    ``.attrs``: ``"onsets"`` (every change of sign of the damping between two of the speeds, refined
    by Brent's method on sigma(U) to ``U_TOLERANCE``, as a list of records with branch, mode, kind, U,
    omega, f_Hz, K, the linear interpolation ``U_interp``, sigma: ``onset_table(table)`` or
    ``pandas.DataFrame(table.attrs["onsets"])`` makes it a table; plain records, because pandas compares
    the attrs of frames it concatenates), ``"critical"`` (the lowest-U onset as a
    :class:`CriticalState`, or None), ``"searched"`` (per branch the speeds at which it has a p-k
    result and its outcomes, :func:`searched`, as records), ``"message"`` (without an onset it names
    the branch covered least far, as the K sweep's does: flutter above its last speed is not
    excluded), ``"tolerance"``, ``"method"`` ("p-k").
    The p-k onset coincides with :func:`multimode`'s (the module docstring says why), so a U grid
    dense enough to follow the branches and spanning the onset reproduces the K sweep's flutter speed.

    ``client`` (as :func:`flutterlab.flutter.direct`; None: serial): each branch is followed over
    all the speeds as one task on the workers, the p-k matrices sent once; the check that no branch
    collapsed onto another's root and the onsets' refinement (Brent, a few solves) run here.  The
    table is the serial one: a branch's roots are computed alone, where serially the branches of a
    speed are solved as one batch (bitwise the same for ``in_wind_direct``'s Newton per branch; for
    the modal problem batched products may round differently, to about 1e-15).
    """
    run = inputs.modal_run(modes, use=use, rho=rho, damping=damping, aero=aero, solver="in_wind")
    speeds = as_speeds(U)
    iteration_settings(tol, max_iter, "in_wind")
    modes, omega, xi = run.modes, run.omega, run.xi
    pk = _PKProblem(ModalProblem.of(run), run.terms)
    branches = _Branches(omega, xi, np.eye(len(omega)), _followed(modes, follow))
    table = _run(pk, speeds, branches, list(modes.labels), tol, max_iter, "p-k", client, n_workers)
    table.attrs["inputs"] = dict(run.record)
    return table


def _run(pk, speeds, branches, mode_labels, tol, max_iter, method, client=None, n_workers=None):
    """Follow the branches over the speeds, find the onsets, and wrap the table (any p-k solver)."""
    with dask_client(client, n_workers, where="in_wind") as active:
        if active is None:
            rows = _solve_speeds(pk, speeds, branches, tol, max_iter)
        else:
            pool = Pool(active, pk)
            rows = _solve_speeds_pool(pool, pk, speeds, branches, tol, max_iter)
            pool.release()
    labels = [mode_labels[r] for r in branches.index]
    table = _table(rows, labels, pk.B_ref)
    converged = {(k, U): (lam, vec) for k in range(len(labels)) for U, lam, vec in branches.history[k][1:]}
    onsets = _onsets(pk, table, converged, labels, tol, max_iter)
    critical = _critical(onsets)
    table.attrs = {
        "onsets": onsets.drop(columns="_vector").to_dict("records"),
        "critical": critical,
        "message": _message(table, critical, speeds, method),
        "searched": searched(table).to_dict("records"),
        "tolerance": tol,
        "method": method,
    }
    return table
