r"""Mean-wind static response with aerostatic stiffness, and the linear divergence speed.

The mean load per unit length is ``q (B c_L, B c_D, B^2 c_M)`` in Eq. (1)'s axes (``q = rho U^2 / 2``;
:func:`flutterlab.conventions.static_coefficients_eq1`), and its change with the rotation alpha, from
the slopes, is the aerostatic stiffness ``q (B c_L', B c_D', B^2 c_M')`` on alpha (the ``K -> 0`` limit of
the quasi-steady H3, P3, A3 terms).  On modes, both are integrated along the deck with the rule of the
modes' aerodynamic bases, and the modal static response is

.. math:: y_0 = [K_s - q K_{st}]^{-1} q F_0 .

It exists below the divergence speed, where ``det(K_s - q K_st) = 0``: for a section
``U_d = sqrt(2 k_alpha / (rho B^2 c_M'))``.

**On a finite-element model** (:class:`flutterlab.fem.Model`) the same two terms are assembled over its deck
elements, consistently with their aerodynamic matrices: in the section coordinates
``s = [h1, h1', p1, p1', alpha1, h2, h2', p2, p2', alpha2]`` of an element, the aerostatic stiffness is
``sum_i A_{r_i c_i} Phi_i / phi_i`` over the nine displacement derivatives ``i`` (H3, H4, H6, P3, P4, P6,
A3, A4, A6: force r_i on motion c_i), with ``Phi_i`` the element's consistent aerodynamic basis of
Eqs. (6)-(9) (:func:`flutterlab._generated.consistent_aero_basis`: the integral of the shape functions
of the force and the motion, Eqs. (4)-(5)) and ``phi_i`` the same entry of the strip
(:func:`flutterlab._generated.section_aero_basis`); the mean load is the same integral against a unit
rotation (the torsion shape functions sum to one): ``int N_r^T w_r ds``, i.e. ``w L / 2`` and
``+/- w L^2 / 12`` on the Hermite DOFs and ``w L / 2`` on the rotations.  Both go to global DOFs by
``T^T (.) T`` (``T`` of :func:`flutterlab.conventions.section_motion_matrix`), are summed, and reduced
by the model's constraints: ``(K - q K_st) u = q F_0`` on the reduced DOFs, and the divergence speed
is the largest positive eigenvalue ``mu`` of ``K^{-1} K_st`` (``q_d = 1 / mu``).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

import pandas as pd
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import _generated as gen
from ..conventions import DERIVATIVE_NAMES
from ..errors import AnalysisInputError
from ..fem import Model, assemble
from ..modes.quadrature import station_gram, strip_integral
from .result import station_coordinates

#: The displacement derivatives and the (force, motion) entry each weights in Eq. (1): rows L, D, M,
#: columns h, p, alpha.
_DISPLACEMENT_TERMS = {"H4": (0, 0), "H6": (0, 1), "H3": (0, 2), "P6": (1, 0), "P4": (1, 1), "P3": (1, 2),
                       "A4": (2, 0), "A6": (2, 1), "A3": (2, 2)}
#: Above this many reduced DOFs the divergence eigenvalue is found by shift-invert Arnoldi, not densely.
_DENSE_DIVERGENCE = 1500


def _rule(modes) -> str:
    return (getattr(modes, "metadata", None) or {}).get("integration", "trapezoid")


def deck_arrays(modes):
    """``(phi (3, n, m) in (h, p, alpha) order, W (n, n) sparse gram, rule)`` of the modes' deck."""
    deck = modes.deck_shapes
    rule = _rule(modes)
    phi = np.stack([deck.h, deck.p, deck.alpha]).astype(float)
    return phi, station_gram(deck.s, deck.deck, rule), rule


def static_matrices(modes, coefficients):
    """``(F0 (m,), K_st (m, m))`` per unit ``q``: modal mean load and aerostatic stiffness."""
    phi, W, rule = deck_arrays(modes)
    load = coefficients.mean_load(np.sqrt(2.0), 1.0)  # q = 1
    stiffness = coefficients.aerostatic_stiffness(np.sqrt(2.0), 1.0)
    lengths = np.asarray(W @ np.ones(phi.shape[1])).ravel()  # int N_a ds per station
    F0 = np.einsum("jnm,j,n->m", phi, load, lengths)
    K_st = strip_integral(stiffness[None], modes.deck_shapes, rule)[0].real
    return F0, K_st


def fe_static_matrices(model, coefficients, asm=None):
    """``(F0 (n,), K_st (n, n) sparse)`` per unit ``q`` on a finite-element model's reduced DOFs: the mean
    load and the aerostatic stiffness of every deck element (module docstring); ``asm`` the model's
    assembly if the caller has it."""
    asm = assemble(model) if asm is None else asm
    decks, members = asm._deck_beams()
    if not decks:
        raise AnalysisInputError("mean wind: the model has no deck elements (add beams with deck=Deck(...))")
    A = coefficients.aerostatic_stiffness(np.sqrt(2.0), 1.0)  # per unit q: rows L, D, M; columns h, p, alpha
    w = coefficients.mean_load(np.sqrt(2.0), 1.0)
    index = [DERIVATIVE_NAMES.index(name) for name in _DISPLACEMENT_TERMS]
    rc = list(_DISPLACEMENT_TERMS.values())
    unit_rotation = np.zeros(10)
    unit_rotation[[4, 9]] = 1.0
    rows, cols, values, load = [], [], [], np.zeros(asm.n_full)
    for deck, beams in zip(decks, members):
        if not np.isclose(deck.B, coefficients.B, rtol=1e-9):
            raise AnalysisInputError(f"mean wind: deck {deck.name or decks.index(deck)} has B = {deck.B:g} m but the "
                                     f"static coefficients are for B = {coefficients.B:g} m")
        L = np.array([np.linalg.norm(model.nodes[b.nodes[1]] - model.nodes[b.nodes[0]]) for b in beams])
        strip = np.asarray(gen.section_aero_basis(deck.B)).real
        basis = np.asarray(gen.consistent_aero_basis(L, deck.B)).real  # (ne, 18, 10, 10)
        unit = np.stack([basis[:, i] / strip[i][r, c] for i, (r, c) in zip(index, rc)], axis=1)  # (ne, 9, 10, 10)
        K_s = np.einsum("k,ekab->eab", np.array([A[r, c] for r, c in rc]), unit)
        # the load: the integral of N_r against a unit rotation (the alpha column of the same bases)
        on_rotation = [list(_DISPLACEMENT_TERMS).index(name) for name in ("H3", "P3", "A3")]
        f_s = np.einsum("r,erab,b->ea", w, unit[:, on_rotation], unit_rotation)
        T = np.stack([asm._deck_T[b.id] for b in beams])                 # (ne, 10, 12)
        K_e = np.einsum("eai,eab,ebj->eij", T, K_s, T)
        f_e = np.einsum("eai,ea->ei", T, f_s)
        dofs = np.stack([asm._element_dofs(b.nodes) for b in beams])     # (ne, 12)
        rows.append(np.repeat(dofs, 12, axis=1).ravel())
        cols.append(np.tile(dofs, (1, 12)).ravel())
        values.append(K_e.ravel())
        np.add.at(load, dofs.ravel(), f_e.ravel())
    K_full = sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(asm.n_full, asm.n_full))
    CT = asm.C.T.tocsr()
    return np.asarray(CT @ load).ravel(), (CT @ K_full @ asm.C).tocsc()


def _fe_divergence_speed(asm, K_st, rho) -> float:
    if asm.n <= _DENSE_DIVERGENCE:
        mu = scipy.linalg.eigvals(K_st.toarray(), asm.K.toarray())
    else:
        solve = asm.stiffness_solver()
        operator = spla.LinearOperator((asm.n, asm.n), matvec=lambda x: solve(K_st @ x), dtype=float)
        mu = spla.eigs(operator, k=min(6, asm.n - 2), which="LR", return_eigenvectors=False)
    mu = mu[np.isfinite(mu)]
    mu = mu[np.abs(mu.imag) <= 1e-9 * max(np.abs(mu).max(), 1e-300)].real
    mu = mu[mu > 0]
    return float("inf") if mu.size == 0 else float(np.sqrt(2.0 / (rho * mu.max())))


def divergence_speed(modes, coefficients, rho) -> float:
    """The lowest U with ``det(K_s - q K_st) = 0`` (inf when the aerostatic stiffness never cancels), of
    modes or of a finite-element :class:`~flutterlab.fem.Model`."""
    if isinstance(modes, Model):
        asm = assemble(modes)
        return _fe_divergence_speed(asm, fe_static_matrices(modes, coefficients, asm)[1], rho)
    K_s = np.diag(np.asarray(modes.omega) ** 2 * np.asarray(modes.generalized_mass))
    _, K_st = static_matrices(modes, coefficients)
    mu = scipy.linalg.eigvals(np.linalg.solve(K_s, K_st))  # 1 / q at divergence
    mu = mu[np.abs(mu.imag) <= 1e-9 * max(np.abs(mu).max(), 1e-300)].real
    mu = mu[mu > 0]
    if mu.size == 0:
        return float("inf")
    return float(np.sqrt(2.0 / (rho * mu.max())))


def section_divergence_speed(k_alpha, B, dCM, rho) -> float:
    """The closed form ``U_d = sqrt(2 k_alpha / (rho B^2 dC_M))`` of a torsional section (inf for dC_M <= 0)."""
    return float(np.sqrt(2 * k_alpha / (rho * B**2 * dCM))) if dCM > 0 else float("inf")


def mean_response(modes, U, coefficients, rho):
    """Static responses at the speeds U, with aerostatic stiffness: modal ``y0`` (N_U, m) of modes, or the
    reduced DOF vectors (N_U, n) of a finite-element :class:`~flutterlab.fem.Model`
    (``assemble(model).expand`` gives the full ones; :func:`mean_deck_response` the deck's h, p, alpha).

    Raises :class:`AnalysisInputError` at or above the divergence speed.
    """
    if isinstance(modes, Model):
        return _fe_mean(modes, U, coefficients, rho)[1]
    U = np.atleast_1d(np.asarray(U, dtype=float))
    _below_divergence(U, divergence_speed(modes, coefficients, rho))
    K_s = np.diag(np.asarray(modes.omega) ** 2 * np.asarray(modes.generalized_mass))
    F0, K_st = static_matrices(modes, coefficients)
    q = 0.5 * rho * U**2
    return np.linalg.solve(K_s[None] - q[:, None, None] * K_st[None], (q[:, None] * F0[None])[..., None])[..., 0]


def _below_divergence(U, U_d):
    if np.any(U >= U_d):
        raise AnalysisInputError(f"mean wind: U = {U.max():g} m/s is at or above the torsional divergence speed "
                                 f"U_d = {U_d:.4g} m/s (aerostatic stiffness from the slopes)")


def _fe_mean(model, U, coefficients, rho):
    """``(asm, reduced DOF vectors (N_U, n))`` of a model's mean response, the model assembled once."""
    U = np.atleast_1d(np.asarray(U, dtype=float))
    asm = assemble(model)
    F0, K_st = fe_static_matrices(model, coefficients, asm)
    _below_divergence(U, _fe_divergence_speed(asm, K_st, rho))
    q = 0.5 * rho * U**2
    return asm, np.array([spla.spsolve((asm.K - qi * K_st).tocsc(), qi * F0) for qi in q]).reshape(U.size, asm.n)


def mean_deck_response(structure, U, coefficients, rho) -> pd.DataFrame:
    """The mean response at the deck stations: one row per (U, node) with ``U, node, x, s, p, h, alpha``
    (m, m, rad), of modes (their deck shapes) or of a finite-element model (its deck nodes)."""
    U = np.atleast_1d(np.asarray(U, dtype=float))
    if isinstance(structure, Model):
        asm, values = _fe_mean(structure, U, coefficients, rho)
        stations = asm.deck_stations()
        nodes, x, s = stations["node"].to_numpy(), stations["x"].to_numpy(), stations["s"].to_numpy()
        full = asm.expand(values.T)                                         # (6 n_nodes, N_U)
        S = np.stack([asm.deck_section_matrix(node) for node in nodes])     # (n, 3, 6): h, p, alpha
        q_node = np.stack([full[asm.dof_index(node, "ux"):asm.dof_index(node, "ux") + 6] for node in nodes])
        hpa = np.einsum("nij,nju->uni", S, q_node)                          # (N_U, n, 3)
    else:
        values = mean_response(structure, U, coefficients, rho)
        deck = structure.deck_shapes
        nodes = np.asarray(deck.node) if deck.node is not None else np.arange(len(deck.s))
        x, s = station_coordinates(deck)
        hpa = np.einsum("jnm,um->unj", np.stack([deck.h, deck.p, deck.alpha]).astype(float), values)
    n = len(nodes)
    return pd.DataFrame({"U": np.repeat(U, n), "node": np.tile(nodes, U.size), "x": np.tile(x, U.size),
                         "s": np.tile(s, U.size),
                         "p": hpa[..., 1].ravel(), "h": hpa[..., 0].ravel(), "alpha": hpa[..., 2].ravel()})
