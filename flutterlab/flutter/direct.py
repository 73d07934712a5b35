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

This module sets the problem up (:class:`DirectProblem`) and dispatches each K to a strategy.
At each K the roots that continue the followed natural modes are found, matched by
frequency and shape to the reduced problem on those modes (:class:`.predictor.ModalPredictor`):
densely (every root of the companion matrix, :mod:`.dense`; models below AUTO_SPARSE_DOF DOFs,
and the reference) or sparsely (from PROJECTED_DOF DOFs, Eq. 14 projected on the natural modes
and expanded by inverse iteration until its roots converge, :mod:`.projected`; below, each branch
continued by Newton from the K before inside a block, :mod:`.continuation`; at a block's first K and
wherever either fails, shift-invert Arnoldi with one sparse LU per K and shift, :mod:`.arnoldi`).  What the
strategies share -- the sparse pencil, its factorization and the residual checks -- is
:mod:`.sparse`'s, the verification of every root :mod:`.roots`'.  The K loop does not depend on
how it is solved.
"""

from __future__ import annotations

import numpy as np

from ..defaults import AIR_DENSITY, DAMPING_RATIO
from ..errors import AnalysisInputError
from .. import _validate
from ..cluster import Pool, dask_client
from ..fem.modal import natural_modes
from ..modes import Modes
from . import inputs, plausibility
from .analysis import run
from .arnoldi import ArnoldiStrategy
from .continuation import ContinuationStrategy
from .dense import DenseStrategy
from .eigen import OVERDAMPED_RATIO, Eigen
from .inputs import SOLVERS, DirectInputs  # noqa: F401 (SOLVERS: re-export)
from .predictor import ModalPredictor
from .projected import ProjectedStrategy
from .result import FlutterResult, direct_branch_names, direct_participation, modal_damping_table, reported
from .roots import ACCURACY  # noqa: F401 (re-export: direct.ACCURACY, read by the tests)
from .sparse import SparsePencil

#: Modes computed to name the branches and to measure participation.
NAMING_MODES = 30
#: solver="auto" solves densely below this many DOFs (the dense companion solve costs (2n)^3 per K).
AUTO_SPARSE_DOF = 200
#: The sparse solver projects (:mod:`.projected`) from this many DOFs; below, the projected basis
#: (about 150 vectors) is no longer small against n, and shift-invert Arnoldi is faster
#: (measured: 0.06 against 0.14 s per K at 244 DOFs, even at about 1,000).
PROJECTED_DOF = 1_000
#: Above this many DOFs the stored eigenvectors (tracking, starting guesses) are single precision.
SINGLE_PRECISION_DOF = 3_000
#: Natural modes computed beyond the followed ones, to count the roots near the followed band.
EXTRA_MODES = 10
#: ... and, on a projected model (:mod:`.projected`), the modes beyond the followed ones in its
#: starting basis.  Where the natural frequencies crowd (a bridge of many similar spans), the next
#: modes are near the followed roots, and a basis without them leaves their share of a root to the
#: expansions: more Newton LUs.  Measured on the multi-pylon bridges (the whole sweep, CPU per K, 10
#: against 30): 7,834 DOFs 0.366 against 0.344 s (LUs 8.5 against 5.9 per K), 15,862 DOFs 1.055
#: against 1.045 s (16.8 against 15.4), 39,946 DOFs 4.10 against 3.34 s (26.9 against 22.4, and
#: the K that fell back to Arnoldi converged); 60 took fewer LUs again at 39,946 DOFs but no less
#: time (the 2p x 2p Ritz eig grows).  The onsets moved by 5e-10 relative.
PROJECTED_EXTRA_MODES = 30
#: The sweep is solved in blocks of this many consecutive K (the dense solver's no larger than
#: memory allows): the tasks of a cluster, and the same serially, so that a root is bitwise the
#: same wherever it is solved -- what a block computes depends on the block (batched BLAS products
#: round differently for another number of K; the sparse solver warm-starts each K of a block
#: from the roots of the one before, :mod:`.projected`, the first from the natural modes alone).
#: A cold start costs more LUs: 4 K per block cost the 7,834-DOF multi-pylon sweep 10 % more LUs
#: than 8 (509 against 464 for 44 K, about 2 % of its serial time), and let two workers balance 11
#: blocks instead of 6: 1.55-1.59 times the serial speed against 1.32-1.51 (benchmarks/bench_cluster.py).
BLOCK_K = 4
#: Below PROJECTED_DOF (:mod:`.continuation`) a block's first K costs an Arnoldi search (about 0.1 s
#: at 244 DOFs), each further one Newton steps (about 0.027 s): longer blocks, fewer searches.  At most
#: this many K per block ...
CONTINUATION_BLOCK_K = 24
#: ... and, for more K than this, two blocks at least: a pool of two workers solves them side by side
#: (the default grid's 41 K: 21 and 20, where 16 K per block cut them in 3 and a serial run searched
#: once more; every grid is cut into no more blocks than by 16 K per block, and into two or more
#: wherever that cut made two or more).
CONTINUATION_SPLIT_K = 16
#: A sweep of several K is cut into at least this many blocks (but by the continuation strategy): the re-solves
#: of the default grid (3 K in one interval) were one block, which one worker solved while the other
#: waited (3.4 s of the 7,834-DOF sweep's 35.6 s on two workers).  One more cold start serially.
MIN_BLOCKS = 2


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


class DirectProblem:
    """Eq. (14) of the full model: sparse ``M + A_ae(K)``, ``C``, ``K_s``, solved by one of the strategies.

    ``followed`` (n, n_b) are the mass-normalized shapes of the natural modes whose branches are
    followed, ``natural = (omega, index)`` the frequencies (rad/s) of all computed natural modes
    and the indices of the followed ones among them (to count the roots near the followed band),
    ``solver`` "dense" or "sparse", ``natural_shapes`` (n, p0) all computed natural modes (the
    starting basis of the sparse solver's projected path, :mod:`.projected`; default ``followed``).

    ``solver="dense"``: :class:`.dense.DenseStrategy` for every block of K.  ``solver="sparse"``:
    per K, :class:`.projected.ProjectedStrategy` from PROJECTED_DOF DOFs, below
    :class:`.continuation.ContinuationStrategy` (blocks of CONTINUATION_BLOCK_K), and
    :class:`.arnoldi.ArnoldiStrategy` at a block's first K (below) and wherever either fails.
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
        # a bar over the K sweep on a terminal once it runs a few seconds (eigen.PROGRESS_DELAY)
        self.progress = True
        self.vector_dtype = complex if self.n < SINGLE_PRECISION_DOF else np.complex64
        # how the sparse solver's K were solved: projected or by Arnoldi, with the projected
        # path's expansions and sparse LUs in all (benchmarks and tests read them)
        self.counts = {"projected": 0, "arpack": 0, "expansions": 0, "factorizations": 0, "continued": 0}
        # decided here, so that it travels with the problem to a cluster's workers
        self.projecting = solver == "sparse" and self.n >= PROJECTED_DOF
        # below PROJECTED_DOF: Newton from the K before inside a block, Arnoldi where unsafe (:mod:`.continuation`)
        self.continuing = solver == "sparse" and not self.projecting
        if solver == "sparse":
            # sparse, never n x n dense: mass_stack gives a list of sparse matrices (see there)
            self.mass, self.damping, self.stiffness = asm.M.tocsc(), damping, asm.K.tocsc()
            self.projected = ProjectedStrategy(self.pencil, damping, self.stiffness,
                                               followed if natural_shapes is None else natural_shapes, followed,
                                               self.vector_dtype)
            self.arnoldi = ArnoldiStrategy(self.pencil, natural, self.rayleigh, self.vector_dtype)
            self.continuation = ContinuationStrategy(self.pencil, self.arnoldi, self.vector_dtype)
            self.chunk = BLOCK_K
        if solver == "dense":
            self.dense = DenseStrategy(asm, damping, aero, self.weights, rho, self.pencil, self.vector_dtype)
            self.mass, self.damping, self.stiffness = self.dense.mass, self.dense.damping, self.dense.stiffness
            self.chunk = self.dense.chunk

    def __getstate__(self):
        """What a cluster's workers get (:class:`flutterlab.cluster.Pool` scatters the problem): all but
        the assembly, which only the caller reads (naming the branches, participation).  The
        pencil, the predictor and the strategies hold what the solves need.  Measured on the
        7,834-DOF multi-pylon bridge: scattering the problem to two workers took 0.52-0.91 s with
        the assembly (12 of its 25 MB, in many small objects), 0.04 s without."""
        state = self.__dict__.copy()
        state["asm"] = None
        return state

    def weights(self, K):
        return np.concatenate([t.weights(K, self.B_ref) for t in self.terms], axis=-1)

    def mass_stack(self, K):
        """``M + A_ae(K)`` for each K: a dense (nK, n, n) array for the dense solver, a list of sparse
        csc matrices for the sparse one (then ``damping`` and ``stiffness`` are sparse too)."""
        K = np.asarray(K, dtype=float)
        if self.solver == "sparse":
            return [self.pencil.coefficients(float(k))[0][0] for k in K]
        return self.dense.mass_stack(K)

    def matrices(self, K: float):
        """Sparse ``(M + A_ae(K), C, K_s)`` at one K (Newton, left eigenvectors)."""
        return self.pencil.coefficients(float(K))[0]

    def solve(self, K, anchors=None) -> Eigen:
        """The followed branches' roots at each K of the block (:func:`.eigen.sweep` calls it)."""
        eigen, counts = self.solve_block(K, anchors)
        self.add_counts(counts)
        return eigen

    def anchors(self, block, known) -> Eigen | None:
        """The roots already solved (``known``, an :class:`.eigen.Eigen` of earlier sweeps) that the
        sparse solver's block continues from: for each K of the block the nearest solved K below it,
        where that lies nearer than the block's own K before (or the block has none).  A re-solve's K
        subdivide intervals of the grid whose ends are solved: its first K, and the first of each
        further subdivision, then start from the interval's end (a Newton continuation or a warm
        projected start) instead of a cold Arnoldi search or projected start.  None where there is
        none, and for the dense solver, which needs no start."""
        if known is None or self.solver != "sparse" or not len(known.K):
            return None
        block = np.asarray(block, dtype=float)
        order = np.argsort(known.K, kind="stable")
        solved = known.K[order]
        chosen = []
        for j, k in enumerate(block):
            below = int(np.searchsorted(solved, k, side="left")) - 1
            if below >= 0 and (j == 0 or solved[below] > block[j - 1]):
                chosen.append(int(order[below]))
        if not chosen:
            return None
        chosen = sorted(set(chosen), key=lambda i: known.K[i])
        return known.take(np.array(chosen))

    def add_counts(self, counts):
        for name, count in counts.items():
            self.counts[name] += count

    def blocks(self, K) -> list:
        """The K of a sweep cut into the blocks :meth:`solve_block` solves, each a task on a cluster,
        the same serially: as few blocks of consecutive K as hold at most BLOCK_K each (fewer when
        memory limits the dense stack), their sizes differing by one at most, and at least MIN_BLOCKS
        of them.  Below PROJECTED_DOF, where the continuation strategy solves each block's first K by
        Arnoldi, at most CONTINUATION_BLOCK_K each, and two at least only for more than
        CONTINUATION_SPLIT_K K (a pool of two workers then solves two blocks side by side).

        Even sizes, because the blocks of a sweep are solved side by side on a cluster's workers and
        the sweep waits for the last: with blocks of 8, the 41 K of the default grid as 8, 8, 8, 8, 8
        and 1 K took three rounds of 8 K on two workers, as 7, 7, 7, 7, 7 and 6 K three rounds of 7.
        The cut depends on the number of K only, never on the workers, so the roots stay the serial ones.
        """
        K = np.asarray(K, dtype=float)
        if not len(K):
            return []
        if self.continuing:
            count = max(-(-len(K) // CONTINUATION_BLOCK_K), 2 if len(K) > CONTINUATION_SPLIT_K else 1)
        else:
            count = max(-(-len(K) // min(self.chunk, BLOCK_K)), min(len(K), MIN_BLOCKS))
        return list(np.array_split(K, count))

    def solve_block(self, K, anchors=None) -> tuple[Eigen, dict]:
        """``(Eigen, counts)``: the followed roots at each K of the block, and how they were solved.

        Depends on nothing but the problem, the block and its ``anchors`` (:meth:`anchors`: roots
        solved before, which travel with the block; the problem is not changed), so it runs on any
        worker: each K of the sparse solver's block is warm-started from the one before it, or from
        an anchor between the two.
        """
        K = np.asarray(K, dtype=float)
        lam_p, y_p = self.predictor.predict(K)
        counts = dict.fromkeys(self.counts, 0)
        if self.solver == "dense":
            return self.dense.solve(K, lam_p, self.predictor.shapes_of(y_p)), counts
        if self.continuing:
            shapes = np.stack([self.predictor.shapes_of(y_p[j:j + 1])[0] for j in range(len(K))])
            parts = self.continuation.solve(K, lam_p, shapes, counts, self._predicted_anchors(anchors))
            return Eigen(K, np.stack([p[0] for p in parts]), np.stack([p[1] for p in parts]),
                         np.stack([p[2] for p in parts])), counts
        parts, warm, solved_K = [], None, -np.inf
        for j, k in enumerate(K):
            anchor = None if anchors is None else anchors.last_between(solved_K, k)
            if anchor is not None:
                warm = np.asarray(anchors.vectors[anchor], dtype=complex)
            solved_K = k
            found = self.projected.solve(k, lam_p[j], y_p[j], warm, counts) if self.projecting else None
            if found is None:  # a small model, or the projection did not converge
                counts["arpack"] += 1
                found = self.arnoldi.solve(k, lam_p[j], self.predictor.shapes_of(y_p[j:j + 1])[0])
            else:
                counts["projected"] += 1
                warm = found[3]
            parts.append(found)
        return Eigen(K, np.stack([p[0] for p in parts]), np.stack([p[1] for p in parts]),
                     np.stack([p[2] for p in parts])), counts

    def _predicted_anchors(self, anchors):
        """The anchors with their predictions, as :meth:`.continuation.ContinuationStrategy.solve` takes them."""
        if anchors is None:
            return None
        lam_p, y_p = self.predictor.predict(anchors.K)
        shapes = np.stack([self.predictor.shapes_of(y_p[j:j + 1])[0] for j in range(len(anchors.K))])
        return anchors, lam_p, shapes


def modal_ratios(rayleigh, omega) -> np.ndarray:
    r"""The damping ratio at each natural frequency ``omega`` (rad/s) of Rayleigh damping
    ``C = a_0 M + a_1 K_s``, ``rayleigh = (a_0, a_1)``: :math:`\xi = a_0 / (2\omega) + a_1 \omega / 2`."""
    a0, a1 = rayleigh
    omega = np.asarray(omega, dtype=float)
    return a0 / (2 * omega) + a1 * omega / 2


def rayleigh_modal_ratios(damping, modes, n_modes_for_damping=2, omega=None) -> np.ndarray:
    r"""The damping ratios at the natural frequencies ``modes.omega`` (or at ``omega``, rad/s: a selection
    of them) of the Rayleigh damping ``C = a_0 M + a_1 K_s`` that :func:`direct` builds from ``damping``
    (one ratio, met at the model's natural modes 1 and ``n_modes_for_damping``, or the two pairs
    ``(omega, xi)``): :math:`\xi_j = a_0 / (2\omega_j) + a_1 \omega_j / 2`.  A modal analysis of a model's
    modes with these ratios is damped as the model's direct analysis is (the mass-normalized modes
    diagonalize ``C``)."""
    return modal_ratios(_rayleigh(inputs.direct_damping(damping), n_modes_for_damping, modes),
                        modes.omega if omega is None else omega)


def _rayleigh(damping, n_modes_for_damping, modes):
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


def direct_problem(model, rho=AIR_DENSITY, damping=DAMPING_RATIO, aero="consistent", n_modes_for_damping=2,
                   n_branches=NAMING_MODES, solver="auto"):
    """``(DirectProblem, Modes)``: the eigenproblem :func:`direct` solves and the natural modes naming
    its branches (arguments as :func:`direct`).  For analyses at given K (sensitivity, left
    eigenvectors: ``problem.matrices(K)``, :func:`.eigen.left_eigenvector`)."""
    checked = inputs.direct_inputs(model, rho, aero, damping, solver, n_branches)
    return _problem(checked, n_modes_for_damping, n_branches, solver)


def _problem(checked: DirectInputs, n_modes_for_damping, n_branches, solver):
    asm, rho = checked.asm, checked.rho
    B_ref = asm.B_ref
    asm.check_mass("direct")
    massive = asm.n
    chosen = solver if solver != "auto" else ("dense" if asm.n < AUTO_SPARSE_DOF else "sparse")
    if n_branches is None and chosen == "sparse":
        raise AnalysisInputError("direct: n_branches=None (every branch) needs solver='dense'")
    n_naming = min(max(NAMING_MODES, n_modes_for_damping if isinstance(n_modes_for_damping, int) else 2), massive)
    projecting = chosen == "sparse" and asm.n >= PROJECTED_DOF
    # the modes the roots are counted against and the followed ones chosen from (EXTRA_MODES), and
    # those of the projected path's basis (PROJECTED_EXTRA_MODES), from one eigen-solve
    counted = massive if n_branches is None else min(massive, max(n_naming, n_branches) + EXTRA_MODES)
    wanted = counted if n_branches is None or not projecting else \
        min(massive, max(n_naming, n_branches) + max(EXTRA_MODES, PROJECTED_EXTRA_MODES))
    omega, shapes = natural_modes(asm, wanted)
    modes = Modes.from_assembly(asm, omega[:n_naming], shapes[:, :n_naming], B_ref=B_ref)
    plausibility.check_modes(modes, rho, "direct")
    rayleigh = _rayleigh(checked.damping, n_modes_for_damping, modes)
    with np.errstate(divide="ignore"):
        xi = modal_ratios(rayleigh, omega)
    followed = np.flatnonzero(xi[:counted] < OVERDAMPED_RATIO)[:n_branches]
    if followed.size == 0:
        followed = np.array([0])
    problem = DirectProblem(asm, checked.terms, rho, rayleigh, B_ref, shapes[:, followed], (omega[:counted], followed),
                            chosen, natural_shapes=shapes)
    return problem, modes


def direct(model, rho=AIR_DENSITY, damping=DAMPING_RATIO, K=None, aero="consistent", n_modes_for_damping=2,
           n_branches=NAMING_MODES, solver="auto", client=None, n_workers=None, progress=True) -> FlutterResult:
    """Full-order flutter analysis of a :class:`flutterlab.fem.Model` (Eqs. 13-17).

    At each K the roots of the full problem that continue the ``n_branches`` lowest natural
    modes (default 30, the modes used to name them; ``None`` for all, dense solver only)
    are found -- by frequency and shape, matched to the reduced problem on those modes
    (:class:`.predictor.ModalPredictor`) -- and only these are tracked, searched for crossings and
    refined: a cable-stayed bridge has hundreds of lightly damped stay and tower branches far
    above the deck's flutter frequency, and stiffness-proportional damping puts overdamped
    roots near the real axis; neither can flutter.  Natural modes whose Rayleigh ratio
    exceeds OVERDAMPED_RATIO are not followed.

    ``solver``: "dense" (every root of the 2n x 2n companion matrix; the reference, for
    small models), "sparse" (from PROJECTED_DOF DOFs nonlinear Rayleigh-Ritz from the natural
    modes, :mod:`.projected`; below, and where it does not converge, shift-invert Arnoldi,
    :mod:`.arnoldi`) or "auto" (dense below AUTO_SPARSE_DOF DOFs); ``result.problem.counts``
    says how many K each path solved.  ``damping``: one ratio (Rayleigh through modes 1 and
    ``n_modes_for_damping``) or ``((omega_1, xi_1), (omega_2, xi_2))``; a ratio above 0.2 is refused as a likely percentage (write a real one as ``"50%"``).  ``K``: the
    grid of reduced frequencies on the first deck's width (default: as :func:`multimode`).
    The branches are named after the natural mode that dominates them at the lowest wind
    speed; the participation table projects the critical eigenvector onto the natural modes.

    ``client``: where the K sweep is solved (:mod:`flutterlab.cluster`): None or "serial" (this
    process), a ``distributed.Client`` (e.g. ``Client("tcp://scheduler:8786")``) or its address,
    or "local" (a LocalCluster of ``n_workers`` worker processes for this call).  The problem --
    the model's assembled matrices, natural modes and strategies -- is built here, sent to every
    worker once and kept there; each task solves one block of K (:meth:`DirectProblem.blocks`:
    at most BLOCK_K consecutive K, of even sizes; the sparse solver's warm start never crosses a
    block) and returns its roots and vectors.  Tracking is a serial pass over the returned roots
    here (about 1 % of the sweep); the re-solves where the tracking lost confidence are sweeps, on
    the workers again; the refinement of the crossings is one task per crossing on the workers (a
    Newton continuation of one eigenpair, from the interval's two ends, which travel with the
    task), and so are the continuation points where a damping may touch zero unseen (one task per
    branch that has such points: they depend on the branch alone).  The results are the serial ones
    bitwise: the same blocks, branches and crossings solved by the same code from the same contiguous
    data.

    ``progress``: a tqdm bar over the serial K sweep on a terminal, once the sweep has run
    :data:`.eigen.PROGRESS_DELAY` seconds (False: never; ``flutterlab flutter --quiet``).
    """
    checked = inputs.direct_inputs(model, rho, aero, damping, solver, n_branches)
    grid, refine_grid = inputs.frequency_grid(K, checked.terms, checked.asm.B_ref)
    # connected first: a scheduler that does not answer is found before the assembly and the modes
    with dask_client(client, n_workers, where="direct") as active:
        problem, modes = _problem(checked, n_modes_for_damping, n_branches, solver)
        problem.progress = bool(progress)
        pool = None if active is None else Pool(active, problem)
        out = run(problem, grid, refine_grid, direct_branch_names(modes, problem.asm), pool)
        if pool is not None:
            pool.release()
    critical = out.critical
    participation = direct_participation(modes, problem.asm, None if critical is None else critical.vector)
    with np.errstate(divide="ignore"):
        ratios = modal_ratios(problem.rayleigh, modes.omega)
    return reported(out, participation, "direct", checked.aero, problem,
                    modal_damping_table(modes.labels, modes.omega, ratios))
