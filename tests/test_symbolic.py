"""The SymPy derivation (flutterlab.symbolic) and its agreement with the emitted code."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from flutterlab import _generated

from flutterlab.fem import read_model
from flutterlab.symbolic import aero, beam, errata
from flutterlab.symbolic.shapes import L, hermite, linear, x

REPOSITORY = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(7)


def test_committed_generated_files_match_the_derivation():
    result = subprocess.run([sys.executable, "-m", "flutterlab.symbolic", "--check"], cwd=REPOSITORY,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


def test_check_reports_a_stale_file(tmp_path, monkeypatch, capsys):
    from flutterlab.symbolic import __main__ as cli
    from flutterlab.symbolic import build

    for path in build.generated_files():
        target = tmp_path / path
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text((REPOSITORY / path).read_text())
    stale = tmp_path / "flutterlab/_generated/beam.py"
    stale.write_text(stale.read_text().replace("12*E*I_z/L**3", "12.5*E*I_z/L**3", 1))
    monkeypatch.setattr(cli, "REPOSITORY", tmp_path)
    assert cli.main(["--check"]) == 1
    assert "flutterlab/_generated/beam.py" in capsys.readouterr().out


def test_shape_functions_interpolate_nodal_values_and_slopes():
    n2, n1 = hermite(), linear()
    nodal = sp.Matrix([[n2.subs(x, 0)], [n2.diff(x).subs(x, 0)], [n2.subs(x, L)], [n2.diff(x).subs(x, L)]])
    assert nodal == sp.eye(4)
    assert sp.Matrix([[n1.subs(x, 0)], [n1.subs(x, L)]]) == sp.eye(2)


def _lambdified(matrix, symbols):
    return sp.lambdify(symbols, matrix, "numpy")


def test_generated_beam_matrices_equal_symbolic_at_random_inputs():
    symbols = (beam.E, beam.G, beam.A, beam.I_y, beam.I_z, beam.J, L)
    stiffness = _lambdified(beam.stiffness_local(), symbols)
    mass = _lambdified(beam.mass_local(), (beam.m, beam.I_m, L))
    for _ in range(5):
        values = RNG.uniform(0.1, 10.0, size=7)
        np.testing.assert_allclose(_generated.beam_stiffness_local(*values), stiffness(*values), rtol=1e-14)
        values = RNG.uniform(0.1, 10.0, size=3)
        np.testing.assert_allclose(_generated.beam_mass_local(*values), mass(*values), rtol=1e-14)


# --- aerodynamics -----------------------------------------------------------------------------------


def test_eq1_under_harmonic_motion_matches_eq2_and_eq3_with_corrected_2c():
    S = aero.section_matrix()
    corrected = aero.substitute_eq3(aero.coefficient_form())
    assert (S - corrected).applyfunc(sp.simplify) == sp.zeros(3, 3)


def test_eq2c_as_printed_misses_a_factor_b_on_C_Mp_only():
    powers = aero.derived_b_powers()
    differing = {key for key, k in powers.items() if k != aero.EQ2_B_POWERS_PRINTED[key]}
    assert differing == {("M", "p")}
    assert powers["M", "p"] - aero.EQ2_B_POWERS_PRINTED["M", "p"] == 1


def test_section_basis_is_linear_in_the_derivatives():
    S = aero.section_matrix()
    rebuilt = sum((d * S_i for d, S_i in zip(aero.DERIVATIVES, aero.section_basis())), sp.zeros(3, 3))
    assert (S - rebuilt).applyfunc(sp.expand) == sp.zeros(3, 3)


def test_shape_integrals_are_transposes_of_each_other():
    G = aero.shape_integrals()
    for (r, s), matrix in G.items():
        assert matrix == G[s, r].T


def _stacked(matrices, symbols):
    f = sp.lambdify(symbols, sp.Array([m.tolist() for m in matrices]), "numpy")
    return lambda *values: np.array(f(*values), dtype=complex)


def test_generated_aero_bases_equal_symbolic_at_random_inputs():
    section = _stacked(aero.section_basis(), (aero.B,))
    consistent = _stacked(aero.consistent_basis(), (L, aero.B))
    lumped = _stacked(aero.lumped_basis(), (L, aero.B))
    for _ in range(3):
        length, width = RNG.uniform(0.5, 30.0, size=2)
        np.testing.assert_allclose(_generated.section_aero_basis(width), section(width), rtol=1e-14)
        np.testing.assert_allclose(_generated.consistent_aero_basis(length, width), consistent(length, width),
                                   rtol=1e-14)
        np.testing.assert_allclose(_generated.lumped_aero_basis(length, width), lumped(length, width),
                                   rtol=1e-14)


# --- errata -----------------------------------------------------------------------------------------


def _gauss(f, length, n=6):
    nodes, weights = np.polynomial.legendre.leggauss(n)
    x = (nodes + 1) * length / 2
    return sum(w * length / 2 * f(xi) for w, xi in zip(weights, x))


def _paper_shapes(x, length):
    """N1 and N2 exactly as printed in Eqs. (4)-(5), paper ordering."""
    xi = x / length
    n1 = np.array([1 - xi, xi])
    n2 = np.array([1 - 3 * xi**2 + 2 * xi**3, 3 * xi**2 - 2 * xi**3, x - 2 * length * xi**2 + length * xi**3,
                   -length * xi**2 + length * xi**3])
    return {"alpha": n1, "h": n2, "p": n2}


def test_printed_patterns_against_quadrature_confirm_the_L_over_6_slip_in_eq35():
    """Independent of SymPy: each printed (L/den) [pattern] against int N_r N_s^T dx."""
    length = 3.7
    ratios = {}
    for block in errata.PRINTED_BLOCKS:
        printed = np.array(sp.Matrix(block.pattern).subs(L, length), dtype=float) * length / block.denominator
        exact = _gauss(lambda xi: np.outer(_paper_shapes(xi, length)[block.rows],
                                           _paper_shapes(xi, length)[block.cols]), length)
        ratio = printed / exact
        assert np.allclose(ratio, ratio.flat[0], rtol=1e-12), block.equation
        ratios[block.equation] = ratio.flat[0]
    assert ratios == pytest.approx({32: 1, 33: 1, 34: 1, 35: 10, 36: 1, 37: 1, 38: 1, 39: 1, 40: 1})


def test_printed_powers_of_b_against_dimensions():
    """Force per length from pi rho b^k C: k = 2 + [row is M] + [column is alpha] (C dimensionless)."""
    wrong = {block.equation for block in errata.PRINTED_BLOCKS
             if block.b_power != 2 + (block.rows == "alpha") + (block.cols == "alpha")}
    assert wrong == {33}
    wrong_integrals = {eq for eq, rows, cols, power, _ in errata.PRINTED_INTEGRALS
                       if power is not None and power != 2 + (rows == "alpha") + (cols == "alpha")}
    assert wrong_integrals == {27, 31}


def test_findings_list_exactly_the_known_discrepancies():
    differing = [f.item for f in errata.findings() if not f.agrees]
    blocks = [item for item in differing if "$a^" in item]
    assert blocks == ["Eq. (33) $a^{\\alpha h}$", "Eq. (35) $a^{h \\alpha}$"]
    for expected in ["Eq. (2c)", "Eq. (6)", "Eq. (27)", "Eq. (31)"]:
        assert expected in differing
    assert "Eq. (24)" not in differing and "Eq. (36) $a^{h h}$" not in differing


def test_paper_dof_signs_from_the_convention_module():
    signs = errata.paper_dof_signs((0.0, -1.0, 0.0))  # Y_e down: h = +q2
    assert signs == {"h": [1, 1, 1, 1], "p": [1, 1, -1, -1], "alpha": [-1, -1]}
    signs = errata.paper_dof_signs((0.0, 1.0, 0.0))
    assert signs == {"h": [-1, -1, -1, -1], "p": [1, 1, -1, -1], "alpha": [1, 1]}


def test_errata_table_is_a_markdown_table_with_four_columns():
    lines = errata.errata_table().splitlines()
    assert lines[0] == "| Where | As printed | Derived | Consequence |"
    for line in lines[2:]:
        cells = line.replace(r"\|", "").split("|")
        assert len(cells) == 6, line


def test_example_findings_show_that_the_printed_cantilever_data_contradict_table_1():
    """The closed forms behind the errata rows for section 4.1.1 agree with the FE model.

    The errata table's corrected frequencies come from continuum closed forms; the
    eight-element model of data/models/cantilever_airfoil.json (built with the corrected
    properties) must give the same first lateral and torsional frequencies, and the paper's
    Table 1 (data/paper/table_1.csv) within 1 %.
    """
    import re
    from pathlib import Path

    from flutterlab import Model, modal, paper
    from flutterlab.symbolic import errata

    rows = {f.item: f for f in errata.example_findings()}
    assert all(f.status == "differs" for f in rows.values())

    def first_number(text):
        return float(re.search(r"= ([0-9.]+)", text).group(1))

    lateral = first_number(rows["Sec. 4.1.1, lateral bending stiffness"].derived)
    torsion = first_number(rows["Sec. 4.1.1, mass moment of inertia"].derived)
    model = read_model(Path(__file__).resolve().parents[1] / "data/models/cantilever_airfoil.json")
    modes = modal(model, 6)
    fe = dict(zip(modes.labels, modes.omega))
    assert fe["L-1"] == pytest.approx(lateral, rel=1e-3)   # Hermite beams: converged to 1e-3 at 8 elements
    assert fe["T-1"] == pytest.approx(torsion, rel=3e-3)   # linear torsion elements: O(h^2) from above
    table_1 = paper.paper_table("table_1").set_index("shape")["paper"]
    assert lateral == pytest.approx(table_1["L-1"], rel=1e-2)
    assert torsion == pytest.approx(table_1["T-1"], rel=1e-2)
    # the printed values are far off: the consequence column states them
    assert first_number(rows["Sec. 4.1.1, lateral bending stiffness"].consequence) < 0.5 * table_1["L-1"]
    assert first_number(rows["Sec. 4.1.1, mass moment of inertia"].consequence) > 2 * table_1["T-1"]


def test_eq7_moment_row_lacks_the_b_of_c_mh_and_c_mp():
    row = errata.eq7_finding()
    assert row.status == "differs"
    assert r"b\,C_{Mh}h + b\,C_{Mp}p" in row.derived and "C_{Mh}h + C_{Mp}p" in row.printed
    assert "Eq. 7 drops it too" in errata.eq2_findings()[0].consequence


def test_eq8_drag_row_is_a_note_with_the_spurious_and_missing_terms():
    row = errata.eq8_finding()
    assert row.status == "note" and "transcription artefact" in row.consequence
    assert r"missing $C_{Dh} N_2 N_2^T\, q_{h}$" in row.consequence
    assert r"not derived $b\,C_{L\alpha} N_2 N_2^T\, q_{h} + b\,C_{D\alpha} N_2 N_2^T\, q_{p}$" in row.consequence


def test_step_1_as_printed_sums_to_a_triangular_number():
    K, dK = 0.0, 0.01
    grid = []
    for j in range(1, 30):
        K = K + (j - 1) * dK
        grid.append(K)
    assert grid[-1] >= 4.0 > grid[-2]          # 29 steps to K = 4, as the errata row says
    row = next(f for f in errata.findings() if f.item == "Algorithm, step (1)")
    assert "crossed in 29 steps instead of 400" in row.consequence
    assert f"the last {grid[-1] - grid[-2]:.2f} wide" in row.consequence


def test_error_columns_use_the_printed_tables_and_both_denominators():
    """The transcribed values are those of data/paper/; the verdicts follow from arithmetic."""
    from flutterlab import paper

    t6, t7 = paper.paper_table("table_6"), paper.paper_table("table_7").set_index(["reference", "method"])
    rows = {row: (ref, x) for _, row, ref, x, _ in errata.PRINTED_ERRORS}
    assert rows["state 1, U"] == (t6.starossek_U[0], t6.paper_U[0])
    assert rows["state 2, omega"] == (t6.starossek_omega[1], t6.paper_omega[1])
    assert rows["Simiu-Scanlan, U"] == (t7.U["Starossek (1991)", "Direct"], t7.U["Simiu and Scanlan (1996)", "Two modes"])
    assert rows["two modes, omega"] == (t7.omega["Starossek (1991)", "Direct"], t7.omega["Present", "Two modes"])
    assert errata.error_convention(44.40, 45.87, "3.20") == "own"        # (45.87 - 44.40) / 45.87
    assert errata.error_convention(44.40, 42.84, "-3.64") == "own"       # (42.84 - 44.40) / 42.84
    assert errata.error_convention(2.591, 2.615, "0.93") == "reference"  # (2.615 - 2.591) / 2.591
    assert errata.error_convention(6.372, 6.562, "3.0") == "reference"


def test_table3_row_quotes_the_classical_modules_numbers():
    from flutterlab.flutter import classical

    s = dict(B=40.0, m=2.0e4, I_m=5.44e6, omega_h=0.888, omega_alpha=2.152, rho=1.25)
    (row,) = errata.table3_findings()
    assert row.status == "note" and "not reproducible with the formulas as we state them" in row.consequence
    assert f"{classical.kloppel_thiele(**s)[0]:.2f} m/s" in row.derived
    assert f"= {classical.van_der_put(**s):.1f}$ m/s" in row.derived


def test_eq12_and_eq18_rows_differ():
    assert errata.eq12_finding().status == "differs"
    assert "244 x 30" in errata.eq18_finding().consequence
