r"""The three-span cable-stayed bridge of the paper's section 4.1.2 (notebook 03): Tables 5, 6 and 7, Fig. 6.

Starossek's (1991) bridge: spans 130 + 385 + 130 m, an 18 m deck, Table 4's section properties,
Theodorsen's derivatives, :math:`\rho` = 1.25 kg/m^3, 0.3 % structural damping.  The model file is a
reconstruction (``data/models/three_span_cable_stayed.md``).  :class:`ThreeSpan` holds one analysis
of a model file (the shipped one or another) and computes what the notebook shows, each analysis once:

* Table 5 (the first six natural frequencies, matched by label): :meth:`ThreeSpan.table_5_rows`;
* the direct analysis (Eqs. 13-17) with Rayleigh damping fitted at two modes:
  :attr:`~ThreeSpan.direct_result`, :meth:`~ThreeSpan.rayleigh_table`, :meth:`~ThreeSpan.onset_table`;
* Table 6 (the two critical states, on the T-S-1 and T-A-1 branches): :attr:`~ThreeSpan.states`,
  :meth:`~ThreeSpan.describe_states`, the sensitivity of state 1 (:meth:`~ThreeSpan.damping_table`,
  :meth:`~ThreeSpan.frequency_scan`), :meth:`~ThreeSpan.table_6_rows`;
* Table 7 (the direct against the two-mode analyses, Simiu and Scanlan's section):
  :meth:`~ThreeSpan.two_mode_analyses`, :meth:`~ThreeSpan.table_7_rows`;
* Fig. 6 (the branches against the wind speed): :meth:`~ThreeSpan.branch_plot`; the critical
  eigenvectors: :meth:`~ThreeSpan.critical_participation`, :meth:`~ThreeSpan.state_2_participation`;
* the paper's direct and two-mode results against one damping ratio (a 2-DOF model with the paper's
  frequencies, :meth:`~ThreeSpan.two_dof`): :meth:`~ThreeSpan.paper_consistency`,
  :meth:`~ThreeSpan.damping_sweep_table`, :meth:`~ThreeSpan.plot_damping_sweep`,
  :meth:`~ThreeSpan.section_check`.

The notes of every compared row are data here (``NOTES_*``, ``NOTE_6_*``); the rows are regression
rows, their recorded values in data/paper/regression.csv.  Everything about the paper's numbers returns None unless the comparison is on (the
shipped inputs: :data:`SHIPPED`, :data:`PUBLISHED`); what needs the paper's two states also needs the
model to have them (:attr:`ThreeSpan.compare_states`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from ..derivatives import FlutterDerivatives
from ..fem import assemble, modal, read_model
from ..flutter import classical, direct, multimode
from ..errors import AnalysisInputError
from ..flutter.direct import modal_ratios, rayleigh_coefficients
from ..flutter.inputs import deck_ranges, extrapolation_policy
from ..modes import Modes
from .comparison import Group, Table, Text, compare as compare_rows, paper_table, table
from .sources import Comparison, decide_compare
from .studies import (describe_critical, frequencies_by_label, modal_coupling, onsets_against_damping,
                      plot_onsets_against_damping, solve_for_speed)

#: The shipped model file the paper's comparisons belong to (under data/).
SHIPPED = "models/three_span_cable_stayed.json"
#: The published analysis' parameters (rho, damping) and the shipped notebook's grid and mode count.
PUBLISHED = {"rho": 1.25, "damping": 0.003, "rayleigh_modes": 2, "n_modes": 30,
             "K_min": 0.25, "K_max": 4.0, "n_K": 36}
#: The two modes of the paper's state 1 and of its two-mode analyses.
PAIR = ["V-S-1", "T-S-1"]

# ----------------------------------------------------------------------------- Table 5

#: Tables 5-7 are regression rows (data/paper/regression.csv): the model is a reconstruction whose unpublished
#: numbers (pylon height, stay layout and mass, supports) a search chose to fit Table 5
#: (data/models/three_span_cable_stayed.md), so its agreement with the paper is what the search made it, not a
#: check of the method; each figure is held to its own recorded value, the paper's shown beside it.
NOTES_5 = {
    ("V-S-1", "Starossek"): "Within the 3 % of the reconstruction; the pylon height (1 m steps) moves it by 0.2 % per metre.",
    ("V-A-1", "Starossek"): "The reconstruction's largest-but-one miss: with the stays' mass lumped at the pylon tops the "
                            "antisymmetric/symmetric ratio is 1.47 against Starossek's 1.43.",
    ("V-S-2", "Starossek"): "A coupled deck-pylon mode (43 % of its kinetic energy in the pylons and the stay masses at their "
                            "tops); it depends on the pylon's total length, which is not published.",
    ("V-A-2", "Starossek"): "Mostly the pylons' antisymmetric longitudinal bending (86 % of its kinetic energy); 1.4 % per "
                            "metre of pylon height.",
    ("V-S-1", "Present"): "As against Starossek: the paper's own model is 0.1 % above his.",
    ("V-A-1", "Present"): "The paper's own model is 3.7 % above Starossek's here; ours lies between the two.",
    ("V-S-2", "Present"): "As against Starossek (the paper's own model is 0.2 % above his).",
    ("V-A-2", "Present"): "The paper's own model is 3.5 % above Starossek's; ours lies between the two.",
}

# ----------------------------------------------------------------------------- Table 6

NOTE_6_U1 = ("State 1 is a weak instability (the T-S-1 branch is unstable only from 50.6 to 65.4 m/s); its onset "
             "moves from 43.5 to 50.6 m/s as the damping goes from 0 to 0.3 % and depends on the unpublished mode "
             "shapes (see the sensitivity tables above); the paper's value is ours at 0.13 % damping.")
NOTE_6_W1 = "The frequency of the weak T-S-1/V-S-1 instability, 1.4-1.6 % below; it falls with the onset speed (2.570 rad/s at zero damping)."
NOTE_6_U2 = ("T-A-1 coupled with V-A-1 and V-A-2; our V-A-2 is mostly the pylons' antisymmetric bending (86 % of its "
             "kinetic energy), our V-A-1 2 % below the paper's model: the antisymmetric coupling depends on the "
             "unpublished structure. Robust to damping (119.1 m/s at zero).")
NOTE_6_W2 = ("The T-A-1 root's frequency falls steadily with U (5.56 rad/s at rest, 4.29 at the paper's 112.96 m/s, "
             "4.18 at our onset): the later onset explains a third of the difference, the antisymmetric coupling "
             "the rest, as for U.")
# ----------------------------------------------------------------------------- Table 7

NOTES_7 = {
    ("Simiu and Scanlan (1996)", "omega"): "A section (c = 1) with the paper's frequencies and 0.3 % damping; "
                                            "its flutter frequency is 0.4 % below the printed one.",
    ("Starossek (1991)", "U"): NOTE_6_U1, ("Starossek (1991)", "omega"): NOTE_6_W1,
    ("Present", "U", "Direct"): NOTE_6_U1, ("Present", "omega", "Direct"): NOTE_6_W1,
    ("Present", "omega", "Two modes"): "As the direct frequency: V-S-1 1.2 % below the paper's model.",
}

# ----------------------------------------------------------------------------- sensitivity of state 1

#: Damping ratios of the state-1/state-2 table, and of the two-mode scan over the V-S-1 frequency.
STATE_DAMPINGS = (0.0, 0.001, 0.0013, 0.002, 0.003)
SCAN_DAMPINGS = (0.0, 0.001, 0.002, 0.003)
#: V-S-1 frequencies (rad/s) of the scan, with ours inserted third (2.471: the paper's).
SCAN_OMEGAS = (2.38, 2.42, None, 2.46, 2.471, 2.50)
#: Bracket of the modal overlap c fitted to the paper's two-mode onset.
OVERLAP_BRACKET = (0.945, 0.99)


def _shown_once(fig):
    """A pyplot figure closed in pyplot, so that a notebook shows it once, as the cell's value."""
    import matplotlib.pyplot as plt

    plt.close(fig)
    return fig


def _key_7(reference, quantity, method):
    return (reference, quantity) if reference != "Present" else (reference, quantity, method)


@dataclass
class ThreeSpan:
    """One analysis of a cable-stayed model: its modes, the direct and multi-mode analyses, the tables.

    Build it with :func:`load`.  ``compare`` is the notebook's switch
    (:func:`~flutterlab.paper.decide_compare`).
    """

    model: object
    rho: float
    damping: float
    rayleigh_modes: int
    n_modes: int
    K: np.ndarray
    compare: Comparison

    # --------------------------------------------------------------- the structure

    @cached_property
    def assembly(self):
        return assemble(self.model)

    @property
    def deck_section(self):
        return next(beam.section for beam in self.model.beams if beam.deck is not None)

    @property
    def B(self) -> float:
        return self.model.decks[0].B

    @property
    def m(self) -> float:
        return self.deck_section.mass

    @property
    def I_m(self) -> float:
        return self.deck_section.mass_inertia

    @cached_property
    def modes(self):
        return modal(self.model, self.n_modes)

    def plot_shapes(self):
        """The deck shapes of Table 5's modes (:attr:`shape_labels`); returns the Figure."""
        return _shown_once(self.modes.plot(modes=self.shape_labels))

    def describe(self) -> Text:
        """The model: its size, pylon range, stays and deck section."""
        model, s = self.model, self.deck_section
        deck_nodes = {n for beam in model.beams if beam.deck is not None for n in beam.nodes}
        z = np.array([xyz[2] for xyz in model.nodes.values()])
        stay_mass = sum(c.mass * np.linalg.norm(model.nodes[c.nodes[1]] - model.nodes[c.nodes[0]])
                        for c in model.cables)
        return Text([str(model),
                     f"reduced DOFs: {self.assembly.n}; deck nodes: {len(deck_nodes)}; pylon from {z.min():.0f} m "
                     f"to {z.max():.0f} m (deck at 0)",
                     f"stays: {len(model.cables)}, {stay_mass / 1e3:.0f} t",
                     f"deck: B = {self.B:g} m, m = {self.m:g} kg/m, I_m = {self.I_m:g} kg m^2/m,",
                     f"GJ = {s.G * s.J:.4g} N m^2, EI vertical = {s.E * s.I_vertical:.4g} N m^2"])

    def mode_table(self, n=10) -> Table:
        """The first ``n`` natural modes with their labels (V/L/T, S/A about mid-span, ordinal)."""
        return table(self.modes.table[["label", "omega", "f_Hz", "dominant", "symmetry"]].head(n), digits=4)

    @property
    def table_5_labels(self) -> list[str]:
        return list(paper_table("table_5")["shape"])

    @property
    def shape_labels(self) -> list[str]:
        """The modes whose deck shapes are drawn: Table 5's where the model has them, else the first six."""
        labels = self.table_5_labels
        return labels if set(labels) <= set(self.modes.labels) else self.modes.labels[:6]

    def table_5_rows(self) -> pd.DataFrame:
        """Table 5, our frequencies matched by label against Starossek's and the paper's ("Present"), with
        :data:`NOTES_5`: regression rows."""
        printed = paper_table("table_5")
        ours = frequencies_by_label(self.modes, printed["shape"]).to_numpy()
        return pd.concat([compare_rows(
            "table_5", printed["shape"], f"omega (rad/s) vs {source}", printed[column], ours,
            note=[NOTES_5.get((label, source), "") for label in printed["shape"]], check="regression")
            for column, source in (("starossek_1991", "Starossek"), ("paper", "Present"))], ignore_index=True)

    # --------------------------------------------------------------- the direct analysis

    @cached_property
    def rayleigh(self) -> tuple[float, float]:
        """``(a0, a1)`` of Rayleigh damping :math:`C = a_0 M + a_1 K` fitted to the damping ratio at mode 1
        and mode ``rayleigh_modes``."""
        omega = self.modes.omega
        return rayleigh_coefficients([(omega[0], self.damping), (omega[self.rayleigh_modes - 1], self.damping)])

    @cached_property
    def rayleigh_xi(self) -> np.ndarray:
        """The damping ratio of every natural mode under :attr:`rayleigh`."""
        return modal_ratios(self.rayleigh, self.modes.omega)

    def rayleigh_table(self, n=8) -> Table:
        a0, a1 = self.rayleigh
        frame = pd.DataFrame({"label": self.modes.labels, "omega": self.modes.omega,
                              "damping ratio %": 100 * self.rayleigh_xi}).head(n)
        return table(frame, digits=4, caption=f"a0 = {a0:.6g} 1/s, a1 = {a1:.6g} s")

    @cached_property
    def direct_result(self):
        """The direct analysis (Eqs. 13-17) of the whole model with the Rayleigh damping."""
        return direct(self.model, rho=self.rho, damping=self.damping, K=self.K,
                      n_modes_for_damping=self.rayleigh_modes)

    def onset_table(self, n=8) -> Table:
        """The first ``n`` crossings of the direct analysis, under the solver's message."""
        onsets = self.direct_result.onsets[["branch", "mode", "kind", "U", "omega", "K"]].head(n)
        return table(onsets, digits=4, caption=self.direct_result.message)

    def _multimode(self, modes=None, **options):
        return multimode(self.modes if modes is None else modes, rho=self.rho, K=self.K, **options)

    # --------------------------------------------------------------- Table 6: the two states

    @cached_property
    def states(self) -> dict | None:
        """``{1: onset row, 2: onset row}``: the paper's two states, the first onsets of the direct analysis
        on the T-S-1 and T-A-1 branches; None when the model has not both (or no V-S-1 mode)."""
        onsets = self.direct_result.onsets
        onsets = onsets[onsets["kind"] == "onset"]
        if not (all((onsets["mode"] == mode).any() for mode in ("T-S-1", "T-A-1")) and "V-S-1" in self.modes.labels):
            return None
        return {1: onsets[onsets["mode"] == "T-S-1"].iloc[0], 2: onsets[onsets["mode"] == "T-A-1"].iloc[0]}

    @property
    def compare_states(self) -> Comparison:
        """The comparison, on only when the model also has the paper's two states."""
        if self.compare and self.states is None:
            return Comparison(False, "the model has no onsets on both the T-S-1 and T-A-1 branches")
        return self.compare

    def rank_among_deck_branches(self, state) -> int:
        """Rank (1 = lowest) of the state's branch among the V and T branches, by frequency at its K: how
        the paper, which numbers the roots at each K by frequency, names it ("mode 2", "mode 4")."""
        branches = self.direct_result.branches.sort_values("K")
        at_K = {mode: np.interp(np.log(state["K"]), np.log(rows["K"]), rows["omega"])
                for (branch, mode), rows in branches.groupby(["branch", "mode"]) if mode[0] in "VT"}
        return 1 + sum(omega < at_K[state["mode"]] - 1e-9 for omega in at_K.values())

    def describe_states(self) -> Text:
        if self.states is None:
            return Text(["no onsets on both the T-S-1 and T-A-1 branches (or no V-S-1 mode) with these inputs:",
                         "the analyses of the paper's two states below are skipped"])
        return Text([f"state {n}: branch {s['branch']} ({s['mode']}), U = {s['U']:.3f} m/s, "
                     f"omega = {s['omega']:.4f} rad/s, K = {s['K']:.4f}; rank among the V/T branches "
                     f"at that K: {self.rank_among_deck_branches(s)}" for n, s in self.states.items()])

    @cached_property
    def all_modes(self):
        """The multi-mode analysis with every computed mode and the direct analysis' Rayleigh ratios."""
        return self._multimode(damping=self.rayleigh_xi)

    def all_modes_check(self) -> Text | None:
        d, a = self.direct_result.critical, self.all_modes.critical
        if d is None or a is None:
            return None
        return Text([f"direct: U = {d.U:.4f} m/s; {self.n_modes} modes with the same damping: U = {a.U:.4f} m/s"])

    def damping_table(self) -> Table | None:
        """The first onsets on the T-S-1 (state 1) and T-A-1 (state 2) branches, all modes, against the
        damping ratio (each mode the same ratio)."""
        if self.states is None:
            return None
        rows = []
        for xi in STATE_DAMPINGS:
            found = self._multimode(damping=xi).onsets
            found = found[found["kind"] == "onset"]
            first = {mode: found[found["mode"] == mode]["U"].min() for mode in ("T-S-1", "T-A-1")}
            rows.append({"damping ratio %": 100 * xi, "state 1 U (T-S-1)": first["T-S-1"],
                         "state 2 U (T-A-1)": first["T-A-1"]})
        return table(pd.DataFrame(rows), digits=2)

    def two_mode_onset(self, omega_V, xi) -> float:
        """The two-mode (V-S-1, T-S-1) onset with V-S-1's frequency replaced by ``omega_V`` (its shape kept)."""
        omega = np.array(self.modes.omega)
        omega[self.modes.labels.index("V-S-1")] = omega_V
        replaced = Modes.from_assembly(self.assembly, omega, self.modes.shapes, B_ref=self.assembly.B_ref)
        c = self._multimode(replaced, use=PAIR, damping=xi).critical
        return np.nan if c is None else c.U

    def frequency_scan(self) -> Table | None:
        """The two-mode onset against the V-S-1 frequency (:data:`SCAN_OMEGAS`) and the damping."""
        if self.states is None:
            return None
        omega_T = frequencies_by_label(self.modes, ["T-S-1"]).iloc[0]
        omegas = [self.modes.omega[0] if w is None else w for w in SCAN_OMEGAS]
        frame = pd.DataFrame([{"omega V-S-1": w, "omega T/V": omega_T / w,
                               **{f"U, xi = {100 * xi:.1f} %": self.two_mode_onset(w, xi) for xi in SCAN_DAMPINGS}}
                              for w in omegas])
        return table(frame, digits=3, caption="two-mode onset (m/s; -: no flutter up to the grid's limit):")

    def state_1_sensitivity(self) -> Group:
        """The direct analysis against all modes with its damping, then (with the two states) the states
        against the damping and the two-mode onset against the V-S-1 frequency."""
        return Group(self.all_modes_check(), self.damping_table(), self.frequency_scan())

    def table_6_rows(self) -> pd.DataFrame:
        """Table 6, the two states against the paper and Starossek, with the notes: regression rows."""
        items, quantities, printed, ours, tolerances, notes = [], [], [], [], [], []
        for row in paper_table("table_6").itertuples():
            state, tol = self.states[row.state], (None,) * 4
            note_U, note_w = (NOTE_6_U1, NOTE_6_W1) if row.state == 1 else (NOTE_6_U2, NOTE_6_W2)
            for quantity, reference, value, tolerance, note in (
                ("U_f (m/s) vs paper", row.paper_U, state["U"], tol[0], note_U),
                ("U_f (m/s) vs Starossek", row.starossek_U, state["U"], tol[1], note_U),
                ("omega_f (rad/s) vs paper", row.paper_omega, state["omega"], tol[2], note_w),
                ("omega_f (rad/s) vs Starossek", row.starossek_omega, state["omega"], tol[3], note_w),
            ):
                items.append(f"state {row.state} ({state['mode']})"); quantities.append(quantity)
                printed.append(reference); ours.append(value); tolerances.append(tolerance); notes.append(note)
        return compare_rows("table_6", items, quantities, printed, ours, note=notes, check="regression")

    # --------------------------------------------------------------- Table 7: two modes

    @property
    def paper_omegas(self) -> tuple[float, float]:
        """The paper's own ("Present", Table 5) frequencies of V-S-1 and T-S-1."""
        present = paper_table("table_5").set_index("shape")["paper"]
        return float(present["V-S-1"]), float(present["T-S-1"])

    def two_dof(self, xi, c):
        """The paper's bridge as two modes: the deck's m and I_m, the paper's frequencies, Theodorsen's
        derivatives with the cross terms weighted by the overlap ``c`` (1: a section), damping ``xi``."""
        section = Modes.section(self.B, self.m, self.I_m, *self.paper_omegas,
                                derivatives=FlutterDerivatives.theodorsen(), coupling=c)
        return multimode(section, rho=self.rho, damping=xi, K=self.K)

    @cached_property
    def two_modes(self):
        """The two-mode analysis (V-S-1, T-S-1) at the damping ratio: its critical state."""
        return self._multimode(use=PAIR, damping=self.damping).critical

    @cached_property
    def overlap(self) -> float:
        """The overlap c of V-S-1 and T-S-1 (:func:`~flutterlab.paper.modal_coupling`)."""
        return modal_coupling(self.modes, "V-S-1", "T-S-1")

    def scanlan(self, coupling, omegas=None):
        """Scanlan's two-mode k-method determinant (no structural damping): ``(U, omega, K)``; our
        frequencies of V-S-1 and T-S-1 unless ``omegas``."""
        omegas = tuple(frequencies_by_label(self.modes, PAIR)) if omegas is None else omegas
        return classical.scanlan_two_mode(self.B, self.m, self.I_m, *omegas, FlutterDerivatives.theodorsen(),
                                          rho=self.rho, coupling=coupling)

    @cached_property
    def section_damped(self):
        """Simiu and Scanlan's row: a section (c = 1) with the paper's frequencies and the damping ratio."""
        return self.two_dof(self.damping, 1.0).critical

    def two_mode_analyses(self) -> Text:
        """The two-mode analyses of Table 7 beside the first 3, 12 and all modes and the direct analysis."""
        lines, pct = [], f"{100 * self.damping:g} %"
        if self.states is not None:
            lines.append(f"overlap of V-S-1 and T-S-1: c = {self.overlap:.4f}")
        if self.compare:
            w_V, w_T = self.paper_omegas
            lines.append(f"section (c = 1), paper's frequencies {w_V:.3f} and {w_T:.3f} rad/s, "
                         f"{100 * self.damping:.1f} %: {describe_critical(self.section_damped)}")
        if self.states is not None:
            for name, c in ((f"{self.overlap:.3f}", self.overlap), ("1", 1.0)):
                U, omega, _ = self.scanlan(c)
                lines.append(f"k-method, no damping, c = {name}: U_f = {U:.3f} m/s, omega_f = {omega:.4f} rad/s")
            lines.append(f"two modes, {pct}: {describe_critical(self.two_modes)}")
        for n in sorted({min(n, len(self.modes)) for n in (3, 12, self.n_modes)}):
            c = self._multimode(use=list(range(n)), damping=self.rayleigh_xi[:n]).critical
            lines.append(f"first {n} modes, Rayleigh ratios: {describe_critical(c)}")
        lines.append(f"direct, {pct}:    {describe_critical(self.direct_result.critical)}")
        return Text(lines)

    def table_7_rows(self) -> pd.DataFrame:
        """Table 7, the direct (state 1) and two-mode analyses and Simiu and Scanlan's section, with
        :data:`NOTES_7`: regression rows."""
        state_1 = self.states[1]
        ours = {"Two modes": {"Simiu and Scanlan (1996)": (self.section_damped.U, self.section_damped.omega),
                              "Present": (self.two_modes.U, self.two_modes.omega)},
                "Direct": {"Starossek (1991)": (state_1["U"], state_1["omega"]),
                           "Present": (state_1["U"], state_1["omega"])}}
        items, quantities, printed, values, tolerances, notes = [], [], [], [], [], []
        for row in paper_table("table_7").itertuples():
            U, omega = ours[row.method][row.reference]
            for quantity, reference, value in (("U", row.U, U), ("omega", row.omega, omega)):
                key = _key_7(row.reference, quantity, row.method)
                items.append(f"{row.reference}, {row.method.lower()}")
                quantities.append("U_f (m/s)" if quantity == "U" else "omega_f (rad/s)")
                printed.append(reference); values.append(value)
                notes.append(NOTES_7.get(key, ""))
        return compare_rows("table_7", items, quantities, printed, values, note=notes, check="regression")

    # --------------------------------------------------------------- Fig. 6 and the eigenvectors

    def branch_plot(self, n_branches=8):
        """Fig. 6: the logarithmic decrement and frequency of the ``n_branches`` lowest branches against U,
        with the critical one and any that changes sign in the speeds drawn (whatever their rank: on another
        model the branch that flutters need not be among the lowest); on the shipped inputs zoomed to where
        its two states lie."""
        fig = self.direct_result.plot(branches=n_branches)
        if self.compare:  # the range where the shipped model's two states lie
            fig.axes[0].set_ylim(-0.05, 0.4)
            fig.axes[1].set_xlim(0.0, 160.0)
        return fig

    @staticmethod
    def participation_table(result, caption="", threshold=1e-3) -> Table:
        """The modes of a critical eigenvector with amplitude above ``threshold``, their phases."""
        shares = result.participation[result.participation["amplitude"] > threshold]
        shares = shares[["label", "omega", "amplitude", "phase_deg"]].round(
            {"omega": 4, "amplitude": 4, "phase_deg": 1})
        shares["phase_deg"] += 0.0  # no "-0.0"
        return table(shares, caption=caption)

    def critical_participation(self) -> Table | Text:
        result = self.direct_result
        if result.critical is None:
            return Text([result.message])
        return self.participation_table(
            result, f"critical state, direct: U = {result.critical.U:.3f} m/s on {result.critical.mode}")

    def participation(self) -> Group:
        """The critical eigenvector of the direct analysis and, with the two states, state 2's."""
        return Group(self.critical_participation(), self.state_2_participation())

    def state_2_participation(self) -> Table | None:
        """State 2 as the critical state of the antisymmetric modes alone (which, by symmetry, flutter on their own)."""
        if self.states is None:
            return None
        antisymmetric = [label for label in self.modes.labels if "-A-" in label]
        if not antisymmetric:
            return None
        xi = self.rayleigh_xi[[self.modes.labels.index(label) for label in antisymmetric]]
        alone = self._multimode(use=antisymmetric, damping=xi)
        if alone.critical is None:
            return None
        return self.participation_table(
            alone, f"state 2, the {len(antisymmetric)} antisymmetric modes alone: U = {alone.critical.U:.3f} m/s "
                   f"on {alone.critical.mode} (direct: {self.states[2]['U']:.3f})")

    # --------------------------------------------------------------- the paper's direct against its two-mode result

    @property
    def paper_speeds(self) -> dict:
        """The paper's printed onsets of Table 7 (m/s): direct, two modes, Simiu and Scanlan."""
        printed = paper_table("table_7").set_index(["reference", "method"])["U"]
        return {"direct": printed["Present", "Direct"], "two modes": printed["Present", "Two modes"],
                "Simiu-Scanlan": printed["Simiu and Scanlan (1996)", "Two modes"]}

    @cached_property
    def c_paper(self) -> float:
        """The overlap c at which :meth:`two_dof` gives the paper's two-mode onset at the damping ratio."""
        return solve_for_speed(lambda c: self.two_dof(self.damping, c), self.paper_speeds["two modes"],
                               OVERLAP_BRACKET)

    @cached_property
    def xi_direct_paper(self) -> float:
        """The damping ratio at which :meth:`two_dof` with :attr:`c_paper` gives the paper's direct onset."""
        return solve_for_speed(lambda xi: self.two_dof(xi, self.c_paper), self.paper_speeds["direct"],
                               (0.0, self.damping))

    @cached_property
    def sweep(self) -> pd.DataFrame:
        """Onsets of four analyses against the damping ratio (:func:`~flutterlab.paper.onsets_against_damping`):
        ours with all modes (Rayleigh ratios scaled), ours with two modes, the 2-DOF model with
        :attr:`c_paper` and with c = 1."""
        return onsets_against_damping({
            "ours, direct (30 modes)": lambda xi: self._multimode(damping=self.rayleigh_xi * xi / self.damping),
            "ours, two modes": lambda xi: self._multimode(use=PAIR, damping=xi),
            f"2-DOF, c = {self.c_paper:.3f}": lambda xi: self.two_dof(xi, self.c_paper),
            "2-DOF, c = 1": lambda xi: self.two_dof(xi, 1.0),
        }, np.linspace(0.0, self.damping, 7))

    def paper_consistency(self) -> Text | None:
        """The fitted overlap, the damping at which it gives the paper's direct onset, and its flutter frequency."""
        if not self.compare_states:
            return None
        printed_omega = paper_table("table_7").set_index(["reference", "method"]).loc[("Present", "Two modes"), "omega"]
        fitted = self.sweep[f"omega 2-DOF, c = {self.c_paper:.3f}"].iloc[-1]
        return Text([f"overlap c that gives the paper's two-mode {self.paper_speeds['two modes']} m/s at "
                     f"{100 * self.damping:.1f} %: c = {self.c_paper:.4f} (ours: {self.overlap:.4f})",
                     f"damping at which that 2-DOF model gives the paper's direct {self.paper_speeds['direct']} m/s: "
                     f"{100 * self.xi_direct_paper:.3f} %",
                     f"flutter frequency at {100 * self.damping:.1f} %, 2-DOF with c = {self.c_paper:.3f}: "
                     f"{fitted:.4f} rad/s (paper, two modes: {printed_omega})"])

    def damping_sweep(self) -> Group | None:
        """:meth:`paper_consistency` and :meth:`damping_sweep_table`; None when the comparison is off."""
        return Group(self.paper_consistency(), self.damping_sweep_table()) if self.compare_states else None

    def damping_sweep_table(self) -> Table | None:
        if not self.compare_states:
            return None
        return table(self.sweep[[c for c in self.sweep.columns if not c.startswith("omega")]], digits=2,
                     caption="onset U_f (m/s) against the damping ratio; 2-DOF: the paper's frequencies, overlap c")

    def plot_damping_sweep(self):
        """The sweep against the damping with the paper's printed onsets; None when the comparison is off."""
        if not self.compare_states:
            return None
        speeds = self.paper_speeds
        fig = plot_onsets_against_damping(
            self.sweep, printed={"paper, direct (0.3 %)": speeds["direct"],
                                 "paper, two modes (0.3 %)": speeds["two modes"],
                                 "paper, Simiu-Scanlan": speeds["Simiu-Scanlan"]},
            damping_printed=self.damping)
        fig.axes[0].set_title("Three-span bridge, state 1: onset against structural damping")
        return _shown_once(fig)

    def section_check(self) -> Text | None:
        """Simiu and Scanlan's row: the section with damping, the damping that gives the printed speed, and
        the overlap without damping (ours and the paper's frequencies)."""
        if not self.compare_states:
            return None
        printed = self.paper_speeds["Simiu-Scanlan"]
        xi = solve_for_speed(lambda x: self.two_dof(x, 1.0), printed, (0.0, 2 * self.damping))
        ours, theirs = self.scanlan(self.overlap), self.scanlan(self.overlap, self.paper_omegas)
        s, c = self.section_damped, f"{self.overlap:.3f}"
        return Text([f"section (c = 1), {100 * self.damping:.1f} %, paper's frequencies: U_f = {s.U:.3f} m/s, "
                     f"omega_f = {s.omega:.4f} rad/s",
                     f"damping at which the section gives the printed {printed} m/s: {100 * xi:.3f} %",
                     f"c = {c}, no damping, our frequencies: U_f = {ours[0]:.3f} m/s, omega_f = {ours[1]:.4f} rad/s",
                     f"c = {c}, no damping, paper's frequencies: U_f = {theirs[0]:.3f} m/s, "
                     f"omega_f = {theirs[1]:.4f} rad/s"])


def grid_range(model, K_min=None, K_max=None) -> tuple[float, float]:
    """The K range of the sweep: the caller's ends, and in place of each None the published one
    (:data:`PUBLISHED`, 0.25 and 4) brought within every deck's measured derivatives (in the analysis'
    K, that of the first deck's width), so that a model with measured derivatives runs as it is.
    Explicit ends are kept as given (a K outside a measured range is then refused by the analysis)."""
    lo, hi = PUBLISHED["K_min"], PUBLISHED["K_max"]
    if model.decks:
        refused = [deck for deck in model.decks if extrapolation_policy(deck.derivatives) == "raise"]
        for deck_lo, deck_hi in deck_ranges(refused, model.decks[0].B):
            lo, hi = max(lo, deck_lo), min(hi, deck_hi)
    K_min = lo if K_min is None else K_min
    K_max = hi if K_max is None else K_max
    if not 0 < K_min < K_max:
        raise AnalysisInputError(f"three-span study: the K range [{K_min:g}, {K_max:g}] is empty; the decks' "
                                 "measured derivatives and the given K_min, K_max leave no reduced frequency")
    return float(K_min), float(K_max)


def load(model_file, rho=1.25, damping=0.003, rayleigh_modes=2, n_modes=30, K_min=None, K_max=None, n_K=36,
         compare=None) -> ThreeSpan:
    """The :class:`ThreeSpan` of a model file on the geometric grid ``K_min .. K_max`` (``n_K`` points;
    None: :func:`grid_range`'s); ``compare`` as the notebooks' parameter (None: on only for
    :data:`SHIPPED` with :data:`PUBLISHED`)."""
    model = read_model(model_file)
    K_min, K_max = grid_range(model, K_min, K_max)
    given = {"rho": rho, "damping": damping, "rayleigh_modes": rayleigh_modes, "n_modes": n_modes,
             "K_min": K_min, "K_max": K_max, "n_K": n_K}
    comparison = decide_compare(compare, files={model_file: SHIPPED},
                                values={name: (value, PUBLISHED[name]) for name, value in given.items()})
    return ThreeSpan(model, rho, damping, rayleigh_modes, n_modes, np.geomspace(K_min, K_max, n_K), comparison)
