r"""The continuation strategy of the sparse direct solver below PROJECTED_DOF DOFs: per-branch Newton
from the branch's root at the K before, Arnoldi where that is not safe.

Why.  Below PROJECTED_DOF DOFs shift-invert Arnoldi (:mod:`.arnoldi`) cost about 0.09 s per K on
the 244-DOF three-span bridge, almost all of it ARPACK's orthogonalization and restarts on 2n-vectors
(3 shifts of about 31 roots each).  Inside a block of K (:data:`.direct.CONTINUATION_BLOCK_K`)
each branch's root at ``K_{j-1}`` is an excellent start for its root at ``K_j``: Newton's method on
the one eigenpair (Ruhe's nonlinear inverse iteration, :func:`.eigen.newton_eigenpair`) then
converges in two or three steps, one sparse LU of ``T(lambda)`` each (about 0.2 ms at 244 DOFs
with SUPERLU_OPTIONS): about 70 LUs and 27 ms per K (measured, loaded machine scaled to idle)
against ARPACK's ~85 ms.  The steps after the first keep its LU (residual inverse iteration,
:meth:`PencilNewton.solve` with ``reuse``): about 28 LUs per K, 1.07 per branch (issue 23; CPU per
continued K 28.8 -> 23.4 ms, the default grid's blocks, min of 8 on a loaded machine).

Start.  The branch's root at ``K_{j-1}`` moved by what the predictor (the reduced problem on the
followed modes, :class:`.predictor.ModalPredictor`) says it moves:

.. math::  \lambda^{(0)}_b(K_j) = \hat\lambda_b(K_j) + d_b(K_{j-1}) + d_b'\,(K_j - K_{j-1}),
           \qquad d_b = \lambda_b - \hat\lambda_b,

with ``d_b'`` the truncation error's slope across the step before when that step was continued
(else 0), and ``x^{(0)}_b`` the vector at ``K_{j-1}`` extrapolated the same way (phase-aligned):
only the change of the modal truncation's error is left to Newton (the predicted columns are
matched between the two K by shape first: their order is by frequency).

Why it is safe.  Newton converges to *a* root near its start, and "can jump between two close
branches" (the reason the Arnoldi search is complete).  So a K is accepted only if every branch
passes each of these checks, and solved by :class:`.arnoldi.ArnoldiStrategy` otherwise (as is the
first K of every block, which has no K before it inside the block: blocks never depend on each
other, so the results are bitwise the same on a cluster):

- the K is within MAX_K_STEP of the one before, and the predicted columns match between them;
- Newton converged (:data:`NEWTON_ITERATIONS` steps at most) to a finite pair;
- the root is nearer its own start than any other start (another followed branch, a mirror root,
  a natural root not followed) and moved by less than :data:`MAX_MOVE` ``|lambda|``: a root found
  nearer another start belongs to another branch;
- the shape correlates with its start: ``MAC(x_b, x^{(0)}_b) >= CONTINUATION_MAC``;
- no two branches found the same root (eigenvalues equal to :data:`DISTINCT` relative);
- the found roots are the ones the Arnoldi strategy's matching would assign to the predictions
  (:func:`.matching.select_continuing` among them gives the identity);
- every root's shape correlates with its prediction's (MAC at least :data:`PREDICTION_MAC`), and
  no branch whose root lies far from its prediction (:data:`SAFE_COST`) matches it worse than at
  the K before, and none has a natural root not followed nearer its prediction than its own root:
  there a root Newton does not follow may be overtaking it -- unless Newton from the prediction
  itself lands on a root within SAFE_COST of it that matches it better
  (:meth:`ContinuationStrategy.moved_prediction`): the prediction moved to that root, which the
  branch then takes, the root it left staying a candidate of the final matching;
- the backward error of every pair is below :data:`.sparse.RESIDUAL_TOLERANCE`.

Every accepted root then passes :func:`.roots.checked_roots` (the error estimate
:func:`.sparse.error_estimate` from its own residual; polished where its damping's sign is not
resolved), as the Arnoldi strategy's do.

``T(lambda)`` and ``T'(lambda) x`` are assembled from the pencil's value arrays on one pattern
(:class:`.sparse.SparsePencil`): no sparse additions or conversions in the Newton loop.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from .eigen import NEWTON_ITERATIONS as POLISH_ITERATIONS
from .eigen import NEWTON_TOLERANCE, STAGNATION, newton_start, wandering
from .matching import select_continuing
from .roots import checked_roots
from .sparse import RESIDUAL_TOLERANCE, ReorderedLU, backward_error, error_estimate

#: A K is continued from the K before only this close (relative): the default grid's step is 10.8 %
#: (41 points over a factor of 60), where the starts were measured; the re-solves' blocks join
#: subdivisions of intervals far apart, and the first K of each subdivision is searched.
MAX_K_STEP = 0.15
#: Newton steps per branch before the K goes to Arnoldi (from a good start it needs two or three).
NEWTON_ITERATIONS = 8
#: The sweep's Newton stops once the next step is predicted below this (relative): the accuracy of
#: the Arnoldi strategy's roots (ARPACK's tolerance 1e-10 on 1 / (lambda - s) leaves about 1e-12 of
#: |lambda|; the two agree to 1e-12 on the three-span bridge).  The refinement's Newton goes on to
#: :data:`.eigen.NEWTON_TOLERANCE`.  A root whose damping's sign this leaves unresolved is
#: polished by :func:`.roots.checked_roots`, as Arnoldi's are.
SWEEP_TOLERANCE = 1e-12
#: A root must be nearer its own start than any other (another branch's, a mirror, a natural root
#: not followed), and have moved by less than this fraction of its modulus (the starts' errors on
#: the three-span bridge are below 1e-2 where the predictor follows the branch).
MAX_MOVE = 0.05
#: A continued shape must correlate with its start (MAC) by this much: the tracking's own confidence
#: (:data:`.grid.MAC_CONFIDENCE`), above which it would join the two roots itself.  (Not 0.9: the
#: strongly damped branches of the 20-element cantilever turn to a MAC of 0.81-0.93 over a 10 % step
#: of K, and Newton lands on Arnoldi's roots there.)
CONTINUATION_MAC = 0.5
#: A branch whose root's shape correlates with its prediction's by less than this (MAC; the
#: tracking's confidence) is not identified by the prediction: Arnoldi's matching then chooses
#: among the roots near it by their distance to the prediction, which Newton does not see.
#: (Multi-pylon bridge, 3 pylons, r = 2: at K = 0.113 a branch's MAC with its prediction is 1e-4
#: for both the continued root and Arnoldi's, 1 % apart; at K = 0.2315 Arnoldi's matching moves a
#: branch with MAC 0.05 to another root, MAC 0.73.)
PREDICTION_MAC = 0.5
#: A branch whose root lies more than this fraction of |hat lambda| from its prediction, and whose
#: cost against it (:func:`match_cost`) rises from the K before, is losing its prediction: another
#: root, one Newton does not follow, may match it better now, and the Arnoldi search decides.
#: (Measured on the three-span bridge: between K = 1.10 and 1.22 the prediction of one branch moves
#: to another root, the continued root 7 % away and its cost rising from 0.153 to 0.161, the other's
#: falling to 0.10; Newton from the prediction lands on that one, 4.2 % away, and the branch takes
#: it, :meth:`ContinuationStrategy.moved_prediction`, where the K went to Arnoldi before.  The
#: strongly damped branches of the 20-element cantilever match their predictions loosely by shape
#: (MAC 0.9) but within 0.3 % in eigenvalue, their costs rising by up to 3x from K to K, and keep
#: their roots: Arnoldi finds the same at every K.)  So is a branch with a natural root not
#: followed nearer its prediction than its own root (that one always goes to Arnoldi).
SAFE_COST = 0.05
#: "Rising": by more than this factor (the loosely followed branches' costs drift by a few tenths of a
#: per cent from K to K; the change above rose by 5 %).
COST_RISE = 1.01
#: Two branches' roots closer than this (relative) are one root found twice.  Not their shapes'
#: MAC: distinct branches' shapes reach a (Euclidean) MAC of 0.9 on the three-span bridge (mixed
#: translations and rotations); one root found twice agrees to about 1e-13.
DISTINCT = 1e-9
#: The predicted branches at two consecutive K are matched by shape; below this MAC (the tracking's
#: confidence, :data:`.grid.MAC_CONFIDENCE`) the order of the predictions is ambiguous and the K
#: goes to Arnoldi.  (A veering that passes is caught by the final matching against the predictions.)
PREDICTED_MAC = 0.5

#: SuperLU without its column ordering (COLAMD) and equilibration: on these small banded matrices
#: those are most of its time (measured at 244 DOFs: 0.20 against 0.59 ms per LU; 964 DOFs 0.82
#: against 2.4 ms), while the model's node numbering keeps the fill within 10-40 % of COLAMD's.
#: Partial pivoting is kept, and every root's residual is checked anyway.  The refinement of the
#: crossings does not use them: on the 2,452-DOF asymmetric bridge the eigenvalues they give carry an
#: error estimate 2-7 times SuperLU's default's (4e-10 against 7e-11), and onsets need those digits.
#: The sweep's Newton keeps its last factorization while each step on it is at most this fraction of
#: the one before (:meth:`PencilNewton.solve`, ``reuse``): a digit per step at least, for two solves
#: where a new LU costs about as much as six (244 DOFs) ...
REUSE_RATE = 0.1
#: ... and for at most this many steps more than its factorizations allow.
REUSE_STEPS = 8

SUPERLU_OPTIONS = {"permc_spec": "NATURAL", "options": {"Equil": False}}


def _turn(previous, X, K) -> np.ndarray:
    """d x / dK of each branch's unit vector across the continued step from ``previous`` to ``X``
    at K (the vector before turned to the phase of the one after): the start vectors are
    extrapolated linearly, as the eigenvalues are."""
    before = np.asarray(previous["X"][:, previous["order"]], dtype=complex)
    X = np.asarray(X, dtype=complex)
    phase = np.einsum("ib,ib->b", before.conj(), X)
    before = before * (phase / np.maximum(np.abs(phase), np.finfo(float).tiny))
    return (X - before) / (K - previous["K"])


def match_cost(lam, X, lam_p, shapes_p) -> np.ndarray:
    """Each branch's cost against its own prediction in :func:`.matching.select_continuing`'s
    assignment: ``(1 - MAC) + |hat lambda - lambda| / |hat lambda|``."""
    mac = np.abs(np.einsum("ib,ib->b", shapes_p.conj(), X)) ** 2
    return (1.0 - mac) + np.abs(lam_p - lam) / np.abs(lam_p)


def _anchor_state(anchors, after, K):
    """The state :meth:`ContinuationStrategy.continued` starts from at an anchor in ``(after, K)``
    (the last one), as at a K of the block solved by Arnoldi (no slope yet); None if none."""
    if anchors is None:
        return None
    eigen, lam_p, shapes_p = anchors
    a = eigen.last_between(after, K)
    if a is None:
        return None
    lam, X = eigen.lam[a], eigen.vectors[a]
    return {"K": float(eigen.K[a]), "lam": lam, "X": X, "lam_p": lam_p[a], "shapes_p": shapes_p[a],
            "drift": lam - lam_p[a], "order": None, "cost": match_cost(lam, X, lam_p[a], shapes_p[a]),
            "slope": None, "turn": None}


class PencilNewton:
    """Newton's method on one eigenpair of ``T(lambda) = lambda^2 Mt + lambda C + K_s`` at one K,
    assembled from the pencil's value arrays (:class:`.sparse.SparsePencil`).

    ``mass_values``: those of ``Mt = M + A_ae(K)`` on the pattern; ``options``: SuperLU's
    (default SUPERLU_OPTIONS; ``{}`` for its own ordering and equilibration, the accurate choice for
    the polish of a root).  ``banded``: factorize ``P T P^T`` in the pencil's reverse Cuthill-McKee
    order (:meth:`.sparse.SparsePencil.banded_order`, solved through :class:`.sparse.ReorderedLU`),
    with ``options`` such as ``{"permc_spec": "NATURAL"}`` keeping that order (the crossings'
    refinement on a large model, :func:`.onset._pencil_newton`).
    """

    def __init__(self, pencil, mass_values, options=None, banded=False):
        self.pencil, self.mass_values, self.banded = pencil, mass_values, banded
        self.options = SUPERLU_OPTIONS if options is None else options
        # T(lambda) and T'(lambda) = 2 lambda Mt + C as two csc matrices whose values are
        # overwritten at each step: no sparse additions, conversions or format checks (banded: T is
        # gathered into the pencil's ordering at each LU instead, so no value array of it is kept)
        self._T = None if banded else pencil.matrix(np.array(mass_values, dtype=complex))
        self._derivative = pencil.matrix(np.array(mass_values, dtype=complex))
        self._stacked = None  # [Mt; C; K_s], on the first step on a kept LU
        self.factorizations, self.lu = 0, None

    def factorize(self, lam):
        """The sparse LU of ``T(lam)`` (``options``, ``banded``); RuntimeError if exactly singular."""
        pencil = self.pencil
        if self.banded:
            lu = ReorderedLU(spla.splu(pencil.T_banded(lam, self.mass_values), **self.options),
                             pencil.banded_order()[0])
        else:
            np.add(lam * lam * self.mass_values, lam * pencil.C, out=self._T.data)
            self._T.data += pencil.Ks
            lu = spla.splu(self._T, **self.options)
        self.factorizations += 1
        self.lu = lu
        return lu

    def left_vector(self, lam, x):
        """An approximate left eigenvector ``y`` (``y^H T(lambda) ~ 0``) of the pair ``(lam, x)`` just
        found: one step of inverse iteration with the last factorization (at the last Newton
        iterate, within about a step of the eigenvalue; at ``lam`` moved by a rounding-sized
        amount when there is none), from ``conj(x)`` (exact for a complex-symmetric T)."""
        if self.lu is None:
            self.factorize(lam * (1 + 1e-10))
        y = self.lu.solve(np.conj(x), trans="H")
        return y / np.linalg.norm(y)

    def derivative_times(self, lam, x):
        """``T'(lam) x = (2 lam Mt + C) x``."""
        np.add(2 * lam * self.mass_values, self.pencil.C, out=self._derivative.data)
        return self._derivative @ x

    def products(self, x):
        """``(Mt x, C x, K_s x)``, in one sparse product (:meth:`.sparse.SparsePencil.stacked`): the
        steps on a kept LU need ``T(lambda) x`` and ``T'(lambda) x`` at a lambda it was not formed at."""
        if self._stacked is None:
            self._stacked = self.pencil.stacked(self.mass_values)
        return (self._stacked @ x).reshape(3, -1)

    def solve(self, lam, vector, iterations=NEWTON_ITERATIONS, tolerance=NEWTON_TOLERANCE, *, reuse=False):
        r"""``(lambda, x, steps)`` near ``(lam, vector)``, ``x`` of unit 2-norm, or None.

        Ruhe's iteration as :func:`.eigen.newton_eigenpair`: ``T(lambda_k) u = T'(lambda_k) x_k``,
        ``lambda_{k+1} = lambda_k - 1 / v^H u``, ``x_{k+1} = u / v^H u`` with ``v^H x_k = 1``
        (``v`` the start).  It stops when a step falls below ``tolerance |lambda|`` or, once the
        steps fall quadratically (``|s_k| < |s_{k-1}| / 10``), when the next step predicted from
        them, ``|s_k|^3 / |s_{k-1}|^2`` (``e_{k+1} = c e_k^2`` with ``c = |s_k| / |s_{k-1}|^2``),
        is below that: the step it saves would change lambda by less than the tolerance.  None
        when it does not converge in ``iterations`` factorizations (no residual check: the caller's).

        ``reuse`` (the sweep's continuation): after each factorization ``T(sigma)``, the steps go on
        with it instead of a new one (residual inverse iteration, Neumaier, SIAM J. Numer. Anal. 22,
        1985, its eigenvalue update linearized): Newton's step on the bordered system
        ``T(lambda) x = 0``, ``v^H x = 1`` with ``T(sigma)`` in place of ``T(lambda_j)``,

        .. math::  a = T(\sigma)^{-1} T(\lambda_j) x_j,\quad b = T(\sigma)^{-1} T'(\lambda_j) x_j,\quad
                   \delta = -\frac{v^H a}{v^H b},\quad \lambda_{j+1} = \lambda_j + \delta,\quad
                   x_{j+1} = x_j - a - \delta\, b

        (``v^H x_{j+1} = v^H x_j = 1``; at ``sigma = lambda_j`` it is Ruhe's step).  Its fixed point is
        the eigenpair itself, whatever sigma (the residual ``T(lambda_j) x_j`` drives it), and it
        converges linearly, at a rate of about ``|sigma - lambda|`` over the distance to the next
        root: two solves with the kept LU per step, where a new LU costs 5-10 times that at 244 DOFs.
        The LU is kept while every step is at most :data:`REUSE_RATE` times the one before (else the
        next step factorizes).  Such a step ends the iteration once it is below the tolerance and
        follows another on the same LU: its rate is then measured, not predicted (the quadratic
        prediction from the factorization's step says nothing about it: measured 3.6e-5 where the
        rate was 1.5e-2), so what is left after it is below ``REUSE_RATE`` times the tolerance.  A
        step on a kept LU that stalls below ``STAGNATION |lambda|`` a second time, after a new
        factorization, is the root's round-off (a new LU at the first stall's lambda ends a stall
        of the iteration itself): the pair before that step is returned.  Measured on the 244-DOF
        three-span bridge: 1.07 LUs per branch and K against 2.45, the roots within 5e-13 of
        ``newton_eigenpair``'s polished ones (against 1.3e-11 for plain Newton to the same tolerance).
        """
        start = newton_start(vector)
        if start is None:
            return None
        v, x = start
        lam = complex(lam)
        previous, factorizations, steps, sizes = None, 0, 0, []
        lu, kept, measured, stalls = None, False, False, 0
        while True:
            steps += 1
            if kept:
                before = lam, x
                Mx, Cx, Kx = self.products(x)
                ab = lu.solve(np.column_stack(((lam * Mx + Cx) * lam + Kx, 2 * lam * Mx + Cx)))
                a, b = ab[:, 0], ab[:, 1]
                vb = v.conj() @ b
                if vb == 0 or not np.isfinite(vb):
                    return None
                delta = -(v.conj() @ a) / vb
                lam += delta
                x = x - a - delta * b
                step = abs(delta)
            else:
                if factorizations == iterations:
                    return None
                factorizations += 1
                try:
                    lu = self.factorize(lam)
                except RuntimeError:  # exactly singular: lam is an eigenvalue already (the residual tells)
                    return lam, x / np.linalg.norm(x), steps - 1
                if reuse:
                    Mx, Cx, _ = self.products(x)
                    u = lu.solve(2 * lam * Mx + Cx)
                else:
                    u = lu.solve(self.derivative_times(lam, x))
                denominator = v.conj() @ u
                if denominator == 0 or not np.isfinite(denominator):
                    return None
                step = abs(1.0 / denominator)
                lam -= 1.0 / denominator
                x = u / denominator
            scale = max(abs(lam), 1.0)
            bound = tolerance * scale
            sizes.append(step)
            if kept:
                # a step on the kept LU is small also where that iteration barely moves (its rate
                # near 1, sigma as near another root): it ends the iteration only below the
                # tolerance and REUSE_RATE times the step before on the same LU (a measured rate) ...
                stalled = step > REUSE_RATE * previous
                done = measured and step <= bound and not stalled
                # ... or where it stalls below STAGNATION a second time, on a second LU: the
                # round-off of the root (a factorization at the first stall's lambda removes a stall
                # of the iteration itself, whose rate it brings down to ~c |sigma - lambda|); that
                # step is round-off, the pair before it (a factorization's step) the result
                stalls += stalled and step < STAGNATION * scale
                if stalls == 2:
                    lam, x = before
                    done = True
                # ... or, on a model whose roots round-off determines more coarsely than STAGNATION,
                # where the steps wander (:func:`.eigen.wandering`, factorizations' and kept LU's alike)
                done = done or wandering(sizes, scale)
            else:
                # (after steps on the kept LU, ``previous`` is the last of them: c = step / previous^2
                # then over-estimates c, as that step shrank the error by a rate c |sigma - lambda|
                # >= c previous)
                quadratic = previous is not None and step < 0.1 * previous and step ** 3 <= bound * previous ** 2
                # round-off of the factorization, as in newton_eigenpair: steps that no longer halve
                stagnant = steps >= 3 and step < STAGNATION * scale and step > 0.5 * previous
                done = step <= bound or quadratic or stagnant or wandering(sizes, scale)
            if done:
                if not np.all(np.isfinite(x)):
                    return None
                return lam, x / np.linalg.norm(x), steps
            # keep the LU after a factorization, and then while the steps shrink by REUSE_RATE
            measured = kept
            kept = reuse and (not kept or step <= REUSE_RATE * previous) and steps < iterations + REUSE_STEPS
            previous = step


def polished_pair(newton, lam, x, mats, norms):
    """:func:`.eigen.newton_eigenpair`'s refinement of ``(lam, x)`` with a :class:`PencilNewton` (made with
    SuperLU's own ordering, ``options={}``): its iteration limit, the factorization kept while the steps
    shrink tenfold (``reuse``), and the same residual check.  ``(lam, x)`` or None.  The continued
    roots' polish (:meth:`ContinuationStrategy.polisher`) and the refinement of the crossings
    (:func:`.onset._pencil_newton`) both use it."""
    pair = newton.solve(lam, x, iterations=POLISH_ITERATIONS, reuse=True)
    if pair is None or not backward_error(mats, norms, np.array([pair[0]]), pair[1][:, None])[0] <= RESIDUAL_TOLERANCE:
        return None
    return pair[:2]


class ContinuationStrategy:
    """The followed roots at each K of a block: Newton from the K before, Arnoldi where unsafe.

    ``pencil`` the problem's :class:`.sparse.SparsePencil`, ``arnoldi`` its
    :class:`.arnoldi.ArnoldiStrategy` (the first K of a block and the fallback), ``others`` the
    damped natural roots of the modes not followed (:func:`.arnoldi.damped_roots`; starts a root
    must stay away from).
    """

    def __init__(self, pencil, arnoldi, vector_dtype=complex):
        self.pencil, self.arnoldi, self.vector_dtype = pencil, arnoldi, vector_dtype
        self.others = arnoldi._other_roots

    def solve(self, K, lam_p, shapes_p, counts, anchors=None):
        """``[(lam, X, error)]`` per K of the block (``lam_p`` (nK, n_b), ``shapes_p`` (nK, n, n_b));
        ``counts["continued"]`` and ``["arpack"]`` say how each K was solved, ``failures`` why
        each K after the first that went to Arnoldi did (a K more than MAX_K_STEP from the one
        before goes there without trying).

        ``anchors``: ``(Eigen, lam_p, shapes_p)``, roots solved before at K outside the block (an
        :class:`.eigen.Eigen`, sorted by K, columns in branch order) and their predictions
        (:meth:`.direct.DirectProblem.anchors`).  A K with an anchor between it and the block's K
        before (or before the block's first K) continues from the anchor, nearer than that K."""
        parts, previous = [], None
        self.failures = []
        for j, k in enumerate(K):
            anchor = _anchor_state(anchors, -np.inf if previous is None else previous["K"], float(k))
            if anchor is not None:
                previous = anchor
            found = None
            if previous is not None and abs(k - previous["K"]) <= MAX_K_STEP * previous["K"]:
                found = self.continued(float(k), lam_p[j], shapes_p[j], previous)
                if found is None:
                    self.failures.append((float(k), self.failure))
            continued = found is not None
            if found is None:
                counts["arpack"] += 1
                found = self.arnoldi.solve(k, lam_p[j], shapes_p[j])
            else:
                counts["continued"] += 1
            drift = found[0] - lam_p[j]
            # the truncation error's slope in K: only across a continued step, where each column is
            # the same root on both sides (an Arnoldi search may hand a column to another root; so
            # does a prediction that moved to another root, :meth:`moved_prediction`)
            slope = turn = None
            if continued:
                slope = (drift - previous["drift"][previous["order"]]) / (float(k) - previous["K"])
                turn = _turn(previous, found[1], float(k))
                slope[self.moved], turn[:, self.moved] = 0, 0
            previous = {"K": float(k), "lam": found[0], "X": found[1], "lam_p": lam_p[j], "shapes_p": shapes_p[j],
                        "drift": drift, "order": None, "cost": match_cost(found[0], found[1], lam_p[j], shapes_p[j]),
                        "slope": slope, "turn": turn}
            parts.append(found)
        return parts

    def _fail(self, why):
        self.failure = why
        return None

    def starts(self, K, lam_p, shapes_p, previous):
        r"""Each branch's start at K from the K before, ``(lam (n_b,), X (n, n_b), order)`` or None.

        ``order[b]``: branch b's column at the K before, matched by the predicted shapes.  The
        start is the prediction plus the truncation's error ``d = lambda - hat lambda`` at the K
        before, extrapolated linearly in K from the two before when there are two (measured on
        the three-span bridge: the start's error falls from about 1e-4-3e-2 to 1e-5-7e-3 of
        ``|lambda|``, and Newton needs a step less on the worst branches)."""
        order = select_continuing(previous["lam_p"], previous["shapes_p"], lam_p, shapes_p)
        mac_p = np.abs(np.einsum("ib,ib->b", previous["shapes_p"][:, order].conj(), shapes_p)) ** 2
        if np.any(mac_p < PREDICTED_MAC):
            return None
        previous["order"] = order
        drift = previous["drift"][order]
        if previous["slope"] is not None:
            drift = drift + previous["slope"][order] * (K - previous["K"])
        X0 = np.asarray(previous["X"][:, order], dtype=complex)
        if previous.get("turn") is not None:
            X0 = X0 + previous["turn"][:, order] * (K - previous["K"])
        return lam_p + drift, X0 / np.linalg.norm(X0, axis=0), order

    def continued(self, K, lam_p, shapes_p, previous):
        """``(lam, X, error)`` at K by Newton from the roots at the K before, or None (a check
        failed: ``self.failure`` says which)."""
        n_b = len(lam_p)
        starts = self.starts(K, lam_p, shapes_p, previous)
        if starts is None:
            return self._fail("predicted order")
        start, X0, _ = starts
        # every other known root: the other branches' starts, their mirrors, the natural roots not followed
        known = np.concatenate([start, -start.conj(), self.others])
        own = np.zeros(known.size, dtype=bool)
        mass_values = self.pencil.mass_values(K)
        mats, norms = self.pencil.coefficients(K, mass_values)
        newton = PencilNewton(self.pencil, mass_values)
        lam, X = start.copy(), X0.copy()
        # a branch the air does not move (a lateral or a stay mode) starts on its root already:
        # its residual at this K says so, and Newton would only stir round-off
        settled = (error_estimate(mats, start, X0) <= NEWTON_TOLERANCE * np.abs(start)) & \
            (backward_error(mats, norms, start, X0) < RESIDUAL_TOLERANCE)
        cost_before = previous["cost"][starts[2]]
        self.moved, left = [], []  # branches whose prediction moved to another root; the roots they left
        # the checks of one branch right after its Newton: a failing K costs only the branches before
        for b in np.flatnonzero(~settled):
            pair = newton.solve(start[b], X0[:, b], tolerance=SWEEP_TOLERANCE, reuse=True)
            if pair is None:
                return self._fail(f"Newton did not converge (branch {b})")
            lam[b], X[:, b] = pair[0], pair[1]
            moved = abs(lam[b] - start[b])
            own[[b, n_b + b]] = True  # its own start, and its mirror (itself when undamped)
            nearest = np.abs(lam[b] - known[~own]).min(initial=np.inf)
            own[[b, n_b + b]] = False
            if not (moved < nearest and moved < MAX_MOVE * abs(start[b])):
                return self._fail(f"root far from its start (branch {b}: moved {moved / abs(start[b]):.2g}, "
                                  f"another start at {nearest / abs(start[b]):.2g})")
            mac = abs(np.vdot(X0[:, b], X[:, b])) ** 2
            if mac < CONTINUATION_MAC:
                return self._fail(f"shape left its start (branch {b}: MAC {mac:.3g})")
            mac_p = abs(np.vdot(shapes_p[:, b], X[:, b])) ** 2
            if mac_p < PREDICTION_MAC:
                return self._fail(f"not identified by its prediction (branch {b}: MAC {mac_p:.3g})")
            cost = (1.0 - mac_p) + abs(lam_p[b] - lam[b]) / abs(lam_p[b])  # match_cost of this branch
            distance = abs(lam[b] - lam_p[b])
            if np.any(np.abs(self.others - lam_p[b]) < distance):
                return self._fail(f"losing its prediction (branch {b})")
            if distance > SAFE_COST * abs(lam_p[b]) and cost > COST_RISE * cost_before[b]:
                # the prediction may have moved to another root: the one Newton finds from the
                # prediction itself, if it lies within SAFE_COST and matches better (else Arnoldi)
                pair = self.moved_prediction(newton, lam_p[b], shapes_p[:, b], lam[b], cost)
                if pair is None:
                    return self._fail(f"losing its prediction (branch {b})")
                left.append((lam[b], X[:, b]))  # the continued root: the matching below must not prefer it
                lam[b], X[:, b] = pair
                X0[:, b] = shapes_p[:, b]  # the branch's start is its prediction now
                self.moved.append(b)
        why = self.unsafe(lam, X, X0, lam_p, shapes_p, left)
        if why:
            return self._fail(why)
        if not np.all(backward_error(mats, norms, lam, X) < RESIDUAL_TOLERANCE):
            return self._fail("backward error")
        lam, X, error = checked_roots(mats, norms, lam, X, K, polish=self.polisher(mass_values, mats, norms))
        return lam, X.astype(self.vector_dtype), error

    def polisher(self, mass_values, mats, norms):
        """The refinement of :func:`.roots.checked_roots` for the continued roots: :func:`.eigen.newton_eigenpair`'s
        (SuperLU's own ordering and equilibration, to :data:`.eigen.NEWTON_TOLERANCE`, the same residual
        check), on the pencil's value arrays with the kept LU (``reuse``).  newton_eigenpair forms
        ``T(lambda)`` by sparse additions and ``||Mt||`` by a sparse norm at every call: 5.6 ms per
        root polished against about 0.8 ms (the three-span bridge polishes about one root per K, a lightly
        damped one whose damping's sign the sweep's tolerance leaves unresolved)."""
        newton = []  # built on the first root polished: most K polish none

        def polish(lam, x):
            if not newton:
                newton.append(PencilNewton(self.pencil, mass_values, options={}))
            return polished_pair(newton[0], lam, x, mats, norms)

        return polish

    @staticmethod
    def unsafe(lam, X, X0, lam_p, shapes_p, left=()) -> str:
        """Which check on the found roots as a whole fails ("" if none): each shape continues its
        start, no two branches share a root, the prediction's matching picks them in branch order,
        also with the roots in ``left`` (``[(lambda, x)]``, those branches' predictions moved from:
        :meth:`moved_prediction`) among the candidates."""
        n_b = len(lam)
        mac_start = np.abs(np.einsum("ib,ib->b", X0.conj(), X)) ** 2
        if np.any(mac_start < CONTINUATION_MAC):
            return f"shape left its start (branch {int(np.argmin(mac_start))})"
        close = np.abs(lam[:, None] - lam[None, :]) <= DISTINCT * np.abs(lam)[:, None]
        close[np.arange(n_b), np.arange(n_b)] = False
        if np.any(close):
            b, c = np.argwhere(close)[0]
            return f"two branches on one root (branches {b} and {c})"
        if left:
            lam = np.concatenate([lam, [pair[0] for pair in left]])
            X = np.column_stack([X] + [pair[1] for pair in left])
        if not np.array_equal(select_continuing(lam, X, lam_p, shapes_p), np.arange(n_b)):
            return "not the prediction's matching"
        return ""

    def moved_prediction(self, newton, lam_p, shape_p, lam, cost):
        """The root a branch's prediction ``(lam_p, shape_p)`` moved to from the continued root ``lam``
        (its cost against the prediction ``cost``, rising beyond SAFE_COST), or None: Newton's from the
        prediction itself, taken where the assignment would take it as surely as a continued root
        (within SAFE_COST of the prediction, MAC at least PREDICTION_MAC, no natural root not followed
        nearer) and only if it matches the prediction better than ``lam`` (the root left is then
        among the candidates of the final matching, :meth:`unsafe`).  (Three-span bridge,
        K = 1.10 -> 1.22: the prediction of branch 1 between two roots 2 rad/s apart; the continued
        one at 6.9 % and a cost of 0.161, Newton from the prediction in 3 LUs on the other, at 4.2 %
        and 0.102: the one the Arnoldi search assigns, to 1e-12.)"""
        pair = newton.solve(lam_p, shape_p, tolerance=SWEEP_TOLERANCE, reuse=True)
        if pair is None or not np.all(np.isfinite(pair[1])):
            return None
        root, x = pair[0], pair[1]
        distance = abs(root - lam_p)
        mac = abs(np.vdot(shape_p, x)) ** 2
        if abs(root - lam) <= DISTINCT * abs(root) or distance > SAFE_COST * abs(lam_p) or mac < PREDICTION_MAC \
                or np.any(np.abs(self.others - lam_p) < distance):
            return None
        if not (1.0 - mac) + distance / abs(lam_p) < cost:
            return None
        return root, x
