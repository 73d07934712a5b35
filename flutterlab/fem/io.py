"""Models as JSON files: :func:`read_model` and :func:`write_model`.

The schema is documented in data/README.md ("Model JSON schema").  Only JSON is
read (no pickle, no eval).  Every error names the file and the entry, e.g.
``bridge.json: elements[12]: element 13 (beam): node 99 does not exist``.
Decks refer to their flutter derivatives by a CSV path (relative to the JSON
file) or by ``"theodorsen"`` (the thin-airfoil derivatives).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from .. import _validate
from ..derivatives import FlutterDerivatives
from ..errors import FlutterlabError, ModelError
from .model import Beam, Cable, Deck, Model, Section

FORMAT = "flutterlab-model"
VERSION = 1
_TOP_KEYS = {"format", "version", "description", "units", "gravity", "nodes", "sections", "decks",
             "elements", "rigid_links", "masses", "supports", "notes"}
_SECTION_KEYS = {"E", "G", "area", "I_vertical", "I_lateral", "J", "mass", "mass_inertia"}
_BEAM_KEYS = {"id", "type", "nodes", "section", "up", "deck", "releases"}
_CABLE_KEYS = {"id", "type", "nodes", "area", "E", "mass", "weight", "tension", "tension_at"}


class _Context:
    """Prefixes error messages with the file name and the entry."""

    def __init__(self, path: Path):
        self.path = path

    def error(self, where: str, message: str) -> ModelError:
        return ModelError(f"{self.path}: {where}: {message}")

    def run(self, where: str, function, *args, **kwargs):
        try:
            return function(*args, **kwargs)
        except FlutterlabError as error:
            raise self.error(where, str(error)) from None

    def obj(self, value, where: str, allowed: set[str], required: set[str]) -> dict:
        if not isinstance(value, dict):
            raise self.error(where, f"expected an object, got {type(value).__name__}")
        _validate.known_keys(value, allowed, where, lambda message: ModelError(f"{self.path}: {message}"))
        missing = sorted(required - set(value))
        if missing:
            raise self.error(where, f"missing key(s) {missing}")
        return value

    def items(self, data: dict, key: str):
        value = data.get(key, [])
        if not isinstance(value, list):
            raise self.error(key, f"expected a list, got {type(value).__name__}")
        return list(enumerate(value))


def _load_derivatives(spec, base: Path, where: str, ctx: _Context, table_rules: dict):
    """A FlutterDerivatives from ``"theodorsen"`` or a CSV path relative to the JSON file, read with
    ``table_rules`` (``missing``, ``extrapolate``: :meth:`FlutterDerivatives.from_csv`)."""
    if spec is None:
        return None
    if not isinstance(spec, str):
        raise ctx.error(where, f"derivatives must be a CSV path or 'theodorsen', got {spec!r}")
    if spec.strip().lower() == "theodorsen":
        return ctx.run(where, FlutterDerivatives.theodorsen)
    path = (base / spec).resolve()
    if not path.is_file():
        raise ctx.error(where, f"derivatives file {spec!r} not found (looked for {path})")
    return ctx.run(where, FlutterDerivatives.from_csv, path, **table_rules)


def read_model(path, missing="error", extrapolate="raise") -> Model:
    """Read a :class:`Model` from a JSON file (schema in data/README.md).

    ``missing`` and ``extrapolate`` apply to the derivative tables the decks name, as in
    :meth:`FlutterDerivatives.from_csv`: absent columns refused or taken as zero, and the rule
    beyond a table's measured K (the thin-airfoil ``"theodorsen"`` needs neither)."""
    where, data = _validate.read_json(path, "read_model", ModelError, "a model file")
    path = Path(where)
    ctx = _Context(path)
    ctx.obj(data, "top level", _TOP_KEYS, {"nodes", "elements"})
    if data.get("format", FORMAT) != FORMAT:
        raise ctx.error("format", f"expected {FORMAT!r}, got {data['format']!r}")
    if not _validate.is_integer(data.get("version", VERSION)) or data.get("version", VERSION) != VERSION:
        raise ctx.error("version", f"this flutterlab reads version {VERSION}, got {data['version']!r}")
    model = ctx.run("gravity", Model, gravity=data.get("gravity", (0.0, 0.0, -9.81)))
    _read_nodes(model, data, ctx)
    sections = _read_sections(data, ctx)
    decks = _read_decks(data, path.parent, ctx, {"missing": missing, "extrapolate": extrapolate})
    _read_elements(model, data, sections, decks, ctx)
    for k, entry in ctx.items(data, "rigid_links"):
        where = f"rigid_links[{k}]"
        ctx.obj(entry, where, {"master", "slave"}, {"master", "slave"})
        ctx.run(where, model.add_rigid_link, entry["master"], entry["slave"])
    for k, entry in ctx.items(data, "masses"):
        where = f"masses[{k}]"
        ctx.obj(entry, where, {"node", "mass", "inertia"}, {"node", "mass"})
        ctx.run(where, model.add_mass, entry["node"], entry["mass"], entry.get("inertia", (0.0, 0.0, 0.0)))
    for k, entry in ctx.items(data, "supports"):
        where = f"supports[{k}]"
        ctx.obj(entry, where, {"node", "dofs"}, {"node"})
        ctx.run(where, model.fix, entry["node"], entry.get("dofs", "all"))
    model.source = path
    return model


def _read_nodes(model: Model, data: dict, ctx: _Context):
    for k, entry in ctx.items(data, "nodes"):
        where = f"nodes[{k}]"
        ctx.obj(entry, where, {"id", "x", "y", "z"}, {"x", "y", "z"})
        node_id = entry.get("id")
        if node_id is not None and not (isinstance(node_id, int) and not isinstance(node_id, bool)):
            raise ctx.error(where, f"id must be an integer, got {node_id!r}")
        ctx.run(where, model.add_node, entry["x"], entry["y"], entry["z"], id=node_id)


def _read_sections(data: dict, ctx: _Context) -> dict[str, Section]:
    sections = data.get("sections", {})
    if not isinstance(sections, dict):
        raise ctx.error("sections", "expected an object of named sections")
    out = {}
    for name, entry in sections.items():
        where = f"sections[{name!r}]"
        ctx.obj(entry, where, _SECTION_KEYS, _SECTION_KEYS - {"mass", "mass_inertia"})
        out[name] = ctx.run(where, Section, **entry)
    return out


def _read_decks(data: dict, base: Path, ctx: _Context, table_rules: dict) -> dict[str, Deck]:
    decks = data.get("decks", {})
    if not isinstance(decks, dict):
        raise ctx.error("decks", "expected an object of named decks")
    out = {}
    for name, entry in decks.items():
        where = f"decks[{name!r}]"
        ctx.obj(entry, where, {"B", "derivatives", "wind"}, {"B"})
        derivatives = _load_derivatives(entry.get("derivatives"), base, where, ctx, table_rules)
        source = entry.get("derivatives")
        if source is not None and source.strip().lower() != "theodorsen":
            source = str((base / source).resolve())  # absolute, so to_json can write it relative anywhere
        out[name] = ctx.run(where, Deck, entry["B"], derivatives, entry.get("wind", (0.0, 1.0, 0.0)),
                            name=name, source=source)
    return out


def _read_elements(model, data, sections, decks, ctx):
    for k, entry in ctx.items(data, "elements"):
        where = f"elements[{k}]"
        if not isinstance(entry, dict):
            raise ctx.error(where, f"expected an object, got {type(entry).__name__}")
        kind = entry.get("type")
        if kind == "beam":
            ctx.obj(entry, where, _BEAM_KEYS, {"type", "nodes", "section"})
            nodes = _two_nodes(entry, where, ctx)
            section = entry["section"]
            if not isinstance(section, str):
                raise ctx.error(where, f"section must be the name of a section, got {_validate.show(section)}")
            if section not in sections:
                raise ctx.error(where, f"section {section!r} is not defined in 'sections'"
                                       f"{_validate.nearest(section, sections)}")
            deck = entry.get("deck")
            if deck is not None and not isinstance(deck, str):
                raise ctx.error(where, f"deck must be the name of a deck, got {_validate.show(deck)}")
            if deck is not None and deck not in decks:
                raise ctx.error(where, f"deck {deck!r} is not defined in 'decks'{_validate.nearest(deck, decks)}")
            ctx.run(where, model.add_beam, *nodes, sections[section], up=entry.get("up", (0.0, 0.0, 1.0)),
                    deck=decks.get(deck), releases=entry.get("releases", ()), id=entry.get("id"))
        elif kind == "cable":
            ctx.obj(entry, where, _CABLE_KEYS, {"type", "nodes", "area", "E", "tension"})
            nodes = _two_nodes(entry, where, ctx)
            ctx.run(where, model.add_cable, *nodes, entry["area"], entry["E"], entry["tension"],
                    mass=entry.get("mass"), weight=entry.get("weight"),
                    tension_at=entry.get("tension_at", "mean"), id=entry.get("id"))
        else:
            raise ctx.error(where, f"type must be 'beam' or 'cable', got {kind!r}"
                                   f"{_validate.nearest(kind, ('beam', 'cable')) if isinstance(kind, str) else ''}")


def _two_nodes(entry, where, ctx):
    nodes = entry["nodes"]
    if not isinstance(nodes, list) or len(nodes) != 2:
        raise ctx.error(where, f"nodes must be a list of two node ids, got {nodes!r}")
    return nodes


# ------------------------------------------------------------------ writing

def _number(value: float):
    value = float(value)
    return int(value) if value.is_integer() and abs(value) < 2**53 else value


def model_to_dict(model: Model, base: Path | None = None, description: str | None = None) -> dict:
    """The JSON-ready dictionary of ``model`` (sections and decks named s1, s2, ... / d1, ...)."""
    sections, section_names = {}, {}
    for beam in model.beams:
        key = id(beam.section)
        if key not in section_names:
            name = f"s{len(section_names) + 1}"
            section_names[key] = name
            sections[name] = {k: _number(v) for k, v in beam.section.to_dict().items()}
    decks, deck_names = {}, {}
    for deck in model.decks:
        name = deck.name or f"d{len(deck_names) + 1}"
        if name in decks:
            name = f"{name}_{len(deck_names) + 1}"
        deck_names[id(deck)] = name
        if deck.derivatives is not None and deck.source is None:
            raise ModelError(f"deck {name}: its derivatives have no source (CSV path or 'theodorsen') to write")
        decks[name] = {"B": _number(deck.B), "wind": [_number(v) for v in deck.wind]}
        if deck.source is not None:
            source = str(deck.source)
            if source.strip().lower() != "theodorsen" and base is not None:
                source = os.path.relpath(Path(source).resolve(), base.resolve())
            decks[name]["derivatives"] = source
    elements = []
    for element in model.elements.values():
        if isinstance(element, Beam):
            entry = {"id": element.id, "type": "beam", "nodes": list(element.nodes),
                     "section": section_names[id(element.section)], "up": [_number(v) for v in element.up]}
            if element.deck is not None:
                entry["deck"] = deck_names[id(element.deck)]
            if element.releases:
                entry["releases"] = " ".join(element.releases)
        elif isinstance(element, Cable):
            entry = {"id": element.id, "type": "cable", "nodes": list(element.nodes),
                     "area": _number(element.area), "E": _number(element.E), "mass": _number(element.mass),
                     "tension": _number(element.tension), "tension_at": element.tension_at}
        elements.append(entry)
    data = {"format": FORMAT, "version": VERSION}
    if description:
        data["description"] = description
    data.update({
        "units": "SI (m, N, kg, s)",
        "gravity": [_number(v) for v in model.gravity],
        "nodes": [{"id": node, "x": _number(x), "y": _number(y), "z": _number(z)}
                  for node, (x, y, z) in model.nodes.items()],
        "sections": sections,
        "decks": decks,
        "elements": elements,
        "rigid_links": [{"master": master, "slave": slave} for slave, master in model.rigid_links.items()],
        "masses": [{"node": p.node, "mass": _number(p.mass), "inertia": [_number(v) for v in p.inertia]}
                   for p in model.masses],
        "supports": [{"node": node, "dofs": " ".join(d for d in ("ux", "uy", "uz", "rx", "ry", "rz") if d in dofs)}
                     for node, dofs in model.supports.items()],
    })
    return data


def write_model(model: Model, path, description: str | None = None) -> None:
    """Write ``model`` to ``path`` as JSON (round-trips through :func:`read_model`)."""
    path = Path(_validate.file_path(path, "write_model", ModelError))
    data = model_to_dict(model, path.parent, description)
    try:
        path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    except OSError as error:
        raise ModelError(f"{path}: cannot write the model file ({error.strerror})") from None
