r"""Following eigenvalue branches across reduced frequency.

A branch keeps its identity from one K to the next by its eigenvector, not by
its rank in frequency: sorting would swap two branches where their frequencies
cross, and the onset found on a swapped branch is an artefact.  Between
consecutive grid points we solve the assignment problem (Hungarian algorithm,
:func:`scipy.optimize.linear_sum_assignment`) on the cost

.. math::  c_{bc} = (1 - \mathrm{MAC}(\Delta_b, \Delta_c))
           + \frac{|\hat\lambda_b - \lambda_c|}{|\lambda_b|},
   \qquad \mathrm{MAC}(x, y) = \frac{|x^H y|^2}{(x^H x)(y^H y)},

where ``hat lambda_b`` is the branch's eigenvalue extrapolated linearly in K from
its last two points.  The MAC separates branches whose eigenvalues meet (a
crossing of uncoupled motions); the eigenvalue term separates branches whose
shapes are alike (veering, where the shapes exchange smoothly).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from .eigen import Eigen
from .matching import assignment_cost, mac_matrix  # noqa: F401 (mac_matrix: part of the tracking API)


@dataclass
class Tracked:
    """Branches on a grid ascending in K: ``lam[j, b]``, ``vectors[j, :, b]``.

    ``mac[j, b]`` is the MAC between branch b at ``K[j]`` and at its tracked
    predecessor (the neighbouring larger K); 1 at the starting point ``K[-1]``.
    ``error[j, b]`` bounds the eigenvalue's error (the solve's own).  ``extra[b]`` holds
    ``(K, lam, vectors (k, n), error)`` of points added on branch b alone (local refinement
    by continuation); :meth:`series` merges them with the grid.
    """

    K: np.ndarray
    lam: np.ndarray
    vectors: np.ndarray
    mac: np.ndarray
    error: np.ndarray | None = None
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.error is None:
            self.error = np.zeros(self.lam.shape)

    def series(self, b: int):
        """``(K, lam, vectors (k, n), error)`` of branch b: grid and local points, ascending in K."""
        K, lam, vec, err = self.K, self.lam[:, b], self.vectors[:, :, b], self.error[:, b]
        if b in self.extra:
            eK, elam, evec, eerr = self.extra[b]
            order = np.argsort(np.concatenate([K, eK]), kind="stable")
            K = np.concatenate([K, eK])[order]
            lam = np.concatenate([lam, elam])[order]
            vec = np.concatenate([vec, evec.astype(vec.dtype)])[order]
            err = np.concatenate([err, eerr])[order]
        return K, lam, vec, err

    def add(self, b: int, K, lam, vectors, error):
        """Points on branch b alone (see :meth:`series`)."""
        parts = [(np.atleast_1d(K), np.atleast_1d(lam), np.atleast_2d(vectors), np.atleast_1d(error))]
        if b in self.extra:
            parts.insert(0, self.extra[b])
        self.extra[b] = tuple(np.concatenate(p) for p in zip(*parts))

    @property
    def sigma(self):
        return self.lam.real

    @property
    def omega(self):
        return self.lam.imag


def track(eigen: Eigen) -> Tracked:
    """Order the columns of ``eigen`` into branches, from the largest K downwards.

    The branches are numbered by increasing frequency at the largest K (lowest
    wind speed), where they are closest to the structural modes.
    """
    order = np.argsort(eigen.K)
    K, lam, vec = eigen.K[order], eigen.lam[order], eigen.vectors[order]
    n_K, n = lam.shape
    # MAC between raw solutions of neighbours, all steps in one product: raw[j+1] vs raw[j]
    raw_mac = mac_matrix(vec[1:], vec[:-1]) if n_K > 1 else np.empty((0, n, n))
    perm = np.empty((n_K, n), dtype=int)
    perm[-1] = np.argsort(lam[-1].imag)
    tracked_mac = np.ones((n_K, n))
    for j in range(n_K - 2, -1, -1):
        previous = lam[j + 1, perm[j + 1]]
        if j + 2 < n_K:
            before = lam[j + 2, perm[j + 2]]
            slope = (K[j] - K[j + 1]) / (K[j + 1] - K[j + 2])
            predicted = previous + slope * (previous - before)
        else:
            predicted = previous
        mac = raw_mac[j][perm[j + 1]]
        rows, cols = linear_sum_assignment(assignment_cost(mac, predicted, previous, lam[j]))
        perm[j, rows] = cols
        tracked_mac[j] = mac[rows, cols]
    lam_t = np.take_along_axis(lam, perm, axis=1)
    if vec.flags.c_contiguous:
        # the columns permuted in place, one K at a time, in the sorted copy: a second copy of the
        # stack (n_K x n_dof x n_b, 5.7 MB per K at 24,000 DOFs) is what sets the direct sweep's
        # peak memory.  Only in a C-ordered stack (the sparse solver's): take_along_axis returns one,
        # and the products with the vectors downstream round by their layout
        vec_t = vec
        for j in range(n_K):
            vec_t[j] = vec_t[j][:, perm[j]]
    else:
        vec_t = np.take_along_axis(vec, perm[:, None, :], axis=2)
    error_t = np.take_along_axis(eigen.error[order], perm, axis=1)
    return Tracked(K, lam_t, vec_t, tracked_mac, error_t)


def continue_branch(vector_ref, lam_predicted, lam_ref, lam_candidates, vector_candidates) -> int:
    """Index of the candidate eigenpair that continues a branch (same cost as :func:`track`)."""
    mac = mac_matrix(vector_ref[:, None], vector_candidates)[0]
    cost = assignment_cost(mac[None, :], np.atleast_1d(lam_predicted), np.atleast_1d(lam_ref), lam_candidates)
    return int(np.argmin(cost[0]))
