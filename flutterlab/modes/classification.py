"""Classifying modes like the paper's Tables 1, 5 and 8: V/L/T, S/A, ordinal."""

from __future__ import annotations

from typing import Callable

import numpy as np
import pandas as pd

from .quadrature import station_weights
from .shapes import COMPONENTS, DOMINANT, DeckShapes

#: Relative tolerance (of the deck length) within which stations count as mirror images.
SYMMETRY_STATION_TOLERANCE = 1e-3
#: A mode is symmetric (antisymmetric) when its dominant component correlates with its
#: mirror image by more than this (less than minus this).  Modes of a symmetric
#: structure correlate to within 1e-4 of +-1; a cantilever's, whose stations are
#: mirror images but whose supports are not, stay below 0.7.
SYMMETRY_CORRELATION = 0.9
#: A mode whose deck-motion measure is below this fraction of the largest one's does not move the deck.
DECK_MOTION_TOLERANCE = 1e-10
#: Natural frequencies closer than this (relative) are one eigenvalue: which vectors of its
#: eigenspace an eigensolver returns is then decided by round-off (the two side spans of a
#: symmetric bridge twist at one frequency), and :func:`mirror_rotation` chooses them instead.
#: The nearest distinct pair of the shipped models is 7e-6 apart (the three-span bridge's
#: L-A-1 and L-S-2), and the frequencies of a repeated one agree to about 1e-12.
DEGENERATE_FREQUENCY = 1e-6


def energy_measures(shapes: DeckShapes, B: float) -> np.ndarray:
    r"""(3, m) measures of vertical, lateral and torsional deck motion.

    With masses known: :math:`\int m h^2`, :math:`\int m p^2`, :math:`\int I_m \alpha^2`
    (twice the kinetic energy per unit frequency squared).  Without (or when the deck
    carries no distributed mass or inertia, e.g. a massless spine with nodal masses):
    :math:`\int h^2`, :math:`\int p^2`, :math:`\int (B\alpha/2)^2` (the deck edge's
    displacement by the rotation).
    """
    w = station_weights(shapes.s, shapes.deck)
    weights = [w, w, w * (B / 2) ** 2]
    if shapes.mass is not None and shapes.inertia is not None:
        mass, inertia = np.broadcast_to(shapes.mass, w.shape), np.broadcast_to(shapes.inertia, w.shape)
        if np.sum(w * mass) > 0 and np.sum(w * inertia) > 0:
            weights = [w * mass, w * mass, w * inertia]
    return np.array([weight @ getattr(shapes, name) ** 2 for name, weight in zip(COMPONENTS, weights)])


def mirror_function(s: np.ndarray) -> Callable[[np.ndarray], np.ndarray] | None:
    """Function f -> f(s_lo + s_hi - s) at the stations, by linear interpolation, or None.

    None when the stations are not mirror images of each other about the middle of
    their range (within SYMMETRY_STATION_TOLERANCE of its length), or when two
    stations share an s (several decks side by side).
    """
    if s.size < 3:
        return None
    order = np.argsort(s, kind="stable")
    ss = s[order]
    if np.any(np.diff(ss) <= 0):
        return None
    mirrored = ss[0] + ss[-1] - s
    nearest = np.clip(np.searchsorted(ss, mirrored), 1, ss.size - 1)
    gaps = np.minimum(np.abs(mirrored - ss[nearest - 1]), np.abs(mirrored - ss[nearest]))
    if np.max(gaps) > SYMMETRY_STATION_TOLERANCE * (ss[-1] - ss[0]):
        return None
    return lambda f: np.interp(mirrored, ss, f[order])


def degenerate_clusters(omega: np.ndarray, tolerance: float = DEGENERATE_FREQUENCY) -> list[np.ndarray]:
    """Runs of (ascending) frequencies each within ``tolerance`` (relative) of the next, two or more long."""
    omega = np.asarray(omega, dtype=float)
    runs, run = [], [0]
    for j in range(1, omega.size):
        if omega[j] - omega[j - 1] <= tolerance * abs(omega[j]):
            run.append(j)
        else:
            runs.append(run)
            run = [j]
    runs.append(run)
    return [np.array(r) for r in runs if len(r) > 1]


def mirror_rotation(omega: np.ndarray, shapes: DeckShapes, B: float | None) -> np.ndarray:
    r"""The orthogonal (m, m) rotation that makes each repeated eigenvalue's modes symmetric and
    antisymmetric: identity outside the :func:`degenerate_clusters`.

    Within a cluster of k modes (deck shapes :math:`F`, columns h, p and the edge motion
    :math:`B\alpha/2`), the mirror image about the middle of the deck is the operator P of
    :func:`mirror_function` (h, p and alpha all keep their sign under the mirror: the
    torsional rotation is an axial vector along the axis); the eigenvectors Q of the k x k
    :math:`G = F^T W P F` (W the station weights, G symmetrized) give the modes :math:`F Q`
    that P maps to plus or minus themselves, ordered from the most symmetric (eigenvalue of G
    near +1) to the most antisymmetric.  Any orthogonal mix of a repeated eigenvalue's modes
    is as much an eigenbasis, so the rotated modes stay M-orthonormal natural modes; and the
    rotation decides what the eigensolver left to round-off.  Where the stations are not
    mirror images the modes are left as they are (no such rule is known there).
    """
    m = shapes.n_modes
    rotation = np.eye(m)
    mirror = mirror_function(shapes.s)
    if mirror is None:
        return rotation
    w = np.sqrt(station_weights(shapes.s, shapes.deck))[:, None]
    edge = (B / 2) if B else 1.0
    for cluster in degenerate_clusters(omega):
        F = np.vstack([w * shapes.h[:, cluster], w * shapes.p[:, cluster], w * edge * shapes.alpha[:, cluster]])
        mirrored = np.vstack([w * np.apply_along_axis(mirror, 0, getattr(shapes, name)[:, cluster]) * factor
                              for name, factor in (("h", 1.0), ("p", 1.0), ("alpha", edge))])
        G = F.T @ mirrored
        parity, Q = np.linalg.eigh(0.5 * (G + G.T))
        rotation[np.ix_(cluster, cluster)] = Q[:, np.argsort(-parity, kind="stable")]
    return rotation


def symmetry_labels(shapes: DeckShapes, dominant: np.ndarray) -> tuple[list[str], np.ndarray]:
    """'S', 'A' or '' per mode and the correlation of the dominant component with its mirror."""
    m = shapes.n_modes
    mirror = mirror_function(shapes.s)
    if mirror is None:
        return [""] * m, np.full(m, np.nan)
    w = station_weights(shapes.s, shapes.deck)
    labels, corr = [], np.full(m, np.nan)
    for r in range(m):
        if dominant[r] < 0:
            labels.append("")
            continue
        f = getattr(shapes, COMPONENTS[dominant[r]])[:, r]
        norm = np.sum(w * f * f)
        corr[r] = np.sum(w * f * mirror(f)) / norm if norm > 0 else np.nan
        if corr[r] > SYMMETRY_CORRELATION:
            labels.append("S")
        elif corr[r] < -SYMMETRY_CORRELATION:
            labels.append("A")
        else:
            labels.append("")
    decided = [label for label, d in zip(labels, dominant) if d >= 0]
    if decided and sum(1 for label in decided if label) < len(decided) / 2:
        # most modes are neither: the structure is not symmetric, so no mode is called S or A
        labels = [""] * m
    return labels, corr


def classify(shapes: DeckShapes, omega: np.ndarray, B: float | None) -> pd.DataFrame:
    """Dominant motion, symmetry and label of each mode (paper's Tables 1, 5 and 8).

    The dominant motion is the largest of :func:`energy_measures`; the symmetry
    about the middle of the deck's s-range comes from the correlation of the
    dominant component with its mirror image; the ordinal counts the modes of each
    (dominant, symmetry) class in order of frequency.  A mode that does not move
    the deck (a pylon or cable mode, or a model without deck) has no class and is
    labelled by its number, "mode-7".
    """
    energy = energy_measures(shapes, B if B is not None else 0.0)
    total = energy.sum(axis=0)
    moving = total > DECK_MOTION_TOLERANCE * max(float(total.max(initial=0.0)), np.finfo(float).tiny)
    dominant = np.where(moving, np.argmax(energy, axis=0), -1)
    symmetry, corr = symmetry_labels(shapes, dominant)
    counts: dict[tuple[str, str], int] = {}
    ordinal = np.zeros(omega.size, dtype=int)
    for r in np.argsort(omega, kind="stable"):
        if dominant[r] < 0:
            continue
        key = (DOMINANT[dominant[r]], symmetry[r])
        counts[key] = counts.get(key, 0) + 1
        ordinal[r] = counts[key]
    letters = [DOMINANT[d] if d >= 0 else "" for d in dominant]
    labels = [
        "-".join(part for part in (letter, sym, str(k)) if part) if letter else f"mode-{r + 1}"
        for r, (letter, sym, k) in enumerate(zip(letters, symmetry, ordinal))
    ]
    with np.errstate(invalid="ignore", divide="ignore"):
        fractions = np.where(moving, energy / np.where(moving, total, 1.0), np.nan)
    return pd.DataFrame(
        {
            "class_label": labels,
            "dominant": letters,
            "symmetry": symmetry,
            "ordinal": ordinal,
            "share_V": fractions[0],
            "share_L": fractions[1],
            "share_T": fractions[2],
            "mirror_correlation": corr,
        }
    )
