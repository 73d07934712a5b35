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


def turned_in_plan(model_file, folder) -> Path:
    """The model of ``model_file`` turned by 90 degrees in plan (x, y -> -y, x), with every direction it
    gives in global axes: supports' DOFs, elements' up, decks' wind, point masses' rotary inertia; a
    deck's derivative table by its absolute path.  The same structure, laid along y (a deck along x), so
    every result in the deck's own axes must be the same.  Written to ``folder``; returns its path."""
    model_file = Path(model_file)
    data = json.loads(model_file.read_text())
    for node in data["nodes"]:
        node["x"], node["y"] = -node["y"], node["x"]
    for deck in data["decks"].values():
        wind = deck.get("wind", [0, 1, 0])
        deck["wind"] = [-wind[1], wind[0], wind[2]]
        if deck.get("derivatives") not in (None, "theodorsen"):
            deck["derivatives"] = str((model_file.parent / deck["derivatives"]).resolve())
    turned = {"ux": "uy", "uy": "ux", "rx": "ry", "ry": "rx", "uz": "uz", "rz": "rz"}
    for support in data["supports"]:
        support["dofs"] = " ".join(turned[dof] for dof in support["dofs"].split())
    for element in data["elements"]:
        if element.get("up") is not None:
            up = element["up"]
            element["up"] = [-up[1], up[0], up[2]]
    for mass in data.get("masses", []):
        if mass.get("inertia") is not None:
            inertia = mass["inertia"]
            mass["inertia"] = [inertia[1], inertia[0], inertia[2]]
    path = Path(folder) / f"{model_file.stem}_along_y.json"
    path.write_text(json.dumps(data))
    return path
