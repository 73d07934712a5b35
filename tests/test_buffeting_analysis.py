"""flutterlab.buffeting against independent references: closed forms, the p-k damping, invariance.

* SDOF under a white-noise force: ``sigma^2 = S0 pi f_n / (4 zeta k^2)`` (one-sided S0 per Hz; the
  integral of |H|^2 in closed form).  The load is made white by an admittance callable that cancels the
  w spectrum's shape (the admittance multiplies the amplitude, so its square cancels the PSD).
* Davenport's peak factor: that SDOF's up-crossing rate is its natural frequency (sigma_xdot = omega_n
  sigma_x under white noise), so its expected extreme is g(f_n T) sigma;
* the aeroelastic damping: the same white load on the heave mode of a flat plate (Theodorsen) gives the
  resonant closed form with the p-k damping ratio and frequency of :func:`flutterlab.in_wind`;
* the quasi-steady limit: with quasi-steady derivatives, the self-excited stiffness at K -> 0 is the
  aerostatic stiffness of the static coefficients' slopes;
* the divergence speed of a section against ``U_d = sqrt(2 k_alpha / (rho B^2 dCM))``;
* invariance: the full bridge mirrored (x -> -x, nodes in reverse order) gives the mirrored RMS, and a
  cantilever laid along y, or at 30 degrees in plan, the RMS of one laid along x, at the same midspan;
* the load's coherence integral on a uniform deck of length L against
  ``int int exp(-a |x - x'|) dx dx' = 2 (a L - 1 + exp(-a L)) / a^2``: the sub-station rule overestimates it
  (a sum of the kernel over stations h apart exceeds its integral) and converges at order 2 in h.
"""

import dataclasses
import json

import numpy as np
import pytest

import flutterlab
from flutterlab import FlutterDerivatives, Modes, StaticCoefficients, Turbulence
from flutterlab.buffeting import divergence_speed, mean_response, section_divergence_speed
from flutterlab.buffeting.analysis import ModalLoad
from flutterlab.buffeting.static import static_matrices
from flutterlab.conventions import DERIVATIVE_NAMES
from flutterlab.errors import AnalysisInputError, FlutterlabError
from flutterlab.flutter import in_wind
from flutterlab.flutter.multimode import ModalProblem
from flutterlab.flutter.pk import aeroelastic_matrices

from shipped import BB3, FULL_BRIDGE_MODES

B, MASS, INERTIA, F_H, F_A, RHO = 31.0, 22740.0, 2.47e6, 0.1, 0.278, 1.22
ZERO = {name: 0.0 for name in DERIVATIVE_NAMES}


def heave_mode(derivatives):
    return Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                         derivatives=derivatives).select(["V-1"])


def white_w_load(U, wind, coefficients):
    """An admittance making the lift PSD white at U, and the one-sided S0 (N^2/m^2/Hz... per modal unit)."""
    S_w0 = wind.spectra(0.0, U)[1]

    def chi(f_hat):
        return np.sqrt(S_w0 / wind.spectra(f_hat * U / B, U)[1])

    slope = coefficients.force_matrix()[0, 1]  # lift per (rho U B / 2) and unit w
    return chi, (0.5 * RHO * U * B * slope) ** 2 * S_w0


def test_sdof_white_noise_closed_form():
    U, zeta = 30.0, 0.01
    wind = Turbulence(Iu=0.0, Iw=0.05, Lwx=20.0)
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCL=2 * np.pi)
    chi, S0 = white_w_load(U, wind, coefficients)
    modes = heave_mode(FlutterDerivatives.theodorsen().scaled(ZERO))
    result = flutterlab.buffeting(modes, [U], wind=wind, coefficients=coefficients, admittance=chi, rho=RHO,
                                  damping=zeta, f_max=30 * F_H, n_base=2000)
    k = MASS * (2 * np.pi * F_H) ** 2
    expected = np.sqrt(S0 * np.pi * F_H / (4 * zeta * k**2))
    assert result.rms["h"].iloc[0] == pytest.approx(expected, rel=2e-3)
    # the admittance multiplies the amplitude: halving it halves the RMS (a PSD factor would give 1/sqrt 2)
    half = flutterlab.buffeting(modes, [U], wind=wind, coefficients=coefficients, admittance=lambda x: 0.5 * chi(x),
                                rho=RHO, damping=zeta, f_max=30 * F_H, n_base=2000)
    assert half.rms["h"].iloc[0] == pytest.approx(0.5 * result.rms["h"].iloc[0], rel=1e-12)


def test_peak_factor_of_a_white_noise_sdof_is_davenports_at_its_natural_frequency():
    """An SDOF under white noise has sigma_xdot = omega_n sigma_x exactly, so its up-crossing rate
    nu = sqrt(m2 / m0) is f_n and the expected extreme is Davenport's g(f_n T) sigma (the mean is zero)."""
    U, zeta, f_max = 30.0, 0.01, 30 * F_H
    wind = Turbulence(Iu=0.0, Iw=0.05, Lwx=20.0)
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCL=2 * np.pi)
    chi, _ = white_w_load(U, wind, coefficients)
    modes = heave_mode(FlutterDerivatives.theodorsen().scaled(ZERO))
    result = flutterlab.buffeting(modes, [U], wind=wind, coefficients=coefficients, admittance=chi, rho=RHO,
                                  damping=zeta, f_max=f_max, n_base=2000)
    sigma = result.rms["h"].iloc[0]
    for duration in (600.0, 3600.0):
        root = np.sqrt(2 * np.log(F_H * duration))
        g = root + 0.5772156649 / root
        peak = result.peak(duration)
        # m2 misses its tail above f_max, 4 zeta f_n / (pi f_max) of it (|H|^2 ~ (f_n / f)^4 / k^2 there):
        # nu low by half that, g by less
        assert peak["g_h"].iloc[0] == pytest.approx(g, rel=2 * zeta * F_H / (np.pi * f_max))
        assert peak["h_max"].iloc[0] == pytest.approx(peak["g_h"].iloc[0] * sigma, rel=1e-12)
        assert peak["h_min"].iloc[0] == pytest.approx(-peak["g_h"].iloc[0] * sigma, rel=1e-12)


def _theodorsen_heave_rms(U, zeta_s, S0, f_low, f_high):
    """The RMS heave of the flat plate's heave mode under the white lift S0 (one-sided, per Hz), written from
    Theodorsen (1935) instead of from the 18 derivatives: with h = h0 e^(i w t) positive down, his lift (positive
    down) of pure heave is L = pi rho b^2 w^2 h - 2 pi rho U b C(k) i w h, k = w b / U, so that
    (k_s - m w^2 + i c w - L / h) h = F and sigma^2 = int |1 / (...)|^2 S0 df over [f_low, f_high], by adaptive
    quadrature (relative 1e-12) with the resonance as a break point."""
    from scipy.integrate import quad
    from scipy.special import hankel2

    b, w_n = B / 2, 2 * np.pi * F_H
    stiffness, c = MASS * w_n**2, 2 * zeta_s * MASS * w_n

    def frf_squared(f):
        w = 2 * np.pi * f
        h1, h0 = hankel2(1, w * b / U), hankel2(0, w * b / U)
        lift = np.pi * RHO * b**2 * w**2 - 2 * np.pi * RHO * U * b * (h1 / (h1 + 1j * h0)) * 1j * w
        return 1.0 / abs(stiffness - MASS * w**2 + 1j * c * w - lift) ** 2

    variance = quad(lambda f: frf_squared(f) * S0, f_low, f_high, points=[0.9 * F_H, F_H, 1.1 * F_H],
                    limit=500, epsabs=0.0, epsrel=1e-12)[0]
    return np.sqrt(variance)


def test_aeroelastic_damping_is_the_pk_damping():
    """The white lift on the flat plate's heave mode (Theodorsen) at 20 m/s, where the aerodynamic damping is
    some 18 times the structural 0.3 %.  The reference is the same response written from Theodorsen's
    lift (:func:`_theodorsen_heave_rms`), integrated over the buffeting's own frequency range; the tolerance
    is the buffeting's own convergence estimate (the largest change of an RMS when every other frequency
    is dropped: for the trapezoid, about three times its error).  The resonant closed form
    sigma^2 = S0 pi f / (4 zeta k^2) with the p-k's frequency and damping ratio (flutterlab.in_wind) lies
    1.8 % above: it freezes the aerodynamic damping and stiffness at the resonance, which over its
    half-power band (+-5 % in frequency at zeta = 0.05) they are not; it is no reference to a percent."""
    U, zeta_s = 20.0, 0.003
    wind = Turbulence(Iu=0.0, Iw=0.05, Lwx=20.0)
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCL=2 * np.pi)
    chi, S0 = white_w_load(U, wind, coefficients)
    modes = heave_mode(FlutterDerivatives.theodorsen())
    f_max = 30 * F_H
    result = flutterlab.buffeting(modes, [U], wind=wind, coefficients=coefficients, admittance=chi, rho=RHO,
                                  damping=zeta_s, f_max=f_max, n_base=2000)
    expected = _theodorsen_heave_rms(U, zeta_s, S0, 1e-5 * f_max, f_max)  # the base grid's range (module doc)
    assert 0 < result.convergence < 1e-3
    assert abs(result.rms["h"].iloc[0] / expected - 1) <= result.convergence
    # the damping that governs it is the aerodynamic one the p-k finds
    pk = in_wind(modes, np.linspace(2, U, 10), rho=RHO, damping=zeta_s)
    row = pk[pk["U"] == U].iloc[0]
    assert row.damping_ratio > 10 * zeta_s
    k = MASS * (2 * np.pi * row.f_Hz) ** 2
    frozen = np.sqrt(S0 * np.pi * row.f_Hz / (4 * row.damping_ratio * k**2))
    assert expected < frozen  # frozen coefficients: above, as the docstring says


def test_quasi_steady_limit_is_the_aerostatic_stiffness():
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2)
    modes = Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                          omega_p=2 * np.pi * 0.05, derivatives=FlutterDerivatives.quasi_steady(coefficients))
    problem = ModalProblem(modes.omega, modes.generalized_mass, np.zeros(3), modes.aero_terms(), B, RHO)
    U = 40.0
    _, K_ae = aeroelastic_matrices(problem, np.array([U]), np.array([1e-4]))
    _, K_st = static_matrices(modes, coefficients)
    np.testing.assert_allclose(K_ae[0], 0.5 * RHO * U**2 * K_st, atol=1e-9 * np.abs(K_st).max() * U**2)


def test_divergence_speed_of_a_section():
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2)
    modes = Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                          omega_p=2 * np.pi * 0.05, derivatives=FlutterDerivatives.quasi_steady(coefficients))
    k_alpha = INERTIA * (2 * np.pi * F_A) ** 2
    U_d = section_divergence_speed(k_alpha, B, 1.2, RHO)
    assert divergence_speed(modes, coefficients, RHO) == pytest.approx(U_d, rel=1e-12)
    # the torsional mean response grows like 1 / (1 - (U / U_d)^2)
    U = 0.5 * U_d
    y = mean_response(modes, [U], coefficients, RHO)[0]
    q = 0.5 * RHO * U**2
    assert y[2] == pytest.approx(q * B**2 * 0.03 / (k_alpha * (1 - 0.25)), rel=1e-12)
    with pytest.raises(AnalysisInputError, match="divergence"):
        mean_response(modes, [1.01 * U_d], coefficients, RHO)


def test_flutter_onset_is_an_error_naming_it():
    wind = Turbulence(Iu=0.0, Iw=0.05, Lwx=20.0)
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCL=2 * np.pi, dCM=np.pi / 2)
    modes = Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                          derivatives=FlutterDerivatives.theodorsen())
    with pytest.raises(FlutterlabError, match=r"flutter onset U_f = 7\d\.\d+ m/s"):
        flutterlab.buffeting(modes, [30, 85], wind=wind, coefficients=coefficients, rho=RHO, damping=0.003)


@pytest.fixture(scope="module")
def bridge_inputs(tmp_path_factory):
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.358825, CL=-0.2062, CM=0.1202, dCD=-1.167925, dCL=4.2284,
                                      dCM=1.2247)
    derivatives = FlutterDerivatives.from_csv(BB3, extrapolate="hold").extended_by(
        FlutterDerivatives.quasi_steady(coefficients), ends="low_K")
    data = json.loads(FULL_BRIDGE_MODES.read_text())
    data["deck_nodes"] = [dict(n, x=-n["x"]) for n in data["deck_nodes"]][::-1]
    for mode in data["modes"]:
        for key in ("h", "p", "alpha"):
            mode[key] = mode[key][::-1]
    mirrored = tmp_path_factory.mktemp("mirror") / "mirrored_modes.json"
    mirrored.write_text(json.dumps(data))
    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0, Cuy=10.0, Cwy=6.5, Cuz=10.0, Cwz=3.0)
    return (Modes.from_json(FULL_BRIDGE_MODES, derivatives), Modes.from_json(mirrored, derivatives), wind,
            coefficients)


def test_mirrored_bridge_gives_mirrored_rms(bridge_inputs):
    modes, mirrored, wind, coefficients = bridge_inputs
    options = dict(wind=wind, coefficients=coefficients, admittance="davenport", rho=RHO, damping=0.003)
    a = flutterlab.buffeting(modes, [20.0, 40.0], **options).rms.set_index(["U", "node"]).sort_index()
    b = flutterlab.buffeting(mirrored, [20.0, 40.0], **options).rms.set_index(["U", "node"]).sort_index()
    np.testing.assert_allclose(b["x"], -a["x"])
    for dof in ("p", "h", "alpha"):
        np.testing.assert_allclose(b[dof], a[dof], rtol=1e-6)


def test_coherence_interpolation_and_result_api(bridge_inputs):
    modes, _, wind, coefficients = bridge_inputs
    load = ModalLoad(modes, coefficients, wind, (1e-6, 1.0))
    ratio = np.geomspace(2e-6, 0.9, 37)
    for interpolated, exact in zip(load.at(ratio), load.exact(ratio)):
        np.testing.assert_allclose(interpolated, exact, rtol=0, atol=1e-6 * np.abs(exact).max())
    result = flutterlab.buffeting(modes, np.linspace(15, 60, 10), wind=wind, coefficients=coefficients,
                                  admittance="davenport", rho=RHO, damping=0.003)
    assert list(result.rms.columns) == ["U", "node", "x", "s", "p", "h", "alpha"]
    assert len(result.rms) == 10 * 71
    spectra = result.spectra(36)
    assert set(spectra.columns) == {"U", "f_Hz", "S_p", "S_h", "S_alpha"}
    # the spectra integrate to the RMS
    at = spectra[spectra["U"] == 60.0]
    f = at["f_Hz"].to_numpy()
    variance = np.sum(0.5 * (at["S_h"].to_numpy()[1:] + at["S_h"].to_numpy()[:-1]) * np.diff(f)) + at["S_h"].iloc[0] * f[0]
    rms = result.rms[(result.rms["U"] == 60.0) & (result.rms["node"] == 36)]["h"].iloc[0]
    assert np.sqrt(variance) == pytest.approx(rms, rel=1e-10)
    peak = result.peak()
    g = peak.loc[peak["node"] == 36, "g_h"]
    assert (g > 3.0).all() and (g < 4.5).all()
    assert peak.attrs["duration"] == 600.0
    assert result.peak(np.int64(600)).equals(peak)  # any number of seconds
    for duration in (0, -600.0, np.nan, "ten minutes", None):
        with pytest.raises(AnalysisInputError, match="must be a positive number of seconds"):
            result.peak(duration)


def test_coherence_integral_converges_to_the_closed_form_of_a_uniform_deck():
    L, n, C_wy, ratio = 200.0, 6, 6.5, 0.01     # 40 m between stations; a h = 2.6 with one interval
    s = np.linspace(0.0, L, n)
    modes = Modes.from_deck_samples([1.0], [1.0], s=s, h=np.ones((n, 1)), p=np.zeros((n, 1)),
                                    alpha=np.zeros((n, 1)), B=B, derivatives=FlutterDerivatives.theodorsen())
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCD=0.0, dCL=2 * np.pi, dCM=0.0)
    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0, Cuy=10.0, Cwy=C_wy)
    a = ratio * C_wy
    exact = coefficients.force_matrix()[0, 1] ** 2 * 2 * (a * L - 1 + np.exp(-a * L)) / a**2
    error = {}
    for k in (1, 2, 4, 8, 16, 32):
        J_w = ModalLoad(modes, coefficients, wind, (1e-4, 1.0), subdivisions=k).exact(np.array([ratio]))[1]
        error[k] = J_w[0, 0, 0] / exact - 1
        assert error[k] > 0  # the sum over stations exceeds the integral of the convex kernel
    for k in (4, 8, 16):
        a_h = a * (L / (n - 1)) / k
        # order 2: halving h quarters the error, up to the next term of the expansion, relatively O((a h)^2)
        assert abs(error[2 * k] / error[k] - 0.25) < a_h**2 / 12
    with pytest.raises(AnalysisInputError, match="subdivisions"):
        ModalLoad(modes, coefficients, wind, (1e-4, 1.0), subdivisions=0)


def cross_spectrum_runs(modes, r, quad=False):
    """RMS (3,) of h, p, alpha with the u-w cross-spectrum ``r sqrt(S_u S_w)`` (times i when ``quad``), and
    with u alone and w alone.  Kaimal spectra with equal constants and scales: S_w / S_u is constant."""
    base = Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0, spectrum="kaimal", Au=6.8, Aw=6.8)
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2)

    def S_uw(f, U):
        S_u, S_w = base.spectra(f, U)
        return (1j if quad else 1.0) * r * np.sqrt(S_u * S_w)

    options = dict(coefficients=coefficients, rho=RHO, damping=0.01)
    dofs = ["h", "p", "alpha"]

    def run(wind):
        return flutterlab.buffeting(modes, [25.0], wind=wind, **options).rms[dofs].to_numpy()[0]

    return (run(dataclasses.replace(base, cross_spectrum=S_uw)), run(dataclasses.replace(base, Iw=0.0)),
            run(dataclasses.replace(base, Iu=0.0)))


@pytest.fixture(scope="module")
def three_dof_section():
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2)
    return Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                         omega_p=2 * np.pi * 0.05, derivatives=FlutterDerivatives.quasi_steady(coefficients))


def test_u_w_uncorrelated_by_default(three_dof_section):
    assert Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0).cross_spectrum is None
    np.testing.assert_array_equal(Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0).cross([0.1, 1.0], 20.0), 0.0)
    zero, u_only, w_only = cross_spectrum_runs(three_dof_section, 0.0)
    default = flutterlab.buffeting(
        three_dof_section, [25.0], wind=Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0, spectrum="kaimal", Au=6.8,
                                                   Aw=6.8),
        coefficients=StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2), rho=RHO,
        damping=0.01).rms[["h", "p", "alpha"]].to_numpy()[0]
    # a zero cross-spectrum is the default, and uncorrelated variances add (every DOF of a coupled section);
    # 1e-10: the same sums in another order
    np.testing.assert_allclose(zero, default, rtol=1e-10)
    np.testing.assert_allclose(default**2, u_only**2 + w_only**2, rtol=1e-10)


def test_coefficients_of_another_width_than_the_modes_are_warned_and_used_as_given(three_dof_section):
    """Coefficients per B = 18 m for a deck whose derivatives are per 31 m: the loads use 18 m (q B C, the
    coefficients' own normalization, so that the same physical forces give the same response) and a
    FlutterlabWarning says so; the coefficients of the modes' width give no warning."""
    import warnings

    from flutterlab.errors import FlutterlabWarning

    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=50.0, Lwx=50.0)
    own = StaticCoefficients(B=B, D=4.0, CD=0.6, CL=0.07, CM=0.03, dCD=2.1, dCL=4.4, dCM=1.2)
    scale = B / 18.0  # the same forces per metre, lift per 18 m and moment per 18 m squared (drag is per D)
    other = StaticCoefficients(B=18.0, D=4.0, CD=0.6, CL=0.07 * scale, CM=0.03 * scale ** 2,
                               dCD=2.1, dCL=4.4 * scale, dCM=1.2 * scale ** 2, source="per 18 m")
    with warnings.catch_warnings():
        warnings.simplefilter("error", FlutterlabWarning)
        expected = flutterlab.buffeting(three_dof_section, [25.0], wind=wind, coefficients=own, rho=RHO, damping=0.01)
    with pytest.warns(FlutterlabWarning, match=r"per B = 18 m \(per 18 m\), the modes' flutter derivatives per "
                                               rf"B = {B:g} m: the loads use 18 m"):
        given = flutterlab.buffeting(three_dof_section, [25.0], wind=wind, coefficients=other, rho=RHO, damping=0.01)
    np.testing.assert_allclose(given.rms[["h", "p", "alpha"]].to_numpy(), expected.rms[["h", "p", "alpha"]].to_numpy(),
                               rtol=1e-10)


def test_u_w_cross_spectrum_adds_twice_its_real_part(three_dof_section):
    # one mode: the lift is a u + b w, so sigma^2 = sigma_u^2 + sigma_w^2 + 2 r sign(ab) sigma_u sigma_w
    # (S_w / S_u constant: the u and w responses have the same spectral shape); the co-spectrum enters as
    # 2 Re(S_uw), so +r and -r differ by 4 r sigma_u sigma_w
    heave = three_dof_section.select(["V-1"])
    r = 0.6
    plus, u_only, w_only = cross_spectrum_runs(heave, r)
    minus, _, _ = cross_spectrum_runs(heave, -r)
    h = 0  # the heave column; p and alpha are zero for this mode
    assert abs(plus[h] ** 2 - minus[h] ** 2) == pytest.approx(4 * r * u_only[h] * w_only[h], rel=1e-10)
    assert plus[h] ** 2 + minus[h] ** 2 == pytest.approx(2 * (u_only[h] ** 2 + w_only[h] ** 2), rel=1e-10)
    # a quad-spectrum (imaginary S_uw) cancels in 2 Re(...) of one mode's load
    quad, _, _ = cross_spectrum_runs(heave, r, quad=True)
    assert quad[h] ** 2 == pytest.approx(u_only[h] ** 2 + w_only[h] ** 2, rel=1e-10)
    # three coupled modes: the cross terms are linear in r, so the +r and -r variances average to r = 0's
    plus3, u3, w3 = cross_spectrum_runs(three_dof_section, r)
    minus3, _, _ = cross_spectrum_runs(three_dof_section, -r)
    np.testing.assert_allclose(plus3**2 + minus3**2, 2 * (u3**2 + w3**2), rtol=1e-10)
    assert np.all(np.abs(plus3 - minus3) > 0.01 * plus3)  # and the co-spectrum matters on every DOF


def test_plots_of_a_two_dof_section_label_what_it_moves():
    import warnings

    import matplotlib.pyplot as plt

    modes = Modes.section(B=B, mass=MASS, inertia=INERTIA, omega_h=2 * np.pi * F_H, omega_alpha=2 * np.pi * F_A,
                          derivatives=FlutterDerivatives.theodorsen())
    coefficients = StaticCoefficients(B=B, D=4.0, CD=0.0, CL=0.0, CM=0.0, dCL=2 * np.pi, dCM=np.pi / 2)
    result = flutterlab.buffeting(modes, [15.0, 30.0], wind=Turbulence(Iu=0.0, Iw=0.05, Lwx=20.0),
                                  coefficients=coefficients, admittance="davenport", rho=RHO, damping=0.003)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no legend without labelled lines (the section has no p)
        spectra = result.plot_spectra()
        rms = result.plot()
    p_axis, h_axis, alpha_axis = spectra.axes[:3]
    assert not p_axis.get_lines() and "no p response" in p_axis.texts[0].get_text()
    assert len(h_axis.get_lines()) == 4 and len(alpha_axis.get_lines()) == 4  # a spectrum and its dots per U
    # the speeds' legend beside the panels, not over the spectra
    assert not any(axis.get_legend() for axis in spectra.axes)
    assert [t.get_text() for t in spectra.legends[0].get_texts()] == ["15 m/s", "30 m/s"]
    # a section has one station: the RMS against U, and no empty along-the-deck row; no line at zero for p
    assert len(rms.axes) == 3 and all(axis.get_lines() for axis in rms.axes[1:])
    assert not rms.axes[0].get_lines() and "no p response" in rms.axes[0].texts[0].get_text()
    plt.close("all")


def test_rms_plot_of_a_deck_draws_it_along_the_span_with_the_legend_outside(bridge_inputs):
    import matplotlib.pyplot as plt

    modes, _, wind, coefficients = bridge_inputs
    result = flutterlab.buffeting(modes, [20.0, 40.0], wind=wind, coefficients=coefficients,
                                  admittance="davenport", rho=RHO, damping=0.003)
    fig = result.plot()
    against_U, along = fig.axes[:3], fig.axes[3:]
    assert len(along) == 3 and all(len(axis.get_lines()) == 2 for axis in along)
    assert all(len(axis.get_lines()[0].get_xdata()) == len(result.nodes) for axis in along)
    assert not any(axis.get_legend() for axis in fig.axes)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["20 m/s", "40 m/s"]
    plt.close(fig)


def _cantilever_in_plan(angle_degrees):
    """The paper's airfoil (8 elements, 200 m) clamped at the origin and laid at ``angle_degrees`` from x in
    plan, the wind normal to it in plan: the same structure and flow, whatever the angle."""
    from flutterlab.fem import Deck, Model, Section

    a = np.radians(angle_degrees)
    axis, wind = np.array([np.cos(a), np.sin(a), 0.0]), np.array([-np.sin(a), np.cos(a), 0.0])
    E, G = 2.1e11, 8.1e10
    section = Section(E=E, G=G, area=1.0, I_vertical=2.1e12 / E, I_lateral=1.8e14 / E, J=4.1e11 / G,
                      mass=2.0e4, mass_inertia=5.44e6)
    deck = Deck(40.0, FlutterDerivatives.theodorsen(), wind=tuple(wind), name="airfoil")
    model = Model()
    # exactly on the axis where it is a coordinate axis (cos 90 degrees is 6e-17, not 0)
    nodes = [model.add_node(*np.round(s * axis, 9)) for s in np.linspace(0.0, 200.0, 9)]
    for a_node, b_node in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a_node, b_node, section, up=(0.0, 0.0, 1.0), deck=deck)
    model.fix(nodes[0], "all")
    return model


def test_a_deck_in_any_direction_in_plan_has_its_midspan_and_rms_where_one_along_x_has():
    """A deck laid along y has x = 0 at every node: the midspan was chosen by x, so the default node
    was the clamped root (RMS 0), and the RMS along the deck was drawn against x = 0.  The station along
    the deck, s, is the deck's own coordinate: 0 to 200 m at the 9 nodes whatever the direction."""
    import matplotlib.pyplot as plt

    from flutterlab.app.workflow import nodes_shown
    from flutterlab.fem import modal

    coefficients = StaticCoefficients(B=40.0, D=4.0, CD=0.36, CL=-0.2, CM=0.12, dCD=0.0, dCL=4.2, dCM=1.2)
    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0, Cuy=10.0, Cwy=6.5, Cuz=10.0, Cwz=3.0)
    results = {angle: flutterlab.buffeting(modal(_cantilever_in_plan(angle), 6), [20.0, 40.0], wind=wind,
                                           coefficients=coefficients, rho=RHO, damping=0.005)
               for angle in (0.0, 90.0, 30.0)}
    stations = np.tile(np.linspace(0.0, 200.0, 9), 2)
    along_x = results[0.0]
    assert {angle: nodes_shown(result) for angle, result in results.items()} == \
        {angle: [along_x.nodes[4]] for angle in results}  # the default node: s = 100 m
    for angle, result in results.items():
        np.testing.assert_allclose(result.rms["s"], stations, rtol=0, atol=1e-9)
        midspan = result.at()
        np.testing.assert_allclose(midspan["s"], 100.0)
        assert (midspan["h"] > 0).all()
        for dof in ("p", "h", "alpha"):
            # the modes' shapes are ARPACK's, accurate to about 1e-8
            np.testing.assert_allclose(midspan[dof], along_x.at()[dof], rtol=1e-6)
        fig = result.plot()
        assert all(np.allclose(axis.get_lines()[0].get_xdata(), stations[:9]) for axis in fig.axes[3:])
        plt.close(fig)
    np.testing.assert_allclose(results[90.0].rms["x"], 0.0, atol=1e-9)


def test_decks_side_by_side_have_their_midspan_on_the_first_and_a_line_each_along_the_deck():
    """Two parallel cantilevers, 200 m and 400 m long (each deck's s from its own first node): midspan is the
    first deck's (s = 100 m), not the middle of both decks' s (200 m, the first deck's tip); along the deck
    each deck is its own line, in its speed's colour, and the legend names each speed once."""
    import matplotlib.pyplot as plt

    from flutterlab.fem import Deck, Model, Section, modal

    E, G = 2.1e11, 8.1e10
    section = Section(E=E, G=G, area=1.0, I_vertical=2.1e12 / E, I_lateral=1.8e14 / E, J=4.1e11 / G,
                      mass=2.0e4, mass_inertia=5.44e6)
    model = Model()
    for name, y, length, n in (("a", 0.0, 200.0, 8), ("b", 60.0, 400.0, 16)):
        deck = Deck(40.0, FlutterDerivatives.theodorsen(), name=name)
        nodes = [model.add_node(x, y, 0.0) for x in np.linspace(0.0, length, n + 1)]
        for a_node, b_node in zip(nodes[:-1], nodes[1:]):
            model.add_beam(a_node, b_node, section, up=(0.0, 0.0, 1.0), deck=deck)
        model.fix(nodes[0], "all")
    coefficients = StaticCoefficients(B=40.0, D=4.0, CD=0.36, CL=-0.2, CM=0.12, dCD=0.0, dCL=4.2, dCM=1.2)
    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0, Cuy=10.0, Cwy=6.5, Cuz=10.0, Cwz=3.0)
    result = flutterlab.buffeting(modal(model, 8), [20.0, 40.0], wind=wind, coefficients=coefficients, rho=RHO,
                                  damping=0.005)
    midspan = result.at()
    np.testing.assert_allclose(midspan["s"], 100.0)
    np.testing.assert_allclose(result.mean.loc[result.mean["node"] == midspan["node"].iloc[0], "x"], 100.0)
    fig = result.plot()
    for axis in fig.axes[3:]:
        lines = axis.get_lines()
        assert sorted(len(line.get_xdata()) for line in lines) == [9, 9, 17, 17]
        assert len({line.get_color() for line in lines}) == 2
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["20 m/s", "40 m/s"]
    plt.close(fig)
