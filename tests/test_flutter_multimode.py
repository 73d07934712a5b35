"""Multi-mode flutter analysis of section models against independent references.

The reference of the 2-DOF test is Theodorsen's classical flutter determinant
(Theodorsen 1935; in the notation of Bisplinghoff, Ashley and Halfman 1955, ch. 9)
written out here with its own circulation function: it shares no code with the
solver (no flutter derivatives, no Eq. (1), no state-space form).
"""

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq
from scipy.special import hankel2

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import AnalysisInputError, ExtrapolationError, FlutterlabError, ModeSelectionError
from flutterlab.flutter import FlutterResult, multimode
from flutterlab.modes import Modes

# The cantilevered airfoil's section (B = 40 m, m = 2e4 kg/m, I_m = 5.44e6 kg m^2/m, the corrected
# inertia of data/models/cantilever_airfoil.py), with Ge and Tanaka's frequencies of Table 1.
SECTION = dict(B=40.0, mass=2.0e4, inertia=5.44e6, omega_h=0.888, omega_alpha=2.152)
RHO = 1.25


def theodorsen_C(k):
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def classical_roots(k, mu, r2, sigma):
    """Roots X = (omega_alpha / omega)^2 of the flutter determinant at k = b omega / U.

    Elastic axis at mid-chord (a = 0) and mass centre on it (x_alpha = 0).  Theodorsen's
    forces (h down, L up, alpha nose-up), harmonic amplitudes divided by pi rho b^3 omega^2
    (lift) and pi rho b^4 omega^2 (moment):
      L / . = eta (-1 + 2iC/k) + alpha (i/k + 2C/k^2 + iC/k)
      M / . = eta (iC/k) + alpha (1/8 - i/(2k) + C/k^2 + iC/(2k))
    Structure: mu ((omega_h/omega)^2 - 1) eta = -L/.,  mu r^2 ((omega_alpha/omega)^2 - 1) alpha = M/.
    """
    C = theodorsen_C(k)
    a11 = np.array([mu * sigma**2, -mu - 1 + 2j * C / k])  # polynomial in X
    a12 = 1j / k + 2 * C / k**2 + 1j * C / k
    a21 = -1j * C / k
    a22 = np.array([mu * r2, -mu * r2 - 1 / 8 + 1j / (2 * k) - C / k**2 - 1j * C / (2 * k)])
    poly = np.polymul(a11, a22)
    poly[-1] -= a12 * a21
    return np.roots(poly)


def classical_flutter(B, mass, inertia, omega_h, omega_alpha, rho):
    """(U_f, omega_f): the k at which a root X becomes real, by Brent on Im(X)."""
    b = B / 2
    mu, r2, sigma = mass / (np.pi * rho * b**2), inertia / (mass * b**2), omega_h / omega_alpha

    def im_root(k):  # the root nearer the torsional branch (smaller real part of X: larger omega)
        X = classical_roots(k, mu, r2, sigma)
        return X[np.argmin(X.real)].imag

    ks = np.geomspace(0.05, 3.0, 400)
    values = np.array([im_root(k) for k in ks])
    j = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))[-1]
    k_f = brentq(im_root, ks[j], ks[j + 1], xtol=1e-14)
    X = classical_roots(k_f, mu, r2, sigma)
    omega_f = omega_alpha / np.sqrt(X[np.argmin(X.real)].real)
    return b * omega_f / k_f, omega_f


@pytest.fixture(scope="module")
def section():
    return Modes.section(**SECTION, derivatives=FlutterDerivatives.theodorsen())


def test_two_dof_section_matches_the_classical_flutter_determinant(section):
    U_ref, omega_ref = classical_flutter(**SECTION, rho=RHO)
    result = multimode(section, rho=RHO)
    assert isinstance(result, FlutterResult)
    c = result.critical
    assert c.U == pytest.approx(U_ref, rel=1e-7)
    assert c.omega == pytest.approx(omega_ref, rel=1e-7)
    assert c.K == pytest.approx(SECTION["B"] * omega_ref / U_ref, rel=1e-7)
    assert SECTION["omega_h"] < c.omega < SECTION["omega_alpha"]  # coalescence flutter
    # the paper's interpolated value sits beside the refined one, close but grid-dependent
    assert c.U_interp == pytest.approx(U_ref, rel=2e-2) and c.U_interp != c.U
    assert "flutter at U =" in result.message


def test_light_section_matches_the_classical_determinant_too():
    light = dict(B=30.0, mass=8.0e3, inertia=6.0e5, omega_h=1.1, omega_alpha=2.9)
    U_ref, omega_ref = classical_flutter(**light, rho=RHO)
    modes = Modes.section(**light, derivatives=FlutterDerivatives.theodorsen())
    c = multimode(modes, rho=RHO).critical
    assert c.U == pytest.approx(U_ref, rel=1e-7) and c.omega == pytest.approx(omega_ref, rel=1e-7)


def test_public_names_are_exported_at_the_top_level():
    import flutterlab

    assert flutterlab.multimode is multimode and flutterlab.FlutterResult is FlutterResult


def test_tables_are_tidy_and_consistent(section):
    result = multimode(section)
    b = result.branches
    assert list(b.columns) == ["branch", "mode", "K", "U", "sigma", "omega", "log_decrement", "damping_ratio"]
    np.testing.assert_allclose(b["U"], SECTION["B"] * b["omega"] / b["K"])
    np.testing.assert_allclose(b["log_decrement"], -2 * np.pi * b["sigma"] / b["omega"])
    np.testing.assert_allclose(b["damping_ratio"], -b["sigma"] / np.hypot(b["sigma"], b["omega"]))
    assert set(b["mode"]) == {"V-1", "T-1"}
    o = result.onsets
    assert {"U", "omega", "K", "U_interp", "omega_interp", "K_interp", "kind", "branch"} <= set(o.columns)
    assert (o["kind"] == "onset").sum() >= 1
    first = o[o["kind"] == "onset"].iloc[0]
    assert first["U"] == result.critical.U
    assert abs(first["sigma"]) < 1e-8 * first["omega"]


def test_participation_names_both_modes(section):
    p = multimode(section).participation
    assert list(p["label"]) == ["V-1", "T-1"]
    assert p["amplitude"].max() == pytest.approx(1.0)
    assert (p["mass_weighted"] > 0.1).all()  # coupled flutter: both modes take part
    # phases relative to the mode of the largest mass-weighted share: that one's is 0, and not -0.000 in a table
    reference = p["mass_weighted"].idxmax()
    assert p.loc[reference, "phase_deg"] == 0.0 and not np.signbit(p.loc[reference, "phase_deg"])
    assert "-0.000" not in p.round(3).to_string()


def test_no_flutter_in_the_range_is_said_plainly(section):
    K = np.linspace(1.5, 5.0, 30)  # wind speeds below the flutter speed (~95 m/s)
    result = multimode(section, K=K)
    assert result.critical is None
    assert result.onsets.empty
    assert result.message.startswith("no branch becomes unstable for K in [1.5, 5]")
    assert "m/s" in result.message
    assert result.K_searched == (1.5, 5.0)
    assert result.participation.empty


def test_a_branch_unstable_from_the_start_is_not_called_an_onset(section):
    result = multimode(section, K=np.linspace(0.2, 0.6, 20))  # all above the flutter speed
    assert result.critical is None
    assert "already unstable" in result.message


def test_damping_delays_flutter_and_can_be_given_per_mode(section):
    U0 = multimode(section).critical.U
    U1 = multimode(section, damping=0.02).critical.U
    U2 = multimode(section, damping=[0.02, 0.02]).critical.U
    assert U1 > U0 and U2 == pytest.approx(U1, rel=1e-10)


def test_still_air_branches_are_the_damped_structural_modes(section):
    xi = [0.01, 0.03]
    result = multimode(section, rho=0.0, damping=xi, K=[1.0, 2.0])
    b = result.branches[result.branches["K"] == 1.0].sort_values("branch")
    omega = np.array([SECTION["omega_h"], SECTION["omega_alpha"]])
    np.testing.assert_allclose(b["damping_ratio"], xi, rtol=1e-10)
    np.testing.assert_allclose(b["omega"], omega * np.sqrt(1 - np.square(xi)), rtol=1e-10)


def test_modal_form_does_not_assume_unit_generalized_mass(section):
    """Scaling a mode shape changes M_r and the modal aero terms, never the flutter speed."""
    base = multimode(section).critical

    class Rescaled:
        def __init__(self, modes, s):
            self._m, self.s = modes, np.asarray(s)
            self.omega, self.labels, self.B_ref = modes.omega, modes.labels, modes.B_ref
            self.generalized_mass = modes.generalized_mass * self.s**2

        def aero_terms(self, kind):
            from flutterlab.aero import AeroTerm

            S = self.s[:, None] * self.s[None, :]
            return [AeroTerm(t.derivatives, t.B, t.basis * S) for t in self._m.aero_terms(kind)]

        def select(self, use):
            return self

    c = multimode(Rescaled(section, [3.0, 0.1])).critical
    # the onset is refined to K_TOLERANCE in K, so U = B omega / K to about that over K (each
    # refinement stops anywhere within it): a tolerance from the method, not a fixed 1e-9
    tolerance = _onset_tolerance(base)
    assert c.U == pytest.approx(base.U, rel=tolerance) and c.omega == pytest.approx(base.omega, rel=tolerance)


def test_plot_returns_a_figure_with_the_critical_point(section):
    fig = multimode(section).plot()
    top, bottom = fig.axes[:2]
    assert "logarithmic decrement" in top.get_ylabel()
    assert len(top.lines) >= 3  # two branches, the zero line, the critical marker


# --------------------------------------------------------------------------- bad input


def test_bad_inputs_raise_flutterlab_errors(section):
    with pytest.raises(AnalysisInputError, match="air density"):
        multimode(section, rho=-1.0)
    with pytest.raises(AnalysisInputError, match="damping"):
        multimode(section, damping=-0.01)
    with pytest.raises(AnalysisInputError, match="damping"):
        multimode(section, damping=[0.01, 0.01, 0.01])
    with pytest.raises(AnalysisInputError, match="positive"):
        multimode(section, K=[0.0, 1.0, 2.0])
    with pytest.raises(AnalysisInputError, match="positive"):
        multimode(section, K=[-1.0, 1.0])
    with pytest.raises(AnalysisInputError, match="aero"):
        multimode(section, aero="exact")
    with pytest.raises(ModeSelectionError, match="empty"):
        multimode(section, use=[])
    with pytest.raises(ModeSelectionError, match="V-7"):
        multimode(section, use=["V-1", "V-7"])


def test_a_grid_outside_the_measured_range_is_refused_up_front():
    measured = FlutterDerivatives.theodorsen(K=np.linspace(0.4, 3.0, 27))
    modes = Modes.section(**SECTION, derivatives=measured)
    with pytest.raises(ExtrapolationError) as error:
        multimode(modes, K=np.linspace(0.2, 2.0, 10))
    assert "0.2" in str(error.value) and "0.4" in str(error.value) and "3" in str(error.value)
    assert isinstance(error.value, FlutterlabError)
    # the default grid stays inside the measured range, and finds the same flutter
    result = multimode(modes)
    assert result.K_searched == pytest.approx((0.4, 3.0))
    exact = multimode(Modes.section(**SECTION, derivatives=FlutterDerivatives.theodorsen())).critical
    assert result.critical.U == pytest.approx(exact.U, rel=2e-3)


def test_selection_by_label_and_index_agree():
    modes = Modes.section(**SECTION, omega_p=0.5, derivatives=FlutterDerivatives.theodorsen())
    a = multimode(modes, use=["V-1", "T-1"]).critical
    b = multimode(modes, use=[0, 2]).critical
    assert a.U == pytest.approx(b.U, rel=1e-12)
    # Theodorsen has no lateral derivatives: the lateral branch is neutral, never a crossing
    full = multimode(modes)
    assert full.critical.U == pytest.approx(a.U, rel=_onset_tolerance(a))
    assert (full.onsets["mode"] != "L-1").all()
    assert isinstance(full.branches, pd.DataFrame)


def test_iabse_full_bridge_with_bb3_meets_the_benchmarks_published_flutter_speed():
    """IABSE TG3.1 step 2a: the 12-mode bridge with deck BB3's derivatives, 0.3 % modal damping.

    Reference: 69.8 m/s (Diana et al., Structural Engineering International 2020), as the
    expected value of the MIT-licensed wawi package's test suite (test_IABSE_step2a.py,
    test_flutter, tolerance 1 %), an implementation independent of this one.
    """
    from pathlib import Path

    data = Path(__file__).resolve().parents[1] / "data"
    modes = Modes.from_json(data / "modes" / "full_bridge_modes.json",
                            FlutterDerivatives.from_csv(data / "derivatives" / "bb3_derivatives.csv"))
    critical = multimode(modes, rho=1.22, damping=0.003).critical
    assert critical.U == pytest.approx(69.8, rel=0.01)
    assert critical.mode == "T-S-1"


def test_rho_and_damping_come_from_the_modes_unless_the_caller_gives_them():
    """A section file's "rho" and "damping_ratio" are used by default; a caller's value wins and is recorded."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "data" / "modes" / "section_model.json"
    modes = Modes.section_from_json(path, FlutterDerivatives.theodorsen())
    assert (modes.rho, modes.damping_ratio) == (1.22, 0.003)
    from_file = multimode(modes)
    explicit = multimode(modes, rho=1.22, damping=0.003)
    assert from_file.critical.U == explicit.critical.U
    assert from_file.inputs["rho"] == 1.22 and from_file.inputs["rho_source"] == str(path)
    assert from_file.inputs["damping_source"] == str(path)
    assert "rho_file" not in explicit.inputs and explicit.inputs["rho_source"] == "caller"
    # the caller's value is used, and the result keeps the file's
    other = multimode(modes, rho=1.25, damping=0.0)
    assert other.inputs["rho"] == 1.25 and other.inputs["rho_file"] == 1.22
    assert other.inputs["damping_file"] == 0.003 and "overrides" in other.inputs["damping_source"]
    # a denser air flutters lower: the file's values were not silently ignored
    assert other.critical.U < from_file.critical.U
    # modes without such values fall back to 1.25 kg/m^3 and no damping
    bare = multimode(Modes.section(**SECTION, derivatives=FlutterDerivatives.theodorsen()))
    assert (bare.inputs["rho"], bare.inputs["damping"]) == (1.25, 0.0)
    assert bare.inputs["rho_source"] == "default"


def test_a_bad_rho_from_a_file_is_reported_with_the_file():
    # what a reader that does not check "rho" would hand over (the readers may refuse it earlier)
    modes = Modes.section(**SECTION, derivatives=FlutterDerivatives.theodorsen(),
                          metadata={"file": "section.json", "rho": -1.0})
    with pytest.raises(AnalysisInputError, match="section.json.*air density"):
        multimode(modes)
    assert multimode(modes, rho=1.25).inputs["rho_file"] == -1.0  # the caller's value is used


def test_the_solvers_stay_functions_after_their_modules_are_imported():
    """Importing a submodule binds it to the package; the solver functions must win (lazy loading did not)."""
    import subprocess
    import sys

    code = ("import flutterlab.flutter.pk, flutterlab.flutter.multimode, flutterlab.flutter.direct\n"
            "import flutterlab, flutterlab.flutter as f\n"
            "assert callable(f.multimode) and callable(f.direct), (f.multimode, f.direct)\n"
            "assert callable(flutterlab.multimode) and callable(flutterlab.direct)\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def _onset_tolerance(critical):
    """What two refinements of one onset may differ by (relative): each stops within K_TOLERANCE
    of the root in K, and the eigenvalues it stops on are exact to about 1e-13 here."""
    from flutterlab.flutter.onset import K_TOLERANCE

    return 2 * K_TOLERANCE / critical.K + 1e-12


def test_no_flutter_says_what_each_branch_was_searched_at():
    """Issue 23: a table that covers Ured 2-6 only searches the torsional branch of a section
    whose flutter (64.4 m/s with the full Theodorsen set) lies beyond it.  The verdict must not
    read "no flutter" up to the largest speed any branch reached: only up to the lowest of the
    branches' highest speeds, which lies below the true onset, with the remedy."""
    import re

    import pandas as pd

    from flutterlab import DERIVATIVE_NAMES

    K = 2 * np.pi / np.linspace(2.0, 6.0, 9)
    frame = pd.DataFrame(FlutterDerivatives.theodorsen().evaluate(K), columns=DERIVATIVE_NAMES)
    frame.insert(0, "K", K)
    truncated = FlutterDerivatives.from_frame(frame[["K", "H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]],
                                              missing="zero")
    # a lateral mode of high frequency (neutral: Theodorsen has no lateral derivatives) reaches
    # the highest speeds at the table's lowest K, as the higher branches did
    section = dict(B=30.0, mass=2e4, inertia=2e6, omega_h=0.6, omega_alpha=1.6, omega_p=4.0)
    true_onset = multimode(Modes.section(**section, derivatives=FlutterDerivatives.theodorsen())).critical.U
    result = multimode(Modes.section(**section, derivatives=truncated))
    assert result.critical is None
    # each branch's speeds, read off its own rows of the branch table
    highest = result.branches.groupby("branch")["U"].max()
    match = re.search(r"flutter above ([0-9.]+) m/s is not excluded", result.message)
    assert match, result.message
    assert float(match.group(1)) == pytest.approx(highest.min(), rel=1e-3)
    assert float(match.group(1)) < true_onset < highest.max()
    assert "derivative table" in result.message
    assert max(len(line) for line in result.message.splitlines()) < 130  # readable without scrolling
    np.testing.assert_allclose(result.searched.set_index("branch")["U_max"], highest, rtol=1e-12)
