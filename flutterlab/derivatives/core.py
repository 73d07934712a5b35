r"""Flutter derivatives: the 18 functions H1..H6, P1..P6, A1..A6 of the reduced frequency.

Convention (the paper's Eq. 1, Scanlan's form; owned by :mod:`flutterlab.conventions`):
h and L positive down, p and D downwind, alpha and M nose-up, ``K = B omega / U``,
``B = 2 b``.  Per unit span, with ``q = rho U^2 / 2``,

.. math::

    L_{ae} &= qB\,[K H_1^* \dot h/U + K H_2^* B\dot\alpha/U + K^2 H_3^*\alpha
              + K^2 H_4^* h/B + K H_5^* \dot p/U + K^2 H_6^* p/B], \\
    D_{ae} &= qB\,[K P_1^* \dot p/U + K P_2^* B\dot\alpha/U + K^2 P_3^*\alpha
              + K^2 P_4^* p/B + K P_5^* \dot h/U + K^2 P_6^* h/B], \\
    M_{ae} &= qB^2[K A_1^* \dot h/U + K A_2^* B\dot\alpha/U + K^2 A_3^*\alpha
              + K^2 A_4^* h/B + K A_5^* \dot p/U + K^2 A_6^* p/B].

A :class:`FlutterDerivatives` is either *analytic* (Theodorsen's thin airfoil or
quasi-steady theory, exact at every ``K > 0``) or *tabulated* (measured points,
interpolated per derivative on its own points by a cubic B-spline in
``Ured = 2 pi / K`` -- the paper's step 2 -- which reproduces quasi-steady
behaviour, ``~ Ured`` and ``~ Ured^2``, exactly).  Outside the measured range a
tabulated set follows its policy ``extrapolate``: ``"raise"`` (default,
:class:`~flutterlab.errors.ExtrapolationError`), ``"hold"`` (the end value) or
``"linear"`` (the spline's end value and end slope in Ured).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, partial

import numpy as np

from .. import _validate
from . import closed_forms as _closed_forms, notations as _notations, table as _derivative_table
from .plot import plot_derivatives
from ..conventions import DERIVATIVE_NAMES
from ..errors import AnalysisInputError, DerivativeDataError, ExtrapolationError

__all__ = ["FlutterDerivatives", "EXTRAPOLATION_POLICIES"]

EXTRAPOLATION_POLICIES = ("raise", "hold", "linear")
#: A reduced frequency K = B omega / U beyond this is absurd (bridges: K below about 10).
ABSURD_K = 1e6
#: The common measured range must be wider than this (relative), else it is a single point.
MIN_OVERLAP = 1e-6
#: A table's spline may leave its measured values by this many times their spread (max - min) between
#: two points, no more.  Measured: the IABSE BB3 and Storebaelt tables reach 0.02 and 0.25 (P5); the
#: Storebaelt table with one more row 0.05 from Ured 10, its values 3 % off, 2.6 (P1 then changes sign
#: between Ured 5 and 10, and the section model fluttered at 9 m/s instead of 72 m/s).
SWING = 1.0
#: ... or by SWING times this fraction of their largest magnitude, where that is more than their spread.
SWING_MAGNITUDE = 0.5
#: ... sampled at this many points inside each interval between measured points.
SWING_SAMPLES = 32
#: Points closer than this fraction of the spacing next to them are named as the likely cause.
CLOSE = 0.25

_INDEX = {name: i for i, name in enumerate(DERIVATIVE_NAMES)}


@dataclass(frozen=True)
class _SplineGroup:
    """Derivatives measured at the same Ured points, interpolated by one vector spline.

    The spline is fitted on first use (scipy.interpolate is imported then): reading and checking a
    table (``flutterlab check``) does not need it, and importing scipy.interpolate is most of that
    command's start-up time.  Fitting the same points the same way gives the same spline, whenever.
    """

    names: tuple
    index: np.ndarray
    ured: np.ndarray
    values: np.ndarray
    #: the table's name, for the error that refuses a swinging interpolant; None: no such check
    #: (the cardinal functions, which swing between close points by their nature)
    source: str | None = ""

    @classmethod
    def build(cls, series_list, source=""):
        ured = series_list[0].ured
        values = np.column_stack([s.values for s in series_list])
        return cls.through(tuple(s.name for s in series_list),
                           np.array([_INDEX[s.name] for s in series_list]), ured, values, source)

    @classmethod
    def through(cls, names, index, ured, values, source=""):
        """The interpolant of ``values`` (n_points, n_columns) at the points ``ured``."""
        return cls(names=names, index=index, ured=ured, values=values, source=source)

    @cached_property
    def _fit(self):
        from scipy.interpolate import make_interp_spline  # heavy: only where a value is interpolated

        spline = make_interp_spline(self.ured, self.values, k=3)
        if not np.all(np.isfinite(spline.c)):  # guards the solvers against an overflowing interpolant
            raise DerivativeDataError(f"{', '.join(str(n) for n in self.names)}: the cubic spline through the "
                                      f"measured points overflows; check for absurd values or near-equal abscissae")
        if self.source is not None:
            self._refuse_swing(spline)
        slope = spline.derivative()
        lo, hi = self.ured[0], self.ured[-1]
        return spline, (spline(lo), spline(hi)), (slope(lo), slope(hi))

    def _refuse_swing(self, spline):
        """A DerivativeDataError where the spline leaves the measured values by more than SWING times
        their spread (max - min) between two points: two points close in Ured with different values
        (a repeated measurement) make a cubic through both swing far beyond both."""
        u, v = self.ured, self.values
        t = np.linspace(0.0, 1.0, SWING_SAMPLES + 2)[1:-1]
        between = (u[:-1, None] + np.diff(u)[:, None] * t).ravel()
        interpolated = spline(between)
        lo, hi = v.min(axis=0), v.max(axis=0)
        # the spread, or half the largest magnitude where that is larger: a derivative measured nearly
        # constant, with scatter, may swing by its tiny spread between uneven points and mean nothing by it
        spread = np.maximum(hi - lo, SWING_MAGNITUDE * np.abs(v).max(axis=0))
        beyond = np.maximum(interpolated - hi, lo - interpolated) / np.where(spread > 0, spread, np.inf)
        sample, column = np.unravel_index(np.argmax(beyond), beyond.shape)
        if not beyond[sample, column] > SWING:
            return
        interval = sample // SWING_SAMPLES
        h = np.diff(u)
        neighbours = np.minimum(np.r_[np.inf, h[:-1]], np.r_[h[1:], np.inf])
        closest = int(np.argmin(h / neighbours))
        pair = (f"; its closest points, Ured {u[closest]:.12g} and {u[closest + 1]:.12g}, lie {h[closest]:.3g} apart, "
                f"{h[closest] / neighbours[closest]:.2g} of the spacing next to them: if they repeat one "
                f"measurement, average them into one row or keep one") if h[closest] < CLOSE * neighbours[closest] else ""
        raise DerivativeDataError(
            f"{self.source + ', ' if self.source else ''}derivative {self.names[column]}: between Ured "
            f"{u[interval]:g} and {u[interval + 1]:g} the cubic spline through its measured points reaches "
            f"{interpolated[sample, column]:.4g}, {beyond[sample, column]:.3g} times the spread of the measured "
            f"values ({lo[column]:.4g} to {hi[column]:.4g}, or half their magnitude) beyond them, so it is no interpolation of the "
            f"measurements{pair}"
        )

    @property
    def spline(self):
        return self._fit[0]

    @property
    def end_values(self):
        return self._fit[1]

    @property
    def end_slopes(self):
        return self._fit[2]

    @property
    def K_range(self):
        return 2 * np.pi / self.ured[-1], 2 * np.pi / self.ured[0]

    def evaluate(self, ured, policy):
        lo, hi = self.ured[0], self.ured[-1]
        values = self.spline(np.clip(ured, lo, hi))
        if policy == "linear":
            below, above = ured < lo, ured > hi
            values[below] = self.end_values[0] + np.multiply.outer(ured[below] - lo, self.end_slopes[0])
            values[above] = self.end_values[1] + np.multiply.outer(ured[above] - hi, self.end_slopes[1])
        return values

    def slope(self, ured, policy):
        """d/dUred of :meth:`evaluate` (zero beyond the points under "hold", the end slope under "linear")."""
        lo, hi = self.ured[0], self.ured[-1]
        values = self.spline.derivative()(np.clip(ured, lo, hi))
        outside = (ured < lo) | (ured > hi)
        if policy == "linear":
            values[ured < lo] = self.end_slopes[0]
            values[ured > hi] = self.end_slopes[1]
        else:
            values[outside] = 0.0
        return values

    def cardinal(self):
        """The same interpolation through unit data: column j is the weight of point j."""
        n = self.ured.size
        return type(self).through(tuple(range(n)), np.arange(n), self.ured, np.eye(n), source=None)


@dataclass(frozen=True)
class _ScaledAnalytic:
    """An analytic set with its 18 curves multiplied (a class, so that it pickles to workers)."""

    function: object
    factors: np.ndarray

    def __call__(self, K):
        return self.function(K) * self.factors


def _check_policy(extrapolate):
    _validate.choice(extrapolate, EXTRAPOLATION_POLICIES, "extrapolate", DerivativeDataError)


def _describe_K(K) -> str:
    lo, hi = K.min(), K.max()
    if lo == hi:
        return f"K = {lo:.6g} (Ured = {2 * np.pi / lo:.6g})"
    return f"K = {lo:.6g}..{hi:.6g} (Ured = {2 * np.pi / hi:.6g}..{2 * np.pi / lo:.6g})"


def _which_end(K, K_lo, K_hi) -> str:
    """Which end of the measured range ``K`` leaves, with digits enough to tell the numbers apart.

    Six significant digits print a K that lies 1e-9 beyond an end as the end itself (a Ured grid
    rounded to two decimals does that), so the extreme values are given to 12 digits.
    """
    parts = []
    below, above = K[K < K_lo * (1 - 1e-12)], K[K > K_hi * (1 + 1e-12)]
    if below.size:
        k = below.min()
        parts.append(f"{below.size} below the lower end: K = {k:.12g} < K_min = {K_lo:.12g} "
                     f"(Ured = {2 * np.pi / k:.12g} > {2 * np.pi / K_lo:.12g})")
    if above.size:
        k = above.max()
        parts.append(f"{above.size} above the upper end: K = {k:.12g} > K_max = {K_hi:.12g} "
                     f"(Ured = {2 * np.pi / k:.12g} < {2 * np.pi / K_hi:.12g})")
    return "; ".join(parts)


def _as_K(K) -> np.ndarray:
    if isinstance(K, np.ndarray) and K.dtype.kind == "f":
        pass  # the solvers' fast path: already floats
    elif isinstance(K, str) or not all(_validate.is_number(k) for k in np.asarray(K, dtype=object).reshape(-1)):
        raise AnalysisInputError(f"reduced frequencies K must be numbers, got {_validate.show(K)}")
    K = np.asarray(K, dtype=float)
    if not np.all(np.isfinite(K)) or np.any(K <= 0):
        bad = K[~(np.isfinite(K) & (K > 0))] if K.ndim else K
        raise AnalysisInputError(
            f"reduced frequencies K = B omega / U must be finite and positive; got {_validate.show(bad)}")
    if np.any(K > ABSURD_K):
        raise AnalysisInputError(f"reduced frequency K = {np.max(K):g} is an absurd magnitude (beyond {ABSURD_K:g})")
    return K


def _as_K_table(K, where: str) -> np.ndarray:
    """The K of a tabulated set: a 1-D array (a 2-D one is refused, not flattened)."""
    if _validate.ndim(K) > 1:
        raise AnalysisInputError(f"{where}: K must be a 1-D array, got shape {_validate.shape(K)}")
    return np.atleast_1d(_as_K(K))


class FlutterDerivatives:
    """The 18 flutter derivatives of Eq. (1) as functions of ``K = B omega / U``.

    Build one with :meth:`theodorsen`, :meth:`quasi_steady`, :meth:`from_csv`,
    :meth:`from_frame`, :meth:`from_zasso` or :meth:`from_starossek`.
    """

    def __init__(self, *, series=None, analytic=None, absent=(), extrapolate="raise", name=""):
        _check_policy(extrapolate)
        if (series is None) == (analytic is None):
            raise TypeError("give exactly one of series= (measured) or analytic= (closed form)")
        self.name = name
        self.extrapolate = extrapolate
        self._analytic = analytic
        self._series = dict(series or {})
        self.absent = tuple(absent)  # derivatives taken as zero (missing="zero")
        groups = {}
        for s in self._series.values():
            groups.setdefault(s.ured.tobytes(), []).append(s)
        self._groups = [_SplineGroup.build(g, name) for g in groups.values()]
        if self._groups:
            K_lo, K_hi = self.K_range
            if not K_hi > K_lo * (1 + MIN_OVERLAP):
                what = "do not overlap" if K_lo > K_hi else "overlap in a single point"
                raise DerivativeDataError(
                    f"{name}: the measured ranges of the derivatives {what} (no interval of K in which all are "
                    f"measured: {'; '.join(f'{g.names[0]}..: Ured {g.ured[0]:g}..{g.ured[-1]:g}' for g in self._groups)})"
                )

    # ------------------------------------------------------------------ constructors
    @classmethod
    def theodorsen(cls, K=None, extrapolate="raise", apparent_inertia=True):
        """Theodorsen's thin airfoil (lateral and cross derivatives zero).

        ``K=None``: the analytic set, exact at every ``K > 0``, ``K_range = (0, inf)``.
        An array ``K``: a tabulated set at those K, interpolated like measured data.
        ``apparent_inertia=False``: without the ``K^2/32`` of A3* (the added torsional inertia
        ``pi rho b^4 / 8``), as the IABSE TG3.1 benchmark's flat plate (step 11a) has it.
        Formulas: :mod:`flutterlab._closed_forms`.
        """
        if apparent_inertia:
            function, name = _closed_forms.theodorsen_derivatives, "Theodorsen (thin airfoil)"
        else:  # a partial of the module function: picklable, for the studies' workers
            function = partial(_closed_forms.theodorsen_derivatives, apparent_inertia=False)
            name = "Theodorsen (thin airfoil, without the apparent inertia K^2/32 in A3)"
        if K is None:
            return cls(analytic=function, name=name)
        K = _as_K_table(K, "theodorsen")
        return cls._tabulated(K, function(K), extrapolate, name + ", tabulated")

    @classmethod
    def quasi_steady(cls, C_D=None, C_L=None, C_M=None, dC_D=None, dC_L=None, dC_M=None, K=None, pitch_lever=0.0,
                     extrapolate="raise"):
        """Quasi-steady derivatives from static coefficients and their slopes.

        ``FlutterDerivatives.quasi_steady(coefficients)`` takes a
        :class:`flutterlab.wind.StaticCoefficients` (wind-tunnel convention, drag referenced to the
        depth D; mapped by :func:`flutterlab.conventions.wind_tunnel_for_quasi_steady`).  Otherwise:
        ``C_D`` (downwind), ``C_L`` (**upward**, the wind-tunnel sense), ``C_M`` (nose-up),
        all normalized by the deck width B (``D = q B C_D``, ``M = q B^2 C_M``); the
        slopes ``dC_* = dC_*/d alpha`` per radian.  ``pitch_lever`` m (in units of B)
        places the point whose motion sets the angle of attack; ``m = 0`` (default)
        gives H2 = P2 = A2 = 0 as in Jain, Jones and Scanlan (1996) and Chen et al. (2000).
        Formulas and derivation: :mod:`flutterlab._closed_forms`.
        ``K=None`` gives the analytic set, an array K a tabulated one.
        """
        if hasattr(C_D, "quasi_steady_arguments"):  # a StaticCoefficients (duck-typed: wind sits beside us)
            given = [C_L, C_M, dC_D, dC_L, dC_M]
            if any(value is not None for value in given):
                raise AnalysisInputError("quasi_steady: give either a StaticCoefficients or the six coefficients")
            arguments = C_D.quasi_steady_arguments()
            C_D, C_L, C_M, dC_D, dC_L, dC_M = (arguments[n] for n in ("C_D", "C_L", "C_M", "dC_D", "dC_L", "dC_M"))
        coefficients = [_validate.number(c, name, "quasi_steady", AnalysisInputError, limit=1e3)
                        for c, name in zip((C_D, C_L, C_M, dC_D, dC_L, dC_M),
                                           ("C_D", "C_L", "C_M", "dC_D", "dC_L", "dC_M"))]
        pitch_lever = _validate.number(pitch_lever, "pitch_lever", "quasi_steady", AnalysisInputError, limit=1e3)

        def analytic(K):
            return _closed_forms.quasi_steady_derivatives(K, *coefficients, pitch_lever=pitch_lever)

        name = "quasi-steady (C_D={:g}, C_L={:g}, C_M={:g}, dC_D={:g}, dC_L={:g}, dC_M={:g})".format(*coefficients)
        if K is None:
            return cls(analytic=analytic, name=name)
        K = _as_K_table(K, "quasi_steady")
        return cls._tabulated(K, analytic(K), extrapolate, name + ", tabulated")

    @classmethod
    def from_csv(cls, path, missing="error", extrapolate="raise"):
        """Measured derivatives from a CSV file (format: ``data/README.md``)."""
        _check_policy(extrapolate)
        source, header, rows = _derivative_table.read_csv_rows(path)
        return cls._from_rows(source, header, rows, missing, extrapolate)

    @classmethod
    def from_frame(cls, frame, missing="error", extrapolate="raise", name="<DataFrame>"):
        """Measured derivatives from a DataFrame laid out like the CSV format.

        The abscissa (K, k, Ured or v) is a column or the index name; NaN means
        "not measured here".
        """
        _check_policy(extrapolate)
        _, header, rows = _derivative_table.frame_rows(frame)
        return cls._from_rows(name, header, rows, missing, extrapolate)

    @classmethod
    def from_zasso(cls, table, missing="error", extrapolate="raise"):
        """Measured derivatives in Zasso's notation h_i*, p_i*, a_i* (a CSV path or a DataFrame).

        Columns h1..h6, p1..p6, a1..a6 and one abscissa; the notation and its
        conversion are defined in :mod:`flutterlab._notations`.
        """
        _check_policy(extrapolate)
        if isinstance(table, str) or hasattr(table, "__fspath__"):
            source, header, rows = _derivative_table.read_csv_rows(table)
        elif not hasattr(table, "iterrows"):
            raise DerivativeDataError(f"from_zasso needs a CSV path or a pandas DataFrame, got {type(table).__name__}")
        else:
            source, header, rows = _derivative_table.frame_rows(table)
        header_label, cells = header
        renamed = _notations.scanlan_header(source, header_label, cells)
        abscissa, series, absent = _derivative_table.parse_table(source, header_label, renamed, rows, missing)
        converted = {name: _notations.series_from_zasso(s) for name, s in series.items()}
        return cls(series=converted, absent=absent, extrapolate=extrapolate, name=f"{source} (Zasso notation)")

    @classmethod
    def from_starossek(cls, K, c, extrapolate="raise"):
        """Derivatives from Starossek's complex coefficients ``c_rs`` tabulated at ``K``.

        ``c`` is complex (n, 3, 3) with rows/columns (h, p, alpha), or (n, 2, 2) with
        (h, alpha) only (the lateral derivatives then zero).  Definition:
        :mod:`flutterlab._notations`.
        """
        K = _as_K_table(K, "from_starossek")
        if _validate.is_ragged(c) or np.asarray(c).dtype.kind not in "iufc":
            raise DerivativeDataError(f"from_starossek: c must be complex numbers, got {_validate.show(c)}")
        values = _notations.scanlan_from_starossek(c)
        if values.shape[:-1] != K.shape:
            raise DerivativeDataError(f"from_starossek: {values.shape[0]} coefficient sets for {K.size} values of K")
        return cls._tabulated(K, values, extrapolate, "Starossek coefficients, tabulated")

    @classmethod
    def _tabulated(cls, K, values, extrapolate, name):
        _check_policy(extrapolate)
        if K.size < _derivative_table.MIN_POINTS:
            raise DerivativeDataError(
                f"{name}: {K.size} values of K; a cubic spline needs at least {_derivative_table.MIN_POINTS}"
            )
        if np.unique(K).size != K.size:
            raise DerivativeDataError(f"{name}: repeated values of K")
        bad = np.argwhere(~np.isfinite(values))  # closed forms grow like 1/K^2: no magnitude limit here
        if bad.size:
            k, i = bad[0]
            raise DerivativeDataError(f"{name}: {DERIVATIVE_NAMES[i]} at K = {K[k]:g} is {values[k, i]:g}, not a "
                                      f"finite number")
        ured = 2 * np.pi / K
        order = np.argsort(ured)
        series = {
            name_: _derivative_table.Series(name_, ured[order], values[order, i])
            for i, name_ in enumerate(DERIVATIVE_NAMES)
        }
        return cls(series=series, extrapolate=extrapolate, name=name)

    @classmethod
    def _from_rows(cls, source, header, rows, missing, extrapolate):
        header_label, cells = header
        _, series, absent = _derivative_table.parse_table(source, header_label, cells, rows, missing)
        return cls(series=series, absent=absent, extrapolate=extrapolate, name=source)

    def extended_by(self, other, columns=None, ends=("low_K", "high_K")):
        """These derivatives with the ``columns`` continued beyond their measured range by ``other``.

        Inside a column's measured points the table's interpolant is used; beyond them (at K below
        the range, ``"low_K"``: Ured above the table, and/or above it, ``"high_K"``) the values of
        ``other`` (any set with ``evaluate``, e.g. :meth:`quasi_steady`), instead of the extrapolation
        rule.  ``columns`` default: every measured derivative.  The extended columns no longer limit
        :attr:`K_range` at the extended ends; the others keep the policy ``extrapolate``.
        """
        if self.is_analytic:
            raise DerivativeDataError(f"{self.name}: an analytic set has no measured range to extend")
        if not hasattr(other, "evaluate"):
            raise DerivativeDataError(f"extended_by needs a set of derivatives (with evaluate), got "
                                      f"{type(other).__name__}")
        columns = list(self._series) if columns is None else [columns] if isinstance(columns, str) else list(columns)
        for name in columns:
            self.measured(name)  # checks the name
            if name not in self._series:
                raise DerivativeDataError(f"{self.name}: {name} is not measured, nothing to extend")
        ends = (ends,) if isinstance(ends, str) else tuple(ends)
        for end in ends:
            _validate.choice(end, ("low_K", "high_K"), "ends", DerivativeDataError, "extended_by")
        new = type(self)(series=self._series, absent=self.absent, extrapolate=self.extrapolate,
                         name=f"{self.name}, {', '.join(columns)} extended by {getattr(other, 'name', 'another set')}")
        new._extension = (other, tuple(columns), ends)
        return new

    def with_extrapolation(self, extrapolate):
        """The same derivatives under another extrapolation policy."""
        if self.is_analytic:
            return self
        new = type(self)(series=self._series, absent=self.absent, extrapolate=extrapolate, name=self.name)
        new._extension = self._extension
        return new

    # ------------------------------------------------------------------ evaluation
    @property
    def is_analytic(self) -> bool:
        return self._analytic is not None

    @property
    def K_range(self) -> tuple[float, float]:
        """``(K_min, K_max)`` where every measured derivative is interpolated, not extrapolated."""
        if self.is_analytic:
            return 0.0, float("inf")
        ranges = [self._group_range(g) for g in self._groups]
        return max(r[0] for r in ranges), min(r[1] for r in ranges)

    _extension = None

    def _group_range(self, group):
        """A group's K range, opened at the ends its columns are all extended (:meth:`extended_by`)."""
        lo, hi = group.K_range
        if self._extension is None:
            return lo, hi
        other, columns, ends = self._extension
        if all(name in columns for name in group.names):
            other_lo, other_hi = getattr(other, "K_range", (0.0, float("inf")))
            if "low_K" in ends:
                lo = other_lo
            if "high_K" in ends:
                hi = other_hi
        return lo, hi

    def _extend(self, K, out):
        """Replace the extended columns beyond their own points by the other set's values."""
        other, columns, ends = self._extension
        values = None
        for group in self._groups:
            lo, hi = group.K_range
            beyond = np.zeros(K.shape, dtype=bool)
            if "low_K" in ends:
                beyond |= K < lo
            if "high_K" in ends:
                beyond |= K > hi
            if not beyond.any():
                continue
            if values is None:
                values = other.evaluate(K)
            for name, i in zip(group.names, group.index):
                if name in columns:
                    out[..., i] = np.where(beyond, values[..., i], out[..., i])
        return out

    def evaluate(self, K) -> np.ndarray:
        """The 18 derivatives (..., 18) at ``K`` (any shape), in DERIVATIVE_NAMES order."""
        K = _as_K(K)
        if self.is_analytic:
            return self._analytic(K)
        ured = 2 * np.pi / K
        if self.extrapolate == "raise":
            self._check_range(K)
        out = np.zeros(K.shape + (len(DERIVATIVE_NAMES),))
        for group in self._groups:
            out[..., group.index] = group.evaluate(ured, self.extrapolate)
        if self._extension is not None:
            out = self._extend(K, out)
        return out

    def derivative_K(self, K) -> np.ndarray:
        """``d FD_i / dK`` (..., 18) at ``K``: the interpolant's own slope (chain rule through
        ``Ured = 2 pi / K``); for an analytic set a fourth-order central difference (relative
        step 1e-3, truncation error ~1e-12 of the value for Theodorsen's smooth functions)."""
        K = _as_K(K)
        if self.is_analytic:
            h = 1e-3 * K
            f = self._analytic
            return (8 * (f(K + h) - f(K - h)) - (f(K + 2 * h) - f(K - 2 * h))) / (12 * h[..., None])
        if self.extrapolate == "raise":
            self._check_range(K)
        ured = 2 * np.pi / K
        out = np.zeros(K.shape + (len(DERIVATIVE_NAMES),))
        for group in self._groups:
            out[..., group.index] = group.slope(ured, self.extrapolate) * (-ured / K)[..., None]
        return out

    def point_weights(self, name, K) -> np.ndarray:
        """Weights (..., n_points) with ``evaluate(K)[..., i] == point_weights(name, K) @ measured(name)[1]``.

        The interpolant is linear in the measured values, so these are the derivatives of
        ``FD_name(K)`` with respect to each measured value (the cardinal functions of the
        spline on that derivative's points, extrapolated by the same policy).
        """
        K = _as_K(K)
        self.measured(name)  # checks the name
        series = self._series.get(name)
        if series is None:
            return np.zeros(K.shape + (0,))
        if self.extrapolate == "raise":
            self._check_range(K)
        group = next(g for g in self._groups if name in g.names)
        return group.cardinal().evaluate(2 * np.pi / K, self.extrapolate)

    def with_values(self, values):
        """The same measured points with other values: ``{name: array}`` (in :meth:`measured` order),
        re-interpolated; the derivatives not named keep theirs."""
        if self.is_analytic:
            raise DerivativeDataError(f"{self.name}: an analytic set has no measured values to replace")
        if not isinstance(values, dict):
            raise DerivativeDataError(f"with_values: give {{derivative name: values}}, got {type(values).__name__}")
        series = dict(self._series)
        for name, new in values.items():
            old = series.get(name)
            if old is None:
                raise DerivativeDataError(f"{self.name}: '{name}' has no measured points to replace")
            new = _validate.numbers_array(new, name, f"{self.name}: with_values", DerivativeDataError)
            if new.shape != old.values.shape:
                raise DerivativeDataError(
                    f"{self.name}: {name} needs {old.values.size} values (one per measured point), got shape {new.shape}")
            series[name] = _derivative_table.Series(name, old.ured, new)
        result = type(self)(series=series, absent=self.absent, extrapolate=self.extrapolate, name=self.name)
        result._extension = self._extension
        return result

    def scaled(self, factors):
        """The derivatives with curves multiplied: ``{name: factor}`` (``FD_i -> s_i FD_i``); a factor
        0 drops a derivative (e.g. the ten an 8-derivative analysis neglects)."""
        if not isinstance(factors, dict):
            raise DerivativeDataError(f"scaled: give {{derivative name: factor}}, got {type(factors).__name__}")
        factors = {str(k): _validate.number(v, f"factor of {k}", "scaled", DerivativeDataError)
                   for k, v in factors.items()}
        unknown = sorted(set(factors) - set(_INDEX))
        if unknown:
            raise DerivativeDataError(f"scaled: unknown derivatives {unknown}; use {', '.join(DERIVATIVE_NAMES)}")
        if self.is_analytic:
            vector = np.ones(len(DERIVATIVE_NAMES))
            for name, factor in factors.items():
                vector[_INDEX[name]] = factor
            return type(self)(analytic=_ScaledAnalytic(self._analytic, vector), name=f"{self.name}, scaled")
        return self.with_values({name: self._series[name].values * factor
                                 for name, factor in factors.items() if name in self._series})

    def _check_range(self, K):
        for group in self._groups:
            K_lo, K_hi = self._group_range(group)
            outside = (K < K_lo * (1 - 1e-12)) | (K > K_hi * (1 + 1e-12))
            if np.any(outside):
                raise ExtrapolationError(
                    f"{self.name}: {_describe_K(K[outside])} asked for, outside the measured range of "
                    f"{', '.join(group.names)}: K in [{K_lo:.6g}, {K_hi:.6g}] (Ured in [{group.ured[0]:.6g}, "
                    f"{group.ured[-1]:.6g}]); {_which_end(K, K_lo, K_hi)}; "
                    f"pass extrapolate='hold' or 'linear' to go beyond it"
                )

    def at(self, K):
        """A DataFrame (index K, columns H1..H6, P1..P6, A1..A6) at the reduced frequencies K."""
        import pandas as pd  # heavy: only for the DataFrame views (see _SplineGroup)

        K = np.atleast_1d(_as_K(K)).ravel()
        return pd.DataFrame(self.evaluate(K), index=pd.Index(K, name="K"), columns=list(DERIVATIVE_NAMES))

    def coefficients(self, K) -> np.ndarray:
        r"""The complex coefficients C_rs of Eq. (3), (..., 3, 3): rows L, D, M; columns h, p, alpha.

        They enter Eq. (2) as ``L = omega^2 pi rho b^2 (C_Lh h + C_Lp p + b C_La alpha)``,
        ``D = omega^2 pi rho b^2 (C_Dh h + C_Dp p + b C_Da alpha)`` and
        ``M = omega^2 pi rho b^2 (b C_Mh h + b C_Mp p + b^2 C_Ma alpha)`` for motions
        ``~ exp(i omega t)``.  (The paper's Eq. 2c prints ``C_Mp p`` without the
        factor b; Eq. 3c's ``C_Mp = (4/pi)(A6 + i A5)`` needs it, as Eq. 1c shows.)
        """
        return _notations.starossek_from_scanlan(self.evaluate(K))

    def to_starossek(self, K) -> np.ndarray:
        """Starossek's c_rs (..., 3, 3), rows/columns (h, p, alpha): the same array as :meth:`coefficients`."""
        return self.coefficients(K)

    def to_zasso(self, K):
        """A DataFrame (index K, columns h1..h6, p1..p6, a1..a6) in Zasso's notation."""
        import pandas as pd  # heavy: only for the DataFrame views (see _SplineGroup)

        K = np.atleast_1d(_as_K(K)).ravel()
        values = _notations.zasso_from_scanlan(K, self.evaluate(K))
        return pd.DataFrame(values, index=pd.Index(K, name="K"), columns=list(_notations.ZASSO_NAMES))

    # ------------------------------------------------------------------ measured data
    def measured(self, name):
        """``(K, values)`` of the measured points of one derivative, K decreasing (Ured increasing)."""
        if not isinstance(name, str) or name not in _INDEX:
            raise DerivativeDataError(f"unknown derivative {_validate.show(name)}{_validate.nearest(name, DERIVATIVE_NAMES)}; "
                                      f"use one of {', '.join(DERIVATIVE_NAMES)}")
        series = self._series.get(name)
        if series is None:
            return np.empty(0), np.empty(0)
        return 2 * np.pi / series.ured, series.values.copy()

    def measured_table(self, abscissa="Ured"):
        """The measured points as a DataFrame (index ``abscissa``, NaN where not measured)."""
        import pandas as pd  # heavy: only for the DataFrame views (see _SplineGroup)

        if self.is_analytic:
            raise DerivativeDataError(f"{self.name}: an analytic set has no measured points; use at(K)")
        _validate.choice(abscissa, tuple(_derivative_table.ABSCISSAE), "abscissa", DerivativeDataError)
        ured = np.unique(np.concatenate([s.ured for s in self._series.values()]))
        table = pd.DataFrame(index=ured, columns=[n for n in DERIVATIVE_NAMES if n in self._series], dtype=float)
        for name, s in self._series.items():
            table.loc[s.ured, name] = s.values
        from_ured = {"Ured": lambda u: u, "K": lambda u: 2 * np.pi / u, "k": lambda u: np.pi / u,
                     "v": lambda u: u / (2 * np.pi)}[abscissa]
        table.index = pd.Index(from_ured(ured), name=abscissa)
        return table

    def to_csv(self, path, K=None, abscissa="Ured", comment=None):
        """Write the measured points (or, for an analytic set, the values at ``K``) as CSV.

        Floats are written with their exact repr, so :meth:`from_csv` reads back the
        same numbers.  Absent (zero) derivatives are left out and named in a comment.
        """
        source = self if K is None else FlutterDerivatives._tabulated(
            _as_K_table(K, "to_csv"), self.evaluate(_as_K_table(K, "to_csv")), "raise", self.name)
        if source.is_analytic:
            raise DerivativeDataError(f"{self.name}: an analytic set has no measured points; pass K=... to tabulate it")
        table = source.measured_table(abscissa)
        lines = [f"# {line}" for line in (comment or f"flutter derivatives: {self.name}").splitlines()]
        lines.append("# Scanlan convention of the paper's Eq. (1): h, L down; p, D downwind; alpha, M nose-up; "
                     "K = B omega / U")
        if source.absent:
            lines.append(f"# absent (read with missing='zero'): {', '.join(source.absent)}")
        lines.append(",".join([abscissa, *table.columns]))
        for x, row in table.iterrows():
            cells = ["" if np.isnan(v) else repr(float(v)) for v in row.to_numpy()]
            lines.append(",".join([repr(float(x)), *cells]))
        path = _validate.file_path(path, "FlutterDerivatives.to_csv", DerivativeDataError)
        try:
            with open(path, "w", encoding="utf-8") as handle:
                handle.write("\n".join(lines) + "\n")
        except OSError as error:
            raise DerivativeDataError(f"{path}: cannot write ({error.strerror})") from None

    def plot(self, Ured=None, title=None):
        """Three panels like the paper's Fig. 3 / Fig. 10: H*, P*, A* against Ured = 2 pi / K.

        Measured points are markers, the interpolant lines (over each derivative's
        measured range); an analytic set is drawn over ``Ured`` (default 0.5..20).
        Returns the matplotlib Figure.
        """
        return plot_derivatives(self, Ured=Ured, title=title)

    def __repr__(self):
        if self.is_analytic:
            return f"FlutterDerivatives({self.name}, analytic, K > 0)"
        K_lo, K_hi = self.K_range
        return (f"FlutterDerivatives({self.name}, {len(self._series)} measured, K in [{K_lo:.4g}, {K_hi:.4g}], "
                f"extrapolate={self.extrapolate!r})")
