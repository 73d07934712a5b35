r"""The paper's appendix (Eqs. 22-40) and Eqs. (2), (6) as printed, compared with the derivation.

The printed matrices are transcribed below *as printed* (from the paper's
text), in the paper's own ordering: ``q_h = {q2, q8, q6, q12}``, i.e.
``[h1, h2, h1', h2']``, likewise ``q_p = {q3, q9, q5, q11}`` and
``q_alpha = {q4, q10}``.  :func:`findings` compares each with the block of the
derived consistent matrix (:func:`flutterlab.symbolic.aero.consistent_matrix`
of the coefficient form of Eq. 2) mapped into that ordering, and classifies
every difference (a factor such as ``L/6`` for ``L/60``, a power of ``b``, a
coefficient name, a sign).  The signs of the paper's DOFs are taken from
:func:`flutterlab.conventions.section_motion_matrix`, not re-derived here.
:func:`errata_table` renders the findings as the markdown table of the book's
chapter "Derivation".
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import reduce

import numpy as np
import sympy as sp
from sympy.physics.units.definitions import dimension_definitions as dimensions
from sympy.physics.units.systems.si import dimsys_SI

from ..conventions import section_motion_matrix

from . import aero
from .shapes import L

#: Section-coordinate indices (flutterlab.conventions.SECTION_COORDINATES) of the paper's groups.
PAPER_ORDER = {"h": [0, 5, 1, 6], "p": [2, 7, 3, 8], "alpha": [4, 9]}
#: The paper's DOF numbers for the same groups (Eqs. 4-5).
PAPER_DOFS = {"h": [2, 8, 6, 12], "p": [3, 9, 5, 11], "alpha": [4, 10]}
FORCE_OF = {"h": "L", "p": "D", "alpha": "M"}
LATEX_MOTION = {"h": "h", "p": "p", "alpha": r"\alpha"}

_N1N1 = [[2, 1], [1, 2]]
_N1N2 = [[21, 9, 3 * L, -2 * L], [9, 21, 2 * L, -3 * L]]
_N2N1 = [[21, 9], [9, 21], [3 * L, 2 * L], [-2 * L, -3 * L]]
_N2N2 = [[156, 54, 22 * L, -13 * L], [54, 156, 13 * L, -22 * L],
         [22 * L, 13 * L, 4 * L**2, -3 * L**2], [-13 * L, -22 * L, -3 * L**2, 4 * L**2]]


@dataclass(frozen=True)
class PrintedBlock:
    """One printed sub-matrix ``pi rho b**b_power C_coefficient (L/denominator) [pattern]``."""

    equation: int
    rows: str
    cols: str
    b_power: int
    coefficient: tuple[str, str]
    denominator: int
    pattern: list

    @property
    def name(self) -> str:
        return f"a^{{{LATEX_MOTION[self.rows]} {LATEX_MOTION[self.cols]}}}"

    def matrix(self) -> sp.Matrix:
        return (sp.pi * aero.rho * aero.b**self.b_power * aero.C[self.coefficient] * L / self.denominator
                * sp.Matrix(self.pattern))


#: Eqs. (32)-(40) as printed.
PRINTED_BLOCKS = (
    PrintedBlock(32, "alpha", "alpha", 4, ("M", "alpha"), 6, _N1N1),
    PrintedBlock(33, "alpha", "h", 4, ("M", "h"), 60, _N1N2),
    PrintedBlock(34, "alpha", "p", 3, ("M", "p"), 60, _N1N2),
    PrintedBlock(35, "h", "alpha", 3, ("L", "alpha"), 6, _N2N1),
    PrintedBlock(36, "h", "h", 2, ("L", "h"), 420, _N2N2),
    PrintedBlock(37, "h", "p", 2, ("L", "p"), 420, _N2N2),
    PrintedBlock(38, "p", "alpha", 3, ("D", "alpha"), 60, _N2N1),
    PrintedBlock(39, "p", "h", 2, ("D", "h"), 420, _N2N2),
    PrintedBlock(40, "p", "p", 2, ("D", "p"), 420, _N2N2),
)

#: Eqs. (23)-(31) as printed: (equation, rows, cols, power of b or None where the
#: exponent is illegible in the source text, coefficient).
PRINTED_INTEGRALS = (
    (23, "alpha", "alpha", None, ("M", "alpha")),
    (24, "alpha", "h", 3, ("M", "h")),
    (25, "alpha", "p", 3, ("M", "p")),
    (26, "h", "alpha", 3, ("L", "alpha")),
    (27, "h", "h", 4, ("L", "h")),
    (28, "h", "p", 2, ("L", "p")),
    (29, "p", "alpha", None, ("D", "alpha")),
    (30, "p", "h", 2, ("D", "h")),
    (31, "p", "p", 4, ("D", "p")),
)


@dataclass(frozen=True)
class Finding:
    """One row of the errata table."""

    item: str
    printed: str
    derived: str
    consequence: str

    @property
    def agrees(self) -> bool:
        return self.consequence.startswith("agrees")

    @property
    def status(self) -> str:
        """'agrees', 'note' (nothing to correct, or not checkable) or 'differs'."""
        return "agrees" if self.agrees else "note" if self.consequence.startswith("note:") else "differs"


def derived_paper_block(rows: str, cols: str) -> sp.Matrix:
    """The derived consistent block in the paper's ordering (slopes, no rotation signs), times rho."""
    A = aero.consistent_matrix(aero.coefficient_form())
    return (aero.rho * A.extract(PAPER_ORDER[rows], PAPER_ORDER[cols])).applyfunc(sp.expand)


def factored(block: sp.Matrix, b_power: int, coefficient) -> tuple[int, sp.Matrix]:
    """``block = pi rho b**b_power C (L/denominator) pattern``: returns ``(denominator, pattern)``."""
    scaled = (block / (sp.pi * aero.rho * aero.b**b_power * aero.C[coefficient] * L)).applyfunc(sp.expand)
    denominators = [sp.fraction(sp.Rational(term.as_coeff_Mul()[0]))[1]
                    for entry in scaled if entry != 0 for term in sp.Add.make_args(entry)]
    denominator = int(reduce(sp.ilcm, denominators, 1))
    return denominator, (scaled * denominator).applyfunc(sp.expand)


def block_latex(b_power, coefficient, denominator, pattern=None) -> str:
    head = rf"\pi\rho b^{{{b_power}}} {sp.latex(aero.C[coefficient])} \frac{{L}}{{{denominator}}}"
    return head + (sp.latex(sp.Matrix(pattern)) if pattern is not None else "")


def _times(factor) -> str:
    factor = sp.nsimplify(factor).subs(sp.Symbol("B", positive=True), 2 * sp.Symbol("b"))
    return f"${sp.latex(factor)}$ times"


def compare_block(printed: PrintedBlock) -> Finding:
    """Classify the difference between a printed block and the derived one."""
    derived = derived_paper_block(printed.rows, printed.cols)
    force, motion = FORCE_OF[printed.rows], printed.cols
    true_power = aero.consistent_b_powers()[force, motion] + 2
    denominator, pattern = factored(derived, true_power, (force, motion))
    item = f"Eq. ({printed.equation}) ${printed.name}$"
    as_printed = "$" + block_latex(printed.b_power, printed.coefficient, printed.denominator) + r"[\cdot]$"
    as_derived = "$" + block_latex(true_power, (force, motion), denominator) + r"[\cdot]$"
    problems = []
    if printed.coefficient != (force, motion):
        problems.append(f"wrong coefficient: {sp.latex(aero.C[printed.coefficient])} for "
                        f"{sp.latex(aero.C[force, motion])}")
    if printed.b_power != true_power:
        problems.append(f"wrong power of $b$: $b^{printed.b_power}$ for $b^{true_power}$ "
                        f"(entries {_times(aero.b ** (printed.b_power - true_power))} too large)")
    if printed.denominator != denominator:
        problems.append(f"wrong factor $L/{printed.denominator}$ for $L/{denominator}$ (entries "
                        f"{sp.Rational(denominator, printed.denominator)} times too large)")
    if sp.Matrix(printed.pattern) != pattern:
        problems.append("different integer matrix")
    if not problems:
        ratio = (printed.matrix() - derived).applyfunc(sp.expand)
        assert ratio == sp.zeros(*derived.shape)
        return Finding(item, as_printed, as_derived, "agrees (the matrix $[\\cdot]$ too), up to the DOF "
                       "signs below")
    return Finding(item, as_printed, as_derived, "; ".join(problems) + "; the matrix $[\\cdot]$ itself agrees"
                   if sp.Matrix(printed.pattern) == pattern else "; ".join(problems))


def compare_integral(equation, rows, cols, b_power, coefficient) -> Finding:
    force = FORCE_OF[rows]
    true_power = aero.consistent_b_powers()[force, cols] + 2
    shapes = {"h": "N_2", "p": "N_2", "alpha": "N_1"}
    integral = rf"\int {sp.latex(aero.C[coefficient])} {shapes[rows]} {shapes[cols]}^T"
    derived = rf"$\pi\rho b^{{{true_power}}} \int {sp.latex(aero.C[force, cols])} {shapes[rows]} {shapes[cols]}^T$"
    if b_power is None:
        printed = rf"$\pi\rho b^{{?}} {integral}$"
        return Finding(f"Eq. ({equation})", printed, derived,
                       "note: the exponent of $b$ is illegible in the source text; the evaluated Eq. "
                       f"({equation + 9}) is compared instead")
    printed = rf"$\pi\rho b^{{{b_power}}} {integral}$"
    if b_power == true_power and coefficient == (force, cols):
        return Finding(f"Eq. ({equation})", printed, derived, "agrees")
    return Finding(f"Eq. ({equation})", printed, derived,
                   f"wrong power of $b$ ($b^{b_power}$ for $b^{true_power}$), inconsistent with its own "
                   f"evaluated form Eq. ({equation + 9})" if b_power != true_power else "wrong coefficient")


def _power_of_b(k: int) -> str:
    return "" if k == 0 else "b\\," if k == 1 else f"b^{{{k}}}"


def eq2_findings() -> list[Finding]:
    """Eq. (2) as printed against Eq. (1) with the coefficients of Eq. (3)."""
    found = []
    derived = aero.derived_b_powers()
    for (force, motion), power in aero.EQ2_B_POWERS_PRINTED.items():
        if power == derived[force, motion]:
            continue
        coefficient = sp.latex(aero.C[force, motion])
        term = sp.latex(aero.symbols_of_motion()[motion])
        found.append(Finding(
            "Eq. (2c)",
            rf"${_power_of_b(power)}{coefficient}\,{term}$ in $M_{{ae}}/(\omega^2\pi\rho b^2)$",
            rf"${_power_of_b(derived[force, motion])}{coefficient}\,{term}$",
            f"dimensionally inconsistent with Eq. (3c) (${coefficient} = (4/\\pi)(A_6^* + iA_5^*)$ is "
            "dimensionless): the moment due to $p$ would be off by the factor $b = B/2$. Eqs. (8), (25) "
            "and (34) carry the $b$ (Eq. 7 drops it too, see below)"))
    return found


#: The moment row of Eq. (7) as printed: the powers of b inside pi rho b^2 [...] (the force rows agree).
EQ7_B_POWERS_PRINTED = {("M", "h"): 0, ("M", "p"): 0, ("M", "alpha"): 2}


def eq7_finding() -> Finding:
    """Eq. (7)'s moment row against Eq. (1) with Eq. (3) (:func:`aero.derived_b_powers`)."""
    derived = aero.derived_b_powers()
    wrong = [(r, s) for (r, s), k in EQ7_B_POWERS_PRINTED.items() if derived[r, s] != k]
    assert wrong, "Eq. (7) as transcribed should differ from the derivation"

    def row(powers):
        return " + ".join(rf"{_power_of_b(powers[r, s])}{sp.latex(aero.C[r, s])}"
                          rf"{sp.latex(aero.symbols_of_motion()[s])}" for r, s in EQ7_B_POWERS_PRINTED)
    names = " and ".join(f"${sp.latex(aero.C[key])}$" for key in wrong)
    return Finding(
        "Eq. (7), moment row", f"${row(EQ7_B_POWERS_PRINTED)}$", f"${row(derived)}$",
        f"lacks $b$ on {names}: the moment due to $h$ and $p$ would be $b$ times too small. "
        "Eq. (8) has both $b$'s (and Eq. 2c the first), so Eq. (7) is misprinted")


def eq6_finding() -> Finding:
    """Eq. (6) prints ``L_ae delta p`` for the work of the drag."""
    S = aero.coefficient_form()
    printed = S.copy()
    printed[1, :] = S[0, :]  # the printed Eq. (6) weights delta p with the lift
    A_printed = aero.consistent_matrix(printed)
    A_derived = aero.consistent_matrix(S)
    p_rows = PAPER_ORDER["p"]
    lost = sorted(str(c) for c in A_derived.extract(p_rows, list(range(10))).free_symbols
                  - A_printed.free_symbols)
    assert lost, "Eq. (6) as printed should lose the drag coefficients"
    return Finding(
        "Eq. (6)",
        r"$\int_0^L L_{ae}\,\delta p\,dx$ in $\delta W_{ae}$",
        r"$\int_0^L D_{ae}\,\delta p\,dx$ (as in Eq. 7)",
        "taken literally the lift would work twice and the drag coefficients "
        + ", ".join(f"${c}$" for c in lost) + " (all six $P_i^*$) would drop out of the element matrix; "
        "Eqs. (7)-(8) and (29)-(31) use $D_{ae}$, so Eq. (6) is a misprint")


#: The drag row of Eq. (8) as transcribed: (power of b, coefficient, shapes, DOF group).
EQ8_DRAG_ROW_PRINTED = ((1, ("L", "alpha"), "N_2 N_2^T", "h"), (0, ("D", "p"), "N_2 N_2^T", "p"),
                        (1, ("D", "alpha"), "N_2 N_2^T", "p"), (1, ("D", "alpha"), "N_2 N_1^T", "alpha"))


def eq8_finding() -> Finding:
    """Eq. (8)'s drag row as transcribed against the derived one (from Eq. 7 with Eqs. 4-5)."""
    shapes = {"h": "N_2", "p": "N_2", "alpha": "N_1"}
    powers = aero.consistent_b_powers()
    derived = tuple((powers["D", s], ("D", s), f"N_2 {shapes[s]}^T", s) for s in ("h", "p", "alpha"))

    def terms(entries):
        return " + ".join(rf"{_power_of_b(k)}{sp.latex(aero.C[c])} {n}\, q_{{{LATEX_MOTION[g]}}}"
                          for k, c, n, g in entries)
    spurious = [t for t in EQ8_DRAG_ROW_PRINTED if t not in derived]
    missing = [t for t in derived if t not in EQ8_DRAG_ROW_PRINTED]
    assert spurious and missing
    return Finding(
        "Eq. (8), drag row", f"${terms(EQ8_DRAG_ROW_PRINTED)}$; $\\delta W_{{ae}} = \\omega_0^L\\ldots$",
        f"${terms(derived)}$; $\\omega^2\\int_0^L$",
        f"note: not derived ${terms(spurious)}$, missing ${terms(missing)}$. Most likely a transcription "
        "artefact: the source text of Eq. (8) is garbled throughout ($\\int$ lost, its limits on "
        "$\\omega$ where the 2 belongs; no $\\delta q_p^T\\pi\\rho b^2$, so the drag row runs into the "
        "lift's bracket; $\\}_e^e$). The appendix, Eqs. (30), (38)-(40), has the drag row right")


def eq12_finding() -> Finding:
    """Eq. (12) as transcribed against Eq. (10) with Eqs. (9), (11), for one DOF.

    Hamilton's principle with ``dT = -dq M q''``, ``dV = dq K q``, ``dW_d = -dq C q'`` and
    ``dW_ae = omega^2 dq A q`` (Eq. 9) gives Eq. (13) ``M q'' + C q' + K q = omega^2 A q``;
    the printed integrand ``-dq M q'' - dq K q - dq A q`` gives ``M q'' + K q + A q = 0``.
    ``[A]`` is a mass (Eq. 14 adds it to ``[M]``; ``pi rho b^2 L`` is in kg), so
    ``dq A q`` is not work without ``omega^2``.
    """
    t, M, C, K, A, w = sp.symbols("t M C K A omega", positive=True)
    q = sp.Function("q")(t)
    derived = -M * q.diff(t, 2) - K * q - C * q.diff(t) + w**2 * A * q   # Eq. (10): dT - dV + dW_d + dW_ae
    printed = -M * q.diff(t, 2) - K * q - A * q
    eq13 = M * q.diff(t, 2) + C * q.diff(t) + K * q - w**2 * A * q
    assert sp.expand(-derived - eq13) == 0 and sp.expand(-printed - eq13) != 0
    length, mass, time = dimensions.length, dimensions.mass, dimensions.time
    A_dimension = (mass / length**3) * length**2 * length                # rho b^2 L: a mass
    assert dimsys_SI.get_dimensional_dependencies(A_dimension) == {mass: 1}
    work = dimsys_SI.get_dimensional_dependencies(mass * length**2 / time**2)
    assert dimsys_SI.get_dimensional_dependencies(A_dimension * length**2) != work           # dq A q
    assert dimsys_SI.get_dimensional_dependencies(A_dimension * length**2 / time**2) == work  # omega^2 dq A q
    return Finding(
        "Eq. (12)", r"$\ldots - \{\delta q\}^T[A^e_{ae}]\{q\}$ (no damping term)",
        r"$\ldots - \{\delta q\}^T[C^e]\{\dot q\} + \omega^2\{\delta q\}^T[A^e_{ae}]\{q\}$",
        "wrong sign and no $\\omega^2$: taken literally it gives $[M]\\ddot q + [K]q + [A_{ae}]q = 0$, "
        "not Eq. (13), and $\\{\\delta q\\}^T[A]\\{q\\}$ (kg m$^2$) is not work. Eqs. (9), (10) and (13) "
        "are consistent; the source text here is damaged too (unbalanced bracket), so part may be "
        "a transcription artefact")


def algorithm_findings(delta_K=sp.Rational(1, 100), K_max=4) -> list[Finding]:
    r"""Steps (1) and (6)-(7) of the direct algorithm.

    Step (1), ``K_j = K_{j-1} + (j-1) dK`` from ``K_0``, sums to
    ``K_j = K_0 + dK j (j-1)/2``: the step grows by ``dK`` each time.  Steps (6)-(7)
    take ``omega_f`` as a minimum of its own.
    """
    j, k = sp.symbols("j k", integer=True, positive=True)
    K0, dK = sp.symbols("K_0 Delta_K")
    K_j = sp.factor(sp.summation((k - 1) * dK, (k, 1, j)))
    assert sp.simplify(K_j - dK * j * (j - 1) / 2) == 0
    x = sp.Symbol("x", positive=True)
    steps = int(sp.ceiling(sp.solve(sp.Eq(delta_K * x * (x - 1) / 2, K_max), x)[0]))
    last_step = (steps - 1) * delta_K
    return [
        Finding("Algorithm, step (1)", r"$K_j = K_{j-1} + (j-1)\Delta K$",
                rf"$K_j = K_{{j-1}} + \Delta K$; as printed $K_j = K_0 + {sp.latex(K_j)}$",
                f"the step grows: with $\\Delta K = {delta_K}$ the range $[0, {K_max}]$ is crossed in "
                f"{steps} steps instead of {int(K_max / delta_K)}, the last {float(last_step):.2f} wide "
                f"({steps - 1} $\\Delta K$). flutterlab uses a given grid (uniform or geometric)"),
        Finding("Algorithm, steps (6)-(7)",
                r"$\omega_f = \min_r \min_j \omega_j^{f,(r)}$, apart from $U_f = \min_r\min_j U_j^{f,(r)}$",
                r"$\omega_f$ of the crossing that gives $U_f$ (flutterlab: FlutterResult.critical)",
                "step (4) records restabilizations too, and a branch's frequency falls with $U$: the 2-DOF "
                "model of notebook 03 ($c = 0.95$, 0.3 %) has its onset at 2.579 rad/s and its "
                "restabilization at 2.552 rad/s, and steps (6)-(7) pair the latter with the former's speed "
                "(tests/test_flutter_onset.py)"),
    ]


def eq18_finding(n=244, m=30) -> Finding:
    """Eq. (18) ``{q} = [Phi]{y}``: ``q`` has n entries, ``y`` m, so ``Phi`` is n x m."""
    Phi, y = sp.MatrixSymbol("Phi", n, m), sp.MatrixSymbol("y", m, 1)
    assert (Phi * y).shape == (n, 1) and (Phi.T * Phi).shape == (m, m)
    try:
        sp.MatrixSymbol("Phi", m, n) * y
        raise AssertionError("an m x n Phi should not multiply y")
    except sp.ShapeError:
        pass
    return Finding("Eq. (18)", r"$[\Phi]$ of size $m \times n$", r"$n \times m$ (one column per mode)",
                   f"$\\{{q\\}} = [\\Phi]\\{{y\\}}$ with {n} DOFs and {m} modes needs a {n} x {m} $\\Phi$, as "
                   "Eq. (19)'s $[\\Phi]^T[K][\\Phi] = \\mathrm{diag}(\\omega_i^2)$ does; a slip of words")


#: Printed error columns: (table, row, reference value, compared value, printed error in %, as printed).
PRINTED_ERRORS = (
    ("Table 1", "T-2", 6.372, 6.562, "3.0"), ("Table 3", "Put", 100.60, 107.30, "6.7"),
    ("Table 6", "state 1, U", 44.40, 45.87, "3.20"), ("Table 6", "state 1, omega", 2.591, 2.586, "-0.18"),
    ("Table 6", "state 2, U", 112.00, 112.96, "0.85"), ("Table 6", "state 2, omega", 4.377, 4.487, "2.45"),
    ("Table 7", "Simiu-Scanlan, U", 44.40, 42.84, "-3.64"), ("Table 7", "Simiu-Scanlan, omega", 2.591, 2.615, "0.93"),
    ("Table 7", "two modes, U", 44.40, 49.90, "11.01"), ("Table 7", "two modes, omega", 2.591, 2.578, "-0.51"),
)


def error_convention(reference, value, printed: str) -> str:
    """Which denominator reproduces a printed error at its precision: 'reference', 'own', 'both', 'neither'."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    by_reference = round(100 * (value - reference) / reference, decimals) == float(printed)
    by_own = round(100 * (value - reference) / value, decimals) == float(printed)
    return {(True, True): "both", (True, False): "reference", (False, True): "own",
            (False, False): "neither"}[by_reference, by_own]


def error_column_findings() -> list[Finding]:
    """The error columns of Tables 1, 3, 6 and 7 recomputed with both denominators."""
    verdicts = {(table, row): error_convention(reference, value, printed)
                for table, row, reference, value, printed in PRINTED_ERRORS}
    printed = {(table, row): p for table, row, _, _, p in PRINTED_ERRORS}
    values = {(table, row): (reference, value) for table, row, reference, value, _ in PRINTED_ERRORS}
    earlier = [key for key in verdicts if key[0] in ("Table 1", "Table 3")]
    assert all(verdicts[key] == "reference" for key in earlier), verdicts

    def listing(kind):
        found = [f"{row} ({printed[t, row]})" for (t, row), v in verdicts.items()
                 if v == kind and t in ("Table 6", "Table 7")]
        return ", ".join(found) or "none"

    shown = [("Table 6", "state 1, U"), ("Table 7", "Simiu-Scanlan, U")]
    as_printed = "; ".join(rf"${float(printed[key]):+.2f}\,\%$ for {values[key][1]:.2f} vs {values[key][0]:.2f}"
                           for key in shown)
    by_reference = ", ".join(rf"${100 * (x - ref) / ref:+.2f}\,\%$" for ref, x in (values[key] for key in shown))
    return [Finding(
        "Tables 6-7, error columns", as_printed,
        rf"$(x - x_{{ref}})/x_{{ref}}$, as Tables 1 and 3: {by_reference}",
        "mixed denominators: the row's own $x$ reproduces " + listing("own")
        + "; Starossek's $x_{ref}$ " + listing("reference") + "; neither " + listing("neither")
        + ". Tables 1 and 3 divide by the reference (" + ", ".join(f"{r} {printed[t, r]}" for t, r in earlier)
        + "); flutterlab's columns by the paper's value")]


def table3_findings(B=40.0, m=2.0e4, I_m=5.44e6, omega_h=0.888, omega_alpha=2.152, rho=1.25) -> list[Finding]:
    r"""Table 3's Kloppel (100.6 m/s) and van der Put (107.3 m/s) rows, quoted via Ge and Tanaka (2000).

    Van der Put's approximation as stated in :mod:`flutterlab.flutter.classical`,
    :math:`U_f = \omega_h b[1 + (\epsilon - 0.5)\sqrt{0.72\,\mu\,r/b}]`, evaluated here
    with Ge and Tanaka's frequencies; the exact flat plate (Kloppel and Thiele) is
    computed by :func:`flutterlab.flutter.classical.kloppel_thiele` and checked in the tests.
    """
    b = B / 2
    mu, r, epsilon = m / (np.pi * rho * b**2), np.sqrt(I_m / m), omega_alpha / omega_h
    put = omega_h * b * (1 + (epsilon - 0.5) * np.sqrt(0.72 * mu * r / b))
    return [Finding(
        "Table 3, Kloppel and van der Put",
        r"Kloppel (ECCS 1987) 100.6 m/s; Put (1976) 107.3 m/s",
        r"flat plate, exact (Theodorsen, k-method): 95.57 m/s; "
        rf"$\omega_h b[1 + (\epsilon - \frac12)\sqrt{{0.72\,\mu r/b}}] = {put:.1f}$ m/s",
        "note: not reproducible with the formulas as we state them (Ge and Tanaka's 0.888 and 2.152 rad/s, "
        "$\\mu = m/(\\pi\\rho b^2)$, $r = \\sqrt{I_m/m}$); not shown to be errors: both are quoted from Ge "
        "and Tanaka (2000), probably read from design charts, and the constant 0.72 is unchecked against "
        "the 1976 source")]


def paper_dof_signs(up) -> dict[str, list[int]]:
    """Signs ``s_k = sign * q_j`` of the paper's DOFs for a deck along X_e, wind +Z_e, the given ``up``.

    Taken from :func:`flutterlab.conventions.section_motion_matrix` (local axes
    as global): returns, per group, the sign of each paper DOF in
    :data:`PAPER_DOFS` order; raises if a section coordinate is not +-1 times
    the paper's DOF.
    """
    T = section_motion_matrix((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), up, where="paper's element")
    signs = {}
    for group, indices in PAPER_ORDER.items():
        signs[group] = []
        for row, dof in zip(indices, PAPER_DOFS[group]):
            value = T[row, dof - 1]
            if abs(abs(value) - 1) > 1e-12 or np.count_nonzero(T[row]) != 1:
                raise AssertionError(f"section coordinate {row} is not +-q{dof}")
            signs[group].append(int(np.sign(value)))
    return signs


def _describe_signs(signs) -> str:
    names = {"h": ["h_1", "h_2", "h_1'", "h_2'"], "p": ["p_1", "p_2", "p_1'", "p_2'"],
             "alpha": [r"\alpha_1", r"\alpha_2"]}
    parts = [f"{names[g][k]} = {'+' if s > 0 else '-'}q_{{{PAPER_DOFS[g][k]}}}"
             for g in PAPER_ORDER for k, s in enumerate(signs[g]) if k in ((0,) if g == "alpha" else (0, 2))]
    return ", ".join(f"${part}$" for part in parts) + " (likewise at node 2)"


def _dofs(numbers) -> str:
    return ", ".join(f"q_{{{n}}}" for n in numbers)


def _flipped_blocks(signs) -> str:
    """Which entries of each printed block change sign: rows x columns of opposite sign."""
    flipped = []
    for block in PRINTED_BLOCKS:
        rows, cols = np.array(signs[block.rows]), np.array(signs[block.cols])
        if (np.outer(rows, cols) > 0).all():
            continue
        if (np.outer(rows, cols) < 0).all():
            flipped.append(f"({block.equation}) entirely")
            continue
        row_dofs, col_dofs = np.array(PAPER_DOFS[block.rows]), np.array(PAPER_DOFS[block.cols])
        pieces = [f"rows ${_dofs(row_dofs[rows == r])}$, columns ${_dofs(col_dofs[cols == -r])}$"
                  for r in (1, -1) if (rows == r).any() and (cols == -r).any()]
        flipped.append(f"({block.equation}) " + " and ".join(pieces))
    return "; ".join(flipped)


def sign_findings() -> list[Finding]:
    """The appendix treats ``(q2, q6, q3, q5, q4)`` as ``(h, h', p, p', alpha)`` with all signs +."""
    found = []
    for label, up in (("$Y_e$ down", (0.0, -1.0, 0.0)), ("$Y_e$ up", (0.0, 1.0, 0.0))):
        signs = paper_dof_signs(up)
        found.append(Finding(
            f"Eqs. (32)-(40): DOF signs, {label}, wind $+Z_e$",
            r"$h = +q_2$, $h' = +q_6$, $p = +q_3$, $p' = +q_5$, $\alpha = +q_4$ (Eqs. 4-5 used directly on $q$)",
            _describe_signs(signs) + " (conventions.section_motion_matrix)",
            "sign reversed in " + _flipped_blocks(signs)))
    return found


def text_findings() -> list[Finding]:
    """Slips in the prose of section 2.2, checked against the paper's own use of the DOFs."""
    return [Finding(
        "Sec. 2.2, DOF list",
        r"$q_4, q_{10}$ 'flexural displacements along the $Z_e$-axis'; $q_5, q_{11}$ 'flexural rotations "
        r"around the $X_e$-axis'",
        r"$q_4, q_{10}$ torsional rotations about $X_e$ (they are $q_\alpha$ in Eq. 4b); $q_5, q_{11}$ "
        r"rotations about $Y_e$ (the slopes of $p$ in Eq. 5b)",
        "note: labels only; the equations use the DOFs consistently")]


#: Circular frequency factors of a uniform cantilever: bending (beta_1 L)^2, torsion pi/2.
CANTILEVER_BENDING_1 = 1.8751040687119611**2
CANTILEVER_TORSION_1 = np.pi / 2


def example_findings() -> list[Finding]:
    """Slips in the data of the examples (sections 4.1.1 and 4.1.2), shown by closed forms.

    The cantilever (L = 200 m, m = 2e4 kg/m): first lateral bending
    ``(beta_1 L)^2 sqrt(EI / (m L^4))`` and first torsion ``(pi/2) sqrt(GJ / (I_m L^2))``
    against Table 1; the three-span bridge's main span (385 m) twisting between the
    pylons, ``(pi / L) sqrt(GJ / I_m)``, against Table 5's T-S-1.
    """
    span, mass, GJ = 200.0, 2.0e4, 4.1e11

    def lateral(EI):
        return CANTILEVER_BENDING_1 * np.sqrt(EI / (mass * span**4))

    def torsion(I_m):
        return CANTILEVER_TORSION_1 * np.sqrt(GJ / (I_m * span**2))

    main_span, GJ_deck = 385.0, 22950e6
    return [
        Finding("Sec. 4.1.1, lateral bending stiffness",
                r"$EI_y = 1.8\times10^7$ MPa m$^4$",
                rf"$1.8\times10^8$ MPa m$^4$: $\omega_{{L1}} = {lateral(1.8e14):.3f}$ rad/s (Table 1: 8.314 / 8.390)",
                rf"as printed $\omega_{{L1}} = {lateral(1.8e13):.2f}$ rad/s, which contradicts Table 1; "
                "the model files use ten times the printed value"),
        Finding("Sec. 4.1.1, mass moment of inertia",
                r"$I_m = 5.44\times10^5$ kg m$^2$/m",
                rf"$5.44\times10^6$ kg m$^2$/m: $\omega_{{T1}} = {torsion(5.44e6):.3f}$ rad/s (Table 1: 2.152 / 2.160)",
                rf"as printed $\omega_{{T1}} = {torsion(5.44e5):.2f}$ rad/s. The frequencies fix only $GJ/I_m$; "
                "the flutter speeds of Tables 2 and 3 fix $I_m$ (with $GJ/10$ instead they would halve), "
                "see the notebook of the cantilever"),
        Finding("Table 4, masses",
                r"$m$ = 0.0064 kg/m, $I_m$ = 0.2000 kg m$^2$/m (deck)",
                rf"MN s$^2$/m$^2$ and MN s$^2$: 6400 kg/m and $2\times10^5$ kg m$^2$/m; then "
                rf"$(\pi/L)\sqrt{{GJ/I_m}} = {np.pi / main_span * np.sqrt(GJ_deck / 2.0e5):.4f}$ rad/s, "
                "Starossek's T-S-1 (2.764)",
                "units misprinted; read as derived (the tower's likewise), which reproduces the torsional "
                "frequencies of Table 5 exactly"),
    ]


def findings() -> list[Finding]:
    """Every comparison, in the order of the paper."""
    return (eq2_findings() + [eq6_finding(), eq7_finding(), eq8_finding()] + text_findings()
            + [eq12_finding()] + algorithm_findings() + [eq18_finding()]
            + [compare_integral(*entry) for entry in PRINTED_INTEGRALS]
            + [compare_block(block) for block in PRINTED_BLOCKS] + sign_findings() + example_findings()
            + table3_findings() + error_column_findings())


def errata_table() -> str:
    """Markdown table: item, as printed, derived, consequence."""
    lines = ["| Where | As printed | Derived | Consequence |", "| --- | --- | --- | --- |"]
    for f in findings():
        consequence = {"agrees": f.consequence, "note": "*note:*" + f.consequence[len("note:"):],
                       "differs": f"**differs:** {f.consequence}"}[f.status]
        cells = [f.item, f.printed, f.derived, consequence]
        lines.append("| " + " | ".join(cell.replace("|", r"\|") for cell in cells) + " |")
    return "\n".join(lines) + "\n"
