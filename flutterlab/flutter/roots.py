"""What the direct solver's strategies share: groups of branches about one shift, and the
verification of every root they return.

The sparse strategies (:mod:`.projected`, :mod:`.arnoldi`) solve near groups of CLUSTER
branches adjacent in frequency, each about its shift (:func:`band_shift`); every strategy's
roots, dense ones too (:mod:`.dense`), pass :func:`checked_roots` before they reach the K loop:
backward error below :data:`.sparse.RESIDUAL_TOLERANCE` and an error estimate that resolves the
sign of the damping, else Newton's refinement (:func:`.eigen.newton_eigenpair`), else a
:class:`.sparse.SolverError`.
"""

from __future__ import annotations

import numpy as np

from .eigen import newton_eigenpair
from .sparse import ERROR_SAFETY, RESIDUAL_TOLERANCE, SolverError, backward_error, error_estimate

#: Branches per shift (adjacent in frequency): ARPACK's cost grows as the square of the roots asked.
CLUSTER = 10
#: Every root is polished by Newton until its error estimate is below ACCURACY |lambda| ...
ACCURACY = 1e-8
#: ... and, where its damping's sign is unresolved, below POLISHED |lambda| (round-off).
POLISHED = 1e-13


def branch_groups(lam_p, size=CLUSTER):
    """The branches in groups of ``size`` adjacent in frequency (one shift each)."""
    order = np.argsort(lam_p.imag)
    return [order[i:i + size] for i in range(0, len(order), size)]


def band_shift(lam) -> complex:
    """The shift for a group of roots: their mean damping, the middle of their frequency band."""
    lam = np.asarray(lam)
    return complex(lam.real.mean(), 0.5 * (lam.imag.min() + lam.imag.max()))


#: Two branches whose roots agree to this (relative) ...
SAME_ROOT = 1e-7
#: ... with vectors this parallel (MAC) are on one root; a double root's branches have independent ones.
SAME_SHAPE = 0.99


def one_root_twice(lam, X) -> tuple[int, int] | None:
    """Two branches on one root, ``(a, b)``, or None.  Each branch continues a root of its own, so two
    on one (Newton carrying a poorly converged pair onto its neighbour's root) have lost a root."""
    lam = np.asarray(lam)
    close = np.abs(lam[:, None] - lam[None, :]) <= SAME_ROOT * np.maximum(np.abs(lam)[:, None], 1e-300)
    pairs = np.argwhere(np.triu(close, 1))
    if not len(pairs):
        return None
    unit = X / np.linalg.norm(X, axis=0)
    for a, b in pairs:
        if abs(np.vdot(unit[:, a], unit[:, b])) ** 2 >= SAME_SHAPE:
            return int(a), int(b)
    return None


def checked_roots(mats, norms, lam, X, K, error=None, polish=None, residuals=None):
    """The roots with their error estimates, every one verified.

    A pair whose backward error exceeds RESIDUAL_TOLERANCE is refined by Newton, else the solve
    fails (SolverError).  The relative residual alone does not make an accurate eigenvalue: it is
    relative to ||K_s||, which the axial and rotational stiffnesses make many orders larger than
    what the low branches feel, and the eigenvalue error it allows grows with the model.  So a
    root whose error estimate exceeds ACCURACY |lambda|, or whose damping's sign the solve does
    not resolve (estimate above |sigma| / ERROR_SAFETY, but above round-off), is polished by
    Newton too.  ``error``: the estimates when the caller has them (a projected solve, whose
    Galerkin pairs make :func:`.sparse.error_estimate` read zero).  ``polish(lam, x) -> (lam, x) | None``:
    the refinement (default :func:`.eigen.newton_eigenpair` on ``mats``; one that converges to the same
    tolerance and checks the same residual).  ``residuals``: ``T(lam) X`` when the caller has formed it
    (the projected solve: three sparse products with every root's vector fewer).  Returns ``(lam, X, error)``.
    """
    if polish is None:
        polish = lambda lam, x: newton_eigenpair(*mats, lam, x)  # noqa: E731
    lam, X = np.array(lam), np.array(X)
    eta = backward_error(mats, norms, lam, X, residuals)
    error = error_estimate(mats, lam, X) if error is None else np.array(error, dtype=float)
    unresolved = ((ERROR_SAFETY * error >= np.abs(lam.real)) & (error > POLISHED * np.abs(lam))) | \
        (error > ACCURACY * np.abs(lam))
    for b in np.flatnonzero(~(eta < RESIDUAL_TOLERANCE) | unresolved):
        refined = polish(lam[b], X[:, b])
        if refined is None:
            if eta[b] < RESIDUAL_TOLERANCE:
                continue  # an acceptable root that Newton could not improve: keep it, with its error
            raise SolverError(
                f"direct: the root {lam[b]:.6g} at K = {K:.6g} has relative residual {eta[b]:.2e} "
                f"> {RESIDUAL_TOLERANCE:g} and Newton's refinement did not converge"
            )
        lam[b], X[:, b] = refined
        error[b] = error_estimate(mats, lam[b:b + 1], X[:, b:b + 1])[0]
    return lam, X, error
