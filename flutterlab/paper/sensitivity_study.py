r"""The sensitivity study of notebook 07: which of the paper's 18 derivatives (Eq. 1) move the onset.

The general tools are :mod:`flutterlab.sensitivity` (exact first-order sensitivities of the onset
from one left eigenvector of the critical root of Eq. 14; :func:`~flutterlab.sensitivity.dropping`,
the 8- against the 18-derivative analysis) and :mod:`flutterlab.uncertainty` (scatter, Monte
Carlo).  This module knows the examples: the shipped inputs and their names, the analyses of the
study (the IABSE full bridge with one or two derivative sets, the cantilevered airfoil of section
4.1.1, the three-span bridge of section 4.1.2), and the tables the notebook shows and writes
(``sensitivity_*.csv``).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from ..fem import modal, read_model
from ..flutter.direct import rayleigh_modal_ratios
from ..modes import Modes
from ..sensitivity import NEGLECTED_BY_EIGHT, dropping, first_order_drop, leading, sensitivity
from ..uncertainty import FlutterAnalysis, monte_carlo, read_csv_with_std
from .sources import is_shipped
from .studies import INTERPOLATION_SCHEMES, reinterpolated
from .three_span import grid_range

#: The shipped inputs of the study, by parameter (under data/), and the shipped values the remarks are about.
SHIPPED_FILES = {"modes_file": "modes/full_bridge_modes.json", "derivatives_file": "derivatives/bb3_derivatives.csv",
                 "alternative_derivatives_file": "derivatives/storebaelt_derivatives.csv",
                 "cantilever_file": "models/cantilever_airfoil.json",
                 "three_span_file": "models/three_span_cable_stayed.json"}
SHIPPED_VALUES = {"rho": 1.22, "damping": 0.003, "three_span_modes": 30, "coefficient_of_variation": 0.05,
                  "mc_samples": 200, "seed": 2024}
#: The shipped derivative sets by their decks' names.
SET_NAMES = {"derivatives/bb3_derivatives.csv": "BB3", "derivatives/storebaelt_derivatives.csv": "Storebaelt"}
#: The cantilever (section 4.1.1: Theodorsen's forces, no structural damping) and the three-span bridge
#: (notebook 03: Rayleigh damping 0.3 % through V-S-1 and T-S-1, its K grid).
CANTILEVER = {"rho": 1.25, "damping": 0.0}
THREE_SPAN = {"rho": 1.25, "damping": 0.003, "n_K": 36}


def comparison_inputs(**given):
    """``(files, values)`` for :func:`~flutterlab.paper.decide_compare` from the notebook's parameters
    (those of :data:`SHIPPED_FILES` and :data:`SHIPPED_VALUES`); a skipped file (``""``) is named as such."""
    files = {given[name] or f"{name}=''": shipped for name, shipped in SHIPPED_FILES.items()}
    values = {name: (given[name], shipped) for name, shipped in SHIPPED_VALUES.items()}
    return files, values


def set_name(path) -> str:
    """The shipped sets by their decks' names, any other by its file name."""
    return next((name for shipped, name in SET_NAMES.items() if is_shipped(path, shipped)), Path(path).stem)


def read_sets(*paths):
    """``(sets, stds)``: ``{name: FlutterDerivatives}`` and ``{name: {derivative: std}}`` (the ``*_std``
    columns, if a file has them) of the files given (``""`` skipped), named by :func:`set_name`."""
    sets, stds = {}, {}
    for path in paths:
        if path:
            name = set_name(path)
            name = name if name not in sets else f"{name} (2)"
            sets[name], stds[name] = read_csv_with_std(path)
    return sets, stds


def analyses(modes_file, sets, rho, damping, cantilever_file="", three_span_file="", three_span_modes=30):
    """``(analyses, bridge_set)``: the study's :class:`~flutterlab.uncertainty.FlutterAnalysis` by name (the
    full bridge with each set; the cantilever's two-mode and direct analyses; the three-span bridge's
    multi-mode analysis with Rayleigh modal ratios), and ``{full-bridge analysis: its set's name}``."""
    bridge = "IABSE" if is_shipped(modes_file, SHIPPED_FILES["modes_file"]) else Path(modes_file).stem
    runs = {f"{bridge}, {name}": FlutterAnalysis(Modes.from_json(modes_file, d), rho=rho, damping=damping)
            for name, d in sets.items()}
    bridge_set = {f"{bridge}, {name}": name for name in sets}
    if cantilever_file:
        cantilever = read_model(cantilever_file)
        name = _model_name(cantilever_file, "cantilever")
        runs[f"{name}, 2 modes"] = FlutterAnalysis(modal(cantilever, 2), **CANTILEVER)
        runs[f"{name}, direct"] = FlutterAnalysis(cantilever, **CANTILEVER)
    if three_span_file:
        model = read_model(three_span_file)
        span = modal(model, three_span_modes)
        # notebook 03's grid: the paper's ends within the model's measured derivatives (any model's deck)
        K = np.geomspace(*grid_range(model), THREE_SPAN["n_K"])
        runs[f"{_model_name(three_span_file, 'three-span')}, {three_span_modes} modes"] = FlutterAnalysis(
            span, rho=THREE_SPAN["rho"], damping=rayleigh_modal_ratios(THREE_SPAN["damping"], span), K=K)
    return runs, bridge_set


def _model_name(path, shipped_name) -> str:
    """The shipped model of the parameter by the paper's name, any other by its file name."""
    shipped = {"cantilever": SHIPPED_FILES["cantilever_file"], "three-span": SHIPPED_FILES["three_span_file"]}
    return shipped_name if is_shipped(path, shipped[shipped_name]) else Path(path).stem


def sensitivities(results):
    """``(tables, elasticities, messages)``: the :func:`~flutterlab.sensitivity.sensitivity` table of each
    result that flutters, all of them in one frame (with ``analysis`` and ``U_f``: the CSV), and the
    solver's message of each that does not (an onset outside the range searched has nothing to differentiate)."""
    tables = {name: sensitivity(r) for name, r in results.items() if r.critical is not None}
    messages = {name: r.message for name, r in results.items() if r.critical is None}
    frames = [t.assign(analysis=name, U_f=t.attrs["U"]) for name, t in tables.items()]
    elasticities = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["analysis"])
    return tables, elasticities, messages


def leading_derivatives(tables, top=4) -> pd.DataFrame:
    """Per analysis: U_f, its ``top`` derivatives by |elasticity| (``"H3 -0.263"``), the sum of the 18
    and the elasticity to rho (the two are equal: scaling every derivative is scaling rho)."""
    rows = []
    for name, table in tables.items():
        scale = table[table["kind"] == "scale"].set_index("name")["elasticity"]
        ranked = leading(table, top=top)
        rows.append({"analysis": name, "U_f (m/s)": table.attrs["U"],
                     **{f"#{k + 1}": f"{d} {e:+.3f}" for k, (d, e) in enumerate(ranked.items())},
                     "sum of 18": scale.sum(), "rho": table.loc[table["kind"] == "rho", "elasticity"].iloc[0]})
    return pd.DataFrame(rows)


def structural(tables, threshold=0.01) -> pd.DataFrame:
    """The elasticities of the structural parameters (frequencies, masses, damping of each mode; rho,
    B) above ``threshold`` in magnitude, one row per analysis and parameter."""
    frames = [t.loc[t["kind"].isin(["omega", "mass", "damping", "rho", "B"]) & (t["elasticity"].abs() > threshold),
                    ["parameter", "elasticity"]].assign(analysis=name) for name, t in tables.items()]
    frame = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["analysis", "parameter", "elasticity"])
    return frame[["analysis", "parameter", "elasticity"]]


EIGHT_VS_18 = ["analysis", "U_f, 18 (m/s)", "U_f, 8 (m/s)", "change (m/s)", "first order (m/s)", "change %"]


def eight_vs_18(runs, tables, sets, bridge_set):
    """``(frame, messages)``: each full-bridge analysis that flutters, re-run without the ten derivatives
    an 8-derivative analysis neglects (:func:`~flutterlab.sensitivity.dropping`), against the first-order
    prediction; the messages of the re-runs that no longer flutter."""
    rows, messages = [], {}
    for name, set_ in bridge_set.items():
        if name not in tables:
            continue
        effect = dropping(runs[name], sets[set_], tables[name], NEGLECTED_BY_EIGHT)
        if not np.isfinite(effect["U_dropped"]):
            messages[name] = effect["message"]
        rows.append(dict(zip(EIGHT_VS_18, (name, effect["U"], effect["U_dropped"], effect["change"],
                                           effect["first_order"], effect["change_percent"]))))
    return pd.DataFrame(rows, columns=EIGHT_VS_18), messages


def each_dropped(tables, names) -> pd.DataFrame:
    """First-order change of U_f (m/s) when each of the ten alone is dropped: a row per analysis of ``names``."""
    frame = pd.DataFrame({name: first_order_drop(tables[name]) for name in names}).round(3) + 0.0  # no "-0.0"
    return frame.T.rename_axis("derivative").reset_index()


def flutter_Ured(table) -> float:
    """The onset's reduced velocity :math:`U_f / (f_f B) = 2\\pi / K_f`."""
    return 2 * np.pi / table.attrs["K"]


def top_points(table, top=8) -> pd.DataFrame:
    """The ``top`` measured points by |elasticity|: parameter, value, dU_dp, elasticity."""
    points = table[table["kind"] == "point"]
    ranked = points.reindex(points["elasticity"].abs().sort_values(ascending=False).index).head(top)
    return ranked[["parameter", "value", "dU_dp", "elasticity"]]


def plot_points(tables, names, derivatives=("H3", "A1", "A2", "A3")):
    """The elasticity of U_f to each measured point of ``derivatives`` against its Ured, one panel per
    analysis of ``names``, the flutter's Ured marked; the Figure."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 3.8), layout="constrained", sharey=True,
                             squeeze=False)
    axes = axes[0]
    for ax, name in zip(axes, names):
        points = tables[name][tables[name]["kind"] == "point"]
        for derivative in derivatives:
            rows = points[points["name"] == derivative]
            ax.plot(rows["Ured"], rows["elasticity"], "o-", label=derivative)
        ax.axvline(flutter_Ured(tables[name]), color="k", lw=0.8, ls=":", label="flutter Ured")
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_xlabel("measured point Ured = U/(fB)")
        ax.set_title(name)
    axes[0].set_ylabel("elasticity of U_f to the point's value")
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _onset_speed(result):
    return np.nan if result.critical is None else result.critical.U


def interpolation_schemes(runs, results, sets, bridge_set) -> pd.DataFrame:
    """U_f of each full-bridge analysis with its set's default interpolation (cubic splines in Ured)
    and re-interpolated by each of :data:`~flutterlab.paper.INTERPOLATION_SCHEMES`: one row per set."""
    rows = []
    for name, set_ in bridge_set.items():
        row = {"set": set_, "cubic spline in Ured (default)": _onset_speed(results[name])}
        for scheme in INTERPOLATION_SCHEMES:
            row[scheme] = _onset_speed(runs[name](reinterpolated(sets[set_], scheme)))
        rows.append(row)
    return pd.DataFrame(rows)


def spread(schemes) -> pd.Series:
    """(max - min) / default (%) of U_f over the schemes that find flutter, per set."""
    speeds = schemes.set_index("set")
    return (100 * (speeds.max(axis=1) - speeds.min(axis=1)) / speeds.iloc[:, 0]).round(2)


def local_monte_carlo(analysis, derivatives, std, n, seed, n_workers):
    """:func:`~flutterlab.uncertainty.monte_carlo` on a ``LocalCluster`` of ``n_workers`` in-process workers
    (``processes=False``: no network needed; on a cluster pass its ``Client`` to ``monte_carlo`` instead)."""
    from distributed import Client, LocalCluster

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # no network: dask warns that it cannot find an IP address
        warnings.simplefilter("ignore", UserWarning)     # and, on a shared machine, that its usual HTTP port is taken
        with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            return monte_carlo(analysis, derivatives, std, n, seed=seed, client=client, progress=False)
