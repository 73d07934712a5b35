r"""Exact first-order sensitivities of the flutter onset (book chapter "sensitivity").

``flutterlab.sensitivity`` re-exports this module's public names and is callable as :func:`sensitivity`.

At the critical onset the branch eigenvalue :math:`\lambda(K, p) = \sigma + i\omega` of

.. math::  T(\lambda; K, p)\,x = [\lambda^2 (M + A_{ae}(K)) + \lambda C + K_s]\,x = 0

(the paper's Eq. 14) has :math:`\sigma(K_f, p) = 0`.  With the right and left eigenvectors
``x`` and ``y`` (:math:`y^H T = 0`) of a simple eigenvalue,

.. math::  \frac{\partial\lambda}{\partial p} = -\frac{y^H (\partial T/\partial p)\, x}{y^H (\partial T/\partial\lambda)\, x},
   \qquad \frac{\partial T}{\partial\lambda} = 2\lambda (M + A_{ae}) + C,

and the same with :math:`\partial T/\partial K = \lambda^2\,\partial A_{ae}/\partial K` (through
the derivatives' interpolant's slope).  The onset moves along :math:`\sigma = 0`:

.. math::  \frac{dK_f}{dp} = -\frac{\partial\sigma/\partial p}{\partial\sigma/\partial K},\quad
   \frac{d\omega_f}{dp} = \frac{\partial\omega}{\partial p} + \frac{\partial\omega}{\partial K}\frac{dK_f}{dp},\quad
   \frac{dU_f}{dp} = U_f\Big(\frac{1}{\omega_f}\frac{d\omega_f}{dp} - \frac{1}{K_f}\frac{dK_f}{dp}\Big)
   \;[+\,U_f/B \text{ for } p = B].

Because :math:`A_{ae} = \rho\sum_i FD_i(K_d) A_i` is linear in everything the derivatives
carry, every :math:`y^H (\partial T/\partial p) x` is a combination of the 18 numbers
:math:`a_i = y^H A_i x` per deck: one left eigenvector gives all parameters at once.

Parameters (rows of :func:`sensitivity`'s table):

* ``scale``: a factor :math:`s_i` on each derivative curve, :math:`FD_i \to s_i FD_i`, at 1;
* ``point``: each measured value :math:`v_{ij}` (the interpolant is linear in its data, with
  weights :meth:`FlutterDerivatives.point_weights`);
* ``omega``, ``mass``, ``damping``: each mode's frequency, generalized mass and damping ratio
  (multi-mode analyses; the modal bases held fixed);
* ``rho``: the air density; ``B``: the deck width(s) scaled together (each basis :math:`A_i`
  grows as :math:`B^{n_i}`, ``n_i`` = 2, 3 or 4 for its force and motion, and :math:`U = B\omega/K`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.sparse as sp

from .._generated import section_aero_basis
from ..conventions import DERIVATIVE_NAMES
from ..errors import AnalysisInputError
from .eigen import left_null_vector as left_eigenvector  # the one implementation, under its old name
from .eigen import newton_eigenpair

__all__ = ["sensitivity", "plot_sensitivity", "left_eigenvector", "onset_gradients", "width_exponents",
           "PARAMETER_KINDS", "EIGHT_DERIVATIVES", "NEGLECTED_BY_EIGHT", "leading", "first_order_drop",
           "dropping"]

PARAMETER_KINDS = ("scale", "point", "omega", "mass", "damping", "rho", "B")
#: The derivatives of the classical 8-derivative (vertical-torsional) analysis.
EIGHT_DERIVATIVES = ("H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4")
#: The ten an 8-derivative analysis neglects.
NEGLECTED_BY_EIGHT = tuple(n for n in DERIVATIVE_NAMES if n not in EIGHT_DERIVATIVES)


def width_exponents() -> np.ndarray:
    """``n_i`` (18,) with ``A_i(B) ~ B**n_i``: 2 for a force per unit length from h or p, one more
    for the moment (a lever B) and one more for the rotation alpha (measured as B alpha in Eq. 1).
    Read off the generated section basis, not assumed."""
    one, two = np.asarray(section_aero_basis(1.0)), np.asarray(section_aero_basis(2.0))
    ratio = np.array([np.abs(two[i]).sum() / np.abs(one[i]).sum() for i in range(len(DERIVATIVE_NAMES))])
    return np.rint(np.log2(ratio)).astype(int)


# ----------------------------------------------------------------------------- eigenvectors

def _matrix_T(problem, K, lam):
    """``T(lambda) = lambda^2 (M + A_ae(K)) + lambda C + K_s`` assembled from the problem."""
    mass = problem.mass_stack(np.array([K]))[0]
    if sp.issparse(mass):
        return (lam * lam) * mass + lam * sp.csc_matrix(problem.damping) + sp.csc_matrix(problem.stiffness)
    return (lam * lam) * mass + lam * np.asarray(problem.damping) + np.asarray(problem.stiffness)


def _critical_pair(result):
    """``(lambda, x)`` at the critical K, polished by Newton on the eigenpair (one solve per step)."""
    critical, problem = result.critical, result.problem
    matrices = (problem.mass_stack(np.array([critical.K]))[0], problem.damping, problem.stiffness)
    guess = 1j * critical.omega
    if any(sp.issparse(m) for m in matrices):  # the refinement's eigenpair, converged to sigma ~ 0 already
        return guess, np.asarray(critical.vector, dtype=complex)
    pair = newton_eigenpair(*matrices, guess, critical.vector)
    if pair is None:
        return guess, np.asarray(critical.vector, dtype=complex)
    return pair


# ----------------------------------------------------------------------------- the onset

def onset_gradients(dlam_dp, dlam_dK, U, omega, K, explicit_dU=0.0):
    """``(dK_f, domega_f, dU_f)`` per parameter from the eigenvalue's partial derivatives at fixed K."""
    dlam_dp = np.asarray(dlam_dp, dtype=complex)
    dK = -dlam_dp.real / dlam_dK.real
    domega = dlam_dp.imag + dlam_dK.imag * dK
    dU = U * (domega / omega - dK / K) + explicit_dU
    return dK, domega, dU


def _basis_products(term, x, y) -> np.ndarray:
    """``a_i = y^H A_i x`` (18,) for one deck's bases (dense (18, n, n) or 18 sparse)."""
    basis = term.basis
    if isinstance(basis, np.ndarray):
        return np.einsum("i,kij,j->k", y.conj(), basis, x)
    return np.array([y.conj() @ (b @ x) for b in basis])


@dataclass(frozen=True)
class _Row:
    """One parameter of the table: what it is, its value p and ``y^H (dT/dp) x``."""

    kind: str
    name: str
    parameter: str
    value: float
    dT: complex
    deck: int = -1
    Ured: float = np.nan


def _deck_label(d, n_decks):
    return "" if n_decks == 1 else f"deck {d}: "


def _derivative_rows(problem, K, lam, a, kinds):
    """Rows (:class:`_Row`) for the derivatives of every deck, and y^H dT/dK x."""
    rows, dT_dK = [], 0.0
    rho, n_decks = problem.rho, len(problem.terms)
    for d, (term, a_d) in enumerate(zip(problem.terms, a)):
        ratio = term.B / problem.B_ref
        K_d = K * ratio
        values = term.derivatives.evaluate(np.array([K_d]))[0]
        slopes = term.derivatives.derivative_K(np.array([K_d]))[0]
        dT_dK += lam * lam * rho * np.sum(slopes * ratio * a_d)
        prefix = _deck_label(d, n_decks)
        for i, name in enumerate(DERIVATIVE_NAMES):
            if "scale" in kinds:
                rows.append(_Row("scale", name, f"{prefix}{name}", 1.0, lam * lam * rho * values[i] * a_d[i], d))
            if "point" in kinds and not term.derivatives.is_analytic:
                K_pts, v_pts = term.derivatives.measured(name)
                weights = term.derivatives.point_weights(name, np.array([K_d]))[0]
                for j, (Kp, v, w) in enumerate(zip(K_pts, v_pts, weights)):
                    ured = 2 * np.pi / Kp
                    rows.append(_Row("point", name, f"{prefix}{name} at Ured {ured:.4g}", v,
                                     lam * lam * rho * w * a_d[i], d, ured))
    return rows, dT_dK


def _modal_rows(problem, lam, x, y, kinds):
    rows = []
    if not hasattr(problem, "xi"):
        return rows
    labels = getattr(problem, "labels", None) or [str(r) for r in range(len(problem.omega))]
    yx = y.conj() * x
    for r, (w, m, xi) in enumerate(zip(problem.omega, problem.generalized_mass, problem.xi)):
        if "omega" in kinds:  # K_rr = w^2 m, C_rr = 2 xi w m
            rows.append(_Row("omega", labels[r], f"omega {labels[r]}", w, yx[r] * (2 * w * m + lam * 2 * xi * m)))
        if "mass" in kinds:
            rows.append(_Row("mass", labels[r], f"mass {labels[r]}", m, yx[r] * (lam * lam + lam * 2 * xi * w + w * w)))
        if "damping" in kinds:
            rows.append(_Row("damping", labels[r], f"damping {labels[r]}", xi, yx[r] * lam * 2 * w * m))
    return rows


def sensitivity(result, kinds=PARAMETER_KINDS) -> pd.DataFrame:
    """The derivatives of the critical onset with respect to every parameter of ``kinds``.

    ``result`` is a :class:`~flutterlab.flutter.FlutterResult` of :func:`multimode` or
    :func:`direct` with a critical state.  One row per parameter: ``kind``, ``name``
    (derivative or mode label), ``parameter`` (a readable label), ``deck``, ``Ured`` (of a
    measured point), ``value`` p, ``dU_dp``, ``domega_dp``, ``dK_dp`` and the elasticity
    ``(p / U_f) dU_f/dp`` (the percent change of U_f per percent change of p).  Rows of kind
    omega, mass and damping exist for multi-mode results only; points for measured sets.  The table's
    ``attrs`` hold ``U``, ``omega``, ``K`` and ``residual`` (``|y^H T| / |T|`` of the left vector).
    """
    if not hasattr(result, "critical") or not hasattr(result, "problem"):
        raise AnalysisInputError(f"sensitivity: give the FlutterResult of multimode or direct, got "
                                 f"{type(result).__name__}")
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    unknown = sorted(set(kinds) - set(PARAMETER_KINDS))
    if unknown:
        raise AnalysisInputError(f"sensitivity: unknown parameter kinds {unknown}; use some of {PARAMETER_KINDS}")
    critical, problem = result.critical, getattr(result, "problem", None)
    if critical is None:
        raise AnalysisInputError(f"sensitivity: no critical state to differentiate ({result.message})")
    if problem is None:
        raise AnalysisInputError("sensitivity: this result carries no problem (made by an older flutterlab?)")
    K, U = critical.K, critical.U
    lam, x = _critical_pair(result)
    omega = lam.imag
    T = _matrix_T(problem, K, lam)
    y = left_eigenvector(T, x)
    residual = float(np.linalg.norm(T.conj().T @ y) / max(abs(T).max(), np.finfo(float).tiny))
    mass = problem.mass_stack(np.array([K]))[0]
    dT_dlam = 2 * lam * (mass @ x) + problem.damping @ x
    denominator = y.conj() @ dT_dlam
    a = [_basis_products(term, x, y) for term in problem.terms]

    rows, dT_dK = _derivative_rows(problem, K, lam, a, kinds)
    rows += _modal_rows(problem, lam, x, y, kinds)
    # sum_i FD_i a_i and sum_i n_i FD_i a_i over the decks: A_ae = rho (...), A_i ~ B^n_i
    values = [t.derivatives.evaluate(np.array([K * t.B / problem.B_ref]))[0] for t in problem.terms]
    plain = sum(np.sum(v * a_d) for v, a_d in zip(values, a))
    weighted = sum(np.sum(width_exponents() * v * a_d) for v, a_d in zip(values, a))
    if "rho" in kinds:
        rows.append(_Row("rho", "rho", "air density", problem.rho, lam * lam * plain))
    explicit = np.zeros(len(rows) + ("B" in kinds))
    if "B" in kinds:  # every width scaled with B_ref; U = B omega / K adds U / B
        rows.append(_Row("B", "B", "deck width B", problem.B_ref, lam * lam * problem.rho * weighted / problem.B_ref))
        explicit[-1] = U / problem.B_ref

    column = lambda name: [getattr(row, name) for row in rows]  # noqa: E731
    dlam_dp = -np.asarray(column("dT"), dtype=complex) / denominator
    dlam_dK = -dT_dK / denominator
    dK, domega, dU = onset_gradients(dlam_dp, dlam_dK, U, omega, K, explicit)
    value = np.asarray(column("value"), dtype=float)
    table = pd.DataFrame({
        "kind": column("kind"), "name": column("name"), "parameter": column("parameter"), "deck": column("deck"),
        "Ured": column("Ured"), "value": value,
        "dU_dp": dU, "domega_dp": domega, "dK_dp": dK, "elasticity": value / U * dU,
    })
    table.attrs.update(U=U, omega=omega, K=K, residual=residual, method=result.method,
                       dsigma_dK=float(dlam_dK.real))
    return table


# ----------------------------------------------------------------------------- the tornado plot

def plot_sensitivity(table, kind="scale", top=18, column="elasticity", ax=None, title=None):
    """A tornado plot: the ``top`` largest ``|column|`` of ``kind`` rows, largest on top.

    Bars right of zero raise the flutter speed as the parameter grows.  Returns the Figure.
    """
    rows = table[table["kind"] == kind] if kind is not None else table
    if rows.empty:
        raise AnalysisInputError(f"plot_sensitivity: the table has no rows of kind {kind!r}")
    rows = rows.reindex(rows[column].abs().sort_values(ascending=False).index).head(top)[::-1]
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7.0, 0.5 + 0.28 * len(rows)), layout="constrained")
        ax = fig.subplots()
    else:
        fig = ax.figure
    colours = np.where(rows[column] >= 0, "#3b75af", "#c44e52")
    ax.barh(np.arange(len(rows)), rows[column], color=colours)
    ax.set_yticks(np.arange(len(rows)), rows["parameter"])
    ax.axvline(0.0, color="0.2", lw=0.8)
    what = {"elasticity": "elasticity  (p / U_f) dU_f/dp", "dU_dp": "dU_f/dp"}.get(column, column)
    ax.set_xlabel(what)
    U = table.attrs.get("U")
    ax.set_title(title or (f"{kind}: U_f = {U:.4g} m/s" if U else str(kind)))
    ax.grid(axis="x", color="0.9")
    ax.set_axisbelow(True)
    return fig


# ----------------------------------------------------------------------------- reading a table

def leading(table, kind="scale", top=4, column="elasticity") -> pd.Series:
    """The ``top`` rows of ``kind`` with the largest ``|column|``, largest first, by name (a Series)."""
    rows = table[table["kind"] == kind].set_index("name" if kind == "scale" else "parameter")[column]
    return rows.reindex(rows.abs().sort_values(ascending=False).index).head(top)


def first_order_drop(table, names=NEGLECTED_BY_EIGHT) -> pd.Series:
    r"""First-order change of :math:`U_f` (m/s) when each derivative of ``names`` alone is dropped:
    its scale factor goes from 1 to 0, :math:`\Delta U_f \approx -\partial U_f/\partial s_i`."""
    scale = table[table["kind"] == "scale"].set_index("name")["dU_dp"]
    return -scale.reindex(list(names))


def dropping(analysis, derivatives, table, names=NEGLECTED_BY_EIGHT) -> dict:
    r"""The exact and the first-order effect on the onset of dropping the derivatives ``names``.

    ``analysis`` re-runs the analysis of ``table`` with other derivatives (a
    :class:`flutterlab.uncertainty.FlutterAnalysis`); it is re-run with ``names`` set to zero.  The
    prediction is :math:`\Delta U_f \approx -\sum_{i} \partial U_f/\partial s_i` (the scale rows of
    ``table``).  Returns ``U``, ``U_dropped`` (NaN when it no longer flutters in the range searched),
    ``change``, ``first_order`` (m/s), ``change_percent`` and the re-run's ``message``.
    """
    rerun = analysis(derivatives.scaled({name: 0.0 for name in names}))
    U = float(table.attrs["U"])
    dropped = np.nan if rerun.critical is None else float(rerun.critical.U)
    return {"U": U, "U_dropped": dropped, "change": dropped - U,
            "first_order": float(first_order_drop(table, names).sum()),
            "change_percent": 100 * (dropped / U - 1), "message": rerun.message}
