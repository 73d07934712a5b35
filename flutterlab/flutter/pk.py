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
until ``|omega' - omega| <= PK_TOLERANCE * omega`` (secant steps on
``omega' - omega``, fixed-point steps where the secant misbehaves).  A root that
does not converge in ``PK_ITERATIONS`` steps, that stops oscillating, or whose
``K`` leaves the derivatives' measured range (under ``extrapolate="raise"``) is
reported with ``converged = False`` and the reason in ``status``, never silently.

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

from ..cluster import Pool, dask_client
from ..defaults import AIR_DENSITY, DAMPING_RATIO
from ..errors import AnalysisInputError
from . import inputs
from .analysis import ZERO_DAMPING_RATIO
from .eigen import OSCILLATORY, OVERDAMPED_RATIO
from .multimode import ModalProblem
from .onset import sign_changes
from .result import CriticalState
from .tracking import continue_branch, mac_matrix

#: A p-k root is converged when the frequency of the derivatives and of the root agree to this (relative).
PK_TOLERANCE = 1e-11
#: Iterations allowed per root and wind speed.
PK_ITERATIONS = 60
#: The refined p-k onset: Brent's method on sigma(U), to this relative tolerance in U.
U_TOLERANCE = 1e-11
#: Two branches whose roots agree to this (relative) have collapsed onto one root.
SAME_ROOT = 1e-7

COLUMNS = ["U", "branch", "mode", "omega", "f_Hz", "sigma", "damping_ratio", "log_decrement", "K",
           "converged", "iterations", "status"]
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

    def reason(self, K) -> str:
        lo = max(r[0] for r in self.ranges)
        hi = min(r[1] for r in self.ranges)
        return f"K = {K:.4g} outside the derivatives' measured range [{lo:.4g}, {hi:.4g}] (extrapolate='raise')"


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


def _iterate(pk: _PKProblem, U, omega0, ref_vec, ref_lam, predicted, tol, max_iter):
    """The p-k iteration for N roots at once (``U`` (N,), ``omega0`` (N,) starting frequencies).

    Returns ``lam`` (N,), ``vec`` (N, n) in mass-weighted modal coordinates, ``iterations`` (N,),
    ``status`` (list of N str, "" when converged).
    """
    N = len(U)
    omega = np.asarray(omega0, dtype=float).copy()
    lam = np.full(N, np.nan + 0j)
    vec = np.full((N, pk.n), np.nan + 0j)
    iterations = np.zeros(N, dtype=int)
    status = ["" for _ in range(N)]
    active = np.ones(N, dtype=bool)
    previous = np.full(N, np.nan)   # the previous trial omega ...
    g_previous = np.full(N, np.nan)  # ... and its residual omega' - omega
    residual = np.full(N, np.nan)
    for step in range(1, max_iter + 1):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        K = pk.B_ref * omega[idx] / U[idx]
        out = pk.measured.outside(K)
        for i, k in zip(idx[out], K[out]):
            status[i] = pk.measured.reason(k)
            active[i] = False
        idx = idx[~out]
        if idx.size == 0:
            break
        cand, shapes, osc = pk.roots(U[idx], omega[idx])
        l, v = _pick(cand, shapes, osc, ref_vec[idx], ref_lam[idx], predicted[idx])
        iterations[idx] = step
        lam[idx], vec[idx] = l, v
        lost = ~np.isfinite(l)
        for i in idx[lost]:
            status[i] = "no oscillatory root left on this branch (overdamped)"
            active[i] = False
        idx, l = idx[~lost], l[~lost]
        g = l.imag - omega[idx]
        residual[idx] = np.abs(g) / omega[idx]
        done = residual[idx] <= tol
        active[idx[done]] = False
        idx, g = idx[~done], g[~done]
        w = omega[idx]
        omega[idx] = _next_omega(w, g, previous[idx], g_previous[idx])
        previous[idx], g_previous[idx] = w, g
    for i in np.flatnonzero(active):
        status[i] = (f"not converged in {max_iter} iterations (|omega' - omega| / omega = "
                     f"{residual[i]:.2e} > {tol:.0e}): no p-k root near the branch's last one; a heavily "
                     f"damped branch ends so where its root leaves the oscillatory range")
    return lam, vec, iterations, status


def as_speeds(U) -> np.ndarray:
    try:
        speeds = np.asarray(U, dtype=float).ravel()
    except (TypeError, ValueError):
        raise AnalysisInputError(f"U must be an array of wind speeds in m/s, got {U!r}") from None
    if speeds.size == 0:
        raise AnalysisInputError("U is empty: give at least one wind speed")
    bad = np.flatnonzero(~np.isfinite(speeds) | (speeds <= 0))
    if bad.size:
        raise AnalysisInputError(
            f"wind speeds must be finite and positive (the p-k derivatives need K = B omega / U); "
            f"U[{int(bad[0])}] = {speeds[bad[0]]!r}"
        )
    return np.unique(speeds)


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
        status = _collapsed(pk, lam, vec, ref_vec, status)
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
        if lost and i + 1 < len(speeds):
            again = pool.map(_follow_branch, [(branches.history[k], speeds[i + 1:], tol, max_iter) for k in lost],
                             name="flutterlab-pk")
            for k, follow in zip(lost, again):
                results[k] = results[k][:i + 1] + follow
        for k in range(n_b):
            if not checked[k]:
                branches.add(k, U, lam[k], vec[k])
            rows.append((U, k, lam[k], results[k][i][2], checked[k]))
    return rows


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
                status[loser] = f"converged onto the root of branch {winner}: branch lost (refine U)"
    return status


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
            refined = _refine_onset(pk, at, k, U[j], U[j + 1], tol, max_iter)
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
    searched = f"U from {speeds[0]:.4g} to {speeds[-1]:.4g} m/s ({len(speeds)} speeds)"
    failed = table[~table["converged"]]
    note = "" if failed.empty else (f"; {len(failed)} of {len(table)} roots not converged "
                                    f"(see the status column)")
    if critical is None:
        return f"{method}: no branch becomes unstable for {searched}{note}"
    return (f"{method}: flutter at U = {critical.U:.6g} m/s, omega = {critical.omega:.6g} rad/s, "
            f"K = {critical.K:.6g} on branch {critical.branch} ({critical.mode}); searched {searched}{note}")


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


def in_wind(modes, U, use=None, rho=AIR_DENSITY, damping=DAMPING_RATIO, aero="consistent", follow=None,
            tol=PK_TOLERANCE, max_iter=PK_ITERATIONS, client=None, n_workers=None) -> pd.DataFrame:
    """In-wind frequencies and damping of every branch at the wind speeds ``U``: the p-k method.

    ``modes``, ``use``, ``rho``, ``damping`` and ``aero`` as for :func:`multimode`; ``follow`` the
    modes (labels or indices among those used) whose branches to follow, default all (every mode
    stays in the equations; each followed branch costs one eigen-solve per iteration).  ``U`` is
    sorted and its duplicates dropped: the branches are continued in increasing U, so the speeds
    should be close enough to follow them (as the K sweep's grid).  One row per
    (branch, U): ``U``, ``branch`` (0-based, one per structural mode damped below
    ``OVERDAMPED_RATIO``), ``mode`` (the label of the natural mode the branch continues),
    ``omega`` (rad/s), ``f_Hz``, ``sigma`` (real part of the root), ``damping_ratio``
    ``-sigma/|lambda|`` (structural plus aerodynamic), ``log_decrement`` ``-2 pi sigma / omega``,
    ``K = B_ref omega / U``, ``converged``, ``iterations``, ``status`` (why a root is not
    converged; NaN values then).  Converged means ``|omega' - omega| <= tol omega`` between the
    root's frequency and the derivatives'.

    ``.attrs``: ``"onsets"`` (every change of sign of the damping between two of the speeds, refined
    by Brent's method on sigma(U) to ``U_TOLERANCE``, as a list of records with branch, mode, kind, U,
    omega, f_Hz, K, the linear interpolation ``U_interp``, sigma: ``onset_table(table)`` or
    ``pandas.DataFrame(table.attrs["onsets"])`` makes it a table; plain records, because pandas compares
    the attrs of frames it concatenates), ``"critical"`` (the lowest-U onset as a
    :class:`CriticalState`, or None), ``"message"``, ``"tolerance"``, ``"method"`` ("p-k").
    The p-k onset coincides with :func:`multimode`'s (the module docstring says why), so a U grid
    dense enough to follow the branches and spanning the onset reproduces the K sweep's flutter speed.

    ``client`` (as :func:`flutterlab.flutter.direct`; None: serial): each branch is followed over
    all the speeds as one task on the workers, the p-k matrices sent once; the check that no branch
    collapsed onto another's root and the onsets' refinement (Brent, a few solves) run here.  The
    table is the serial one: a branch's roots are computed alone, where serially the branches of a
    speed are solved as one batch (bitwise the same for ``in_wind_direct``'s Newton per branch; for
    the modal problem batched products may round differently, to about 1e-15).
    """
    run = inputs.modal_run(modes, use=use, rho=rho, damping=damping, aero=aero)  # checked as multimode's
    speeds = as_speeds(U)
    modes, omega, xi = run.modes, run.omega, run.xi
    pk = _PKProblem(ModalProblem.of(run), run.terms)
    branches = _Branches(omega, xi, np.eye(len(omega)), _followed(modes, follow))
    return _run(pk, speeds, branches, list(modes.labels), tol, max_iter, "p-k", client, n_workers)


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
        "tolerance": tol,
        "method": method,
    }
    return table
