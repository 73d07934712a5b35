"""Exact sensitivities of the flutter onset against central finite differences that re-run the analysis.

Every reference value here is a flutter speed computed by re-running :func:`multimode` or
:func:`direct` with one parameter moved up and down (Richardson-extrapolated central
differences, so that the onset's curvature does not limit the check), plus exact identities of
the dimensional analysis that hold whatever the structure: scaling every derivative curve by s
is scaling the air density by s; scaling every natural frequency by c scales U_f by c; scaling
every generalized mass by c is scaling the air density by 1/c.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import AnalysisInputError
from flutterlab.fem import modal, Model, read_model
from flutterlab.flutter import direct, multimode
from flutterlab.modes import Modes
from flutterlab.flutter.sensitivity import _matrix_T
from flutterlab.sensitivity import (NEGLECTED_BY_EIGHT, left_eigenvector, plot_sensitivity,
                                    sensitivity, width_exponents)

DATA = Path(__file__).resolve().parents[1] / "data"
MODEL = DATA / "models" / "cantilever_airfoil.json"
MODES = DATA / "modes" / "full_bridge_modes.json"
SETS = {name: DATA / "derivatives" / f"{name}_derivatives.csv" for name in ("storebaelt", "bb3")}
IABSE = dict(rho=1.22, damping=0.003)
#: Relative agreement with the finite differences (the issue's clean-crossing criterion).
AGREEMENT = 1e-4


def central(U_of, p, h=1e-4, richardson=True):
    """dU/dp by central differences at relative steps h and h/2, Richardson-extrapolated (error O(h^4));
    ``richardson=False``: the plain central difference at step h (error O(h^2), half the analyses)."""
    step = h * (abs(p) if p != 0 else 1.0)

    def D(s):
        return (U_of(p + s) - U_of(p - s)) / (2 * s)

    return (4 * D(step / 2) - D(step)) / 3 if richardson else D(step)


def row(table, kind, name):
    rows = table[(table["kind"] == kind) & (table["name"] == name)]
    assert len(rows) == 1, (kind, name)
    return rows.iloc[0]


@pytest.fixture(scope="module")
def cantilever():
    model = read_model(MODEL)
    modes = modal(model, 4).select([0, 1])
    return model, modes


@pytest.fixture(scope="module", params=sorted(SETS))
def iabse(request):
    d = FlutterDerivatives.from_csv(SETS[request.param])
    modes = Modes.from_json(MODES, d)
    result = multimode(modes, **IABSE)
    return request.param, d, modes, result, sensitivity(result)


# ----------------------------------------------------------------------------- building blocks

def test_point_weights_reproduce_the_interpolant_and_derivative_K_its_slope():
    d = FlutterDerivatives.from_csv(SETS["bb3"])
    K = np.linspace(0.4, 3.6, 7)
    for i, name in enumerate(("H1", "A2", "P3")):
        weights = d.point_weights(name, K)
        values = d.measured(name)[1]
        j = {"H1": 0, "A2": 13, "P3": 8}[name]
        np.testing.assert_allclose(weights @ values, d.evaluate(K)[:, j], rtol=1e-12, atol=1e-12)
    h = 1e-6 * K
    numeric = (d.evaluate(K + h) - d.evaluate(K - h)) / (2 * h[:, None])
    np.testing.assert_allclose(d.derivative_K(K), numeric, rtol=1e-6, atol=1e-6 * np.abs(numeric).max())
    theodorsen = FlutterDerivatives.theodorsen()
    numeric = (theodorsen.evaluate(K + h) - theodorsen.evaluate(K - h)) / (2 * h[:, None])
    np.testing.assert_allclose(theodorsen.derivative_K(K), numeric, rtol=1e-7, atol=1e-9)


def test_scaled_and_with_values():
    d = FlutterDerivatives.from_csv(SETS["storebaelt"])
    K = np.array([0.3, 0.7])
    np.testing.assert_allclose(d.scaled({"A2": 0.5}).evaluate(K)[:, 13], 0.5 * d.evaluate(K)[:, 13])
    np.testing.assert_array_equal(d.scaled({"A2": 0.5}).evaluate(K)[:, 12], d.evaluate(K)[:, 12])
    theodorsen = FlutterDerivatives.theodorsen()
    np.testing.assert_allclose(theodorsen.scaled({"H3": 2}).evaluate(K)[:, 2], 2 * theodorsen.evaluate(K)[:, 2])


def test_width_exponents_follow_force_and_motion():
    # L, D from h, p: B^2; from alpha: B^3; M from h, p: B^3; from alpha: B^4
    expected = [2, 3, 3, 2, 2, 2, 2, 3, 3, 2, 2, 2, 3, 4, 4, 3, 3, 3]
    assert width_exponents().tolist() == expected


def test_with_derivatives_equals_a_fresh_projection():
    d = FlutterDerivatives.from_csv(SETS["bb3"])
    other = FlutterDerivatives.from_csv(SETS["storebaelt"])
    reused = multimode(Modes.from_json(MODES, d).with_derivatives(other), **IABSE)
    fresh = multimode(Modes.from_json(MODES, other), **IABSE)
    assert reused.critical.U == pytest.approx(fresh.critical.U, rel=1e-13)


def test_left_eigenvector_annihilates_T(cantilever):
    _, modes = cantilever
    result = multimode(modes, rho=1.25, damping=0.01)
    lam = 1j * result.critical.omega
    T = _matrix_T(result.problem, result.critical.K, lam + result.onsets["sigma"].iloc[0])
    y = left_eigenvector(T)
    assert np.linalg.norm(T.conj().T @ y) < 1e-10 * np.abs(T).max()


def test_left_eigenvector_of_a_sparse_matrix():
    import scipy.sparse as sp

    rng = np.random.default_rng(5)
    n = 60
    A = sp.diags([rng.normal(size=n - 1), rng.normal(size=n) + 1j * rng.normal(size=n), rng.normal(size=n - 1)],
                 [-1, 0, 1], format="csc")
    lam = np.linalg.eigvals(A.toarray())[7]
    T = A - lam * sp.identity(n, format="csc")
    y = left_eigenvector(T)
    dense = left_eigenvector(T.toarray())
    assert np.linalg.norm(T.conj().T @ y) < 1e-9 * abs(T).max()
    assert abs(abs(np.vdot(y, dense)) - 1) < 1e-9  # the same vector up to a phase


# ----------------------------------------------------------------------------- multimode

def test_cantilever_multimode_against_finite_differences(cantilever):
    _, modes = cantilever
    theodorsen = FlutterDerivatives.theodorsen()
    table = sensitivity(multimode(modes, rho=1.25, damping=0.01))

    def U(derivatives=theodorsen, structure=modes, rho=1.25, damping=0.01):
        return multimode(structure.with_derivatives(derivatives), rho=rho, damping=damping).critical.U

    for name in ("H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"):
        fd = central(lambda s: U(theodorsen.scaled({name: s})), 1.0)
        assert row(table, "scale", name)["dU_dp"] == pytest.approx(fd, rel=AGREEMENT), name
    assert row(table, "rho", "rho")["dU_dp"] == pytest.approx(central(lambda r: U(rho=r), 1.25), rel=AGREEMENT)
    for r, label in enumerate(modes.labels):
        def vary(kind, value, r=r):
            if kind == "damping":
                xi = np.full(2, 0.01)
                xi[r] = value
                return U(damping=xi)
            values = (modes.omega if kind == "omega" else modes.generalized_mass).copy()
            values[r] = value
            field = "omega" if kind == "omega" else "generalized_mass"
            return U(structure=modes.with_modal_properties(**{field: values}))

        for kind, p in (("omega", modes.omega[r]), ("mass", modes.generalized_mass[r]), ("damping", 0.01)):
            fd = central(lambda v: vary(kind, v), p)
            assert row(table, kind, label)["dU_dp"] == pytest.approx(fd, rel=AGREEMENT), (kind, label)
    # no lateral or cross derivatives in Theodorsen's forces: exactly no sensitivity to them
    assert np.all(table.set_index("name").loc[list(NEGLECTED_BY_EIGHT)].query("kind == 'scale'")["dU_dp"] == 0)


def test_dimensional_identities(iabse):
    _, _, _, _, table = iabse
    elasticity = table.groupby("kind")["elasticity"].sum()
    rho = elasticity["rho"]
    assert elasticity["scale"] == pytest.approx(rho, rel=1e-9)
    assert elasticity["omega"] == pytest.approx(1.0, rel=1e-9)
    assert elasticity["mass"] == pytest.approx(-rho, rel=1e-9)
    # the measured points of a derivative carry exactly its scale elasticity (the spline is linear)
    points = table[table["kind"] == "point"].groupby("name")["elasticity"].sum()
    scale = table[table["kind"] == "scale"].set_index("name")["elasticity"]
    np.testing.assert_allclose(points, scale[points.index], rtol=1e-9, atol=1e-12)


def test_iabse_scale_and_points_against_finite_differences(iabse):
    _, d, modes, _, table = iabse

    def U(derivatives):
        return multimode(modes.with_derivatives(derivatives), **IABSE).critical.U

    scales = table[table["kind"] == "scale"]
    for name in scales.reindex(scales["dU_dp"].abs().sort_values().index[::-1])["name"][:6]:
        fd = central(lambda s: U(d.scaled({name: s})), 1.0)
        assert row(table, "scale", name)["dU_dp"] == pytest.approx(fd, rel=AGREEMENT), name
    points = table[table["kind"] == "point"]
    for _, point in points.reindex(points["elasticity"].abs().sort_values().index[::-1]).head(3).iterrows():
        _, values = d.measured(point["name"])
        j = int(np.argmin(np.abs(2 * np.pi / d.measured(point["name"])[0] - point["Ured"])))

        def moved(v, j=j, name=point["name"], values=values):
            new = values.copy()
            new[j] = v
            return U(d.with_values({name: new}))

        assert point["dU_dp"] == pytest.approx(central(moved, values[j]), rel=AGREEMENT), point["parameter"]


def test_iabse_width_against_a_rewritten_model_file(iabse, tmp_path):
    _, d, _, result, table = iabse
    data = json.loads(open(MODES, encoding="utf-8").read())

    def U(B):
        data["B"] = B
        path = tmp_path / "modes.json"
        path.write_text(json.dumps(data), encoding="utf-8")
        return multimode(Modes.from_json(path, d), **IABSE).critical.U

    B = result.problem.B_ref
    assert row(table, "B", "B")["dU_dp"] == pytest.approx(central(U, B), rel=AGREEMENT)


# ----------------------------------------------------------------------------- direct

def test_cantilever_direct_against_finite_differences(tmp_path):
    """A clean crossing: plain central differences (h = 1e-4) on a fixed K grid around the onset suffice."""
    model = read_model(MODEL)
    theodorsen = FlutterDerivatives.theodorsen()
    options = dict(rho=1.25, damping=0.01, K=np.geomspace(0.4, 1.2, 12))
    table = sensitivity(direct(model, **options))
    for name in ("H3", "A2"):
        fd = central(lambda s: direct(model.with_derivatives(theodorsen.scaled({name: s})), **options).critical.U,
                     1.0, richardson=False)
        assert row(table, "scale", name)["dU_dp"] == pytest.approx(fd, rel=AGREEMENT), name
    data = json.loads(open(MODEL, encoding="utf-8").read())

    def U(B):
        for deck in data["decks"].values():
            deck["B"] = B
        path = tmp_path / "model.json"
        path.write_text(json.dumps(data), encoding="utf-8")
        return direct(read_model(path), **options).critical.U

    assert row(table, "B", "B")["dU_dp"] == pytest.approx(central(U, 40.0, richardson=False), rel=AGREEMENT)
    assert table.attrs["residual"] < 1e-12
    elasticity = table.groupby("kind")["elasticity"].sum()
    assert elasticity["scale"] == pytest.approx(elasticity["rho"], rel=1e-9)


# ----------------------------------------------------------------------------- interface

def test_no_critical_state_is_a_clear_error(cantilever):
    _, modes = cantilever
    result = multimode(modes, rho=1.25, damping=0.01, K=np.linspace(2.0, 3.0, 5))
    assert result.critical is None
    with pytest.raises(AnalysisInputError, match="no critical state"):
        sensitivity(result)
    with pytest.raises(AnalysisInputError, match="unknown parameter kinds"):
        sensitivity(result, kinds=("scale", "nonsense"))


def test_tornado_plot_and_result_method(iabse):
    _, _, _, result, table = iabse
    assert result.sensitivity(kinds=("scale",))["dU_dp"].tolist() == table[table["kind"] == "scale"]["dU_dp"].tolist()
    fig = plot_sensitivity(table, kind="scale", top=8)
    assert len(fig.axes[0].patches) == 8
    with pytest.raises(AnalysisInputError, match="no rows"):
        plot_sensitivity(table[table["kind"] == "scale"], kind="point")


def test_public_names(iabse):
    import flutterlab

    _, _, _, result, table = iabse
    # the package's `sensitivity` is the module, callable as its function, whatever was imported first
    assert flutterlab.sensitivity(result, kinds=("scale",))["dU_dp"].tolist() == \
        table[table["kind"] == "scale"]["dU_dp"].tolist()
    assert flutterlab.plot_sensitivity is plot_sensitivity
    assert callable(flutterlab.monte_carlo) and callable(flutterlab.study)


def test_eigenvalue_derivative_formula_against_the_characteristic_polynomial():
    """SymPy: for a 3x3 quadratic problem, d lambda/dp from det T(lambda, p) = 0 (implicit differentiation)
    equals -y^H T_p x / y^H T_lambda x with the left vector of :func:`left_eigenvector`."""
    sympy = pytest.importorskip("sympy")
    lam, p = sympy.symbols("lambda p")
    M = sympy.Matrix([[2, 0, 0], [0, 1, 0], [0, 0, 3]]) + p * sympy.Matrix([[0, 1, 0], [1, 0, 2], [0, 1, 1]]) * sympy.I
    C = sympy.Matrix([[1, 0, 0], [0, 2, 1], [0, 1, 1]]) / 10
    K = sympy.Matrix([[4, -1, 0], [-1, 3, -1], [0, -1, 5]]) + p * sympy.Matrix([[1, 0, 0], [0, 0, 0], [0, 0, 2]])
    T = lam**2 * M + lam * C + K
    det = sympy.expand(T.det())
    p0 = sympy.Rational(3, 10)
    roots = sympy.Poly(det.subs(p, p0), lam).nroots(n=30)
    root = complex(max(roots, key=lambda r: complex(r).imag))
    implicit = complex((-sympy.diff(det, p) / sympy.diff(det, lam)).subs({p: p0, lam: root}).evalf(30))
    numeric = lambda e: np.array(e.subs({p: p0, lam: root}).evalf(30).tolist(), dtype=complex)  # noqa: E731
    T0, T_p, T_lam = numeric(T), numeric(sympy.diff(T, p)), numeric(sympy.diff(T, lam))
    x = left_eigenvector(T0.conj().T)  # a right vector is a left vector of T^H
    y = left_eigenvector(T0)
    assert np.linalg.norm(T0 @ x) < 1e-12 and np.linalg.norm(T0.conj().T @ y) < 1e-12
    formula = -(y.conj() @ T_p @ x) / (y.conj() @ T_lam @ x)
    assert formula == pytest.approx(implicit, rel=1e-10)
