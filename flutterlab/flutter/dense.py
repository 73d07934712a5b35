"""The dense strategy of the direct solver: every root of the companion matrix (Eqs. 16-17).

At each K the 2n x 2n companion problem of ``M + A_ae(K)``, ``C``, ``K_s`` is solved for all its
roots (:func:`.eigen.companion_roots`, batched over a block of K), and the roots continuing the
followed natural modes are picked by frequency and shape (:func:`.matching.select_continuing`),
then verified (:func:`.roots.checked_roots`).  ``(2n)^3`` per K: for models below
``direct.AUTO_SPARSE_DOF`` DOFs, and the reference for the sparse strategies.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .eigen import Eigen, companion_roots
from .matching import select_continuing
from .roots import checked_roots

#: Elements (complex numbers) of the (nK, n, n) aerodynamic stack held in memory at once.
STACK_ELEMENTS = 4_000_000


class DenseStrategy:
    """Dense ``M``, ``C``, ``K_s`` and the aerodynamic stack ``M + A_ae(K)`` over a block of K.

    ``aero`` the sparse bases (18 per deck, in the order of ``weights(K)``), ``pencil`` the
    problem's :class:`.sparse.SparsePencil` (the sparse matrices each root is verified with).
    """

    def __init__(self, asm, damping, aero, weights, rho, pencil, vector_dtype=complex):
        self.mass, self.damping, self.stiffness = asm.M.toarray(), damping.toarray(), asm.K.toarray()
        self.rho, self._weights, self.pencil, self.vector_dtype = rho, weights, pencil, vector_dtype
        n = self.n = asm.n
        stacked = sp.vstack([b.reshape(1, n * n) for b in aero]).tocsc()
        self._positions = np.unique(stacked.nonzero()[1])
        self._values = stacked[:, self._positions].toarray()  # (18 * n_decks, P)
        self.chunk = max(1, STACK_ELEMENTS // (n * n))

    def mass_stack(self, K):
        """``M + A_ae(K)`` for each K: a dense (nK, n, n) array."""
        K = np.asarray(K, dtype=float)
        n = self.n
        out = np.empty((len(K), n * n), dtype=complex)
        out[:] = self.mass.ravel()
        out[:, self._positions] += (self.rho * self._weights(K)) @ self._values
        return out.reshape(len(K), n, n)

    def solve(self, K, lam_p, shapes_p) -> Eigen:
        """The followed roots at each K of the block: ``lam_p`` (nK, n_b) the predicted roots,
        ``shapes_p`` (nK, n, n_b) their shapes."""
        mass = self.mass_stack(K)
        lam_all, delta_all = companion_roots(mass, self.damping, self.stiffness)
        pick = np.stack([select_continuing(lam_all[j], delta_all[j], lam_p[j], shapes_p[j])
                         for j in range(len(K))])
        lam = np.take_along_axis(lam_all, pick, axis=-1)
        delta = np.take_along_axis(delta_all, pick[:, None, :], axis=-1)
        error = np.empty(lam.shape)
        for j, k in enumerate(K):
            mats, norms = self.pencil.coefficients(float(k))
            lam[j], delta[j], error[j] = checked_roots(mats, norms, lam[j], delta[j], k)
        return Eigen(K, lam, delta.astype(self.vector_dtype), error)
