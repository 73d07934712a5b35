"""Paths of the shipped data files the tests read (data/README.md says where each comes from), and
variants of them written for a test."""

import json
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data"
FULL_BRIDGE_MODES = DATA / "modes" / "full_bridge_modes.json"
SECTION_MODEL = DATA / "modes" / "section_model.json"
BB3 = DATA / "derivatives" / "bb3_derivatives.csv"
STOREBAELT = DATA / "derivatives" / "storebaelt_derivatives.csv"
CANTILEVER = DATA / "models" / "cantilever_airfoil.json"
THREE_SPAN = DATA / "models" / "three_span_cable_stayed.json"


def three_span_turned_in_plan(folder) -> Path:
    """The three-span bridge turned by 90 degrees in plan (x, y -> -y, x), its supports', elements' and
    wind's directions with it: the same structure, laid along y.  Written to ``folder``; returns its path."""
    data = json.loads(THREE_SPAN.read_text())
    for node in data["nodes"]:
        node["x"], node["y"] = -node["y"], node["x"]
    for deck in data["decks"].values():
        wind = deck["wind"]
        deck["wind"] = [-wind[1], wind[0], wind[2]]
    turned = {"ux": "uy", "uy": "ux", "rx": "ry", "ry": "rx", "uz": "uz", "rz": "rz"}
    for support in data["supports"]:
        support["dofs"] = " ".join(turned[dof] for dof in support["dofs"].split())
    for element in data["elements"]:
        if element.get("up") is not None:
            up = element["up"]
            element["up"] = [-up[1], up[0], up[2]]
    path = Path(folder) / "three_span_along_y.json"
    path.write_text(json.dumps(data))
    return path
