"""Paths of the shipped data files the tests read (data/README.md says where each comes from)."""

from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data"
FULL_BRIDGE_MODES = DATA / "modes" / "full_bridge_modes.json"
SECTION_MODEL = DATA / "modes" / "section_model.json"
BB3 = DATA / "derivatives" / "bb3_derivatives.csv"
STOREBAELT = DATA / "derivatives" / "storebaelt_derivatives.csv"
CANTILEVER = DATA / "models" / "cantilever_airfoil.json"
THREE_SPAN = DATA / "models" / "three_span_cable_stayed.json"
