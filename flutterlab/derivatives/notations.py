r"""Other notations for the same self-excited forces, and their conversion to Eq. (1).

Starossek's complex coefficients (Starossek 1998, "Complex notation in flutter analysis")
-----------------------------------------------------------------------------------------
With motions ``~ exp(i omega t)`` and ``b = B/2``, the paper's Eq. (2) (Starossek's
notation extended to the lateral motion, as the paper does following Starossek 1998
and Ding et al. 2002) reads

.. math::

    L &= \omega^2\pi\rho b^2 (c_{hh} h + c_{hp} p + b\, c_{h\alpha}\alpha), \\
    D &= \omega^2\pi\rho b^2 (c_{ph} h + c_{pp} p + b\, c_{p\alpha}\alpha), \\
    M &= \omega^2\pi\rho b^2 (b\, c_{\alpha h} h + b\, c_{\alpha p} p + b^2 c_{\alpha\alpha}\alpha),

same signs as Eq. (1).  So ``c_rs`` is the paper's ``C_rs`` with r, s in (h, p, alpha)
for (L, D, M) x (h, p, alpha), and Eq. (3) gives them from the 18 derivatives:
``c_hh = (2/pi)(H4 + i H1)``, ``c_ha = (4/pi)(H3 + i H2)``, ``c_ah = (4/pi)(A4 + i A1)``,
``c_aa = (8/pi)(A3 + i A2)`` and likewise for the lateral ones.  The factor ``b`` on
``c_ap`` follows from Eq. (1c) and Eq. (3c) (the paper's Eq. 2c omits it).

Zasso's notation (Politecnico di Milano; Zasso 1996, J. Wind Eng. Ind. Aerodyn. 60)
----------------------------------------------------------------------------------
Zasso writes the derivatives without the powers of K, so that their quasi-steady
limits are the static coefficients themselves, in axes with the vertical
displacement ``z`` and the lift ``F_z`` positive **up** (``z = -h``, ``F_z = -L``),
``y = p`` and ``F_y = D`` downwind, ``theta = alpha`` and ``M`` nose-up:

.. math::

    F_z &= qB\,[-h_1^*\dot z/U - h_2^* B\dot\theta/U + h_3^*\theta - h_4^* z/B
              - h_5^*\dot y/U - h_6^* y/B], \\
    F_y &= qB\,[-p_1^*\dot y/U - p_2^* B\dot\theta/U + p_3^*\theta - p_4^* y/B
              - p_5^*\dot z/U - p_6^* z/B], \\
    M &= qB^2[-a_1^*\dot z/U - a_2^* B\dot\theta/U + a_3^*\theta - a_4^* z/B
              - a_5^*\dot y/U - a_6^* y/B],

``K = omega B / U`` as here.  Matching term by term with Eq. (1)::

    K H1 = -h1   K H2 = h2    K^2 H3 = -h3   K^2 H4 = -h4   K H5 = h5    K^2 H6 = h6
    K P1 = -p1   K P2 = -p2   K^2 P3 = p3    K^2 P4 = -p4   K P5 = p5    K^2 P6 = p6
    K A1 = a1    K A2 = -a2   K^2 A3 = a3    K^2 A4 = a4    K A5 = -a5   K^2 A6 = -a6

so that quasi-steady theory (:mod:`flutterlab._closed_forms`) gives ``h1* = C_L' + C_D``,
``h3* = C_L'``, ``h5* = 2 C_L``, ``p1* = 2 C_D``, ``p3* = C_D'``, ``p5* = C_D' - C_L``,
``a1* = a3* = C_M'``, ``a5* = 2 C_M``: constants, with the static coefficients' signs.
This is the property Zasso's notation is built for, and the check we could make:
the velocity terms scale with K and the displacement terms with K^2, as the IABSE
BB3 table (converted from this notation) shows -- its quasi-steady columns are
``const / K`` and ``const / K^2`` in Scanlan's form.  The signs of the
displacement terms (h4*, p4*, a4*, ...) follow the pattern above and could not be
checked against Zasso's paper here.
"""

from __future__ import annotations

import numpy as np

from .table import ABSCISSAE, Series
from ..conventions import DERIVATIVE_NAMES
from ..errors import DerivativeDataError

#: Zasso's names, in the order of DERIVATIVE_NAMES.
ZASSO_NAMES: tuple[str, ...] = tuple(name.lower() for name in DERIVATIVE_NAMES)

#: Scanlan = sign * Zasso / K**power, per derivative (see the module docstring).
_ZASSO_SIGN = np.array([-1, 1, -1, -1, 1, 1,  -1, -1, 1, -1, 1, 1,  1, -1, 1, 1, -1, -1], dtype=float)
_ZASSO_POWER = np.array([1, 1, 2, 2, 1, 2] * 3)

# (row, column, factor, real part, imaginary part) of Eq. (3); rows L, D, M; columns h, p, alpha.
_EQ3 = (
    (0, 0, 2, "H4", "H1"), (0, 1, 2, "H6", "H5"), (0, 2, 4, "H3", "H2"),
    (1, 0, 2, "P6", "P5"), (1, 1, 2, "P4", "P1"), (1, 2, 4, "P3", "P2"),
    (2, 0, 4, "A4", "A1"), (2, 1, 4, "A6", "A5"), (2, 2, 8, "A3", "A2"),
)
_INDEX = {name: i for i, name in enumerate(DERIVATIVE_NAMES)}


def zasso_from_scanlan(K, values) -> np.ndarray:
    """Zasso's h*, p*, a* (..., 18) from Eq. (1) derivatives (..., 18) at K (...)."""
    K = np.asarray(K, dtype=float)[..., None]
    return np.asarray(values) * K**_ZASSO_POWER / _ZASSO_SIGN


def scanlan_from_zasso(K, values) -> np.ndarray:
    """Eq. (1) derivatives (..., 18) from Zasso's h*, p*, a* (..., 18) at K (...)."""
    K = np.asarray(K, dtype=float)[..., None]
    return _ZASSO_SIGN * np.asarray(values) / K**_ZASSO_POWER


def scanlan_header(source, header_label, cells) -> list:
    """A Zasso-notation header (h1..a6 and an abscissa) renamed to Scanlan's names."""
    renamed = []
    for position, cell in enumerate(cells, start=1):
        name = cell.strip()
        if name in ABSCISSAE:
            renamed.append(name)
        elif name in ZASSO_NAMES:
            renamed.append(name.upper())
        else:
            hint = " (Zasso's notation is lowercase: h1..h6, p1..p6, a1..a6)" if name.lower() in ZASSO_NAMES else ""
            raise DerivativeDataError(f"{source}, {header_label}, column {position}: unknown column '{name}'{hint}")
    return renamed


def series_from_zasso(series: Series) -> Series:
    """A measured series converted from Zasso's notation (``series.name`` already Scanlan's)."""
    i = _INDEX[series.name]
    K = 2 * np.pi / series.ured
    return Series(series.name, series.ured, _ZASSO_SIGN[i] * series.values / K ** _ZASSO_POWER[i])


def starossek_from_scanlan(values) -> np.ndarray:
    """The complex c_rs = C_rs of Eq. (3), (..., 3, 3), from the 18 derivatives (..., 18)."""
    values = np.asarray(values, dtype=float)
    out = np.zeros(values.shape[:-1] + (3, 3), dtype=complex)
    for row, col, factor, re, im in _EQ3:
        out[..., row, col] = (factor / np.pi) * (values[..., _INDEX[re]] + 1j * values[..., _INDEX[im]])
    return out


def scanlan_from_starossek(c) -> np.ndarray:
    """The 18 derivatives (..., 18) from c_rs (..., 3, 3), or (..., 2, 2) for (h, alpha) only."""
    c = np.asarray(c, dtype=complex)
    if c.shape[-2:] == (2, 2):
        full = np.zeros(c.shape[:-2] + (3, 3), dtype=complex)
        full[..., 0::2, 0::2] = c
        c = full
    elif c.shape[-2:] != (3, 3):
        raise DerivativeDataError(f"Starossek coefficients must be (..., 3, 3) or (..., 2, 2); got shape {c.shape}")
    if not np.all(np.isfinite(c)):
        raise DerivativeDataError("Starossek coefficients contain nan or inf")
    out = np.zeros(c.shape[:-2] + (18,))
    for row, col, factor, re, im in _EQ3:
        scaled = c[..., row, col] * (np.pi / factor)
        out[..., _INDEX[re]] = scaled.real
        out[..., _INDEX[im]] = scaled.imag
    return out
