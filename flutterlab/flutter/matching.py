r"""Which candidate root continues which branch: the modal assurance criterion and the assignment.

Both the K sweep's tracking (:mod:`.tracking`: each branch to the root at the next K) and the
solvers' choice of the followed roots among all candidates (:func:`select_continuing`: the roots
that continue the natural modes) match by shape and frequency, with one cost,

.. math::  c_{bc} = (1 - \mathrm{MAC}_{bc}) + |\hat\lambda_b - \lambda_c| / |\lambda_b|,

assigned by the Hungarian method (:func:`scipy.optimize.linear_sum_assignment`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment


def mac_matrix(left, right) -> np.ndarray:
    r"""MAC between every column of ``left`` and of ``right`` (unit columns), (..., n, m).

    ``|l^H r|^2`` with ``l^H r = (l_r^T r_r + l_i^T r_i) + i (l_r^T r_i - l_i^T r_r)``: for C-ordered
    complex stacks, one real product of their real views (columns ``[re, im]`` interleaved), the
    same multiply-adds as the complex product and no conjugated copy of ``left`` (the tracking's
    stack of every K's vectors: 0.5 GB at 23,890 DOFs, on top of the two the sweep holds)."""
    left, right = np.asarray(left), np.asarray(right)
    if left.dtype == right.dtype == np.complex128 and left.ndim >= 2 and right.ndim >= 2 \
            and left.flags.c_contiguous and right.flags.c_contiguous:
        gram = np.swapaxes(left.view(np.float64), -1, -2) @ right.view(np.float64)
        real = gram[..., ::2, ::2] + gram[..., 1::2, 1::2]
        imaginary = gram[..., ::2, 1::2] - gram[..., 1::2, ::2]
        return real * real + imaginary * imaginary
    return np.abs(np.conj(np.swapaxes(left, -1, -2)) @ right) ** 2


def assignment_cost(mac, lam_predicted, lam_previous, lam_candidates) -> np.ndarray:
    """The cost c_bc of the module docstring for one step (n_branches x n_candidates)."""
    scale = np.maximum(np.abs(lam_previous), np.finfo(float).tiny)[:, None]
    distance = np.abs(lam_predicted[:, None] - lam_candidates[None, :]) / scale
    return (1.0 - mac) + distance


def select_continuing(lam, vectors, lam_predicted, vectors_predicted) -> np.ndarray:
    r"""Indices of the candidate roots that continue the predicted branches, one per branch.

    The assignment (Hungarian) on the tracking's cost ``(1 - MAC) + |hat lambda_b - lambda_c| /
    |hat lambda_b|`` between the predicted pairs (the reduced modal problem on the followed
    natural modes) and the candidates: a root is a branch because its frequency and its shape
    continue a natural mode, not because it passes an oscillation threshold (overdamped roots
    on the real axis are far from every prediction).
    """
    mac = mac_matrix(vectors_predicted, vectors)
    cost = assignment_cost(mac, lam_predicted, lam_predicted, lam)
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(len(lam_predicted), dtype=int)
    out[rows] = cols
    return out
