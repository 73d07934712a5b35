"""The p-k method (flutterlab.flutter.pk): in-wind frequencies and damping below flutter.

References, none computed by flutterlab:

* an independent p-k written here for a 2-DOF section: Theodorsen's forces with his circulation
  function from Hankel functions (Theodorsen 1935; Bisplinghoff, Ashley and Halfman 1955, ch. 9,
  as in tests/test_flutter_multimode.py), split into a part on the displacement and a part on the
  velocity as Scanlan's Eq. (1) does, a 4x4 state matrix and a plain fixed-point iteration on the
  frequency -- no flutter derivatives, no aerodynamic basis, no tracking code;
* the IABSE Task Group 3.1 benchmark's published in-wind frequencies and damping ratios
  (Diana et al., "IABSE Task Group 3.1 benchmark results. Part 1: numerical analysis of a
  two-degree-of-freedom bridge deck section based on analytical aerodynamics" and "Part 2:
  numerical analysis of a three-degree-of-freedom bridge deck section based on experimental
  aerodynamics", Structural Engineering International 30(3), 2020; and the full-bridge step 2a),
  as tabulated in the public test suite of the MIT-licensed `wawi` package (knutankv/wawi,
  tests/test_IABSE_step11a.py, test_IABSE_step11c.py, test_IABSE_step2a.py), the source of the
  project's benchmark data (data/modes/README.md); transcribed in data/benchmark/;
* the K sweep (:func:`multimode`), whose onset the p-k onset must reproduce to 1e-6: the two force
  forms coincide where the damping vanishes.
"""


from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.special import hankel2

import flutterlab
from flutterlab import paper
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import AnalysisInputError, FlutterlabError
from flutterlab.fem import modal, Model, read_model
from flutterlab.flutter import in_wind, multimode, plot_in_wind
from flutterlab.flutter.pk import COLUMNS, ONSET_COLUMNS, PK_TOLERANCE, _PKProblem, onset_table
from flutterlab.flutter.multimode import ModalProblem
from flutterlab.modes import Modes

from shipped import BB3, CANTILEVER, SECTION_MODEL, STOREBAELT
from shipped import FULL_BRIDGE_MODES as FULL_BRIDGE

#: A modes file the project did not ship as data: a 1200 m simply supported deck, four sine modes (tests/data).
FOUR_MODE_DECK = Path(__file__).parent / "data" / "four_mode_deck.json"

#: The benchmark's common inputs: air density and the modal damping ratio of every mode.
RHO, XI = 1.22, 0.003
#: Step 11a, the flat plate: B = 31 m, m = 22 740 kg/m, I = 2.47e6 kg m^2/m, f = 0.1 and 0.278 Hz.
FLAT_PLATE = dict(B=31.0, mass=22740.0, inertia=2.47e6, omega_h=2 * np.pi * 0.1, omega_alpha=2 * np.pi * 0.278)

#: The published values (data/benchmark/, read by flutterlab.paper.iabse): U -> {mode: (f_Hz, zeta)}.
def published(step):
    table = paper.iabse.published_in_wind(step)
    return {U: {r.mode: (r.f_Hz, r.damping_ratio) for r in rows.itertuples()} for U, rows in table.groupby("U")}


STEP_11A, STEP_11C, STEP_2A = published("11a"), published("11c"), published("2a")


# ------------------------------------------------------------------ an independent 2-DOF p-k

def theodorsen_C(k):
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def theodorsen_forces(k, B, rho):
    """Q (2, 2) complex: the generalized forces on (h, alpha) are omega^2 Q [h, alpha] (harmonic).

    Mid-chord elastic axis; h down, lift up (so the force on h is -L), alpha and moment nose-up;
    k = b omega / U (Theodorsen's, half of flutterlab's K).
    """
    b = B / 2
    C = theodorsen_C(k)
    lift_h = np.pi * rho * b**2 * (-1 + 2j * C / k)          # L / omega^2 per h
    lift_a = np.pi * rho * b**3 * (1j / k + 2 * C / k**2 + 1j * C / k)
    moment_h = np.pi * rho * b**3 * (1j * C / k)
    moment_a = np.pi * rho * b**4 * (1 / 8 - 1j / (2 * k) + C / k**2 + 1j * C / (2 * k))
    return np.array([[-lift_h, -lift_a], [moment_h, moment_a]])


def reference_pk(B, mass, inertia, omega_h, omega_alpha, rho, xi, speeds):
    """Frequencies and damping ratios (n_U, 2) of the heave and torsion branches, plain p-k."""
    M = np.diag([mass, inertia])
    w0 = np.array([omega_h, omega_alpha])
    C = np.diag(2 * xi * w0 * [mass, inertia])
    K = np.diag(w0**2 * [mass, inertia])
    freq, zeta = np.empty((len(speeds), 2)), np.empty((len(speeds), 2))
    guess = w0.copy()
    for i, U in enumerate(speeds):
        for r in range(2):
            w = guess[r]
            for _ in range(500):
                Q = theodorsen_forces(B * w / (2 * U), B, rho)
                # Scanlan's split: the real part acts on the displacement, the imaginary on the velocity
                Ce, Ke = C - w * Q.imag, K - w**2 * Q.real
                A = np.block([[-np.linalg.solve(M, Ce), -np.linalg.solve(M, Ke)], [np.eye(2), np.zeros((2, 2))]])
                lam = np.linalg.eigvals(A)
                lam = lam[lam.imag > 0]
                root = lam[np.argmin(np.abs(lam.imag - w))]
                converged = abs(root.imag - w) < 1e-13 * w
                w = root.imag
                if converged:
                    break
            else:
                raise AssertionError(f"reference p-k did not converge at U = {U}, branch {r}")
            guess[r] = w
            freq[i, r], zeta[i, r] = w / (2 * np.pi), -root.real / abs(root)
    return freq, zeta


@pytest.fixture(scope="module")
def flat_plate():
    return Modes.section(**FLAT_PLATE, derivatives=FlutterDerivatives.theodorsen())


@pytest.fixture(scope="module")
def flat_plate_pk(flat_plate):
    return in_wind(flat_plate, np.arange(2.5, 80.01, 2.5), rho=RHO, damping=XI)


def branch(table, mode):
    return table[table["mode"] == mode].set_index("U")


# ------------------------------------------------------------------ the force split

@pytest.mark.parametrize("derivatives_file", [STOREBAELT, BB3])
def test_scanlan_split_equals_the_complex_mass_on_the_flutter_boundary(derivatives_file):
    """At lambda = i omega the p-k matrix is the K sweep's (Eq. 14), with all 18 derivatives."""
    modes = Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(derivatives_file))
    terms = modes.aero_terms()
    n = len(modes)
    problem = ModalProblem(modes.omega, modes.generalized_mass, np.full(n, XI), terms, 31.0, RHO)
    rng = np.random.default_rng(1)
    K = rng.uniform(0.3, 1.2, 5)
    U = rng.uniform(20.0, 80.0, 5)
    omega = K * U / 31.0
    aero = problem.mass_stack(K) - problem.mass
    for j in range(5):
        lam = 1j * omega[j]
        C_ae, K_ae = omega[j] * aero[j].imag, omega[j] ** 2 * aero[j].real
        pk = lam**2 * problem.mass + lam * (problem.damping - C_ae) + problem.stiffness - K_ae
        sweep = lam**2 * (problem.mass + aero[j]) + lam * problem.damping + problem.stiffness
        np.testing.assert_allclose(pk, sweep, rtol=0, atol=1e-12 * np.abs(sweep).max())
        # and the forces are Scanlan's: the imaginary (velocity) part carries the H1, A2, ... terms
        assert np.abs(aero[j].imag).max() > 0 and np.abs(aero[j].real).max() > 0


# ------------------------------------------------------------------ the independent 2-DOF p-k

@pytest.mark.parametrize("section", [
    dict(FLAT_PLATE, xi=XI, rho=RHO),
    dict(B=40.0, mass=2.0e4, inertia=5.44e6, omega_h=0.888, omega_alpha=2.152, xi=0.0, rho=1.25),
])
def test_two_dof_section_matches_an_independent_pk(section):
    section = dict(section)
    xi, rho = section.pop("xi"), section.pop("rho")
    speeds = np.arange(5.0, 70.01, 5.0)
    freq, zeta = reference_pk(**section, rho=rho, xi=xi, speeds=speeds)
    modes = Modes.section(**section, derivatives=FlutterDerivatives.theodorsen())
    table = in_wind(modes, speeds, rho=rho, damping=xi)
    assert table["converged"].all()
    for r, mode in enumerate(["V-1", "T-1"]):
        rows = branch(table, mode)
        np.testing.assert_allclose(rows["f_Hz"], freq[:, r], rtol=1e-9)
        np.testing.assert_allclose(rows["damping_ratio"], zeta[:, r], rtol=1e-7, atol=1e-12)


# ------------------------------------------------------------------ the IABSE benchmark

#: The published in-wind values as printed (their decimals are their precision).
PRINTED_IN_WIND = pd.read_csv(Path(__file__).parent.parent / "data" / "benchmark" / "iabse_tg31_in_wind.csv",
                              comment="#", dtype=str)


def _check_against_the_printed_values(table, step):
    """Every published in-wind value of ``step`` within half a unit of its last printed decimal of the p-k
    ``table``, except those of :data:`paper.iabse.IN_WIND_KNOWN_MISSES` (with their reasons), which must still
    be outside it (so that the list shrinks when one is reproduced).  Returns the table of differences."""
    ours = table.set_index(["U", "mode"])
    rows = []
    for r in PRINTED_IN_WIND[PRINTED_IN_WIND["step"] == step].itertuples():
        for quantity in ("f_Hz", "damping_ratio"):
            printed = getattr(r, quantity)
            half = 0.5 * 10.0 ** -paper.comparison.decimals(printed)
            value = ours.loc[(float(r.U), r.mode), quantity]
            listed = (step, int(r.U), r.mode, quantity) in paper.iabse.IN_WIND_KNOWN_MISSES
            rows.append((float(r.U), r.mode, quantity, float(printed), value, (value - float(printed)) / (2 * half),
                         half, listed))
    frame = pd.DataFrame(rows, columns=["U", "mode", "quantity", "published", "flutterlab", "units", "half", "listed"])
    print(f"\nstep {step}\n{frame.to_string()}")
    within = (frame["flutterlab"] - frame["published"]).abs() <= frame["half"]
    assert within[~frame["listed"]].all(), frame[~frame["listed"] & ~within]
    assert not within[frame["listed"]].any(), f"now reproduced, remove from IN_WIND_KNOWN_MISSES:\n{frame[frame['listed'] & within]}"
    return frame


def _flutter_speed_within_the_stated_allowance(U, step):
    """The onset against the published flutter speed: half a unit of its printed decimal plus
    ``paper.iabse.FLUTTER_ALLOWANCE`` (the tolerance the values' source holds its own result to), as the paper layer's
    comparison rows (``paper.iabse.flutter_speed_rows``)."""
    row = paper.iabse.flutter_speed_rows(step, "onset", U).iloc[0]
    assert abs(row["difference_percent"]) <= row["tolerance_percent"], row


@pytest.fixture(scope="module")
def benchmark_flat_plate():
    """Step 11a as the benchmark has it: Theodorsen without the apparent inertia K^2/32 in A3* (its published
    impedance matrix is that form's, tests/test_iabse_flat_plate_inputs.py)."""
    return Modes.section(**FLAT_PLATE, derivatives=FlutterDerivatives.theodorsen(apparent_inertia=False))


@pytest.fixture(scope="module")
def benchmark_flat_plate_pk(benchmark_flat_plate):
    return in_wind(benchmark_flat_plate, np.arange(2.5, 80.01, 2.5), rho=RHO, damping=XI)


def test_flat_plate_matches_the_benchmark_step_11a(benchmark_flat_plate_pk):
    """Each published value to half a unit of its last printed decimal, or listed (paper.iabse.IN_WIND_KNOWN_MISSES).

    With the benchmark's flat plate (no apparent inertia in A3*) the torsional frequencies at 30-60 m/s are within
    0.08 % of the published ones; with the full Theodorsen form they were a steady 0.56-0.66 % low (the apparent
    inertia pi rho b^4 / 8 adds 1.1 % to the torsional inertia): the negative control below.  The onset is held as the
    paper layer holds it (half a printed unit plus paper.iabse.FLUTTER_ALLOWANCE).
    """
    frame = _check_against_the_printed_values(benchmark_flat_plate_pk, "11a")
    assert len(frame) == 20  # every published value of the step is compared or listed
    _flutter_speed_within_the_stated_allowance(benchmark_flat_plate_pk.attrs["critical"].U, "11a")


def test_flat_plate_with_the_apparent_inertia_is_not_the_benchmark(flat_plate_pk, benchmark_flat_plate_pk):
    """Negative control: the full Theodorsen form puts every published torsional frequency from 30 to 60 m/s farther
    away than the benchmark's form, by at least the apparent inertia's shift of a frequency, 1 - 1 / sqrt(1 + I_a / I)
    with I_a = pi rho b^4 / 8."""
    b = FLAT_PLATE["B"] / 2
    shift = 1 - 1 / np.sqrt(1 + np.pi * RHO * b**4 / 8 / FLAT_PLATE["inertia"])   # 0.56 %
    full, benchmark = branch(flat_plate_pk, "T-1"), branch(benchmark_flat_plate_pk, "T-1")
    for U in (30, 45, 60):
        f_a = STEP_11A[U]["T-1"][0]
        assert abs(full.loc[U, "f_Hz"] / f_a - 1) > abs(benchmark.loc[U, "f_Hz"] / f_a - 1)
        assert full.loc[U, "f_Hz"] / benchmark.loc[U, "f_Hz"] - 1 < -0.9 * shift


def test_k_sweep_damping_is_not_the_in_wind_damping(benchmark_flat_plate, benchmark_flat_plate_pk):
    """The issue's finding: interpolated at U, the K sweep's torsional damping falls ever further
    below the benchmark's (29 % at 60 m/s, 44 % at 75 m/s) while the p-k stays within 2.5 %."""
    sweep = multimode(benchmark_flat_plate, rho=RHO, damping=XI).branches
    torsion = sweep[sweep["mode"] == "T-1"].sort_values("U")
    pk = branch(benchmark_flat_plate_pk, "T-1")
    for U, values in STEP_11A.items():
        z_a = values["T-1"][1]
        z_sweep = np.interp(U, torsion["U"], torsion["damping_ratio"])
        if U < 45:
            continue  # at low speed both are within 2 % (the K sweep 1 % below the p-k at 15 m/s)
        assert abs(pk.loc[U, "damping_ratio"] - z_a) < abs(z_sweep - z_a)
        if U >= 60:
            assert z_sweep < 0.75 * z_a
    # and the frequencies of both forms stay close (within 2 %)
    f_sweep = np.interp(45, torsion["U"], torsion["omega"]) / (2 * np.pi)
    assert f_sweep == pytest.approx(pk.loc[45, "f_Hz"], rel=0.02)


def test_storebaelt_section_matches_the_benchmark_step_11c():
    """3-DOF section with the measured Storebaelt derivatives (no extrapolation): each published value to half a unit
    of its printed last decimal, or listed (paper.iabse.IN_WIND_KNOWN_MISSES). The lateral branch leaves the measured
    range (K < 0.1795) above about 56 m/s and is reported so."""
    modes = Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))
    table = in_wind(modes, np.arange(30.0, 76.01, 1.0), rho=RHO, damping=XI)
    lateral = branch(table, "L-1")
    assert not lateral.loc[60, "converged"] and "measured range" in lateral.loc[60, "status"]
    _check_against_the_printed_values(table, "11c")
    _flutter_speed_within_the_stated_allowance(table.attrs["critical"].U, "11c")


def test_full_bridge_matches_the_benchmark_step_2a():
    """12 modes, BB3 derivatives: the torsional branch T-S-1 (printed to three decimals), each value to half a unit
    of its last decimal or listed (paper.iabse.IN_WIND_KNOWN_MISSES)."""
    modes = Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(BB3))
    table = in_wind(modes, np.arange(10.0, 72.01, 1.0), rho=RHO, damping=XI)
    torsion = branch(table, "T-S-1")
    assert all(torsion.loc[U, "converged"] for U in STEP_2A)
    _check_against_the_printed_values(table, "2a")
    critical = table.attrs["critical"]
    assert critical.mode == "T-S-1"
    _flutter_speed_within_the_stated_allowance(critical.U, "2a")


# ------------------------------------------------------------------ onset: p-k against the K sweep

def test_in_wind_takes_the_files_rho_and_damping_as_multimode_does():
    """section_model.json carries rho = 1.22 and damping 0.003: by default the p-k uses them, as the K sweep
    does, and says so (it used 1.25 and 0 and found 70.59 m/s against the sweep's 72.19)."""
    from shipped import SECTION_MODEL, STOREBAELT

    section = Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))
    table = in_wind(section, np.arange(60.0, 76.0, 1.0))
    assert table.attrs["inputs"]["rho"] == 1.22 and table.attrs["inputs"]["damping"] == 0.003
    assert str(SECTION_MODEL) in table.attrs["inputs"]["rho_source"]
    assert table.attrs["critical"].U == pytest.approx(multimode(section).critical.U, rel=1e-6)


def _onsets_agree(modes, speeds, **options):
    table = in_wind(modes, speeds, **options)
    sweep = multimode(modes, **options).critical
    pk = table.attrs["critical"]
    assert pk is not None and sweep is not None
    assert pk.U == pytest.approx(sweep.U, rel=1e-6)
    assert pk.omega == pytest.approx(sweep.omega, rel=1e-6)
    assert pk.K == pytest.approx(sweep.K, rel=1e-6)
    assert pk.mode == sweep.mode
    return table


def test_onset_agrees_with_the_k_sweep_on_the_two_dof_theodorsen_section(flat_plate):
    _onsets_agree(flat_plate, np.arange(5.0, 90.01, 5.0), rho=RHO, damping=XI)


@pytest.mark.parametrize("derivatives_file", [BB3, STOREBAELT])
def test_onset_agrees_with_the_k_sweep_on_the_iabse_full_bridge(derivatives_file):
    modes = Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(derivatives_file))
    _onsets_agree(modes, np.arange(40.0, 90.01, 2.0), rho=RHO, damping=XI)


def test_onset_agrees_with_the_k_sweep_on_the_cantilever():
    modes = modal(read_model(CANTILEVER), 7)
    table = _onsets_agree(modes, np.arange(40.0, 130.01, 3.0), rho=1.25)
    # zero structural damping: the lateral branches carry no aerodynamic damping either (Theodorsen
    # has no P*); their round-off must not be taken for onsets
    assert (onset_table(table)["kind"] == "onset").sum() == 1


# ------------------------------------------------------------------ the table and its contract

def test_table_columns_and_relations(flat_plate_pk):
    t = flat_plate_pk
    assert list(t.columns) == COLUMNS
    ok = t[t["converged"]]
    np.testing.assert_allclose(ok["f_Hz"], ok["omega"] / (2 * np.pi))
    np.testing.assert_allclose(ok["K"], FLAT_PLATE["B"] * ok["omega"] / ok["U"])
    np.testing.assert_allclose(ok["log_decrement"], -2 * np.pi * ok["sigma"] / ok["omega"])
    np.testing.assert_allclose(ok["damping_ratio"], -ok["sigma"] / np.hypot(ok["sigma"], ok["omega"]))
    assert set(t["mode"]) == {"V-1", "T-1"} and set(t["branch"]) == {0, 1}
    assert {"onsets", "critical", "message", "tolerance", "method"} <= set(t.attrs)
    assert t.attrs["method"] == "p-k" and t.attrs["message"].startswith("p-k: flutter at U =")
    # still air limit: at 2.5 m/s the branches are the damped structural modes
    low = t[t["U"] == 2.5].set_index("mode")
    assert low.loc["T-1", "f_Hz"] == pytest.approx(0.278, rel=0.01)
    assert low.loc["V-1", "damping_ratio"] > XI and low.loc["T-1", "damping_ratio"] > XI


def test_tables_can_be_concatenated_and_filtered(flat_plate, flat_plate_pk):
    """pandas compares attrs when it concatenates: they must be plain values, not frames."""
    other = in_wind(flat_plate, [85.0, 90.0], rho=RHO, damping=XI)
    joined = pd.concat([flat_plate_pk, other], ignore_index=True)
    assert len(joined) == len(flat_plate_pk) + len(other)
    assert flat_plate_pk[flat_plate_pk["mode"] == "T-1"].attrs["method"] == "p-k"
    onsets = onset_table(flat_plate_pk)
    assert list(onsets.columns) == ONSET_COLUMNS and len(onsets) == 1
    assert onsets["U"].iloc[0] == flat_plate_pk.attrs["critical"].U


def test_each_converged_root_satisfies_the_pk_condition_to_the_stated_tolerance(flat_plate):
    """Re-solve at the reported omega: the branch's root has that frequency to PK_TOLERANCE."""
    table = in_wind(flat_plate, [20.0, 50.0, 70.0], rho=RHO, damping=XI)
    terms = flat_plate.aero_terms()
    problem = ModalProblem(flat_plate.omega, flat_plate.generalized_mass, np.full(2, XI), terms, 31.0, RHO)
    pk = _PKProblem(problem, terms)
    rows = table[table["converged"]]
    lam, _, oscillatory = pk.roots(rows["U"].to_numpy(), rows["omega"].to_numpy())
    for i, (w, s) in enumerate(zip(rows["omega"], rows["sigma"])):
        root = lam[i][oscillatory[i]][np.argmin(np.abs(lam[i][oscillatory[i]] - (s + 1j * w)))]
        assert abs(root.imag - w) <= 10 * PK_TOLERANCE * w
        assert abs(root.real - s) <= 1e-8 * abs(root)


def test_roots_outside_the_measured_range_are_reported_not_extrapolated():
    modes = Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))
    # at 10 m/s U/(fB) is 3.2 for heave and 1.2 for torsion, below the measured 5; 6.2 for the lateral mode
    table = in_wind(modes, [10.0, 45.0], rho=RHO, damping=XI)
    low = table[(table["U"] == 10.0) & (table["mode"] != "L-1")]
    assert not low["converged"].any()
    assert table[(table["U"] == 10.0) & (table["mode"] == "L-1")]["converged"].all()
    # the fixed point lies above the table's K_max (the secant's trials are clipped to it and push out)
    assert (low["outcome"] == "outside the table").all()
    assert low["status"].str.contains("needs K above the derivatives' measured range").all()
    assert low["damping_ratio"].isna().all()
    assert "2 outside the table" in table.attrs["message"] and "not converged" not in table.attrs["message"]


def test_bad_speeds_raise_flutterlab_errors(flat_plate):
    for bad in ([], [0.0, 10.0], [-5.0], [np.nan], "fast"):
        with pytest.raises(AnalysisInputError):
            in_wind(flat_plate, bad)
    with pytest.raises(FlutterlabError):
        in_wind(flat_plate, [10.0], rho=-1.0)
    with pytest.raises(FlutterlabError):
        in_wind(flat_plate, [10.0], damping=[0.01, 0.02, 0.03])


def test_no_flutter_in_the_speeds_is_said_plainly(flat_plate):
    table = in_wind(flat_plate, np.arange(5.0, 50.01, 5.0), rho=RHO, damping=XI)
    assert table.attrs["critical"] is None and onset_table(table).empty
    assert table.attrs["message"].startswith("p-k: no branch becomes unstable for U from 5 to 50 m/s")


def test_selection_and_top_level_export(flat_plate):
    assert flutterlab.in_wind is in_wind and flutterlab.plot_in_wind is plot_in_wind
    modes = Modes.from_json(FULL_BRIDGE, FlutterDerivatives.from_csv(BB3))
    table = in_wind(modes, [40.0, 50.0], use=["V-S-1", "T-S-1"], rho=RHO, damping=XI)
    assert list(table["mode"].unique()) == ["V-S-1", "T-S-1"]
    # following one branch of all 12 modes gives that branch's roots of the full analysis
    alone = in_wind(modes, [40.0, 50.0], rho=RHO, damping=XI, follow="T-S-1")
    every = in_wind(modes, [40.0, 50.0], rho=RHO, damping=XI)
    assert list(alone["mode"].unique()) == ["T-S-1"]
    np.testing.assert_allclose(alone["omega"], branch(every, "T-S-1")["omega"], rtol=1e-10)
    for bad in ("X-1", 99, []):
        with pytest.raises(AnalysisInputError):
            in_wind(modes, [40.0], follow=bad)


def test_plot_is_readable_with_the_legend_outside(flat_plate, flat_plate_pk):
    reference = paper.iabse.published_in_wind("11a")
    fig = plot_in_wind(flat_plate_pk, reference=reference, k_sweep=multimode(flat_plate, rho=RHO, damping=XI),
                       reference_label="IABSE TG3.1 step 11a")
    width, _ = fig.get_size_inches() * fig.dpi
    assert width >= 1280
    assert len(fig.axes) == 2 and fig.legends
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "V-1" in labels and "T-1" in labels   # named by their modes, as everywhere (issue 23: one numbering)
    assert "IABSE TG3.1 step 11a" in labels and any(label.startswith("K sweep") for label in labels)
    assert any(label.startswith("p-k onset") for label in labels)
    log = plot_in_wind(flat_plate_pk, quantity="log_decrement")
    assert "logarithmic" in log.axes[1].get_ylabel()
    with pytest.raises(AnalysisInputError):
        plot_in_wind(flat_plate_pk, quantity="zeta")


# ------------------------------------------------------------------ outcomes, the onset on the grid, coverage

def independent_fixed_points(U, B, mass, inertia, omega_h, omega_alpha, rho, xi, n=1500):
    """Every frequency where an oscillatory root of the independent 2-DOF p-k equation (Theodorsen's
    forces, no flutterlab code) has Im lambda = omega: the sign changes of Im lambda_r(omega) - omega
    on a fine grid, the roots r sorted by Im lambda where both oscillate."""
    M = np.diag([mass, inertia])
    w0 = np.array([omega_h, omega_alpha])
    C, K = np.diag(2 * xi * w0 * [mass, inertia]), np.diag(w0**2 * [mass, inertia])
    grid = np.geomspace(0.01, 3.0, n)
    g = np.full((n, 2), np.nan)
    for i, w in enumerate(grid):
        Q = theodorsen_forces(B * w / (2 * U), B, rho)
        Ce, Ke = C - w * Q.imag, K - w**2 * Q.real
        A = np.block([[-np.linalg.solve(M, Ce), -np.linalg.solve(M, Ke)], [np.eye(2), np.zeros((2, 2))]])
        lam = np.sort(np.linalg.eigvals(A).imag)
        osc = lam[lam > 1e-9 * w][-2:]
        g[i, 2 - osc.size:] = osc - w
    found = []
    for r in range(2):
        s = np.sign(g[:, r])
        j = np.flatnonzero(np.isfinite(s[:-1]) & np.isfinite(s[1:]) & (s[:-1] * s[1:] < 0))
        found.extend(grid[j])
    return np.sort(found)


def test_a_heave_branch_past_its_fold_is_overdamped_not_unconverged(flat_plate):
    """The issue's 'roots not converged' on a Theodorsen deck: above 75 m/s the flat plate's heave
    branch has no p-k root at all (the independent p-k's only fixed point is the torsional branch's),
    so the table says "overdamped" with that reason; on the old main it said "not converged in 60
    iterations" (and then "converged onto the root of branch 1").  No root is left unconverged."""
    speeds = np.arange(5.0, 100.01, 5.0)
    table = in_wind(flat_plate, speeds, rho=RHO, damping=XI)
    assert (table["outcome"] != "not converged").all() and (table["outcome"] != "lost").all()
    heave, torsion = branch(table, "V-1"), branch(table, "T-1")
    for U in (80.0, 90.0, 100.0):
        points = independent_fixed_points(U, **FLAT_PLATE, rho=RHO, xi=XI)
        # one fixed point, the torsional branch's (the grid's spacing, 0.4 %, bounds the match)
        assert len(points) == 1 and points[0] == pytest.approx(torsion.loc[U, "omega"], rel=4e-3)
        assert heave.loc[U, "outcome"] == "overdamped" and "no oscillatory p-k root" in heave.loc[U, "status"]
    for U in (50.0, 70.0):  # below the fold the heave branch's root exists and is converged
        assert heave.loc[U, "outcome"] == "converged"
        assert np.min(np.abs(independent_fixed_points(U, **FLAT_PLATE, rho=RHO, xi=XI) / heave.loc[U, "omega"] - 1)) < 4e-3
    assert "overdamped" in table.attrs["message"] and "not converged" not in table.attrs["message"]


def test_the_report_run_on_a_theodorsen_deck_leaves_no_root_unconverged():
    """The report's p-k section (40 speeds up to 1.3 U_f, the participating branches) on the 1200 m
    four-mode deck with a Theodorsen table over Ured 2-20 and with the analytic set: on the old main
    24 and 10 of 80 roots were 'not converged'; every one now has its outcome and the evidence."""
    from flutterlab.app import workflow
    table_set = FlutterDerivatives.theodorsen(K=2 * np.pi / np.linspace(2.0, 20.0, 19))
    for derivatives in (table_set, FlutterDerivatives.theodorsen()):
        modes = Modes.from_json(FOUR_MODE_DECK, derivatives)
        result = multimode(modes)
        U_lo, U_hi = result.U_searched
        top = 1.3 * result.critical.U
        speeds = np.linspace(max(U_lo, 0.05 * top), min(top, U_hi), 40)
        follow = list(workflow.participating(result)["label"])
        table = in_wind(modes, speeds, rho=result.inputs["rho"], damping=result.inputs["damping"], follow=follow)
        assert not (table["outcome"] == "not converged").any()
        outside = table[table["outcome"] == "outside the table"]
        if derivatives is table_set:
            # a root outside the table is one whose branch frequency needs a K beyond it: the
            # neighbouring converged root of that branch lies within a step of the table's end
            assert len(outside) and derivatives.K_range[0] > 0
        else:
            assert outside.empty  # the analytic set has no range
        assert table.attrs["critical"].U == pytest.approx(result.critical.U, rel=1e-6)


def test_damping_of_both_forms_agrees_at_the_onset(flat_plate):
    """At the K sweep's onset the p-k damping is zero to the accuracy of that onset: the K sweep
    refines K to K_TOLERANCE (relative), so its U_f is good to about U_f K_TOLERANCE, and the p-k
    damping there is at most the slope d(zeta)/dU times twice that (the p-k's own U_TOLERANCE and
    PK_TOLERANCE are smaller still).  Away from the onset the two forms give different damping
    (module docstring of flutterlab.flutter.pk): here only the onset is compared."""
    from flutterlab.flutter.onset import K_TOLERANCE
    sweep = multimode(flat_plate, rho=RHO, damping=XI).critical
    U_f = sweep.U
    table = branch(in_wind(flat_plate, [0.99 * U_f, U_f, 1.01 * U_f], rho=RHO, damping=XI), sweep.mode)
    zeta = table["damping_ratio"].to_numpy()
    slope = (zeta[2] - zeta[0]) / (0.02 * U_f)
    assert abs(zeta[1]) <= 2 * abs(slope) * U_f * K_TOLERANCE
    assert table["f_Hz"].iloc[1] == pytest.approx(sweep.omega / (2 * np.pi), rel=2 * K_TOLERANCE)


def test_a_speed_on_the_onset_itself_still_gives_the_critical_state(flat_plate):
    """A grid that contains the onset found by a first run: the damping there is numerically zero
    (no sign), and Brent's bracket extends to the next speed with a sign.  On the old main
    attrs["critical"] became None (and design_summary needed a 120-speed grid to avoid it)."""
    first = in_wind(flat_plate, np.arange(5.0, 90.01, 5.0), rho=RHO, damping=XI).attrs["critical"]
    speeds = np.r_[np.arange(5.0, 75.01, 5.0), first.U, 80.0, 85.0]
    again = in_wind(flat_plate, speeds, rho=RHO, damping=XI).attrs["critical"]
    assert again is not None
    # both are Brent's zero of the same sigma(U) to U_TOLERANCE (1e-11 relative)
    assert again.U == pytest.approx(first.U, rel=1e-10) and again.mode == first.mode


def test_no_flutter_on_a_truncated_table_says_what_each_branch_covered():
    """A table cut to Ured 2-6 (the issue's): the four-mode deck's torsional branch flutters at
    84 m/s with the full Theodorsen set, but the cut table reaches that branch's frequency only
    up to a moderate speed.  The verdict must not read as 'safe to the highest speed': it names the
    branch that was covered least far and says flutter above it is not excluded, with the remedy."""
    full = multimode(Modes.from_json(FOUR_MODE_DECK, FlutterDerivatives.theodorsen())).critical
    cut = FlutterDerivatives.theodorsen(K=2 * np.pi / np.linspace(2.0, 6.0, 9))
    modes = Modes.from_json(FOUR_MODE_DECK, cut)
    speeds = np.linspace(5.0, 120.0, 24)
    table = in_wind(modes, speeds)
    assert table.attrs["critical"] is None
    searched = pd.DataFrame(table.attrs["searched"])
    K_lo, K_hi = cut.K_range
    B = modes.B_ref
    for row in searched.itertuples():
        rows = table[table["branch"] == row.branch]
        ok = rows[rows["outcome"] == "converged"]
        # a converged root's K is inside the table, and the speeds beyond the branch's range are outside it
        assert ((ok["K"] >= K_lo * (1 - 1e-12)) & (ok["K"] <= K_hi * (1 + 1e-12))).all()
        assert (rows[rows["U"] > row.U_max]["outcome"] == "outside the table").all()
        # the highest covered speed is within one grid step of B omega / K_min of the branch
        assert B * ok["omega"].iloc[-1] / K_lo == pytest.approx(row.U_max, abs=speeds[1] - speeds[0])
    limiting = searched.loc[searched["U_max"].idxmin()]
    assert limiting["U_max"] < full.U < speeds[-1]
    message = table.attrs["message"]
    assert message.startswith("p-k: no branch becomes unstable for U from 5 to 120 m/s")
    assert f"the branch of {limiting['mode']} from" in message
    assert f"flutter above {limiting['U_max']:.4g} m/s is not excluded" in message
    assert "a derivative table that reaches lower K" in message
