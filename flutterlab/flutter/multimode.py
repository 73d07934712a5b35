r"""Multi-mode flutter analysis: the modal equations (19)-(21).

With ``q = Phi y`` (Eq. 18) over the selected modes, projecting Eq. (13) gives

.. math::  \mathcal{M} \ddot y + \mathcal{C} \dot y + (\mathcal{K} - \omega^2 \hat A_{ae}(K)) y = 0,

with the generalized mass ``M_r = phi_r^T M phi_r`` (diagonal; 1 only for
mass-normalized shapes), ``C = diag(2 xi_r omega_r M_r)``,
``K = diag(omega_r^2 M_r)`` and the generalized aerodynamic matrix
``hat A_ae(K) = rho sum_i FD_i(K) Phi^T A_i Phi``: its 18 projections are
computed once (``Modes.aero_terms``) and only re-weighted per K.  For
``M_r = 1`` this is the paper's Eq. (19); the eigenproblem (20)-(21) is solved in
its companion form (:mod:`.eigen`).
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisInputError, ModeSelectionError
from .eigen import OVERDAMPED_RATIO
from .. import _validate
from . import inputs
from .analysis import run
from .grid import coarse_grid, default_range
from . import plausibility
from .result import FlutterResult, modal_damping_table


class ModalProblem:
    """``M + A_ae(K)``, ``C`` and ``K_s`` of the modal equations, vectorized over K."""

    def __init__(self, omega, generalized_mass, xi, terms, B_ref, rho):
        omega = np.asarray(omega, dtype=float)
        mass = np.asarray(generalized_mass, dtype=float)
        self.B_ref, self.rho, self.terms = float(B_ref), rho, list(terms)
        self.omega, self.generalized_mass, self.xi = omega, mass, np.asarray(xi, dtype=float)
        self.mass = np.diag(mass)
        self.damping = np.diag(2 * xi * omega * mass)
        self.stiffness = np.diag(omega**2 * mass)
        # modes damped beyond OVERDAMPED_RATIO stay in the equations but are not followed:
        # their roots approach the real axis and cannot flutter
        self.n_branches = max(int(np.count_nonzero(xi < OVERDAMPED_RATIO)), 1)
        m = len(omega)
        # every deck's 18 projected bases side by side: one matrix product per K block
        self._bases = np.concatenate([np.asarray(t.basis).reshape(18, m * m) for t in self.terms])
        self.chunk = 256

    def weights(self, K):
        return np.concatenate([t.weights(K, self.B_ref) for t in self.terms], axis=-1)

    def mass_stack(self, K):
        K = np.asarray(K, dtype=float)
        m = self.mass.shape[0]
        aero = (self.rho * self.weights(K)) @ self._bases
        return self.mass + aero.reshape(len(K), m, m)


def _select(modes, use):
    """``modes.select(use)``: the selection is checked there (:meth:`Modes.select`)."""
    if use is None:
        return modes
    selected = modes.select(use)
    if len(selected.omega) == 0:
        raise ModeSelectionError(f"the mode selection {_validate.show(use)} selects no mode")
    return selected


def _participation(modes, vector, numbers):
    import pandas as pd

    mass = np.asarray(modes.generalized_mass, dtype=float)
    y = np.asarray(vector)
    amplitude = np.abs(y)
    weighted = np.sqrt(mass) * amplitude
    reference = y[np.argmax(weighted)]
    return pd.DataFrame({
        "mode": numbers,  # the modes' numbers in the file, from 1 (a selection keeps them)
        "label": list(modes.labels),
        "omega": np.asarray(modes.omega, dtype=float),
        "amplitude": amplitude / amplitude.max(),
        "mass_weighted": weighted / weighted.max(),
        "phase_deg": np.degrees(np.angle(y / reference)),
    })


def _branch_names(modes):
    labels = list(modes.labels)
    mass = np.sqrt(np.asarray(modes.generalized_mass, dtype=float))

    def names_of(tracked):
        # the structural mode that dominates each branch at the lowest wind speed
        dominant = np.argmax(mass[:, None] * np.abs(tracked.vectors[-1]), axis=0)
        return [labels[r] for r in dominant]

    return names_of


#: What :func:`multimode` uses when neither the caller nor the modes give a value.
DEFAULT_RHO, DEFAULT_DAMPING = 1.25, 0.0


def analysis_context(modes, rho=None, damping=None) -> dict:
    """The air density and damping ratio to use, and where each came from.

    Precedence: the caller's value; else the one the modes' source gives
    (``Modes.rho``, ``Modes.damping_ratio``: "rho" and "damping_ratio" of a modes or
    section JSON file); else :data:`DEFAULT_RHO` / :data:`DEFAULT_DAMPING`.  A caller's
    value that differs from the file's is used, and the record keeps the file's value
    (``rho_file``, ``damping_file``) so that the result says so.
    """
    where = (getattr(modes, "metadata", None) or {}).get("file", "the modes")
    context = {}
    for name, given, from_modes, default in (("rho", rho, getattr(modes, "rho", None), DEFAULT_RHO),
                                             ("damping", damping, getattr(modes, "damping_ratio", None),
                                              DEFAULT_DAMPING)):
        if given is not None:
            value, source = given, "caller"
            if from_modes is not None and not _same(given, from_modes):
                context[f"{name}_file"] = from_modes
                source = f"caller (overrides {from_modes!r} of {where})"
        elif from_modes is not None:
            value, source = from_modes, str(where)
        else:
            value, source = default, "default"
        context[name], context[f"{name}_source"] = value, source
    return context


def _same(a, b) -> bool:
    try:
        return bool(np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))
    except (TypeError, ValueError):  # not numbers: the checks of `inputs` say what is wrong
        return False


def _checked(check, context, name, *args):
    """``check(value, *args)``; a bad value that came from a file names the file."""
    try:
        return check(context[name], *args)
    except AnalysisInputError as error:
        source = context[f"{name}_source"]
        if source in ("caller", "default") or source.startswith("caller"):
            raise
        raise AnalysisInputError(f"{source}: {error}") from None


def multimode(modes, use=None, rho=None, damping=None, K=None, aero="consistent") -> FlutterResult:
    """Multi-mode flutter analysis (Eqs. 19-21) over the modes ``use`` (indices or labels).

    ``rho`` (kg/m^3) and ``damping`` (one modal damping ratio for all selected modes or
    one per mode; a ratio above 0.2 is refused as a likely percentage, write a real one as
    ``"50%"``): ``None`` takes the value the modes carry (``modes.rho``,
    ``modes.damping_ratio``, read from "rho" and "damping_ratio" of a modes or section
    file), else 1.25 kg/m^3 and 0.  A value given here always wins; ``result.inputs``
    records the values used, their source, and the file's value where the caller's
    differs (:func:`analysis_context`).
    ``K`` the reduced-frequency grid (of ``modes.B_ref``), by default the derivatives'
    measured range, swept coarsely and refined near zero damping (:mod:`.grid`).
    """
    modes = inputs.modes_object(modes, "multimode")
    context = analysis_context(modes, rho, damping)
    rho = _checked(inputs.air_density, context, "rho")
    aero = inputs.aero_kind(aero)
    every = list(modes.labels)
    modes = _select(modes, use)
    numbers = np.array([every.index(label) + 1 for label in modes.labels])
    plausibility.check_modes(modes, rho, "multimode")
    omega = np.asarray(modes.omega, dtype=float)
    xi = _checked(inputs.damping_ratios, context, "damping", len(omega))
    terms = inputs.aero_terms_present(modes.aero_terms(aero), "the modes' structure")
    B_ref = float(modes.B_ref)
    if K is None:
        grid, refine_grid = coarse_grid(*default_range(inputs.deck_ranges(terms, B_ref))), True
    else:
        grid, refine_grid = inputs.reduced_frequencies(K), False
    inputs.within_measured_range(terms, grid, B_ref)
    problem = ModalProblem(omega, modes.generalized_mass, xi, terms, B_ref, rho)
    problem.labels = list(modes.labels)
    out = run(problem, grid, refine_grid, _branch_names(modes))
    critical = out["critical"]
    participation = _participation(modes, critical.vector, numbers) if critical is not None else _participation_empty()
    return FlutterResult(out["branches"], out["onsets"], critical, participation,
                         out["K_searched"], out["message"], method="multimode", aero=aero, problem=problem,
                         inputs={**context, "rho": rho, "damping": context["damping"]}, searched=out["searched"],
                         modal_damping=modal_damping_table(modes.labels, omega, xi, numbers))


def _participation_empty():
    import pandas as pd

    return pd.DataFrame(columns=["mode", "label", "omega", "amplitude", "mass_weighted", "phase_deg"])
