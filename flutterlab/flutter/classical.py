r"""Classical estimates of the flutter speed, for the comparison of the paper's Table 3.

All take the deck width ``B`` (m), the mass ``m`` (kg/m) and mass moment of inertia
``I_m`` (kg m^2/m) per unit length, the circular frequencies (rad/s) of the
fundamental vertical (``omega_h``) and torsional (``omega_alpha``) modes and the air
density ``rho`` (kg/m^3), and return the flutter speed in m/s.

With the frequency ratio :math:`\gamma = \omega_h/\omega_\alpha`, the inertia parameter
:math:`\nu = 8 I_m / (m B^2) = 8 r^2/B^2` and the mass parameter
:math:`\mu = \pi\rho B^2/(2m)`:

* Selberg (1961; Selberg and Hjorth-Hansen, IABSE Paper no. 20, 1961), as given by
  Dyrbye and Hansen, *Wind Loads on Structures* (1997), Eq. 8.55:
  :math:`U_f = 0.44\,B\,\omega_\alpha\sqrt{(1-\gamma^2)\sqrt{\nu}/\mu}`.
* Rocard (1963, *Instabilité des ponts suspendus dans le vent*, NPL paper 10), in the
  form of the same references:
  :math:`U_f = 0.443\,B\,\omega_\alpha\sqrt{\frac{1-\gamma^2}{\mu}\,\frac{2\nu}{1+\nu}}`.
* van der Put (1976, *Rigidity of structures against aerodynamic forces*, IABSE 36):
  :math:`U_f = \omega_h b\left[1 + (\epsilon - 0.5)\sqrt{0.72\,\mu_p\, r/b}\right]`
  with :math:`\epsilon = \omega_\alpha/\omega_h`, :math:`b = B/2`,
  :math:`\mu_p = m/(\pi\rho b^2)` and :math:`r = \sqrt{I_m/m}`; an approximation of
  Kloppel and Thiele's diagrams.
* Kloppel and Thiele (1967, *Modellversuche im Windkanal zur Bemessung von Brücken
  gegen die Gefahr winderregter Schwingungen*, Der Stahlbau 36; ECCS 1987): the exact
  flutter speed of the two-degree-of-freedom flat plate in Theodorsen's potential flow,
  elastic axis and mass centre at mid-chord, no structural damping, which their
  diagrams tabulate.  Computed here by the classical *k-method* on Theodorsen's lift
  and moment (Theodorsen 1935; Bisplinghoff, Ashley and Halfman, *Aeroelasticity*,
  1955, Eq. 5-311), independently of the paper's state-space method.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..conventions import DERIVATIVE_NAMES
from ..defaults import AIR_DENSITY
from ..derivatives.closed_forms import theodorsen_function
from .. import _validate
from ..errors import AnalysisInputError


def _check_positive(**values):
    for name, value in values.items():
        if _validate.number(value, name, "classical", AnalysisInputError) <= 0:
            raise AnalysisInputError(f"{name} must be a positive number, got {_validate.show(value)}")


def _section_parameters(B, m, I_m, omega_h, omega_alpha, rho):
    _check_positive(B=B, m=m, I_m=I_m, omega_h=omega_h, omega_alpha=omega_alpha, rho=rho)
    if omega_h >= omega_alpha:
        raise AnalysisInputError(
            f"the classical formulas need omega_h < omega_alpha (got {omega_h} >= {omega_alpha})"
        )
    gamma = omega_h / omega_alpha
    nu = 8.0 * I_m / (m * B**2)
    mu = np.pi * rho * B**2 / (2.0 * m)
    return gamma, nu, mu


def selberg(B, m, I_m, omega_h, omega_alpha, rho=AIR_DENSITY):
    """Selberg's flutter speed (m/s); see the module docstring for the formula."""
    gamma, nu, mu = _section_parameters(B, m, I_m, omega_h, omega_alpha, rho)
    return 0.44 * B * omega_alpha * np.sqrt((1 - gamma**2) * np.sqrt(nu) / mu)


def rocard(B, m, I_m, omega_h, omega_alpha, rho=AIR_DENSITY):
    """Rocard's flutter speed (m/s); see the module docstring for the formula."""
    gamma, nu, mu = _section_parameters(B, m, I_m, omega_h, omega_alpha, rho)
    return 0.443 * B * omega_alpha * np.sqrt((1 - gamma**2) / mu * 2 * nu / (1 + nu))


def van_der_put(B, m, I_m, omega_h, omega_alpha, rho=AIR_DENSITY):
    """Van der Put's flutter speed (m/s); see the module docstring for the formula."""
    _section_parameters(B, m, I_m, omega_h, omega_alpha, rho)
    b = B / 2
    mass_ratio = m / (np.pi * rho * b**2)
    radius_of_gyration = np.sqrt(I_m / m)
    epsilon = omega_alpha / omega_h
    return omega_h * b * (1 + (epsilon - 0.5) * np.sqrt(0.72 * mass_ratio * radius_of_gyration / b))


def theodorsen_section_forces(k, b, rho):
    r"""Theodorsen's flat-plate forces per unit span, ``[-L, M] = omega^2 A [h, alpha]``.

    Elastic axis at mid-chord (a = 0); h positive down, alpha nose-up, lift L
    positive up (so ``-L`` is the downward force), moment M nose-up; harmonic motion
    at reduced frequency ``k = b omega / U``:

    .. math::
        L = \pi\rho b^2(\ddot h + U\dot\alpha) + 2\pi\rho U b C(k)\,(\dot h + U\alpha + \tfrac b2\dot\alpha),\\
        M = -\pi\rho b^2\left(\tfrac{Ub}{2}\dot\alpha + \tfrac{b^2}{8}\ddot\alpha\right)
            + \pi\rho U b^2 C(k)\,(\dot h + U\alpha + \tfrac b2\dot\alpha).
    """
    c = complex(theodorsen_function(k))
    s = 1j  # d/dt at omega = 1, so U = b / k
    U = b / k
    lift_h = np.pi * rho * b**2 * s**2 + 2 * np.pi * rho * U * b * c * s
    lift_alpha = np.pi * rho * b**2 * U * s + 2 * np.pi * rho * U * b * c * (U + b / 2 * s)
    moment_h = np.pi * rho * U * b**2 * c * s
    moment_alpha = (-np.pi * rho * b**2 * (U * b / 2 * s + b**2 / 8 * s**2)
                    + np.pi * rho * U * b**2 * c * (U + b / 2 * s))
    return np.array([[-lift_h, -lift_alpha], [moment_h, moment_alpha]])


def scanlan_section_forces(K, B, rho, derivatives, coupling=1.0):
    r"""Eq. (1) restricted to h and alpha: ``[L, M] = omega^2 A [h, alpha]`` per unit span.

    Simiu and Scanlan (1996, *Wind Effects on Structures*, section 12.5): with
    :math:`\dot h = i\omega h` and :math:`U = B\omega/K`,

    .. math::
        L = \tfrac12\rho B^2\omega^2\left[(H_4^* + iH_1^*)h + B(H_3^* + iH_2^*)\alpha\right],\quad
        M = \tfrac12\rho B^3\omega^2\left[(A_4^* + iA_1^*)h + B(A_3^* + iA_2^*)\alpha\right],

    h and L down, alpha and M nose-up.  ``coupling`` multiplies the cross terms:
    for two modes of unit norm it is :math:`\int\phi_h\phi_\alpha\,dx` over the deck
    (1 for a section model).
    """
    fd = dict(zip(DERIVATIVE_NAMES, np.asarray(derivatives.evaluate(np.asarray(K, dtype=float)))))
    half = 0.5 * rho
    return np.array([
        [half * B**2 * (fd["H4"] + 1j * fd["H1"]), coupling * half * B**3 * (fd["H3"] + 1j * fd["H2"])],
        [coupling * half * B**3 * (fd["A4"] + 1j * fd["A1"]), half * B**4 * (fd["A3"] + 1j * fd["A2"])],
    ])


def _k_method(forces, reduced_frequencies, m, I_m, omega_h, omega_alpha, speed):
    """Lowest flutter state of ``K_s x = omega^2 (M_s + A(k)) x`` over a grid of k.

    ``forces(k)`` gives A with the aerodynamic forces ``omega^2 A x`` on the right-hand
    side of the equations of motion ``-omega^2 M_s x + K_s x = omega^2 A x``; flutter is where a root ``omega^2`` becomes real
    (its artificial damping ``Im/Re`` changes sign).  ``speed(omega, k)`` converts to U.
    Returns ``(U_f, omega_f, k_f)`` or None.
    """
    mass = np.diag([m, I_m])
    stiffness = np.diag([m * omega_h**2, I_m * omega_alpha**2])

    def roots(k):
        values = np.linalg.eigvals(np.linalg.solve(mass + forces(k), stiffness))
        return values[np.argsort(values.real)]

    def artificial_damping(k, branch):
        root = roots(k)[branch]
        return root.imag / root.real

    best = None
    for branch in range(2):
        g = np.array([artificial_damping(k, branch) for k in reduced_frequencies])
        for j in np.flatnonzero(np.sign(g[:-1]) != np.sign(g[1:])):
            k_f = brentq(artificial_damping, reduced_frequencies[j], reduced_frequencies[j + 1],
                         args=(branch,), xtol=1e-12)
            if roots(k_f)[branch].real <= 0:
                continue  # Im/Re changed sign through Re = 0 (divergence), not through Im = 0
            omega_f = np.sqrt(roots(k_f)[branch].real)
            U_f = speed(omega_f, k_f)
            if best is None or U_f < best[0]:
                best = (U_f, omega_f, k_f)
    return best


def kloppel_thiele(B, m, I_m, omega_h, omega_alpha, rho=AIR_DENSITY, k_range=(0.02, 3.0), n_k=300):
    """Exact two-degree-of-freedom flat-plate flutter speed (m/s), Kloppel and Thiele.

    The k-method on Theodorsen's forces (:func:`theodorsen_section_forces`): at each
    reduced frequency ``k = b omega / U`` the flutter equation gives complex
    ``omega^2``; flutter is where the torsional root becomes real, found on
    ``k_range`` and refined with Brent's method.  Returns ``(U_f, omega_f, k_f)``,
    or ``None`` when no root becomes real in ``k_range``.
    """
    _section_parameters(B, m, I_m, omega_h, omega_alpha, rho)
    k_range = _validate.range_pair(k_range, "k_range", "kloppel_thiele", AnalysisInputError)
    b = B / 2
    # theodorsen_section_forces gives [-L_up, M] = omega^2 A x: the downward force and the moment
    return _k_method(lambda k: theodorsen_section_forces(k, b, rho), np.geomspace(*k_range, n_k),
                     m, I_m, omega_h, omega_alpha, speed=lambda omega, k: omega * b / k)


def scanlan_two_mode(B, m, I_m, omega_h, omega_alpha, derivatives, rho=AIR_DENSITY, coupling=1.0,
                     K_range=None, n_K=300):
    """Two-mode flutter with Scanlan's flutter derivatives (Simiu and Scanlan 1996), k-method.

    The classical bimodal determinant of Eq. (1) restricted to h and alpha
    (:func:`scanlan_section_forces`), solved at real frequency for each
    ``K = B omega / U``.  With Theodorsen's derivatives and ``coupling=1`` it is the
    flat plate of :func:`kloppel_thiele`.  Returns ``(U_f, omega_f, K_f)`` or None.
    """
    _section_parameters(B, m, I_m, omega_h, omega_alpha, rho)
    if not callable(getattr(derivatives, "evaluate", None)):
        raise AnalysisInputError(f"scanlan_two_mode: derivatives must be a FlutterDerivatives, got "
                                 f"{type(derivatives).__name__}")
    coupling = _validate.number(coupling, "coupling", "scanlan_two_mode", AnalysisInputError)
    if abs(coupling) > 1:  # Cauchy-Schwarz: the overlap of two unit-norm modes is at most 1
        raise AnalysisInputError(f"scanlan_two_mode: coupling = {coupling:g}; the overlap of two unit-norm "
                                 f"mode shapes is between -1 and 1")
    if K_range is not None:
        K_range = _validate.range_pair(K_range, "K_range", "scanlan_two_mode", AnalysisInputError)
    low, high = K_range if K_range is not None else (max(derivatives.K_range[0], 0.04),
                                                    min(derivatives.K_range[1], 6.0))
    return _k_method(lambda K: scanlan_section_forces(K, B, rho, derivatives, coupling),
                     np.geomspace(low, high, n_K), m, I_m, omega_h, omega_alpha,
                     speed=lambda omega, K: B * omega / K)
