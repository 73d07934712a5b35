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

One way through: the arguments are checked and prepared once (:func:`.inputs.modal_run`, a
:class:`.inputs.ModalRun`), the problem built from it (:meth:`ModalProblem.of`), solved
(:func:`.analysis.run`) and reported (:mod:`.result`).
"""

from __future__ import annotations

import numpy as np

from . import inputs
from .analysis import run
from .eigen import OVERDAMPED_RATIO
from .inputs import DEFAULT_DAMPING, DEFAULT_RHO, ModalRun, analysis_context  # noqa: F401 (re-exports)
from .result import FlutterResult, modal_branch_names, modal_damping_table, modal_participation, reported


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

    @classmethod
    def of(cls, prepared: ModalRun) -> "ModalProblem":
        """The problem of a prepared run, with its modes' labels."""
        problem = cls(prepared.omega, prepared.modes.generalized_mass, prepared.xi, prepared.terms, prepared.B_ref,
                      prepared.rho)
        problem.labels = list(prepared.modes.labels)
        return problem

    def weights(self, K):
        return np.concatenate([t.weights(K, self.B_ref) for t in self.terms], axis=-1)

    def mass_stack(self, K):
        K = np.asarray(K, dtype=float)
        m = self.mass.shape[0]
        aero = (self.rho * self.weights(K)) @ self._bases
        return self.mass + aero.reshape(len(K), m, m)


def multimode(modes, use=None, rho=None, damping=None, K=None, aero="consistent") -> FlutterResult:
    """Multi-mode flutter analysis (Eqs. 19-21) over the modes ``use`` (indices or labels).

    ``rho`` (kg/m^3) and ``damping`` (one modal damping ratio for all selected modes or
    one per mode; a ratio above 0.2 is refused as a likely percentage, write a real one as
    ``"50%"``): ``None`` takes the value the modes carry (``modes.rho``,
    ``modes.damping_ratio``, read from "rho" and "damping_ratio" of a modes or section
    file), else 1.25 kg/m^3 and 0.  A value given here always wins; ``result.inputs``
    records the values used, their source, and the file's value where the caller's
    differs (:func:`.inputs.analysis_context`).
    ``K`` the reduced-frequency grid (of ``modes.B_ref``), by default the derivatives'
    measured range, swept coarsely and refined near zero damping (:mod:`.grid`).
    """
    prepared = inputs.modal_run(modes, use, rho, damping, K, aero)
    problem = ModalProblem.of(prepared)
    out = run(problem, prepared.grid, prepared.refine_grid, modal_branch_names(prepared.modes))
    critical = out.critical
    participation = modal_participation(prepared.modes, None if critical is None else critical.vector,
                                        prepared.numbers)
    return reported(out, participation, "multimode", prepared.aero, problem,
                    modal_damping_table(prepared.modes.labels, prepared.omega, prepared.xi, prepared.numbers),
                    inputs=prepared.record)
