r"""The :class:`Modes` object: the interface between a structure and the flutter solvers.

A :class:`Modes` object carries what the multi-mode analysis of section 3.2 of
the paper needs: circular frequencies :math:`\omega_j`, generalized masses
:math:`M_j` (so that :math:`\omega_j^2 M_j` is the generalized stiffness) and the
modal aerodynamic bases

.. math::  [A_i]_{rs} = \Phi_r^T [A_i] \Phi_s, \qquad i = 1..18,

the projection of Eq. (13)'s aerodynamic matrix onto the modes (Eqs. 18-19), per
unit air density, one dense (18, m, m) complex array per deck
(:class:`flutterlab.aero.AeroTerm`).  The modes come from

* a section model (:meth:`Modes.section`): one strip of unit length whose modal
  coordinates are the section motions ``h, (p), alpha`` themselves;
* another finite-element program (:meth:`Modes.from_deck_samples`,
  :meth:`Modes.from_json`): ``h, p, alpha`` of each mode sampled at deck
  stations, integrated strip by strip along the deck;
* flutterlab's own finite-element model (:meth:`Modes.from_assembly`, used by
  :func:`flutterlab.fem.modal`): mass-normalized shapes projected onto the
  assembled aerodynamic bases.

Every mode is classified like the paper's Tables 1, 5 and 8 (``V-S-1``,
``T-A-1``, ...); see :mod:`flutterlab.modes` ``.table``.
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from ..aero import AeroTerm
from .._generated import section_aero_basis
from .. import _validate
from ..errors import AnalysisInputError, FlutterlabError, ModeSelectionError, ModesDataError
from ._checks import (_as_positive, _as_shape_matrix, _as_vector, _derivatives, _nonzero_shapes, _stations_s,
                      _unique_labels)
from .classification import classify
from .io import read_deck_samples, read_section_model
from .plot import plot_deck_shapes
from .quadrature import INTEGRATION_RULES, strip_integral
from .shapes import COMPONENTS, DeckShapes

#: Formulations of the aerodynamic forces a :class:`Modes` object can project.
AERO_KINDS = ("consistent", "lumped")


class _CachedAero:
    """Modal aerodynamic terms of the full (unselected) mode set, computed once per kind."""

    def __init__(self, project: Callable[[str], list[AeroTerm]], kinds=AERO_KINDS):
        self._project = project
        self._kinds = tuple(kinds)
        self._cache: dict[str, list[AeroTerm]] = {}

    def terms(self, kind: str) -> list[AeroTerm]:
        if not isinstance(kind, str) or kind not in self._kinds:
            raise AnalysisInputError(
                f"aerodynamic formulation {_validate.show(kind)} is not available; choose one of {list(self._kinds)}"
            )
        if kind not in self._cache:
            self._cache[kind] = self._project(kind)
        return self._cache[kind]


def _section_basis(B: float) -> np.ndarray:
    """The section basis (18, 3, 3) of Eq. (1) from the generated code: rows L, D, M; cols h, p, alpha."""
    return np.asarray(section_aero_basis(float(B)), dtype=complex)


class Modes:
    """Natural modes with their generalized masses, modal aerodynamic bases and classification.

    Build one with :meth:`section`, :meth:`from_deck_samples`, :meth:`from_json`,
    :meth:`section_from_json` or :meth:`from_assembly` (what
    :func:`flutterlab.fem.modal` returns).

    Attributes
    ----------
    omega : (m,) circular frequencies, rad/s.
    generalized_mass : (m,) so that ``omega**2 * generalized_mass`` is the generalized stiffness.
    labels : list of m unique names ("V-S-1", ... or the names given).
    table : DataFrame indexed by mode number (from 1): label, omega, f_Hz, generalized_mass,
        dominant (V/L/T), symmetry (S/A/'' undetermined), ordinal, share_V/L/T, mirror_correlation.
    B_ref : the deck width that defines the analysis' reduced frequency ``K = B_ref omega / U``
        (None for a model without deck).
    deck_shapes : :class:`DeckShapes` of the deck (h, p, alpha at stations s).
    shapes : (n, m) mass-normalized FE shapes (reduced DOFs) for :meth:`from_assembly`, else None.
    metadata : dict of what the source said (file, description, rho, damping_ratio, ...).
    rho, damping_ratio : the air density and modal damping ratio the source gave, or None;
        :func:`flutterlab.flutter.multimode` uses them unless its caller passes its own.
    """

    def __init__(
        self,
        omega,
        generalized_mass,
        *,
        B_ref: float | None,
        deck_shapes: DeckShapes,
        aero: _CachedAero | None,
        labels: Sequence[str] | None = None,
        shapes: np.ndarray | None = None,
        metadata: dict | None = None,
        _index: np.ndarray | None = None,
        _table: pd.DataFrame | None = None,
    ):
        self.omega = _as_vector(omega, "omega", "Modes", positive=True)
        self.generalized_mass = _as_vector(generalized_mass, "generalized_mass", "Modes", positive=True)
        m = self.omega.size
        if self.generalized_mass.size != m:
            raise ModesDataError(f"Modes: {self.generalized_mass.size} generalized masses for {m} frequencies")
        if m == 0:
            raise ModeSelectionError("Modes: no modes")
        # None only for a structure without deck (no aerodynamic terms)
        self.B_ref = None if B_ref is None else _as_positive(B_ref, "B_ref", "Modes")
        self.deck_shapes = deck_shapes
        self.shapes = shapes
        self.metadata = dict(metadata or {})
        self._aero = aero
        self._index = np.arange(m) if _index is None else np.asarray(_index)
        if _table is None:
            _table = self._build_table(labels)
        self.table = _table
        self.labels = list(_table["label"])

    # -- construction helpers ------------------------------------------------------------

    def _build_table(self, labels) -> pd.DataFrame:
        m = self.omega.size
        classes = classify(self.deck_shapes, self.omega, self.B_ref)
        names = list(classes["class_label"]) if labels is None else _unique_labels(labels, m, "Modes")
        table = pd.DataFrame(
            {
                "label": names,
                "omega": self.omega,
                "f_Hz": self.omega / (2 * np.pi),
                "generalized_mass": self.generalized_mass,
            },
            index=pd.RangeIndex(1, m + 1, name="mode"),
        )
        classes.index = table.index
        if labels is None:
            classes = classes.drop(columns="class_label")
        return table.join(classes)

    # -- public API ------------------------------------------------------------------------

    def __len__(self) -> int:
        return self.omega.size

    @property
    def rho(self) -> float | None:
        """The air density the source gave (``"rho"`` of a modes or section file), else None."""
        return self.metadata.get("rho")

    @property
    def damping_ratio(self):
        """The modal damping ratio the source gave (``"damping_ratio"``: one ratio or one per mode), else None."""
        value = self.metadata.get("damping_ratio")
        if isinstance(value, (list, tuple)) and len(value) > len(self) and max(self._index) < len(value):
            return [value[i] for i in self._index]  # one per mode of the file: those selected
        return value

    def __repr__(self) -> str:
        return f"Modes({len(self)} modes: {', '.join(self.labels[:6])}{', ...' if len(self) > 6 else ''})"

    def aero_terms(self, kind: str = "consistent") -> list[AeroTerm]:
        """Modal aerodynamic terms, one per deck: dense (18, m, m) complex bases per unit air density.

        ``kind`` is the force formulation, one of :data:`AERO_KINDS`: for FE modes the
        consistent (Eqs. 6-9) or lumped element matrices; for a section model both are
        the section basis; for sampled deck modes "consistent" uses the constructor's
        integration rule and "lumped" the trapezoidal rule (nodal lumping).
        """
        if self._aero is None:
            raise AnalysisInputError("these modes have no flutter derivatives: no aerodynamic terms (pass "
                                     "derivatives= when making them)")
        index = self._index
        return [
            AeroTerm(term.derivatives, term.B, term.basis[:, index][:, :, index])
            for term in self._aero.terms(kind)
        ]

    def select(self, use=None) -> "Modes":
        """The modes ``use``: None (all), 0-based indices, or labels such as "V-S-1".

        Mode numbers and labels are kept, so a selection still says which of the
        original modes it holds; modal aerodynamic bases are sliced, not recomputed.
        """
        if use is None:
            return self
        index = self._resolve(use)
        table = self.table.iloc[index]
        return Modes(
            self.omega[index],
            self.generalized_mass[index],
            B_ref=self.B_ref,
            deck_shapes=self.deck_shapes.take(index),
            aero=self._aero,
            shapes=None if self.shapes is None else self.shapes[:, index],
            metadata=self.metadata,
            _index=self._index[index],
            _table=table,
        )

    def relabel(self, table: pd.DataFrame) -> "Modes":
        """The same modes with the labels (and classification columns) of ``table``.

        ``table`` has one row per mode, in order, with a ``label`` column (unique names)
        and optionally any of ``dominant``, ``symmetry``, ``ordinal`` and further columns
        (e.g. the region labels of :func:`flutterlab.paper.region_labels`); they replace
        or extend those of :attr:`table`.  Shapes and aerodynamic bases are shared.
        """
        if "label" not in table.columns or len(table) != len(self):
            raise ModeSelectionError(f"relabel: need a table with a 'label' column and {len(self)} rows")
        labels = _unique_labels(list(table["label"]), len(self), "Modes.relabel")
        new = self.table.copy()
        for column in table.columns:
            new[column] = list(table[column])
        new["label"] = labels
        return self._variant(_table=new)

    def with_derivatives(self, derivatives) -> "Modes":
        """The same modes with other flutter derivatives: one set for every deck, or a list of one per deck.

        The modal bases do not depend on the derivatives (they only weight them), so they are
        reused, not re-projected: what a study over many derivative tables needs.
        """
        if self._aero is None:
            raise AnalysisInputError("these modes have no aerodynamic terms whose derivatives could be replaced")
        base = self._aero

        def project(kind):
            terms = base.terms(kind)
            sets = list(derivatives) if isinstance(derivatives, (list, tuple)) else [derivatives] * len(terms)
            if len(sets) != len(terms):
                raise AnalysisInputError(f"with_derivatives: {len(sets)} derivative sets for {len(terms)} decks")
            return [AeroTerm(d, term.B, term.basis) for d, term in zip(sets, terms)]

        return self._variant(aero=_CachedAero(project, base._kinds))

    def with_modal_properties(self, omega=None, generalized_mass=None) -> "Modes":
        """The same mode shapes (and modal bases) with other frequencies or generalized masses:
        the structural variants of a parameter study (arrays of one value per mode)."""
        table = self.table.copy()
        if omega is not None:
            table["omega"] = _as_vector(omega, "omega", "with_modal_properties", positive=True)
            table["f_Hz"] = table["omega"] / (2 * np.pi)
        if generalized_mass is not None:
            table["generalized_mass"] = _as_vector(generalized_mass, "generalized_mass", "with_modal_properties",
                                                   positive=True)
        return self._variant(omega=table["omega"].to_numpy(), generalized_mass=table["generalized_mass"].to_numpy(),
                             _table=table)

    def _variant(self, **changes) -> "Modes":
        fields = dict(omega=self.omega, generalized_mass=self.generalized_mass, B_ref=self.B_ref,
                      deck_shapes=self.deck_shapes, aero=self._aero, shapes=self.shapes, metadata=self.metadata,
                      _index=self._index, _table=self.table)
        fields.update(changes)
        return Modes(fields.pop("omega"), fields.pop("generalized_mass"), **fields)

    def _resolve(self, use) -> np.ndarray:
        if isinstance(use, (str, int, np.integer)):
            use = [use]
        if not isinstance(use, (list, tuple, range, np.ndarray)):
            raise ModeSelectionError(f"mode selection {_validate.show(use)}: give 0-based indices or labels")
        use = list(use)
        if not use:
            raise ModeSelectionError("empty mode selection: name at least one mode")
        m, index = len(self), []
        for item in use:
            if isinstance(item, (bool, np.bool_)):
                raise ModeSelectionError(f"mode selection {_validate.show(item)}: give 0-based indices or labels")
            if isinstance(item, (int, np.integer)):
                if not 0 <= item < m:
                    raise ModeSelectionError(f"mode index {item} out of range: there are {m} modes (0..{m - 1})")
                index.append(int(item))
            elif isinstance(item, str):
                if item not in self.labels:
                    raise ModeSelectionError(f"unknown mode {item!r}{_validate.nearest(item, self.labels)}; valid labels: {', '.join(self.labels)}")
                index.append(self.labels.index(item))
            else:
                raise ModeSelectionError(f"mode selection {_validate.show(item)}: give 0-based indices or labels")
        if len(set(index)) != len(index):
            twice = next(i for k, i in enumerate(index) if i in index[:k])
            raise ModeSelectionError(f"the mode selection names mode {self.labels[twice]!r} twice")
        return np.asarray(index)

    def plot(self, modes=None, ax=None):
        """Deck mode shapes h, p, alpha along the deck (three stacked axes); returns the Figure.

        ``modes`` is a selection as for :meth:`select` (default all).
        """
        return plot_deck_shapes(self.select(modes), ax)

    # -- constructors ----------------------------------------------------------------------

    @classmethod
    def section(
        cls,
        B: float,
        mass: float,
        inertia: float,
        omega_h: float,
        omega_alpha: float,
        omega_p: float | None = None,
        derivatives: Any = None,
        mass_p: float | None = None,
        metadata: dict | None = None,
        *,
        coupling: float = 1.0,
    ) -> "Modes":
        r"""A 2-DOF (h, alpha) or, with ``omega_p``, 3-DOF (h, p, alpha) section model.

        One strip of unit length (all quantities per metre of deck): the modal
        coordinates are the section motions, generalized masses ``mass`` (h),
        ``mass_p`` (p, default ``mass``) and ``inertia`` (alpha), and the modal
        aerodynamic basis is the section basis of Eq. (1)
        (:func:`flutterlab._generated.section_aero_basis`) restricted to the DOFs used.
        Modes are numbered in DOF order h, (p), alpha and labelled V-1, (L-1), T-1.

        ``coupling`` multiplies the aerodynamic terms between different DOFs: a
        bridge's pair of vertical and torsional modes of unit norm along the deck,
        whose shapes overlap by :math:`c = \int\phi_h\phi_\alpha\,ds` (Simiu and
        Scanlan's modal integral, :func:`flutterlab.paper.modal_coupling`), is this
        2-DOF model with ``coupling=c`` (1, the default, is the section itself).
        """
        where = "Modes.section"
        derivatives = _derivatives(derivatives, where)
        B = _as_positive(B, "B", where)
        mass = _as_positive(mass, "mass", where)
        inertia = _as_positive(inertia, "inertia", where)
        dofs = [0, 2] if omega_p is None else [0, 1, 2]
        if not np.isfinite(coupling) or not 0.0 <= abs(coupling) <= 1.0:
            raise AnalysisInputError(f"{where}: coupling must be a number in [-1, 1], got {coupling!r}")
        omegas = {0: omega_h, 1: omega_p, 2: omega_alpha}
        names = {0: "omega_h", 1: "omega_p", 2: "omega_alpha"}
        omega = [_as_positive(omegas[d], names[d], where) for d in dofs]
        masses = {0: mass, 1: mass if mass_p is None else _as_positive(mass_p, "mass_p", where), 2: inertia}
        shape = np.eye(3)[:, dofs]  # (3 components, m modes)
        deck = DeckShapes(
            s=np.zeros(1), h=shape[0:1], p=shape[1:2], alpha=shape[2:3], deck=np.zeros(1, dtype=int),
            mass=np.array([mass]), inertia=np.array([inertia]),
        )
        aero = None
        if derivatives is not None:
            def project(kind):
                basis = _section_basis(B)[:, dofs][:, :, dofs]
                cross = ~np.eye(len(dofs), dtype=bool)
                basis = np.where(cross, coupling * basis, basis)
                return [AeroTerm(derivatives, B, basis)]
            aero = _CachedAero(project)
        meta = {"source": "section model", **(metadata or {})}
        return cls(omega, [masses[d] for d in dofs], B_ref=B, deck_shapes=deck, aero=aero, metadata=meta)

    @classmethod
    def from_deck_samples(
        cls,
        omega,
        generalized_mass,
        stations=None,
        h=None,
        p=None,
        alpha=None,
        B: float | None = None,
        derivatives: Any = None,
        labels=None,
        deck_axis=None,
        *,
        s=None,
        xyz=None,
        node_ids=None,
        mass=None,
        inertia=None,
        integration: str = "trapezoid",
        metadata: dict | None = None,
    ) -> "Modes":
        r"""Modes from another FE program: ``h, p, alpha`` (n_stations, m) sampled at deck stations.

        Shapes in the paper's convention (h down, p downwind, alpha nose-up).
        ``generalized_mass`` belongs to the shapes as given (``omega**2 *
        generalized_mass`` is the generalized stiffness).  ``stations`` locates the
        samples: either s (n,), the coordinate along the deck, or xyz (n, 3), the
        positions, s then being the length of the polyline through them in the given
        order or sorted along ``deck_axis`` (the keywords ``s=`` or ``xyz=`` say which
        explicitly).  The modal aerodynamic basis is the strip integral
        :math:`\int \phi_r^T A_i \phi_s\, ds` with the section basis ``A_i`` of width
        ``B`` (:func:`strip_integral`, rule ``integration``).  ``mass`` and ``inertia``
        per unit length (scalars or per station), when given, weigh the classification.
        """
        where = "Modes.from_deck_samples"
        derivatives = _derivatives(derivatives, where)
        omega = _as_vector(omega, "omega", where, positive=True)
        generalized_mass = _as_vector(generalized_mass, "generalized_mass", where, positive=True)
        if generalized_mass.size != omega.size:
            raise ModesDataError(f"{where}: {generalized_mass.size} generalized masses for {omega.size} modes")
        if not isinstance(integration, str) or integration not in INTEGRATION_RULES:
            raise AnalysisInputError(f"{where}: integration {_validate.show(integration)}; choose one of {list(INTEGRATION_RULES)}")
        B = _as_positive(B, "B", where)
        for name, value in zip(COMPONENTS, (h, p, alpha)):
            if value is None:
                raise ModesDataError(f"{where}: the shape component {name} is missing")
        s_values, points = _stations_s(stations, s, xyz, deck_axis, where, node_ids)
        n, m = s_values.size, omega.size
        arrays = {name: _as_shape_matrix(v, name, n, m, where) for name, v in zip(COMPONENTS, (h, p, alpha))}
        _nonzero_shapes(arrays, labels, where)
        order = np.argsort(s_values, kind="stable")
        duplicates = np.flatnonzero(np.diff(s_values[order]) <= 0)
        if duplicates.size:
            a, b = order[duplicates[0]], order[duplicates[0] + 1]
            raise ModesDataError(f"{where}: stations {a} and {b} have the same s = {s_values[a]:g}")
        if (mass is None) != (inertia is None):
            raise ModesDataError(f"{where}: give both mass and inertia per length, or neither")
        per_station = {}
        for name, value in (("mass", mass), ("inertia", inertia)):
            if value is not None:
                values = _as_vector(value, name, where, nonnegative=True)
                if values.size not in (1, n):
                    raise ModesDataError(f"{where}: {name} has {values.size} values for {n} stations")
                per_station[name] = np.broadcast_to(values, (n,)).copy()
        deck = DeckShapes(
            s=s_values, deck=np.zeros(n, dtype=int), xyz=points,
            node=None if node_ids is None else np.asarray(node_ids),
            **arrays, **per_station,
        )
        aero = None
        if derivatives is not None:
            def project(kind):
                rule = integration if kind == "consistent" else "trapezoid"
                return [AeroTerm(derivatives, B, strip_integral(_section_basis(B), deck, rule))]
            aero = _CachedAero(project)
        meta = {"source": "deck samples", "integration": integration, **(metadata or {})}
        return cls(omega, generalized_mass, B_ref=B, deck_shapes=deck, aero=aero, labels=labels, metadata=meta)

    @classmethod
    def from_assembly(cls, asm, omega, shapes, *, labels=None, B_ref: float | None = None) -> "Modes":
        r"""Modes of flutterlab's FE model: ``shapes`` (n, m) mass-normalized, reduced DOFs.

        Generalized masses are one; the modal bases are :math:`\Phi^T A_i \Phi` for
        each of ``asm.aero_terms(kind)`` (18 sparse (n, n) per deck), projected once
        per kind and cached.  Deck shapes come from ``asm.deck_stations()`` and
        ``asm.deck_section_matrix(node)`` (:func:`flutterlab.conventions.nodal_section_matrix`)
        applied to ``asm.expand(shapes)``.  ``B_ref`` defaults to ``asm.B_ref`` when the
        assembly has one, else to the width of its first deck.
        """
        where = "Modes.from_assembly"
        phi = np.asarray(shapes, dtype=float)
        omega = _as_vector(omega, "omega", where, positive=True)
        if phi.ndim != 2 or phi.shape[1] != omega.size:
            raise ModesDataError(f"{where}: shapes has shape {phi.shape}; expected (n_dofs, {omega.size})")
        deck = _assembly_deck_shapes(asm, phi)

        def project(kind):
            terms = []
            for term in asm.aero_terms(kind):
                right = np.stack([np.asarray(A @ phi) for A in term.basis])  # (18, n, m)
                terms.append(AeroTerm(term.derivatives, term.B, np.einsum("am,ian->imn", phi, right)))
            return terms

        aero = _CachedAero(project)
        if B_ref is None:
            B_ref = getattr(asm, "B_ref", None)
        if B_ref is None:  # no deck: the modes are fine, they just have no aerodynamics
            first = aero.terms("consistent")
            B_ref = first[0].B if first else None
        return cls(
            omega, np.ones(omega.size), B_ref=B_ref, deck_shapes=deck, aero=aero, labels=labels,
            shapes=phi, metadata={"source": "flutterlab.fem"},
        )

    # -- files -----------------------------------------------------------------------------

    @classmethod
    def from_json(cls, path, derivatives=None, *, integration: str = "trapezoid") -> "Modes":
        """Modes sampled at deck nodes from a JSON file (format of data/modes/full_bridge_modes.json).

        ``{"B": ..., "deck_nodes": [{"id", "x", "y", "z"}, ...], "modes": [{"mode", "omega",
        "generalized_mass", "h": [...], "p": [...], "alpha": [...]}, ...]}``; optional
        "description", "rho", "damping_ratio" and "labels" go to ``metadata``/labels.  The
        stations are the deck nodes in file order; s is the length along them.
        """
        where, fields = read_deck_samples(path)
        try:
            return cls.from_deck_samples(derivatives=derivatives, integration=integration, **fields)
        except FlutterlabError as error:
            text = str(error)  # the file's words, not the constructor's name
            text = text[len("Modes.from_deck_samples: "):] if text.startswith("Modes.from_deck_samples: ") else text
            raise type(error)(f"{where}: {text}") from None

    @classmethod
    def section_from_json(cls, path, derivatives=None) -> "Modes":
        """A section model from JSON (format of data/modes/section_model.json).

        ``{"B", "mass": {"h", "alpha", ["p"]}, "omega": {"h", "alpha", ["p"]}}`` per metre of
        deck (``mass.alpha`` is the mass moment of inertia); a "p" entry makes it 3-DOF.
        """
        return cls.section(derivatives=derivatives, **read_section_model(path))


def _column(frame: pd.DataFrame, *names):
    for name in names:
        if name in frame.columns:
            return frame[name].to_numpy()
    return None


def _assembly_deck_shapes(asm, phi: np.ndarray) -> DeckShapes:
    """h, p, alpha of each mode at the deck stations of a flutterlab assembly."""
    stations = asm.deck_stations()
    full = np.asarray(asm.expand(phi))
    node = _column(stations, "node", "node_id")
    values = np.zeros((3, len(stations), phi.shape[1]))
    section = getattr(asm, "deck_section_matrices", None)
    for k, node_id in enumerate(node):
        first = asm.dof_index(node_id, "ux")
        S = section[k] if section is not None else np.asarray(asm.deck_section_matrix(node_id))
        values[:, k, :] = S @ full[first:first + 6, :]
    deck = _column(stations, "deck", "deck_index")
    xyz = stations[["x", "y", "z"]].to_numpy(dtype=float) if {"x", "y", "z"} <= set(stations.columns) else None
    mass, inertia = _column(stations, "mass"), _column(stations, "inertia")
    return DeckShapes(
        s=stations["s"].to_numpy(dtype=float), h=values[0], p=values[1], alpha=values[2],
        deck=np.zeros(len(stations), dtype=int) if deck is None else np.asarray(deck),
        node=np.asarray(node), xyz=xyz,
        mass=None if mass is None or inertia is None else np.asarray(mass, dtype=float),
        inertia=None if mass is None or inertia is None else np.asarray(inertia, dtype=float),
    )
