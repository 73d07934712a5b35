r"""The one place where section motions meet finite-element degrees of freedom.

Sign convention (the paper's Eq. 1, Scanlan's form), stated once for the package:

* ``h`` vertical displacement of the deck, **positive downward**; the lift ``L``
  is positive downward too.
* ``p`` lateral displacement, **positive downwind**; the drag ``D`` likewise.
* ``alpha`` rotation, **positive nose-up** (the upwind edge rises); the moment
  ``M`` likewise.
* ``K = B omega / U`` with ``B = 2 b`` the deck width.

Finite-element degrees of freedom are global: per node ``ux uy uz rx ry rz``.
For a deck element with unit axis ``e_x`` (from its first node to its second),
unit mean-wind direction ``w`` and upward reference ``up``, the section
directions are

.. math::

    d_p = \frac{w - (w\cdot e_x)e_x}{\lVert\cdot\rVert},\quad
    d_{up} = \frac{up - (up\cdot e_x)e_x - (up\cdot d_p)d_p}{\lVert\cdot\rVert},\quad
    d_h = -d_{up},\quad d_\alpha = d_{up}\times d_p,

so that ``h = d_h . u``, ``p = d_p . u``, ``alpha = d_alpha . theta``.
The slopes along the element follow from the small-rotation kinematics of a
beam, ``du/dx = theta x e_x``: ``h' = (e_x x d_h) . theta`` and
``p' = (e_x x d_p) . theta``.

A rotation ``alpha`` about ``d_alpha = d_up x d_p`` moves the upwind edge
(at ``-d_p B/2``) by ``alpha d_alpha x (-d_p B/2) = +alpha (B/2) d_up``: up, as
nose-up requires.  Forces follow from virtual work: ``L`` acts along ``d_h``,
``D`` along ``d_p`` and ``M`` about ``d_alpha``.

The element's section coordinates, in the order used by the symbolic derivation
and the generated code, are::

    s = [h1, h1', p1, p1', alpha1, h2, h2', p2, p2', alpha2]

and :func:`section_motion_matrix` returns ``T`` (10 x 12) with ``s = T q`` for the
element's global DOFs ``q = [ux1 uy1 uz1 rx1 ry1 rz1 ux2 ... rz2]``.  An
aerodynamic matrix ``A_s`` in section coordinates becomes ``T^T A_s T`` in global
DOFs; nothing else in flutterlab re-derives these signs.
"""

from __future__ import annotations

import numpy as np

from .errors import ModelError

#: The 18 flutter derivatives of Eq. (1), in the order used everywhere.
DERIVATIVE_NAMES: tuple[str, ...] = tuple(
    f"{family}{i}" for family in ("H", "P", "A") for i in range(1, 7)
)

#: Section coordinates of a two-node element, in the generated code's order.
SECTION_COORDINATES: tuple[str, ...] = (
    "h1", "dh1", "p1", "dp1", "alpha1", "h2", "dh2", "p2", "dp2", "alpha2",
)

#: Per-node global DOF names.
NODE_DOFS: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")

_TOL = 1e-9


def _unit(vector, what: str, where: str) -> np.ndarray:
    vector = np.asarray(vector, dtype=float)
    norm = np.linalg.norm(vector)
    if not np.isfinite(norm) or norm < _TOL:
        raise ModelError(f"{where}: {what} has zero length")
    return vector / norm


def _cross(a, b) -> np.ndarray:
    """``a x b`` of two 3-vectors: numpy's formula, without ``np.cross``'s axis handling (a model's
    set-up calls it a few times per deck element: 0.58 of 1.8 s at 7,834 DOFs)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _vector(v) -> str:
    """A direction as a user writes it, ``(1, 0, 0)``."""
    return "(" + ", ".join(f"{float(c):.6g}" for c in v) + ")"


def section_directions(axis, wind, up=(0.0, 0.0, 1.0), where: str = "deck element"):
    """Unit vectors ``(d_h, d_p, d_alpha)`` of a deck strip, in global axes.

    ``axis`` is the element axis (first to second node), ``wind`` the mean-wind
    direction and ``up`` the upward reference of the deck.  Raises
    :class:`~flutterlab.errors.ModelError` naming ``where`` when the wind blows
    along the deck or ``up`` lies in the plane of the axis and the wind.
    """
    e_x = _unit(axis, "the element axis", where)
    w = _unit(wind, "the wind direction", where)
    w_perp = w - (w @ e_x) * e_x
    if np.linalg.norm(w_perp) < 1e-6:
        raise ModelError(f"{where}: the wind direction {_vector(w)} is parallel to the deck axis")
    d_p = w_perp / np.linalg.norm(w_perp)
    u = np.asarray(up, dtype=float)
    u_perp = u - (u @ e_x) * e_x - (u @ d_p) * d_p
    if np.linalg.norm(u_perp) < 1e-6 * max(np.linalg.norm(u), 1.0):
        raise ModelError(
            f"{where}: the upward reference {_vector(u)} lies in the plane of the deck axis and the wind"
        )
    d_up = u_perp / np.linalg.norm(u_perp)
    return -d_up, d_p, _cross(d_up, d_p)


def wind_angles(axis, wind, up=(0.0, 0.0, 1.0)):
    """``(skew, inclination)`` in degrees of a mean wind to a deck strip (:func:`section_directions`).

    ``skew`` is the wind's angle to the plane normal to the element axis, ``arcsin |w . e_x|``: the
    strip takes only the wind's direction in that plane, ``d_p``, at the full speed U.  ``inclination``
    is the angle of ``d_p`` to the strip's horizontal, the plane normal to ``up`` (made normal to
    ``e_x``): the h axis is normal to the wind, so the section is analysed tilted by it.  Both are 0
    for a horizontal wind normal to the deck.  Vectors (3,) give two floats; stacks (n, 3), broadcast
    against each other, two arrays (n,).
    """
    def unit(v):
        v = np.asarray(v, dtype=float)
        return v / np.linalg.norm(v, axis=-1, keepdims=True)

    e_x, w = unit(axis), unit(wind)
    along = np.sum(w * e_x, axis=-1)
    w_perp = unit(w - along[..., None] * e_x)
    u = np.asarray(up, dtype=float)
    u_perp = unit(u - np.sum(u * e_x, axis=-1)[..., None] * e_x)
    tilt = np.abs(np.sum(w_perp * u_perp, axis=-1))
    skew, inclination = (np.degrees(np.arcsin(np.clip(value, 0.0, 1.0))) for value in (np.abs(along), tilt))
    return (float(skew), float(inclination)) if skew.ndim == 0 else (skew, inclination)


def section_motion_matrix(axis, wind, up=(0.0, 0.0, 1.0), where: str = "deck element") -> np.ndarray:
    """``T`` (10 x 12) with ``s = T q``: section coordinates from global element DOFs.

    ``s`` is ordered as :data:`SECTION_COORDINATES`; ``q`` is
    ``[ux1 uy1 uz1 rx1 ry1 rz1 ux2 uy2 uz2 rx2 ry2 rz2]``.
    """
    d_h, d_p, d_alpha = section_directions(axis, wind, up, where)
    e_x = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    T = np.zeros((10, 12))
    for node in range(2):
        row, col = 5 * node, 6 * node
        T[row + 0, col:col + 3] = d_h
        T[row + 1, col + 3:col + 6] = _cross(e_x, d_h)
        T[row + 2, col:col + 3] = d_p
        T[row + 3, col + 3:col + 6] = _cross(e_x, d_p)
        T[row + 4, col + 3:col + 6] = d_alpha
    return T


def nodal_section_matrix(axis, wind, up=(0.0, 0.0, 1.0), where: str = "deck node") -> np.ndarray:
    """``S`` (3 x 6) with ``(h, p, alpha) = S q_node`` for one node's global DOFs."""
    d_h, d_p, d_alpha = section_directions(axis, wind, up, where)
    S = np.zeros((3, 6))
    S[0, :3] = d_h
    S[1, :3] = d_p
    S[2, 3:] = d_alpha
    return S


# ---------------------------------------------------------------------------------------------------
# Static force coefficients and turbulence: the wind-tunnel convention mapped to Eq. (1)'s axes
# ---------------------------------------------------------------------------------------------------
#
# Wind-tunnel convention (the IABSE TG3.1 benchmark's): drag C_D positive downwind and referenced to
# the depth D, lift C_L positive **upward** and referenced to B, moment C_M positive nose-up and
# referenced to B^2; slopes per radian of nose-up incidence.  Eq. (1)'s axes: L down, D downwind,
# M nose-up, all referenced to B (L = q B c_L, D = q B c_D, M = q B^2 c_M, q = rho U^2 / 2), so
#
#     c_L = -C_L,   c_D = (D / B) C_D,   c_M = C_M     (and the same for the slopes).
#
# Turbulence: u along the mean wind (downwind, the direction of p), w **upward** (against h).  The
# relative wind on the still deck is (U + u) downwind and w upward, at the angle of attack w / U
# nose-up; linearized, the buffeting forces per unit length in Eq. (1)'s axes are
#
#     [L_b, D_b, M_b]^T = (rho U B / 2) [[2 c_L, c_L' - c_D], [2 c_D, c_D' + c_L], [2 B c_M, B c_M']] [u, w]^T,
#
# the same linearization that gives the quasi-steady derivatives (a heave velocity hdot down is a
# gust w = hdot up, a sway velocity pdot downwind a gust u = -pdot).

#: Signs taking (drag, lift, moment) of the wind-tunnel convention to (D, L, M) of Eq. (1).
WIND_TUNNEL_SIGNS = {"drag": +1.0, "lift": -1.0, "moment": +1.0}


def static_coefficients_eq1(B, D, CD, CL, CM, dCD=0.0, dCL=0.0, dCM=0.0):
    """Wind-tunnel static coefficients as ``(c, dc)``, each ``(c_L, c_D, c_M)`` in Eq. (1)'s axes.

    ``c_L`` lift positive down and ``c_D`` drag downwind, both referenced to ``B``; ``c_M`` moment
    nose-up referenced to ``B^2``; ``dc`` the slopes per radian of (nose-up) alpha.  Rows in the order
    L, D, M of the aerodynamic bases (``flutterlab._generated.section_aero_basis``).
    """
    depth = D / B
    c = np.array([WIND_TUNNEL_SIGNS["lift"] * CL, WIND_TUNNEL_SIGNS["drag"] * depth * CD,
                  WIND_TUNNEL_SIGNS["moment"] * CM])
    dc = np.array([WIND_TUNNEL_SIGNS["lift"] * dCL, WIND_TUNNEL_SIGNS["drag"] * depth * dCD,
                   WIND_TUNNEL_SIGNS["moment"] * dCM])
    return c, dc


def buffeting_force_matrix(B, c, dc) -> np.ndarray:
    """``Bq`` (3, 2): the buffeting forces (L, D, M) of Eq. (1) per ``rho U B / 2`` and unit (u, w).

    ``c``, ``dc`` as returned by :func:`static_coefficients_eq1`; u downwind, w upward.
    """
    cL, cD, cM = c
    dL, dD, dM = dc
    return np.array([[2 * cL, dL - cD], [2 * cD, dD + cL], [2 * B * cM, B * dM]], dtype=float)


def wind_tunnel_for_quasi_steady(B, D, CD, CL, CM, dCD, dCL, dCM):
    """The arguments of ``FlutterDerivatives.quasi_steady`` (drag referenced to B, lift upward, moment
    nose-up, as its closed forms take them) from the wind-tunnel coefficients."""
    depth = D / B
    return dict(C_D=depth * CD, C_L=CL, C_M=CM, dC_D=depth * dCD, dC_L=dCL, dC_M=dCM)
