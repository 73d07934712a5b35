r"""The Arnoldi strategy of the direct solver: shift-invert Arnoldi on the linearized quadratic problem.

The sparse direct solver first tries the projected solve of :mod:`.projected` (nonlinear
Rayleigh-Ritz from the natural modes, several times cheaper: no Arnoldi restarts, no
orthogonalization against 2n-vectors); the search of this module is its fallback at any K
where that does not converge, and the complete search near each group of branches.

Choice.  At each reduced frequency only the ``n_b`` roots that continue the followed natural
modes are wanted, out of ``2n``.  Of the two anchors of the issue -- a polynomial Krylov
method (SLEPc's TOAR) or ARPACK's shift-invert mode on a linearization -- scipy offers the
second, and one shift suffices because the wanted roots form one cluster near the imaginary
axis whose neighbours are known in advance: the followed branches' eigenvalues are predicted
by the reduced (modal) problem on the followed modes (:class:`flutterlab.flutter.predictor.
ModalPredictor`), the other roots near them are the next natural modes and the mirror roots
``-i omega`` of the lowest ones, all counted from the natural frequencies.  Per-branch
continuation (Newton from each branch's root at the K before) is the alternative: it needs
``n_b`` factorizations (times Newton steps) per K instead of one, and can jump between two
close branches; below PROJECTED_DOF it solves a block's K after the first, checked against such
jumps (:mod:`.continuation`), and this search is the block's first K and the fallback.

The first companion linearization of ``T(lambda) = lambda^2 Mt + lambda C + K_s``
(``Mt = M + A_ae(K)``), ``A z = lambda B z`` with

.. math::  A = \begin{bmatrix} 0 & I \\ -K_s & -C \end{bmatrix},\quad
           B = \begin{bmatrix} I & 0 \\ 0 & \tilde M \end{bmatrix},\quad
           z = \begin{bmatrix} x \\ \lambda x \end{bmatrix},

is never formed.  The shift-invert operator ``(A - s B)^{-1} B`` (eigenvalues ``1 / (lambda - s)``)
applied to ``[x; y]`` is

.. math::  u = -T(s)^{-1}\left(\tilde M y + (C + s \tilde M) x\right),\qquad v = x + s u ,

one solve with the sparse LU of the n x n matrix ``T(s)`` (SuperLU), factored once per K.
Everything is sparse: ``Mt``, ``C``, ``K_s`` and ``T`` share one pattern, assembled per K as a
weighted sum of stored value arrays (the 18 aerodynamic bases as one sparse (18, P) matrix),
and ARPACK holds ``ncv`` vectors of length ``2n``.  Cost per K: one factorization of a banded
matrix plus a few hundred triangular solves, close to linear in n.

The sparse pencil (``Mt``, ``C``, ``K_s`` and ``T`` on one pattern) and its factorization are
:mod:`.sparse`'s, shared with the projected strategy.  Every root is checked
(:func:`.roots.checked_roots`): relative residual (:func:`.sparse.backward_error`) below
:data:`.sparse.RESIDUAL_TOLERANCE`, else refined by Newton (:func:`.eigen.newton_eigenpair`), else the
solve fails with a :class:`.sparse.SolverError`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from .eigen import companion_roots
from .matching import assignment_cost, mac_matrix, select_continuing
from .roots import band_shift, branch_groups, checked_roots
from .sparse import SolverError, SparsePencil, factorize

#: ARPACK's convergence tolerance on the Ritz values of the shift-inverted operator.
ARPACK_TOLERANCE = 1e-10
#: Arnoldi basis size per root asked (ARPACK recommends at least 2).
NCV_FACTOR = 2.0
#: The shift-invert disk is this many times the radius of the predicted band ...
SHIFT_MARGIN = 1.25
#: ... and asks for this many roots beyond those the natural frequencies place in it;
#: ENLARGEMENTS times 1.5 times more when a chosen root lies on the disk's rim.
EXTRA_ROOTS = 6
ENLARGEMENTS = 3
#: A shift's disk has at least this radius relative to |shift| (one branch alone).
MIN_RADIUS = 0.05
#: Two shifts' roots closer than this (relative) are one root.
DUPLICATE = 1e-7
#: A chosen root whose shape correlates less than this with its branch's predicted shape (MAC) was
#: missed by the group's search (a double root: :meth:`ArnoldiStrategy._recover_missed`).  The
#: prediction is the reduced modal problem on the followed modes: with the strongly coupled
#: Storebaelt derivatives on the three-span bridge it still correlates 0.6 or more with every root
#: at K = 0.18; a missed double root's stand-in correlates 0.0.
MISSED_MAC = 0.1
#: ... and gets a search of its own for this many roots about its prediction.
OWN_SEARCH_ROOTS = 6
#: Vectors of one root with a QR diagonal below this (relative) do not span its eigenspace.
DEPENDENT = 1e-6
#: A search for at least this fraction of all 2n roots, on a model of at most DENSE_SEARCH_DOF DOFs,
#: takes every root of the dense companion matrix instead (:func:`dense_nearest`), as does a search
#: ARPACK fails to converge on such a model (larger: a SolverError naming K and the shift).  ARPACK restarts
#: with a basis of nearly 2n vectors cost a dense Hessenberg QR each, and on a model whose predictions
#: place the branches far from the roots (B = 25 km for 25 m: the enlargements grew k to the whole
#: problem) one search at 236 DOFs took 180 s on a shared machine, where the dense solve of all 472
#: roots takes 0.2 s.
DENSE_SEARCH_FRACTION = 0.25
DENSE_SEARCH_DOF = 1_500


@dataclass(frozen=True)
class ShiftedRoots:
    """The roots of Eq. (14) at one K nearest a shift, as :func:`shift_invert` found them."""

    shift: complex
    #: (k,) the roots, (n, k) their vectors (unit columns)
    lam: np.ndarray
    X: np.ndarray
    #: ``(Mt, C, K_s)`` at K (sparse csc) and their Frobenius norms
    mats: tuple
    norms: tuple

    @property
    def reach(self) -> float:
        """The radius of the disk about the shift that the roots fill."""
        return float(np.abs(self.lam - self.shift).max())


class ArnoldiStrategy:
    """The followed roots at one K by shift-invert Arnoldi, one shift per group of branches.

    ``pencil`` the problem's :class:`.sparse.SparsePencil`; ``natural = (omega, index)`` the
    frequencies (rad/s) of all computed natural modes and the indices of the followed ones (to
    count the roots near the followed band), ``rayleigh = (a_0, a_1)`` the damping's coefficients.
    """

    def __init__(self, pencil, natural, rayleigh, vector_dtype=complex):
        self.pencil, self.n, self.vector_dtype = pencil, pencil.n, vector_dtype
        natural, followed_index = natural
        natural = np.asarray(natural, dtype=float)
        self._other_roots = damped_roots(np.delete(natural, followed_index), *rayleigh)
        self._natural_top = float(natural.max())

    def solve(self, K, lam_p, shapes_p):
        """One shift per group of CLUSTER branches adjacent in frequency; the union of their roots
        (duplicates merged) is matched to the predictions.  ``(lam, X, error)`` of the followed
        branches at K (``lam_p`` (n_b,) predicted, ``shapes_p`` (n, n_b) their shapes)."""
        groups = branch_groups(lam_p)
        ks = [None] * len(groups)
        found = [None] * len(groups)
        for enlargement in range(ENLARGEMENTS + 1):
            for g, members in enumerate(groups):
                if found[g] is not None:
                    continue
                lam_g = lam_p[members]
                shift = band_shift(lam_g)
                radius = max(float(np.abs(lam_g - shift).max()), MIN_RADIUS * abs(shift))
                ks[g] = ks[g] or self._roots_within(lam_p, shift, SHIFT_MARGIN * radius) + EXTRA_ROOTS
                v0 = np.concatenate([shapes_p[:, members].sum(axis=1), shapes_p[:, members] @ lam_g])
                found[g] = shift_invert(self.pencil, K, shift, ks[g], v0)
            lam_c, X, owner = _merge([f.lam for f in found], [f.X for f in found])
            pick = select_continuing(lam_c, X, lam_p, shapes_p)
            complete = True
            for g, members in enumerate(groups):
                shift, reach = found[g].shift, found[g].reach
                # each branch's root must lie strictly inside the disk its group searched completely
                # (all roots but a pair, ARPACK's most, or every root, the dense search's, fill it)
                if len(found[g].lam) < 2 * self.n - 2 and \
                        np.abs(lam_c[pick[members]] - shift).max() >= reach * (1 - 1e-9):
                    ks[g], complete = int(np.ceil(1.5 * ks[g])) + EXTRA_ROOTS, False
                    if enlargement < ENLARGEMENTS:
                        found[g] = None  # searched again, wider; after the last pass its roots stand
            if complete:
                break
        lam, X = self._recover_missed(K, lam_p, shapes_p, lam_c[pick], X[:, pick])
        lam, X, error = checked_roots(found[0].mats, found[0].norms, lam, X, K)
        return lam, X.astype(self.vector_dtype), error

    def _recover_missed(self, K, lam_p, shapes_p, lam, X):
        """The chosen roots, with those the group's search missed found again.

        A Krylov space from one start vector holds one vector of each eigenspace: of a double
        root (two identical towers' torsion modes, with no wind force to part them) the search
        finds one, and the assignment gives the second branch whatever root is left, a mirror
        root ``-i omega`` or the next mode's, with a shape orthogonal to its own (MAC 0).  Such
        a branch gets a search of its own, from its predicted shape.  Its root is taken when no
        other branch has it, or when it is a double root whose vectors there are independent:
        then the branches on it get the eigenspace's vectors nearest their predicted shapes.
        Otherwise (a poor prediction, not a missed root) the assignment's choice stands."""
        unit = shapes_p / np.linalg.norm(shapes_p, axis=0)
        correlation = np.abs(np.einsum("ib,ib->b", unit.conj(), X)) ** 2
        missed = np.flatnonzero(correlation < MISSED_MAC)
        if not missed.size:
            return lam, X
        lam, X = lam.copy(), X.copy()
        for b in missed:
            own = shift_invert(self.pencil, K, lam_p[b], OWN_SEARCH_ROOTS,
                               np.concatenate([shapes_p[:, b], lam_p[b] * shapes_p[:, b]]))
            mac = mac_matrix(unit[:, b:b + 1], own.X)
            c = int(np.argmin(assignment_cost(mac, lam_p[b:b + 1], lam_p[b:b + 1], own.lam)[0]))
            others = np.delete(np.arange(len(lam)), b)
            shared = others[np.abs(lam[others] - own.lam[c]) <= DUPLICATE * max(abs(own.lam[c]), 1.0)]
            if not shared.size:
                lam[b], X[:, b] = own.lam[c], own.X[:, c]
                continue
            members = np.append(shared, b)
            basis, r = np.linalg.qr(np.column_stack([X[:, shared], own.X[:, c]]))
            if np.abs(np.diag(r)).min() < DEPENDENT * np.abs(np.diag(r)).max():
                continue  # the root another branch has, with its vector: nothing was missed there
            lam[b] = own.lam[c]
            projected = basis @ (basis.conj().T @ unit[:, members])
            X[:, members] = projected / np.linalg.norm(projected, axis=0)
        return lam, X

    def _roots_within(self, lam_p, centre, radius) -> int:
        """How many roots lie within radius of centre: the predicted branches and their mirror
        roots (frequency -omega), and the roots of the natural modes not followed."""
        near = lambda roots: int(np.count_nonzero(np.abs(roots - centre) < radius))  # noqa: E731
        count = near(lam_p) + near(-lam_p.conj()) + near(self._other_roots)
        if abs(1j * self._natural_top - centre) < radius:
            count += EXTRA_ROOTS  # the disk reaches beyond the modes computed
        return count


def _merge(lams, vectors):
    """The union of several shifts' roots, a root found twice kept once: ``(lam, X, owner)``."""
    lam, X = np.concatenate(lams), np.concatenate(vectors, axis=1)
    owner = np.concatenate([np.full(len(l), g) for g, l in enumerate(lams)])
    keep = np.ones(len(lam), dtype=bool)
    for i in range(len(lam)):
        if not keep[i]:
            continue
        same = np.abs(lam[i + 1:] - lam[i]) <= DUPLICATE * max(abs(lam[i]), 1.0)
        keep[i + 1:] &= ~same
    return lam[keep], X[:, keep], owner[keep]


def damped_roots(omega, a0, a1) -> np.ndarray:
    """Both roots of ``lambda^2 + (a0 + a1 w^2) lambda + w^2`` for each natural frequency w."""
    b = a0 + a1 * omega**2
    disc = np.sqrt((b * b - 4 * omega**2).astype(complex))
    return np.concatenate([(-b + disc) / 2, (-b - disc) / 2])


def shift_invert(pencil: SparsePencil, K: float, shift: complex, k: int, v0=None):
    """The k roots of Eq. (14) at K nearest ``shift``: :class:`ShiftedRoots` (densely, :func:`dense_nearest`,
    when k is DENSE_SEARCH_FRACTION of all 2n roots or more on a model of at most DENSE_SEARCH_DOF DOFs)."""
    n = pencil.n
    mt_values = pencil.mass_values(K)
    mats, norms = pencil.coefficients(K)
    if n <= DENSE_SEARCH_DOF and k >= DENSE_SEARCH_FRACTION * 2 * n:
        return dense_nearest(mats, norms, shift, k)
    lu = factorize(pencil.T(shift, mt_values))
    if lu is None:
        lu = factorize(pencil.T(shift * (1 + 1e-7), mt_values))
    if lu is None:
        raise SolverError(f"sparse solve at K = {K:.6g}: T(s) singular at the shift s = {shift:.6g}")
    mt, c, _ = mats
    shifted = (c + shift * mt).tocsr()
    mt_r = mt.tocsr()

    def apply(z):
        z = np.asarray(z).reshape(-1)
        x, y = z[:n], z[n:]
        u = -lu.solve(mt_r @ y + shifted @ x)
        return np.concatenate([u, x + shift * u])

    op = spla.LinearOperator((2 * n, 2 * n), matvec=apply, dtype=complex)
    k = int(min(k, 2 * n - 2))
    ncv = int(min(2 * n, max(int(NCV_FACTOR * k) + 1, k + 20)))
    try:
        nu, Z = spla.eigs(op, k=k, which="LM", v0=v0, ncv=ncv, tol=ARPACK_TOLERANCE, maxiter=50 * k)
    except spla.ArpackError as error:  # ArpackNoConvergence too
        if n <= DENSE_SEARCH_DOF:
            return dense_nearest(mats, norms, shift, k)
        raise SolverError(f"sparse solve at K = {K:.6g}: shift-invert Arnoldi found no {k} roots near "
                          f"s = {complex(shift):.6g} ({error}); the wind forces may dwarf the structure's "
                          "(check the deck width and the masses for their units)") from None
    lam = shift + 1.0 / nu
    X = Z[:n]
    X = X / np.linalg.norm(X, axis=0)
    return ShiftedRoots(complex(shift), lam, X, mats, norms)


def dense_nearest(mats, norms, shift: complex, k: int) -> ShiftedRoots:
    """Every root of Eq. (14), of the dense companion matrix of ``mats = (Mt, C, K_s)``
    (:func:`.eigen.companion_roots`), nearest ``shift`` first: what :func:`shift_invert` returns when a
    search asks for most of them (the k asked for and the rest: the dense solve has them all)."""
    mt, c, ks = (m.toarray() for m in mats)
    lam, X = companion_roots(mt[None], c, ks)
    nearest = np.argsort(np.abs(lam[0] - shift), kind="stable")
    return ShiftedRoots(complex(shift), lam[0][nearest], X[0][:, nearest], mats, norms)
