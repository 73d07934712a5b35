r"""Two-node elastic catenary cable element (Irvine 1981; Jayaraman and Knudson 1981).

The paper models its stays with a two-node catenary element that carries the
cable's self weight and pretension (Vu et al. 2012), valid for small and large
sag.  This module is that element: the exact static solution of an elastic,
perfectly flexible cable hanging between two nodes, and the tangent stiffness
that follows from it.

The catenary in vector form
---------------------------
Let ``s`` be the unstressed arc length from node i (``s = 0``) to node j
(``s = L0``), ``w`` the weight per unit unstressed length, ``g`` the unit
gravity direction, ``EA`` the axial stiffness and ``F`` the force that node j
exerts on the cable.  Equilibrium of the piece ``[s, L0]`` gives the tension
vector ``T(s) = F + w (L0 - s) g``, and Hooke's law the tangent
``dr/ds = T (1/|T| + 1/EA)``.  Split ``F = H n + u_j g`` with ``n`` horizontal
(perpendicular to ``g``, in the plane of the chord) and write
``u_i = u_j + w L0``, ``T_j = sqrt(H^2 + u_j^2)``, ``T_i = sqrt(H^2 + u_i^2)``.
Integrating from i to j gives the compatibility equations of the elastic
catenary (Irvine 1981, ch. 2, here in vector form):

.. math::

    c_n = H\left(\frac{L_0}{EA} + A\right),\qquad
    c_g = \frac{L_0 (u_i + u_j)}{2 EA} + \frac{T_i - T_j}{w},\qquad
    A = \frac{1}{w}\left[\operatorname{asinh}\frac{u_i}{H}
        - \operatorname{asinh}\frac{u_j}{H}\right],

where ``c = x_j - x_i = c_n n + c_g g`` is the chord.

The flexibility ``d c / d F`` is the Hessian of the complementary energy
``C(F) = \int_0^{L_0} (|T| + |T|^2 / 2EA)\,ds``, hence symmetric and positive
definite.  In the basis ``(n, g, b = g x n)``

.. math::

    f_{nn} = \frac{L_0}{EA} + A - D,\quad
    f_{gg} = \frac{L_0}{EA} + D,\quad
    f_{bb} = \frac{L_0}{EA} + A,\quad
    f_{ng} = \frac{H}{w}\left(\frac{1}{T_i} - \frac{1}{T_j}\right),\quad
    D = \frac{1}{w}\left(\frac{u_i}{T_i} - \frac{u_j}{T_j}\right)

(the elastic catenary element's flexibility of Peyrot and Goulois 1979 and
Jayaraman and Knudson 1981, written in the basis of the sag plane; ``f_bb``
is the out-of-plane term).  The 3 x 3 tangent stiffness is
``k = f^{-1}`` and the element stiffness in the global translations of node i
then node j is ``[[k, -k], [-k, k]]``: the chord is all that matters.

Every divided difference above (``A``, ``D``, ``(T_i - T_j)/w``) is evaluated
without cancellation, so the element stays accurate for ``w -> 0`` (a taut bar;
``w = 0`` is allowed) and for a vertical chord (``H = 0``).

Solving for the state
---------------------
Given ``L0``, the end force is the unique minimiser of the strictly convex
``C(F) - F . c``; Newton's method on it (whose gradient is the compatibility
residual) with a backtracking line search converges from any start, and starts
from the values of Peyrot and Goulois (1979) used by Jayaraman and Knudson, or
from the straight-bar estimate for a stretched cable.  A vertical chord has a
closed form (a bar hanging under its weight).  Given a tension instead, ``L0``
is found on the taut branch (the one reached by shortening the cable) by a
safeguarded Newton iteration whose derivative comes from the same flexibility;
a tension the cable cannot have between its nodes raises
:class:`SlackCableError` with the smallest value it can have.

References: H. M. Irvine, *Cable Structures*, MIT Press, 1981; H. B. Jayaraman
and W. C. Knudson, "A curved element for the analysis of cable structures",
*Computers & Structures* 14 (1981); W. T. Peyrot and A. M. Goulois,
"Analysis of cable structures", *Computers & Structures* 10 (1979);
H.-J. Ernst, "Der E-Modul von Seilen unter Berücksichtigung des Durchhanges",
*Der Bauingenieur* 40 (1965) 52-55.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..errors import ModelError
from .checks import positive_number as _positive

__all__ = [
    "CableConvergenceError",
    "CableTensions",
    "CatenaryCable",
    "SlackCableError",
    "catenary_cable_matrices",
    "ernst_modulus",
    "mass_matrix",
]

#: Gravity (m/s^2) that turns a weight per length into a mass per length when no
#: mass per length is given.
STANDARD_GRAVITY = 9.81

_TENSION_LABELS = {
    "mean": "mean tension", "mid": "tension at mid-length", "i": "tension at node i",
    "j": "tension at node j", "upper": "tension at the upper end", "horizontal": "horizontal tension",
}

#: Places where a tension can be prescribed (``at=``): the ends i and j, the
#: upper end, the mid (unstressed) length, the mean of the two end tensions,
#: and the horizontal component H.
TENSION_LOCATIONS = ("mean", "mid", "i", "j", "upper", "horizontal")

# Convergence: a residual below the tolerance, or one that stops decreasing
# (round-off) once below the stagnation bound.  Relative to the stretched length for
# the compatibility equations, to the tension for a prescribed tension.
_GEOMETRY_TOLERANCE = 1e-15
_GEOMETRY_STAGNATION = 1e-11
_TENSION_TOLERANCE = 1e-14
_TENSION_STAGNATION = 1e-8
_MAX_ITERATIONS = 100
_LONGEST = 1000.0  # a prescribed tension is sought for L0 up to this many chords


class SlackCableError(ModelError):
    """A cable that cannot be in tension everywhere (it would fold or go slack)."""


class CableConvergenceError(ModelError):
    """The catenary iteration did not converge (names the element)."""


@dataclass(frozen=True)
class CableTensions:
    """Tension magnitudes (N) of a cable in its equilibrium state."""

    i: float  #: at node i
    j: float  #: at node j
    mid: float  #: at mid unstressed length
    mean: float  #: mean of the two end tensions
    horizontal: float  #: the horizontal component H (constant along the cable)
    upper: float  #: at the upper end (the largest tension of the cable)


# ---------------------------------------------------------------------------
# The catenary in the plane (n, g)
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _State:
    """Catenary quantities for end force ``H n + u_j g`` and length ``L0``."""

    H: float
    u_j: float
    L0: float
    u_i: float
    T_i: float
    T_j: float
    A: float  # (1/w) int du / T  = int ds / T
    D: float  # (1/w) [u/T]_j^i   = int H^2/T^3 ds
    E: float  # (T_i - T_j) / w
    P: float  # (u_i T_i - u_j T_j) / w
    c_n: float
    c_g: float
    f_nn: float
    f_ng: float
    f_gg: float
    f_bb: float

    @property
    def flexibility(self) -> np.ndarray:
        return np.array([[self.f_nn, self.f_ng], [self.f_ng, self.f_gg]])


def _state(H: float, u_j: float, L0: float, w: float, EA: float) -> _State:
    """Projections and flexibility of the elastic catenary, cancellation-free.

    Raises :class:`SlackCableError` (without element id) when the tension
    vanishes somewhere along the cable.
    """
    u_i = u_j + w * L0
    T_i = float(np.hypot(H, u_i))
    T_j = float(np.hypot(H, u_j))
    if T_i == 0.0 or T_j == 0.0:
        raise SlackCableError("the tension vanishes at an end of the cable")
    sum_u = u_i + u_j
    if w == 0.0:
        # weightless: T is constant, the cable is a straight pretensioned bar
        A = L0 / T_j
        D = L0 * H * H / T_j**3
        P = L0 * (H * H + 2.0 * u_j * u_j) / T_j
    elif u_i * u_j > 0.0:
        # u keeps its sign along the cable: rationalised forms, no cancellation
        cross = u_i * T_j + u_j * T_i
        A = float(np.arcsinh(w * L0 * sum_u / cross)) / w
        D = H * H * L0 * sum_u / (T_i * T_j * cross)
        P = L0 * sum_u * (H * H + u_i * u_i + u_j * u_j) / (u_i * T_i + u_j * T_j)
    else:
        # u changes sign (the cable has a lowest point between the nodes):
        # the differences are sums of terms of one sign
        if H == 0.0:
            raise SlackCableError("the tension vanishes inside the cable")
        A = float(np.arcsinh(u_i / abs(H)) - np.arcsinh(u_j / abs(H))) / w  # even in H
        D = (u_i / T_i - u_j / T_j) / w
        P = (u_i * T_i - u_j * T_j) / w
    E = L0 * sum_u / (T_i + T_j)
    axial = L0 / EA
    return _State(
        H=H, u_j=u_j, L0=L0, u_i=u_i, T_i=T_i, T_j=T_j, A=A, D=D, E=E, P=P,
        c_n=H * (axial + A),
        c_g=0.5 * axial * sum_u + E,
        f_nn=axial + A - D,
        f_ng=-H * E / (T_i * T_j),
        f_gg=axial + D,
        f_bb=axial + A,
    )


def _complementary_energy(s: _State, EA: float, l_n: float, l_g: float) -> float:
    """``C(F) - F . c``: convex in (H, u_j); its gradient is ``(c_n - l_n, c_g - l_g)``."""
    integral_T = 0.5 * (s.P + s.H * s.H * s.A)
    integral_T2 = s.L0 * (s.H * s.H + (s.u_i * s.u_i + s.u_i * s.u_j + s.u_j * s.u_j) / 3.0)
    return integral_T + integral_T2 / (2.0 * EA) - s.H * l_n - s.u_j * l_g


def _starting_force(l_n: float, l_g: float, L0: float, w: float, EA: float) -> tuple[float, float]:
    """Starting end force (H, u_j): Peyrot and Goulois (1979), or a stretched bar."""
    chord = float(np.hypot(l_n, l_g))
    if l_n == 0.0:
        lam = 1e6
    elif L0 > chord:
        lam = float(np.sqrt(3.0 * ((L0 * L0 - l_g * l_g) / (l_n * l_n) - 1.0)))
    else:
        lam = 0.2
    H = w * l_n / (2.0 * lam)
    # Peyrot-Goulois vertical force at j, upward: (w/2)(l_up coth(lam) + L0)
    u_j = -0.5 * w * (-l_g / np.tanh(lam) + L0)
    if L0 < chord:
        # a stretched cable: the straight bar's tension plus half the weight at j
        stretch_tension = EA * (chord / L0 - 1.0)
        H_bar = stretch_tension * l_n / chord
        u_bar = stretch_tension * l_g / chord - 0.5 * w * L0
        if np.hypot(H_bar, u_bar) > np.hypot(H, u_j):
            H, u_j = H_bar, u_bar
    return float(H), float(u_j)


def _vertical_state(l_g: float, L0: float, w: float, EA: float) -> _State:
    """Closed form for a vertical chord (H = 0): a hanging elastic bar.

    With u of one sign ``s = sign(l_g)`` along the cable, ``c_g = L0 (u_mean/EA + s)``,
    so ``u_mean = EA (l_g / L0 - s)``; the lower end stays in tension only if
    ``s u_mean > w L0 / 2``.
    """
    sign = 1.0 if l_g > 0.0 else -1.0
    u_mean = EA * (l_g / L0 - sign)
    if sign * u_mean <= 0.5 * w * L0:
        raise SlackCableError(
            "the vertical cable would fold: the tension at its lower end would be "
            f"{sign * u_mean - 0.5 * w * L0:.6g} N (too long, or too heavy for its stretch)")
    return _state(0.0, u_mean - 0.5 * w * L0, L0, w, EA)


def _solve_forces(l_n, l_g, L0, w, EA, start=None, max_iterations=_MAX_ITERATIONS) -> _State:
    """End force for a given unstressed length: damped Newton on the convex energy."""
    chord = float(np.hypot(l_n, l_g))
    if l_n == 0.0:
        return _vertical_state(l_g, L0, w, EA)
    if start is None:
        start = _starting_force(l_n, l_g, L0, w, EA)
    H, u_j = start
    s = _state(H, u_j, L0, w, EA)
    previous = np.inf
    for _ in range(max_iterations):
        residual = np.array([l_n - s.c_n, l_g - s.c_g])
        size = float(np.hypot(*residual))
        # the terms of c are bounded by the stretched length of the cable
        scale = max(chord, L0 * (1.0 + max(s.T_i, s.T_j) / EA))
        if size <= _GEOMETRY_TOLERANCE * scale or (
            size <= _GEOMETRY_STAGNATION * scale and size >= 0.5 * previous
        ):
            return s  # converged, or stalled at the round-off floor
        previous = size
        step = np.linalg.solve(s.flexibility, residual)
        energy = _complementary_energy(s, EA, l_n, l_g)
        slope = -float(step @ residual)
        roundoff = 1e-13 * (abs(s.H * l_n) + abs(s.u_j * l_g) + abs(0.5 * (s.P + s.H * s.H * s.A)))
        t = 1.0
        for _ in range(60):
            try:
                trial = _state(H + t * step[0], u_j + t * step[1], L0, w, EA)
            except SlackCableError:
                trial = None
            if trial is not None and (
                _complementary_energy(trial, EA, l_n, l_g) <= energy + 1e-4 * t * slope + roundoff
            ):
                break
            t *= 0.5
        else:
            raise CableConvergenceError("the line search of the catenary iteration failed")
        H, u_j, s = trial.H, trial.u_j, trial
    raise CableConvergenceError(f"the catenary iteration did not converge in {max_iterations} iterations")


# ---------------------------------------------------------------------------
# Prescribed tension: the unstressed length on the taut branch
# ---------------------------------------------------------------------------


def _tension_and_gradient(s: _State, at: str, w: float, upper_is_i: bool) -> tuple[float, np.ndarray]:
    """Tension measure and its gradient with respect to (H, u_j, L0)."""
    if at == "upper":
        at = "i" if upper_is_i else "j"
    if at == "j":
        return s.T_j, np.array([s.H / s.T_j, s.u_j / s.T_j, 0.0])
    if at == "i":
        return s.T_i, np.array([s.H / s.T_i, s.u_i / s.T_i, w * s.u_i / s.T_i])
    if at == "mean":
        gi = np.array([s.H / s.T_i, s.u_i / s.T_i, w * s.u_i / s.T_i])
        gj = np.array([s.H / s.T_j, s.u_j / s.T_j, 0.0])
        return 0.5 * (s.T_i + s.T_j), 0.5 * (gi + gj)
    if at == "mid":
        u_m = s.u_j + 0.5 * w * s.L0
        T_m = float(np.hypot(s.H, u_m))
        return T_m, np.array([s.H / T_m, u_m / T_m, 0.5 * w * u_m / T_m])
    return abs(s.H), np.array([np.sign(s.H), 0.0, 0.0])  # "horizontal"


def _tension_residual(s, tension, at, w, EA, upper_is_i):
    """``tau(L0) = measure - tension`` and ``d tau / d L0`` along the equilibrium path."""
    value, grad = _tension_and_gradient(s, at, w, upper_is_i)
    # d c / d L0 at fixed F: one more unit of cable at the i end, along T_i
    dc_dL0 = np.array([s.H, s.u_i]) * (1.0 / s.T_i + 1.0 / EA)
    dF_dL0 = -np.linalg.solve(s.flexibility, dc_dL0)
    return value - tension, float(grad[:2] @ dF_dL0 + grad[2])


def _solve_length(l_n, l_g, tension, at, w, EA, max_iterations=_MAX_ITERATIONS) -> _State:
    """Unstressed length (and state) that gives the prescribed tension, taut branch.

    The tension decreases as the cable is lengthened from a stretched state until
    it reaches a minimum (beyond it, deep sag makes the tension grow again).  The
    iteration keeps ``a`` (tension too high, still decreasing) and ``b`` (tension
    too low, or past the minimum) and takes Newton steps from the latest point
    (from ``a`` if that point lies past the minimum), bisecting when a step
    leaves ``(a, b)``.  A bracket that closes with the tension still
    too high means the prescribed tension is below the minimum.
    """
    chord = float(np.hypot(l_n, l_g))
    upper_is_i = l_g > 0.0  # j lies below i
    guess = tension * chord / l_n if at == "horizontal" else tension
    strain = guess / EA
    s = None
    for _ in range(200):  # shorten the cable until its tension is too high
        L0 = chord / (1.0 + strain)
        s = _solve_forces(l_n, l_g, L0, w, EA, max_iterations=max_iterations)
        tau, dtau = _tension_residual(s, tension, at, w, EA, upper_is_i)
        if abs(tau) <= _TENSION_TOLERANCE * tension:
            return s
        if tau > 0.0 and dtau < 0.0:
            break
        strain *= 2.0
    else:
        raise CableConvergenceError("no stretched state with the prescribed tension was found")
    a, state_a, tau_a, dtau_a = L0, s, tau, dtau
    b, b_below = None, False
    for _ in range(max_iterations):
        if b is not None and (b - a) <= 4e-16 * b:
            break
        # Newton from the latest point, unless it lies past the minimum; at most
        # doubling the length while no upper bound is known
        if dtau < 0.0 and abs(tau / dtau) <= 4.5e-16 * s.L0:
            return s  # converged to the resolution of L0
        L0 = (s.L0 - tau / dtau) if dtau < 0.0 else (a - tau_a / dtau_a)
        if b is None:
            if s.L0 >= _LONGEST * chord:
                value, _ = _tension_and_gradient(s, at, w, upper_is_i)
                raise SlackCableError(
                    f"no equilibrium with a {_TENSION_LABELS[at]} of {tension:.6g} N: even an unstressed "
                    f"length of {_LONGEST:g} chords gives {value:.6g} N")
            L0 = min(L0, 2.0 * s.L0, _LONGEST * chord)
        elif not a < L0 < b:
            L0 = 0.5 * (a + b)
        try:
            trial = _solve_forces(l_n, l_g, L0, w, EA, start=(s.H, s.u_j),
                                  max_iterations=max_iterations)
        except SlackCableError:
            b, b_below = L0, False  # too long: the cable folds
            s, tau, dtau = state_a, tau_a, dtau_a
            continue
        s = trial
        previous = tau
        tau, dtau = _tension_residual(s, tension, at, w, EA, upper_is_i)
        if abs(tau) <= _TENSION_TOLERANCE * tension or (
            abs(tau) <= _TENSION_STAGNATION * tension and abs(tau) >= 0.5 * abs(previous)
        ):
            return s
        if tau > 0.0 and dtau < 0.0:
            a, state_a, tau_a, dtau_a = L0, s, tau, dtau
        else:
            b, b_below = L0, tau < 0.0
    if b is not None and (b - a) <= 4e-16 * b:
        if b_below:
            return state_a  # the root, to the last digit of L0 (a very steep tension)
        value, _ = _tension_and_gradient(state_a, at, w, upper_is_i)
        raise SlackCableError(
            f"a {_TENSION_LABELS[at]} of {tension:.6g} N is below the smallest value "
            f"({value:.6g} N) at which this cable hangs in equilibrium between its nodes"
        )
    raise CableConvergenceError(
        f"the unstressed-length iteration did not converge in {max_iterations} iterations"
    )


# ---------------------------------------------------------------------------
# Public element
# ---------------------------------------------------------------------------


def _point(xyz, name: str, where: str) -> np.ndarray:
    try:
        point = np.asarray(xyz, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: {name} must be three numbers, got {_validate.show(xyz)}") from None
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ModelError(f"{where}: {name} must be three finite numbers, got {_validate.show(xyz)}")
    return point


class CatenaryCable:
    """An elastic catenary cable between nodes i and j in its equilibrium state.

    Build it with :meth:`from_unstressed_length` or :meth:`from_tension`.

    Parameters (of both constructors)
    ---------------------------------
    xyz_i, xyz_j : node coordinates (m).
    EA : axial stiffness (N), positive.
    weight_per_length : self weight per unit *unstressed* length ``w`` (N/m),
        non-negative; ``0`` gives a weightless, straight pretensioned bar.
    gravity_direction : direction of the weight (normalised here), default
        ``(0, 0, -1)``.
    mass_per_length : mass per unit unstressed length (kg/m) for :meth:`mass`;
        default ``weight_per_length / STANDARD_GRAVITY``.
    where : the element's name in error messages, e.g. ``"cable 12"``.

    The end forces, tangent stiffness and tensions are computed once, on
    construction.
    """

    def __init__(self, xyz_i, xyz_j, EA, weight_per_length, mass_per_length, state: _State,
                 frame, where):
        self.xyz_i, self.xyz_j = xyz_i, xyz_j
        self.EA = EA
        self.weight_per_length = weight_per_length
        self.mass_per_length = mass_per_length
        self.where = where
        self._state = state
        self._n, self._g, self._b = frame
        self.unstressed_length = state.L0
        k2 = np.linalg.inv(state.flexibility)
        k3 = (
            k2[0, 0] * np.outer(self._n, self._n)
            + k2[0, 1] * (np.outer(self._n, self._g) + np.outer(self._g, self._n))
            + k2[1, 1] * np.outer(self._g, self._g)
            + np.outer(self._b, self._b) / state.f_bb
        )
        self._k3 = 0.5 * (k3 + k3.T)

    # -- construction -------------------------------------------------------

    @staticmethod
    def _prepare(xyz_i, xyz_j, EA, weight_per_length, mass_per_length, gravity_direction, where):
        where = str(where)
        xyz_i = _point(xyz_i, "xyz_i", where)
        xyz_j = _point(xyz_j, "xyz_j", where)
        EA = _positive(EA, "EA", where)
        w = _positive(weight_per_length, "weight_per_length", where, allow_zero=True)
        if mass_per_length is None:
            m = w / STANDARD_GRAVITY
        else:
            m = _positive(mass_per_length, "mass_per_length", where, allow_zero=True)
        g = _point(gravity_direction, "gravity_direction", where)
        g_norm = float(np.linalg.norm(g))
        if g_norm == 0.0:
            raise ModelError(f"{where}: gravity_direction must not be the zero vector")
        g = g / g_norm
        chord = xyz_j - xyz_i
        chord_length = float(np.linalg.norm(chord))
        if chord_length <= 1e-12 * max(1.0, float(np.abs(xyz_i).max()), float(np.abs(xyz_j).max())):
            raise ModelError(f"{where}: the cable has zero length (nodes i and j coincide at {xyz_i})")
        l_g = float(chord @ g)
        horizontal = chord - l_g * g
        l_n = float(np.linalg.norm(horizontal))
        if l_n <= 1e-12 * chord_length:
            l_n = 0.0
            # vertical chord: any horizontal n will do (H = 0)
            trial = np.eye(3)[int(np.argmin(np.abs(g)))]
            horizontal = trial - (trial @ g) * g
            n = horizontal / np.linalg.norm(horizontal)
        else:
            n = horizontal / l_n
        frame = (n, g, np.cross(g, n))
        return xyz_i, xyz_j, EA, w, m, frame, l_n, l_g, where

    @classmethod
    def from_unstressed_length(cls, xyz_i, xyz_j, EA, weight_per_length, unstressed_length,
                               gravity_direction=(0.0, 0.0, -1.0), where="cable",
                               mass_per_length=None, max_iterations=_MAX_ITERATIONS) -> "CatenaryCable":
        """The cable of unstressed length ``unstressed_length`` (m) hung between the nodes."""
        xyz_i, xyz_j, EA, w, m, frame, l_n, l_g, where = cls._prepare(
            xyz_i, xyz_j, EA, weight_per_length, mass_per_length, gravity_direction, where)
        L0 = _positive(unstressed_length, "unstressed_length", where)
        chord = float(np.hypot(l_n, l_g))
        if w == 0.0 and L0 >= chord:
            raise SlackCableError(
                f"{where}: a weightless cable with unstressed length {L0:.6g} m >= chord "
                f"{chord:.6g} m is slack")
        try:
            state = _solve_forces(l_n, l_g, L0, w, EA, max_iterations=max_iterations)
        except ModelError as error:
            raise type(error)(f"{where}: {error} (unstressed length {L0:.6g} m, chord {chord:.6g} m)") from None
        return cls(xyz_i, xyz_j, EA, w, m, state, frame, where)

    @classmethod
    def from_tension(cls, xyz_i, xyz_j, EA, weight_per_length, tension, at="mean",
                     gravity_direction=(0.0, 0.0, -1.0), where="cable",
                     mass_per_length=None, max_iterations=_MAX_ITERATIONS) -> "CatenaryCable":
        """The cable whose tension (N) at ``at`` equals ``tension``.

        ``at`` is one of ``"mean"`` (mean of the two end tensions), ``"mid"``
        (at mid unstressed length), ``"i"``, ``"j"``, ``"upper"`` (the upper
        end) or ``"horizontal"`` (the horizontal component H).  The unstressed
        length is found on the taut branch; a tension too low for the cable to
        hang between its nodes raises :class:`SlackCableError`.
        """
        xyz_i, xyz_j, EA, w, m, frame, l_n, l_g, where = cls._prepare(
            xyz_i, xyz_j, EA, weight_per_length, mass_per_length, gravity_direction, where)
        T = _positive(tension, "tension", where)
        if at not in TENSION_LOCATIONS:
            raise ModelError(f"{where}: at={at!r} is not one of {', '.join(TENSION_LOCATIONS)}")
        if at == "horizontal" and l_n == 0.0:
            raise ModelError(f"{where}: a vertical cable has no horizontal tension to prescribe")
        try:
            state = _solve_length(l_n, l_g, T, at, w, EA, max_iterations=max_iterations)
        except ModelError as error:
            raise type(error)(f"{where}: {error}") from None
        return cls(xyz_i, xyz_j, EA, w, m, state, frame, where)

    # -- results ------------------------------------------------------------

    @property
    def gravity_direction(self) -> np.ndarray:
        return self._g.copy()

    @property
    def end_force_j(self) -> np.ndarray:
        """Force (N) that node j exerts on the cable, ``F = H n + u_j g``."""
        return self._state.H * self._n + self._state.u_j * self._g

    @property
    def end_force_i(self) -> np.ndarray:
        """Force (N) that node i exerts on the cable, ``-(F + w L0 g)``."""
        return -(self.end_force_j + self.weight_per_length * self.unstressed_length * self._g)

    def forces_on_nodes(self) -> np.ndarray:
        """(6,) forces (N) the cable exerts on node i then node j (its dead load on them)."""
        return -np.concatenate([self.end_force_i, self.end_force_j])

    def flexibility(self) -> np.ndarray:
        """(3, 3) ``d(x_j - x_i) / dF``: chord change per change of the end force at j."""
        s = self._state
        n, g, b = self._n, self._g, self._b
        return (
            s.f_nn * np.outer(n, n) + s.f_ng * (np.outer(n, g) + np.outer(g, n))
            + s.f_gg * np.outer(g, g) + s.f_bb * np.outer(b, b)
        )

    def tangent_stiffness(self) -> np.ndarray:
        """(3, 3) ``k = dF / d(x_j - x_i)``, the inverse of :meth:`flexibility`."""
        return self._k3.copy()

    def stiffness(self) -> np.ndarray:
        """(6, 6) symmetric global tangent stiffness, translations of node i then node j.

        ``[[k, -k], [-k, k]]``: the change of the forces the nodes exert on the
        cable per change of the node coordinates at fixed unstressed length.
        """
        k = self._k3
        return np.block([[k, -k], [-k, k]])

    def mass(self, kind: str = "lumped") -> np.ndarray:
        """(6, 6) translational mass of ``mass_per_length * L0``; see :func:`mass_matrix`."""
        return mass_matrix(self.mass_per_length, self.unstressed_length, kind, self.where)

    def tensions(self) -> CableTensions:
        """Tension magnitudes at the ends, mid-length, mean, horizontal and upper end."""
        s = self._state
        w = self.weight_per_length
        T_mid = float(np.hypot(s.H, s.u_j + 0.5 * w * s.L0))
        upper = s.T_i if (self.xyz_j - self.xyz_i) @ self._g > 0.0 else s.T_j
        return CableTensions(i=s.T_i, j=s.T_j, mid=T_mid, mean=0.5 * (s.T_i + s.T_j),
                             horizontal=abs(float(s.H)), upper=upper)

    def position(self, s) -> np.ndarray:
        """(..., 3) coordinates of the points at unstressed arc length ``s`` from node i."""
        st = self._state
        w = self.weight_per_length
        s = np.asarray(s, dtype=float)
        out = np.empty(s.shape + (3,))
        for index, s_k in np.ndenumerate(s):
            if s_k <= 0.0:
                out[index] = self.xyz_i
                continue
            # the piece [0, s_k] is itself a catenary whose end force is T(s_k)
            piece = _state(st.H, st.u_j + w * (st.L0 - s_k), s_k, w, self.EA)
            out[index] = self.xyz_i + piece.c_n * self._n + piece.c_g * self._g
        return out

    def sag(self) -> float:
        """Largest distance (m) from the chord to the cable, perpendicular to the chord.

        It is reached where the cable runs parallel to the chord; ``0`` for a
        vertical chord or a weightless cable.  For small sag it tends to the
        parabola's ``w l_h^2 / (8 H)`` (``l_h`` the horizontal span, ``H`` the
        horizontal tension); measured vertically it would be ``L / l_h`` times
        larger (``L`` the chord length).
        """
        st = self._state
        chord = self.xyz_j - self.xyz_i
        l_g, l_n = float(chord @ self._g), float(chord @ self._n)
        w = self.weight_per_length
        if l_n == 0.0 or w == 0.0 or st.H == 0.0:
            return 0.0
        u_parallel = st.H * l_g / l_n  # where the tangent is parallel to the chord
        s_star = st.L0 - (u_parallel - st.u_j) / w
        if not 0.0 < s_star < st.L0:
            return 0.0
        offset = self.position(s_star) - self.xyz_i
        e = chord / np.linalg.norm(chord)
        return float(np.linalg.norm(offset - (offset @ e) * e))

    def __repr__(self) -> str:
        t = self.tensions()
        return (f"CatenaryCable({self.where!r}, L0={self.unstressed_length:.6g} m, "
                f"T_mean={t.mean:.6g} N, H={t.horizontal:.6g} N)")


def mass_matrix(mass_per_length, length, kind="lumped", where="cable") -> np.ndarray:
    """(6, 6) translational mass of a cable of ``mass_per_length * length``.

    ``"lumped"`` (the default) puts half the cable's mass at each node in the
    three translations: the usual choice when a whole stay is one element, it
    keeps the total mass exact and couples nothing.  ``"consistent"`` is the
    straight bar's ``(m L / 6) [[2 I, I], [I, 2 I]]``.
    """
    m = _positive(mass_per_length, "mass_per_length", where, allow_zero=True)
    total = m * length
    eye = np.eye(3)
    if kind == "lumped":
        return 0.5 * total * np.eye(6)
    if kind == "consistent":
        return (total / 6.0) * np.block([[2 * eye, eye], [eye, 2 * eye]])
    raise ModelError(f"{where}: mass kind {kind!r} is not 'lumped' or 'consistent'")


def catenary_cable_matrices(xyz_i, xyz_j, EA, mass_per_length, tension, gravity=9.81,
                            where="cable", *, at="mean", mass="lumped",
                            gravity_direction=(0.0, 0.0, -1.0)):
    """Stiffness and mass of a stay in its dead-load state: ``(K6, M6)``.

    Parameters
    ----------
    xyz_i, xyz_j : node coordinates (m) in the dead-load state.
    EA : axial stiffness (N).
    mass_per_length : mass per unit unstressed length (kg/m); the weight per
        length is ``mass_per_length * gravity`` (N/m) acting along
        ``gravity_direction``.
    tension : dead-load tension (N) at ``at``; the default ``"mean"`` (mean of
        the two end tensions) is the single cable force cable-stayed-bridge
        papers usually give.  See :meth:`CatenaryCable.from_tension` for the
        other choices.
    gravity : acceleration of gravity (m/s^2); ``0`` makes the cable a
        weightless pretensioned bar.
    where : element name for error messages.
    mass : ``"lumped"`` or ``"consistent"`` (see :func:`mass_matrix`).

    Returns
    -------
    K6 : (6, 6) tangent stiffness (N/m) in the translations
        ``[ux_i, uy_i, uz_i, ux_j, uy_j, uz_j]``, symmetric, with the three
        rigid translations as null space.
    M6 : (6, 6) translational mass (kg), total ``mass_per_length * L0``.
    """
    where = str(where)
    m = _positive(mass_per_length, "mass_per_length", where, allow_zero=True)
    g = _positive(gravity, "gravity", where, allow_zero=True)
    cable = CatenaryCable.from_tension(xyz_i, xyz_j, EA, m * g, tension, at=at,
                                       gravity_direction=gravity_direction, where=where,
                                       mass_per_length=m)
    return cable.stiffness(), cable.mass(mass)


def ernst_modulus(E, gamma, horizontal_span, stress):
    """Ernst's equivalent modulus of a sagging stay (Ernst 1965).

    ``E_eq = E / (1 + (gamma l_h)^2 E / (12 sigma^3))`` with ``gamma`` the
    weight per unit volume of the cable (N/m^3), ``l_h`` its horizontal span (m)
    and ``sigma`` its stress (Pa).  Derived for a parabolic, shallow profile:
    the chord stiffness of the stay is ``E_eq A / L``.
    """
    E = _positive(E, "E", "ernst_modulus")
    gamma = _positive(gamma, "gamma", "ernst_modulus", allow_zero=True)
    l_h = _positive(horizontal_span, "horizontal_span", "ernst_modulus", allow_zero=True)
    sigma = _positive(stress, "stress", "ernst_modulus")
    return E / (1.0 + (gamma * l_h) ** 2 * E / (12.0 * sigma**3))
