r"""Aerodynamic admittance: a function of the reduced frequency ``f_hat = f B / U``.

flutterlab applies the admittance to the **amplitude** of every buffeting force component,
``F_b(f) = (rho U B / 2) chi(f_hat) Bq [u, w]``, so that the load PSD is multiplied by
``|chi(f_hat)|^2`` (tests/test_wind_inputs.py checks it on the load spectrum).  This is how the
IABSE TG3.1 benchmark states its Davenport function ("on every force component").

* ``"unity"``: ``chi = 1`` (quasi-steady buffeting);
* ``"davenport"``: ``chi = 2 (7 f_hat - 1 + exp(-7 f_hat)) / (7 f_hat)^2`` (-> 1 as f_hat -> 0);
* ``"sears"``: the modulus of Sears' function of the thin airfoil, ``k = pi f_hat`` (half-chord
  reduced frequency), ``S(k) = [J0(k) - i J1(k)] C(k) + i J1(k)`` with Theodorsen's ``C(k)``;
* a callable of ``f_hat`` (numpy array in, array of the same shape out; real or complex).
"""

from __future__ import annotations

import numpy as np
from scipy.special import hankel2, jv

from ..errors import WindDataError

ADMITTANCES = ("unity", "davenport", "sears")


def unity(f_hat):
    return np.ones_like(np.asarray(f_hat, dtype=float))


def davenport(f_hat):
    x = 7.0 * np.asarray(f_hat, dtype=float)
    small = x < 1e-4
    safe = np.where(small, 1.0, x)
    value = 2 * (safe - 1 + np.exp(-safe)) / safe**2
    return np.where(small, 1 - x / 3 + x**2 / 12, value)  # the series where the formula cancels


def sears(f_hat):
    k = np.pi * np.asarray(f_hat, dtype=float)
    small = k < 1e-8
    k = np.where(small, 1e-8, k)
    h1, h0 = hankel2(1, k), hankel2(0, k)
    C = h1 / (h1 + 1j * h0)
    S = (jv(0, k) - 1j * jv(1, k)) * C + 1j * jv(1, k)
    return np.where(small, 1.0, np.abs(S))


_KINDS = {"unity": unity, "davenport": davenport, "sears": sears}


def admittance_function(admittance):
    """The amplitude admittance ``chi(f_hat)`` for a name of :data:`ADMITTANCES` or a callable."""
    if callable(admittance):
        def checked(f_hat):
            f_hat = np.asarray(f_hat, dtype=float)
            try:
                value = np.asarray(admittance(f_hat))
            except Exception as error:  # a user's function: say which input broke it
                raise WindDataError(f"admittance: the callable failed on f_hat = f B / U ({error})") from None
            if value.shape != f_hat.shape or value.dtype.kind not in "iufc" or not np.all(np.isfinite(value)):
                raise WindDataError(f"admittance: the callable must return finite numbers of the shape of f_hat "
                                    f"{f_hat.shape}, got {value.dtype} of shape {value.shape}")
            return value
        return checked
    if isinstance(admittance, str) and admittance in _KINDS:
        return _KINDS[admittance]
    raise WindDataError(f"admittance {admittance!r}: choose one of {', '.join(ADMITTANCES)} or give a callable "
                        f"of f_hat = f B / U")
