r"""Mean-wind static response with aerostatic stiffness, and the linear divergence speed.

The mean load per unit length is ``q (B c_L, B c_D, B^2 c_M)`` in Eq. (1)'s axes (``q = rho U^2 / 2``;
:func:`flutterlab.conventions.static_coefficients_eq1`), and its change with the rotation alpha, from
the slopes, is the aerostatic stiffness ``q (B c_L', B c_D', B^2 c_M')`` on alpha (the ``K -> 0`` limit of
the quasi-steady H3, P3, A3 terms).  On modes, both are integrated along the deck with the rule of the
modes' aerodynamic bases, and the modal static response is

.. math:: y_0 = [K_s - q K_{st}]^{-1} q F_0 .

It exists below the divergence speed, where ``det(K_s - q K_st) = 0``: for a section
``U_d = sqrt(2 k_alpha / (rho B^2 c_M'))``.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..errors import AnalysisInputError
from ..modes.quadrature import station_gram, strip_integral


def _rule(modes) -> str:
    return (getattr(modes, "metadata", None) or {}).get("integration", "trapezoid")


def deck_arrays(modes):
    """``(phi (3, n, m) in (h, p, alpha) order, W (n, n) sparse gram, rule)`` of the modes' deck."""
    deck = modes.deck_shapes
    rule = _rule(modes)
    phi = np.stack([deck.h, deck.p, deck.alpha]).astype(float)
    return phi, station_gram(deck.s, deck.deck, rule), rule


def static_matrices(modes, coefficients):
    """``(F0 (m,), K_st (m, m))`` per unit ``q``: modal mean load and aerostatic stiffness."""
    phi, W, rule = deck_arrays(modes)
    load = coefficients.mean_load(np.sqrt(2.0), 1.0)  # q = 1
    stiffness = coefficients.aerostatic_stiffness(np.sqrt(2.0), 1.0)
    lengths = np.asarray(W @ np.ones(phi.shape[1])).ravel()  # int N_a ds per station
    F0 = np.einsum("jnm,j,n->m", phi, load, lengths)
    K_st = strip_integral(stiffness[None], modes.deck_shapes, rule)[0].real
    return F0, K_st


def divergence_speed(modes, coefficients, rho) -> float:
    """The lowest U with ``det(K_s - q K_st) = 0`` (inf when the aerostatic stiffness never cancels)."""
    K_s = np.diag(np.asarray(modes.omega) ** 2 * np.asarray(modes.generalized_mass))
    _, K_st = static_matrices(modes, coefficients)
    mu = scipy.linalg.eigvals(np.linalg.solve(K_s, K_st))  # 1 / q at divergence
    mu = mu[np.abs(mu.imag) <= 1e-9 * max(np.abs(mu).max(), 1e-300)].real
    mu = mu[mu > 0]
    if mu.size == 0:
        return float("inf")
    return float(np.sqrt(2.0 / (rho * mu.max())))


def section_divergence_speed(k_alpha, B, dCM, rho) -> float:
    """The closed form ``U_d = sqrt(2 k_alpha / (rho B^2 dC_M))`` of a torsional section (inf for dC_M <= 0)."""
    return float(np.sqrt(2 * k_alpha / (rho * B**2 * dCM))) if dCM > 0 else float("inf")


def mean_response(modes, U, coefficients, rho):
    """Modal static responses ``y0`` (N_U, m) at the speeds U, with aerostatic stiffness.

    Raises :class:`AnalysisInputError` at or above the divergence speed.
    """
    U = np.atleast_1d(np.asarray(U, dtype=float))
    U_d = divergence_speed(modes, coefficients, rho)
    if np.any(U >= U_d):
        raise AnalysisInputError(f"mean wind: U = {U.max():g} m/s is at or above the torsional divergence speed "
                                 f"U_d = {U_d:.4g} m/s (aerostatic stiffness from the slopes)")
    K_s = np.diag(np.asarray(modes.omega) ** 2 * np.asarray(modes.generalized_mass))
    F0, K_st = static_matrices(modes, coefficients)
    q = 0.5 * rho * U**2
    return np.linalg.solve(K_s[None] - q[:, None, None] * K_st[None], (q[:, None] * F0[None])[..., None])[..., 0]
