"""Tests of flutterlab.derivatives against closed forms, published tables and direct computations."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")

from flutterlab import DERIVATIVE_NAMES, FlutterDerivatives  # noqa: E402
from flutterlab.derivatives.closed_forms import theodorsen_function  # noqa: E402
from flutterlab.errors import AnalysisInputError, DerivativeDataError, ExtrapolationError  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "data" / "derivatives"
STOREBAELT = DATA / "storebaelt_derivatives.csv"
BB3 = DATA / "bb3_derivatives.csv"
IX = {name: i for i, name in enumerate(DERIVATIVE_NAMES)}
PI = np.pi


# --------------------------------------------------------------------------- Theodorsen

# Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), H_n = J_n - i Y_n the Hankel functions of
# the second kind (Theodorsen 1935, NACA Report 496), so that
#   C = (J1 - i Y1) / ((J1 + Y0) + i (J0 - Y1)).
# The reference evaluates J_n and Y_n from their integral representations by quadrature, not by the
# Hankel routine the package calls: Bessel's integral J_n(x) = (1/pi) int_0^pi cos(n t - x sin t) dt
# (DLMF 10.9.2) and Schlaefli's Y_n(x) = (1/pi) int_0^pi sin(x sin t - n t) dt
# - (1/pi) int_0^inf (e^(n t) + (-1)^n e^(-n t)) e^(-x sinh t) dt (DLMF 10.9.7), both for x > 0.
# (An earlier version of this test quoted a four-decimal table "as remembered"; it is gone.)

def _bessel_by_quadrature(n, x):
    from scipy.integrate import quad

    options = dict(epsabs=1e-13, epsrel=1e-12, limit=400)
    J = quad(lambda t: np.cos(n * t - x * np.sin(t)), 0.0, np.pi, **options)[0] / np.pi
    first = quad(lambda t: np.sin(x * np.sin(t) - n * t), 0.0, np.pi, **options)[0]
    # the tail's integrand is below e^-700 beyond x sinh t = 700 + n t
    end = float(np.arcsinh(800.0 / x))
    tail = quad(lambda t: np.exp(n * t - x * np.sinh(t)) + (-1) ** n * np.exp(-n * t - x * np.sinh(t)), 0.0, end,
                **options)[0]
    return J, (first - tail) / np.pi


def _theodorsen_by_quadrature(k):
    J0, Y0 = _bessel_by_quadrature(0, k)
    J1, Y1 = _bessel_by_quadrature(1, k)
    return (J1 - 1j * Y1) / ((J1 + Y0) + 1j * (J0 - Y1))


@pytest.mark.parametrize("k", [0.02, 0.1, 0.2, 0.35, 0.5, 0.8, 1.0, 1.5, 2.0, 4.0, 10.0])
def test_theodorsen_function_against_bessel_integrals(k):
    # measured: the two agree to 4e-16; the quadrature's own tolerance is 1e-12 (C is of order one)
    assert abs(theodorsen_function(k) - _theodorsen_by_quadrature(k)) < 1e-11


@pytest.mark.parametrize("k", [0.02, 0.1, 0.2, 0.35, 0.5, 0.8, 1.0, 1.5, 2.0, 4.0, 10.0])
def test_theodorsen_function_against_cephes_bessel_routines(k):
    """Theodorsen's H1 / (H1 + i H0) from scipy.special's Cephes routines j0, j1, y0, y1 (rational and
    asymptotic approximations of real order 0 and 1), which share no code with scipy.special.hankel2
    (AMOS zbesh, the complex-order routine the package calls)."""
    from scipy.special import j0, j1, y0, y1

    H1, H0 = j1(k) - 1j * y1(k), j0(k) - 1j * y0(k)
    # Cephes' J0, J1, Y0, Y1 are good to a few 1e-16 absolute on x > 0 (its documented test ranges),
    # their ratio C is of order one (|H1 + i H0| >= 0.5 on these k): 1e-13 is far above that rounding
    assert abs(theodorsen_function(k) - H1 / (H1 + 1j * H0)) < 1e-13


def test_theodorsen_function_limits():
    # C -> 1 as k -> 0 (quasi-steady) and C -> 1/2 as k -> infinity (Theodorsen 1935).
    assert abs(theodorsen_function(1e-7) - 1.0) < 1e-5
    assert abs(theodorsen_function(1e5) - 0.5) < 1e-5


def test_theodorsen_derivatives_closed_forms():
    K = np.array([0.05, 0.3, 1.0, 2.5, 8.0])
    C = theodorsen_function(K / 2)
    F, G = C.real, C.imag
    expected = {
        "H1": -2 * PI * F / K,
        "H2": -(PI / (2 * K)) * (1 + F + 4 * G / K),
        "H3": -(2 * PI / K**2) * (F - K * G / 4),
        "H4": (PI / 2) * (1 + 4 * G / K),
        "A1": (PI / (2 * K)) * F,
        "A2": -(PI / (8 * K)) * (1 - F - 4 * G / K),
        "A3": (PI / (2 * K**2)) * (K**2 / 32 + F - K * G / 4),
        "A4": -(PI / (2 * K)) * G,
    }
    values = FlutterDerivatives.theodorsen().evaluate(K)
    for name in DERIVATIVE_NAMES:
        np.testing.assert_allclose(values[:, IX[name]], expected.get(name, 0.0), rtol=1e-13, atol=0, err_msg=name)


def _theodorsen_forces(rho, U, b, omega, h0, alpha0):
    """Theodorsen's lift (positive down, his P) and nose-up moment about mid-chord, as phasors.

    Written directly from Theodorsen (1935) with a = 0 and h positive down:
    L = -pi rho b^2 (h'' + U alpha') - 2 pi rho U b C (h' + U alpha + b alpha'/2),
    M = -pi rho b^2 (b U alpha'/2 + b^2 alpha''/8) + pi rho U b^2 C (h' + U alpha + b alpha'/2).
    """
    s = 1j * omega
    C = theodorsen_function(omega * b / U)
    h, hd, hdd = h0, s * h0, s**2 * h0
    a, ad, add = alpha0, s * alpha0, s**2 * alpha0
    circulation = hd + U * a + b * ad / 2
    L = -PI * rho * b**2 * (hdd + U * ad) - 2 * PI * rho * U * b * C * circulation
    M = -PI * rho * b**2 * (b * U * ad / 2 + b**2 * add / 8) + PI * rho * U * b**2 * C * circulation
    return L, M


@pytest.mark.parametrize("K", [0.1, 0.7, 2.0, 6.0])
def test_theodorsen_derivatives_reproduce_theodorsen_forces_through_eq1_and_eq3(K):
    rho, U, B = 1.25, 40.0, 30.0
    b, omega = B / 2, K * U / B
    h0, alpha0 = 0.3 - 0.1j, 0.02 + 0.05j
    L_direct, M_direct = _theodorsen_forces(rho, U, b, omega, h0, alpha0)

    fd = FlutterDerivatives.theodorsen()
    d = dict(zip(DERIVATIVE_NAMES, fd.evaluate(K)))
    q, s = 0.5 * rho * U**2, 1j * omega
    # Eq. (1) with phasors (hdot = i omega h); p = 0.
    L_eq1 = q * B * (K * d["H1"] * s * h0 / U + K * d["H2"] * B * s * alpha0 / U
                     + K**2 * d["H3"] * alpha0 + K**2 * d["H4"] * h0 / B)
    M_eq1 = q * B**2 * (K * d["A1"] * s * h0 / U + K * d["A2"] * B * s * alpha0 / U
                        + K**2 * d["A3"] * alpha0 + K**2 * d["A4"] * h0 / B)
    assert L_eq1 == pytest.approx(L_direct, rel=1e-12)
    assert M_eq1 == pytest.approx(M_direct, rel=1e-12)

    # Eq. (2) with the complex coefficients of Eq. (3).
    C = fd.coefficients(K)
    L_eq2 = omega**2 * PI * rho * b**2 * (C[0, 0] * h0 + b * C[0, 2] * alpha0)
    M_eq2 = omega**2 * PI * rho * b**2 * (b * C[2, 0] * h0 + b**2 * C[2, 2] * alpha0)
    assert L_eq2 == pytest.approx(L_direct, rel=1e-12)
    assert M_eq2 == pytest.approx(M_direct, rel=1e-12)
    # Starossek's thin-airfoil lift coefficient, c_hh = 1 - 2 i C(k) / k (from Theodorsen's lift above).
    k = K / 2
    assert C[0, 0] == pytest.approx(1 - 2j * theodorsen_function(k) / k, rel=1e-12)


def test_theodorsen_analytic_range_and_tabulated_set():
    analytic = FlutterDerivatives.theodorsen()
    assert analytic.K_range == (0.0, float("inf"))
    K = np.geomspace(0.1, 5.0, 40)
    tabulated = FlutterDerivatives.theodorsen(K)
    assert tabulated.K_range == pytest.approx((0.1, 5.0))
    np.testing.assert_allclose(tabulated.evaluate(K), analytic.evaluate(K), rtol=1e-12, atol=1e-12)
    between = np.sqrt(K[1:] * K[:-1])
    # The spline in Ured between the nodes: close to the exact curve, not exact.
    error = np.abs(tabulated.evaluate(between) - analytic.evaluate(between)).max()
    assert 0 < error < 1e-2
    with pytest.raises(ExtrapolationError):
        tabulated.evaluate(6.0)


def test_analytic_sets_reject_nonpositive_K():
    for bad in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(AnalysisInputError):
            FlutterDerivatives.theodorsen().evaluate(bad)


# --------------------------------------------------------------------------- quasi-steady

STATIC = dict(C_D=0.08, C_L=-0.15, C_M=0.03, dC_D=0.2, dC_L=4.5, dC_M=1.1)


def _static(alpha):
    """Smooth static coefficient curves with the values and slopes of STATIC at alpha = 0."""
    return (STATIC["C_D"] + STATIC["dC_D"] * alpha + 0.7 * alpha**2,
            STATIC["C_L"] + STATIC["dC_L"] * alpha - 3.0 * alpha**2,
            STATIC["C_M"] + STATIC["dC_M"] * alpha + 0.9 * alpha**2)


def _direct_forces(state, rho, U, B, lever):
    """Drag, lift (down) and moment on a moving section from quasi-steady strip theory, not linearized.

    state = (h, hdot, p, pdot, alpha, alphadot) in the convention of Eq. (1).  The relative wind
    has components (U - pdot) downwind and (hdot + lever B alphadot) upward; the static
    coefficients act at the effective angle alpha + phi, drag along and lift across the relative
    wind, with the dynamic pressure of the relative speed.
    """
    h, hdot, p, pdot, alpha, alphadot = state
    wind = np.array([U - pdot, hdot + lever * B * alphadot])   # (downwind, up)
    speed = np.linalg.norm(wind)
    phi = np.arctan2(wind[1], wind[0])
    C_D, C_L, C_M = _static(alpha + phi)
    q = 0.5 * rho * speed**2
    along = wind / speed
    across = np.array([-along[1], along[0]])   # the relative wind turned 90 degrees upward
    force = q * B * (C_D * along + C_L * across)
    return np.array([force[0], -force[1], q * B**2 * C_M])   # D, L (down), M


@pytest.mark.parametrize("lever", [0.0, 0.25])
def test_quasi_steady_derivatives_match_finite_differences_of_the_direct_forces(lever):
    rho, U, B, K = 1.22, 35.0, 31.0, 0.4
    fd = FlutterDerivatives.quasi_steady(**STATIC, pitch_lever=lever)
    d = dict(zip(DERIVATIVE_NAMES, fd.evaluate(K)))
    q = 0.5 * rho * U**2
    # d(force)/d(state) implied by Eq. (1); columns h, hdot, p, pdot, alpha, alphadot.
    implied = np.array([
        [q * B * K**2 * d["P6"] / B, q * B * K * d["P5"] / U, q * B * K**2 * d["P4"] / B,
         q * B * K * d["P1"] / U, q * B * K**2 * d["P3"], q * B * K * d["P2"] * B / U],
        [q * B * K**2 * d["H4"] / B, q * B * K * d["H1"] / U, q * B * K**2 * d["H6"] / B,
         q * B * K * d["H5"] / U, q * B * K**2 * d["H3"], q * B * K * d["H2"] * B / U],
        [q * B**2 * K**2 * d["A4"] / B, q * B**2 * K * d["A1"] / U, q * B**2 * K**2 * d["A6"] / B,
         q * B**2 * K * d["A5"] / U, q * B**2 * K**2 * d["A3"], q * B**2 * K * d["A2"] * B / U],
    ])
    steps = np.array([1e-4, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6])
    numeric = np.empty((3, 6))
    for j, step in enumerate(steps):
        e = np.zeros(6)
        e[j] = step
        numeric[:, j] = (_direct_forces(e, rho, U, B, lever) - _direct_forces(-e, rho, U, B, lever)) / (2 * step)
    scale = np.abs(implied).max(axis=1, keepdims=True)
    np.testing.assert_allclose(numeric / scale, implied / scale, atol=1e-7)


def test_quasi_steady_relations_between_the_formulas():
    K = np.array([0.2, 0.5, 1.3])
    d = {n: v for n, v in zip(DERIVATIVE_NAMES, FlutterDerivatives.quasi_steady(**STATIC).evaluate(K).T)}
    # Shared static quantities appear in several derivatives:
    np.testing.assert_allclose(K * d["H1"], K**2 * d["H3"] + K * d["P1"] / 2, rtol=1e-13)   # -(C_L' + C_D)
    np.testing.assert_allclose(K * d["A1"], K**2 * d["A3"], rtol=1e-13)                    # C_M'
    np.testing.assert_allclose(K * d["P5"], K**2 * d["P3"] - K * d["H5"] / 2, rtol=1e-13)  # C_D' - C_L
    # Velocity terms ~ 1/K, displacement terms ~ 1/K^2: the scaled values do not depend on K.
    for name in ("H1", "H5", "P1", "P5", "A1", "A5"):
        np.testing.assert_allclose(K * d[name], K[0] * d[name][0], rtol=1e-13)
    for name in ("H3", "P3", "A3"):
        np.testing.assert_allclose(K**2 * d[name], K[0] ** 2 * d[name][0], rtol=1e-13)
    for name in ("H2", "H4", "H6", "P2", "P4", "P6", "A2", "A4", "A6"):
        assert not np.any(d[name]), name


def test_quasi_steady_symmetric_section_has_no_cross_terms():
    # A section symmetric about the horizontal: C_L(0) = C_M(0) = 0 and dC_D/dalpha(0) = 0.
    fd = FlutterDerivatives.quasi_steady(C_D=0.1, C_L=0.0, C_M=0.0, dC_D=0.0, dC_L=5.0, dC_M=1.0)
    values = dict(zip(DERIVATIVE_NAMES, fd.evaluate(0.6)))
    for name in ("H5", "P3", "P5", "A5"):
        assert values[name] == 0.0, name


def test_quasi_steady_flat_plate_is_the_low_frequency_limit_of_theodorsen():
    plate = FlutterDerivatives.quasi_steady(C_D=0, C_L=0, C_M=0, dC_D=0, dC_L=2 * PI, dC_M=PI / 2)
    K = 1e-5
    qs, th = plate.evaluate(K), FlutterDerivatives.theodorsen().evaluate(K)
    for name, power in (("H1", 1), ("H3", 2), ("A1", 1), ("A3", 2)):
        assert th[IX[name]] * K**power == pytest.approx(qs[IX[name]] * K**power, rel=1e-3), name


def test_bb3_quasi_steady_columns_obey_the_quasi_steady_relation():
    # The BB3 table's quasi-steady P3, P5, H5 come from the benchmark, not from this code:
    # K P5 = K^2 P3 - K H5 / 2 (i.e. C_D' - C_L) must hold if our P5 sign and form are right.
    # It holds to 8e-5 relative (0.055470 against 0.055466): the benchmark derived its constants
    # from static coefficients rounded to about four digits.  A wrong sign of C_L in P5 would give
    # -0.357 instead, a wrong sign of C_D' -0.0555: the check discriminates by orders of magnitude.
    fd = FlutterDerivatives.from_csv(BB3)
    K, P5 = fd.measured("P5")
    d = fd.at(K)
    np.testing.assert_allclose(K * P5, K**2 * d["P3"].to_numpy() - K * d["H5"].to_numpy() / 2, rtol=2e-4)


# --------------------------------------------------------------------------- measured data

def test_storebaelt_spline_passes_through_the_measured_points():
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    raw = pd.read_csv(STOREBAELT, comment="#")
    assert fd.K_range == pytest.approx((2 * PI / 35, 2 * PI / 5))
    table = fd.at(2 * PI / raw["Ured"].to_numpy())
    np.testing.assert_allclose(table.to_numpy(), raw[list(DERIVATIVE_NAMES)].to_numpy(), rtol=1e-12, atol=1e-12)
    assert list(table.columns) == list(DERIVATIVE_NAMES)
    assert table.index.name == "K"


def test_bb3_each_derivative_is_interpolated_on_its_own_points():
    fd = FlutterDerivatives.from_csv(BB3, extrapolate="hold")
    raw = pd.read_csv(BB3, comment="#")
    for name in DERIVATIVE_NAMES:
        measured = raw[["Ured", name]].dropna()
        K = 2 * PI / measured["Ured"].to_numpy()
        np.testing.assert_allclose(fd.evaluate(K)[:, IX[name]], measured[name].to_numpy(), rtol=1e-12, atol=1e-12,
                                   err_msg=name)
    # Constant columns stay constant between the points.
    assert np.all(fd.at(np.linspace(0.4, 3.6, 7))["H6"] == 0.0)
    # The range where *every* derivative is measured: Ured 1.7..17 (H1 alone reaches 1.3).
    assert fd.K_range == pytest.approx((2 * PI / 17, 2 * PI / 1.7))


def test_evaluate_is_vectorized_and_at_coefficients_agree():
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    K = np.array([[0.2, 0.4, 0.6], [0.8, 1.0, 1.2]])
    values = fd.evaluate(K)
    assert values.shape == (2, 3, 18)
    np.testing.assert_array_equal(values.reshape(-1, 18), fd.at(K.ravel()).to_numpy())
    C = fd.coefficients(K)
    assert C.shape == (2, 3, 3, 3)
    v = dict(zip(DERIVATIVE_NAMES, np.moveaxis(values, -1, 0)))
    expected = np.array([
        [2 / PI * (v["H4"] + 1j * v["H1"]), 2 / PI * (v["H6"] + 1j * v["H5"]), 4 / PI * (v["H3"] + 1j * v["H2"])],
        [2 / PI * (v["P6"] + 1j * v["P5"]), 2 / PI * (v["P4"] + 1j * v["P1"]), 4 / PI * (v["P3"] + 1j * v["P2"])],
        [4 / PI * (v["A4"] + 1j * v["A1"]), 4 / PI * (v["A6"] + 1j * v["A5"]), 8 / PI * (v["A3"] + 1j * v["A2"])],
    ])
    np.testing.assert_allclose(C, np.moveaxis(expected, (0, 1), (-2, -1)), rtol=1e-14)
    assert fd.evaluate(0.5).shape == (18,)


def test_coefficients_agree_with_the_symbolically_derived_section_basis():
    # flutterlab._generated.aero.section_aero_basis comes from the SymPy derivation of Eq. (1):
    # forces = omega^2 rho sum_i FD_i basis_i (h, p, alpha); Eq. (2) must give the same matrix.
    from flutterlab._generated.aero import section_aero_basis

    B, rho, K = 31.0, 1.2, 0.5
    b = B / 2
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    derived = rho * np.einsum("i,ijk->jk", fd.evaluate(K), section_aero_basis(B))
    scale = np.array([[1, 1, b], [1, 1, b], [b, b, b * b]])
    np.testing.assert_allclose(PI * rho * b**2 * fd.coefficients(K) * scale, derived, rtol=1e-13, atol=1e-10)


def test_derivatives_measured_at_disjoint_ranges_are_refused():
    frame = pd.DataFrame({"Ured": [1.0, 2, 3, 4, 5, 6, 7, 8],
                          "H1": [1.0, 2, 3, 4, np.nan, np.nan, np.nan, np.nan],
                          "H2": [np.nan, np.nan, np.nan, np.nan, 1.0, 2, 3, 4]})
    with pytest.raises(DerivativeDataError, match="do not overlap"):
        FlutterDerivatives.from_frame(frame, missing="zero")


def _with_repeat(tmp_path, ured, factor):
    """The Storebaelt table with one more row at ``ured``: the row at Ured 10 times ``factor``."""
    lines = (DATA / "storebaelt_derivatives.csv").read_text().splitlines()
    header = next(line for line in lines if line.startswith("Ured"))
    row = next(line for line in lines if line.split(",")[0] == "10")
    cells = [float(c) * factor for c in row.split(",")[1:]]
    out = tmp_path / "repeat.csv"
    out.write_text("\n".join(lines + [",".join([repr(ured)] + [repr(c) for c in cells])]) + "\n")
    assert header.split(",")[0] == "Ured"
    return out


@pytest.mark.parametrize("ured, factor", [(10.05, 1.03), (10.0000000001, 1.001)])
def test_a_spline_swinging_beyond_the_measurements_is_refused(tmp_path, ured, factor):
    """A repeated measurement close in Ured to its row, its values 3 % off (or 0.1 %, 1e-10 away):
    the cubic spline through both swings far beyond the measured values between Ured 5 and 10 (P1
    changes sign there, and the section model fluttered at 9 m/s instead of 72 m/s). Refused when
    a value is first interpolated, naming the table, the derivative, the interval and the close rows."""
    fd = FlutterDerivatives.from_csv(_with_repeat(tmp_path, ured, factor))
    with pytest.raises(DerivativeDataError, match=r"repeat\.csv, derivative \w+: between Ured 5 and 10 .*"
                                                  r"closest points, Ured 10 and 10\.0"):
        fd.evaluate(0.9)


def test_the_swing_of_the_spline_is_measured_against_the_spread_of_the_points(tmp_path):
    """The same repeat 0.5 away (Ured 10.5) is an ordinary point; and the spline through the shipped
    tables (BB3's points 10.2 and 10.3 included) stays within the measured values (measured: 0.02 and
    0.25 of their spreads beyond them, against SWING = 1)."""
    FlutterDerivatives.from_csv(_with_repeat(tmp_path, 10.5, 1.03)).evaluate(np.linspace(0.2, 1.2, 5))
    for path in sorted(DATA.glob("*.csv")):
        fd = FlutterDerivatives.from_csv(path, missing="zero")
        fd.evaluate(np.array(fd.K_range).mean())
    # a derivative measured nearly constant with scatter, at uneven points: the spline swings by ten times
    # its spread of 0.02 (to about 0.8 and 1.2), a fifth of its value, which is no repeat to refuse (the
    # limit is then half the magnitude)
    ured = [2.0, 2.3, 6.0, 6.2, 12.0, 12.4, 20.0]
    frame = pd.DataFrame({"Ured": ured, "H1": [1.0, 1.01, 0.99, 1.0, 1.01, 0.99, 1.0], "A2": np.array(ured) / 10})
    FlutterDerivatives.from_frame(frame, missing="zero").evaluate(np.linspace(0.35, 3.0, 9))
    # the cardinal functions (point_weights) swing by their nature and are not refused
    FlutterDerivatives.from_csv(DATA / "bb3_derivatives.csv").point_weights("A2", 0.9)


def test_extrapolation_policies():
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    with pytest.raises(ExtrapolationError) as info:
        fd.evaluate([0.5, 2.0])
    message = str(info.value)
    assert "K = 2 (Ured = 3.14159) asked for" in message and "K in [0.17952, 1.25664]" in message
    assert "Ured in [5, 35]" in message and "storebaelt_derivatives.csv" in message
    assert "1 above the upper end: K = 2 > K_max = 1.25663706144" in message

    # Just beyond both ends (a Ured grid rounded to two decimals does this): six digits would print
    # the range asked for and the measured range alike; the message names each end with 12 digits.
    ured = np.array([5.0 * (1 - 1e-9), 20.0, 35.0 * (1 + 1e-9)])
    with pytest.raises(ExtrapolationError) as info:
        fd.evaluate(2 * PI / ured)
    message = str(info.value)
    assert "1 below the lower end: K = 0.179519580026 < K_min = 0.179519580205" in message
    assert "1 above the upper end: K = 1.25663706269 > K_max = 1.25663706144" in message

    hold = FlutterDerivatives.from_csv(STOREBAELT, extrapolate="hold")
    np.testing.assert_allclose(hold.evaluate(2.0), hold.evaluate(2 * PI / 5), rtol=1e-14)
    np.testing.assert_allclose(hold.evaluate(0.05), hold.evaluate(2 * PI / 35), rtol=1e-14)

    linear = fd.with_extrapolation("linear")
    # Linear in Ured beyond the end, with the spline's end slope: second differences vanish.
    ured = np.array([40.0, 45.0, 50.0])
    values = linear.evaluate(2 * PI / ured)
    np.testing.assert_allclose(values[0] - 2 * values[1] + values[2], 0.0, atol=1e-9)
    # ... and it continues the spline with value and slope (C1 at the end point).
    eps = 1e-6
    inside = linear.evaluate(2 * PI / np.array([35 - eps, 35.0]))
    outside = linear.evaluate(2 * PI / np.array([35.0, 35 + eps]))
    np.testing.assert_allclose((outside[1] - outside[0]) / eps, (inside[1] - inside[0]) / eps, rtol=1e-4, atol=1e-6)
    with pytest.raises(DerivativeDataError):
        FlutterDerivatives.from_csv(STOREBAELT, extrapolate="cubic")


@pytest.mark.parametrize("path", [STOREBAELT, BB3])
def test_csv_round_trip_is_exact(path, tmp_path):
    fd = FlutterDerivatives.from_csv(path)
    out = tmp_path / "copy.csv"
    fd.to_csv(out)
    again = FlutterDerivatives.from_csv(out)
    for name in DERIVATIVE_NAMES:
        for a, b in zip(fd.measured(name), again.measured(name)):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("abscissa", ["K", "k", "Ured", "v"])
def test_every_abscissa_gives_the_same_derivatives(abscissa, tmp_path):
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    out = tmp_path / f"{abscissa}.csv"
    fd.to_csv(out, abscissa=abscissa)
    assert f"\n{abscissa},H1," in out.read_text()
    again = FlutterDerivatives.from_csv(out)
    K = np.linspace(0.2, 1.2, 11)
    np.testing.assert_allclose(again.evaluate(K), fd.evaluate(K), rtol=1e-12, atol=1e-12)


def test_missing_zero_and_its_round_trip(tmp_path):
    raw = pd.read_csv(STOREBAELT, comment="#")
    partial = raw[["Ured", "H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"]]
    fd = FlutterDerivatives.from_frame(partial, missing="zero")
    assert set(fd.absent) == set(DERIVATIVE_NAMES) - set(partial.columns)
    assert not np.any(fd.at([0.3, 0.9])[list(fd.absent)].to_numpy())
    out = tmp_path / "partial.csv"
    fd.to_csv(out)
    assert "missing='zero'" in out.read_text()
    with pytest.raises(DerivativeDataError, match="absent"):
        FlutterDerivatives.from_csv(out)
    again = FlutterDerivatives.from_csv(out, missing="zero")
    np.testing.assert_array_equal(again.evaluate([0.3, 0.9]), fd.evaluate([0.3, 0.9]))


def test_from_frame_with_nan_cells_and_the_abscissa_as_index():
    raw = pd.read_csv(BB3, comment="#")
    by_column = FlutterDerivatives.from_frame(raw)
    by_index = FlutterDerivatives.from_frame(raw.set_index("Ured"))
    from_file = FlutterDerivatives.from_csv(BB3)
    K = np.linspace(0.4, 3.6, 9)
    np.testing.assert_array_equal(by_column.evaluate(K), from_file.evaluate(K))
    np.testing.assert_array_equal(by_index.evaluate(K), from_file.evaluate(K))


def test_analytic_set_to_csv_needs_K(tmp_path):
    with pytest.raises(DerivativeDataError, match="pass K"):
        FlutterDerivatives.theodorsen().to_csv(tmp_path / "t.csv")
    K = np.geomspace(0.2, 4.0, 12)
    FlutterDerivatives.theodorsen().to_csv(tmp_path / "t.csv", K=K)
    np.testing.assert_allclose(FlutterDerivatives.from_csv(tmp_path / "t.csv").evaluate(K),
                               FlutterDerivatives.theodorsen().evaluate(K), rtol=1e-13, atol=1e-15)


# --------------------------------------------------------------------------- notations

def test_zasso_round_trip_both_ways(tmp_path):
    fd = FlutterDerivatives.from_csv(BB3)
    K = np.linspace(0.4, 3.6, 8)
    zasso = fd.to_zasso(K)
    assert list(zasso.columns) == [n.lower() for n in DERIVATIVE_NAMES]
    back = FlutterDerivatives.from_zasso(zasso)
    np.testing.assert_allclose(back.evaluate(K), fd.evaluate(K), rtol=1e-13, atol=1e-15)
    # Through a CSV file in Zasso's notation, and back to Zasso's numbers.
    path = tmp_path / "zasso.csv"
    zasso.to_csv(path)
    again = FlutterDerivatives.from_zasso(path)
    np.testing.assert_allclose(again.to_zasso(K).to_numpy(), zasso.to_numpy(), rtol=1e-13, atol=1e-15)


def test_zasso_notation_gives_the_static_coefficients_in_quasi_steady_theory():
    s = STATIC
    z = FlutterDerivatives.quasi_steady(**s).to_zasso([0.3, 1.7])
    expected = {"h1": s["dC_L"] + s["C_D"], "h3": s["dC_L"], "h5": 2 * s["C_L"], "p1": 2 * s["C_D"],
                "p3": s["dC_D"], "p5": s["dC_D"] - s["C_L"], "a1": s["dC_M"], "a3": s["dC_M"], "a5": 2 * s["C_M"]}
    for name in z.columns:
        np.testing.assert_allclose(z[name].to_numpy(), expected.get(name, 0.0), rtol=1e-13, atol=1e-15, err_msg=name)


def test_zasso_table_rejects_scanlan_names(tmp_path):
    path = tmp_path / "z.csv"
    path.write_text("K,H1\n1,2\n")
    with pytest.raises(DerivativeDataError, match="lowercase"):
        FlutterDerivatives.from_zasso(path)


def test_starossek_round_trip_both_ways():
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    K = np.linspace(0.2, 1.2, 9)
    c = fd.to_starossek(K)
    back = FlutterDerivatives.from_starossek(K, c)
    np.testing.assert_allclose(back.evaluate(K), fd.evaluate(K), rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(back.to_starossek(K), c, rtol=1e-13, atol=1e-14)


def test_starossek_two_by_two_is_the_theodorsen_airfoil():
    K = np.geomspace(0.1, 5.0, 10)
    c = FlutterDerivatives.theodorsen().coefficients(K)[:, ::2, ::2]
    fd = FlutterDerivatives.from_starossek(K, c)
    np.testing.assert_allclose(fd.evaluate(K), FlutterDerivatives.theodorsen().evaluate(K), rtol=1e-13, atol=1e-15)
    with pytest.raises(DerivativeDataError):
        FlutterDerivatives.from_starossek(K, np.zeros((10, 4, 4)))


# --------------------------------------------------------------------------- plot

def test_plot_has_three_panels_with_markers_and_lines():
    import matplotlib.pyplot as plt

    fig = FlutterDerivatives.from_csv(BB3).plot()
    assert len(fig.axes) == 3
    lines = fig.axes[0].get_lines()
    assert any(line.get_marker() == "o" for line in lines) and any(line.get_linestyle() == "-" for line in lines)
    fig.canvas.draw()
    for ax in fig.axes:  # each legend under its panel, not over the measured points
        assert ax.get_legend().get_window_extent().y1 <= ax.get_window_extent().y0
    plt.close(fig)
    fig = FlutterDerivatives.theodorsen().plot()
    assert [len(ax.get_legend_handles_labels()[0]) for ax in fig.axes] == [4, 0, 4]
    plt.close(fig)


# --------------------------------------------------------------------------- bad input

HEADER = "Ured," + ",".join(DERIVATIVE_NAMES)


def _row(ured, value="1.0", **cells):
    return ",".join([str(ured)] + [cells.get(n, value) for n in DERIVATIVE_NAMES])


def _good_rows():
    return [_row(u, str(u)) for u in (2, 4, 6, 8, 10)]


def _write(tmp_path, lines, name="bad.csv"):
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def _error(path, **kw):
    with pytest.raises(DerivativeDataError) as info:
        FlutterDerivatives.from_csv(path, **kw)
    return str(info.value)


@pytest.mark.parametrize("cell, says", [
    ("abc", "not a number"), ("1,2x", "not a number"), ("nan", "written out"), ("NaN", "written out"),
    ("inf", "written out"), ("-Infinity", "written out"), ("1e999", "not a finite number"),
])
def test_bad_cells_name_file_line_and_column(tmp_path, cell, says):
    rows = _good_rows()
    rows[2] = _row(6, "6", A3=cell) if "," not in cell else _row(6, "6", A3='"' + cell + '"')
    path = _write(tmp_path, ["# a comment", HEADER, *rows])
    message = _error(path)
    assert "bad.csv" in message and "line 5" in message and "column 'A3'" in message and says in message


def test_duplicate_abscissa(tmp_path):
    rows = _good_rows() + [_row(6, "1")]
    message = _error(_write(tmp_path, [HEADER, *rows]))
    assert "line 7" in message and "column 'Ured'" in message and "repeats line 4" in message


@pytest.mark.parametrize("value", ["0", "-3", "0.0"])
def test_nonpositive_abscissa(tmp_path, value):
    rows = _good_rows()
    rows[0] = _row(value)
    message = _error(_write(tmp_path, [HEADER, *rows]))
    assert "line 2" in message and "not positive" in message and "column 'Ured'" in message


def test_empty_abscissa_cell(tmp_path):
    rows = _good_rows()
    rows[1] = _row("")
    assert "empty abscissa" in _error(_write(tmp_path, [HEADER, *rows]))


@pytest.mark.parametrize("name, suggestion", [("h1", "H1"), ("H7", "H"), ("A_1", "A1"), ("ured", "Ured"), ("Ured.", "Ured")])
def test_unknown_column_suggests_the_nearest_name(tmp_path, name, suggestion):
    header = HEADER + "," + name
    rows = [r + ",1" for r in _good_rows()]
    message = _error(_write(tmp_path, [header, *rows]))
    assert f"unknown column '{name}'" in message and f"did you mean '{suggestion}" in message
    assert "line 1" in message and "column 20" in message


def test_two_abscissa_columns(tmp_path):
    header = HEADER + ",K"
    rows = [r + ",1" for r in _good_rows()]
    message = _error(_write(tmp_path, [header, *rows]))
    assert "two abscissa columns" in message and "Ured, K" in message


def test_no_abscissa_column(tmp_path):
    header = ",".join(DERIVATIVE_NAMES)
    rows = [r.split(",", 1)[1] for r in _good_rows()]
    assert "no abscissa column" in _error(_write(tmp_path, [header, *rows]))


def test_duplicate_column(tmp_path):
    rows = [r + ",1" for r in _good_rows()]
    assert "appears twice" in _error(_write(tmp_path, [HEADER + ",H3", *rows]))


def test_fewer_than_four_points_in_a_column(tmp_path):
    rows = _good_rows()
    for i in (0, 2):
        rows[i] = _row(2 * i + 2, "1", P4="")
    message = _error(_write(tmp_path, [HEADER, *rows]))
    assert "column 'P4'" in message and "3 measured point(s)" in message and "at least 4" in message
    short = _write(tmp_path, [HEADER, *_good_rows()[:3]], name="short.csv")
    assert "3 measured point(s)" in _error(short)


@pytest.mark.parametrize("lines, says", [
    ([], "empty file"), (["", "# only comments", "  "], "empty file"), ([HEADER], "no data rows"),
])
def test_empty_files(tmp_path, lines, says):
    path = tmp_path / "empty.csv"
    path.write_text("\n".join(lines))
    message = _error(path)
    assert says in message and "empty.csv" in message


def test_missing_derivative_without_missing_zero(tmp_path):
    header = "Ured," + ",".join(n for n in DERIVATIVE_NAMES if n != "P6")
    rows = [",".join(r.split(",")[:-6] + r.split(",")[-6:]) for r in _good_rows()]
    rows = [",".join(c for j, c in enumerate(r.split(",")) if j != 1 + IX["P6"]) for r in rows]
    path = _write(tmp_path, [header, *rows])
    message = _error(path)
    assert "P6" in message and "missing='zero'" in message
    assert FlutterDerivatives.from_csv(path, missing="zero").absent == ("P6",)
    assert "missing=" in _error(path, missing="ignore")


def test_wrong_number_of_cells(tmp_path):
    rows = _good_rows()
    rows[3] = rows[3] + ",7"
    message = _error(_write(tmp_path, [HEADER, *rows]))
    assert "line 5" in message and "20 cells" in message and "19 columns" in message


def test_file_that_does_not_exist_or_is_not_text(tmp_path):
    assert "no such file" in _error(tmp_path / "nowhere.csv")
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xfe\x00\x81")
    assert "UTF-8" in _error(binary)


def test_frame_errors_name_the_row():
    frame = pd.read_csv(STOREBAELT, comment="#").astype(object)
    frame.loc[3, "H2"] = "oops"
    with pytest.raises(DerivativeDataError, match=r"row 4 \(index 3\), column 'H2'"):
        FlutterDerivatives.from_frame(frame)
    frame = pd.read_csv(STOREBAELT, comment="#")
    frame.loc[2, "A6"] = np.inf
    with pytest.raises(DerivativeDataError, match="row 3.*'A6'.*written out"):
        FlutterDerivatives.from_frame(frame)
    with pytest.raises(DerivativeDataError, match="DataFrame"):
        FlutterDerivatives.from_frame({"Ured": [1, 2]})


def test_unknown_derivative_name_in_measured():
    with pytest.raises(DerivativeDataError, match="H7"):
        FlutterDerivatives.theodorsen().measured("H7")
