r"""Natural modes of a finite-element model: :func:`modal`.

Solves the generalized symmetric eigenproblem of the constrained system

.. math::  K \phi_j = \omega_j^2 M \phi_j, \qquad \Phi^T M \Phi = I,

for the ``n_modes`` lowest ``\omega_j`` with ARPACK's Lanczos iteration in
shift-invert mode (:func:`scipy.sparse.linalg.eigsh`, ``mode="normal"``), as
the paper does (section 4.1.1, ARPACK).  The default shift is ``sigma = 0``
(``K`` is known to be non-singular: the assembly's mechanism check factorized
it, and that sparse LU is reused as the shift-invert operator).  The
start vector is fixed, so the result is deterministic; each shape is scaled to
unit generalized mass and signed so that its largest component is positive.
Small systems (fewer than ``DENSE_LIMIT`` DOFs, or when ``n_modes`` is close to
``n``) are solved densely with :func:`scipy.linalg.eigh`.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as spla

from .. import _validate
from .assembly import assemble
from .model import Model
from ..errors import ModelError
from ..modes import Modes, classification
from ..modes.core import _assembly_deck_shapes

#: Below this many reduced DOFs the eigenproblem is solved densely.
DENSE_LIMIT = 200
#: Seed of the fixed ARPACK start vector.
START_VECTOR_SEED = 20130601


def natural_modes(asm, n_modes: int, sigma: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(omega (m,), shapes (n, m))`` of an :class:`~flutterlab.fem.assembly.Assembly`, ascending."""
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise ModelError(f"modal: n_modes must be a positive integer, got {_validate.show(n_modes)}")
    massive = np.count_nonzero(asm.M.diagonal() > 0)
    if n_modes > massive:
        raise ModelError(f"modal: asked for {n_modes} modes, the model has only {massive} DOFs with mass")
    # one mode beyond those asked for, so that a repeated frequency at the last one is seen whole
    # (its symmetric member is kept: mirror_rotation orders them so)
    computed = min(n_modes + 1, massive)
    if asm.n < DENSE_LIMIT or computed >= asm.n - 1:
        eigenvalues, shapes = _dense(asm, computed)
    else:
        eigenvalues, shapes = _arpack(asm, computed, sigma)
    order = np.argsort(eigenvalues)
    eigenvalues, shapes = eigenvalues[order], shapes[:, order]
    if eigenvalues[0] <= 0:
        raise ModelError(f"modal: a non-positive eigenvalue {eigenvalues[0]:.3e}: the model is unstable "
                         "(e.g. compressive geometric stiffness)")
    omega, shapes = _resolved_repeated(asm, np.sqrt(eigenvalues), _normalize(asm.M, shapes))
    return omega[:n_modes], shapes[:, :n_modes]


def _resolved_repeated(asm, omega, shapes):
    """Repeated frequencies' modes rotated into symmetric and antisymmetric ones
    (:func:`flutterlab.modes.classification.mirror_rotation`), their frequencies the Rayleigh
    quotients of the rotated shapes: what the eigensolver left to round-off, decided by rule."""
    if not classification.degenerate_clusters(omega) or len(asm.deck_stations()) < 3:
        return omega, shapes
    rotation = classification.mirror_rotation(omega, _assembly_deck_shapes(asm, shapes), getattr(asm, "B_ref", None))
    if np.array_equal(rotation, np.eye(omega.size)):
        return omega, shapes
    rotated = _normalize(asm.M, shapes @ rotation)
    quotients = np.einsum("im,im->m", rotated, asm.K @ rotated)
    changed = np.any(rotation != np.eye(omega.size), axis=0)
    omega = np.where(changed, np.sqrt(quotients), omega)
    return omega, rotated


def _dense(asm, n_modes):
    K, M = asm.K.toarray(), asm.M.toarray()
    massive = np.flatnonzero(np.diag(M) > 0)
    if massive.size < asm.n:
        # massless DOFs: condense them statically (their eigenvalues are infinite)
        return _dense_condensed(K, M, massive, n_modes)
    values, vectors = la.eigh(K, M, subset_by_index=(0, n_modes - 1))
    return values, vectors


def _dense_condensed(K, M, massive, n_modes):
    n = K.shape[0]
    free = np.setdiff1d(np.arange(n), massive)
    G = np.zeros((n, massive.size))
    G[massive, np.arange(massive.size)] = 1.0
    G[free] = -np.linalg.solve(K[np.ix_(free, free)], K[np.ix_(free, massive)])
    values, vectors = la.eigh(G.T @ K @ G, G.T @ M @ G, subset_by_index=(0, n_modes - 1))
    return values, G @ vectors


def _arpack(asm, n_modes, sigma):
    v0 = np.random.default_rng(START_VECTOR_SEED).standard_normal(asm.n)
    ncv = min(asm.n, max(2 * n_modes + 1, 20))
    options = dict(k=n_modes, M=asm.M.tocsc(), which="LM", mode="normal", v0=v0, ncv=ncv)
    if sigma is None:
        # shift 0: (K - 0 M)^{-1} is the factorization already made by the mechanism check
        solve = asm.stiffness_solver()
        OPinv = spla.LinearOperator((asm.n, asm.n), matvec=solve, matmat=solve, dtype=float)
        return spla.eigsh(asm.K.tocsc(), sigma=0.0, OPinv=OPinv, **options)
    return spla.eigsh(asm.K.tocsc(), sigma=sigma, **options)


#: Components within this (relative) of a shape's largest one tie for "largest" (the sign rule).
SIGN_TIE = 1e-6


def _normalize(M, shapes):
    """Unit generalized mass, and the sign that makes the largest component positive: the first
    DOF (in order) within SIGN_TIE of the largest, since an antisymmetric mode's largest motion
    comes in mirror pairs of one size whose order round-off would otherwise decide."""
    generalized = np.einsum("im,im->m", shapes, M @ shapes)
    shapes = shapes / np.sqrt(generalized)
    size = np.abs(shapes)
    largest = np.argmax(size >= (1 - SIGN_TIE) * size.max(axis=0), axis=0)
    signs = np.sign(shapes[largest, np.arange(shapes.shape[1])])
    return shapes * np.where(signs == 0, 1.0, signs)


def modal(model, n_modes: int, sigma: float | None = None):
    """The ``n_modes`` lowest natural modes of ``model`` as :class:`flutterlab.modes.Modes`.

    ``omega`` in rad/s, ascending; shapes mass-normalized on the reduced DOFs
    (``Phi^T M Phi = I``).  ``sigma`` overrides the ARPACK shift (rad^2/s^2).
    """
    if not isinstance(model, Model):
        raise ModelError(f"modal needs a flutterlab Model, got {type(model).__name__}; read a file with "
                         f"flutterlab.fem.read_model(path)")
    asm = assemble(model)
    omega, shapes = natural_modes(asm, n_modes, sigma)
    # A model without a deck gets B_ref None: its modes are fine, they just carry no aerodynamics.
    return Modes.from_assembly(asm, omega, shapes, B_ref=asm.B_ref)
