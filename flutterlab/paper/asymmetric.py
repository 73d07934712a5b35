r"""The asymmetric cable-stayed bridge of the paper's section 4.2 (New Millennium bridge): Tables 8 and 9.

Notebook 04 runs the paper's analyses on a *reconstructed* model
(``data/models/asymmetric_cable_stayed.json``, its assumptions in
``data/models/asymmetric_cable_stayed.md``) with stand-in derivatives; this module holds what it
needs beyond the solvers and :mod:`.studies`:

* the paper's counts of its model and the shipped analysis' parameters (:data:`PAPER_COUNTS`,
  :data:`SHIPPED_VALUES`): what ``compare`` is decided on;
* **Table 8** -- the natural frequencies matched to the paper's by label
  (:func:`table_8_side_by_side`, :func:`table_8_summary`) and the comparison rows, regression rows
  with their notes (:data:`TABLE_8_MODES`, :func:`table_8_rows`);
* **Table 9** -- the mode combinations of the multi-mode method (Eqs. 19-21), the pattern of their
  speeds relative to the all-mode one (:func:`pattern_ratios`) and the comparison rows
  (:data:`TABLE_9_COMBINATIONS`, :func:`table_9_rows`, regression rows), the same combinations on other derivative sets
  (:func:`derivative_sensitivity`, :func:`quasi_steady_box`);
* consistent against lumped aerodynamic element matrices (Eqs. 6-9: :func:`lumped_against_consistent`);
* the direct full-order analysis (Eqs. 13-17) beside its reduced-order counterpart with the same
  Rayleigh damping ratios (:func:`direct_and_proxy`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..derivatives import FlutterDerivatives
from ..flutter import direct, multimode
from ..flutter.direct import modal_ratios, rayleigh_coefficients
from .comparison import COLUMNS, Table, compare, paper_table, table
from .studies import combination_table, run_combinations

#: The shipped inputs of notebook 04 (under data/).
SHIPPED_MODEL = "models/asymmetric_cable_stayed.json"
SHIPPED_ALTERNATIVE = "derivatives/bb3_derivatives.csv"
#: The analysis the tolerances below were measured for: ``{parameter: value}`` (Table 8 lists 30 modes,
#: the paper's damping is 0.34 %).
SHIPPED_VALUES = {"n_modes": 30, "rho": 1.25, "damping": 0.0034, "K_min": 0.2, "K_max": 1.25, "n_K": 36}

#: The paper's model (section 4.2): nodes, elements (space beams, catenary cables, rigid links), nodal masses.
PAPER_COUNTS = {"nodes": 656, "elements (beams + cables + rigid links)": 772, "nodal masses": 279}

# ----------------------------------------------------------------------------- the model


def model_counts(model) -> dict[str, int]:
    """The counts of :data:`PAPER_COUNTS` for a :class:`flutterlab.fem.Model` (the rigid links count as
    elements, as the paper's do; flutterlab keeps them as constraints)."""
    return {"nodes": len(model.nodes),
            "elements (beams + cables + rigid links)": len(model.beams) + len(model.cables) + len(model.rigid_links),
            "nodal masses": len(model.masses)}


def count_table(model, compare_with_paper=False) -> Table:
    """:func:`model_counts`, beside the paper's (:data:`PAPER_COUNTS`) and the difference when
    ``compare_with_paper``."""
    counts = model_counts(model)
    frame = pd.DataFrame({"count": list(counts), "this model": list(counts.values())})
    if compare_with_paper:
        frame["paper"] = [PAPER_COUNTS[name] for name in counts]
        frame["diff %"] = (100 * (frame["this model"] / frame["paper"] - 1)).round(1)
    return table(frame)


def _length(model, element) -> float:
    return float(np.linalg.norm(np.asarray(model.nodes[element.nodes[1]]) - np.asarray(model.nodes[element.nodes[0]])))


def deck_elements(model) -> np.ndarray:
    """Lengths (m) of the deck's beam elements (those carrying aerodynamic forces)."""
    return np.array([_length(model, beam) for beam in model.beams if beam.deck is not None])


def mass_summary(model) -> str:
    """One line on the deck's section (B, steel mass and mass inertia per metre), the nodal masses and the stays."""
    deck_beam = next(beam for beam in model.beams if beam.deck is not None)
    stays = sum(cable.mass * _length(model, cable) for cable in model.cables)
    return (f"deck: B = {model.decks[0].B:g} m, steel {deck_beam.section.mass:.0f} kg/m, "
            f"I_m {deck_beam.section.mass_inertia:.4g} kg m^2/m;\n"
            f"nodal masses {sum(p.mass for p in model.masses) / 1e3:.0f} t; "
            f"stays {len(model.cables)}, {stays / 1e3:.0f} t")


# ----------------------------------------------------------------------------- Table 8

#: The three fundamental modes, each fitted by the unknown that governs it.
KEY_MODES = ("L-S-1", "V-S-1", "T-S-1")
NOTE_FIT = ("Fitted by the search to within 3 % (the three fundamental modes are fitted each by the unknown "
            "that governs it: deck lateral I, torsion constant, stay area; data/models/asymmetric_cable_stayed.md).")
NOTE_OTHER = ("Not fitted one by one: the search minimizes the median miss over Table 8 by the unpublished layout "
              "(auxiliary piers, pylon stiffness, bundle cables, deck inertia); the structure behind these modes "
              "(pylon shapes and sections, side-span piers, stay layout) is not published.")
#: Table 8's modes compared (matched by label; Table 8's others have no counterpart here, data/paper/coverage.csv).
#: They are regression rows (data/paper/regression.csv): the model is a reconstruction searched to fit Table 8,
#: so its agreement is what the search made it; each frequency is held to its own recorded value, the paper's
#: shown beside it.  The search is tested on data it was not fitted to in tests/test_fem_modal.py.
TABLE_8_MODES = ("L-S-1", "V-S-1", "HP-L-A-1", "V-A-1", "V-S-2", "L-A-1", "LP-L-A-1", "V-A-2", "V-A-3", "LS-L-S-1",
                 "V-S-3", "V-A-4", "T-S-1", "V-A-5", "T-S-2", "V-S-4", "SS-V-S-1", "SS-L-S-1", "V-S-5", "LS-V-S-1",
                 "HP-L-S-1", "T-A-1", "V-S-6")
#: Table 8's two columns: (column of data/paper/table_8.csv, name in the rows).
TABLE_8_SOURCES = (("midas_2004", "MIDAS"), ("paper", "Present"))


def table_8_side_by_side(modes) -> pd.DataFrame:
    """Table 8 as printed with this model's frequency of the mode of the same label (NaN where there is
    none) and its difference (%) from MIDAS's and from the paper's program's ("present")."""
    printed = paper_table("table_8")
    found = dict(zip(modes.labels, np.asarray(modes.omega, dtype=float)))
    side = printed.assign(this_model=[found.get(label, np.nan) for label in printed["shape"]])
    side["vs MIDAS %"] = 100 * (side["this_model"] / side["midas_2004"] - 1)
    side["vs present %"] = 100 * (side["this_model"] / side["paper"] - 1)
    return side[["mode", "shape", "midas_2004", "paper", "this_model", "vs MIDAS %", "vs present %"]]


def table_8_summary(side, modes) -> str:
    """How many of Table 8's modes are matched, which are not on either side, the median misses (an
    unmatched mode counts 100 %) and the fundamental modes' frequencies."""
    matched = side.dropna(subset=["this_model"])
    printed = set(side["shape"])
    unmatched_paper = list(side.loc[side["this_model"].isna(), "shape"])
    unmatched_ours = [label for label in modes.labels if label not in printed]
    misses = np.where(side["this_model"].isna(), 100.0, np.abs(side["vs MIDAS %"]))
    lines = [f"matched {len(matched)} of {len(side)}",
             f"Table 8's modes without a counterpart here: {', '.join(unmatched_paper) or 'none'}",
             f"this model's modes not in Table 8: {', '.join(unmatched_ours) or 'none'}",
             f"median |miss| over the {len(side)} (an unmatched one counts 100 %): {np.median(misses):.2f} %",
             f"median |miss| over the matched ones: {np.median(np.abs(matched['vs MIDAS %'])):.2f} %"]
    for key in KEY_MODES:
        row = side[side["shape"] == key]
        if len(row) and np.isfinite(row["this_model"].iloc[0]):
            row = row.iloc[0]
            lines.append(f"{key}: {row['this_model']:.3f} rad/s, {row['vs MIDAS %']:+.2f} % against MIDAS, "
                         f"{row['vs present %']:+.2f} % against the paper's")
    return "\n".join(lines)


def table_8_rows(side) -> pd.DataFrame:
    """The comparison rows of Table 8 (:func:`~flutterlab.paper.compare`): every matched mode of
    :data:`TABLE_8_MODES` against MIDAS, then against the paper's program, with its note: regression rows."""
    rows = side.dropna(subset=["this_model"])
    rows = rows[rows["shape"].isin(list(TABLE_8_MODES))]
    notes = [NOTE_FIT if label in KEY_MODES else NOTE_OTHER for label in rows["shape"]]
    return pd.concat([compare("table_8", rows["shape"], f"omega (rad/s) vs {source}", rows[column], rows["this_model"],
                              note=notes, check="regression")
                      for column, source in TABLE_8_SOURCES], ignore_index=True)


def against_midas(shown: Table | None) -> Table | None:
    """The rows of a reproduced Table 8 (:func:`~flutterlab.paper.reproduce`) against MIDAS (those
    against the paper's own column are in the CSV and in :func:`table_8_side_by_side`); None for None."""
    if shown is None:
        return None
    frame = shown.frame
    return Table(frame[frame["quantity"].str.endswith("MIDAS")].reset_index(drop=True))


def fundamental_shapes(modes, main_span):
    """Fig. 9: h, p, alpha along the deck of the first lateral, vertical and torsional modes and of
    the first high-pylon mode (those that exist), with the main span's ends marked; the Figure."""
    chosen = [label for label in ("L-S-1", "V-S-1", "T-S-1", "HP-L-A-1", "HP-L-S-1") if label in modes.labels][:4]
    fig = modes.plot(modes=chosen or None)
    for ax in fig.axes:
        for x in main_span:
            ax.axvline(x, color="0.6", lw=0.8, ls=":")
    return fig


# ----------------------------------------------------------------------------- Table 9

def combinations_run(modes, combinations, results_dir, **options):
    """``(results, frame)``: the multi-mode analysis of every combination
    (:func:`~flutterlab.paper.run_combinations`) and its :func:`~flutterlab.paper.combination_table`,
    written to ``results_dir/asymmetric_combinations.csv``."""
    results = run_combinations(modes, combinations, **options)
    frame = combination_table(modes, combinations, results)
    Path(results_dir).mkdir(parents=True, exist_ok=True)
    frame.to_csv(Path(results_dir) / "asymmetric_combinations.csv", index=False, float_format="%.10g")
    return results, frame


def combination_tables(frame) -> tuple[Table, Table]:
    """Two narrow tables of a combination frame: the onsets (combination, U_f, omega_f, K_f, branch,
    outcome), and which modes each combination holds (numbers from 1)."""
    onsets = table(frame[["combination", "U_f", "omega_f", "K_f", "branch", "outcome"]], digits=3)
    members = table(frame[["combination", "modes"]].assign(modes=frame["modes"].str.replace(",", ", ")))
    return onsets, members


def quasi_steady_box() -> FlutterDerivatives:
    r"""Quasi-steady derivatives of a streamlined box (an assumption, typical of such decks): static
    coefficients on B :math:`C_D = 0.08`, :math:`C_L = C_M = 0`, slopes :math:`C_L' = 4.8` and
    :math:`C_M' = 1.1` per radian, :math:`C_D' = 0`, no pitch-rate terms
    (:meth:`FlutterDerivatives.quasi_steady`)."""
    return FlutterDerivatives.quasi_steady(C_D=0.08, C_L=0.0, C_M=0.0, dC_D=0.0, dC_L=4.8, dC_M=1.1)


def derivative_sensitivity(modes, combinations, sets, K, first=None, **options) -> dict[str, pd.DataFrame]:
    """``{name: combination frame}``: the combinations run with the same modes (shapes and labels) and
    each set of ``sets`` (``{name: FlutterDerivatives}``), on the part of the grid ``K`` inside the
    set's measured range (all of it for an analytic set).  ``first`` (``{name: frame}``) leads the
    result: the frame already computed with the modes' own derivatives."""
    K = np.asarray(K, dtype=float)
    frames = dict(first or {})
    for name, derivatives in sets.items():
        other = modes.with_derivatives(derivatives)
        low, high = derivatives.K_range if not derivatives.is_analytic else (K.min(), K.max())
        results = run_combinations(other, combinations, K=K[(K >= low) & (K <= high)], **options)
        frames[name] = combination_table(other, combinations, results)
    return frames


def speed_pattern(frames) -> pd.DataFrame:
    """U_f (m/s) of each combination (rows) with each derivative set (columns) of :func:`derivative_sensitivity`."""
    names = list(frames)
    return pd.DataFrame({"U_f (m/s)": frames[names[0]]["combination"].to_numpy(),
                         **{name: frame["U_f"].to_numpy() for name, frame in frames.items()}})


def paper_combinations(n_modes) -> dict[str, str]:
    """Table 9's combinations (the paper's names) -> the names of :func:`~flutterlab.paper.mode_combinations`."""
    return {"First 2 modes (1,2)": "first 2 modes", "Fundamental modes (1,13)": "fundamental lateral + torsional",
            "Fundamental modes (1,2,13)": "fundamental lateral + vertical + torsional",
            "Symmetrical modes (1,2,5,11,13,15,17,20,29)": "symmetric modes",
            "Asymmetrical modes (4,6,8,9,12,14,16,24,25,27,28,30)": "antisymmetric modes",
            "First 30 modes": f"all {n_modes} modes"}


def _present():
    printed = paper_table("table_9")
    present = printed[printed["reference"] == "Present"]
    return present, float(present.loc[present["modes"] == "First 30 modes", "U"].iloc[0])


def pattern_ratios(frame, n_modes) -> pd.DataFrame:
    """Table 9's pattern: each of the paper's combinations with its speed and its ratio to the paper's
    30-mode speed (81.70 m/s), beside ours and our ratio to the all-mode speed (NaN where a combination
    does not exist or does not flutter)."""
    present, paper_all = _present()
    ours = frame.set_index("combination")
    ours_all = ours["U_f"].get(f"all {n_modes} modes", np.nan)
    names = paper_combinations(n_modes)
    U = np.array([ours["U_f"].get(names[row.modes], np.nan) for row in present.itertuples()], dtype=float)
    return pd.DataFrame({"paper combination": present["modes"].to_numpy(), "paper U_f": present["U"].to_numpy(),
                         "paper U/U(30)": present["U"].to_numpy() / paper_all, "our U_f": U,
                         "our U/U(all)": U / ours_all})


NOTE_9 = ("Not a reproduction: the paper's measured derivatives (its Fig. 10) are unpublished; this row uses the "
          "Storebaelt girder's as a stand-in on a reconstructed structure, so the speed is not expected to match; "
          "a regression row (held to its own recorded value), not a claim. Compare the pattern "
          "(ratios to the all-mode speed) instead.")
NOTE_RATIO = ("The pattern: the combination's flutter speed over the all-mode one, against the paper's ratio. "
              "With the stand-in derivatives the flutter is a classical vertical-torsional one near 5 rad/s, the "
              "paper's a lateral-torsional one at 2.1 rad/s (below V-S-1): the ratios differ where that matters "
              "(see the chapter).")
#: Table 9's combinations compared (those that do not flutter here are absent, data/paper/coverage.csv); all rows
#: are regression rows (data/paper/regression.csv), the paper's numbers shown beside them.
TABLE_9_COMBINATIONS = ("Fundamental modes (1,2,13)", "Symmetrical modes (1,2,5,11,13,15,17,20,29)",
                        "Asymmetrical modes (4,6,8,9,12,14,16,24,25,27,28,30)", "First 30 modes")
#: The item of the direct full-order analysis' row (no such row in the paper: its 30-mode value is shown).
DIRECT_ITEM = "Direct, all DOFs"
NOTE_DIRECT = ("The direct analysis of the whole reconstructed model (Eqs. 13-17, Rayleigh damping 0.34 % at L-S-1 "
               "and T-S-1), which the paper did not run; the paper's number shown is its 30-mode value. Stand-in "
               "derivatives as the other rows: a regression row.")


def table_9_rows(frame, n_modes, direct_result=None) -> pd.DataFrame:
    """The comparison rows of Table 9: for each combination of :data:`TABLE_9_COMBINATIONS` that flutters here,
    U_f, omega_f and the ratio of U_f to the all-mode speed beside the paper's ("Present") values, and, given
    ``direct_result`` (:func:`direct_and_proxy`'s first), the direct analysis' U_f and omega_f
    (:data:`DIRECT_ITEM`) beside the paper's 30-mode values: regression rows."""
    present, paper_all = _present()
    ours = frame.set_index("combination")
    all_U = ours.loc[f"all {n_modes} modes", "U_f"]
    names = paper_combinations(n_modes)
    rows = []
    for row in present.itertuples():
        name = names[row.modes]
        if row.modes not in TABLE_9_COMBINATIONS or name not in ours.index or not np.isfinite(ours.loc[name, "U_f"]):
            continue
        rows += [(row.modes, "U_f (m/s)", row.U, ours.loc[name, "U_f"], NOTE_9),
                 (row.modes, "omega_f (rad/s)", row.omega, ours.loc[name, "omega_f"], NOTE_9),
                 (row.modes, "U_f / U_f(30 modes)", row.U / paper_all, ours.loc[name, "U_f"] / all_U, NOTE_RATIO)]
    critical = None if direct_result is None else direct_result.critical
    if critical is not None:
        omega_all = float(present.loc[present["modes"] == "First 30 modes", "omega"].iloc[0])
        rows += [(DIRECT_ITEM, "U_f (m/s)", paper_all, critical.U, NOTE_DIRECT),
                 (DIRECT_ITEM, "omega_f (rad/s)", omega_all, critical.omega, NOTE_DIRECT)]
    if not rows:
        return pd.DataFrame(columns=COLUMNS)
    items, quantities, printed, values, notes = (list(column) for column in zip(*rows))
    return compare("table_9", items, quantities, printed, values, note=notes, check="regression")


# ----------------------------------------------------------------------------- force model, direct analysis

def lumped_against_consistent(modes, combinations, names, **options) -> pd.DataFrame:
    """The onset of each combination of ``names`` with consistent (Eqs. 6-9) and with lumped aerodynamic
    element matrices, the rest unchanged: U_f and omega_f of each, and lumped / consistent - 1 (%)."""
    rows = []
    for name in names:
        row = {"combination": name}
        for kind in ("consistent", "lumped"):
            c = multimode(modes, use=combinations[name], aero=kind, **options).critical
            row[f"U_f {kind}"] = np.nan if c is None else c.U
            row[f"omega_f {kind}"] = np.nan if c is None else c.omega
        row["lumped/consistent - 1 %"] = 100 * (row["U_f lumped"] / row["U_f consistent"] - 1)
        rows.append(row)
    return pd.DataFrame(rows)


def rayleigh_ratios(omega, anchors, damping) -> np.ndarray:
    r"""Modal damping ratios :math:`\xi(\omega) = a_0 / (2\omega) + a_1\omega / 2` of the Rayleigh damping
    that gives ``damping`` at both frequencies of ``anchors``."""
    return modal_ratios(rayleigh_coefficients([(anchors[0], damping), (anchors[1], damping)]), omega)


def direct_and_proxy(model, modes, K, rho, damping, n_branches, solver="sparse"):
    """``(direct, proxy)``: the full-order analysis of ``model`` (Eqs. 13-17) with Rayleigh damping fitted
    to ``damping`` at the first mode and at T-S-1 (the second mode when there is no T-S-1), and the
    multi-mode analysis of ``modes`` with the same Rayleigh ratios, its reduced-order counterpart."""
    torsion = modes.labels.index("T-S-1") + 1 if "T-S-1" in modes.labels else 2
    full = direct(model, rho=rho, damping=damping, K=K, n_modes_for_damping=torsion, n_branches=n_branches,
                  solver=solver)
    ratios = rayleigh_ratios(modes.omega, (modes.omega[0], modes.omega[torsion - 1]), damping)
    return full, multimode(modes, rho=rho, damping=ratios, K=K)
