r"""Turbulence of the oncoming wind: :class:`Turbulence`.

Spectra are **one-sided in Hz**: ``sigma^2 = int_0^inf S(f) df``, with ``sigma_u = I_u U`` and
``sigma_w = I_w U``; ``f_h = f L / U`` with the integral length scale of the component.

* von Karman: ``f S_u / sigma_u^2 = 4 f_h / (1 + 70.8 f_h^2)^(5/6)``,
  ``f S_w / sigma_w^2 = 4 f_h (1 + 755.2 f_h^2) / (1 + 283.2 f_h^2)^(11/6)``;
* Kaimal (generic form): ``f S / sigma^2 = A f_h / (1 + 1.5 A f_h)^(5/3)``, ``A_u = 6.8`` (so
  ``1.5 A_u = 10.2``, EN 1991-1-4) and ``A_w = 9.4`` by default, parameters ``Au``, ``Aw``.

Coherence: Davenport's exponential ``exp(-f sqrt((C_y dy)^2 + (C_z dz)^2) / U)`` over the horizontal
(spanwise) separation ``dy`` and the vertical separation ``dz`` of two deck points; a section model
(one point) is fully coherent.  u (along the mean wind, downwind) and w (upward) are uncorrelated
unless ``cross_spectrum`` (a callable ``S_uw(f, U)``, one-sided, Hz) is given; its coherence is the
geometric mean of the two components'.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from .. import _validate
from ..errors import WindDataError

SPECTRA = ("von_karman", "kaimal")


@dataclass(frozen=True)
class Turbulence:
    """Turbulence intensities, length scales (m), spectrum and Davenport decay coefficients."""

    Iu: float
    Iw: float
    Lux: float = 0.0
    Lwx: float = 0.0
    spectrum: str = "von_karman"
    Cuy: float = 0.0
    Cwy: float = 0.0
    Cuz: float = 0.0
    Cwz: float = 0.0
    Au: float = 6.8
    Aw: float = 9.4
    cross_spectrum: Optional[Callable] = None

    def __post_init__(self):
        where = "Turbulence"
        for name in ("Iu", "Iw", "Lux", "Lwx", "Cuy", "Cwy", "Cuz", "Cwz", "Au", "Aw"):
            value = _validate.number(getattr(self, name), name, where, WindDataError, limit=1e5)
            if value < 0:
                raise WindDataError(f"{where}: {name} = {value:g} must not be negative")
            object.__setattr__(self, name, value)
        if self.Iu > 1 or self.Iw > 1:
            raise WindDataError(f"{where}: turbulence intensities are ratios (0.1 for 10 %), got Iu = {self.Iu:g}, "
                                f"Iw = {self.Iw:g}")
        _validate.choice(self.spectrum, SPECTRA, "spectrum", WindDataError, where)
        for I, L, name in ((self.Iu, self.Lux, "Lux"), (self.Iw, self.Lwx, "Lwx")):
            if I > 0 and L <= 0:
                raise WindDataError(f"{where}: {name} must be positive where the intensity is not zero")
        if self.cross_spectrum is not None and not callable(self.cross_spectrum):
            raise WindDataError(f"{where}: cross_spectrum must be a callable S_uw(f, U)")

    def summary(self) -> str:
        """One line: the intensities, length scales and spectra (Kaimal's constants where they apply)."""
        constants = f" (Au = {self.Au:g}, Aw = {self.Aw:g})" if self.spectrum == "kaimal" else ""
        return (f"Iu = {self.Iu:g}, Iw = {self.Iw:g}, Lux = {self.Lux:g} m, Lwx = {self.Lwx:g} m, "
                f"{self.spectrum} spectra{constants}")

    def sigma(self, U):
        """``(sigma_u, sigma_w)`` at the mean speeds ``U`` (m/s)."""
        U = np.asarray(U, dtype=float)
        return self.Iu * U, self.Iw * U

    def spectra(self, f, U):
        """One-sided auto-spectra ``(S_u, S_w)`` in m^2/s^2/Hz at frequencies ``f`` (Hz) and speeds ``U``
        (broadcast together)."""
        f, U = np.broadcast_arrays(np.asarray(f, dtype=float), np.asarray(U, dtype=float))
        su, sw = self.sigma(U)
        return (su**2 * self._normalized(f, U, self.Lux, "u"), sw**2 * self._normalized(f, U, self.Lwx, "w"))

    def _normalized(self, f, U, L, component):
        """``S / sigma^2`` (s): the spectrum per unit variance."""
        if L <= 0:
            return np.zeros_like(f)
        T = L / U  # f S / sigma^2 = F(f_h), so S / sigma^2 = (L / U) F(f_h) / f_h
        x = f * T
        if self.spectrum == "von_karman":
            if component == "u":
                return 4 * T / (1 + 70.8 * x**2) ** (5 / 6)
            return 4 * T * (1 + 755.2 * x**2) / (1 + 283.2 * x**2) ** (11 / 6)
        A = self.Au if component == "u" else self.Aw
        return A * T / (1 + 1.5 * A * x) ** (5 / 3)

    def cross(self, f, U):
        """The one-sided u-w cross-spectrum at (f, U): zero unless ``cross_spectrum`` is given."""
        f, U = np.broadcast_arrays(np.asarray(f, dtype=float), np.asarray(U, dtype=float))
        if self.cross_spectrum is None:
            return np.zeros(f.shape)
        value = np.asarray(self.cross_spectrum(f, U))
        if value.shape != f.shape or not np.all(np.isfinite(value)):
            raise WindDataError(f"Turbulence.cross_spectrum must return finite values of shape {f.shape}")
        return value

    def decay(self, dy, dz):
        """``(R_u, R_w)``: ``sqrt((C_y dy)^2 + (C_z dz)^2)`` of each component, so that the coherence is
        ``exp(-(f / U) R)``."""
        dy, dz = np.asarray(dy, dtype=float), np.asarray(dz, dtype=float)
        return np.hypot(self.Cuy * dy, self.Cuz * dz), np.hypot(self.Cwy * dy, self.Cwz * dz)

    def coherence(self, f, U, dy, dz):
        """Davenport's coherence ``(coh_u, coh_w)`` at (f, U) for separations dy (horizontal), dz (vertical)."""
        R_u, R_w = self.decay(dy, dz)
        ratio = np.asarray(f, dtype=float) / np.asarray(U, dtype=float)
        return np.exp(-ratio * R_u), np.exp(-ratio * R_w)
