r"""Direct (full-order) flutter analysis: Eqs. (13)-(17) on the finite-element model.

The global aerodynamic matrix is assembled once per flutter derivative
(``asm.aero_terms``: 18 sparse matrices per deck) and only re-weighted per K:

.. math::  A_{ae}(K) = \rho \sum_{d} \sum_{i=1}^{18} FD_{d,i}(K B_d / B_{ref})\, A_{d,i}.

Damping is of Rayleigh type, ``C = a_0 M + a_1 K_s``, fitted to two modal damping
ratios: ``xi(omega) = a_0 / (2 omega) + a_1 omega / 2`` equal to ``xi_1`` at ``omega_1``
and ``xi_2`` at ``omega_2`` (Clough and Penzien 1993).  ``damping`` is either one ratio,
fitted at the first and the ``n_modes_for_damping``-th natural frequencies (modes
between them get slightly less, modes outside slightly more), or the two pairs
``((omega_1, xi_1), (omega_2, xi_2))``.

At each K the roots that continue the followed natural modes are found, matched by
frequency and shape to the reduced problem on those modes (:class:`ModalPredictor`):
densely (every root of the companion matrix; models below AUTO_SPARSE_DOF DOFs, and the
reference) or sparsely (from PROJECTED_DOF DOFs, Eq. 14 projected on the natural modes and
expanded by inverse iteration until its roots converge, :mod:`.projected`; below, and where
that fails, shift-invert Arnoldi with one sparse LU per K and shift, :mod:`.sparse`).
The K loop does not depend on how it is solved.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import scipy.sparse as sp

from ..fem.assembly import assemble
from ..errors import AnalysisInputError, ModelError
from .. import _validate
from . import inputs, plausibility, projected
from .analysis import ERROR_SAFETY, run
from .eigen import OVERDAMPED_RATIO, Eigen, companion_roots, newton_eigenpair
from .matching import select_continuing
from .sparse import RESIDUAL_TOLERANCE, SolverError, SparsePencil, backward_error, error_estimate, shift_invert
from .grid import coarse_grid, default_range
from .result import FlutterResult, modal_damping_table

#: Modes computed to name the branches and to measure participation.
NAMING_MODES = 30
#: Elements (complex numbers) of the (nK, n, n) aerodynamic stack held in memory at once.
STACK_ELEMENTS = 4_000_000
#: solver="auto" solves densely below this many DOFs (the dense companion solve costs (2n)^3 per K).
AUTO_SPARSE_DOF = 200
#: The sparse solver projects (:mod:`.projected`) from this many DOFs; below, the projected basis
#: (about 150 vectors) is no longer small against n, and shift-invert Arnoldi is faster
#: (measured: 0.06 against 0.14 s per K at 244 DOFs, even at about 1,000).
PROJECTED_DOF = 1_000
#: Models this large show a progress bar over the K sweep (on a terminal).
PROGRESS_DOF = 2_000
#: Above this many DOFs the stored eigenvectors (tracking, starting guesses) are single precision.
SINGLE_PRECISION_DOF = 3_000
#: Natural modes computed beyond the followed ones, to count the roots near the followed band.
EXTRA_MODES = 10
#: The shift-invert disk is this many times the radius of the predicted band ...
SHIFT_MARGIN = 1.25
#: ... and asks for this many roots beyond those the natural frequencies place in it;
#: ENLARGEMENTS times 1.5 times more when a chosen root lies on the disk's rim.
EXTRA_ROOTS = 6
ENLARGEMENTS = 3
#: Branches per shift (adjacent in frequency): ARPACK's cost grows as the square of the roots asked.
CLUSTER = 10
#: A shift's disk has at least this radius relative to |shift| (one branch alone).
MIN_RADIUS = 0.05
#: Every root is polished by Newton until its error estimate is below ACCURACY |lambda| ...
ACCURACY = 1e-8
#: ... and, where its damping's sign is unresolved, below POLISHED |lambda| (round-off).
POLISHED = 1e-13
#: Two shifts' roots closer than this (relative) are one root.
DUPLICATE = 1e-7
SOLVERS = ("auto", "dense", "sparse")


def rayleigh_coefficients(pairs) -> tuple[float, float]:
    """``(a_0, a_1)`` with ``a_0 / (2 w) + a_1 w / 2 = xi`` at both ``(w, xi)`` pairs."""
    (w1, x1), (w2, x2) = [(float(w), float(x)) for w, x in pairs]
    for w, x in ((w1, x1), (w2, x2)):
        if not (np.isfinite(w) and w > 0):
            raise AnalysisInputError(f"Rayleigh damping: frequency {w!r} rad/s must be positive")
        if not (np.isfinite(x) and x >= 0):
            raise AnalysisInputError(f"Rayleigh damping: damping ratio {x!r} must be non-negative")
    if np.isclose(w1, w2, rtol=1e-9):
        if np.isclose(x1, x2):
            return 0.0, 2 * x1 / w1  # one frequency: stiffness-proportional
        raise AnalysisInputError(f"Rayleigh damping: two different ratios at the same frequency {w1:g} rad/s")
    a0, a1 = np.linalg.solve([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]], [x1, x2])
    if a0 < -1e-15 or a1 < -1e-15:
        raise AnalysisInputError(
            f"Rayleigh damping through ({w1:g} rad/s, {x1:g}) and ({w2:g} rad/s, {x2:g}) has a negative "
            f"coefficient (a0 = {a0:.3g}, a1 = {a1:.3g}): some modes would get negative damping"
        )
    return max(a0, 0.0), max(a1, 0.0)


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


class DirectProblem:
    """Eq. (14) of the full model: sparse ``M + A_ae(K)``, ``C``, ``K_s``, solved densely or sparsely.

    ``followed`` (n, n_b) are the mass-normalized shapes of the natural modes whose branches are
    followed, ``natural = (omega, index)`` the frequencies (rad/s) of all computed natural modes
    and the indices of the followed ones among them (to count the roots near the followed band),
    ``solver`` "dense" or "sparse", ``natural_shapes`` (n, p0) all computed natural modes (the
    starting basis of the sparse solver's projected path, :mod:`.projected`; default ``followed``).
    """

    def __init__(self, asm, terms, rho, rayleigh, B_ref, followed, natural, solver, natural_shapes=None):
        self.B_ref, self.rho, self.terms, self.solver = float(B_ref), rho, list(terms), solver
        self.n, self.asm = asm.n, asm
        a0, a1 = rayleigh
        self.rayleigh = (a0, a1)
        aero = [b for t in self.terms for b in t.basis]
        damping = (a0 * asm.M + a1 * asm.K).tocsc()
        self.pencil = SparsePencil(asm.M, damping, asm.K, aero, self.weights, rho)
        self.predictor = ModalPredictor(asm, aero, self.weights, rho, rayleigh, followed)
        self.n_branches = followed.shape[1]
        natural, followed_index = natural
        natural = np.asarray(natural, dtype=float)
        self._other_roots = _damped_roots(np.delete(natural, followed_index), a0, a1)
        self._natural_top = float(natural.max())
        self.progress = self.n >= PROGRESS_DOF
        self.vector_dtype = complex if self.n < SINGLE_PRECISION_DOF else np.complex64
        # how the sparse solver's K were solved: projected or by Arnoldi, with the projected
        # path's expansions and sparse LUs in all (benchmarks and tests read them)
        self.counts = {"projected": 0, "arpack": 0, "expansions": 0, "factorizations": 0}
        if solver == "sparse":
            # sparse, never n x n dense: mass_stack gives a list of sparse matrices (see there)
            self.mass, self.damping, self.stiffness = asm.M.tocsc(), damping, asm.K.tocsc()
            # the projected path's starting basis: the natural modes, orthonormalized once, with
            # their K-independent products and the followed shapes' coordinates in it
            basis = followed if natural_shapes is None else natural_shapes
            self._basis = np.linalg.qr(np.asarray(basis, dtype=float))[0]
            self._basis_products = (damping @ self._basis, self.stiffness @ self._basis)
            self._followed_coordinates = self._basis.T @ followed
            self._previous = None
            self._hermitian = (False,) + tuple(_is_symmetric(m) for m in (damping, self.stiffness))
        if solver == "dense":
            self.mass, self.damping, self.stiffness = asm.M.toarray(), damping.toarray(), asm.K.toarray()
            n = self.n
            stacked = sp.vstack([b.reshape(1, n * n) for b in aero]).tocsc()
            self._positions = np.unique(stacked.nonzero()[1])
            self._values = stacked[:, self._positions].toarray()  # (18 * n_decks, P)
            self.chunk = max(1, STACK_ELEMENTS // (n * n))
        else:
            self.chunk = 1

    def weights(self, K):
        return np.concatenate([t.weights(K, self.B_ref) for t in self.terms], axis=-1)

    def mass_stack(self, K):
        """``M + A_ae(K)`` for each K: a dense (nK, n, n) array for the dense solver, a list of sparse
        csc matrices for the sparse one (then ``damping`` and ``stiffness`` are sparse too)."""
        K = np.asarray(K, dtype=float)
        if self.solver == "sparse":
            return [self.pencil.coefficients(float(k))[0][0] for k in K]
        n = self.n
        out = np.empty((len(K), n * n), dtype=complex)
        out[:] = self.mass.ravel()
        out[:, self._positions] += (self.rho * self.weights(K)) @ self._values
        return out.reshape(len(K), n, n)

    def matrices(self, K: float):
        """Sparse ``(M + A_ae(K), C, K_s)`` at one K (Newton, left eigenvectors)."""
        return self.pencil.coefficients(float(K))[0]

    def solve(self, K) -> Eigen:
        """The followed branches' roots at each K of the block (:func:`.eigen.sweep` calls it)."""
        K = np.asarray(K, dtype=float)
        lam_p, y_p = self.predictor.predict(K)
        if self.solver == "dense":
            return self._solve_dense(K, lam_p, self._predicted_shapes(y_p))
        parts = []
        for j, k in enumerate(K):
            found = self._solve_projected(k, lam_p[j], y_p[j]) if self.n >= PROJECTED_DOF else None
            if found is None:  # a small model, or the projection did not converge
                self.counts["arpack"] += 1
                found = self._solve_sparse(k, lam_p[j], self._predicted_shapes(y_p[j:j + 1])[0])
            else:
                self.counts["projected"] += 1
            parts.append(found)
        return Eigen(K, np.stack([p[0] for p in parts]), np.stack([p[1] for p in parts]),
                     np.stack([p[2] for p in parts]))

    def _predicted_shapes(self, y_p):
        """The predicted branches' shapes ``Phi y`` (nK, n, n_b), unit columns."""
        shapes = np.einsum("im,kmb->kib", self.predictor.shapes, y_p)
        return shapes / np.linalg.norm(shapes, axis=1, keepdims=True)

    def _solve_projected(self, K, lam_p, y_p):
        """The followed roots by nonlinear Rayleigh-Ritz from the natural modes (:mod:`.projected`),
        or None when it does not converge (then shift-invert Arnoldi solves this K)."""
        mt_values = self.pencil.mass_values(K)
        mats, norms = self.pencil.coefficients(K, mt_values)
        groups = _groups(lam_p)
        solves = projected.ShiftedSolves(self.pencil, mt_values)
        projection = projected.Projection(mats, norms, self._basis, (mats[0] @ self._basis,) + self._basis_products,
                                          self._hermitian)
        if self._previous is not None:
            projection.expand(self._previous)  # the roots of the last K solved: a warm start
        coordinates = self._followed_coordinates @ y_p
        coordinates /= np.linalg.norm(coordinates, axis=0)
        try:
            found = projected.projected_roots(projection, solves, groups, coordinates, lam_p, select_continuing)
        except ModelError:  # the reduced mass singular: let Arnoldi solve this K
            found = None
        if found is None:
            return None
        lam, X, R, shifts, iterations, moved = found
        self.counts["expansions"] += iterations
        self.counts["factorizations"] += solves.factorizations
        error = np.maximum(error_estimate(mats, lam, projected.corrected_vectors(solves, groups, shifts, X, R)), moved)
        try:
            lam, X, error = _checked(mats, norms, lam, X, K, error)
        except SolverError:  # a pair Newton could not finish: let Arnoldi solve this K
            return None
        self._previous = X
        return lam, X.astype(self.vector_dtype), error

    def _solve_dense(self, K, lam_p, shapes_p):
        mass = self.mass_stack(K)
        lam_all, delta_all = companion_roots(mass, self.damping, self.stiffness)
        pick = np.stack([select_continuing(lam_all[j], delta_all[j], lam_p[j], shapes_p[j])
                         for j in range(len(K))])
        lam = np.take_along_axis(lam_all, pick, axis=-1)
        delta = np.take_along_axis(delta_all, pick[:, None, :], axis=-1)
        error = np.empty(lam.shape)
        for j, k in enumerate(K):
            mats, norms = self.pencil.coefficients(float(k))
            lam[j], delta[j], error[j] = _checked(mats, norms, lam[j], delta[j], k)
        return Eigen(K, lam, delta.astype(self.vector_dtype), error)

    def _solve_sparse(self, K, lam_p, shapes_p):
        """One shift per group of CLUSTER branches adjacent in frequency; the union of their roots
        (duplicates merged) is matched to the predictions."""
        groups = _groups(lam_p)
        ks = [None] * len(groups)
        found = [None] * len(groups)
        for _ in range(ENLARGEMENTS + 1):
            for g, members in enumerate(groups):
                if found[g] is not None:
                    continue
                lam_g = lam_p[members]
                shift = projected.band_shift(lam_g)
                radius = max(float(np.abs(lam_g - shift).max()), MIN_RADIUS * abs(shift))
                ks[g] = ks[g] or self._roots_within(lam_p, shift, SHIFT_MARGIN * radius) + EXTRA_ROOTS
                v0 = np.concatenate([shapes_p[:, members].sum(axis=1), shapes_p[:, members] @ lam_g])
                found[g] = (shift,) + shift_invert(self.pencil, K, shift, ks[g], v0)
            lam_c, X, owner = _merge([f[1] for f in found], [f[2] for f in found])
            pick = select_continuing(lam_c, X, lam_p, shapes_p)
            complete = True
            for g, members in enumerate(groups):
                shift, reach = found[g][0], np.abs(found[g][1] - found[g][0]).max()
                # each branch's root must lie strictly inside the disk its group searched completely
                if ks[g] < 2 * self.n - 2 and np.abs(lam_c[pick[members]] - shift).max() >= reach * (1 - 1e-9):
                    ks[g], found[g], complete = int(np.ceil(1.5 * ks[g])) + EXTRA_ROOTS, None, False
            if complete:
                break
        mats, norms = found[0][3], found[0][4]
        lam, X, error = _checked(mats, norms, lam_c[pick], X[:, pick], K)
        return lam, X.astype(self.vector_dtype), error

    def _roots_within(self, lam_p, centre, radius) -> int:
        """How many roots lie within radius of centre: the predicted branches and their mirror
        roots (frequency -omega), and the roots of the natural modes not followed."""
        near = lambda roots: int(np.count_nonzero(np.abs(roots - centre) < radius))  # noqa: E731
        count = near(lam_p) + near(-lam_p.conj()) + near(self._other_roots)
        if abs(1j * self._natural_top - centre) < radius:
            count += EXTRA_ROOTS  # the disk reaches beyond the modes computed
        return count


def _is_symmetric(matrix) -> bool:
    """A real sparse matrix equal to its transpose to round-off."""
    difference = abs(matrix - matrix.T)
    return difference.nnz == 0 or difference.max() <= 1e-13 * abs(matrix).max()


def _groups(lam_p, size=CLUSTER):
    """The branches in groups of ``size`` adjacent in frequency (one shift each)."""
    order = np.argsort(lam_p.imag)
    return [order[i:i + size] for i in range(0, len(order), size)]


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


def _damped_roots(omega, a0, a1) -> np.ndarray:
    """Both roots of ``lambda^2 + (a0 + a1 w^2) lambda + w^2`` for each natural frequency w."""
    b = a0 + a1 * omega**2
    disc = np.sqrt((b * b - 4 * omega**2).astype(complex))
    return np.concatenate([(-b + disc) / 2, (-b - disc) / 2])


def _checked(mats, norms, lam, X, K, error=None):
    """The roots with their error estimates, every one verified.

    A pair whose backward error exceeds RESIDUAL_TOLERANCE is refined by Newton, else the solve
    fails (SolverError).  The relative residual alone does not make an accurate eigenvalue: it is
    relative to ||K_s||, which the axial and rotational stiffnesses make many orders larger than
    what the low branches feel, and the eigenvalue error it allows grows with the model.  So a
    root whose error estimate exceeds ACCURACY |lambda|, or whose damping's sign the solve does
    not resolve (estimate above |sigma| / ERROR_SAFETY, but above round-off), is polished by
    Newton too.  ``error``: the estimates when the caller has them (a projected solve, whose
    Galerkin pairs make :func:`.sparse.error_estimate` read zero).  Returns ``(lam, X, error)``.
    """
    lam, X = np.array(lam), np.array(X)
    eta = backward_error(mats, norms, lam, X)
    error = error_estimate(mats, lam, X) if error is None else np.array(error, dtype=float)
    unresolved = ((ERROR_SAFETY * error >= np.abs(lam.real)) & (error > POLISHED * np.abs(lam))) | \
        (error > ACCURACY * np.abs(lam))
    for b in np.flatnonzero(~(eta < RESIDUAL_TOLERANCE) | unresolved):
        refined = newton_eigenpair(*mats, lam[b], X[:, b])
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


def _rayleigh(model, damping, n_modes_for_damping, modes):
    if isinstance(damping, (tuple, list)) and len(damping) == 2 and all(np.ndim(p) == 1 for p in damping):
        return rayleigh_coefficients(damping)
    if np.ndim(damping) != 0:
        raise AnalysisInputError(
            f"direct: damping is one ratio or two pairs ((omega_1, xi_1), (omega_2, xi_2)), got {damping!r}"
        )
    xi = float(damping)  # checked by inputs.direct_damping
    if xi == 0:
        return 0.0, 0.0
    omega = modes.omega
    if not (isinstance(n_modes_for_damping, (int, np.integer)) and 2 <= n_modes_for_damping <= len(omega)):
        raise AnalysisInputError(
            f"n_modes_for_damping must be an integer from 2 to {len(omega)}, got {_validate.show(n_modes_for_damping)}"
        )
    return rayleigh_coefficients([(omega[0], xi), (omega[n_modes_for_damping - 1], xi)])


def _modal_coordinates(modes, asm, vectors):
    """``y = Phi^T M Delta`` (mass-normalized Phi) for vectors (n, k)."""
    return modes.shapes.T @ (asm.M @ vectors)


def _branch_names(modes, asm):
    def names_of(tracked):
        y = _modal_coordinates(modes, asm, tracked.vectors[-1])
        captured = np.sum(np.abs(y) ** 2, axis=0)
        mnorm = np.real(np.einsum("ib,ib->b", tracked.vectors[-1].conj(), asm.M @ tracked.vectors[-1]))
        dominant = np.argmax(np.abs(y), axis=0)
        return [modes.labels[r] if captured[b] > 0.5 * mnorm[b] else f"beyond mode {len(modes.labels)}"
                for b, r in enumerate(dominant)]

    return names_of


def _participation(modes, asm, vector):
    y = _modal_coordinates(modes, asm, vector[:, None])[:, 0]
    amplitude = np.abs(y)
    reference = y[np.argmax(amplitude)]
    mnorm = np.real(vector.conj() @ (asm.M @ vector))
    return pd.DataFrame({
        "mode": np.arange(1, len(y) + 1),  # numbered from 1, as everywhere a user reads them
        "label": list(modes.labels),
        "omega": modes.omega,
        "amplitude": amplitude / amplitude.max(),
        "mass_weighted": amplitude / amplitude.max(),
        "phase_deg": np.degrees(np.angle(y / reference)),
        "energy_share": amplitude**2 / mnorm,
    })


def _checked_inputs(model, rho, aero, damping, solver, n_branches):
    """``(model, rho, aero, damping, assembly, aero terms)`` once every argument is checked."""
    model = inputs.model_object(model, "direct")
    inputs.decks_have_derivatives(model)
    rho, aero = inputs.air_density(rho), inputs.aero_kind(aero)
    damping = inputs.direct_damping(damping)
    if solver not in SOLVERS:
        raise AnalysisInputError(f"direct: solver must be one of {SOLVERS}, got {_validate.show(solver)}")
    if n_branches is not None and not (_validate.is_integer(n_branches) and n_branches >= 1):
        raise AnalysisInputError(f"direct: n_branches must be a positive integer or None, got {_validate.show(n_branches)}")
    asm = assemble(model)
    return model, rho, aero, damping, asm, inputs.aero_terms_present(asm.aero_terms(aero), "the model")


def direct_problem(model, rho=1.25, damping=0.0, aero="consistent", n_modes_for_damping=2,
                   n_branches=NAMING_MODES, solver="auto"):
    """``(DirectProblem, Modes)``: the eigenproblem :func:`direct` solves and the natural modes naming
    its branches (arguments as :func:`direct`).  For analyses at given K (sensitivity, left
    eigenvectors: ``problem.matrices(K)``, :func:`.eigen.left_eigenvector`)."""
    model, rho, aero, damping, asm, terms = _checked_inputs(model, rho, aero, damping, solver, n_branches)
    return _problem(model, asm, terms, rho, damping, n_modes_for_damping, n_branches, solver)


def _problem(model, asm, terms, rho, damping, n_modes_for_damping, n_branches, solver):
    from ..fem.modal import natural_modes
    from ..modes import Modes

    B_ref = asm.B_ref
    massive = int(np.count_nonzero(asm.M.diagonal() > 0))
    if massive < asm.n:
        raise ModelError(
            f"direct: {asm.n - massive} of {asm.n} DOFs have no mass (e.g. {asm.reduced_dof_name(int(np.flatnonzero(asm.M.diagonal() <= 0)[0]))}); "
            "the full-order problem needs M + A_ae invertible: give them mass, or use multimode"
        )
    chosen = solver if solver != "auto" else ("dense" if asm.n < AUTO_SPARSE_DOF else "sparse")
    if n_branches is None and chosen == "sparse":
        raise AnalysisInputError("direct: n_branches=None (every branch) needs solver='dense'")
    n_naming = min(max(NAMING_MODES, n_modes_for_damping if isinstance(n_modes_for_damping, int) else 2), massive)
    wanted = massive if n_branches is None else min(massive, max(n_naming, n_branches) + EXTRA_MODES)
    omega, shapes = natural_modes(asm, wanted)
    modes = Modes.from_assembly(asm, omega[:n_naming], shapes[:, :n_naming], B_ref=B_ref)
    plausibility.check_modes(modes, rho, "direct")
    rayleigh = _rayleigh(model, damping, n_modes_for_damping, modes)
    with np.errstate(divide="ignore"):
        xi = rayleigh[0] / (2 * omega) + rayleigh[1] * omega / 2
    followed = np.flatnonzero(xi < OVERDAMPED_RATIO)[:n_branches]
    if followed.size == 0:
        followed = np.array([0])
    problem = DirectProblem(asm, terms, rho, rayleigh, B_ref, shapes[:, followed], (omega, followed), chosen,
                            natural_shapes=shapes)
    return problem, modes


def direct(model, rho=1.25, damping=0.0, K=None, aero="consistent", n_modes_for_damping=2,
           n_branches=NAMING_MODES, solver="auto") -> FlutterResult:
    """Full-order flutter analysis of a :class:`flutterlab.fem.Model` (Eqs. 13-17).

    At each K the roots of the full problem that continue the ``n_branches`` lowest natural
    modes (default 30, the modes used to name them; ``None`` for all, dense solver only)
    are found -- by frequency and shape, matched to the reduced problem on those modes
    (:class:`ModalPredictor`) -- and only these are tracked, searched for crossings and
    refined: a cable-stayed bridge has hundreds of lightly damped stay and tower branches far
    above the deck's flutter frequency, and stiffness-proportional damping puts overdamped
    roots near the real axis; neither can flutter.  Natural modes whose Rayleigh ratio
    exceeds OVERDAMPED_RATIO are not followed.

    ``solver``: "dense" (every root of the 2n x 2n companion matrix; the reference, for
    small models), "sparse" (from PROJECTED_DOF DOFs nonlinear Rayleigh-Ritz from the natural
    modes, :mod:`.projected`; below, and where it does not converge, shift-invert Arnoldi,
    :mod:`.sparse`) or "auto" (dense below AUTO_SPARSE_DOF DOFs); ``result.problem.counts``
    says how many K each path solved.  ``damping``: one ratio (Rayleigh through modes 1 and
    ``n_modes_for_damping``) or ``((omega_1, xi_1), (omega_2, xi_2))``; a ratio above 0.2 is refused as a likely percentage (write a real one as ``"50%"``).  ``K``: the
    grid of reduced frequencies on the first deck's width (default: as :func:`multimode`).
    The branches are named after the natural mode that dominates them at the lowest wind
    speed; the participation table projects the critical eigenvector onto the natural modes.
    """
    model, rho, aero, damping, asm, terms = _checked_inputs(model, rho, aero, damping, solver, n_branches)
    B_ref = asm.B_ref
    if K is None:
        grid, refine_grid = coarse_grid(*default_range(inputs.deck_ranges(terms, B_ref))), True
    else:
        grid, refine_grid = inputs.reduced_frequencies(K), False
    inputs.within_measured_range(terms, grid, B_ref)
    problem, modes = _problem(model, asm, terms, rho, damping, n_modes_for_damping, n_branches, solver)
    out = run(problem, grid, refine_grid, _branch_names(modes, problem.asm))
    critical = out["critical"]
    if critical is not None:
        participation = _participation(modes, problem.asm, critical.vector)
    else:
        participation = pd.DataFrame(columns=["mode", "label", "omega", "amplitude", "mass_weighted",
                                              "phase_deg", "energy_share"])
    a0, a1 = problem.rayleigh
    with np.errstate(divide="ignore"):
        ratios = a0 / (2 * modes.omega) + a1 * modes.omega / 2
    return FlutterResult(out["branches"], out["onsets"], critical, participation,
                         out["K_searched"], out["message"], method="direct", aero=aero, problem=problem,
                         searched=out["searched"], modal_damping=modal_damping_table(modes.labels, modes.omega, ratios))
