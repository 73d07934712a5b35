r"""What the direct solver's strategies share: Eq. (14) on one sparse pattern, its factorization,
and the checks of a root.

``T(lambda) = lambda^2 Mt + lambda C + K_s`` (``Mt = M + A_ae(K)``): :class:`SparsePencil` holds
``Mt``, ``C``, ``K_s`` and ``T`` on one pattern, assembled per K as a weighted sum of stored value
arrays (the 18 aerodynamic bases as one sparse (18, P) matrix); :func:`factorize` is its sparse LU
(SuperLU), None at an exact eigenvalue.  The strategies that use them: shift-invert Arnoldi
(:mod:`.arnoldi`), the projected solve (:mod:`.projected`), the dense companion roots (:mod:`.dense`,
which verifies its roots with the sparse matrices).

Every root is checked: relative residual ``||T(lambda) x|| / ((|lambda|^2 ||Mt|| + |lambda| ||C||
+ ||K_s||) ||x||)`` (Frobenius norms, :func:`backward_error`) below :data:`RESIDUAL_TOLERANCE`, else
refined by Newton (:func:`.eigen.newton_eigenpair`), else the solve fails with a :class:`SolverError`
(:func:`.roots.checked_roots`); :func:`error_estimate` bounds each eigenvalue's error.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from ..errors import ModelError

#: A returned root must satisfy Eq. (14) to this relative residual (backward error).
RESIDUAL_TOLERANCE = 1e-10
#: A damping within this many times the solve's own error bound (:func:`error_estimate`, which grows
#: with the model) is zero: a crossing is real only when sigma changes sign by more than the solve can
#: resolve (:mod:`.analysis`), and a root whose damping's sign is unresolved is polished (:mod:`.roots`).
ERROR_SAFETY = 10.0


class SolverError(ModelError):
    """The eigen-solve did not produce roots satisfying Eq. (14) to the required residual."""


def _keys(matrix, n):
    coo = matrix.tocoo()
    return coo.col.astype(np.int64) * n + coo.row, coo.data


class SparsePencil:
    r"""``T(lambda; K) = lambda^2 (M + A_ae(K)) + lambda C + K_s`` on one sparse pattern.

    ``aero`` is the list of sparse (n, n) bases per unit air density (18 per deck, in the order
    of ``weights(K)``, which returns (..., len(aero)) flutter-derivative values).
    """

    def __init__(self, M, C, Ks, aero, weights, rho):
        n = M.shape[0]
        self.n, self.rho, self._weights = n, float(rho), weights
        keys = [_keys(m, n) for m in (M, C, Ks)] + [_keys(b, n) for b in aero]
        self._pattern_keys = np.unique(np.concatenate([k for k, _ in keys]))
        self.indices = (self._pattern_keys % n).astype(np.int32)
        self.indptr = np.searchsorted(self._pattern_keys, np.arange(n + 1, dtype=np.int64) * n).astype(np.int32)
        self.M, self.C, self.Ks = (self._on_pattern(*k) for k in keys[:3])
        # the aerodynamic values live on a subset of the pattern (the deck DOFs)
        aero_pos = np.unique(np.concatenate([np.searchsorted(self._pattern_keys, k) for k, _ in keys[3:]]))
        rows, cols, vals = [], [], []
        for i, (k, v) in enumerate(keys[3:]):
            rows.append(np.full(k.size, i))
            cols.append(np.searchsorted(aero_pos, np.searchsorted(self._pattern_keys, k)))
            vals.append(v)
        self._aero_pos = aero_pos
        self._aero = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                   shape=(len(aero), aero_pos.size)).tocsc()
        self._norms = {name: float(np.linalg.norm(values)) for name, values in
                       (("C", self.C), ("Ks", self.Ks))}

    def _on_pattern(self, keys, values):
        out = np.zeros(self._pattern_keys.size, dtype=np.result_type(values, float))
        np.add.at(out, np.searchsorted(self._pattern_keys, keys), values)
        return out

    @property
    def nnz(self) -> int:
        return int(self._pattern_keys.size)

    def matrix(self, values):
        return sp.csc_matrix((values, self.indices, self.indptr), shape=(self.n, self.n))

    def stacked(self, mass_values) -> sp.csc_matrix:
        """``[Mt; C; K_s]`` as one csc (3n, n) matrix: its product with x is ``(Mt x, C x, K_s x)`` in
        one sparse product (``T(lambda) x`` and ``T'(lambda) x`` at any lambda from them)."""
        if not hasattr(self, "_stack_layout"):
            # where each of the three value arrays lands in the stacked matrix (a column of it holds
            # column j of Mt, then of C and of K_s with their rows moved down by n and 2n); coded
            # from 1, as a sparse stacking may drop a stored zero
            codes = [self.matrix(np.arange(1, self.nnz + 1, dtype=float) + i * self.nnz) for i in range(3)]
            stack = sp.vstack(codes, format="csc")
            self._stack_layout = (stack.data.astype(np.int64) - 1, stack.indices, stack.indptr)
        order, indices, indptr = self._stack_layout
        values = np.concatenate([mass_values, self.C, self.Ks])[order]
        return sp.csc_matrix((values, indices, indptr), shape=(3 * self.n, self.n))

    def aero_weights(self, K: float) -> np.ndarray:
        """``rho FD_i(K)``, the weights of the aerodynamic bases in ``A_ae(K)`` (len(aero),)."""
        return self.rho * np.atleast_1d(self._weights(np.array([K])))[0]

    def mass_values(self, K: float) -> np.ndarray:
        """Values of ``M + A_ae(K)`` on the pattern."""
        out = self.M.astype(complex)
        out[self._aero_pos] += self._aero.T @ self.aero_weights(K)
        return out

    def projected(self, basis):
        """``(B^T M B, B^T C B, B^T K_s B, A)`` for a real basis B (n, p), ``A`` (len(aero), p, p) the
        aerodynamic bases' ``B^T A_i B``: then ``B^T (M + A_ae(K)) B = B^T M B + sum_i w_i A[i]``
        (``w = aero_weights(K)``) costs no product with an n x p block per K."""
        basis = np.asarray(basis, dtype=float)
        fixed = [basis.T @ (self.matrix(values) @ basis) for values in (self.M, self.C, self.Ks)]
        aero = []
        rows = self._aero.tocsr()
        for i in range(rows.shape[0]):
            values = np.zeros(self._pattern_keys.size, dtype=rows.dtype)
            values[self._aero_pos] = rows.getrow(i).toarray().ravel()
            aero.append(basis.T @ (self.matrix(values) @ basis))
        return (*fixed, np.array(aero))

    def mass_derivative_values(self, K: float, step=1e-6) -> np.ndarray:
        """Values of ``d(M + A_ae)/dK`` on the pattern: the weights' central difference over
        ``K (1 +- step)`` (truncation ~step^2, round-off ~eps/step relative: about 1e-10)."""
        h = step * K
        w = self.rho * np.atleast_2d(self._weights(np.array([K + h, K - h])))
        out = np.zeros(self.M.size, dtype=complex)
        out[self._aero_pos] = self._aero.T @ ((w[0] - w[1]) / (2 * h))
        return out

    def coefficients(self, K: float, mass_values=None):
        """``(Mt, C, K_s)`` at K as sparse csc matrices, and their Frobenius norms (``mass_values``:
        those of ``Mt`` when the caller has them)."""
        mt = self.mass_values(K) if mass_values is None else mass_values
        mats = (self.matrix(mt), self.matrix(self.C), self.matrix(self.Ks))
        return mats, (float(np.linalg.norm(mt)), self._norms["C"], self._norms["Ks"])

    def T(self, lam: complex, mass_values) -> sp.csc_matrix:
        return self.matrix(lam * lam * mass_values + lam * self.C + self.Ks)

    def banded_order(self):
        """``(order, values, indices, indptr)``: the reverse Cuthill-McKee ordering of the pattern
        (symmetric), and the permuted pattern with the index of each of its values in the pencil's
        value arrays; formed once.  ``P A P^T`` for a pencil matrix A is then a gather of its values."""
        if getattr(self, "_banded", None) is None:
            n = self.n
            order = reverse_cuthill_mckee(self.matrix(np.ones(self.nnz)).tocsr(), symmetric_mode=True)
            inverse = np.argsort(order)
            rows, cols = self._pattern_keys % n, self._pattern_keys // n
            keys = inverse[cols].astype(np.int64) * n + inverse[rows]
            values = np.argsort(keys)
            keys = keys[values]
            self._banded = (order, values, (keys % n).astype(np.int32),
                            np.searchsorted(keys, np.arange(n + 1, dtype=np.int64) * n).astype(np.int32))
        return self._banded

    def T_banded(self, lam: complex, mass_values) -> sp.csc_matrix:
        """``P T(lambda) P^T`` in the ordering of :meth:`banded_order`."""
        _, values, indices, indptr = self.banded_order()
        full = lam * lam * mass_values + lam * self.C + self.Ks
        return sp.csc_matrix((full[values], indices, indptr), shape=(self.n, self.n))


def times(matrix, X):
    """``matrix @ X`` for a complex block X; a real sparse matrix acts on the real and imaginary
    parts as one real block of twice the columns, which gives the same numbers as scipy's product
    (it would multiply by ``a + 0i``) at about half its cost (measured: 1.3 against 2.5 ms for C
    times 30 columns at 7,834 DOFs)."""
    if not sp.issparse(matrix) or np.iscomplexobj(matrix.data) or not np.iscomplexobj(X) or np.ndim(X) != 2:
        return matrix @ X
    X = np.ascontiguousarray(X, dtype=complex)
    return np.ascontiguousarray(matrix @ X.view(float)).view(complex)


def backward_error(mats, norms, lam, X, R=None) -> np.ndarray:
    """Relative residual of each pair (lam[j], X[:, j]) of Eq. (14) (Frobenius coefficient norms);
    ``R``: the residuals ``T(lam) X`` when the caller has formed them already."""
    lam = np.asarray(lam)
    if R is None:
        mt, c, ks = mats
        R = (mt @ X) * lam**2 + times(c, X) * lam + times(ks, X)
    scale = (np.abs(lam) ** 2 * norms[0] + np.abs(lam) * norms[1] + norms[2]) * np.linalg.norm(X, axis=0)
    return np.linalg.norm(R, axis=0) / scale


def error_estimate(mats, lam, X) -> np.ndarray:
    r"""Estimated error of each eigenvalue: the first-order correction its residual calls for.

    ``|x^H r| / |x^H T'(lambda) x|`` with ``r = T(lambda) x`` and ``T' = 2 lambda Mt + C``: the
    Newton (Rayleigh-functional) correction with the left eigenvector taken as x, exact to first
    order for the aerodynamically uncoupled branches (complex-symmetric T) whose damping sits at
    round-off.  (The normwise bound ``eta (|lambda|^2 ||Mt|| + ...) / |x^H T' x|`` is useless here:
    the axial and rotational stiffnesses make ``||K_s||`` many orders larger than what the low
    branches feel.)  A damping below this is not resolved by the solve.
    """
    mt, c, ks = mats
    lam = np.asarray(lam)
    X = X / np.linalg.norm(X, axis=0)
    MX, CX = mt @ X, times(c, X)
    R = MX * lam**2 + CX * lam + times(ks, X)
    derivative = np.abs(np.einsum("ij,ij->j", X.conj(), MX * (2 * lam) + CX))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(np.einsum("ij,ij->j", X.conj(), R)) / derivative


def factorize(matrix, options=None):
    """SuperLU's LU of ``matrix`` (``options``: splu's keywords; default its own), None when exactly singular."""
    try:
        return spla.splu(matrix.tocsc(), **(options or {}))
    except RuntimeError:  # exactly singular: the shift is an eigenvalue
        return None


class ReorderedLU:
    """The LU of ``P A P^T`` (``order``: P's rows) solving with A: ``A^{-1} B = P^T (P A P^T)^{-1} P B``,
    and with ``A^T`` or ``A^H`` (``trans`` "T" or "H", as SuperLU's): ``(P A P^T)^H = P A^H P^T``, so
    the same permutations."""

    def __init__(self, lu, order):
        self.lu, self.order = lu, order
        self.inverse = np.argsort(order)

    def solve(self, B, trans="N"):
        return self.lu.solve(np.ascontiguousarray(np.asarray(B)[self.order]), trans=trans)[self.inverse]
