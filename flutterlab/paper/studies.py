r"""Helpers of the example notebooks: what reproducing the paper's tables needs beyond the solvers.

* :func:`frequencies_by_label` -- natural frequencies matched to a paper's table by mode label;
* :func:`torsion_frequencies` -- closed forms of a clamped-free torsion rod: the continuum and
  ``N`` linear elements with consistent or lumped inertia (the explanation of Table 1's torsion rows);
* :func:`modal_coupling` -- the overlap of a vertical and a torsional mode shape, the factor
  by which a section model's two-mode analysis becomes a structure's;
* :func:`with_scaled_sections` -- a copy of a finite-element model with section properties scaled;
* :func:`region_labels` -- labels of the paper's Table 8 for a bridge with pylon and side-span modes
  (``HP-L-A-1``, ``SS-V-S-1``, ...): where the kinetic energy is, and the symmetry about its span;
* :func:`mode_combinations`, :func:`run_combinations`, :func:`combination_table` -- the mode
  combinations of the paper's Table 9 (first modes, fundamental modes, symmetric, antisymmetric, all);
* :func:`piecewise_linear`, :func:`reinterpolated` -- the same measured derivatives interpolated
  linearly, by PCHIP or by a spline in K instead of by cubic splines in Ured (a model-form
  uncertainty of sparse tables);
* :func:`onsets_against_damping`, :func:`solve_for_speed`, :func:`plot_onsets_against_damping` --
  a flutter onset as a function of the structural damping ratio, and the parameter (a damping
  ratio, a modal overlap) at which an analysis gives a printed speed (the three-span bridge's state 1);
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.interpolate import PchipInterpolator, make_interp_spline
from scipy.optimize import brentq

from .. import _validate
from .._generated import section_aero_basis
from ..conventions import DERIVATIVE_NAMES
from ..derivatives import FlutterDerivatives
from ..errors import AnalysisInputError, ModeSelectionError
from ..fem import Section, assemble, read_model
from ..fem.io import model_to_dict
from ..flutter import multimode
from ..flutter.result import limiting_branch
from ..modes.classification import energy_measures
from ..modes.quadrature import station_weights
from ..modes.shapes import COMPONENTS, DOMINANT, DeckShapes

TORSION_MASS_MODELS = ("continuum", "consistent", "lumped")
#: A motion component below this share of a mode's deck motion counts as absent (modal_coupling).
NEGLIGIBLE_SHARE = 1e-9


# ----------------------------------------------------------------------------- onsets and damping


def _onset(result):
    """``(U, omega)`` of a FlutterResult's (or a critical state's) onset; NaN when none."""
    critical = getattr(result, "critical", result)
    if critical is None:
        return np.nan, np.nan
    return float(critical.U), float(critical.omega)


def onsets_against_damping(analyses, dampings) -> pd.DataFrame:
    """Flutter onset of each analysis at each structural damping ratio.

    ``analyses`` maps a name to a callable ``xi -> FlutterResult`` (or its
    ``critical``); ``dampings`` are damping ratios (0.003 is 0.3 %).  Returns one row
    per ratio: ``damping %`` and, per analysis, ``U <name>`` and ``omega <name>``
    (NaN where the analysis finds no flutter in its range).
    """
    dampings = np.asarray(dampings, dtype=float)
    if dampings.ndim != 1 or dampings.size == 0 or np.any(~np.isfinite(dampings)) or np.any(dampings < 0):
        raise AnalysisInputError(f"onsets_against_damping: damping ratios must be finite and >= 0, got {_validate.show(dampings)}")
    rows = []
    for xi in dampings:
        row = {"damping %": 100 * xi}
        for name, analysis in analyses.items():
            row[f"U {name}"], row[f"omega {name}"] = _onset(analysis(float(xi)))
        rows.append(row)
    return pd.DataFrame(rows)


def solve_for_speed(analysis, U_target, bracket, xtol=1e-6):
    """The parameter ``x`` in ``bracket`` at which ``analysis(x)`` flutters at ``U_target`` (m/s).

    ``analysis`` maps ``x`` (a damping ratio, a modal overlap, ...) to a FlutterResult;
    the onset speed must be monotonic in ``x`` over the bracket (Brent's method).
    Raises a clear error when the bracket does not enclose ``U_target``.
    """
    def miss(x):
        U = _onset(analysis(x))[0]
        if not np.isfinite(U):
            raise AnalysisInputError(f"solve_for_speed: no flutter at parameter {_validate.show(x)}; narrow the bracket {bracket}")
        return U - U_target

    low, high = bracket
    ends = miss(low), miss(high)
    if np.sign(ends[0]) == np.sign(ends[1]):
        raise AnalysisInputError(
            f"solve_for_speed: the onsets at {low!r} and {high!r} ({ends[0] + U_target:.3f} and "
            f"{ends[1] + U_target:.3f} m/s) do not enclose {U_target} m/s")
    return float(brentq(miss, low, high, xtol=xtol))


def plot_onsets_against_damping(frame, printed=None, damping_printed=None):
    """Onset speed against damping ratio, one line per analysis of :func:`onsets_against_damping`.

    ``printed`` maps a label to a printed speed (m/s), drawn as a marker at
    ``damping_printed`` (a ratio) and as a thin horizontal line.  Returns the Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4.6), constrained_layout=True)
    names = [column[2:] for column in frame.columns if column.startswith("U ")]
    for name in names:
        ax.plot(frame["damping %"], frame[f"U {name}"], "o-", ms=4, label=name)
    markers = iter("sD^v<>")
    for label, U in (printed or {}).items():
        ax.axhline(U, color="0.75", lw=0.7, zorder=0)
        ax.plot([100 * damping_printed], [U], next(markers), color="k", mfc="none", ms=8, label=label)
    ax.set_xlabel("structural damping ratio (%)")
    ax.set_ylabel("flutter onset $U_f$ (m/s)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return fig


# ----------------------------------------------------------------------------- modes and tables

def frequencies_by_label(modes, labels) -> pd.Series:
    """``omega`` (rad/s) of the modes named ``labels`` (e.g. the shape column of Table 1), in that order.

    A label not among ``modes.labels`` raises :class:`~flutterlab.errors.ModeSelectionError`,
    which says which labels exist (compute more modes when a higher one is missing).
    """
    labels = [str(label) for label in labels]
    known = list(modes.labels)
    missing = [label for label in labels if label not in known]
    if missing:
        raise ModeSelectionError(
            f"no mode labelled {', '.join(missing)} among the {len(known)} computed ({', '.join(known)}); "
            "compute more modes"
        )
    omega = np.asarray(modes.omega, dtype=float)
    return pd.Series([omega[known.index(label)] for label in labels], index=pd.Index(labels, name="label"),
                     name="omega")


def torsion_frequencies(GJ, I_m, L, n_modes, n_elements=None, mass="continuum") -> np.ndarray:
    r"""The ``n_modes`` lowest circular frequencies (rad/s) of a clamped-free uniform torsion rod.

    With :math:`c^2 = GJ / I_m`, element length :math:`h = L / N` and
    :math:`\theta_n = (2n - 1)\pi / (2N)`:

    * ``"continuum"``: :math:`\omega_n = \frac{(2n-1)\pi}{2}\sqrt{GJ / (I_m L^2)}`;
    * ``"consistent"`` (N two-node linear elements, consistent inertia
      :math:`I_m h / 6\,[2, 1; 1, 2]`): :math:`\omega_n^2 = \frac{c^2}{h^2}\,\frac{6(1-\cos\theta_n)}{2+\cos\theta_n}`,
      an upper bound of the continuum's;
    * ``"lumped"`` (the same stiffness, inertia :math:`I_m h` lumped at the nodes, half at the
      free end): :math:`\omega_n = \frac{2c}{h}\sin\frac{\theta_n}{2}`, a lower bound.

    The discrete forms follow from the travelling-wave solution of the uniform chain,
    whose clamped-free boundary conditions select :math:`\theta_n`
    (e.g. Cook, Malkus and Plesha, *Concepts and Applications of FE Analysis*, 1989, section 11.3).
    """
    for name, value in (("GJ", GJ), ("I_m", I_m), ("L", L)):
        if not (np.isfinite(value) and value > 0):
            raise AnalysisInputError(f"torsion_frequencies: {name} must be positive, got {_validate.show(value)}")
    if mass not in TORSION_MASS_MODELS:
        raise AnalysisInputError(f"torsion_frequencies: mass={mass!r}; choose one of {list(TORSION_MASS_MODELS)}")
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise AnalysisInputError(f"torsion_frequencies: n_modes must be a positive integer, got {n_modes!r}")
    n = np.arange(1, n_modes + 1)
    if mass == "continuum":
        return (2 * n - 1) * np.pi / 2 * np.sqrt(GJ / (I_m * L**2))
    if not (isinstance(n_elements, (int, np.integer)) and n_elements >= n_modes):
        raise AnalysisInputError(
            f"torsion_frequencies: a chain of n_elements = {n_elements!r} elements has fewer than "
            f"n_modes = {n_modes} modes (give an integer n_elements >= n_modes)"
        )
    h = L / n_elements
    rate = np.sqrt(GJ / (I_m * h**2))
    theta = (2 * n - 1) * np.pi / (2 * n_elements)
    if mass == "consistent":
        return rate * np.sqrt(6 * (1 - np.cos(theta)) / (2 + np.cos(theta)))
    return 2 * rate * np.sin(theta / 2)


def modal_coupling(modes, vertical, torsional, kind="consistent") -> float:
    r"""Overlap :math:`\int\phi_h\phi_\alpha\,ds / \sqrt{\int\phi_h^2\,ds\int\phi_\alpha^2\,ds}` of two modes.

    ``vertical`` is the mode whose vertical motion :math:`\phi_h` is taken, ``torsional`` the
    one whose rotation :math:`\phi_\alpha` is (labels or 0-based indices).  The integrals are
    read off the modal aerodynamic bases (Eqs. 18-19): the basis of :math:`H_3^*` projected
    onto the pair is :math:`\int\phi_h\phi_\alpha\,ds` times its section value, those of
    :math:`H_4^*` and :math:`A_3^*` give the squares.  For a structure whose two modes are
    purely vertical and purely torsional with uniform mass, this is the ``coupling`` of
    :func:`flutterlab.flutter.classical.scanlan_two_mode` that turns the section's two-mode
    analysis into the structure's (1 for a section model).
    """
    pair = modes.select([vertical, torsional])
    term = pair.aero_terms(kind)[0]
    section = np.asarray(section_aero_basis(float(term.B)))
    index = {name: k for k, name in enumerate(DERIVATIVE_NAMES)}
    basis = np.asarray(term.basis)

    def integral(name, row, column, r, s):  # the projected basis over its section value
        return (basis[index[name], r, s] / section[index[name], row, column]).real

    B2 = float(term.B) ** 2
    for r, (component, name) in enumerate((("vertical motion", "H4"), ("rotation", "A3"))):
        # squares of h, p and B alpha of mode r on the deck: its component must not be negligible
        squares = {"H4": integral("H4", 0, 0, r, r), "P4": integral("P4", 1, 1, r, r),
                   "A3": B2 * integral("A3", 2, 2, r, r)}
        if squares[name] <= NEGLIGIBLE_SHARE * sum(squares.values()):
            raise ModeSelectionError(f"modal_coupling: mode {pair.labels[r]} has no {component} on the deck")
    hh = integral("H4", 0, 0, 0, 0)
    aa = integral("A3", 2, 2, 1, 1)
    ha = integral("H3", 0, 2, 0, 1)
    return float(ha / np.sqrt(hh * aa))


def with_scaled_sections(model, **factors):
    """A copy of ``model`` with every beam section's properties multiplied, e.g. ``J=0.1, mass_inertia=0.1``.

    Keys are :class:`flutterlab.fem.Section` fields (E, G, area, I_vertical, I_lateral, J,
    mass, mass_inertia); the copy goes through the model's JSON form, so it is what a user
    editing the model file would get.
    """
    fields = set(Section.__dataclass_fields__)
    unknown = sorted(set(factors) - fields)
    if unknown:
        raise AnalysisInputError(f"with_scaled_sections: unknown section properties {unknown}; use {sorted(fields)}")
    for name, factor in factors.items():
        if not (np.isfinite(factor) and factor > 0):
            raise AnalysisInputError(f"with_scaled_sections: factor {name}={factor!r} must be positive")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scaled_model.json"
        data = model_to_dict(model, path.parent, description="scaled copy (flutterlab.paper)")
        for section in data["sections"].values():
            for name, factor in factors.items():
                section[name] = section[name] * factor
        path.write_text(json.dumps(data), encoding="utf-8")
        return read_model(path)


# ----------------------------------------------------------------------------- region labels (Table 8)

def _deck_axis_in_plan(asm) -> np.ndarray:
    """The unit vector in plan (z = 0) from the first deck node to the last, signed so that its larger
    component is positive: ``xyz @ axis`` is x on a deck laid along x (either way), y on one along y."""
    stations = asm.deck_stations()
    chord = stations[["x", "y"]].to_numpy(dtype=float)
    chord = chord[-1] - chord[0]
    if not np.any(chord):
        raise AnalysisInputError("region_labels: the deck's first and last nodes coincide in plan; the spans "
                                 "are positions along the deck's axis, which it does not have")
    chord = chord / np.linalg.norm(chord)
    chord = chord if chord[np.argmax(np.abs(chord))] > 0 else -chord
    return np.array([chord[0], chord[1], 0.0])


def _node_regions(model, axis, main_span, side_spans, pylons, tolerance=1e-6) -> dict[int, str]:
    """Region of every node: "" (main-span deck), a side-span prefix, a pylon prefix, or "other".

    Deck nodes go by their position along ``axis``, the deck's in plan (:func:`_deck_axis_in_plan`); rigid-link
    slaves (stay anchorages) follow their master; every other node belongs to the pylon whose position
    it shares (to ``tolerance`` of the span)."""
    asm = assemble(model)
    deck_nodes = set(int(n) for n in asm.deck_stations()["node"])
    span = max(abs(main_span[1] - main_span[0]), 1.0)
    region = {}
    for node, xyz in model.nodes.items():
        master = node
        while master in model.rigid_links:
            master = model.rigid_links[master]
        x = float(np.asarray(model.nodes[master], dtype=float) @ axis)
        if master in deck_nodes:
            inside = [name for name, (a, b) in side_spans.items() if min(a, b) - tolerance * span <= x
                      <= max(a, b) + tolerance * span and not (min(main_span) <= x <= max(main_span))]
            region[node] = inside[0] if inside else ""
        else:
            near = [name for name, xp in pylons.items() if abs(x - xp) <= 1e-3 * span]
            region[node] = near[0] if near else "other"
    return region


def _mirror_correlation(s, f, weights):
    """Correlation of f(s) with its mirror image about the middle of the range of s (-1..1)."""
    order = np.argsort(s)
    ss, ff = s[order], f[order]
    mirrored = np.interp(ss[0] + ss[-1] - ss, ss, ff)
    w = weights[order]
    norm = np.sqrt(np.sum(w * ff * ff) * np.sum(w * mirrored * mirrored))
    return float(np.sum(w * ff * mirrored) / norm) if norm > 0 else np.nan


def region_labels(modes, model, main_span, side_spans, pylons) -> pd.DataFrame:
    r"""Labels of the paper's Table 8 for FE modes of a cable-stayed bridge: ``[prefix-]X-S|A-n``.

    ``main_span`` = (x_start, x_end) of the main span; ``side_spans`` = {prefix: (x_start, x_end)},
    e.g. ``{"LS": (0, 272), "SS": (782, 1004)}``; ``pylons`` = {prefix: x}, e.g. ``{"HP": 272}``.  The
    positions are along the deck's axis in plan: x on a deck laid along x, y on one along y, the
    projection on the deck's chord at any other angle (:func:`_deck_axis_in_plan`).
    For each mode the kinetic energy :math:`\phi_i (M \phi)_i` is summed by region (the main-span
    deck, each side span's deck, each pylon; stay anchorages count with the deck node they are linked
    to, the stays' lumped mass with their end nodes).  The prefix is the region holding most of it
    (none for the main span) among the deck spans, or a pylon's when that pylon holds more than
    half of it.  The letter is the dominant deck motion in that span (V, L, T as in
    :func:`flutterlab.modes.classification.energy_measures`), or for a pylon its dominant motion:
    across the bridge (L), along it or vertically (V), rotations (T).  S or A is the sign of the
    correlation of that component (for a pylon mode: of the deck's) with its mirror image about the
    middle of its span (the main span for main-span and pylon modes).  The ordinal counts each
    (prefix, letter, symmetry) class in order of frequency.  Returns label, region, dominant,
    symmetry (S/A for main-span modes only, so that Table 9's "symmetric modes" are the paper's),
    ordinal, mirror_correlation and the energy share of each region.
    """
    if modes.shapes is None:
        raise ModeSelectionError("region_labels: the modes carry no FE shapes (use flutterlab.fem.modal)")
    asm = assemble(model)
    full = asm.expand(modes.shapes)
    inertial = np.asarray(asm.M_full @ full)
    energy = full * inertial  # (6 n_nodes, m)
    axis = _deck_axis_in_plan(asm)
    across = np.cross([0.0, 0.0, 1.0], axis)  # for a pylon's motion: horizontal, normal to the deck's axis
    region_of = _node_regions(model, axis, main_span, side_spans, pylons)
    names = [""] + list(side_spans) + list(pylons)
    node_region = np.array([region_of[node] for node in asm.node_ids], dtype=object)
    row_region = np.repeat(node_region, 6)
    shares = {name: energy[row_region == name].sum(axis=0) for name in names}
    total = sum(shares.values())
    shares = {name: value / total for name, value in shares.items()}
    deck = modes.deck_shapes
    x = deck.xyz @ axis
    node_of_row = np.arange(full.shape[0]) // 6
    spans = {"": main_span, **side_spans}
    rows, counts = [], {}
    for r in np.argsort(modes.omega, kind="stable"):
        # a pylon mode is one whose pylon holds most of the energy; otherwise the deck span with most
        decks = [""] + list(side_spans)
        region = next((name for name in pylons if shares[name][r] > 0.5),
                      max(decks, key=lambda name: shares[name][r]))
        span = spans.get(region, main_span)
        inside = (x >= min(span) - 1e-9) & (x <= max(span) + 1e-9)
        sub = DeckShapes(s=deck.s[inside], h=deck.h[inside, r:r + 1], p=deck.p[inside, r:r + 1],
                         alpha=deck.alpha[inside, r:r + 1], deck=deck.deck[inside],
                         mass=None if deck.mass is None else deck.mass[inside],
                         inertia=None if deck.inertia is None else deck.inertia[inside])
        if region in pylons:
            rows_p = np.flatnonzero(row_region == region)
            # the translations' energy across the bridge and the rest of it (along it and vertical), and the
            # rotations': by the deck's axis in plan, not by global x and y
            first = 6 * np.unique(node_of_row[rows_p])[:, None] + np.arange(3)      # (pylon nodes, 3)
            lateral = float(np.sum((full[first, r] @ across) * (inertial[first, r] @ across)))
            translation = float(energy[first, r].sum())
            rotation = float(energy[rows_p[(rows_p % 6) >= 3], r].sum())
            letter = "L" if lateral >= max(translation - lateral, rotation) else (
                "V" if translation - lateral >= rotation else "T")
        else:
            letter = DOMINANT[int(np.argmax(energy_measures(sub, modes.B_ref or 0.0)[:, 0]))]
        component = COMPONENTS[DOMINANT.index(letter)]
        corr = _mirror_correlation(sub.s, getattr(sub, component)[:, 0], station_weights(sub.s, sub.deck))
        symmetry = "S" if not corr < 0 else "A"
        key = (region, letter, symmetry)
        counts[key] = counts.get(key, 0) + 1
        label = "-".join(part for part in (region, letter, symmetry, str(counts[key])) if part)
        rows.append({"mode": r + 1, "label": label, "region": region, "dominant": letter,
                     "symmetry": symmetry if region == "" else "", "ordinal": counts[key],
                     "mirror_correlation": corr,
                     **{f"energy_{name or 'main'}": shares[name][r] for name in names}})
    return pd.DataFrame(rows).sort_values("mode").set_index("mode")


# ----------------------------------------------------------------------------- mode combinations

def _fundamental(table, dominant, symmetric_only=True):
    rows = table[table["dominant"] == dominant]
    if symmetric_only and (table["symmetry"] == "S").any():
        rows = rows[rows["symmetry"] == "S"]
    if rows.empty:
        return None
    return rows.sort_values("omega")["label"].iloc[0]


def fundamental_labels(modes) -> dict[str, str | None]:
    """``{"L": label, "V": label, "T": label}``: the lowest (symmetric, where symmetry is defined)
    lateral, vertical and torsional mode of ``modes`` by its classification; None where there is none."""
    return {dominant: _fundamental(modes.table, dominant) for dominant in ("L", "V", "T")}


def mode_combinations(modes) -> dict[str, list[str]]:
    """The mode combinations of the paper's Table 9, by label, for a set of bridge modes.

    First two modes; the fundamental (lowest symmetric) lateral and torsional modes; the
    fundamental vertical and torsional; the fundamental lateral, vertical and torsional;
    the symmetric modes; the antisymmetric modes; all modes.  A combination whose modes do
    not exist (e.g. no lateral mode) is left out.
    """
    table = modes.table
    labels = list(modes.labels)
    L, V, T = fundamental_labels(modes).values()
    combinations = {"first 2 modes": labels[:2]}
    for name, members in (("fundamental lateral + torsional", (L, T)),
                          ("fundamental vertical + torsional", (V, T)),
                          ("fundamental lateral + vertical + torsional", (L, V, T))):
        if all(m is not None for m in members):
            combinations[name] = sorted(members, key=labels.index)
    for name, symmetry in (("symmetric modes", "S"), ("antisymmetric modes", "A")):
        chosen = list(table.loc[table["symmetry"] == symmetry, "label"])
        if chosen:
            combinations[name] = chosen
    combinations[f"all {len(labels)} modes"] = labels
    return combinations


def run_combinations(modes, combinations, **multimode_options) -> dict:
    """``{name: FlutterResult}``: :func:`flutterlab.flutter.multimode` on each combination."""
    return {name: multimode(modes, use=list(use), **multimode_options) for name, use in combinations.items()}


def critical_row(result, **fields) -> dict:
    """``fields`` and the critical state of a :class:`~flutterlab.flutter.FlutterResult` as one table row:
    U_f, omega_f, K_f, the fluttering branch, and the outcome ("flutter" or the solver's message,
    e.g. no flutter in the range searched, with NaN for the numbers)."""
    c = result.critical
    return {**fields, "U_f": np.nan if c is None else c.U, "omega_f": np.nan if c is None else c.omega,
            "K_f": np.nan if c is None else c.K, "branch": "" if c is None else c.mode,
            "outcome": "flutter" if c is not None else result.message}


def describe_critical(critical) -> str:
    """``"U_f = ... m/s, omega_f = ... rad/s"`` of a critical state, or that there is none in the range searched."""
    if critical is None:
        return "no flutter in the range searched"
    return f"U_f = {critical.U:.3f} m/s, omega_f = {critical.omega:.4f} rad/s"


def combination_table(modes, combinations, results) -> pd.DataFrame:
    """One row per combination: modes (numbers from 1 and labels), U_f, omega_f, K_f, both refined and
    interpolated, the fluttering branch; NaN and the solver's message where there is no flutter."""
    labels = list(modes.labels)
    rows = []
    for name, use in combinations.items():
        result = results[name]
        c = result.critical
        numbers = ",".join(str(labels.index(u) + 1) for u in use)
        rows.append({
            "combination": name, "modes": numbers, "labels": " ".join(use),
            "U_f": np.nan if c is None else c.U, "omega_f": np.nan if c is None else c.omega,
            "K_f": np.nan if c is None else c.K,
            "U_interp": np.nan if c is None else c.U_interp,
            "omega_interp": np.nan if c is None else c.omega_interp,
            "branch": "" if c is None else c.mode,
            "outcome": "flutter" if c is not None else _no_flutter_outcome(result),
        })
    return pd.DataFrame(rows)


def _no_flutter_outcome(result) -> str:
    """A table cell for an analysis without flutter: up to which speed every branch was searched
    (``result.searched``; the full statement is ``result.message``)."""
    limiting = limiting_branch(result.searched)
    if limiting is None:
        return result.message
    every, some = float(limiting["U_max"]), float(result.searched["U_max"].max())
    return (f"no flutter found: every branch searched up to {every:.4g} m/s"
            + (f", some to {some:.4g}" if some > 1.001 * every else ""))


# ----------------------------------------------------------------------------- derivatives

def piecewise_linear(derivatives, subdivisions=24):
    """The same measured derivatives, each interpolated linearly in Ured between its measured points.

    Tabulated at ``subdivisions`` points per measured interval of each derivative (its own
    measured range; empty cells elsewhere) and read back through
    :meth:`FlutterDerivatives.from_frame`, whose cubic spline through such dense samples of a
    polyline departs from it only next to the kinks.  The extrapolation policy is kept.
    """
    return reinterpolated(derivatives, "linear", subdivisions)


#: Interpolation schemes of :func:`reinterpolated`: the measured points joined by straight lines
#: in Ured, by a monotone cubic (PCHIP, Fritsch and Carlson 1980) in Ured, or by a cubic spline in K.
INTERPOLATION_SCHEMES = ("linear", "pchip", "spline in K")


def _scheme(name, ured, values):
    if name == "linear":
        return lambda u: np.interp(u, ured, values)
    if name == "pchip":
        return PchipInterpolator(ured, values)
    K = 2 * np.pi / ured[::-1]
    spline = make_interp_spline(K, values[::-1], k=3)
    return lambda u: spline(2 * np.pi / u)


def reinterpolated(derivatives, scheme="linear", subdivisions=24):
    """The same measured points under another interpolation scheme (:data:`INTERPOLATION_SCHEMES`).

    Each derivative's interpolant is tabulated at ``subdivisions`` points per measured interval
    (its own range) and read back by :meth:`FlutterDerivatives.from_frame`, whose cubic spline
    through such dense samples follows the scheme to a small fraction of the scheme's differences
    (it departs from a polyline only next to its kinks).  The extrapolation policy is kept: the
    model-form uncertainty of the interpolation, measured by re-running an analysis on each.
    """
    if derivatives.is_analytic:
        raise AnalysisInputError("reinterpolated: an analytic set has no measured points to interpolate")
    if scheme not in INTERPOLATION_SCHEMES:
        raise AnalysisInputError(f"reinterpolated: scheme {scheme!r}; use one of {list(INTERPOLATION_SCHEMES)}")
    if not (isinstance(subdivisions, (int, np.integer)) and subdivisions >= 1):
        raise AnalysisInputError(f"reinterpolated: subdivisions must be a positive integer, got {subdivisions!r}")
    measured = {}
    for name in DERIVATIVE_NAMES:
        K, values = derivatives.measured(name)
        if K.size:
            ured = 2 * np.pi / K
            order = np.argsort(ured)
            measured[name] = (ured[order], values[order])
    t = np.arange(subdivisions) / subdivisions
    grid = np.unique(np.concatenate([
        np.append((u[:-1, None] + np.diff(u)[:, None] * t[None, :]).ravel(), u[-1]) for u, _ in measured.values()
    ]))
    frame = pd.DataFrame({"Ured": grid})
    for name, (ured, values) in measured.items():
        inside = (grid >= ured[0]) & (grid <= ured[-1])
        column = np.full(grid.size, np.nan)
        column[inside] = _scheme(scheme, ured, values)(grid[inside])
        frame[name] = column
    missing = "zero" if len(measured) < len(DERIVATIVE_NAMES) else "error"
    label = "piecewise linear" if scheme == "linear" else scheme
    return FlutterDerivatives.from_frame(frame, missing=missing, extrapolate=derivatives.extrapolate,
                                         name=f"{derivatives.name}, {label}")
