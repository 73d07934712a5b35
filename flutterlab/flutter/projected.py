r"""The projected strategy of the direct solver, the sparse solver's fast path: Eq. (14) projected on the natural modes, expanded by
residual inverse iteration (nonlinear Rayleigh-Ritz).

At a reduced frequency K only the ``n_b`` followed roots of Eq. (14) are wanted, and the
natural modes already span them to a good approximation: the reduced problem on the followed
modes predicts them (:class:`.predictor.ModalPredictor`).  So the roots are sought in a basis
``V`` (n x p, orthonormal) that starts as the computed natural modes -- the followed ones and
the PROJECTED_EXTRA_MODES beyond -- with the roots converged at the last K solved in the same block of K
(a warm start that saves about a third of the factorizations; a root then depends on the earlier K
of its block only within its accuracy, and on nothing else: the blocks are the same serially and
on a cluster, so the roots are too), and grows:

.. math::  V^H T(\lambda) V\, y = 0,\qquad x = V y,\qquad
           V \leftarrow \operatorname{orth}\,[\,V,\; w\,]

for the roots not yet converged (Galerkin projection of the quadratic problem: a p x p
problem, solved densely; with the expansion, the nonlinear Arnoldi method of Voss, BIT 44,
2004).  The first expansion is residual inverse iteration (Neumaier, SIAM J. Numer. Anal. 22,
1985), ``w = T(s_g)^{-1} T(\lambda) x`` with one sparse LU per group of CLUSTER branches at the
group's predicted shift: for the stiff components of the eigenvector's error ``e`` (the axial,
shear and local motions the modes leave out) ``T(s)^{-1} T(\lambda) e \approx e``, so this is the
modes' static correction.  The further ones are inverse iteration at the current Ritz values,
``w = T(\theta)^{-1} T'(\theta) x`` (Newton's direction; one LU per root, or per cluster of roots
within SHARED of each other): convergence is then fast, two to four expansions from the modes
to round-off on the test models, where a fixed shift converged linearly at about 1/30 per
expansion.  A root nearly converged (its error estimate on the corrected vector below CORRECTED)
is expanded instead by that correction, which its group's kept LU solved already: with the
Rayleigh-Ritz step it gains the static correction's 1/30, enough, at no new LU.  And when only a
few roots are left after such an expansion (LOCAL_ROOTS), only they are solved again, by Newton's
method on the p x p problem from their last Ritz pairs, the converged ones locked (their pairs
kept), instead of the whole ``2p x 2p`` eig and the residuals of every root.  Cost per K: a few
dozen sparse LUs of a banded matrix, sparse products with
``n x q`` blocks, dense ``n x p`` products and a ``2p x 2p`` eigen-solve -- close to linear in
n, with no Arnoldi restarts.

The p x p problem is well scaled where it matters -- the basis is the smooth motions of the
modes and their corrections -- and is solved by the companion matrix like the multi-mode
problem.  (Solving it reversed about a shift in the band was tried: no more accurate.)  The
attainable accuracy is that of the model: round-off in the stiff ``K_s`` limits every
solver's low roots to about ``eps kappa``, 1e-9 to 1e-8 relative on the finer test meshes,
where Newton's method from the dense and the projected roots stops that far apart.

A Galerkin pair has ``x^H T(lambda) x = 0`` (to the round-off of the p x p solve), so the
error estimate of :func:`.sparse.error_estimate` (the first-order correction ``x^H r / x^H T' x``) reads about
zero on it.  The estimate is taken instead on the vector after one more residual inverse
iteration, ``x' = x - T(s)^{-1} r`` (the correction the residual still calls for), and never
below how far the root moved in the last expansion -- unless that expansion had nothing to add:
every Newton direction of the roots not yet converged already lay in the basis (to DEPENDENT),
so the Ritz pairs are final and their last step is not their error.

Nothing guarantees that the basis catches a root the modes do not resemble; but the roots
wanted are, by definition (:func:`.matching.select_continuing`), those that continue the
natural modes, each is verified (backward error of Eq. 14), and a K where the iteration does
not converge within PROJECTED_ITERATIONS expansions is solved by shift-invert Arnoldi
(:mod:`.arnoldi`), the complete search near each group.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .eigen import companion_roots
from .matching import select_continuing
from .roots import band_shift, branch_groups, checked_roots, one_root_twice
from .sparse import RESIDUAL_TOLERANCE, ReorderedLU, SolverError, backward_error, error_estimate, factorize, times as _times

#: A projected root has converged when its backward error is below RESIDUAL_TOLERANCE and its
#: eigenvalue moved by less than this (relative) in the last expansion.  (The backward error
#: alone does not make an accurate eigenvalue: it is relative to ||K_s||.)  Expansions
#: converge linearly at a rate of about 1/30, so the eigenvalue is then good to ~1e-10.
PROJECTED_STEP = 1e-9
#: Expansions before the K is left to shift-invert Arnoldi.
PROJECTED_ITERATIONS = 10
#: A root whose step is more than this fraction of its previous one has stagnated.
STAGNATION = 0.5
#: ... and its error is taken as this many of its last steps.
STAGNANT_ERROR = 10.0
#: A pending root whose error estimate on its corrected vector (:func:`_settled`) is below this
#: (relative) is expanded by that correction, ``T(s_g)^{-1} r`` (solved already with its group's kept
#: LU), instead of a Newton direction at its Ritz value (a new LU): with the basis's Rayleigh-Ritz
#: the correction gains about 1/30 a step (the static correction's rate), so one step takes such a
#: root below PROJECTED_STEP.  Measured on the 7,834-DOF bridge: of the roots still pending after the
#: static correction, 20-80 % per K had estimates of 1e-9..1e-7.  Never twice in a row for a root
#: (a correction that lay in the basis already would add nothing again).
CORRECTED = 3e-8
#: When no more than this many roots are left to solve after an expansion by Newton's directions or
#: corrections, only they are solved again: each by Newton's method on the p x p problem from its
#: last Ritz pair, to a root nearer to it than a tenth of the distance to any other Ritz value of
#: the last eig (else the full eig and the matching decide).  The others are locked: their Ritz
#: pairs, residuals and errors from the expansion that converged them.  The full 2p x 2p eig, the
#: matching and the residuals of all roots cost about 100 ms at 7,834 DOFs for the one or two roots of
#: such a tail (measured: 5 of 16 K ended with one); a local solve, a few ms a root.
LOCAL_ROOTS = 12
#: Locked are the roots that stopped moving (step below PROJECTED_STEP) and those whose error estimate
#: on the corrected vector (:func:`_settled`) is below LOCKED relative.  (A tenth of PROJECTED_STEP: a
#: root locked with an estimate of 9e-10 kept an error of 5e-9 on the 7,834-DOF bridge, which the next
#: Rayleigh-Ritz took to 4e-10.)
LOCKED = 1e-10
#: ... in this many of Newton's steps on the p x p problem at most.
LOCAL_STEPS = 12
#: Roots this close (relative) share one factorization in an expansion.
SHARED = 1e-2
#: A new direction is dropped when orthogonalization leaves less than this of its norm.  What
#: is left, a fraction r of the direction, is computed to a relative accuracy of about eps / r
#: (the round-off of the products with V is eps of the whole): below r = sqrt(eps) it is more
#: round-off than new content.  Such directions are not harmless: their round-off is rich in
#: the stiff axial and rotational motions, it inflates the reduced K_s and with it the error of
#: every root of the p x p solve.  (With 1e-10 the cantilever's roots, converged to 1e-13,
#: moved by 1e-8 after one such expansion and then diverged, on some BLAS kernels and not on
#: others: the fallbacks to Arnoldi of issue 19.)
DEPENDENT = float(np.sqrt(np.finfo(float).eps))
#: A direction of which orthogonalization left less than this fraction is orthogonalized a third
#: time (see :meth:`Projection.expand`).
#: (Measured on the multi-pylon bridges: the warm start's and the static corrections' directions keep
#: 1e-4..0.2 of their norm, Newton's 1e-8..1e-6; with or without the third pass the basis is
#: orthonormal to 3e-14 at 7,834 DOFs.  So the two large expansions of a K take two passes, the
#: Newton ones three, as before.)
THIRD_PASS = 1e-3
#: SuperLU's options for the expansions' LUs, of ``P T(s) P^T`` in the pencil's reverse
#: Cuthill-McKee ordering (:meth:`.sparse.SparsePencil.banded_order`, formed once per problem):
#: no column ordering per LU (SuperLU's default, COLAMD on the pattern of ``A^T A``, is recomputed at
#: every LU of the same pattern).  Measured (CPU, min of 4): 7,834 DOFs 0.0123
#: against 0.0136 s per LU, 15,862 DOFs 0.0237 against 0.0300 s; L + U 6 % and 16 % smaller.  These
#: LUs only make expansion directions and the corrections the error estimates are taken on; Newton's
#: polishing (:mod:`.roots`) and the crossings' refinement keep SuperLU's defaults.  Threshold pivoting
#: (a diagonal pivot kept while it is a tenth of its column's largest entry, the usual relaxation):
#: at 15,862 DOFs L + U 12 % smaller, an LU 20-24 against 24-26 ms, the solves' backward errors the
#: same (1e-22 relative to ||T||_F, four shifts in the band); the 7,834-DOF sweep's blocks 0.479 -> 0.456
#: CPU s per K (in-process A/B), roots within 2e-11.
BANDED_OPTIONS = {"permc_spec": "NATURAL", "diag_pivot_thresh": 0.1}


def _adjoint_times(V, W):
    """``V^H W`` as ``conj(V^T conj(W))``: conjugates the small factors, never the n x p basis."""
    return np.conj(V.T @ np.conj(W))


class Projection:
    r"""``V^H T(lambda) V`` on a growing orthonormal basis V, kept up to date.

    ``mats = (Mt, C, K_s)`` (sparse, at one K) and ``norms`` their Frobenius norms (for the
    backward error); ``basis`` (n, p0) orthonormal columns and ``products`` the three
    ``(Mt V, C V, K_s V)`` on it, or ``reduced`` the three ``V^H A V`` (for the first reduced
    matrices only); ``hermitian`` says which of the three are.  Only V is kept (n x p, in a buffer
    that grows by half when full), not the products A V: the residuals of k Ritz pairs
    ``T(lambda) X``, ``X = V y``, are three sparse products with X (3 nnz(T) k multiply-adds, about
    30 n k on the multi-pylon bridges, whose pattern has about 10 nonzeros a row) instead of three
    dense ``(A V) y`` (3 p n k, p ~ 100), and an expansion by q columns costs three sparse products
    with an n x q block (four when ``Mt`` is not Hermitian: ``Q^H Mt V = (Mt^H Q)^H V``) and the new
    rows and columns of the three reduced matrices.  (Keeping A V also held three more n x p buffers.)

    A real starting basis (the natural modes) is kept apart, ``V = [B, Vc]`` with B real: every
    product with V (``V^H W``, ``V S``) takes B's part as one real product with the real and
    imaginary parts of the complex block side by side, half the multiply-adds of a complex product
    with ``B + 0i``, which gives the same numbers to round-off.  B is 40 of the 60-110 columns
    of a K on the multi-pylon bridges (measured at 7,834 DOFs, n x 93 against n x 30: 6.2
    against 7.7 ms for ``V^H W``).
    """

    def __init__(self, mats, norms, basis, products, hermitian=(False, False, False), capacity=None, reduced=None):
        self.mats, self.norms, self.hermitian = [m.tocsr() for m in mats], norms, hermitian
        n, p = basis.shape
        self._size, self._last, self._adjoints = p, None, {}
        real = not np.iscomplexobj(basis)
        # B, the real leading columns (none for a complex basis), and the complex ones after it
        self._real = np.ascontiguousarray(basis, dtype=float) if real else np.empty((n, 0))
        self._p0 = self._real.shape[1]
        # room for what the expansions of one K add (``capacity`` columns in all, when the caller
        # knows): a buffer that grows is copied, and the old and new ones are held at once
        self._buffer = np.empty((n, max(capacity or 2 * p, p) - self._p0), dtype=complex)
        if not real:
            self._buffer[:, :p] = basis
        # ``reduced``: the three ``V^H A V`` when the caller has them (products is then not used)
        self.reduced = [np.asarray(r, dtype=complex) for r in reduced] if reduced is not None else \
            [self.adjoint_times(np.asarray(product, dtype=complex)) for product in products]

    @property
    def size(self) -> int:
        return self._size

    @property
    def V(self):
        """The basis (n, p), complex (a copy when it has a real part: :meth:`times` and
        :meth:`adjoint_times` do the products without one)."""
        complex_part = self._buffer[:, : self._size - self._p0]
        return np.hstack([self._real, complex_part]) if self._p0 else complex_part

    def adjoint_times(self, W):
        """``V^H W`` (p, q) for a complex block W (n, q)."""
        W = np.ascontiguousarray(W, dtype=complex)
        p0 = self._p0
        out = np.empty((self._size, W.shape[1]), dtype=complex)
        if p0:
            out[:p0] = (self._real.T @ W.view(float)).view(complex)
        if self._size > p0:
            out[p0:] = _adjoint_times(self._buffer[:, : self._size - p0], W)
        return out

    def times(self, S):
        """``V S`` (n, q) for complex coordinates S (p, q)."""
        p0 = self._p0
        if not p0:
            return self._buffer[:, : self._size] @ S
        out = (self._real @ np.ascontiguousarray(S[:p0], dtype=complex).view(float)).view(complex)
        if self._size > p0:
            out += self._buffer[:, : self._size - p0] @ S[p0:]
        return out

    def _append(self, block):
        n, capacity = self._buffer.shape
        p, q = self._size - self._p0, block.shape[1]
        if p + q > capacity:
            grown = np.empty((n, max(p + q, capacity + capacity // 2)), dtype=complex)
            grown[:, :p] = self._buffer[:, :p]
            self._buffer = grown
        self._buffer[:, p:p + q] = block
        self._size += q

    def _adjoint(self, i):
        """``mats[i]^H`` (csr), formed once: the left block of a non-Hermitian reduced matrix."""
        if i not in self._adjoints:
            self._adjoints[i] = self.mats[i].conj().T.tocsr()
        return self._adjoints[i]

    def expand(self, W) -> int:
        """Orthonormalize W against V (classical Gram-Schmidt twice, the dependent directions
        dropped, once more on the others normalized, then QR) and append what is independent;
        returns the number of columns added."""
        n = self._buffer.shape[0]
        W = np.array(W, dtype=complex)
        norms = np.linalg.norm(W, axis=0)
        W = W[:, norms > 0] / norms[norms > 0]
        if W.shape[1] == 0 or self.size >= n:
            return 0
        for _ in range(2):
            W -= self.times(self.adjoint_times(W))
        # what is left of each direction, as a fraction of it: drop the dependent ones *before*
        # the QR, and orthonormalize the others as unit vectors.  (A QR of the raw remainders, a
        # few of 1e-10 among others of 1e-5, takes the round-off of the small ones as basis
        # directions and removes their span from the good ones: the first Newton expansion then
        # added nothing, measured on the multi-pylon bridge, and the roots converged one
        # expansion later, or were left to Newton.)
        left = np.linalg.norm(W, axis=0)
        keep = left > DEPENDENT
        if not keep.any():
            return 0
        W = W[:, keep] / left[keep]
        # after two passes a remainder is orthogonal to V to about eps of its own norm when the
        # first pass left much more than round-off of it (Giraud, Langou and Rozloznik, 2005,
        # "twice is enough"); once more for the directions that had little left
        small = left[keep] < THIRD_PASS
        if small.any():
            W[:, small] -= self.times(self.adjoint_times(W[:, small]))
        Q, R = np.linalg.qr(W)
        keep = np.abs(np.diag(R)) > DEPENDENT
        Q = Q[:, keep][:, : n - self.size]
        if Q.shape[1] == 0:
            return 0
        Q = np.ascontiguousarray(Q)
        for i, matrix in enumerate(self.mats):
            new = _times(matrix, Q)
            top = self.adjoint_times(new)
            # a Hermitian matrix (C and K_s are real symmetric; Mt = M + A_ae is not) saves a
            # product: Q^H C V = (V^H C Q)^H; else Q^H Mt V = (Mt^H Q)^H V
            left = top.conj().T if self.hermitian[i] else self.adjoint_times(_times(self._adjoint(i), Q)).conj().T
            corner = _adjoint_times(Q, new)
            self.reduced[i] = np.block([[self.reduced[i], top], [left, corner]])
        self._append(Q)
        return Q.shape[1]

    def roots(self):
        """All 2p Ritz values and their coordinate vectors (p, 2p), unit columns: the companion
        solve of the p x p problem (:func:`.eigen.companion_roots`)."""
        mt, c, ks = self.reduced
        lam, y = companion_roots(mt[None], c, ks)
        return lam[0], y[0]

    def nearest_roots(self, lam, y, limit):
        r"""The Ritz pairs of the p x p problem nearest the pairs ``(lam, y)`` (k,), (p, k): Newton's
        method on it from each (the Rayleigh functional iteration, inverse iteration
        ``z <- T(theta)^{-1} T'(theta) z`` with ``theta <- theta - z^H T(theta) z / z^H T'(theta) z``),
        until the step stops shrinking.  ``(lam, y)`` with unit columns, or None when one does not
        converge within ``limit`` (k,) of its start in LOCAL_STEPS steps (or T(theta) is singular).  The
        eig's Ritz values and these agree to the round-off of the p x p problem."""
        mt, c, ks = self.reduced
        found, vectors = np.empty(lam.size, dtype=complex), np.empty(y.shape, dtype=complex)
        for j, (theta, z, most) in enumerate(zip(lam, y.T, limit)):
            start, last = theta, np.inf
            for _ in range(LOCAL_STEPS):
                T, derivative = theta * theta * mt + theta * c + ks, 2 * theta * mt + c
                try:
                    z = np.linalg.solve(T, derivative @ z)
                except np.linalg.LinAlgError:
                    return None
                z /= np.linalg.norm(z)
                delta = (z.conj() @ (T @ z)) / (z.conj() @ (derivative @ z))
                theta = theta - delta
                if not abs(delta) < 0.5 * last:
                    break
                last = abs(delta)
            if not (np.isfinite(theta) and abs(theta - start) <= most) or \
                    not last <= 1e3 * np.finfo(float).eps * abs(theta):
                return None
            found[j], vectors[:, j] = theta, z
        return found, vectors

    def derivatives(self, lam, y, columns):
        """``T'(lambda) V y = (2 lambda Mt + C) V y`` (n, k) of the pairs ``columns``: the inverse
        iteration's right-hand sides (from the products :meth:`residuals` formed for the same pairs,
        when it did)."""
        if self._last is not None and self._last[0] is lam and self._last[1] is y:
            mx, cx = self._last[2][:, columns], self._last[3][:, columns]
        else:
            X = self.times(y[:, columns])
            mx, cx = self.mats[0] @ X, _times(self.mats[1], X)
        return mx * (2 * lam[columns]) + cx

    def residuals(self, lam, y):
        """``(X, R)``: the Ritz vectors ``X = V y`` and their residuals ``T(lambda) X`` (n, k), by
        sparse products with X."""
        mt, c, ks = self.mats
        X = self.times(y)
        mx, cx = mt @ X, _times(c, X)
        self._last = (lam, y, mx, cx)
        return X, mx * lam**2 + cx * lam + _times(ks, X)


class ShiftedSolves:
    """``T(s)^{-1} B`` at one K, with one sparse LU per shift (of ``P T(s) P^T`` in the pencil's
    banded ordering, BANDED_OPTIONS).

    The groups' shifts are kept (``keep=True``: the error estimate solves with them again);
    an LU at a Ritz value serves one expansion and is freed (a 24,000-DOF model's LU holds
    tens of MB, and an expansion takes a few dozen)."""

    def __init__(self, pencil, mass_values):
        self.pencil, self.mass_values = pencil, mass_values
        self._kept = {}
        self.factorizations = 0

    def _factor(self, shift):
        self.factorizations += 1
        order = self.pencil.banded_order()[0]
        lu = factorize(self.pencil.T_banded(shift, self.mass_values), BANDED_OPTIONS)
        if lu is None:  # the shift is an eigenvalue: move it off
            lu = factorize(self.pencil.T_banded(shift * (1 + 1e-7), self.mass_values), BANDED_OPTIONS)
        return None if lu is None else ReorderedLU(lu, order)

    def __call__(self, shift: complex, B, keep: bool = False):
        if shift in self._kept:
            lu = self._kept[shift]
        else:
            lu = self._factor(shift)
            if keep:
                self._kept[shift] = lu
        return None if lu is None else lu.solve(np.asarray(B, dtype=complex))


@dataclass(frozen=True)
class ProjectedRoots:
    """The followed roots at one K as :func:`projected_roots` found them."""

    #: (n_b,) the roots, (n, n_b) their Ritz vectors and residuals ``T(lambda) x``
    lam: np.ndarray
    X: np.ndarray
    R: np.ndarray
    #: the shift of each group (:func:`.roots.band_shift`), whose factorizations are kept
    shifts: list
    #: expansions of the basis it took
    expansions: int
    #: (n_b,) how far each root moved in the last expansion (STAGNANT_ERROR times that where it
    #: stagnated): a bound on its error
    moved: np.ndarray
    #: the corrections ``T(s_g)^{-1} r`` of these X and R solved already (branch -> (n,) vector)
    corrections: dict


def projected_roots(projection, solves, groups, predicted_coordinates, lam_predicted, select):
    """The followed roots at one K by nonlinear Rayleigh-Ritz, or None when it does not converge.

    ``groups`` lists the branch indices of each group of CLUSTER: the first expansion solves
    with ``T(s_g)`` at each group's predicted shift (:func:`band_shift`), the further ones at
    the current Ritz values of the roots not converged (``solves(s, B)`` factors it).
    ``predicted_coordinates`` (p0, n_b) the
    predicted shapes in the starting basis, ``select(lam, Y, lam_p, Y_p)`` the matching of
    candidates to predictions (:func:`.matching.select_continuing`).  A root has converged when
    its backward error is below RESIDUAL_TOLERANCE and its eigenvalue moved by less than
    PROJECTED_STEP in the last expansion, or stagnated there, or (after the first expansion) its
    error estimate on the corrected vector is below PROJECTED_STEP.  Returns :class:`ProjectedRoots`.
    """
    previous = None
    n_b = len(lam_predicted)
    previous_step = np.full(n_b, np.inf)
    corrected = np.zeros(n_b, dtype=bool)  # expanded by their corrections in the last expansion
    estimates = np.full(n_b, np.inf)
    shifts = [band_shift(lam_predicted[members]) for members in groups]
    local, corrections = None, {}
    for iteration in range(PROJECTED_ITERATIONS + 1):
        found = None if local is None else \
            projection.nearest_roots(lam[local], _padded(y[:, local], projection.size), limit)
        if found is None:
            local = None
            lam_all, Y = projection.roots()
            if lam_all.size < n_b:
                return None
            coordinates = np.zeros((projection.size, n_b), dtype=complex)
            coordinates[: predicted_coordinates.shape[0]] = predicted_coordinates
            pick = select(lam_all, Y, lam_predicted, coordinates)
            lam, y = lam_all[pick], Y[:, pick]
            X, R = projection.residuals(lam, y)
            eta = backward_error(projection.mats, projection.norms, lam, X, R)
            corrections = {}
        else:
            # LOCAL_ROOTS: the pending roots solved again, the others locked
            lam, y, X, R, eta = lam.copy(), _padded(y, projection.size), X.copy(), R.copy(), eta.copy()
            lam[local], y[:, local] = found
            X[:, local], R[:, local] = projection.residuals(lam[local], y[:, local])
            eta[local] = backward_error(projection.mats, projection.norms, lam[local], X[:, local], R[:, local])
            locked, last_moved, last_step = np.ones(n_b, dtype=bool), moved, previous_step
            locked[local] = False
            corrections = {b: v for b, v in corrections.items() if locked[b]}
        # how far each root moved: to the nearest previous one, since within a cluster of nearly
        # equal roots the matching may permute them from one expansion to the next
        step = (np.full(n_b, np.inf) if previous is None
                else np.abs(lam[:, None] - previous[None, :]).min(axis=1) / np.abs(lam))
        # converged: satisfies Eq. (14) and stopped moving, or moves no less than in the last
        # expansion (stagnation at the attainable accuracy: a cluster of nearly equal roots of a
        # non-normal problem is sensitive to round-off far beyond PROJECTED_STEP)
        stagnant = step > STAGNATION * previous_step
        pending = ~((eta < RESIDUAL_TOLERANCE) & ((step < PROJECTED_STEP) | stagnant))
        # a stagnant root's error may be several of its steps (a slow linear rate): say so,
        # and the caller polishes it by Newton when that exceeds the accuracy wanted
        moved = step * np.abs(lam) * np.where(stagnant, STAGNANT_ERROR, 1.0)
        previous_step = step
        if local is not None:  # a locked root keeps what the expansion that converged it said
            moved, previous_step = np.where(locked, last_moved, moved), np.where(locked, last_step, step)
            pending &= ~locked
        if iteration > 0:
            # a root that has just converged moved by its whole error in the last expansion (1e-5
            # to 1e-16 in one Newton step), so its step cannot say so, and confirming it by one more
            # expansion costs an LU per root (a third of a K's LUs on the multi-pylon bridges):
            # ask the estimate the caller takes anyway, on the vector after one more residual
            # inverse iteration with its group's kept LU (no new factorization)
            unsure = (eta < RESIDUAL_TOLERANCE) & ~(step < PROJECTED_STEP) & (pending | stagnant)
            if local is not None:
                unsure &= ~locked
            settled, solved, estimates = _settled(projection.mats, solves, groups, shifts, lam, X, R, unsure)
            corrections.update(solved)
            pending &= ~settled
            moved[settled] = 0.0
        if not pending.any():
            return ProjectedRoots(lam, X, R, shifts, iteration, moved, corrections)
        if iteration == PROJECTED_ITERATIONS:
            return None
        blocks = []
        if iteration == 0:
            # the static correction: residual inverse iteration at the groups' shifts
            for g, members in enumerate(groups):
                solved = solves(shifts[g], R[:, members], keep=True)
                if solved is None:
                    return None
                blocks.append(solved)
        else:
            # inverse iteration at the current Ritz values (shared within a tight cluster), or the
            # corrections solved already for the roots nearly converged (CORRECTED)
            cheap = pending & (estimates < CORRECTED * np.abs(lam)) & ~corrected
            blocks = _newton_blocks(projection, solves, lam, y, pending & ~cheap)
            if blocks is None:
                return None
            blocks += [np.stack([corrections[b] for b in np.flatnonzero(cheap).tolist()], axis=1)] if cheap.any() else []
            corrected = cheap
        added = projection.expand(np.hstack(blocks))
        if added == 0 and corrected.any():
            # the corrections lay in the basis already: Newton's directions for those roots
            blocks = _newton_blocks(projection, solves, lam, y, corrected)
            if blocks is None:
                return None
            added, corrected = projection.expand(np.hstack(blocks)), np.zeros(n_b, dtype=bool)
        stopped = (eta < RESIDUAL_TOLERANCE) & ((step < PROJECTED_STEP) | (estimates < LOCKED * np.abs(lam)))
        if local is not None:
            stopped |= locked
        if added and iteration > 0 and np.count_nonzero(~stopped) <= LOCAL_ROOTS and lam_all.size > 1:
            # each may move by a tenth of its distance to the nearest other Ritz value of the last eig
            local = np.flatnonzero(~stopped)
            limit = 0.1 * np.sort(np.abs(lam_all[None, :] - lam[local][:, None]), axis=1)[:, 1]
        if added == 0:
            # nothing new to add at this precision (every correction is below DEPENDENT of its
            # direction, or the basis spans the whole space): the Ritz pairs are as good as a
            # basis in double precision makes them, and the caller polishes those whose
            # backward error is still above RESIDUAL_TOLERANCE by Newton's method on the full
            # problem, which solves for the correction instead of subtracting it out.
            # A pending root's Newton direction lies in span(V) to DEPENDENT: its Ritz vector is
            # as converged as the basis represents it, and its last step (often the 1e-5 by which
            # it just converged) says nothing of its error; the error estimate on the corrected
            # vector does (measured on the multi-pylon bridge: the roots Newton then polished moved
            # by 1e-11..1e-10 relative, their last steps read 1e-7..1e-5, and each cost three LUs)
            return ProjectedRoots(lam, X, R, shifts, iteration, np.where(pending, 0.0, moved), corrections)
        previous = lam
    return None


def _padded(y, size):
    """Coordinates ``y`` (p, k) in a basis grown to ``size`` columns (zeros in the new ones)."""
    out = np.zeros((size, y.shape[1]), dtype=complex)
    out[: y.shape[0]] = y
    return out


def _newton_blocks(projection, solves, lam, y, chosen):
    """Newton's directions ``T(theta)^{-1} T'(theta) x`` of the ``chosen`` roots (one LU per cluster
    of roots within SHARED), as a list of blocks, or None where an LU failed."""
    if not chosen.any():
        return []
    chosen = np.flatnonzero(chosen)
    D = dict(zip(chosen.tolist(), projection.derivatives(lam, y, chosen).T))
    blocks = []
    for todo in _clusters(lam, chosen):
        solved = solves(band_shift(lam[todo]), np.stack([D[b] for b in todo], axis=1))
        if solved is None:
            return None
        blocks.append(solved)
    return blocks


def _settled(mats, solves, groups, shifts, lam, X, R, unsure):
    """``(settled, corrections, estimates)``: which of the ``unsure`` roots have converged by
    :func:`.sparse.error_estimate` on the corrected vector ``x - T(s_g)^{-1} r`` (below
    PROJECTED_STEP relative), with the groups' kept LUs, the corrections ``T(s_g)^{-1} r`` it
    solved for, by branch (the caller's error estimate takes them again when these X and R are final),
    and the estimates (n_b,), infinite for the roots not asked."""
    settled = np.zeros(lam.size, dtype=bool)
    estimates = np.full(lam.size, np.inf)
    corrections = {}
    for g, members in enumerate(groups):
        chosen = members[unsure[members]]
        if chosen.size == 0:
            continue
        solved = solves(shifts[g], R[:, chosen], keep=True)
        if solved is None:
            continue
        estimate = error_estimate(mats, lam[chosen], X[:, chosen] - solved)
        settled[chosen] = estimate < PROJECTED_STEP * np.abs(lam[chosen])
        estimates[chosen] = estimate
        corrections.update(zip(chosen.tolist(), solved.T))
    return settled, corrections, estimates


def _clusters(lam, indices):
    """The indices in runs of roots within SHARED (relative) of their neighbour in frequency."""
    order = indices[np.argsort(lam[indices].imag)]
    runs, run = [], [order[0]]
    for b in order[1:]:
        if abs(lam[b] - lam[run[-1]]) <= SHARED * abs(lam[b]):
            run.append(b)
        else:
            runs.append(run)
            run = [b]
    return runs + [run]


def corrected_vectors(solves, groups, shifts, X, R, known=None):
    """``x' = x - T(s_g)^{-1} r`` for every branch: where the error estimate is taken (``known``:
    the corrections solved already, branch -> vector, as :func:`_settled` left them)."""
    known = known or {}
    out = np.array(X, dtype=complex)
    for g, members in enumerate(groups):
        for b in members:
            if b in known:
                out[:, b] -= known[b]
        todo = np.array([b for b in members if b not in known], dtype=int)
        if todo.size == 0:
            continue
        solved = solves(shifts[g], R[:, todo], keep=True)
        if solved is not None:
            out[:, todo] -= solved
    return out


def _is_symmetric(matrix) -> bool:
    """A real sparse matrix equal to its transpose to round-off."""
    difference = abs(matrix - matrix.T)
    return difference.nnz == 0 or difference.max() <= 1e-13 * abs(matrix).max()


class ProjectedStrategy:
    """The followed roots at one K by nonlinear Rayleigh-Ritz from the natural modes.

    ``pencil`` the problem's :class:`.sparse.SparsePencil`, ``damping`` and ``stiffness`` its
    sparse ``C`` and ``K_s``; ``basis`` (n, p0) the natural modes, orthonormalized once here, with
    their K-independent products and the ``followed`` shapes' coordinates in it.  It keeps no
    state from one K to the next: the warm start is passed in (``warm``), so that a K's roots
    depend only on what its caller solved before it (:meth:`.direct.DirectProblem.solve_block`:
    the earlier K of its block), wherever the block runs.
    """

    def __init__(self, pencil, damping, stiffness, basis, followed, vector_dtype=complex):
        self.pencil, self.vector_dtype = pencil, vector_dtype
        self.basis = np.linalg.qr(np.asarray(basis, dtype=float))[0]
        # B^T M B, B^T C B, B^T K_s B and the aerodynamic bases' B^T A_i B, once: the starting
        # reduced matrices of every K without a product with the n x p0 basis
        self._basis_reduced = pencil.projected(self.basis)
        self._followed_coordinates = self.basis.T @ followed
        self._hermitian = (False,) + tuple(_is_symmetric(m) for m in (damping, stiffness))

    def solve(self, K, lam_p, y_p, warm=None, counts=None):
        """``(lam, X, error, X_warm)`` of the followed branches at K (``lam_p`` (n_b,) predicted,
        ``y_p`` their modal coordinates; ``warm`` (n, n_b) the roots of the K solved before, or
        None), or None when the iteration does not converge (then shift-invert Arnoldi solves this
        K).  ``X_warm`` is the warm start of the next K.  ``counts`` (a dict with "expansions" and
        "factorizations", optional): the expansions and sparse LUs it took are added to it, the LUs
        of an attempt that gave up too (at 39,946 DOFs one such K took 75)."""
        mt_values = self.pencil.mass_values(K)
        mats, norms = self.pencil.coefficients(K, mt_values)
        groups = branch_groups(lam_p)
        solves = ShiftedSolves(self.pencil, mt_values)
        n_b = len(lam_p)
        # the modes, the warm start and three expansions of every root: enough for most K
        capacity = min(self.pencil.n, self.basis.shape[1] + 4 * n_b)
        mass, damping, stiffness, aero = self._basis_reduced
        reduced = (mass + np.tensordot(self.pencil.aero_weights(K), aero, axes=1), damping, stiffness)
        projection = Projection(mats, norms, self.basis, None, self._hermitian, capacity, reduced)
        if warm is not None:
            projection.expand(warm)  # the roots of the last K solved: a warm start
        coordinates = self._followed_coordinates @ y_p
        coordinates /= np.linalg.norm(coordinates, axis=0)
        try:
            found = projected_roots(projection, solves, groups, coordinates, lam_p, select_continuing)
        except ModelError:  # the reduced mass singular: let Arnoldi solve this K
            found = None
        lam = None
        if found is not None:
            corrected = corrected_vectors(solves, groups, found.shifts, found.X, found.R, found.corrections)
            error = np.maximum(error_estimate(mats, found.lam, corrected), found.moved)
            try:
                lam, X, error = checked_roots(mats, norms, found.lam, found.X, K, error, residuals=found.R)
            except SolverError:  # a pair Newton could not finish: let Arnoldi solve this K
                lam = None
            if lam is not None and one_root_twice(lam, X) is not None:  # two branches ended on one root
                lam = None
        if counts is not None:
            counts["factorizations"] += solves.factorizations
            counts["expansions"] += found.expansions if lam is not None else 0
        return None if lam is None else (lam, X.astype(self.vector_dtype), error, X)
