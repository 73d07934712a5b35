"""The flutter algorithm shared by the multi-mode and the direct solvers.

1. Sweep the K grid (the caller's, or a coarse default one), solving Eq. (14) at each K.
2. Track the branches across K (MAC and eigenvalue proximity).
3. Default grid only: re-solve every branch where the tracking lost confidence (again only where
   the last subdivision resolved it, ``grid.resolving``); then,
   branch by branch, add points by continuation where its damping may touch zero unseen.
4. A damping within the solve's own error of zero is zero (it carries no sign).
5. Every sign change of sigma on every branch: the paper's interpolation, then Brent.
6. The critical state is the lowest-U onset.
"""

from __future__ import annotations

import numpy as np

from . import grid as grids
from .eigen import sweep
from .onset import interpolated_crossings, local_point, refine
from .result import SolvedRun, branch_table, critical_state, onset_table, searched_ranges, summary_message
from .sparse import ERROR_SAFETY
from .tracking import track

#: A damping ratio below this is numerically zero: a neutral branch must not produce
#: crossings from round-off (a lateral mode with no aerodynamic damping at all).
ZERO_DAMPING_RATIO = 1e-9
#: ... and so is a damping within ERROR_SAFETY times the solve's own error bound (:mod:`.sparse`).


def _neutral(lam, error, scale):
    floor = np.maximum(ZERO_DAMPING_RATIO * np.abs(lam) + 1e-13 * scale, ERROR_SAFETY * error)
    return np.where(np.abs(lam.real) <= floor, 1j * lam.imag, lam)


def _clean(tracked):
    tracked.lam = _neutral(tracked.lam, tracked.error, np.abs(tracked.lam).max(axis=1, keepdims=True))
    return tracked


def _branch_alone(tracked, b: int):
    """Branch b of ``tracked`` as a tracking of its own (branch 0), its vectors a contiguous copy: what a
    task of :func:`refine_locally` holds, serially and on a worker alike."""
    alone = type(tracked)(tracked.K, tracked.lam[:, b:b + 1], np.ascontiguousarray(tracked.vectors[:, :, b:b + 1]),
                          tracked.mac[:, b:b + 1], tracked.error[:, b:b + 1])
    if b in tracked.extra:
        alone.extra[0] = tracked.extra[b]
    return alone


def _local_points(problem, task):
    """The continuation points of one branch (``task = (branch alone, scale)``): its ``extra`` after the passes."""
    alone, scale = task
    for _ in range(grids.REFINEMENT_PASSES):
        K, lam, vectors, _ = alone.series(0)
        flags = grids.near_zero_intervals(K, lam.real)
        if not flags.any():
            break
        new = []
        for K_new in grids.subdivide(K, flags):
            j = int(np.searchsorted(K, K_new)) - 1
            point = local_point(problem, (K[j], lam[j], vectors[j]), (K[j + 1], lam[j + 1], vectors[j + 1]), K_new)
            if point is not None:
                new.append((K_new,) + point)
        if not new:
            break
        K_new, lam_new, x_new, err_new = (np.array(v) for v in zip(*new))
        alone.add(0, K_new, _neutral(lam_new, err_new, scale), x_new, err_new)
    return alone.extra.get(0)


def refine_locally(problem, tracked, pool=None):
    """Branch by branch, points where its damping may touch zero between samples (by continuation).

    The branches are independent: each whose damping has an extremum near zero is one task (on
    ``pool``'s workers when there is one), holding that branch alone."""
    scale = np.abs(tracked.lam).max()
    flagged = []
    for b in range(tracked.lam.shape[1]):
        K, lam, _, _ = tracked.series(b)
        if grids.near_zero_intervals(K, lam.real).any():
            flagged.append(b)
    tasks = [(_branch_alone(tracked, b), scale) for b in flagged]
    points = ([_local_points(problem, task) for task in tasks] if pool is None
              else pool.map(_local_points, tasks, name="flutterlab-continuation", spread=True))
    for b, extra in zip(flagged, points):
        if extra is not None:
            tracked.extra[b] = extra
    return tracked


def solve_grid(problem, K, refine_grid: bool, pool=None):
    eigen = sweep(problem, K, pool=pool)
    tracked = _clean(track(eigen))
    if refine_grid:
        # every K solved so far, as one stack (the parts and their concatenation are not held
        # both: the eigenvectors are most of a large model's memory)
        solved, eigen = [eigen], None

        def solve_at(K_new):
            solved[0] = type(solved[0]).concatenate([solved[0], sweep(problem, K_new, pool=pool, known=solved[0])])
            return _clean(track(solved[0]))

        tracked = grids.refine_where_uncertain(tracked, solve_at)
        tracked = refine_locally(problem, tracked, pool)
    return tracked


def _refined(problem, crossing):
    return refine(crossing, problem, problem.B_ref)


def run(problem, K, refine_grid: bool, names_of, pool=None):
    """Solve, track, find and refine every crossing. ``names_of(tracked)`` names the branches.

    ``pool`` (a :class:`flutterlab.cluster.Pool` holding ``problem``, or None): where the sweeps'
    blocks of K are solved (steps 1 and 3's re-solves), the continuation points found (step 3, one
    task per branch) and the crossings refined (step 5, one task each); the tracking runs here.
    Returns a :class:`.result.SolvedRun` for the solvers to report (:func:`.result.reported`).
    """
    tracked = solve_grid(problem, K, refine_grid, pool)
    found = interpolated_crossings(tracked, problem.B_ref)
    if pool is None:
        crossings = [refine(c, problem, problem.B_ref) for c in found]
    else:
        crossings = pool.map(_refined, found, name="flutterlab-crossing")
    names = names_of(tracked)
    critical = critical_state(crossings, names)
    K_searched = (float(tracked.K[0]), float(tracked.K[-1]))
    return SolvedRun(
        tracked=tracked,
        branches=branch_table(tracked, problem.B_ref, names),
        onsets=onset_table(crossings, names),
        critical=critical,
        K_searched=K_searched,
        message=summary_message(critical, crossings, tracked, problem.B_ref, K_searched, names),
        searched=searched_ranges(tracked, problem.B_ref, names),
    )
