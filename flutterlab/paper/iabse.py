"""The IABSE TG3.1 benchmark: its published in-wind results, and whether an analysis' inputs are its own.

The benchmark (Diana et al., Structural Engineering International, 2020; data/benchmark/README.md)
publishes in-wind frequencies, damping ratios and flutter speeds for

* step ``"11a"``: the 2-DOF flat plate (the section model of data/modes/section_model.json without
  its lateral DOF, Theodorsen's derivatives without the apparent inertia K^2/32 in A3*, as the benchmark's
  published impedance matrix has them),
* step ``"11c"``: the 3-DOF section model with the measured Storebaelt derivatives,
* step ``"2a"``: the 12-mode full bridge (data/modes/full_bridge_modes.json) with the BB3 derivatives,

all with air density 1.22 kg/m^3 and 0.3 % modal damping.  A notebook compares its results with
these numbers only when :func:`step_of` says its input files are a step's, by their content
(:func:`flutterlab.paper.is_shipped`, the one test of a shipped input), whatever their names.
:func:`is_benchmark_input` asks the same of objects already built (their frequencies, masses,
modal bases and derivatives), for a structure that comes from no file.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..derivatives import FlutterDerivatives
from ..errors import FlutterlabError
from ..modes import Modes
from .comparison import COLUMNS, compare, decimals, half_unit_percent
from .sources import BENCHMARK, DATA, is_shipped
#: The benchmark's air density (kg/m^3) and modal damping ratio.
RHO, DAMPING = 1.22, 0.003
#: The shipped inputs of each step: the structure file and the derivatives (a file, or Theodorsen's).
STEP_INPUTS = {
    "11a": ("modes/section_model.json", "theodorsen"),
    "11c": ("modes/section_model.json", "derivatives/storebaelt_derivatives.csv"),
    "2a": ("modes/full_bridge_modes.json", "derivatives/bb3_derivatives.csv"),
}
STEPS = {
    "11a": "2-DOF flat plate (Theodorsen)",
    "11c": "3-DOF Storebaelt section (measured derivatives)",
    "2a": "full bridge, 12 modes (BB3 derivatives)",
}


def _step(step) -> str:
    step = str(step)
    if step not in STEPS:
        raise FlutterlabError(f"unknown IABSE TG3.1 step {step!r}; known: {', '.join(STEPS)}")
    return step


def published_in_wind(step=None) -> pd.DataFrame:
    """Published in-wind values: columns step, U (m/s), mode (flutterlab's label), f_Hz, damping_ratio."""
    table = pd.read_csv(BENCHMARK / "iabse_tg31_in_wind.csv", comment="#", dtype={"step": str})
    return table if step is None else table[table["step"] == _step(step)].reset_index(drop=True)


def published_flutter_speed(step) -> float:
    """The published flutter speed (m/s) of a step."""
    table = pd.read_csv(BENCHMARK / "iabse_tg31_flutter.csv", comment="#", dtype={"step": str})
    return float(table.loc[table["step"] == _step(step), "U_f"].iloc[0])


#: The allowance (%) added to half a printed unit of the benchmark's flutter speeds (72.3 m/s: 0.07 %): the tolerance
#: with which the source of these values holds its own implementation to them (wawi's test suite,
#: tests/test_IABSE_step11c.py and test_IABSE_step2a.py, test_flutter: ``isclose(V, 72.3 / 69.8, rel_tol=0.01)``).
#: Taken from the reference's source, not from our result; the benchmark's scatter of its participants' flutter
#: speeds, which would argue it from the method, is not in the tables flutterlab has.
FLUTTER_ALLOWANCE = 1.0


def flutter_speed_rows(step, item, U) -> pd.DataFrame:
    """The comparison row of a step's flutter speed ``U`` (m/s) against the published one, held to half a unit
    of its printed last decimal plus :data:`FLUTTER_ALLOWANCE`."""
    text = pd.read_csv(BENCHMARK / "iabse_tg31_flutter.csv", comment="#", dtype=str)
    printed = text.loc[text["step"] == _step(step), "U_f"].iloc[0]
    half = float(half_unit_percent(float(printed), decimals(printed)))
    reason = (f"half a unit of the printed {printed} m/s ({half:.2g} %) + {FLUTTER_ALLOWANCE:g} %, the tolerance the "
              f"value's source holds its own result to (wawi's test suite, test_IABSE_step{_step(step)}.py::test_flutter, "
              f"rel_tol=0.01; paper.iabse.FLUTTER_ALLOWANCE)")
    source = "Diana et al. 2020; wawi test suite" if _step(step) == "2a" else "wawi test suite"
    return compare(f"IABSE TG3.1 step {_step(step)} ({source})", [item], "U_f (m/s)", [float(printed)], [U],
                   half + FLUTTER_ALLOWANCE, reason=reason)


def benchmark_modes(step):
    """The benchmark's structure and derivatives of a step, from the repository's data files."""
    step = _step(step)
    if step == "11a":
        # the benchmark's flat plate: Theodorsen without the apparent inertia K^2/32 in A3* (its published impedance
        # matrix, data/benchmark/iabse_tg31_11a_impedance.csv; tests/test_iabse_flat_plate_inputs.py)
        return Modes.section_from_json(DATA / "modes" / "section_model.json",
                                       FlutterDerivatives.theodorsen(apparent_inertia=False)).select(["V-1", "T-1"])
    if step == "11c":
        return Modes.section_from_json(DATA / "modes" / "section_model.json",
                                       FlutterDerivatives.from_csv(DATA / "derivatives" / "storebaelt_derivatives.csv"))
    return Modes.from_json(DATA / "modes" / "full_bridge_modes.json",
                           FlutterDerivatives.from_csv(DATA / "derivatives" / "bb3_derivatives.csv"))


def _same_derivatives(a, b) -> bool:
    lo = max(a.K_range[0], b.K_range[0], 0.05)
    hi = min(a.K_range[1], b.K_range[1], 6.0)
    if a.K_range != b.K_range or not lo < hi:
        return False
    K = np.geomspace(lo, hi, 64)
    return bool(np.allclose(a.evaluate(K), b.evaluate(K), rtol=1e-12, atol=1e-12))


def step_of(structure_file, derivatives, rho, damping) -> str | None:
    """The step whose inputs these are, or None: ``structure_file`` (a modes or section JSON file) and
    ``derivatives`` (a CSV file, or ``"theodorsen"``) hold the data of the step's shipped files
    (:func:`~flutterlab.paper.is_shipped`: by content, comments and layout aside), and ``rho`` and
    ``damping`` are the benchmark's.  Step 11a is the section model's vertical and torsional DOFs."""
    if not (np.isclose(float(rho), RHO, rtol=1e-12) and np.allclose(damping, DAMPING, rtol=1e-12)):
        return None
    for step, (structure, shipped_derivatives) in STEP_INPUTS.items():
        same_derivatives = (str(derivatives).lower() == "theodorsen" if shipped_derivatives == "theodorsen"
                            else str(derivatives).lower() != "theodorsen" and is_shipped(derivatives, shipped_derivatives))
        if same_derivatives and is_shipped(structure_file, structure):
            return step
    return None


def is_benchmark_input(modes, step, rho, damping) -> bool:
    """True when ``modes`` (with its derivatives), ``rho`` and ``damping`` are the benchmark's for ``step``."""
    reference = benchmark_modes(step)
    if not (np.isclose(float(rho), RHO, rtol=1e-12) and np.allclose(damping, DAMPING, rtol=1e-12)):
        return False
    if len(modes) != len(reference) or list(modes.labels) != list(reference.labels):
        return False
    if not (np.allclose(modes.omega, reference.omega, rtol=1e-12)
            and np.allclose(modes.generalized_mass, reference.generalized_mass, rtol=1e-12)
            and modes.B_ref is not None and np.isclose(modes.B_ref, reference.B_ref, rtol=1e-12)):
        return False
    ours, theirs = modes.aero_terms(), reference.aero_terms()
    return len(ours) == len(theirs) and all(
        t.B == r.B and np.allclose(t.basis, r.basis, rtol=1e-12, atol=0) and _same_derivatives(t.derivatives, r.derivatives)
        for t, r in zip(ours, theirs)
    )


#: The published in-wind values (step, U, mode, quantity) that flutterlab's p-k on the benchmark's inputs does not
#: reproduce to their printed precision (half a unit of the last printed decimal), with the reason or what is known;
#: tests/test_flutter_pk.py holds every other value to that precision and checks that these are still missed.
#: Step 11a with the benchmark's flat plate, Theodorsen without the apparent inertia K^2/32 in A3*
#: (``FlutterDerivatives.theodorsen(apparent_inertia=False)``: its published impedance matrix is that form's,
#: tests/test_iabse_flat_plate_inputs.py); with the full form the torsional frequencies were all 0.56-0.66 % low.
#: The reasons hold no computed value, which would go stale: tests/test_flutter_pk.py prints each published value
#: beside flutterlab's and their difference in units of the last printed decimal (its independent 2-DOF p-k gives
#: flutterlab's to 1e-9).
IN_WIND_KNOWN_MISSES = {
    ("11a", 15, "T-1", "f_Hz"): "the published value lies above the still-air "
                                "0.278 Hz and is not the torsional resonance of the benchmark's own 15 m/s spectrum, whose "
                                "ordinate at 0.278 Hz places it below the still-air value (tests/test_iabse_flat_plate_inputs.py)",
    ("11a", 15, "T-1", "damping_ratio"): "unexplained",
    ("11a", 45, "T-1", "f_Hz"): "unexplained",
    ("11a", 45, "T-1", "damping_ratio"): "unexplained",
    ("11a", 60, "T-1", "f_Hz"): "unexplained",
    ("11a", 60, "T-1", "damping_ratio"): "unexplained",
    ("11a", 75, "T-1", "f_Hz"): "3 % below the flutter speed: unexplained",
    ("11a", 75, "T-1", "damping_ratio"): "3 % below the flutter speed, where the "
                                         "damping falls steeply with U: unexplained",
    ("11a", 15, "V-1", "damping_ratio"): "just outside the rounding",
    ("11a", 45, "V-1", "f_Hz"): "a heavily damped branch (17 %): unexplained",
    ("11a", 45, "V-1", "damping_ratio"): "unexplained",
    ("11a", 60, "V-1", "f_Hz"): "damping 30 %: unexplained",
    ("11a", 60, "V-1", "damping_ratio"): "unexplained",
    ("11a", 75, "V-1", "f_Hz"): "not comparable: the heave branch at 75 m/s is the end of a p-k fixed point that "
                                "disappears at 75.1 m/s, nearly a double root, ill-conditioned (book/flutter.md)",
    ("11a", 75, "V-1", "damping_ratio"): "not comparable: as its frequency",
    # step 11c, the measured Storebaelt table (flutterlab: a cubic spline through it); the benchmark's participants
    # fitted it their own way (wawi: fitted functions), an interpolation effect not estimated here
    ("11c", 60, "L-1", "f_Hz"): "not comparable: the lateral branch leaves the measured range (K < 0.1795) above "
                                "about 56 m/s and is reported so, not extrapolated",
    ("11c", 60, "L-1", "damping_ratio"): "not comparable: as its frequency",
    ("11c", 72, "L-1", "f_Hz"): "not comparable: as at 60 m/s",
    ("11c", 72, "L-1", "damping_ratio"): "not comparable: as at 60 m/s",
    ("11c", 45, "V-1", "damping_ratio"): "unexplained",
    ("11c", 60, "V-1", "damping_ratio"): "unexplained",
    ("11c", 72, "V-1", "f_Hz"): "the ill-conditioned end of a heavily damped "
                                "branch, as for the flat plate",
    ("11c", 72, "V-1", "damping_ratio"): "as its frequency",
    ("11c", 45, "T-1", "f_Hz"): "unexplained",
    ("11c", 45, "T-1", "damping_ratio"): "unexplained",
    ("11c", 60, "T-1", "f_Hz"): "unexplained",
    ("11c", 60, "T-1", "damping_ratio"): "unexplained",
    ("11c", 72, "T-1", "f_Hz"): "0.4 % below the flutter speed: unexplained",
    ("11c", 72, "T-1", "damping_ratio"): "0.4 % below the flutter speed, where "
                                         "the damping falls to zero: unexplained",
    # step 2a, the full bridge's torsional branch, printed to three decimals; BB3 table interpolated as for 11c
    ("2a", 30, "T-S-1", "damping_ratio"): "unexplained",
    ("2a", 45, "T-S-1", "f_Hz"): "unexplained",
    ("2a", 60, "T-S-1", "f_Hz"): "unexplained",
    ("2a", 60, "T-S-1", "damping_ratio"): "unexplained",
    ("2a", 68, "T-S-1", "f_Hz"): "unexplained",
    ("2a", 68, "T-S-1", "damping_ratio"): "2.6 % below the flutter speed: unexplained",
}


def compare_in_wind(table, step, k_sweep=None) -> pd.DataFrame:
    """The published in-wind values of ``step`` beside the p-k ``table`` (from :func:`in_wind`) at the same
    (U, mode), with differences in percent; with ``k_sweep`` (a :class:`FlutterResult`), also the K sweep's
    branch of the same mode interpolated linearly at U."""
    published = published_in_wind(step)
    ours = table.set_index(["U", "mode"])
    rows = []
    for p in published.itertuples():
        key = (float(p.U), p.mode)
        found = key in ours.index
        f = ours.loc[key, "f_Hz"] if found else np.nan
        zeta = ours.loc[key, "damping_ratio"] if found else np.nan
        row = {"U": p.U, "mode": p.mode, "f_Hz benchmark": p.f_Hz, "f_Hz p-k": f,
               "f diff %": 100 * (f - p.f_Hz) / p.f_Hz,
               "zeta benchmark": p.damping_ratio, "zeta p-k": zeta,
               "zeta diff %": 100 * (zeta - p.damping_ratio) / p.damping_ratio}
        if k_sweep is not None:
            branch = k_sweep.branches[k_sweep.branches["mode"] == p.mode].sort_values("U")
            inside = branch.size and branch["U"].min() <= p.U <= branch["U"].max()
            z_sweep = np.interp(p.U, branch["U"], branch["damping_ratio"]) if inside else np.nan
            row["zeta K sweep"] = z_sweep
            row["zeta K sweep diff %"] = 100 * (z_sweep - p.damping_ratio) / p.damping_ratio
        rows.append(row)
    return pd.DataFrame(rows)


# --- buffeting (issue 21): the published RMS responses of steps 11a, 11c and 2a -----------------------------

#: The published RMS values flutterlab misses by more than the benchmark's scatter: (step, U, node, dof). Not
#: passed by a wider bound but listed (data/paper/coverage.csv: absent, with the reason), shown apart by notebook
#: 08 and checked to be still missed by tests/test_buffeting_benchmark.py. The full bridge's midspan lateral RMS at
#: 15 m/s is no longer one since the load's coherence is integrated between the deck nodes (issue 21): sampled at the
#: 71 nodes only, it was +17.6 % (the coherence length U / (f C_uy) = 29 m at the lateral resonance is shorter than
#: the 48 m between nodes, and a sum of exp(-|dx| / l) over nodes overestimates its integral);
#: tests/test_buffeting_benchmark.py checks that explanation. Unexplained so far: the section's torsional response
#: at 15 m/s (-20.0 % against 15 %, wawi's rel_tol; passed by a 20 % bound before issue 24): its resonance sits at
#: Ured = U / (f B) = 1.8, below the Storebaelt table's smallest (5), where the table is held; but the flat plate
#: (the benchmark's Theodorsen, nothing held or continued) is low at 15 m/s too (-17.6 % against 20 %), and there the
#: published spectra (data/benchmark/iabse_tg31_11a_spectra.csv) are reproduced to about a unit of their third digit
#: while their integral is not the published RMS: the published torsional RMS are not the integrals of the published
#: spectra (data/benchmark/README.md), so the miss is not traced to an input of flutterlab's.
BUFFETING_KNOWN_MISSES = {("11c", 15, 0, "alpha")}
#: The published speeds not compared: 11a at 75 m/s is 3 % below the flat plate's flutter speed, where the
#: benchmark's participants scatter far beyond its stated tolerance (tests/test_buffeting_benchmark.py).
BUFFETING_NOT_COMPARED = {("11a", 75)}
#: The quantities of a published RMS row: (dof of BuffetingResult.rms, column, scale by B/2, label).
_RMS_COLUMNS = (("p", "p", False, "RMS p (m)"), ("h", "h", False, "RMS h (m)"),
                ("alpha", "alpha_B2", True, "RMS alpha B/2 (m)"))
_NODE_NAMES = {36: "midspan", 26: "quarter span"}


def published_buffeting(step=None) -> pd.DataFrame:
    """Published RMS responses: step, U (m/s), node, p, h (m), alpha_B2 (RMS alpha times B/2, m) and the
    relative scatter ``tolerance_p``, ``tolerance_h``, ``tolerance_alpha`` the benchmark reports."""
    table = pd.read_csv(BENCHMARK / "iabse_tg31_buffeting_rms.csv", comment="#", dtype={"step": str})
    return table if step is None else table[table["step"] == _step(step)].reset_index(drop=True)


def buffeting_item(step, U, node) -> str:
    """The item of a comparison row: ``"11c, 30 m/s"`` or ``"2a midspan (node 36), 30 m/s"``."""
    where = f" {_NODE_NAMES.get(int(node), 'node')} (node {int(node)})" if step == "2a" else ""
    return f"{step}{where}, {float(U):g} m/s"


def compare_buffeting(step, result, B=31.0):
    """``(rows, misses)``: the published RMS of ``step`` beside ``result`` (a :class:`BuffetingResult` of the
    benchmark's inputs) at the speeds it has, as :func:`flutterlab.paper.compare` rows held to the benchmark's
    scatter, and the :data:`BUFFETING_KNOWN_MISSES` apart (a frame with the same columns, not checked)."""
    rows, misses = [], []
    for r in published_buffeting(step).itertuples():
        if r.U not in result.speeds or (step, int(r.U)) in BUFFETING_NOT_COMPARED:
            continue
        ours = result.rms[(result.rms["U"] == r.U) & (result.rms["node"] == r.node)].iloc[0]
        for dof, column, scaled, label in _RMS_COLUMNS:
            published = getattr(r, column)
            if not np.isfinite(published):
                continue
            value = ours[dof] * (B / 2 if scaled else 1.0)
            tolerance = 100 * getattr(r, f"tolerance_{dof}")
            item = buffeting_item(step, r.U, r.node)
            if (step, int(r.U), int(r.node), dof) in BUFFETING_KNOWN_MISSES:
                misses.append({"table": f"IABSE TG3.1 step {step}", "item": item, "quantity": label, "paper": published,
                               "this_work": value, "difference_percent": 100 * (value / published - 1),
                               "check": "paper", "reference": published, "tolerance_percent": tolerance,
                               "tolerance_reason": "the benchmark's stated scatter",
                               "note": "known miss (paper.iabse.BUFFETING_KNOWN_MISSES)"})
                continue
            rows.append((item, label, published, value, tolerance))
    note = "the benchmark's participants scatter by up to the tolerance; flutterlab is one participant"
    frame = compare(f"IABSE TG3.1 step {step} (Diana et al. 2020; wawi test suite)", [r[0] for r in rows],
                    [r[1] for r in rows], [r[2] for r in rows], [r[3] for r in rows], [r[4] for r in rows], note,
                    reason="the relative scatter of the participants' results the benchmark reports (Diana et al. 2020, "
                           "as in data/benchmark/iabse_tg31_buffeting_rms.csv)")
    return frame, pd.DataFrame(misses, columns=COLUMNS)
