r"""Sparse assembly of a :class:`~flutterlab.fem.model.Model`, once.

The full system has six DOFs per node, ``ux uy uz rx ry rz``, in the order of
``Assembly.node_ids``.  Supports and rigid links are imposed by a constraint
transformation

.. math::  q_{full} = C\, q, \qquad K = C^T K_{full} C,\qquad M = C^T M_{full} C,

where ``q`` are the *reduced* DOFs (free and independent).  A slave node ``s`` of
a rigid link to master ``m`` has ``u_s = u_m + \theta_m \times (x_s - x_m)`` and
``\theta_s = \theta_m``; chains of links compose to the last master.  Rotations
of nodes that no beam, rigid link or rotary inertia touches (cable-only nodes)
carry neither stiffness nor mass and are left out of ``q``.

Element matrices come from :mod:`flutterlab._generated` (beams, in local axes,
turned to global with the 12 x 12 block rotation ``T = diag(R, R, R, R)``,
``K_e = T^T K_local T``) and :mod:`flutterlab.fem.cable` (cables, already global).
Aerodynamic bases (Eqs. 6-9, 13) come from the generated section bases turned to
global DOFs by :func:`flutterlab.conventions.section_motion_matrix`,
``A_e = T_s^T A_s T_s``; no sign is re-derived here.

Validation happens when the assembly is built, before any solve: unknown nodes,
zero lengths, bad properties and parallel orientation vectors are caught by
:class:`~flutterlab.fem.model.Model` and here; a deck whose wind blows along its
axis by :mod:`flutterlab.conventions`; a mechanism (singular ``K``) by a sparse
LU of the diagonally scaled stiffness, whose vanishing pivots name the node and
DOF left unrestrained.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import pandas as pd
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import _validate
from .. import _generated as gen
from ..aero import AeroTerm
from ..conventions import NODE_DOFS, nodal_section_matrix, section_motion_matrix, wind_angles
from ..errors import ModelError
from .cable import catenary_cable_matrices
from .model import _LOCAL_INDEX, Beam, Cable

#: Scaled pivots below this mark a mechanism (the scaled stiffness has unit diagonal;
#: a cantilever chain of N elements has a smallest pivot of about 1/(4 N^3)).
MECHANISM_PIVOT = 1e-12
#: Regularization of the scaled stiffness, so that an exactly singular K still factorizes.
_REGULARIZATION = 1e-15
AERO_KINDS = ("consistent", "lumped")


# ------------------------------------------------------------------ element matrices

def block_rotation(R: np.ndarray) -> np.ndarray:
    """``T = diag(R, R, R, R)`` (..., 12, 12) from local axes ``R`` (..., 3, 3)."""
    T = np.zeros(R.shape[:-2] + (12, 12))
    for block in range(4):
        T[..., 3 * block:3 * block + 3, 3 * block:3 * block + 3] = R
    return T


def condense_releases(K: np.ndarray, M: np.ndarray, released) -> tuple[np.ndarray, np.ndarray]:
    r"""Static condensation of released local end DOFs (12 x 12 matrices).

    With retained ``c`` and released ``r`` DOFs, ``q_r = -K_rr^{-1} K_rc q_c``, so
    ``K' = K_cc - K_cr K_rr^{-1} K_rc`` (exact) and ``M' = G^T M G`` with
    ``G = [I; -K_rr^{-1} K_rc]`` (Guyan: exact for statics, consistent in the
    limit of fine meshes).  Released rows and columns become zero.
    """
    r = np.array(sorted(_LOCAL_INDEX[name] for name in released))
    c = np.setdiff1d(np.arange(12), r)
    Krr = K[np.ix_(r, r)]
    if np.linalg.matrix_rank(Krr) < r.size:
        raise ModelError("releases leave the element without stiffness in the released DOFs")
    G = np.zeros((12, c.size))
    G[c, np.arange(c.size)] = 1.0
    G[r, :] = -np.linalg.solve(Krr, K[np.ix_(r, c)])
    return _embed(G.T @ K @ G, c), _embed(G.T @ M @ G, c)


def _embed(matrix: np.ndarray, index: np.ndarray) -> np.ndarray:
    full = np.zeros((12, 12))
    full[np.ix_(index, index)] = matrix
    return full


def beam_matrices(model, beams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Global stiffness and mass (nb, 12, 12) and local axes (nb, 3, 3) of ``beams``."""
    if not beams:
        return np.zeros((0, 12, 12)), np.zeros((0, 12, 12)), np.zeros((0, 3, 3))
    xyz1 = np.array([model.nodes[b.nodes[0]] for b in beams])
    xyz2 = np.array([model.nodes[b.nodes[1]] for b in beams])
    axis = xyz2 - xyz1
    L = np.linalg.norm(axis, axis=1)
    R = _local_axes(axis / L[:, None], beams)
    prop = {name: np.array([getattr(b.section, name) for b in beams])
            for name in ("E", "G", "area", "I_vertical", "I_lateral", "J", "mass", "mass_inertia")}
    K = gen.beam_stiffness_local(prop["E"], prop["G"], prop["area"], prop["I_vertical"],
                                 prop["I_lateral"], prop["J"], L)
    M = gen.beam_mass_local(prop["mass"], prop["mass_inertia"], L)
    for k, beam in enumerate(beams):
        if beam.releases:
            try:
                K[k], M[k] = condense_releases(K[k], M[k], beam.releases)
            except ModelError as error:
                raise ModelError(f"element {beam.id} (beam): {error}") from None
    T = block_rotation(R)
    Tt = np.swapaxes(T, 1, 2)
    return Tt @ K @ T, Tt @ M @ T, R


def _local_axes(unit_axis: np.ndarray, beams) -> np.ndarray:
    """Local axes (nb, 3, 3) by :func:`flutterlab._generated.local_axes`, once per distinct
    (direction, up) pair: frames repeat a few directions many times."""
    up = np.array([b.up for b in beams])
    keys = np.ascontiguousarray(np.hstack([unit_axis, up]))
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    R = np.stack([gen.local_axes(unit_axis[k], up[k], where=f"element {beams[k].id} (beam)") for k in first])
    return R[np.ravel(inverse)]


def cable_matrices(model, cable: Cable) -> tuple[np.ndarray, np.ndarray]:
    """Tangent stiffness and mass (6 x 6, global translations) of one cable.

    From :func:`flutterlab.fem.cable.catenary_cable_matrices`: the exact elastic
    catenary through the two nodes carrying the dead-load ``tension`` (at
    ``cable.tension_at``) under the model's gravity; its tangent stiffness holds
    the sag (Ernst) and the geometric (pretension) stiffness; the mass is lumped.
    """
    g = float(np.linalg.norm(model.gravity))
    direction = model.gravity / g if g > 0 else (0.0, 0.0, -1.0)
    return catenary_cable_matrices(
        model.nodes[cable.nodes[0]], model.nodes[cable.nodes[1]], cable.E * cable.area, cable.mass,
        cable.tension, gravity=g, where=f"element {cable.id} (cable)", at=cable.tension_at,
        gravity_direction=tuple(direction))


# ------------------------------------------------------------------ assembly

class Assembly:
    """The assembled, constrained system of a model (see the module docstring).

    Attributes
    ----------
    K, M : scipy.sparse.csr_matrix (n, n), real, on the reduced DOFs.
    n : number of reduced DOFs.
    C : scipy.sparse.csr_matrix (6 * n_nodes, n), ``q_full = C q``.
    node_ids : list of node ids, in the order of the full DOF vector.
    B_ref : width of the first deck (or None without decks).
    """

    def __init__(self, model):
        self.model = model
        if not model.nodes:
            raise ModelError("the model has no nodes")
        if not model.elements:
            raise ModelError("the model has no elements")
        self.node_ids = list(model.nodes)
        self._index = {node: k for k, node in enumerate(self.node_ids)}
        self.n_full = 6 * len(self.node_ids)
        self._beams = model.beams
        self._beam_K, self._beam_M, self._beam_R = beam_matrices(model, self._beams)
        self._deck_T = self._deck_section_matrices()
        K_full, M_full = self._assemble_full()
        self.C, self._reduced_rows = self._constraints()
        self.n = self.C.shape[1]
        if self.n == 0:
            raise ModelError("every DOF of the model is restrained: nothing can move")
        CT = self.C.T.tocsr()
        self.K = (CT @ K_full @ self.C).tocsr()
        self.M = (CT @ M_full @ self.C).tocsr()
        self.K_full, self.M_full = K_full, M_full
        self.B_ref = model.decks[0].B if model.decks else None
        self._aero_cache: dict[str, list[AeroTerm]] = {}
        self._station_direction: dict[int, tuple] = {}
        self.check_mechanism()

    # -- DOF bookkeeping ---------------------------------------------------------
    def dof_index(self, node_id, dof: str) -> int:
        """Row of ``node_id``'s DOF ``dof`` (``"ux"`` ... ``"rz"``) in the full vector."""
        if node_id not in self._index:
            raise ModelError(f"node {_validate.show(node_id)} does not exist")
        if dof not in NODE_DOFS:
            raise ModelError(f"unknown DOF {_validate.show(dof)}; use one of {' '.join(NODE_DOFS)}")
        return 6 * self._index[node_id] + NODE_DOFS.index(dof)

    def dof_name(self, full_row: int) -> str:
        """``"node 12 uz"`` for a row of the full vector."""
        return f"node {self.node_ids[full_row // 6]} {NODE_DOFS[full_row % 6]}"

    def expand(self, x_reduced) -> np.ndarray:
        """Full DOF vector(s) (6 n_nodes, ...) from reduced ones (n, ...)."""
        x = np.asarray(x_reduced)
        if x.shape[0] != self.n:
            raise ModelError(f"expand: got {x.shape[0]} reduced DOFs, the model has {self.n}")
        return np.asarray(self.C @ x.reshape(self.n, -1)).reshape((self.n_full,) + x.shape[1:])

    def _element_dofs(self, nodes, per_node=6) -> np.ndarray:
        return np.concatenate([6 * self._index[node] + np.arange(per_node) for node in nodes])

    # -- assembly ---------------------------------------------------------------
    def _assemble_full(self):
        rows, cols, kvals, mvals = [], [], [], []
        if self._beams:
            dofs = np.stack([self._element_dofs(b.nodes) for b in self._beams])  # (nb, 12)
            rows.append(np.repeat(dofs, 12, axis=1).ravel())
            cols.append(np.tile(dofs, (1, 12)).ravel())
            kvals.append(self._beam_K.ravel())
            mvals.append(self._beam_M.ravel())
        for cable in self.model.cables:
            Kc, Mc = cable_matrices(self.model, cable)
            dofs = self._element_dofs(cable.nodes, per_node=3)
            rows.append(np.repeat(dofs, 6))
            cols.append(np.tile(dofs, 6))
            kvals.append(np.asarray(Kc, dtype=float).ravel())
            mvals.append(np.asarray(Mc, dtype=float).ravel())
        for point in self.model.masses:
            base = 6 * self._index[point.node]
            dofs = base + np.arange(6)
            rows.append(dofs)
            cols.append(dofs)
            kvals.append(np.zeros(6))
            mvals.append(np.array([point.mass] * 3 + list(point.inertia)))
        r, c = np.concatenate(rows), np.concatenate(cols)
        shape = (self.n_full, self.n_full)
        K = sp.csr_matrix((np.concatenate(kvals), (r, c)), shape=shape)
        M = sp.csr_matrix((np.concatenate(mvals), (r, c)), shape=shape)
        return K, M

    # -- constraints ----------------------------------------------------------------
    def _ultimate_master(self, slave):
        links, seen, node = self.model.rigid_links, [slave], slave
        while node in links:
            node = links[node]
            if node in seen:
                chain = " -> ".join(str(n) for n in seen + [node])
                raise ModelError(f"rigid links form a loop: {chain}")
            seen.append(node)
        return node

    def _rotations_needed(self) -> set[int]:
        needed = {node for beam in self._beams for node in beam.nodes}
        for slave, master in self.model.rigid_links.items():
            needed.update((slave, master))
        needed.update(p.node for p in self.model.masses if any(i > 0 for i in p.inertia))
        return needed

    def _constraints(self):
        model = self.model
        for slave in model.rigid_links:
            fixed = model.supports.get(slave)
            if fixed:
                raise ModelError(f"node {slave} is the slave of a rigid link and cannot be supported "
                                 f"({' '.join(sorted(fixed))}); support its master node "
                                 f"{model.rigid_links[slave]} instead")
        keep_rotations = self._rotations_needed()
        column = {}  # full row of an independent DOF -> reduced column
        for node in self.node_ids:
            if node in model.rigid_links:
                continue
            fixed = model.supports.get(node, set())
            for k, dof in enumerate(NODE_DOFS):
                if dof in fixed or (k >= 3 and node not in keep_rotations):
                    continue
                column[6 * self._index[node] + k] = len(column)
        rows, cols, vals = [], [], []
        for row, col in column.items():
            rows.append(row), cols.append(col), vals.append(1.0)
        for slave in model.rigid_links:
            master = self._ultimate_master(slave)
            r = model.nodes[slave] - model.nodes[master]
            s0, m0 = 6 * self._index[slave], 6 * self._index[master]
            # u_s = u_m + theta_m x r = u_m - [r]x theta_m ; theta_s = theta_m
            coupling = np.array([[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]])
            relation = np.zeros((6, 6))
            relation[:3, :3] = np.eye(3)
            relation[:3, 3:] = coupling
            relation[3:, 3:] = np.eye(3)
            for i in range(6):
                for j in range(6):
                    if relation[i, j] != 0.0 and m0 + j in column:
                        rows.append(s0 + i), cols.append(column[m0 + j]), vals.append(relation[i, j])
        C = sp.csr_matrix((vals, (rows, cols)), shape=(self.n_full, len(column)))
        reduced_rows = np.empty(len(column), dtype=int)
        for row, col in column.items():
            reduced_rows[col] = row
        return C, reduced_rows

    def reduced_dof_name(self, column: int) -> str:
        """``"node 12 uz"`` for a reduced DOF (column of ``C``)."""
        return self.dof_name(int(self._reduced_rows[column]))

    # -- mechanism check --------------------------------------------------------------
    def check_mass(self, where: str = "direct") -> None:
        """A ModelError where a DOF has no mass: the full-order problem (Eq. 13) needs M + A_ae invertible
        (a modal analysis of such a model does not: it keeps the modes with mass)."""
        massless = np.flatnonzero(self.M.diagonal() <= 0)
        if massless.size:
            raise ModelError(
                f"{where}: {massless.size} of {self.n} DOFs have no mass (e.g. {self.reduced_dof_name(int(massless[0]))}); "
                "the full-order problem needs M + A_ae invertible: give them mass, or use multimode"
            )

    def check_mechanism(self) -> None:
        """Raise ModelError naming the unrestrained DOFs if ``K`` is singular.

        ``K`` is scaled to unit diagonal, ``S = D^{-1/2} K D^{-1/2}``, and factorized
        by SuperLU with symmetric pivoting; a DOF with no stiffness at all, or whose
        pivot vanishes (below :data:`MECHANISM_PIVOT`), is reported.
        """
        diagonal = self.K.diagonal()
        scale = np.abs(diagonal).max() if diagonal.size else 0.0
        empty = np.flatnonzero(diagonal <= 1e-14 * scale) if scale > 0 else np.arange(self.n)
        if empty.size:
            largest = float(np.abs(diagonal[empty]).max()) if scale > 0 else 0.0
            self._raise_mechanism(empty, "have no stiffness" if largest == 0 else
                                  f"have almost no stiffness (at most {largest / scale:.1e} of the stiffest DOF's, "
                                  "below round-off: check the properties of the sections there, e.g. J for rx)")
        d = 1.0 / np.sqrt(diagonal)
        S = sp.diags(d) @ self.K @ sp.diags(d) + _REGULARIZATION * sp.identity(self.n)
        try:
            lu = spla.splu(S.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                           options={"SymmetricMode": True})
        except RuntimeError:  # pragma: no cover - the regularization prevents exact singularity
            self._raise_mechanism(np.arange(0), "make the stiffness singular")
        self._stiffness_lu, self._stiffness_scale = lu, d
        pivots = np.abs(lu.U.diagonal())
        small = np.flatnonzero(pivots < MECHANISM_PIVOT)
        if small.size:
            # Pr S Pc = L U: column j of U belongs to column perm_c^{-1}[j] of S.
            pivot_columns = np.argsort(lu.perm_c)[small]
            # one step of inverse iteration brings out the zero-energy motion(s)
            motion = lu.solve(np.random.default_rng(0).standard_normal((self.n, small.size)))
            weight = np.abs(motion * d[:, None]).max(axis=1)
            moving = np.flatnonzero(weight > 0.1 * weight.max())
            moving = moving[np.argsort(-weight[moving])]
            self._raise_mechanism(moving, "move freely (the stiffness is singular)",
                                  pivots=pivot_columns)

    def __getstate__(self):
        # SuperLU cannot be pickled (an assembly sent to a cluster's workers): refactorized there
        # on first use by stiffness_solver
        state = dict(self.__dict__)
        state.pop("_stiffness_lu", None)
        return state

    def stiffness_solver(self):
        """``b -> K^{-1} b`` reusing the factorization of the mechanism check,
        ``K^{-1} = D^{1/2} S^{-1} D^{1/2}`` (the regularization shifts it by 1e-15 relative)."""
        if "_stiffness_lu" not in self.__dict__:
            self.check_mechanism()
        lu, d = self._stiffness_lu, self._stiffness_scale

        def solve(b):
            b = np.asarray(b)
            scale = d if b.ndim == 1 else d[:, None]
            return scale * lu.solve(np.ascontiguousarray(scale * b))
        return solve

    def _raise_mechanism(self, columns, what: str, pivots=()):
        names = [self.reduced_dof_name(c) for c in columns[:12]]
        more = f" and {len(columns) - 12} more" if len(columns) > 12 else ""
        where = ""
        if len(pivots):
            where = f" (zero pivot at {', '.join(self.reduced_dof_name(c) for c in pivots[:6])})"
        raise ModelError(f"mechanism: the DOFs {', '.join(names)}{more} {what}{where}; "
                         "add supports, elements or rigid links")

    # -- decks and aerodynamics --------------------------------------------------------
    def _deck_beams(self):
        decks = self.model.decks
        return decks, [[b for b in self._beams if b.deck is deck] for deck in decks]

    def _deck_section_matrices(self):
        """Section-motion matrices T_s (10 x 12) of every deck element (validates the wind)."""
        T = {}
        for beam in self._beams:
            if beam.deck is None:
                continue
            axis = self.model.nodes[beam.nodes[1]] - self.model.nodes[beam.nodes[0]]
            T[beam.id] = section_motion_matrix(axis, beam.deck.wind, beam.up,
                                               where=f"element {beam.id} (deck beam)")
        return T

    def wind_angles(self) -> pd.DataFrame:
        """One row per deck element: ``element, deck`` (index in ``model.decks``), ``skew_deg`` and
        ``inclination_deg`` of its deck's mean wind to it (:func:`flutterlab.conventions.wind_angles`)."""
        decks, nodes = self.model.decks, self.model.nodes  # ``decks`` is found anew at each access
        index = {id(deck): k for k, deck in enumerate(decks)}
        beams = [beam for beam in self._beams if beam.deck is not None]
        axes = np.array([nodes[beam.nodes[1]] - nodes[beam.nodes[0]] for beam in beams]).reshape(-1, 3)
        winds = np.array([beam.deck.wind for beam in beams], dtype=float).reshape(-1, 3)
        ups = np.array([beam.up for beam in beams], dtype=float).reshape(-1, 3)
        skew, inclination = wind_angles(axes, winds, ups) if beams else (np.empty(0), np.empty(0))
        return pd.DataFrame({"element": [beam.id for beam in beams], "deck": [index[id(b.deck)] for b in beams],
                             "skew_deg": skew, "inclination_deg": inclination})

    def aero_terms(self, kind: str = "consistent") -> list[AeroTerm]:
        """One :class:`~flutterlab.aero.AeroTerm` per deck: 18 sparse complex (n, n) bases.

        ``kind`` is ``"consistent"`` (Eqs. 6-9, shape functions of Eqs. 4-5) or
        ``"lumped"`` (half the strip's forces to each node; Ge and Tanaka 2000).
        Built once per kind; per unit air density.
        """
        if kind not in AERO_KINDS:
            raise ModelError(f"unknown aerodynamic formulation {kind!r}; use one of {AERO_KINDS}")
        if kind not in self._aero_cache:
            basis_function = gen.consistent_aero_basis if kind == "consistent" else gen.lumped_aero_basis
            decks, members = self._deck_beams()
            self._aero_cache[kind] = [self._deck_aero_term(deck, beams, basis_function)
                                      for deck, beams in zip(decks, members)]
        return self._aero_cache[kind]

    def _deck_aero_term(self, deck, beams, basis_function) -> AeroTerm:
        L = np.array([np.linalg.norm(self.model.nodes[b.nodes[1]] - self.model.nodes[b.nodes[0]])
                      for b in beams])
        A_s = np.asarray(basis_function(L, deck.B))  # (ne, 18, 10, 10)
        T = np.stack([self._deck_T[b.id] for b in beams])  # (ne, 10, 12)
        # T^T A_s T per element and basis (ne, 18, 12, 12), as stacked products: the one einsum over
        # five indices took 1.5 s on a 1,000-element deck (0.1 s so)
        A_e = np.swapaxes(T, 1, 2)[:, None] @ A_s @ T[:, None]
        dofs = np.stack([self._element_dofs(b.nodes) for b in beams])
        rows = np.repeat(dofs, 12, axis=1).ravel()
        cols = np.tile(dofs, (1, 12)).ravel()
        CT = self.C.T.tocsr()
        basis = []
        for k in range(A_e.shape[1]):
            full = sp.csr_matrix((A_e[:, k].ravel(), (rows, cols)), shape=(self.n_full, self.n_full),
                                 dtype=complex)
            basis.append((CT @ full @ self.C).tocsr())
        return AeroTerm(deck.derivatives, deck.B, basis)

    @cached_property
    def _stations(self) -> pd.DataFrame:
        decks, members = self._deck_beams()
        frames = [self._deck_chain(index, deck, beams) for index, (deck, beams) in enumerate(zip(decks, members))]
        if not frames:
            return pd.DataFrame(columns=["node", "x", "y", "z", "s", "deck", "mass", "inertia"])
        return pd.concat(frames, ignore_index=True)

    def deck_stations(self) -> pd.DataFrame:
        """One row per deck node: node, x, y, z, s (length along the deck from its first node), deck
        (index in ``model.decks``), mass and inertia (per unit length, mean of the adjacent elements)."""
        return self._stations.copy()

    def _deck_chain(self, index, deck, beams) -> pd.DataFrame:
        """Walk a deck's elements from its first node, accumulating the length s."""
        neighbours: dict[int, list[tuple[int, Beam]]] = {}
        for beam in beams:
            a, b = beam.nodes
            neighbours.setdefault(a, []).append((b, beam))
            neighbours.setdefault(b, []).append((a, beam))
        start = beams[0].nodes[0]
        ends = [node for node, adjacent in neighbours.items() if len(adjacent) == 1]
        if ends and start not in ends:
            start = ends[0] if len(neighbours.get(start, [])) != 1 else start
        s = {start: 0.0}
        order, queue = [start], [start]
        while queue:
            node = queue.pop(0)
            for other, _ in neighbours[node]:
                if other not in s:
                    s[other] = s[node] + float(np.linalg.norm(self.model.nodes[other] - self.model.nodes[node]))
                    order.append(other)
                    queue.append(other)
        rows = []
        for node in order:
            adjacent = [beam for _, beam in neighbours[node]]
            xyz = self.model.nodes[node]
            rows.append({"node": node, "x": xyz[0], "y": xyz[1], "z": xyz[2], "s": s[node], "deck": index,
                         "mass": np.mean([b.section.mass for b in adjacent]),
                         "inertia": np.mean([b.section.mass_inertia for b in adjacent])})
        for node in order:
            # the deck axis at a node: mean of the adjacent elements' directions of increasing s
            direction = np.zeros(3)
            along = []
            for other, _ in neighbours[node]:
                step = self.model.nodes[other] - self.model.nodes[node]
                along.append(np.sign(s[other] - s[node]) * step / np.linalg.norm(step))
                direction += along[-1]
            if len(along) == 2 and along[0] @ along[1] < 0:
                # a mistyped coordinate, not a bridge: the mean axis is zero (or far from both
                # elements' at a sharp turn), and with it the section's h, p and alpha there
                turn = np.degrees(np.arccos(np.clip(along[0] @ along[1], -1.0, 1.0)))
                first, second = (other for other, _ in neighbours[node])
                raise ModelError(f"deck node {node}: the deck turns back by {turn:.0f} degrees between its "
                                 f"elements to nodes {first} and {second} (more than 90); check their coordinates")
            self._station_direction.setdefault(node, (direction, deck, neighbours[node][0][1].up))
        return pd.DataFrame(rows)

    @cached_property
    def deck_section_matrices(self) -> np.ndarray:
        """``S`` (stations, 3, 6) of :meth:`deck_section_matrix` at every row of :meth:`deck_stations`,
        formed once (the natural modes' deck shapes and the predictor's need them all: 993 nodes cost
        0.12 s each time at 7,834 DOFs); read-only."""
        matrices = np.array([self.deck_section_matrix(node) for node in self._stations["node"]]).reshape(-1, 3, 6)
        matrices.flags.writeable = False
        return matrices

    def deck_section_matrix(self, node_id) -> np.ndarray:
        """``S`` (3 x 6): ``(h, p, alpha) = S q_node`` at a deck node (:func:`~flutterlab.conventions.nodal_section_matrix`)."""
        self._stations  # noqa: B018 - builds the station directions
        if node_id not in self._station_direction:
            raise ModelError(f"node {_validate.show(node_id)} is not a deck node")
        direction, deck, up = self._station_direction[node_id]
        return nodal_section_matrix(direction, deck.wind, up, where=f"deck node {node_id}")


def assemble(model) -> Assembly:
    """Validate and assemble ``model``: its :class:`Assembly`, kept on the model until the model
    changes (any ``add_*`` or ``fix``), so that every analysis of one model assembles it once."""
    if model._assembly is None:
        model._assembly = Assembly(model)
    return model._assembly
