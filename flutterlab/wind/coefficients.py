r"""Static force coefficients of a deck section: :class:`StaticCoefficients`.

The coefficients are given in the wind-tunnel convention of the IABSE TG3.1 benchmark: drag
``C_D`` positive downwind and referenced to the depth ``D``, lift ``C_L`` positive **upward** and
referenced to ``B``, moment ``C_M`` positive nose-up and referenced to ``B^2``, slopes per radian
at the mean incidence.  :func:`flutterlab.conventions.static_coefficients_eq1` maps them to the
axes of Eq. (1) (L down, D downwind, M nose-up); nothing here re-derives a sign.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
from scipy.interpolate import make_interp_spline

from .. import _validate
from ..conventions import buffeting_force_matrix, static_coefficients_eq1, wind_tunnel_for_quasi_steady
from ..errors import WindDataError

#: The columns of a coefficient table (incidence in degrees first).
TABLE_COLUMNS = ("incidence", "CD", "CL", "CM")
_HEADER_NUMBER = re.compile(r"^#\s*(B|D)\s*=\s*([-+0-9.eE]+)")


@dataclass(frozen=True)
class StaticCoefficients:
    """Static coefficients ``C_D, C_L, C_M`` and slopes ``dC_*/d alpha`` (per radian) of a section.

    ``B`` the deck width and ``D`` the depth (m); wind-tunnel convention (module docstring).
    ``incidence`` (degrees) and ``source`` say where the values come from.
    """

    B: float
    D: float
    CD: float
    CL: float
    CM: float
    dCD: float = 0.0
    dCL: float = 0.0
    dCM: float = 0.0
    incidence: float = 0.0
    source: str = ""

    @staticmethod
    def where(source="") -> str:
        """How the constructor's errors begin (a reader that names the file itself strips it)."""
        return f"StaticCoefficients{f' ({source})' if source else ''}"

    def __post_init__(self):
        where = self.where(self.source)
        for name in ("B", "D"):
            value = _validate.number(getattr(self, name), name, where, WindDataError, limit=1e4)
            if value <= 0:
                raise WindDataError(f"{where}: {name} = {value:g} m must be positive")
            object.__setattr__(self, name, value)
        for name in ("CD", "CL", "CM", "dCD", "dCL", "dCM", "incidence"):
            object.__setattr__(self, name, _validate.number(getattr(self, name), name, where, WindDataError,
                                                            limit=1e3))
        if self.CD < 0:
            raise WindDataError(f"{where}: CD = {self.CD:g} is negative; a drag coefficient (wind-tunnel axes: "
                                f"along the mean wind) is positive: check its sign")

    def summary(self) -> str:
        """One line: the deck's width and depth, the coefficients and their slopes (wind-tunnel convention)."""
        return (f"B = {self.B:g} m, D = {self.D:g} m, CD = {self.CD:.4g}, CL = {self.CL:.4g}, CM = {self.CM:.4g}, "
                f"dCD = {self.dCD:.4g}, dCL = {self.dCL:.4g}, dCM = {self.dCM:.4g} per rad")

    # -- in Eq. (1)'s axes --------------------------------------------------------------------
    def eq1(self):
        """``(c, dc)``: (c_L, c_D, c_M) and their slopes in Eq. (1)'s axes, referenced to B (and B^2)."""
        return static_coefficients_eq1(self.B, self.D, self.CD, self.CL, self.CM, self.dCD, self.dCL, self.dCM)

    def force_matrix(self) -> np.ndarray:
        """``Bq`` (3, 2): buffeting forces (L, D, M) per ``rho U B / 2`` and unit gust (u downwind, w up)."""
        c, dc = self.eq1()
        return buffeting_force_matrix(self.B, c, dc)

    def mean_load(self, U, rho) -> np.ndarray:
        """The mean load per unit length (..., 3): (L, D, M) of Eq. (1) at the speeds ``U``."""
        c, _ = self.eq1()
        q = 0.5 * rho * np.asarray(U, dtype=float) ** 2
        return q[..., None] * np.array([self.B * c[0], self.B * c[1], self.B**2 * c[2]])

    def aerostatic_stiffness(self, U, rho) -> np.ndarray:
        """``dF/d(h, p, alpha)`` (..., 3, 3) of the mean load: only the alpha column (the slopes)."""
        _, dc = self.eq1()
        q = 0.5 * rho * np.asarray(U, dtype=float) ** 2
        A = np.zeros((3, 3))
        A[:, 2] = [self.B * dc[0], self.B * dc[1], self.B**2 * dc[2]]
        return q[..., None, None] * A

    def quasi_steady_arguments(self) -> dict:
        """The arguments of :meth:`FlutterDerivatives.quasi_steady` for these coefficients."""
        return wind_tunnel_for_quasi_steady(self.B, self.D, self.CD, self.CL, self.CM, self.dCD, self.dCL,
                                            self.dCM)

    # -- from a table -------------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path, incidence=0.0, B=None, D=None):
        """Coefficients at ``incidence`` (degrees) from a CSV table of CD, CL, CM against incidence.

        Columns ``incidence`` (degrees, increasing), ``CD``, ``CL``, ``CM`` (wind-tunnel convention);
        ``#`` lines are comments, and ``# B = 31`` / ``# D = 4`` there give the width and depth
        unless passed here.  Values at ``incidence`` from a cubic spline through the points (linear
        with 2 or 3 points), slopes from its derivative, per radian.  An incidence outside the
        table is an error (no extrapolation).
        """
        return read_coefficient_table(path, B=B, D=D).at(incidence)


@dataclass(frozen=True)
class CoefficientTable:
    """A table of static coefficients against incidence as read (:func:`read_coefficient_table`):
    ``incidence`` (n,) degrees, increasing; ``values`` (n, 3) CD, CL, CM (wind-tunnel convention);
    the deck's ``B`` and ``D`` (m) where the file or the caller gives them, else None."""

    source: str
    incidence: np.ndarray
    values: np.ndarray
    B: Optional[float]
    D: Optional[float]

    def interpolated(self, incidence):
        """``(values, slopes)`` (3,) of CD, CL, CM at ``incidence`` (degrees): a cubic spline through the
        rows (linear with 2 or 3), its slopes per radian; an incidence outside the table is an error."""
        at = _validate.number(incidence, "incidence", "StaticCoefficients.from_csv", WindDataError, limit=90)
        alpha = self.incidence
        if not alpha[0] <= at <= alpha[-1]:
            raise WindDataError(f"{self.source}: incidence {at:g} deg is outside the table ({alpha[0]:g} to "
                                f"{alpha[-1]:g} deg, column incidence); no extrapolation")
        spline = make_interp_spline(alpha, self.values, k=3 if len(alpha) >= 4 else 1)
        return spline(at), spline.derivative()(at) * 180.0 / np.pi  # per degree -> per radian

    def at(self, incidence=0.0) -> StaticCoefficients:
        """The :class:`StaticCoefficients` at ``incidence`` (degrees)."""
        for name in ("B", "D"):
            if getattr(self, name) is None:
                raise WindDataError(f"{self.source}: no deck {'width B' if name == 'B' else 'depth D'}: pass "
                                    f"{name}= or write '# {name} = ...' in the file")
        values, slopes = self.interpolated(incidence)
        at = float(incidence)
        return StaticCoefficients(B=self.B, D=self.D, CD=values[0], CL=values[1], CM=values[2], dCD=slopes[0],
                                  dCL=slopes[1], dCM=slopes[2], incidence=at, source=f"{self.source} at {at:g} deg")


def read_coefficient_table(path, B=None, D=None) -> CoefficientTable:
    """The CSV table of static coefficients at ``path`` (:meth:`StaticCoefficients.from_csv`'s format), every
    cell checked: errors name the file, line and column.  ``B``, ``D``: the deck's width and depth, in place
    of the file's ``# B = ...`` and ``# D = ...`` lines."""
    source, text = _validate.read_text(path, "StaticCoefficients.from_csv", WindDataError)
    given = {"B": B, "D": D}
    header, rows = None, []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            match = _HEADER_NUMBER.match(stripped)
            if match and given[match.group(1)] is None:
                given[match.group(1)] = _parse(match.group(2), source, f"line {number}", match.group(1))
            continue
        cells = [cell.strip() for cell in next(csv.reader([line]))]
        if header is None:
            header = (number, cells)
        else:
            rows.append((number, cells))
    if header is None:
        raise WindDataError(f"{source}: empty file (no header line, no data)")
    line, names = header
    for position, name in enumerate(names, start=1):
        if name not in TABLE_COLUMNS:
            raise WindDataError(f"{source}, line {line}, column {position}: unknown column {name!r}; the "
                                f"columns are {', '.join(TABLE_COLUMNS)} (incidence in degrees)")
    missing = [c for c in TABLE_COLUMNS if c not in names]
    if missing:
        raise WindDataError(f"{source}, line {line}: missing column(s) {', '.join(missing)}")
    if len(rows) < 2:
        raise WindDataError(f"{source}: {len(rows)} data row(s); slopes need at least 2")
    table = np.empty((len(rows), len(TABLE_COLUMNS)))
    for i, (number, cells) in enumerate(rows):
        if len(cells) != len(names):
            raise WindDataError(f"{source}, line {number}: {len(cells)} cells for {len(names)} columns")
        for j, column in enumerate(TABLE_COLUMNS):
            table[i, j] = _parse(cells[names.index(column)], source, f"line {number}", column)
    alpha = table[:, 0]
    negative = np.flatnonzero(table[:, 1] < 0)
    if negative.size:
        raise WindDataError(f"{source}, line {rows[negative[0]][0]}, column CD: {table[negative[0], 1]:g} is "
                            f"negative; a drag coefficient (along the mean wind) is positive: check its sign")
    step = np.flatnonzero(np.diff(alpha) <= 0)
    if step.size:
        raise WindDataError(f"{source}, line {rows[step[0] + 1][0]}, column incidence: {alpha[step[0] + 1]:g} "
                            f"does not increase (previous row {alpha[step[0]]:g})")
    return CoefficientTable(source, alpha, table[:, 1:], given["B"], given["D"])


def _parse(cell, source, line, column) -> float:
    return _validate.cell_number(cell, f"{source}, {line}, column {column}", WindDataError)
