r"""The p-k method on the full-order model: in-wind frequencies and damping of a finite-element model.

The same equation as :mod:`.pk`, on the assembled matrices of Eq. (13) instead of modal ones:

.. math::  [\lambda^2 M + \lambda (C - C_{ae}(U, K)) + (K_s - K_{ae}(U, K))]\,\Delta = 0,
           \qquad C_{ae} = \omega\,\mathrm{Im}\,A_{ae}(K),\quad K_{ae} = \omega^2\,\mathrm{Re}\,A_{ae}(K),

with ``A_ae(K) = rho sum_d sum_i FD_{d,i}(K B_d / B_ref) A_{d,i}`` from the 18 sparse global bases of
each deck (``Assembly.aero_terms``), weighted on their union sparsity pattern, and Rayleigh damping
``C = a_0 M + a_1 K_s`` as :func:`flutterlab.flutter.direct`.  A full eigen-decomposition per trial
frequency would cost O(n^3); instead each branch is followed by Newton's method on its single
eigenpair (nonlinear inverse iteration, Ruhe 1973, as ``eigen.newton_eigenpair``), with one sparse
LU factorization of ``T(lambda)`` per step, and the frequency of the derivatives updated to the
root's at every step (``omega = Im lambda``): one loop converges the eigenpair and the p-k condition
together.  A root is converged when the Newton step and ``|Im lambda - omega|`` are both below
``tol`` relative; a step whose eigenvector no longer correlates with the branch's (mass-weighted
MAC below ``BRANCH_MAC``) is reported as a lost branch, never silently accepted.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..cluster import dask_client
from ..fem.assembly import assemble
from ..defaults import AIR_DENSITY, DAMPING_RATIO
from ..errors import AnalysisInputError
from ..fem.modal import modal
from . import inputs
from .direct import modal_ratios, rayleigh_coefficients
from .pk import (LOST, NOT_CONVERGED, OUTSIDE, OVERDAMPED, PK_TOLERANCE, as_speeds, iteration_settings, _Branches,
                 _MeasuredRange, _run)

#: Newton steps allowed per root and wind speed (each one sparse LU).
DIRECT_ITERATIONS = 100
#: A converged eigenvector must correlate with the branch's previous one by this much (mass-weighted MAC).
BRANCH_MAC = 0.5
#: Natural modes followed as branches by default.
DEFAULT_BRANCHES = 10


class _DirectPK:
    """The assembled p-k matrices at (U, omega), and Newton's method on one branch's eigenpair."""

    def __init__(self, asm, terms, rho, rayleigh):
        self.B_ref = float(asm.B_ref)
        self.mass = asm.M.tocsc()
        self.stiffness = asm.K.tocsc()
        a0, a1 = rayleigh
        self.damping = (a0 * self.mass + a1 * self.stiffness).tocsc()
        self.rho, self.terms = rho, list(terms)
        n = self.n = self.mass.shape[0]
        coo = [b.tocoo() for t in self.terms for b in t.basis]
        linear = np.unique(np.concatenate([c.row.astype(np.int64) * n + c.col for c in coo]))
        self._rows, self._cols = linear // n, linear % n
        self._values = np.zeros((len(coo), linear.size), dtype=complex)
        for i, c in enumerate(coo):
            np.add.at(self._values[i], np.searchsorted(linear, c.row.astype(np.int64) * n + c.col), c.data)
        self.measured = _MeasuredRange(self.terms, self.B_ref)

    def aero(self, K) -> sp.csc_matrix:
        weights = np.concatenate([t.weights(np.array([K]), self.B_ref)[0] for t in self.terms])
        data = self.rho * (weights @ self._values)
        return sp.csc_matrix((data, (self._rows, self._cols)), shape=(self.n, self.n))

    def mac(self, a, b) -> float:
        """Mass-weighted MAC |a^H M b|^2 / (a^H M a)(b^H M b)."""
        Ma, Mb = self.mass @ a, self.mass @ b
        return float(abs(a.conj() @ Mb) ** 2 / (abs(a.conj() @ Ma) * abs(b.conj() @ Mb)))

    def coordinates(self, vector):
        return vector

    def newton(self, U, lam, x, tol, max_iter):
        """One branch at one speed from the guess (lam, x); returns (lam, x, iterations, status)."""
        reference = np.asarray(x, dtype=complex)
        v = self.mass @ reference  # normalization v^H x = 1: mass-weighted, independent of the scaling
        x = reference / (v.conj() @ reference)
        for step in range(1, max_iter + 1):
            omega = lam.imag
            if not omega > 0:
                return lam, x, step, OVERDAMPED + "no oscillatory root left on this branch"
            K = self.B_ref * omega / U
            if self.measured.outside(K):
                return lam, x, step, OUTSIDE + self.measured.reason(K)
            A = self.aero(K)
            damping = self.damping - omega * A.imag
            stiffness = self.stiffness - omega**2 * A.real
            T = (lam * lam * self.mass + lam * damping + stiffness).tocsc()
            try:
                u = splu(T).solve((2 * lam * self.mass + damping) @ x)
            except RuntimeError:  # T exactly singular: lam is an eigenvalue already
                u = None
            if u is None or not np.all(np.isfinite(u)) or v.conj() @ u == 0:
                return lam, x, step, NOT_CONVERGED + "Newton's step failed (singular T(lambda))"
            delta = (v.conj() @ x) / (v.conj() @ u)
            lam, x = lam - delta, u / (v.conj() @ u)
            if abs(delta) <= tol * abs(lam) and abs(lam.imag - omega) <= tol * omega:
                x = x / np.sqrt(abs(x.conj() @ (self.mass @ x)))
                if self.mac(reference, x) < BRANCH_MAC:
                    return lam, x, step, (LOST + "converged onto another branch's root (MAC with the branch "
                                          f"{self.mac(reference, x):.2f} < {BRANCH_MAC}): refine U")
                return lam, x, step, ""
        return lam, x, max_iter, NOT_CONVERGED + f"{max_iter} Newton steps (tolerance {tol:.0e})"

    def solve(self, U, omega0, ref_vec, ref_lam, predicted, tol, max_iter):
        """Every branch at its speed, from the predicted roots (the interface of ``pk._PKProblem``)."""
        N = len(U)
        lam = np.full(N, complex(np.nan, np.nan))
        vec = np.full((N, self.n), complex(np.nan, np.nan))
        iterations, status = np.zeros(N, dtype=int), []
        for i in range(N):
            guess = predicted[i] if predicted[i].imag > 0 else complex(ref_lam[i].real, omega0[i])
            l, x, its, why = self.newton(float(U[i]), complex(guess), ref_vec[i], tol, max_iter)
            iterations[i] = its
            status.append(why)
            if not why:
                lam[i], vec[i] = l, x
        return lam, vec, iterations, status


def _rayleigh_pairs(damping, n_modes_for_damping, omega):
    if isinstance(damping, (tuple, list)) and len(damping) == 2 and all(np.ndim(p) == 1 for p in damping):
        return rayleigh_coefficients(damping)
    if np.ndim(damping) != 0:
        raise AnalysisInputError(
            f"in_wind_direct: damping is one ratio or two pairs ((omega_1, xi_1), (omega_2, xi_2)), got {damping!r}")
    xi = inputs.damping_ratios(damping, 1)[0]
    if xi == 0:
        return 0.0, 0.0
    if not (isinstance(n_modes_for_damping, (int, np.integer)) and 2 <= n_modes_for_damping <= len(omega)):
        raise AnalysisInputError(
            f"n_modes_for_damping must be an integer from 2 to {len(omega)}, got {n_modes_for_damping!r}")
    return rayleigh_coefficients([(omega[0], xi), (omega[n_modes_for_damping - 1], xi)])


def in_wind_direct(model, U, rho=AIR_DENSITY, damping=DAMPING_RATIO, aero="consistent", n_modes_for_damping=2,
                   n_branches=DEFAULT_BRANCHES, tol=PK_TOLERANCE, max_iter=DIRECT_ITERATIONS, client=None,
                   n_workers=None):
    """In-wind frequencies and damping of a :class:`flutterlab.fem.Model` by the p-k method, full order.

    The ``n_branches`` lowest natural modes are followed as branches (each labelled by its mode);
    ``damping`` and ``n_modes_for_damping`` as for :func:`direct` (Rayleigh).  Returns the table of
    :func:`in_wind` (same columns and ``.attrs``; ``method`` "p-k direct"), whose onset agrees with
    :func:`direct`'s where both find flutter.  ``client``: the branches on a cluster's workers, the
    assembled matrices sent once, as :func:`in_wind` (the table is the serial one bitwise).
    """
    rho = inputs.air_density(rho)
    aero = inputs.aero_kind(aero)
    speeds = as_speeds(U)
    iteration_settings(tol, max_iter, "in_wind_direct")
    if not (isinstance(n_branches, (int, np.integer)) and n_branches >= 1):
        raise AnalysisInputError(f"in_wind_direct: n_branches must be a positive integer, got {n_branches!r}")
    # connected first: a scheduler that does not answer is found before the assembly and the modes
    with dask_client(client, n_workers, where="in_wind_direct") as active:
        asm = assemble(model)
        terms = inputs.aero_terms_present(asm.aero_terms(aero), "the model")
        massive = int(np.count_nonzero(asm.M.diagonal() > 0))
        count = min(max(n_branches, n_modes_for_damping if isinstance(n_modes_for_damping, int) else 2), massive)
        modes = modal(model, count)
        a0, a1 = _rayleigh_pairs(damping, n_modes_for_damping, modes.omega)
        xi = modal_ratios((a0, a1), modes.omega)
        pk = _DirectPK(asm, terms, rho, (a0, a1))
        branches = _Branches(modes.omega[:n_branches], xi[:n_branches], modes.shapes[:, :n_branches])
        return _run(pk, speeds, branches, list(modes.labels), tol, max_iter, "p-k direct", active)
