r"""The cantilevered thin airfoil of the paper's section 4.1.1 (notebook 02): Tables 1, 2 and 3, Fig. 4.

A straight cantilever 200 m long and 40 m wide, eight space beams, Theodorsen's thin-airfoil
derivatives, :math:`\rho` = 1.25 kg/m^3, no structural damping (after Ge and Tanaka 2000).
:class:`Cantilever` holds one analysis of a model file (the paper's or any other) and computes what
the notebook shows, each analysis once:

* Table 1 (natural frequencies, matched by mode label): :meth:`Cantilever.table_1_rows`, with the
  misprinted section properties (:meth:`~Cantilever.printed_properties`,
  :meth:`~Cantilever.inertia_misprint`) and the closed forms of the torsion rows
  (:meth:`~Cantilever.torsion_chain`);
* Table 2 (the multi-mode analysis of Eqs. 19-21 with the first 2, 3, 4 and 7 modes):
  :meth:`~Cantilever.multimode_table`, :meth:`~Cantilever.table_2_rows`;
* Fig. 4 (the two branches of the two-mode analysis): :attr:`~Cantilever.two_modes`;
* Table 3 (the direct analysis of Eqs. 13-17 and the classical estimates):
  :meth:`~Cantilever.classical_table`, :meth:`~Cantilever.overlap_check`,
  :meth:`~Cantilever.table_3_rows`, :meth:`~Cantilever.not_reproduced`.

What every compared row is held to is data here, next to the rows it belongs to (``PRINTED_1``,
``INDEPENDENT_1``, ``INTERPOLATION_ALLOWANCE``, ``PAPER_ROWS_3``, ``NOTES_*``; the regression rows' recorded
values in data/paper/regression.csv).  Everything about the paper's numbers returns None unless the
comparison is on (the shipped inputs: :data:`SHIPPED`, :data:`PUBLISHED`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from ..derivatives import FlutterDerivatives
from ..fem import modal, read_model
from ..flutter import classical, direct, multimode
from .comparison import (Table, Text, compare as compare_rows, half_unit_percent as comparison_half_unit, paper_table,
                         printed_decimals, table)
from .sources import Comparison, decide_compare
from .studies import (critical_row, describe_critical, frequencies_by_label, fundamental_labels, modal_coupling,
                      torsion_frequencies, with_scaled_sections)

#: The shipped model file the paper's numbers belong to (under data/).
SHIPPED = "models/cantilever_airfoil.json"
#: The paper's analysis parameters: air density, damping ratio, natural modes computed (T-4 is the 8th).
PUBLISHED = {"rho": 1.25, "damping": 0.0, "n_modes": 10}

# ----------------------------------------------------------------------------- Table 1

#: Table 1's modes the element reproduces to the printed digits: held to half a unit of the printed third
#: decimal (0.06 % for V-1, 0.008 % for T-2), nothing added.  The other three are tested against the closed
#: form that explains them (:data:`INDEPENDENT_1`), the paper's value shown beside it.
PRINTED_1 = ("V-1", "T-1", "V-2", "T-2")
#: First root of the clamped-free beam's frequency equation cos(x) cosh(x) = -1.
BETA_1 = 1.8751040687119611
#: Table 1's rows tested against a closed form: label -> (closed form, tolerance %, its reason).
INDEPENDENT_1 = {
    "L-1": ("continuum", 0.01,
            "Euler-Bernoulli continuum (1.8751^2 sqrt(EI/(m L^4))); 8 cubic Hermite elements converge on the first "
            "bending mode as h^4 (tests/test_fem_modal.py): 1 element is 0.5 % off, 8 are about 0.5 % / 8^4 = 1e-4 %"),
    "T-3": ("consistent", 1e-6,
            "the closed form of 8 linear torsion elements with consistent inertia: the model is that chain, so only "
            "the eigen-solve's round-off (~1e-12 relative) separates them"),
    "T-4": ("consistent", 1e-6,
            "the closed form of 8 linear torsion elements with consistent inertia: the model is that chain, so only "
            "the eigen-solve's round-off (~1e-12 relative) separates them"),
}
NOTES_1 = {
    "L-1": "Lateral bending with the corrected stiffness 1.8e8 MPa m^4: ours equals the Euler-Bernoulli "
           "continuum (8.339 rad/s); the paper's 8.390 is 0.6 % above it, which a converged cubic element "
           "cannot be; origin unknown.",
    "T-3": "Consistent-inertia linear torsion elements give upper bounds of the continuum 10.781 rad/s; "
           "ours (11.217) is the closed-form value of 8 such elements. The paper's 10.717 lies below the "
           "continuum, so it cannot come from this element with consistent inertia (Ge and Tanaka's 10.350 "
           "is the lumped-inertia chain's); not reproducible.",
    "T-4": "As T-3: ours (16.288) is the consistent 8-element chain's closed form, above the continuum "
           "15.093 rad/s; the paper's 14.121 is below the continuum and is neither the consistent nor "
           "the lumped (13.933) chain's value; not reproducible. Matched by label: our 7th mode is V-3.",
}
TORSION_MODES = ("T-1", "T-2", "T-3", "T-4")

# ----------------------------------------------------------------------------- Table 2

#: The paper's step 4 interpolates the onset linearly between the grid's K on a grid it does not state; our
#: refined onset is the exact crossing.  On a grid of Delta K = 0.1 (an assumption) that interpolation moves U_f
#: by 0.20-0.27 % and omega_f by 0.06-0.08 % on this airfoil (tests/test_flutter_direct.py computes it for the
#: 2-mode and the direct analysis): the allowance, (U, omega) in percent, added to half a printed unit.
INTERPOLATION_ALLOWANCE = (0.3, 0.1)
INTERPOLATION_REASON = ("the paper's step-4 linear interpolation in K (on Delta K = 0.1 it moves U_f by 0.20-0.27 %, "
                        "omega_f by 0.06-0.08 %: tests/test_flutter_direct.py)")
NOTE_3_MODES = ("The paper prints the same value for 2 and 3 modes; the refined onset rises by 0.26 % with "
                "the third mode (V-2), which a linear interpolation on a coarse Delta K need not resolve "
                "(tests/test_flutter_direct.py tests this explanation); a regression row.")
NOTE_INTERP = ("The paper's step-4 linear interpolation, on our grid (41 geometric points, refined near "
               "sign changes); it depends on the grid, and the paper's Delta K is not stated: a regression row.")


def printed_tolerance(value, n_decimals, allowance=0.0, why=""):
    """``(tolerance %, reason)`` of a row held to the paper: half a unit of its last printed decimal plus
    ``allowance`` (%), argued by ``why``."""
    half = float(comparison_half_unit(value, n_decimals))
    reason = f"half a unit of the printed {n_decimals}-decimal value ({half:.2g} %)"
    return half + allowance, (reason + f" + {allowance:g} %: {why}" if allowance else reason)


# ----------------------------------------------------------------------------- Table 3

#: Table 3's rows held to the paper (half a printed unit plus :data:`INTERPOLATION_ALLOWANCE`): the present
#: analyses.  The classical rows are regression rows (data/paper/regression.csv): our evaluation of each formula
#: as flutterlab.flutter.classical states it, with Ge and Tanaka's frequencies; the printed values are 0.1-5 % off
#: them for reasons the paper does not give (NOTES_3), and the formulas are tested in
#: tests/test_flutter_classical.py against the flutter determinant.
PAPER_ROWS_3 = ("Present, Direct", "Present, Two modes")
NOTES_3 = {
    "Simiu and Scanlan (1996), Two modes": (
        "Scanlan's two-mode determinant of a section with Theodorsen's derivatives and Ge and Tanaka's frequencies "
        "is the exact flat plate (95.57 m/s, as Kloppel's row); the printed 96.26 / 1.749 are 0.7-0.9 % off it, "
        "for a reason the paper does not give."),
    "Rocard (1963), Empiric": "Rocard's formula as flutterlab.flutter.classical states it, with Ge and Tanaka's frequencies.",
    "Selberg (1961), Empiric": "Selberg's formula as flutterlab.flutter.classical states it, with Ge and Tanaka's frequencies.",
    "ECCS (1987), Kloppel": (
        "Kloppel and Thiele's diagrams give the exact flutter speed of Theodorsen's 2-DOF flat plate; "
        "solved exactly (k-method; the flutter determinant in the tests) it is 95.57 m/s with Ge and "
        "Tanaka's frequencies, 95.72 with ours. The printed 100.6 (quoted from Ge and Tanaka, probably read "
        "from design charts) is not reproducible with the method as we state it; the paper states no other input."),
    "Put (1976), Put": (
        "Van der Put's closed-form approximation of Kloppel's diagrams, as given in flutterlab.flutter.classical, "
        "gives 111.7 m/s (112.0 with our frequencies), 4.1 % above the printed 107.3, which is not "
        "reproducible with the formula as we state it (its constant 0.72 unchecked against the 1976 source). The approximation itself is 17 % above the exact "
        "flat plate (95.57 m/s)."),
}
#: Table 3's rows reproduced: (reference, method) -> the key of :meth:`Cantilever.table_3_values`.
TABLE_3_ROWS = {
    ("Present", "Direct"): "direct", ("Present", "Two modes"): "two modes",
    ("Simiu and Scanlan (1996)", "Two modes"): "Simiu-Scanlan", ("Rocard (1963)", "Empiric"): "Rocard",
    ("Selberg (1961)", "Empiric"): "Selberg", ("ECCS (1987)", "Kloppel"): "Kloppel",
    ("Put (1976)", "Put"): "van der Put",
}


def classical_estimates(B, m, I_m, omega_h, omega_alpha, rho) -> dict:
    """The classical estimates of Table 3 for a section (``flutterlab.flutter.classical``): Simiu and
    Scanlan's two-mode determinant with Theodorsen's derivatives (U and omega), Rocard, Selberg,
    Kloppel and Thiele's exact flat plate and van der Put's approximation of it (U, m/s)."""
    s = dict(B=B, m=m, I_m=I_m, omega_h=omega_h, omega_alpha=omega_alpha, rho=rho)
    scanlan = classical.scanlan_two_mode(derivatives=FlutterDerivatives.theodorsen(), **s)
    return {"Simiu-Scanlan U": scanlan[0], "Simiu-Scanlan omega": scanlan[1],
            "Rocard": classical.rocard(**s), "Selberg": classical.selberg(**s),
            "Kloppel": classical.kloppel_thiele(**s)[0], "van der Put": classical.van_der_put(**s)}


@dataclass
class Cantilever:
    """One analysis of a cantilever model: its modes, the multi-mode and direct analyses, the tables.

    Build it with :func:`load`.  ``compare`` is the notebook's switch
    (:func:`~flutterlab.paper.decide_compare`): every method about the paper's numbers returns None
    when it is off.
    """

    model: object
    rho: float
    damping: float
    n_modes: int
    compare: Comparison

    # --------------------------------------------------------------- the structure

    @property
    def section(self):
        return self.model.beams[0].section

    @property
    def B(self) -> float:
        return self.model.decks[0].B

    @property
    def m(self) -> float:
        return self.section.mass

    @property
    def I_m(self) -> float:
        return self.section.mass_inertia

    @property
    def GJ(self) -> float:
        return self.section.G * self.section.J

    @property
    def span(self) -> float:
        return float(np.ptp([xyz[0] for xyz in self.model.nodes.values()]))

    @property
    def n_elements(self) -> int:
        return len(self.model.beams)

    @cached_property
    def modes(self):
        return modal(self.model, self.n_modes)

    @cached_property
    def fundamental(self) -> dict:
        """The first lateral, vertical and torsional modes, by shape (None where there is none)."""
        return fundamental_labels(self.modes)

    def describe(self) -> Text:
        """The model's section properties and fundamental modes."""
        f = self.fundamental
        return Text([f"model: m = {self.m:.4g} kg/m, I_m = {self.I_m:.4g} kg m^2/m, GJ = {self.GJ:.4g} N m^2, "
                     f"B = {self.B:g} m,",
                     f"span = {self.span:g} m, {self.n_elements} elements; fundamental modes "
                     + ", ".join(f"{kind} {f[kind] or 'none among these modes'}" for kind in ("L", "V", "T"))])

    def mode_table(self) -> Table:
        """The natural modes with their labels (V/L/T and rank), as Table 1 names them."""
        return table(self.modes.table[["label", "omega", "f_Hz", "dominant", "ordinal"]], digits=4)

    def _multimode(self, modes, use, **options):
        return multimode(modes, use=use, rho=self.rho, damping=self.damping, **options)

    # --------------------------------------------------------------- Table 1

    def printed_properties(self) -> Table | None:
        """Table 1's V-1, T-1 and L-1 with the section properties as printed in section 4.1.1 (the model
        file's inertia and lateral stiffness divided by ten) and as in the model file (corrected)."""
        if not self.compare:
            return None
        as_printed = modal(with_scaled_sections(self.model, mass_inertia=0.1, I_lateral=0.1), self.n_modes)
        labels = ["V-1", "T-1", "L-1"]
        return table(pd.DataFrame({
            "mode": labels,
            "Table 1 (paper)": paper_table("table_1").set_index("shape").loc[labels, "paper"].astype(float).to_numpy(),
            "as printed": frequencies_by_label(as_printed, labels).to_numpy(),
            "model file (corrected)": frequencies_by_label(self.modes, labels).to_numpy()}), digits=4)

    def inertia_misprint(self) -> Text | None:
        """Why the printed I_m is a misprint: GJ/10 and I_m/10 keep the frequencies but halve the two-mode
        flutter speed (Table 2), and Kloppel's flat plate moves with I_m in the same way."""
        if not self.compare:
            return None
        light = modal(with_scaled_sections(self.model, J=0.1, mass_inertia=0.1), 4)
        two_light = self._multimode(light, [0, 1]).critical
        two_heavy = self.two_modes.critical
        lines = [f"first four frequencies, model file:    {np.round(self.modes.omega[:4], 4)}",
                 f"first four frequencies, GJ/10, I_m/10: {np.round(light.omega[:4], 4)}",
                 f"two-mode flutter speed, model file:    U_f = {two_heavy.U:.2f} m/s",
                 f"two-mode flutter speed, GJ/10, I_m/10: U_f = {two_light.U:.2f} m/s "
                 f"({two_light.U / two_heavy.U:.3f} of it)"]
        for inertia in (self.I_m, self.I_m / 10):
            U = classical.kloppel_thiele(self.B, self.m, inertia, self.modes.omega[0], self.modes.omega[1],
                                         rho=self.rho)[0]
            lines.append(f"flat plate (Kloppel), I_m = {inertia:.3g}:  U_f = {U:.2f} m/s")
        return Text(lines)

    def torsion_chain(self) -> Table | None:
        """Table 1's torsion rows against the closed forms of a clamped-free rod
        (:func:`~flutterlab.paper.torsion_frequencies`): the continuum, ``N`` linear elements with
        consistent and with lumped inertia; ours, Ge and Tanaka's (2000) and the paper's."""
        if not self.compare:
            return None
        printed = paper_table("table_1").set_index("shape")
        torsion, N = list(TORSION_MODES), self.n_elements
        args = (self.GJ, self.I_m, self.span, len(torsion))
        return table(pd.DataFrame({
            "mode": torsion,
            "continuum": torsion_frequencies(*args),
            f"consistent, {N} el.": torsion_frequencies(*args, N, "consistent"),
            f"lumped, {N} el.": torsion_frequencies(*args, N, "lumped"),
            "FE": frequencies_by_label(self.modes, torsion).to_numpy(),
            "Ge-Tanaka": printed.loc[torsion, "ge_tanaka_2000"].to_numpy(),
            "paper": printed.loc[torsion, "paper"].to_numpy()}), digits=4)

    def closed_form_1(self, label) -> float:
        """The closed form a Table 1 row of :data:`INDEPENDENT_1` is tested against: the Euler-Bernoulli
        continuum's first lateral frequency, or the consistent torsion chain's (:func:`torsion_frequencies`)."""
        kind = INDEPENDENT_1[label][0]
        if kind == "continuum":
            EI = self.section.E * self.section.I_lateral
            return BETA_1**2 * np.sqrt(EI / (self.m * self.span**4))
        n = TORSION_MODES.index(label) + 1
        return float(torsion_frequencies(self.GJ, self.I_m, self.span, n, self.n_elements, "consistent")[-1])

    def table_1_rows(self) -> pd.DataFrame:
        """Table 1, the natural frequencies matched by label: :data:`PRINTED_1` against the paper to its
        printed precision, :data:`INDEPENDENT_1` against their closed forms (the paper's values shown)."""
        printed = paper_table("table_1").set_index("shape")
        digits = printed_decimals("table_1").set_axis(printed.index)["paper"]
        ours = dict(zip(printed.index, frequencies_by_label(self.modes, list(printed.index)).to_numpy()))
        frames = []
        for label in printed.index:
            if label in PRINTED_1:
                tolerance, reason = printed_tolerance(printed.loc[label, "paper"], int(digits[label]))
                frames.append(compare_rows("Table 1", [label], "omega (rad/s)", [printed.loc[label, "paper"]],
                                           [ours[label]], tolerance, NOTES_1.get(label, ""), reason=reason))
            else:
                _, tolerance, reason = INDEPENDENT_1[label]
                frames.append(compare_rows("Table 1", [label], "omega (rad/s)", [printed.loc[label, "paper"]],
                                           [ours[label]], tolerance, NOTES_1[label], check="independent",
                                           reference=[self.closed_form_1(label)], reason=reason))
        return pd.concat(frames, ignore_index=True)

    # --------------------------------------------------------------- Table 2 and Fig. 4

    @cached_property
    def mode_counts(self) -> list[int]:
        """Table 2's numbers of modes, those the model has."""
        return [int(n) for n in paper_table("table_2")["modes"] if n <= len(self.modes)]

    @cached_property
    def multimode_results(self) -> dict:
        """``{n: FlutterResult}`` of the multi-mode analysis (Eqs. 19-21) with the first n modes (Table 2)."""
        return {n: self._multimode(self.modes, list(range(n))) for n in self.mode_counts}

    @cached_property
    def two_modes(self):
        """The two-mode analysis (the first two modes) of Table 3 and Fig. 4."""
        return self.multimode_results[2] if 2 in self.multimode_results else self._multimode(self.modes, [0, 1])

    def multimode_table(self) -> Table:
        """Table 2 as computed: refined and interpolated onsets by number of modes; with the comparison on,
        the paper's and Ge and Tanaka's columns beside them."""
        rows = []
        for n, result in self.multimode_results.items():
            c = result.critical
            rows.append({"modes": n, "refined U": np.nan if c is None else c.U,
                         "refined omega": np.nan if c is None else c.omega,
                         "interp. U": np.nan if c is None else c.U_interp,
                         "interp. omega": np.nan if c is None else c.omega_interp})
        side = pd.DataFrame(rows)
        if self.compare:
            printed = paper_table("table_2")
            side = side.assign(**{"paper U": printed["paper_U"], "paper omega": printed["paper_omega"],
                                  "G-T U": printed["ge_tanaka_U"], "G-T omega": printed["ge_tanaka_omega"]})
        return table(side, first=["modes", "paper U", "refined U", "paper omega", "refined omega"],
                     digits={"G-T U": 2, "paper U": 2, "refined U": 3, "interp. U": 3,
                             "G-T omega": 3, "paper omega": 3, "refined omega": 4, "interp. omega": 4})

    def missing_onsets(self) -> Text | None:
        """The solver's message for each analysis of Table 2 that finds no flutter (None when all do)."""
        lines = [f"first {n} modes: {r.message}" for n, r in self.multimode_results.items() if r.critical is None]
        return Text(lines) if lines else None

    def lumped_check(self) -> Text:
        """The two-mode onset with consistent and with lumped aerodynamic forces; with the comparison on,
        also with Ge and Tanaka's frequencies of V-1 and T-1 (Table 1) in Scanlan's determinant weighted
        by the modes' overlap."""
        lumped = self._multimode(self.modes, [0, 1], aero="lumped").critical
        lines = [f"two modes, consistent forces:            {describe_critical(self.two_modes.critical)}",
                 f"two modes, lumped forces:                {describe_critical(lumped)}"]
        if self.compare:  # Ge and Tanaka's frequencies belong to the paper's cantilever
            overlap = abs(modal_coupling(self.modes, "V-1", "T-1"))
            gt = paper_table("table_1").set_index("shape")["ge_tanaka_2000"]
            U, omega, _ = classical.scanlan_two_mode(self.B, self.m, self.I_m, gt["V-1"], gt["T-1"],
                                                     FlutterDerivatives.theodorsen(), rho=self.rho, coupling=overlap)
            lines.append(f"two modes, Ge and Tanaka's frequencies:  U_f = {U:.3f} m/s, omega_f = {omega:.4f} rad/s")
        return Text(lines)

    def table_2_rows(self) -> pd.DataFrame:
        """Table 2, refined and interpolated onsets of 2, 3, 4 and 7 modes: the refined ones against the paper
        to half a printed unit plus :data:`INTERPOLATION_ALLOWANCE`; the 3-mode rows (:data:`NOTE_3_MODES`)
        and the interpolated ones (on our grid, :data:`NOTE_INTERP`) regression rows."""
        digits = printed_decimals("table_2")
        frames = []
        for i, row in enumerate(paper_table("table_2").itertuples()):
            c = self.multimode_results[row.modes].critical
            item = f"{row.modes} modes"
            for quantity, paper_value, value, column, allowance in (
                ("U_f (m/s), refined", row.paper_U, c.U, "paper_U", INTERPOLATION_ALLOWANCE[0]),
                ("omega_f (rad/s), refined", row.paper_omega, c.omega, "paper_omega", INTERPOLATION_ALLOWANCE[1]),
            ):
                if row.modes == 3:
                    frames.append(compare_rows("Table 2", [item], quantity, [paper_value], [value], note=NOTE_3_MODES,
                                               check="regression"))
                    continue
                tolerance, reason = printed_tolerance(paper_value, int(digits.loc[i, column]), allowance,
                                                      INTERPOLATION_REASON)
                frames.append(compare_rows("Table 2", [item], quantity, [paper_value], [value], tolerance,
                                           reason=reason))
            frames.append(compare_rows("Table 2", [item, item],
                                       ["U_f (m/s), interpolated", "omega_f (rad/s), interpolated"],
                                       [row.paper_U, row.paper_omega], [c.U_interp, c.omega_interp],
                                       note=NOTE_INTERP, check="regression"))
        return pd.concat(frames, ignore_index=True)

    def participation(self, result=None) -> Table | Text:
        """The critical eigenvector's modal amplitudes (mass-weighted) and phases, of the two-mode analysis."""
        result = self.two_modes if result is None else result
        if result.critical is None:
            return Text([result.message])
        shown = result.participation.round({"omega": 4, "amplitude": 4, "mass_weighted": 4, "phase_deg": 1})
        shown["phase_deg"] += 0.0  # no "-0.0"
        return table(shown)

    # --------------------------------------------------------------- Table 3

    @cached_property
    def direct_result(self):
        """The direct analysis (Eqs. 13-17) of the whole model."""
        return direct(self.model, rho=self.rho, damping=self.damping)

    def flutter_rows(self) -> pd.DataFrame:
        """The onsets of every analysis (Table 2's and the direct one): ``cantilever_flutter.csv``."""
        rows = [critical_row(self.multimode_results[n], analysis=f"first {n} modes") for n in self.mode_counts]
        rows.append(critical_row(self.direct_result, analysis="direct (all DOFs)"))
        return pd.DataFrame(rows)

    @cached_property
    def fundamental_frequencies(self):
        """``(omega_V, omega_T)`` of the fundamental vertical and torsional modes; None without both."""
        V, T = self.fundamental["V"], self.fundamental["T"]
        return tuple(frequencies_by_label(self.modes, [V, T])) if V and T else None

    @cached_property
    def classical_ours(self) -> dict:
        """The classical estimates with our fundamental frequencies ({} without both modes)."""
        if self.fundamental_frequencies is None:
            return {}
        return classical_estimates(self.B, self.m, self.I_m, *self.fundamental_frequencies, self.rho)

    @cached_property
    def classical_ge_tanaka(self) -> dict:
        """The classical estimates with Ge and Tanaka's frequencies of V-1 and T-1 (Table 1), through whom
        the paper quotes its classical values."""
        gt = paper_table("table_1").set_index("shape")["ge_tanaka_2000"]
        return classical_estimates(self.B, self.m, self.I_m, gt["V-1"], gt["T-1"], self.rho)

    def classical_table(self) -> Table | Text:
        """The classical estimates with our frequencies; with the comparison on, beside those with Ge and
        Tanaka's and the change in percent."""
        if not self.classical_ours:
            return Text([f"no classical estimates: the model has no vertical or no torsional mode "
                         f"among the first {self.n_modes}"])
        omega_V, omega_T = self.fundamental_frequencies
        frame = pd.DataFrame({f"ours ({omega_V:.4f}, {omega_T:.4f})": self.classical_ours})
        if self.compare:
            frame.insert(0, "Ge-Tanaka (0.888, 2.152)", pd.Series(self.classical_ge_tanaka))
            frame["change %"] = 100 * (frame.iloc[:, 1] / frame.iloc[:, 0] - 1)
        return table(frame.rename_axis("estimate").reset_index(), digits=3)

    def overlap_check(self) -> Text | None:
        r"""Scanlan's determinant with the cross terms weighted by the overlap
        :math:`c` of the fundamental modes (:func:`~flutterlab.paper.modal_coupling`) against the
        section (:math:`c` = 1) and the multi-mode analysis of the two modes."""
        if not self.classical_ours:
            return None
        V, T = self.fundamental["V"], self.fundamental["T"]
        c = modal_coupling(self.modes, V, T)
        U_c, omega_c, _ = classical.scanlan_two_mode(self.B, self.m, self.I_m, *self.fundamental_frequencies,
                                                     FlutterDerivatives.theodorsen(), rho=self.rho, coupling=abs(c))
        pair = self._multimode(self.modes, [V, T]).critical
        return Text([f"overlap of {V} and {T}: c = {c:.5f}",
                     f"Scanlan two-mode, section (c = 1):  U_f = {self.classical_ours['Simiu-Scanlan U']:.3f} m/s",
                     f"Scanlan two-mode with c:            U_f = {U_c:.3f} m/s, omega_f = {omega_c:.4f} rad/s",
                     f"multi-mode analysis, {V} + {T}:     {describe_critical(pair)}"])

    def table_3_values(self) -> dict:
        """Our (U, omega) of each reproduced row of Table 3 (omega None for the empirical formulas):
        the classical rows with Ge and Tanaka's frequencies."""
        gt, d, two = self.classical_ge_tanaka, self.direct_result.critical, self.two_modes.critical
        return {"direct": (d.U, d.omega), "two modes": (two.U, two.omega),
                "Simiu-Scanlan": (gt["Simiu-Scanlan U"], gt["Simiu-Scanlan omega"]),
                **{name: (gt[name], None) for name in ("Rocard", "Selberg", "Kloppel", "van der Put")}}

    def table_3_rows(self) -> pd.DataFrame:
        """Table 3: the present analyses (:data:`PAPER_ROWS_3`) against the paper to half a printed unit plus
        :data:`INTERPOLATION_ALLOWANCE`; the classical estimates regression rows with :data:`NOTES_3`."""
        values = self.table_3_values()
        printed = paper_table("table_3")
        digits = printed_decimals("table_3")
        frames = []
        for i, row in enumerate(printed.itertuples()):
            key = TABLE_3_ROWS.get((row.reference, row.method))
            if key is None:
                continue
            item = f"{row.reference}, {row.method}"
            U, omega = values[key]
            for quantity, paper_value, value, column, allowance in (
                ("U_f (m/s)", row.U, U, "U", INTERPOLATION_ALLOWANCE[0]),
                ("omega_f (rad/s)", row.omega, omega, "omega", INTERPOLATION_ALLOWANCE[1]),
            ):
                if value is None or pd.isna(paper_value):
                    continue
                note = NOTES_3.get(item, "")
                if item in PAPER_ROWS_3:
                    tolerance, reason = printed_tolerance(paper_value, int(digits.loc[i, column]), allowance,
                                                          INTERPOLATION_REASON)
                    frames.append(compare_rows("Table 3", [item], quantity, [paper_value], [value], tolerance, note,
                                               reason=reason))
                else:
                    frames.append(compare_rows("Table 3", [item], quantity, [paper_value], [value], note=note,
                                               check="regression"))
        return pd.concat(frames, ignore_index=True)

    def not_reproduced(self) -> Table | None:
        """Table 3's other numerical results (Ge and Tanaka, Xie, Cheng), as printed: their methods are not given."""
        if not self.compare:
            return None
        printed = paper_table("table_3")
        return table(printed[[(r, m) not in TABLE_3_ROWS for r, m in zip(printed["reference"], printed["method"])]])

    def direct_participation(self) -> Table | Text:
        """The natural modes the direct analysis' critical eigenvector is made of (energy share above 1e-6)."""
        if self.direct_result.critical is None:
            return Text([self.direct_result.message])
        shares = self.direct_result.participation
        return table(shares[shares["energy_share"] > 1e-6][["label", "omega", "amplitude", "energy_share"]],
                     digits={"omega": 4, "amplitude": 4, "energy_share": 6})


def load(model_file, rho=1.25, damping=0.0, n_modes=10, compare=None) -> Cantilever:
    """The :class:`Cantilever` of a model file; ``compare`` as the notebooks' parameter (None: on only for
    :data:`SHIPPED` with the :data:`PUBLISHED` parameters)."""
    comparison = decide_compare(compare, files={model_file: SHIPPED},
                                values={name: (value, PUBLISHED[name])
                                        for name, value in (("rho", rho), ("damping", damping), ("n_modes", n_modes))})
    return Cantilever(read_model(model_file), rho, damping, n_modes, comparison)
