r"""The design summary of a bridge in wind: the flutter margin and where each branch's damping crosses thresholds.

* **Flutter margin** ``U_f / U_ref`` against a reference speed ``U_ref`` (e.g. the design wind speed at
  deck level) and a required factor (``U_f >= factor U_ref``); ``U_f`` is the p-k onset
  (:func:`flutterlab.in_wind`, equal to the K sweep's to 1e-6).
* **Damping thresholds**: for every branch, the speeds at which its total (structural plus
  aerodynamic) p-k damping ratio crosses each threshold (0 and, e.g., 0.5 %), downward ("falls below")
  or upward ("rises above").  The p-k run covers ``n_speeds`` evenly spaced speeds up to
  ``U_max = beyond * max(U_f, factor U_ref)`` (the K sweep's ``U_f``, or the largest speed it searched);
  a crossing is interpolated linearly between the two speeds around it, except at the threshold 0,
  where it is the p-k onset refined by Brent's method (also where a grid speed lands on the onset itself).
  ``resolution`` is the grid step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import _validate
from ..errors import AnalysisInputError
from ..flutter import inputs
from ..flutter.multimode import multimode
from ..flutter.pk import in_wind, onset_table, searched
from ..flutter.result import limiting_branch
from .analysis import check_damped
from .static import divergence_speed

#: The default damping-ratio thresholds: zero (flutter or galloping) and 0.5 % of critical.
THRESHOLDS = (0.0, 0.005)
CROSSING_COLUMNS = ["branch", "mode", "threshold", "direction", "U", "f_Hz"]


@dataclass
class DesignSummary:
    """``U_ref``, ``factor``, ``U_f`` (None: no flutter up to ``U_max``), ``margin`` = U_f / U_ref (inf
    without flutter), ``met`` (margin >= factor), ``crossings`` (DataFrame: branch, mode, threshold,
    direction, U, f_Hz), ``thresholds``, ``U_max``, ``resolution`` (m/s) and the p-k ``table``."""

    U_ref: float
    factor: float
    U_f: float | None
    flutter_mode: str | None
    margin: float
    met: bool
    crossings: pd.DataFrame
    thresholds: tuple
    U_max: float
    resolution: float
    table: pd.DataFrame
    #: without an onset: the speed up to which every branch had p-k roots, and the branch that ends there
    U_shown: float = np.nan
    limiting_mode: str | None = None

    def lines(self) -> list[str]:
        """Plain lines for a console or a report."""
        if self.U_f is None:
            where = ("" if self.limiting_mode is None or self.U_shown >= self.U_max else
                     f" (every branch has p-k roots up to there; {self.limiting_mode} no further)")
            head = (f"flutter margin: no flutter up to {self.U_shown:.4g} m/s{where}, U / U_ref > "
                    f"{self.U_shown / self.U_ref:.3f} (U_ref = {self.U_ref:g} m/s); required factor {self.factor:g}: "
                    f"{'met' if self.met else 'NOT shown: search further'}")
        else:
            head = (f"flutter margin: U_f / U_ref = {self.U_f:.4g} / {self.U_ref:g} = {self.margin:.3f} "
                    f"(on {self.flutter_mode}); required factor {self.factor:g}: {'met' if self.met else 'NOT MET'}")
        lines = [head, f"damping thresholds ({', '.join(f'{100 * t:g} %' for t in self.thresholds)}), p-k up to "
                       f"{self.U_max:.4g} m/s every {self.resolution:.3g} m/s:"]
        if not len(self.crossings):
            lines.append("  no branch crosses a threshold in that range")
        for row in self.crossings.itertuples():
            lines.append(f"  {row.mode:<10} {row.direction} {100 * row.threshold:g} % at U = {row.U:.2f} m/s "
                         f"(f = {row.f_Hz:.4g} Hz)")
        return lines


def _crossings(table, thresholds, onsets):
    rows = []
    for branch, rows_b in table[table["converged"]].groupby("branch"):
        U = rows_b["U"].to_numpy(float)
        zeta = rows_b["damping_ratio"].to_numpy(float)
        f = rows_b["f_Hz"].to_numpy(float)
        mode = rows_b["mode"].iloc[0]
        for t in thresholds:
            d = zeta - t
            for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
                w = d[i] / (d[i] - d[i + 1])
                U_c, f_c = U[i] + w * (U[i + 1] - U[i]), f[i] + w * (f[i + 1] - f[i])
                if t == 0:  # the refined onset of this branch in the same interval
                    match = onsets[(onsets["branch"] == branch) & (onsets["U"] >= U[i]) & (onsets["U"] <= U[i + 1])]
                    if len(match) and np.isfinite(match["U"].iloc[0]):
                        U_c, f_c = float(match["U"].iloc[0]), float(match["f_Hz"].iloc[0])
                rows.append({"branch": int(branch), "mode": mode, "threshold": float(t),
                             "direction": "falls below" if d[i + 1] < 0 else "rises above", "U": U_c, "f_Hz": f_c})
    frame = pd.DataFrame(rows, columns=CROSSING_COLUMNS)
    return frame.sort_values(["U", "branch"]).reset_index(drop=True)


def design_settings(U_ref, factor=1.0, thresholds=THRESHOLDS, names=("U_ref", "factor", "thresholds"),
                    where="design_summary: "):
    """``(U_ref, factor, thresholds)`` of :func:`design_summary`, checked (the command line checks its
    options with it, ``names`` theirs, before an analysis runs): a positive speed and factor, and
    damping ratios of magnitude at most MAX_DAMPING_RATIO (0.5 is 50 %: a slip for 0.5 %)."""
    context = where.rstrip(": ") or "options"
    U_ref = _validate.number(U_ref, names[0], context, AnalysisInputError)
    factor = _validate.number(factor, names[1], context, AnalysisInputError)
    for name, value, unit in ((names[0], U_ref, " m/s"), (names[1], factor, "")):
        if value <= 0:
            raise AnalysisInputError(f"{where}{name} = {value:g}{unit} must be positive")
    levels = np.atleast_1d(_validate.numbers_array(thresholds, names[2], context, AnalysisInputError))
    if levels.ndim != 1:
        raise AnalysisInputError(f"{where}{names[2]} are damping ratios, one list of them, got {levels.tolist()}")
    for level in levels:
        if abs(level) > _validate.MAX_DAMPING_RATIO:
            raise AnalysisInputError(f"{where}{names[2]}: {level:g} is not a plausible damping ratio (above "
                                     f"{_validate.MAX_DAMPING_RATIO:g}); for {level:g} %, give {level / 100:g}")
    return U_ref, factor, levels


def design_summary(modes, U_ref, factor=1.0, thresholds=THRESHOLDS, use=None, rho=None, damping=None,
                   aero="consistent", n_speeds=120, beyond=1.1) -> DesignSummary:
    """The flutter margin against ``U_ref`` (m/s) and ``factor``, and each branch's damping thresholds.

    ``modes``, ``use``, ``rho``, ``damping``, ``aero`` as for :func:`flutterlab.multimode` (None: the
    modes' own rho and damping); ``thresholds`` damping ratios (0.005 for 0.5 %).  The module
    docstring states the speeds searched and the accuracy of the crossings.
    """
    U_ref, factor, levels = design_settings(U_ref, factor, thresholds)
    if not (_validate.is_integer(n_speeds) and n_speeds >= 2):
        raise AnalysisInputError(f"design_summary: n_speeds must be an integer >= 2, got {_validate.show(n_speeds)}")
    beyond = _validate.number(beyond, "beyond", "design_summary", AnalysisInputError)
    if beyond < 1:
        raise AnalysisInputError(f"design_summary: beyond = {beyond:g} must be >= 1 (the p-k runs to beyond times "
                                 "the larger of U_f and factor U_ref)")
    run = inputs.modal_run(modes, use=use, rho=rho, damping=damping, aero=aero)
    sweep = multimode(run.modes, rho=run.rho, damping=run.xi, aero=run.aero)
    U_top = sweep.critical.U if sweep.critical is not None else sweep.U_searched[1]
    U_max = beyond * max(U_top, factor * U_ref)
    speeds = np.linspace(U_max / n_speeds, U_max, int(n_speeds))
    table = in_wind(run.modes, speeds, rho=run.rho, damping=run.xi, aero=run.aero)
    critical, onsets = table.attrs.get("critical"), onset_table(table)
    U_f = None if critical is None else float(critical.U)
    mode = None if critical is None else critical.mode
    margin = np.inf if U_f is None else U_f / U_ref
    # without an onset, the factor is shown only up to the speed at which every branch has p-k roots
    # (a branch whose frequency leaves the derivative table is not searched beyond it)
    shown = U_max if U_f is None else U_f
    limiting = limiting_branch(searched(table)) if U_f is None else None
    if limiting is not None:
        shown = min(U_max, float(limiting["U_max"]))
    crossings = _crossings(table, sorted(set(levels.tolist())), onsets)
    return DesignSummary(U_ref=U_ref, factor=factor, U_f=U_f, flutter_mode=mode,
                         margin=float(margin), met=bool(shown >= factor * U_ref), crossings=crossings,
                         thresholds=tuple(sorted(set(levels.tolist()))), U_max=float(U_max),
                         resolution=float(speeds[1] - speeds[0]), table=table,
                         U_shown=float(shown), limiting_mode=None if limiting is None else str(limiting["mode"]))


def stable_speeds(modes, U, coefficients, rho=None, damping=None, use=None, aero="consistent", margin=0.97,
                  n_speeds=40):
    """``(speeds, limit)``: the speeds of ``U`` below ``margin`` times the lowest of the p-k onset (the first
    speed at which a converged branch has no positive damping, on ``n_speeds`` speeds up to max U) and the
    divergence speed of the mean wind -- those :func:`flutterlab.buffeting` can analyse."""
    run = inputs.modal_run(modes, use=use, rho=rho, damping=damping, aero=aero)
    U = np.sort(np.atleast_1d(np.asarray(U, dtype=float)))
    grid = np.union1d(np.linspace(U[-1] / n_speeds, U[-1], int(n_speeds)), U)
    table = in_wind(run.modes, grid, rho=run.rho, damping=run.xi, aero=run.aero)
    unstable = table[table["converged"] & (table["damping_ratio"] <= 0)]
    check_damped(unstable)
    critical = table.attrs.get("critical")
    limits = [divergence_speed(run.modes, coefficients, run.rho)]
    if critical is not None:
        limits.append(critical.U)
    if len(unstable):
        limits.append(float(unstable["U"].min()))
    limit = min(limits)
    return U[U < margin * limit], float(limit)
