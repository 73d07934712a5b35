"""The result of :func:`flutterlab.buffeting`: RMS, spectra, mean and peak responses, plots."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import AnalysisInputError
from .peak import DEFAULT_DURATION, checked_duration, davenport_peak_factor

#: Output DOFs, in the order of the tables' columns (m, m, rad).
DOFS = ("p", "h", "alpha")


def _integrate(f, S):
    """Trapezoidal integral over the last frequency axis of S (N_U, N_f, ...) plus the rectangle [0, f_0]."""
    df = np.diff(f, axis=1)
    shape = df.shape + (1,) * (S.ndim - 2)
    inner = 0.5 * (S[:, 1:] + S[:, :-1]) * df.reshape(shape)
    return inner.sum(axis=1) + S[:, 0] * f[:, :1].reshape((f.shape[0],) + (1,) * (S.ndim - 2))


def station_coordinates(deck):
    """``(x, s)`` of the deck stations: the global x coordinate (s where the stations have no
    positions), and s, the distance along the deck."""
    s = np.asarray(deck.s, dtype=float)
    return (np.asarray(deck.xyz, dtype=float)[:, 0] if deck.xyz is not None else s), s


def midspan_station(s, decks) -> int:
    """The station of the first deck nearest the middle of its length (by s, the distance along the
    deck: a bridge laid along y, or at any angle in plan, has its midspan where one laid along x has)."""
    decks = np.asarray(decks)
    first = np.flatnonzero(decks == decks[0])
    along = np.asarray(s, dtype=float)[first]
    return int(first[np.argmin(np.abs(along - 0.5 * (along.min() + along.max())))])


class BuffetingResult:
    """RMS (``.rms``), mean (``.mean``) and peak (``.peak()``) responses at every deck station and speed.

    ``.rms``: DataFrame with one row per (U, node): ``U, node, x, s, p, h, alpha`` (m, m, rad), where x is
    the station's global x coordinate (s where the stations have no positions) and s its distance along
    the deck -- the deck's own coordinate, whatever its direction in plan;
    ``.mean``: the same columns for the mean-wind static response; ``.spectra(node)``: the one-sided
    response PSD of each DOF (per Hz); ``.modal_rms``: the modal standard deviations;
    ``.convergence``: the largest relative change of an RMS when every other frequency is dropped;
    ``.pk``: the p-k table used to place the frequencies (and check the onset); ``.inputs``.
    """

    def __init__(self, modes, speeds, frequencies, modal_psd, mean_modal, pk, inputs, keep_spectra=True):
        self.modes = modes
        self.speeds = speeds
        self.frequencies = frequencies
        self.pk = pk
        self.inputs = inputs
        deck = modes.deck_shapes
        self.shapes = np.stack([deck.p, deck.h, deck.alpha], axis=1).astype(float)  # (n, 3, m)
        n = self.shapes.shape[0]
        self.nodes = np.asarray(deck.node) if deck.node is not None else np.arange(n)
        self.x, self.s = station_coordinates(deck)
        self._deck = np.asarray(deck.deck)
        S = modal_psd.real  # the variances need the real (co-spectral) part only
        self.modal_covariance = _integrate(frequencies, S)                                   # (N_U, m, m)
        self.modal_second_moment = _integrate(frequencies, (frequencies**2)[..., None, None] * S)
        coarse = _integrate(frequencies[:, ::2], S[:, ::2])
        self.modal_psd = modal_psd if keep_spectra else None
        self.mean_modal = mean_modal
        variance = self._nodal(self.modal_covariance)
        coarse_variance = self._nodal(coarse)
        rms = np.sqrt(np.maximum(variance, 0.0))
        scale = rms.max(axis=1, keepdims=True)  # per speed and DOF: changes relative to the largest RMS
        with np.errstate(invalid="ignore", divide="ignore"):
            change = np.abs(np.sqrt(np.maximum(coarse_variance, 0)) - rms) / np.where(scale > 0, scale, 1)
        self.convergence = float(np.nanmax(change))
        self._variance, self._m2 = variance, self._nodal(self.modal_second_moment)
        self.rms = self._frame(rms)
        self.mean = self._frame(np.einsum("nim,um->uni", self.shapes, mean_modal))
        self.modal_rms = pd.DataFrame(np.sqrt(np.maximum(np.diagonal(self.modal_covariance, axis1=1, axis2=2), 0)),
                                      index=pd.Index(speeds, name="U"), columns=list(modes.labels))

    def _nodal(self, modal):
        """``phi V phi^T`` diagonals at every station: (N_U, n, 3)."""
        return np.einsum("nim,umk,nik->uni", self.shapes, modal, self.shapes)

    def _frame(self, values):
        n_U, n = values.shape[0], values.shape[1]
        frame = pd.DataFrame({"U": np.repeat(self.speeds, n), "node": np.tile(self.nodes, n_U),
                              "x": np.tile(self.x, n_U), "s": np.tile(self.s, n_U)})
        for i, dof in enumerate(DOFS):
            frame[dof] = values[:, :, i].ravel()
        return frame

    def _station(self, node):
        if node is None:
            return midspan_station(self.s, self._deck)
        match = np.flatnonzero(self.nodes == node)
        if match.size == 0:
            raise AnalysisInputError(f"buffeting result: no deck node {node!r}; nodes are {self.nodes[:5].tolist()}"
                                     f"{' ...' if self.nodes.size > 5 else ''}")
        return int(match[0])

    def spectra(self, node=None) -> pd.DataFrame:
        """One-sided response PSD (per Hz) of p, h, alpha at ``node`` (default midspan): one row per (U, f)."""
        if self.modal_psd is None:
            raise AnalysisInputError("buffeting result: spectra were not kept (keep_spectra=False)")
        phi = self.shapes[self._station(node)]                                   # (3, m)
        S = np.einsum("im,ufmk,ik->ufi", phi, self.modal_psd, phi).real
        f = self.frequencies
        frame = pd.DataFrame({"U": np.repeat(self.speeds, f.shape[1]), "f_Hz": f.ravel()})
        for i, dof in enumerate(DOFS):
            frame[f"S_{dof}"] = S[:, :, i].ravel()
        return frame

    def peak(self, duration=DEFAULT_DURATION) -> pd.DataFrame:
        """Expected extremes over ``duration`` s: ``mean +/- g sigma`` with Davenport's peak factor g.

        Columns U, node, x, s and, per DOF, ``{dof}_max``, ``{dof}_min`` and the peak factor ``g_{dof}``.
        """
        duration = checked_duration(duration)
        with np.errstate(invalid="ignore", divide="ignore"):
            nu = np.sqrt(np.where(self._variance > 0, self._m2 / self._variance, 0.0))
        g = davenport_peak_factor(nu, duration)
        sigma = np.sqrt(np.maximum(self._variance, 0))
        frame = self.rms[["U", "node", "x", "s"]].copy()
        for i, dof in enumerate(DOFS):
            mean = self.mean[dof].to_numpy()
            frame[f"{dof}_max"] = mean + (g * sigma)[:, :, i].ravel()
            frame[f"{dof}_min"] = mean - (g * sigma)[:, :, i].ravel()
            frame[f"g_{dof}"] = g[:, :, i].ravel()
        frame.attrs["duration"] = float(duration)
        return frame

    def at(self, node=None) -> pd.DataFrame:
        """The rows of :attr:`rms` at deck ``node`` (default: midspan, the station of the first deck nearest
        the middle of its length), one per speed."""
        return self.rms[self.rms["node"] == self.nodes[self._station(node)]].reset_index(drop=True)

    def plot(self, node=None):
        """RMS against U at ``node`` (default midspan) and, on a deck of more than one station, along
        the deck (against s, one line per deck and speed) at every U (the speeds' legend outside the
        panels); returns the Figure.  A section model has one station, so only the first row; a DOF no mode
        moves (a 2-DOF section's p) is said so in its panels."""
        import matplotlib.pyplot as plt

        station = self._station(node)
        along = self.nodes.size > 1
        fig, axes = plt.subplots(2 if along else 1, 3, figsize=(12, 6 if along else 3.4), constrained_layout=True,
                                 squeeze=False)
        units = {"p": "m", "h": "m", "alpha": "rad"}
        at = self.rms[self.rms["node"] == self.nodes[station]]
        for i, dof in enumerate(DOFS):
            axes[0, i].set(xlabel="U (m/s)", ylabel=f"RMS {dof} ({units[dof]})", title=f"node {self.nodes[station]}")
            if not (self.rms[dof] > 0).any():  # a DOF the modes do not move (a 2-DOF section's p): said, not drawn
                for axis in axes[:, i]:
                    axis.text(0.5, 0.5, f"no {dof} response", ha="center", transform=axis.transAxes)
                    axis.set(xticks=[], yticks=[])
                if along:
                    axes[1, i].set(xlabel="s, along the deck (m)", title="along the deck")
                continue
            axes[0, i].plot(at["U"], at[dof], "o-")
            if along:
                for U, rows in self.rms.groupby("U"):
                    line = None
                    for deck in np.unique(self._deck):  # decks side by side each have their own s
                        on = np.tile(self._deck, len(self.speeds))[rows.index] == deck
                        line, = axes[1, i].plot(rows["s"][on], rows[dof][on], color=None if line is None else
                                                line.get_color(), label=None if line is not None else f"{U:g} m/s")
                axes[1, i].set(xlabel="s, along the deck (m)", ylabel=f"RMS {dof} ({units[dof]})",
                               title="along the deck")
        with_lines = [axis for axis in axes[1] if axis.get_lines()] if along else []
        if with_lines:
            fig.legend(*with_lines[0].get_legend_handles_labels(), loc="outside right lower", fontsize="small",
                       title="U")
        return fig

    def in_wind_peaks(self) -> pd.DataFrame:
        """The p-k in-wind roots at the analysed speeds (converged, damped): U, branch, mode, f_Hz,
        damping_ratio -- where the response spectra peak."""
        table = self.pk[np.isin(self.pk["U"], self.speeds) & self.pk["converged"]]
        table = table[table["damping_ratio"] > 0]
        return table[["U", "branch", "mode", "f_Hz", "damping_ratio"]].reset_index(drop=True)

    def plot_spectra(self, node=None, peaks=True):
        """The one-sided response PSD of p, h, alpha at ``node`` (default midspan), one line per speed;
        ``peaks``: a dot on each curve at every p-k in-wind frequency (:meth:`in_wind_peaks`)."""
        import matplotlib.pyplot as plt

        spectra = self.spectra(node)
        marks = self.in_wind_peaks() if peaks else None
        fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
        units = {"p": "m^2/Hz", "h": "m^2/Hz", "alpha": "rad^2/Hz"}
        where = f"node {self.nodes[self._station(node)]}"
        for axis, dof in zip(axes, DOFS):
            if not (spectra[f"S_{dof}"] > 0).any():  # a DOF the modes do not move (a 2-DOF section's p)
                axis.text(0.5, 0.5, f"no {dof} response", ha="center", transform=axis.transAxes)
                axis.set(xlabel="f (Hz)", title=f"{dof}, {where}")
                continue
            for U, rows in spectra.groupby("U"):
                f, S = rows["f_Hz"].to_numpy(), rows[f"S_{dof}"].to_numpy()
                line, = axis.loglog(f, S, lw=1, label=f"{U:g} m/s")
                if marks is not None:
                    f_k = marks.loc[marks["U"] == U, "f_Hz"].to_numpy()
                    axis.plot(f_k, np.interp(f_k, f, S), "o", ms=3, color=line.get_color())
            positive = spectra[f"S_{dof}"][spectra[f"S_{dof}"] > 0]
            if len(positive):
                axis.set_ylim(positive.max() * 1e-8, positive.max() * 3)
            axis.set(xlabel="f (Hz)", ylabel=f"S_{dof} ({units[dof]})", title=f"{dof}, {where}",
                     xlim=(1e-3 * spectra["f_Hz"].max(), spectra["f_Hz"].max()))
        with_lines = [axis for axis in axes if axis.get_lines()]  # a 2-DOF section has no p lines to label
        if with_lines:
            fig.legend(*with_lines[0].get_legend_handles_labels(), loc="outside right upper", fontsize="small",
                       title="U")
        if peaks:
            fig.suptitle("response spectra; dots: the p-k in-wind frequencies", fontsize="medium")
        return fig

    def __repr__(self):
        return (f"BuffetingResult({len(self.speeds)} speeds {self.speeds.min():g}..{self.speeds.max():g} m/s, "
                f"{len(self.nodes)} nodes, {self.frequencies.shape[1]} frequencies per speed, "
                f"convergence {self.convergence:.1e})")
