r"""The followed branches of the direct problem, predicted by the reduced problem on the followed
natural modes: what every strategy of :func:`.direct.direct` matches its roots to."""

from __future__ import annotations

import numpy as np

from .eigen import companion_roots


class ModalPredictor:
    r"""The followed branches predicted by the reduced problem on the followed natural modes.

    With the mass-normalized shapes ``Phi`` (n, m) of the followed modes, Eq. (14) projected
    (the multi-mode Eq. 19 with the Rayleigh ratios) gives at each K ``m`` roots
    ``hat lambda_b`` (the m of largest imaginary part out of 2m, one per mode: no threshold)
    and shapes ``Phi y_b``.  They continue the natural modes by construction, and the full
    roots are matched to them (:func:`.matching.select_continuing`).  The 18 projected bases
    are computed once (sparse times Phi): nothing n x n is formed.
    """

    def __init__(self, asm, aero, weights, rho, rayleigh, shapes):
        a0, a1 = rayleigh
        self.shapes, self.rho, self._weights = shapes, rho, weights
        m = shapes.shape[1]
        self.mass = shapes.T @ (asm.M @ shapes)
        self.stiffness = shapes.T @ (asm.K @ shapes)
        self.damping = a0 * self.mass + a1 * self.stiffness
        self._bases = np.stack([shapes.T @ (b @ shapes) for b in aero]).reshape(len(aero), m * m)

    def predict(self, K):
        """``(hat lambda (nK, m), Y (nK, m, m))`` in modal coordinates, columns by branch."""
        K = np.asarray(K, dtype=float)
        m = self.mass.shape[0]
        stack = self.mass + ((self.rho * self._weights(K)) @ self._bases).reshape(len(K), m, m)
        lam, y = companion_roots(stack, self.damping, self.stiffness)
        keep = np.argsort(-lam.imag, axis=-1)[:, :m]
        return np.take_along_axis(lam, keep, axis=-1), np.take_along_axis(y, keep[:, None, :], axis=-1)

    def shapes_of(self, y_p):
        """The predicted branches' shapes ``Phi y`` (nK, n, n_b), unit columns."""
        shapes = np.einsum("im,kmb->kib", self.shapes, y_p)
        return shapes / np.linalg.norm(shapes, axis=1, keepdims=True)
