r"""Frequency-domain multimode buffeting with the self-excited forces of all 18 derivatives.

**Equations.**  On the modal coordinates y (``Modes``: q = Phi y), Eq. (1)'s self-excited forces plus the
buffeting forces give, for harmonic motion at the circular frequency omega,

.. math::  [-\omega^2 M + i\omega (C - C_{ae}) + K_s - K_{ae}]\, y = Q_b ,
           \qquad H(\omega) = [\ldots]^{-1} = [-\omega^2 (M + A_{ae}(K)) + i\omega C + K_s]^{-1},

with ``C_ae``, ``K_ae`` Scanlan's velocity and displacement parts of ``A_ae(K)``, ``K = B_ref omega / U``,
split exactly as the p-k analysis does (:func:`flutterlab.flutter.pk.aeroelastic_matrices`).

**Loads.**  The buffeting forces per unit length are ``(rho U B / 2) chi(f B / U) Bq [u, w]``
(``Bq`` from :func:`flutterlab.conventions.buffeting_force_matrix`; ``chi`` the admittance, on the
amplitude).  Integrated along the deck with the Gram matrix ``W`` of the modes' own quadrature rule (the
rule of their aerodynamic bases: ``trapezoid`` lumps the strip forces at the stations, ``linear``
integrates piecewise-linear shapes), the modal load cross-spectral matrix is

.. math::  S_Q(f) = (\rho U B / 2)^2 |\chi|^2 \sum_{c = u, w} S_c(f)\, G_c^T\,
           \mathrm{coh}_c(f / U)\, G_c, \qquad G_c = W \Phi^T Bq_{:, c},

(plus the u-w cross terms when a cross-spectrum is given).  The double integral is taken on sub-stations:
``subdivisions`` (default 4) sub-intervals of every interval between deck stations, the shapes and positions
linear between the stations, the coherence of every pair of sub-stations.  Sampled at the stations only
(``subdivisions=1``), the sum of ``exp(-|dx| / l)`` over stations ``h`` apart overestimates its integral by
the factor ``(h / 2l) coth(h / 2l)``: 14 % for the full bridge's 48 m between nodes at 15 m/s, where the
lateral resonance's coherence length ``l = U / (f C_uy)`` is 29 m (the midspan lateral RMS was 17.6 % above
the IABSE benchmark, within 10.5 % with the default).  The rule's error is of order ``(h / l)^2``; on the
IABSE full bridge the RMS with 4 sub-intervals are within 2 % of those with 16 at 15 m/s and within 1.3 % at
30-60 m/s (8: 0.4 %), tests/test_buffeting_analysis.py checks the order against the closed form of a
uniform deck.  The coherence depends on f and U only
through ``f / U``, so ``J_c(f / U) = G_c^T coh_c G_c`` (m x m) is computed once on a log grid of
``f / U`` (160 points) and interpolated (cubic in log f/U; relative error below 1e-6, checked in
tests/test_buffeting_analysis.py) -- this is what batches the analysis over U and f.

**Response.**  ``S_y = H S_Q H^*``, one-sided in Hz; at a deck station ``x = phi y``.  Variances are the
trapezoidal integrals of ``S_y`` over a frequency axis per speed made of a log-spaced base grid
(``n_base`` points from ``1e-5 f_max`` to ``f_max``, default ``f_max`` three times the highest natural
frequency) and, around every p-k in-wind root ``(f_k, zeta_k)`` of :func:`flutterlab.in_wind`,
``n_peak`` points ``f_k + zeta_k f_k tan(theta)`` evenly spaced in theta (the phase of a resonance:
each half-power band gets the same number of points whatever the damping).  ``result.convergence``
is the largest relative change of any RMS when every other frequency is dropped.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from .. import _validate, defaults
from ..errors import AnalysisInputError, ExtrapolationError, FlutterlabWarning, WindDataError
from ..flutter import inputs
from ..flutter.multimode import ModalProblem
from ..flutter.pk import aeroelastic_matrices, as_speeds, in_wind
from ..modes.quadrature import station_gram
from ..wind import StaticCoefficients, Turbulence, admittance_function
from .result import BuffetingResult
from .static import deck_arrays, divergence_speed, static_matrices

#: Points of the base frequency grid and per in-wind root.
N_BASE, N_PEAK = 300, 64
#: Half-width of a peak's refined band, in half-power bandwidths zeta f.
PEAK_BANDWIDTHS = 40.0
#: Points of the f / U grid on which the modal coherence matrices are interpolated.
N_COHERENCE = 160
#: The static coefficients' width B and the modes' may differ by this (relative) before a warning.
WIDTH_TOLERANCE = 1e-3
#: The sub-intervals between deck stations (defaults.SUBDIVISIONS, module docstring, "Loads"), and the most
#: coherence values (ratios f / U times sub-station pairs) held in memory at once, 160 MB (the full bridge's
#: 281 sub-stations: all 160 ratios of the grid at once; 2,000 sub-stations of a long finely meshed deck: 5 at
#: a time).
SUBDIVISIONS = defaults.SUBDIVISIONS
_BLOCK = 20_000_000
#: Speeds of the p-k run that follows the branches up to the largest U (plus the U asked for).
N_PK_SPEEDS = 6


def _subdivisions(value):
    """``value`` as a whole number >= 1, else an error naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise AnalysisInputError(f"buffeting: subdivisions must be a whole number >= 1 (sub-intervals per "
                                 f"interval between deck stations), got {value!r}")
    return int(value)


def _separations(s, xyz):
    """Horizontal (spanwise) and vertical separations (n, n) of the stations."""
    if xyz is not None:
        d = xyz[:, None, :] - xyz[None, :, :]
        return np.hypot(d[..., 0], d[..., 1]), np.abs(d[..., 2])
    return np.abs(s[:, None] - s[None, :]), np.zeros((s.size, s.size))


def substations(deck, phi, subdivisions):
    """``(s, deck, xyz, phi)`` of the stations with ``subdivisions - 1`` points inserted in every interval
    between consecutive stations of a deck: shapes and positions linear between the stations, as the
    ``linear`` rule assumes (the trapezoid rule on them converges to its exact integral)."""
    s = np.asarray(deck.s, dtype=float)
    ids = np.asarray(deck.deck)
    xyz = None if deck.xyz is None else np.asarray(deck.xyz, dtype=float)
    k = int(subdivisions)
    if k == 1 or s.size == 1:
        return s, ids, xyz, phi
    out_s, out_deck, out_xyz, out_phi = [], [], [], []
    t = np.arange(k) / k
    for d in np.unique(ids):
        idx = np.flatnonzero(ids == d)
        idx = idx[np.argsort(s[idx], kind="stable")]
        a, b = idx[:-1], idx[1:]
        def fill(values):  # (n, ...) at the stations -> at the sub-stations of this deck
            v = values[a][:, None] + (values[b] - values[a])[:, None] * t.reshape((1, k) + (1,) * (values.ndim - 1))
            return np.concatenate([v.reshape((-1,) + values.shape[1:]), values[idx[-1:]]])
        if idx.size == 1:
            fill = lambda values: values[idx]  # noqa: E731 -- a lone station stays one strip
        out_s.append(fill(s))
        out_deck.append(np.full(out_s[-1].size, d))
        out_phi.append(fill(np.moveaxis(phi, 1, 0)))
        if xyz is not None:
            out_xyz.append(fill(xyz))
    return (np.concatenate(out_s), np.concatenate(out_deck), None if xyz is None else np.concatenate(out_xyz),
            np.moveaxis(np.concatenate(out_phi), 0, 1))


class ModalLoad:
    """``J_c(f / U)`` (..., m, m) of the components u, w (and u-w), interpolated on a log grid of f / U."""

    def __init__(self, modes, coefficients, wind, ratio_range, subdivisions=SUBDIVISIONS):
        subdivisions = _subdivisions(subdivisions)
        phi, _, rule = deck_arrays(modes)
        s, ids, xyz, phi = substations(modes.deck_shapes, phi, subdivisions)
        W = station_gram(s, ids, rule)
        Bq = coefficients.force_matrix()                           # (3, 2)
        G = np.einsum("jnm,jc->cnm", phi, Bq)                      # (2, n, m) per unit (u, w)
        G = np.stack([np.asarray(W @ g) for g in G])               # W Phi^T Bq
        dy, dz = _separations(s, xyz)
        R_u, R_w = wind.decay(dy, dz)
        self.cross = wind.cross_spectrum is not None
        decays = [R_u, R_w] + ([0.5 * (R_u + R_w)] if self.cross else [])
        pairs = [(0, 0), (1, 1)] + ([(0, 1)] if self.cross else [])
        self._G, self._decays, self._pairs = G, decays, pairs
        self.constant = G.shape[1] == 1 or all(np.all(R == 0) for R in decays)
        if self.constant:
            self.values = [G[a].T @ G[b] for a, b in pairs]
            return
        lo, hi = ratio_range
        self.log_grid = np.linspace(np.log(lo) - 0.01, np.log(hi) + 0.01, N_COHERENCE)
        self.splines = [CubicSpline(self.log_grid, J, axis=0) for J in self.exact(np.exp(self.log_grid))]

    def at(self, ratio):
        """``[J_u, J_w, (J_uw)]`` at the ratios f / U (any shape), each (..., m, m)."""
        ratio = np.asarray(ratio, dtype=float)
        if self.constant:
            return [np.broadcast_to(J, ratio.shape + J.shape) for J in self.values]
        x = np.log(ratio)
        return [spline(x) for spline in self.splines]

    def exact(self, ratio):
        """The same without interpolation (for the tests), a few ratios at a time (the (n, n) coherence of
        every ratio at once would not fit in memory with the sub-stations)."""
        ratio = np.asarray(ratio, dtype=float)
        flat = ratio.ravel()
        out = []
        chunk = max(1, _BLOCK // self._G.shape[1] ** 2)
        for R, (a, b) in zip(self._decays, self._pairs):
            J = np.empty((flat.size,) + (self._G.shape[2],) * 2)
            for start in range(0, flat.size, chunk):
                coherence = np.exp(-flat[start:start + chunk, None, None] * R)
                J[start:start + chunk] = (self._G[a].T @ coherence) @ self._G[b]
            out.append(J.reshape(ratio.shape + J.shape[1:]))
        return out


def _frequency_grid(speeds, f_base, pk_table, natural_f, n_peak):
    """(N_U, N_f) sorted frequency axes: the base grid plus n_peak points around every p-k root."""
    f_lo, f_hi = f_base[0], f_base[-1]
    n_branches = int(pk_table["branch"].max()) + 1
    table = pk_table[np.isin(pk_table["U"].to_numpy(), speeds)]
    f_k = np.tile(natural_f[np.arange(n_branches) % natural_f.size], (speeds.size, 1))
    zeta = np.full(f_k.shape, 0.05)  # no converged root: refine around the still-air frequency
    good = table["converged"].to_numpy() & (table["damping_ratio"].to_numpy() > 0)
    i = np.searchsorted(speeds, table["U"].to_numpy()[good])
    k = table["branch"].to_numpy()[good]
    f_k[i, k] = table["f_Hz"].to_numpy()[good]
    zeta[i, k] = table["damping_ratio"].to_numpy()[good]
    b = np.maximum(zeta, 1e-5) * f_k
    lo = np.arctan(np.maximum(-PEAK_BANDWIDTHS, (f_lo - f_k) / b * 0.999))
    hi = np.arctan(np.minimum(PEAK_BANDWIDTHS, (f_hi - f_k) / b * 0.999))
    t = np.linspace(0.0, 1.0, n_peak)
    peaks = f_k[..., None] + b[..., None] * np.tan(lo[..., None] + (hi - lo)[..., None] * t)
    grid = np.concatenate([np.broadcast_to(f_base, (speeds.size, f_base.size)), peaks.reshape(speeds.size, -1)],
                          axis=1)
    return np.sort(grid, axis=1)


#: A p-k damping ratio this small is none: round-off of an undamped mode's, not a flutter onset.
UNDAMPED = 1e-9


def check_damped(rows):
    """An AnalysisInputError when a p-k root of ``rows`` (a table of :func:`flutterlab.in_wind`) has no
    damping at all: a mode the wind does not damp (a pylon's, which moves no deck) without structural
    damping, whose response is unbounded at every speed -- not a flutter onset."""
    undamped = rows[rows["converged"] & (rows["damping_ratio"].abs() < UNDAMPED)]
    if len(undamped):
        r = undamped.iloc[0]
        raise AnalysisInputError(
            f"buffeting: the branch of mode '{r['mode']}' has no damping (p-k damping ratio {r.damping_ratio:.2g} "
            f"at U = {r.U:g} m/s): its structural damping is zero and the wind does not damp it, so its response "
            f"is unbounded; give a structural damping ratio (damping=..., --damping)")


def _onset_check(modes, speeds, rho, xi, aero):
    """The p-k table over the speeds (and a grid up to the largest) and the error at or above flutter."""
    grid = np.union1d(np.linspace(speeds[-1] / N_PK_SPEEDS, speeds[-1], N_PK_SPEEDS), speeds)
    table = in_wind(modes, grid, rho=rho, damping=xi, aero=aero)
    critical = table.attrs.get("critical")
    if critical is not None and critical.U <= speeds[-1] * (1 + 1e-12):
        raise AnalysisInputError(
            f"buffeting: U = {speeds[-1]:g} m/s is at or above the flutter onset U_f = {critical.U:.5g} m/s "
            f"(p-k, the branch of mode '{critical.mode}', f = {critical.omega / (2 * np.pi):.4g} Hz): the "
            f"response is unbounded there; give speeds below U_f")
    at = table[np.isin(table["U"], speeds) & table["converged"]]
    negative = at[at["damping_ratio"] <= 0]
    if len(negative):
        r = negative.iloc[0]
        check_damped(negative)
        raise AnalysisInputError(f"buffeting: at U = {r.U:g} m/s the branch of mode '{r['mode']}' has damping "
                                 f"{r.damping_ratio:.3g} <= 0 (at or above its flutter onset)")
    return table, critical


def buffeting(modes, U, wind=None, coefficients=None, admittance="unity", rho=None, damping=None, use=None,
              aero="consistent", f_max=None, n_base=N_BASE, n_peak=N_PEAK, keep_spectra=True,
              subdivisions=SUBDIVISIONS) -> BuffetingResult:
    """Buffeting response of ``modes`` at the mean wind speeds ``U`` (m/s): RMS, spectra, mean and peaks.

    ``wind`` a :class:`flutterlab.wind.Turbulence`, ``coefficients`` a
    :class:`flutterlab.wind.StaticCoefficients` (the buffeting and mean loads; the self-excited forces
    come from the modes' flutter derivatives), ``admittance`` "unity", "davenport", "sears" or a callable
    of ``f B / U`` (on the force amplitude).  ``rho``, ``damping``, ``use`` and ``aero`` as for
    :func:`flutterlab.multimode` (None: the modes' own values, else 1.25 kg/m^3 and 0).  Speeds are
    sorted; a speed at or above the p-k flutter onset is an error naming the onset.  The derivatives are
    needed at ``K = B omega / U`` over the whole frequency axis: a measured table needs an extrapolation
    policy or :meth:`FlutterDerivatives.extended_by` beyond its range.  ``subdivisions``: sub-intervals of
    every interval between deck stations on which the load's coherence is integrated (1: sampled at the
    stations only).  The module docstring states the method, the frequency axis and its convergence check.
    """
    modes = inputs.modes_object(modes, "buffeting")
    if not isinstance(wind, Turbulence):
        raise WindDataError(f"buffeting: wind= must be a flutterlab.Turbulence, got {type(wind).__name__}")
    if not isinstance(coefficients, StaticCoefficients):
        raise WindDataError(f"buffeting: coefficients= must be a flutterlab.StaticCoefficients, got "
                            f"{type(coefficients).__name__}")
    chi = admittance_function(admittance)
    run = inputs.modal_run(modes, use=use, rho=rho, damping=damping, aero=aero)
    modes, omega, xi, rho, aero, B_ref = run.modes, run.omega, run.xi, run.rho, run.aero, run.B_ref
    if abs(coefficients.B - B_ref) > WIDTH_TOLERANCE * B_ref:
        warnings.warn(f"buffeting: the static coefficients are per B = {coefficients.B:g} m "
                      f"({coefficients.source or 'as given'}), the modes' flutter derivatives per B = {B_ref:g} m: the "
                      f"loads use {coefficients.B:g} m (q B C); where both should be the deck's width, one is wrong",
                      FlutterlabWarning, stacklevel=2)
    speeds = as_speeds(U)
    U_d = divergence_speed(modes, coefficients, rho)
    if speeds[-1] >= U_d:
        raise AnalysisInputError(f"buffeting: U = {speeds[-1]:g} m/s is at or above the divergence speed "
                                 f"U_d = {U_d:.5g} m/s of the mean wind (aerostatic stiffness from the slopes)")
    pk_table, _ = _onset_check(modes, speeds, rho, xi, aero)

    natural_f = omega / (2 * np.pi)
    if f_max is None:
        peaks = pk_table.loc[pk_table["converged"], "f_Hz"]
        f_max = 3.0 * max(natural_f.max(), peaks.max() if len(peaks) else 0.0)
    f_max = _validate.number(f_max, "f_max", "buffeting", AnalysisInputError)
    f_base = np.geomspace(1e-5 * f_max, f_max, int(n_base))
    f = _frequency_grid(speeds, f_base, pk_table, natural_f, int(n_peak))     # (N_U, N_f)
    Uc = speeds[:, None]

    problem = ModalProblem.of(run)
    w = 2 * np.pi * f
    try:
        C_ae, K_ae = aeroelastic_matrices(problem, np.broadcast_to(Uc, f.shape).ravel(), w.ravel())
    except ExtrapolationError as error:
        K = B_ref * w / Uc
        raise AnalysisInputError(
            f"buffeting needs the flutter derivatives at K = B omega / U from {K.min():.4g} to {K.max():.4g} "
            f"(the whole frequency axis, up to f_max = {f_max:.4g} Hz); {error}. Use a table with "
            f"extrapolate='hold' or 'linear', or table.extended_by(FlutterDerivatives.quasi_steady("
            f"coefficients))") from None
    n_U, n_f, m = f.shape[0], f.shape[1], omega.size
    shape = (n_U, n_f, m, m)
    wc = w[..., None, None]
    E = (-wc**2 * problem.mass + 1j * wc * (problem.damping - C_ae.reshape(shape))
         + (problem.stiffness - K_ae.reshape(shape)))
    H = np.linalg.inv(E)

    # modal load cross-spectral matrices
    ratio = f / Uc
    load = ModalLoad(modes, coefficients, wind, (ratio.min(), ratio.max()), subdivisions)
    J = load.at(ratio)
    S_u, S_w = wind.spectra(f, Uc)
    factor = (0.5 * rho * Uc * coefficients.B) ** 2 * np.abs(chi(f * coefficients.B / Uc)) ** 2
    S_Q = S_u[..., None, None] * J[0] + S_w[..., None, None] * J[1]
    if load.cross:
        S_uw = wind.cross(f, Uc)[..., None, None]
        S_Q = S_Q + S_uw * J[2] + np.conj(S_uw) * np.swapaxes(J[2], -1, -2)
    S_Q = factor[..., None, None] * S_Q
    S_y = H @ S_Q @ np.conj(np.swapaxes(H, -1, -2))                 # (N_U, N_f, m, m)

    F0, K_st = static_matrices(modes, coefficients)
    q = 0.5 * rho * speeds**2
    K_s = problem.stiffness
    y0 = np.linalg.solve(K_s[None] - q[:, None, None] * K_st[None], (q[:, None] * F0[None])[..., None])[..., 0]
    return BuffetingResult(
        modes=modes, speeds=speeds, frequencies=f, modal_psd=S_y, mean_modal=y0, pk=pk_table,
        inputs={**run.record, "rho": rho, "damping": xi, "admittance": admittance if isinstance(admittance, str)
                else "callable", "f_max": f_max, "divergence_speed": U_d, "subdivisions": _subdivisions(subdivisions),
                "critical": pk_table.attrs.get("critical")},
        keep_spectra=keep_spectra,
    )
