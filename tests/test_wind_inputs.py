"""flutterlab.wind inputs against independent references.

* the benchmark's own spectral values: S_u = 7.2139 and S_w = 5.2599 m^2/s^2/Hz at U = 45 m/s, f = 0.278 Hz for
  Iu = 0.1, Iw = 0.05, Lux = 200 m, Lwx = 20 m (IABSE TG3.1 step 11c, as tabulated in wawi's
  tests/test_IABSE_step11c.py, test_mean_speed_45, github.com/knutankv/wawi);
* the BB3 table's quasi-steady columns (data/derivatives/bb3_derivatives.csv: P1, P3..P6, H5, H6, A5, A6 from the
  benchmark's static coefficients; its README: P1 = -2 (D/B) CD Ured / (2 pi), P3 = (D/B) dCD (Ured / 2 pi)^2);
* a linear coefficient table, whose slopes are known.
"""

import numpy as np
import pytest

from flutterlab import FlutterDerivatives, StaticCoefficients, Turbulence
from flutterlab.errors import FlutterlabError, WindDataError
from flutterlab.wind import admittance_function

from shipped import BB3

BB3_COEFFICIENTS = dict(CD=0.358825, dCD=-1.167925, CL=-0.2062, dCL=4.2284, CM=0.1202, dCM=1.2247)


def test_von_karman_spectra_are_the_benchmark_values():
    S_u, S_w = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0).spectra(0.278, 45.0)
    assert S_u == pytest.approx(7.2139, rel=1e-4)
    assert S_w == pytest.approx(5.2599, rel=1e-3)


def test_kaimal_integrates_to_the_variance_and_coherence_is_davenport():
    wind = Turbulence(Iu=0.1, Iw=0.05, Lux=200.0, Lwx=20.0, spectrum="kaimal", Cuy=10.0, Cwz=3.0)
    f = np.geomspace(1e-7, 1e4, 400001)
    S_u, _ = wind.spectra(f, 30.0)
    assert np.trapezoid(S_u, f) == pytest.approx(9.0, rel=2e-3)
    coh_u, coh_w = wind.coherence(0.1, 20.0, dy=50.0, dz=4.0)
    assert coh_u == pytest.approx(np.exp(-0.1 * 500.0 / 20.0))
    assert coh_w == pytest.approx(np.exp(-0.1 * 12.0 / 20.0))


def test_quasi_steady_reproduces_the_bb3_columns():
    table = FlutterDerivatives.from_csv(BB3).measured_table("Ured")
    qs = FlutterDerivatives.quasi_steady(StaticCoefficients(B=31.0, D=4.0, **BB3_COEFFICIENTS))
    for name in ("P1", "P3", "P4", "P5", "P6", "H5", "H6", "A5", "A6"):
        measured = table[name].dropna()
        ours = qs.at(2 * np.pi / measured.index.to_numpy())[name].to_numpy()
        # the table's values are rounded from the benchmark's coefficients: 0.1 % of the largest
        np.testing.assert_allclose(ours, measured.to_numpy(), rtol=0, atol=1e-3 * np.abs(measured).max() + 1e-12,
                                   err_msg=name)
    # the table's P2 is -P5: a pitch lever of -B (flutterlab's default lever 0 gives P2 = 0)
    lever = FlutterDerivatives.quasi_steady(**StaticCoefficients(B=31.0, D=4.0, **BB3_COEFFICIENTS)
                                            .quasi_steady_arguments(), pitch_lever=-1.0)
    measured = table["P2"].dropna()
    np.testing.assert_allclose(lever.at(2 * np.pi / measured.index.to_numpy())["P2"], measured, atol=1e-3)


def test_extended_by_continues_the_chosen_columns():
    qs = FlutterDerivatives.quasi_steady(StaticCoefficients(B=31.0, D=4.0, **BB3_COEFFICIENTS))
    table = FlutterDerivatives.from_csv(BB3, extrapolate="hold")
    extended = table.extended_by(qs, columns=["P1"], ends="low_K")
    K = np.array([0.1, 1.0])  # Ured 62.8 (beyond the table) and 6.3 (inside)
    assert extended.at(K)["P1"].iloc[0] == pytest.approx(qs.at(K)["P1"].iloc[0])
    assert extended.at(K)["P1"].iloc[1] == pytest.approx(table.at(K)["P1"].iloc[1])
    assert extended.at(K)["P3"].iloc[0] == pytest.approx(table.at(K)["P3"].iloc[0])  # not chosen: held
    with pytest.raises(FlutterlabError, match="not measured|unknown"):
        table.extended_by(qs, columns=["X9"])


def test_coefficients_from_a_table(tmp_path):
    path = tmp_path / "coefficients.csv"
    alpha = np.arange(-6.0, 7.0, 2.0)
    lines = ["# B = 31", "# D = 4", "incidence,CD,CL,CM"]
    lines += [f"{a},{0.5 + 0.01 * a},{0.1 + 0.08 * a},{0.02 + 0.02 * a}" for a in alpha]
    path.write_text("\n".join(lines) + "\n")
    c = StaticCoefficients.from_csv(path, incidence=1.0)
    assert (c.B, c.D) == (31.0, 4.0)
    assert c.CL == pytest.approx(0.18)
    assert c.dCL == pytest.approx(0.08 * 180 / np.pi)
    with pytest.raises(WindDataError, match="outside the table"):
        StaticCoefficients.from_csv(path, incidence=8.0)
    bad = tmp_path / "bad.csv"
    bad.write_text("incidence,CD,CL,CM\n0,0.5,0.1,0.0\n2,x,0.2,0.0\n")
    with pytest.raises(WindDataError, match=r"bad.csv, line 3, column CD: 'x' is not a number"):
        StaticCoefficients.from_csv(bad, B=31, D=4)
    # drag is along the mean wind: a negative CD is a sign slip, in a table or given alone
    bad.write_text("incidence,CD,CL,CM\n0,0.5,0.1,0.0\n2,-0.5,0.2,0.0\n")
    with pytest.raises(WindDataError, match=r"bad.csv, line 3, column CD: -0.5 is negative"):
        StaticCoefficients.from_csv(bad, B=31, D=4)
    with pytest.raises(WindDataError, match=r"CD = -0.36 is negative"):
        StaticCoefficients(B=31, D=4, CD=-0.36, CL=0.0, CM=0.0)
    assert StaticCoefficients(B=31, D=4, CD=0.0, CL=0.0, CM=0.0).CD == 0.0  # a flat plate's


def test_mapping_to_eq1_axes_and_admittances():
    c, dc = StaticCoefficients(B=31.0, D=4.0, **BB3_COEFFICIENTS).eq1()
    np.testing.assert_allclose(c, [0.2062, 4 / 31 * 0.358825, 0.1202])   # lift up -> L down
    np.testing.assert_allclose(dc, [-4.2284, 4 / 31 * -1.167925, 1.2247])
    assert admittance_function("davenport")(np.array([0.0]))[0] == pytest.approx(1.0)
    assert admittance_function("davenport")(np.array([1.0]))[0] == pytest.approx(2 * (6 + np.exp(-7)) / 49)
    # Sears against Liepmann's approximation |S|^2 = 1 / (1 + 2 pi^2 f_hat) (within 5 %)
    assert admittance_function("sears")(np.array([1e-9, 1.0])) == pytest.approx([1.0, (1 + 2 * np.pi**2) ** -0.5], rel=0.05)
    with pytest.raises(WindDataError):
        admittance_function("bogus")
