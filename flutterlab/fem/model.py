r"""The structural model: nodes, space beams, cables, rigid links, masses, supports.

A :class:`Model` is a plain description; nothing is computed until
:meth:`Model.assemble` (see :mod:`flutterlab.fem.assembly`), whose result is
cached until the model changes.  Units are SI throughout (m, N, kg, s).

Every node has six global degrees of freedom ``ux uy uz rx ry rz``
(:data:`flutterlab.conventions.NODE_DOFS`).  A beam's local axes follow
:func:`flutterlab._generated.local_axes`: local ``x`` from the first node to the
second, local ``z`` in the plane of ``x`` and the element's ``up`` vector (on
its side), ``y = z x x``.

**Which second moment bends the deck vertically.**  With ``up`` vertical (the
default ``(0, 0, 1)``) and the deck along global ``x``, vertical bending is
bending in the local ``x-z`` plane, i.e. about the local ``y`` axis, so it is
governed by ``I_y`` -- :attr:`Section.I_vertical`.  Lateral bending (in the
local ``x-y`` plane, about local ``z``) is governed by ``I_z`` --
:attr:`Section.I_lateral`.  The paper (Vu et al., Tables 1 and 4) uses a local
frame whose ``Y`` axis is vertical and therefore writes the *opposite* names:
its "vertical bending stiffness ``EI_z``" is our ``E * I_vertical`` (= ``E I_y``
here) and its "lateral ``EI_y``" is our ``E * I_lateral``.
"""

from __future__ import annotations

import copy
import warnings
from dataclasses import dataclass, fields

import numpy as np

from ..conventions import NODE_DOFS
from .. import _validate
from ..errors import FlutterlabWarning, ModelError
from .cable import TENSION_LOCATIONS
from .checks import node_id as _node_id
from .checks import positive_number as _positive

#: Local end DOFs that may be released in a beam (local axes; 1 = first node, 2 = second).
RELEASABLE = ("ux1", "rx1", "ry1", "rz1", "ux2", "rx2", "ry2", "rz2")
_LOCAL_INDEX = {"ux1": 0, "rx1": 3, "ry1": 4, "rz1": 5, "ux2": 6, "rx2": 9, "ry2": 10, "rz2": 11}


def _vector3(value, name: str, where: str, limit: float = _validate.ABSURD) -> np.ndarray:
    if isinstance(value, (str, dict)) or _validate.shape(value) != (3,):
        raise ModelError(f"{where}: {name} must be three numbers, got {_validate.show(value)}")
    return _validate.numbers_array(value, name, where, ModelError, limit=limit)


@dataclass(frozen=True)
class Section:
    """Properties of a space-beam cross-section (SI units, per unit length where stated).

    Parameters
    ----------
    E, G : Young's and shear moduli [Pa].
    area : cross-section area A [m^2] (axial stiffness E*area).
    I_vertical : second moment about the local y axis, ``I_y`` [m^4]: bending in
        the local x-z plane, i.e. *vertical* bending of a deck whose ``up`` is
        vertical.  The paper's Tables 1 and 4 call this stiffness ``EI_z``.
    I_lateral : second moment about the local z axis, ``I_z`` [m^4]: bending in
        the local x-y plane (lateral for a deck).  The paper's ``EI_y``.
    J : torsion constant [m^4] (torsional stiffness G*J, the paper's ``GJ_x``).
    mass : mass per unit length m [kg/m] (zero allowed: a massless member).
    mass_inertia : mass moment of inertia per unit length about the element
        axis, I_m [kg m^2/m] (zero allowed).

    All eight are required; a missing, non-finite or negative value (or a zero
    stiffness) raises :class:`~flutterlab.errors.ModelError`.
    """

    E: float = None
    G: float = None
    area: float = None
    I_vertical: float = None
    I_lateral: float = None
    J: float = None
    mass: float = None
    mass_inertia: float = None

    def __post_init__(self):
        # every property is required (a forgotten mass must not silently mean zero)
        for field in fields(self):
            massless_allowed = field.name in ("mass", "mass_inertia")
            value = _positive(getattr(self, field.name), field.name, "Section", allow_zero=massless_allowed)
            object.__setattr__(self, field.name, value)

    @property
    def I_y(self) -> float:
        """Second moment about local y (= :attr:`I_vertical`)."""
        return self.I_vertical

    @property
    def I_z(self) -> float:
        """Second moment about local z (= :attr:`I_lateral`)."""
        return self.I_lateral

    def to_dict(self) -> dict[str, float]:
        return {field.name: getattr(self, field.name) for field in fields(self)}


class Deck:
    """An aerodynamic deck: width ``B``, flutter derivatives, mean-wind direction.

    Beam elements created with ``deck=`` this object carry the self-excited forces
    of Eq. (1) with these derivatives.  ``wind`` is the mean-wind direction in
    global axes (it must not be parallel to the deck axis; checked at assembly).
    ``derivatives`` is a :class:`flutterlab.derivatives.FlutterDerivatives` (or
    ``None`` for a model used only for modal analysis); ``source`` records where
    it came from (a CSV path or ``"theodorsen"``) for :func:`flutterlab.fem.write_model`.
    """

    def __init__(self, B, derivatives=None, wind=(0.0, 1.0, 0.0), name: str | None = None,
                 source: str | None = None):
        self.B = _positive(B, "B (deck width)", f"Deck {name or ''}".strip())
        if derivatives is not None and not callable(getattr(derivatives, "evaluate", None)):
            hint = " (read the file with FlutterDerivatives.from_csv(path))" if isinstance(derivatives, str) else ""
            raise ModelError(f"Deck {name or ''}: derivatives must be a FlutterDerivatives or None, got "
                             f"{type(derivatives).__name__} {_validate.show(derivatives)}{hint}".replace("Deck :", "Deck:"))
        self.derivatives = derivatives
        self.wind = _vector3(wind, "wind", f"Deck {name or ''}".strip())
        if np.linalg.norm(self.wind) == 0:
            raise ModelError(f"Deck {name or ''}: the wind direction has zero length".strip())
        self.name = name
        self.source = source

    def __repr__(self) -> str:
        return f"Deck(B={self.B}, wind={tuple(self.wind)}, name={self.name!r})"


@dataclass
class Beam:
    """A two-node space beam (Euler-Bernoulli, consistent mass)."""

    id: int
    nodes: tuple[int, int]
    section: Section
    up: np.ndarray
    deck: Deck | None = None
    releases: tuple[str, ...] = ()


@dataclass
class Cable:
    """A two-node elastic catenary cable in its dead-load state (see :mod:`flutterlab.fem.cable`)."""

    id: int
    nodes: tuple[int, int]
    area: float
    E: float
    mass: float
    tension: float
    tension_at: str = "mean"


@dataclass
class PointMass:
    node: int
    mass: float
    inertia: tuple[float, float, float]


def parse_dofs(dofs, where: str) -> tuple[str, ...]:
    """``"all"``, ``"ux uz"``, ``["ux", "uz"]`` -> a tuple of names from NODE_DOFS."""
    if isinstance(dofs, str):
        names = NODE_DOFS if dofs.strip().lower() == "all" else tuple(dofs.replace(",", " ").split())
    elif isinstance(dofs, (list, tuple)):
        names = tuple(dofs)
    else:
        raise ModelError(f"{where}: dofs must be 'all' or DOF names such as 'ux uz', got {_validate.show(dofs)}")
    unknown = [name for name in names if name not in NODE_DOFS]
    if unknown or not names:
        raise ModelError(f"{where}: unknown DOF name(s) {unknown or names!r}; use 'all' or some of {' '.join(NODE_DOFS)}")
    return tuple(name for name in NODE_DOFS if name in names)


class Model:
    """A three-dimensional frame model (see the module docstring for the axes).

    Plain data: build it with :meth:`add_node`, :meth:`add_beam`, :meth:`add_cable`,
    :meth:`add_rigid_link`, :meth:`add_mass` and :meth:`fix`, or read it with
    :func:`flutterlab.fem.read_model`.  :func:`flutterlab.fem.assemble` validates it and
    returns the sparse system (:class:`flutterlab.fem.assembly.Assembly`).
    """

    def __init__(self, gravity=(0.0, 0.0, -9.81)):
        self.nodes: dict[int, np.ndarray] = {}
        self.elements: dict[int, Beam | Cable] = {}
        self.rigid_links: dict[int, int] = {}  # slave -> master
        self.masses: list[PointMass] = []
        self.supports: dict[int, set[str]] = {}
        self.gravity = _vector3(gravity, "gravity", "Model")
        self._assembly = None
        self._last_node = 0
        self._last_element = 0

    # -- building ---------------------------------------------------------------
    def _changed(self):
        self._assembly = None

    def add_node(self, x, y, z, id: int | None = None) -> int:
        """Add a node at ``(x, y, z)`` [m]; returns its id (1, 2, ... unless ``id`` is given)."""
        if id is None:
            id = self._last_node + 1
        if isinstance(id, bool) or not isinstance(id, (int, np.integer)) or id < 1:
            raise ModelError(f"node id must be a positive integer, got {_validate.show(id)}")
        id = int(id)
        if id in self.nodes:
            raise ModelError(f"node {id} already exists")
        self.nodes[id] = np.array([_validate.number(value, axis, f"node {id}: coordinates", ModelError,
                                                    _validate.ABSURD_COORDINATE)
                                   for value, axis in zip((x, y, z), "xyz")])
        self._last_node = max(self._last_node, id)
        self._changed()
        return id

    def _next_element_id(self, id):
        if id is None:
            id = self._last_element + 1
        elif isinstance(id, bool) or not isinstance(id, (int, np.integer)) or id < 1:
            raise ModelError(f"element id must be a positive integer, got {_validate.show(id)}")
        elif int(id) in self.elements:
            raise ModelError(f"element {id} already exists")
        return int(id)

    def _store(self, element) -> int:
        pairs = self.__dict__.setdefault("_pairs", {})  # (kind, node pair) -> first element id
        key = (type(element).__name__, frozenset(element.nodes))
        if key in pairs and pairs[key] in self.elements:
            kind = key[0].lower()
            warnings.warn(f"element {element.id} ({kind}) joins nodes {element.nodes[0]} and {element.nodes[1]}, as "
                          f"element {pairs[key]} does: a duplicate doubles their stiffness, mass and any "
                          f"aerodynamic forces", FlutterlabWarning, stacklevel=3)
        pairs.setdefault(key, element.id)
        self.elements[element.id] = element
        self._last_element = max(self._last_element, element.id)
        self._changed()
        return element.id

    def _check_nodes(self, nodes, where: str) -> tuple[int, int]:
        n1, n2 = (_node_id(node, where, self.nodes) for node in nodes)
        if n1 == n2:
            raise ModelError(f"{where}: both ends are node {n1}")
        if np.linalg.norm(self.nodes[n2] - self.nodes[n1]) == 0.0:
            raise ModelError(f"{where}: zero length (nodes {n1} and {n2} coincide)")
        return n1, n2

    def add_beam(self, n1, n2, section: Section, up=(0.0, 0.0, 1.0), deck: Deck | None = None,
                 releases=(), id: int | None = None) -> int:
        """Add a space beam from node ``n1`` to ``n2``; returns the element id.

        ``up`` fixes the local axes (local z in the plane of the axis and ``up``).
        ``deck`` makes it an aerodynamic deck element.  ``releases`` frees end
        actions in local axes, e.g. ``"ry2 rz2"`` for a hinge at the second end
        (the released DOFs are condensed out of the element, see
        :func:`flutterlab.fem.assembly.condense_releases`).
        """
        id = self._next_element_id(id)
        where = f"element {id} (beam)"
        n1, n2 = self._check_nodes((n1, n2), where)
        if not isinstance(section, Section):
            raise ModelError(f"{where}: section must be a flutterlab Section, got {type(section).__name__}")
        up = _vector3(up, "up", where)
        if not np.any(up):
            raise ModelError(f"{where}: the orientation vector up has zero length")
        axis = self.nodes[n2] - self.nodes[n1]
        cross = np.linalg.norm(np.cross(axis, up))
        if cross <= 1e-9 * np.linalg.norm(axis) * max(np.linalg.norm(up), 1e-300):
            raise ModelError(f"{where}: the orientation vector up={_validate.show(tuple(up))} is parallel to the "
                             f"element axis")
        if deck is not None and not isinstance(deck, Deck):
            raise ModelError(f"{where}: deck must be a flutterlab Deck, got {type(deck).__name__}")
        if not isinstance(releases, (str, list, tuple)):
            raise ModelError(f"{where}: releases must be names such as 'ry2 rz2', got {_validate.show(releases)}")
        releases = tuple(releases.replace(",", " ").split()) if isinstance(releases, str) else tuple(releases)
        bad = [name for name in releases if name not in RELEASABLE]
        if bad:
            raise ModelError(f"{where}: unknown release(s) {bad}; use some of {' '.join(RELEASABLE)}")
        return self._store(Beam(id, (n1, n2), section, up, deck, releases))

    def add_cable(self, n1, n2, area, E, tension, mass=None, weight=None, tension_at="mean",
                  id: int | None = None) -> int:
        """Add an elastic catenary cable between nodes ``n1`` and ``n2``; returns the element id.

        ``area`` [m^2] and ``E`` [Pa] give the axial stiffness; the self weight is
        ``mass`` per unit length [kg/m] or ``weight`` per unit length [N/m]
        (``weight = mass * |g|``); ``tension`` [N] is the dead-load tension, an
        input (the paper's examples assume the dead-load state is known).
        ``tension_at`` says where it is given; see :mod:`flutterlab.fem.cable`.
        """
        id = self._next_element_id(id)
        where = f"element {id} (cable)"
        n1, n2 = self._check_nodes((n1, n2), where)
        area = _positive(area, "area", where)
        E = _positive(E, "E", where)
        tension = _positive(tension, "tension", where)
        g = float(np.linalg.norm(self.gravity))
        if mass is None and weight is None:
            raise ModelError(f"{where}: give the cable's mass (kg/m) or weight (N/m) per unit length")
        if mass is not None and weight is not None:
            raise ModelError(f"{where}: give either mass or weight per unit length, not both")
        if mass is None:
            weight = _positive(weight, "weight", where, allow_zero=True)
            if g == 0 and weight > 0:
                raise ModelError(f"{where}: a weight needs a non-zero gravity to give a mass")
            mass = weight / g if g else 0.0
        mass = _positive(mass, "mass", where, allow_zero=True)
        _validate.choice(tension_at, tuple(TENSION_LOCATIONS), "tension_at", ModelError, where)
        return self._store(Cable(id, (n1, n2), area, E, mass, tension, str(tension_at)))

    def add_rigid_link(self, master, slave) -> None:
        """Tie ``slave`` to ``master`` rigidly: ``u_s = u_m + theta_m x (x_s - x_m)``, ``theta_s = theta_m``."""
        where = f"rigid link {_validate.show(master)}->{_validate.show(slave)}"
        master, slave = (_node_id(node, where, self.nodes) for node in (master, slave))
        if master == slave:
            raise ModelError(f"{where}: a node cannot be linked to itself")
        if slave in self.rigid_links:
            raise ModelError(f"{where}: node {slave} is already the slave of node {self.rigid_links[slave]}")
        self.rigid_links[slave] = master
        self._changed()

    def add_mass(self, node, mass, inertia=(0.0, 0.0, 0.0)) -> None:
        """Add a point mass [kg] and rotary inertias ``(Ixx, Iyy, Izz)`` [kg m^2] (global axes) at ``node``."""
        where = f"mass at node {_validate.show(node)}"
        node = _node_id(node, where, self.nodes)
        mass = _positive(mass, "mass", where, allow_zero=True)
        inertia = tuple(_positive(value, name, where, allow_zero=True)
                        for value, name in zip(_vector3(inertia, "inertia", where), ("Ixx", "Iyy", "Izz")))
        self.masses.append(PointMass(int(node), mass, inertia))
        self._changed()

    def fix(self, node, dofs="all") -> None:
        """Restrain DOFs of ``node``: ``"all"`` or a subset of ``"ux uy uz rx ry rz"``."""
        where = f"support at node {_validate.show(node)}"
        node = _node_id(node, where, self.nodes)
        self.supports.setdefault(node, set()).update(parse_dofs(dofs, where))
        self._changed()

    # -- queries ---------------------------------------------------------------
    @property
    def beams(self) -> list[Beam]:
        return [element for element in self.elements.values() if isinstance(element, Beam)]

    @property
    def cables(self) -> list[Cable]:
        return [element for element in self.elements.values() if isinstance(element, Cable)]

    @property
    def decks(self) -> list[Deck]:
        """The distinct Deck objects, in the order their first element was added."""
        found: list[Deck] = []
        for beam in self.beams:
            if beam.deck is not None and all(beam.deck is not deck for deck in found):
                found.append(beam.deck)
        return found

    def with_derivatives(self, derivatives) -> "Model":
        """A copy of the model whose decks carry other flutter derivatives: one set for every
        deck, or a list of one per deck (in :attr:`decks` order).  Studies over derivative tables
        (:mod:`flutterlab.sensitivity`, :mod:`flutterlab.uncertainty`) re-run copies, not the original."""
        # the cached assembly (with its factorizations) is not copied but rebuilt on demand
        clone = copy.deepcopy(self, memo={id(self._assembly): None})
        decks = clone.decks
        sets = list(derivatives) if isinstance(derivatives, (list, tuple)) else [derivatives] * len(decks)
        if len(sets) != len(decks):
            raise ModelError(f"with_derivatives: {len(sets)} derivative sets for {len(decks)} decks")
        for deck, d in zip(decks, sets):
            deck.derivatives = d
        clone._changed()
        return clone

    def __repr__(self) -> str:
        return (f"Model({len(self.nodes)} nodes, {len(self.beams)} beams, {len(self.cables)} cables, "
                f"{len(self.rigid_links)} rigid links, {len(self.masses)} masses, "
                f"{len(self.supports)} supported nodes)")
