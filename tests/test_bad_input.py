"""Bad input, as a careless user makes it: every case gives a flutterlab error that says where.

One table per kind of input (derivative CSV, model JSON, modes JSON, section-model JSON, the
public API).  Each case makes one mistake in an otherwise valid input and names the error class
and the words that locate the fault (file, line, column, node, element, mode, parameter).  Every
message must also be short and free of numpy reprs (``np.float64(1.0)``).  A few inputs are
doubtful rather than wrong (an implausible air density): they run, with a FlutterlabWarning.
"""

from __future__ import annotations

import copy
import json
import warnings
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

from flutterlab.flutter import classical
from flutterlab.conventions import DERIVATIVE_NAMES
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import (AnalysisInputError, DerivativeDataError, ExtrapolationError, FlutterlabError,
                               FlutterlabWarning, ModelError, ModeSelectionError, ModesDataError)
from flutterlab.fem import assemble, Deck, modal, Model, read_model, Section
from flutterlab.flutter import direct, multimode
from flutterlab.modes import Modes

DATA = Path(__file__).resolve().parents[1] / "data"
STOREBAELT = DATA / "derivatives" / "storebaelt_derivatives.csv"
FULL_BRIDGE = DATA / "modes" / "full_bridge_modes.json"
SECTION_MODEL = DATA / "modes" / "section_model.json"
#: A message longer than this is not "short and specific".
MAX_MESSAGE = 400


@dataclass(frozen=True)
class Case:
    id: str
    run: Callable[[Path], object]  # gets a fresh tmp_path
    error: type
    words: tuple[str, ...]


def check(case: Case, tmp_path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FlutterlabWarning)
        with pytest.raises(case.error) as info:
            case.run(tmp_path)
    message = str(info.value)
    assert isinstance(info.value, FlutterlabError)
    for word in case.words:
        assert word in message, f"{word!r} not in {message!r}"
    assert "np." not in message and "array(" not in message, message
    assert len(message) <= MAX_MESSAGE, message


# ----------------------------------------------------------------------------- derivative CSV

K_TABLE = (0.2, 0.4, 0.6, 0.8, 1.0, 1.2)


def _csv_rows():
    """A valid table: header (line 1) and one row per K (lines 2..7), every derivative measured."""
    header = ["K", *DERIVATIVE_NAMES]
    rows = [[repr(K)] + [repr(round(0.1 * (i + 1) * K, 6)) for i in range(18)] for K in K_TABLE]
    return header, rows


def csv_case(edit) -> Callable[[Path], object]:
    """Write the valid table after ``edit(header, rows)`` (which may return new text), read it."""
    def run(tmp_path):
        header, rows = _csv_rows()
        text = edit(header, rows)
        if text is None:
            text = "\n".join(",".join(line) for line in [header, *rows]) + "\n"
        path = tmp_path / "bad.csv"
        path.write_text(text) if isinstance(text, str) else path.write_bytes(text)
        return FlutterDerivatives.from_csv(path)
    return run


def cell(row, column, value):
    """Edit: the cell of data row ``row`` (0-based; line row + 2) in ``column``."""
    def edit(header, rows):
        rows[row][header.index(column)] = value
    return edit


def measured_from(column, K_min):
    """Edit: ``column`` measured only at K >= K_min (other cells emptied)."""
    def edit(header, rows):
        for row in rows:
            if float(row[0]) < K_min:
                row[header.index(column)] = ""
    return edit


def _single_point_overlap(header, rows):
    extra = [["1.4"] + ["0.1"] * 18, ["1.6"] + ["0.2"] * 18, ["1.8"] + ["0.3"] * 18]
    for row in rows[:-1]:
        row[header.index("A6")] = ""  # A6 at K = 1.2 .. 1.8, the others at 0.2 .. 1.2
    for row in extra:
        row[1:] = ["" if name != "A6" else row[1] for name in header[1:]]
    rows.extend(extra)


DERIVATIVE_CSV = [
    Case("cell 1e308", csv_case(cell(2, "H1", "1e308")), DerivativeDataError,
         ("bad.csv", "line 4", "'H1'", "absurd magnitude")),
    Case("cell 1e400 overflows", csv_case(cell(0, "A2", "1e400")), DerivativeDataError,
         ("line 2", "'A2'", "overflows")),
    Case("cell -2e7", csv_case(cell(5, "P3", "-2e7")), DerivativeDataError, ("line 7", "'P3'", "absurd")),
    Case("cell text", csv_case(cell(1, "H3", "abc")), DerivativeDataError, ("line 3", "'H3'", "not a number")),
    Case("cell nan written", csv_case(cell(1, "A1", "nan")), DerivativeDataError, ("line 3", "'A1'", "empty")),
    Case("cell inf written", csv_case(cell(3, "H4", "-inf")), DerivativeDataError, ("line 5", "'H4'")),
    Case("cell true", csv_case(cell(0, "H2", "true")), DerivativeDataError, ("line 2", "'H2'", "not a number")),
    Case("abscissa empty", csv_case(cell(2, "K", "")), DerivativeDataError, ("line 4", "'K'", "empty")),
    Case("abscissa zero", csv_case(cell(0, "K", "0")), DerivativeDataError, ("line 2", "'K'", "not positive")),
    Case("abscissa negative", csv_case(cell(4, "K", "-1")), DerivativeDataError, ("line 6", "not positive")),
    Case("abscissa repeated", csv_case(cell(1, "K", "0.2")), DerivativeDataError, ("line 3", "repeats line 2")),
    Case("abscissa absurd", csv_case(cell(0, "K", "1e-9")), DerivativeDataError,
         ("line 2", "'K'", "absurd", "Ured")),
    Case("unknown column h1", csv_case(lambda h, r: h.__setitem__(1, "h1")), DerivativeDataError,
         ("line 1", "column 2", "'h1'", "did you mean 'H1'", "from_zasso")),
    Case("unknown column H7", csv_case(lambda h, r: h.__setitem__(7, "H7")), DerivativeDataError,
         ("column 8", "'H7'")),
    Case("repeated column", csv_case(lambda h, r: h.__setitem__(3, "H1")), DerivativeDataError,
         ("column 4", "'H1' appears twice")),
    Case("two abscissae", csv_case(lambda h, r: h.__setitem__(1, "Ured")), DerivativeDataError,
         ("line 1", "two abscissa columns")),
    Case("no abscissa", csv_case(lambda h, r: "\n".join(",".join(x[1:]) for x in [h, *r])), DerivativeDataError,
         ("line 1", "no abscissa column")),
    Case("short row", csv_case(lambda h, r: r[2].pop() and None), DerivativeDataError, ("line 4", "18 cells", "19 columns")),
    Case("three points", csv_case(measured_from("P5", 0.7)), DerivativeDataError,
         ("column 'P5'", "3 measured point(s)", "at least 4")),
    Case("single point overlap", csv_case(_single_point_overlap), DerivativeDataError,
         ("bad.csv", "single point", "A6")),
    Case("absent derivative", csv_case(lambda h, r: "\n".join(",".join(x[:-1]) for x in [h, *r])),
         DerivativeDataError, ("A6 absent", "missing='zero'")),
    Case("empty file", csv_case(lambda h, r: "# only a comment\n"), DerivativeDataError, ("bad.csv", "empty file")),
    Case("header only", csv_case(lambda h, r: ",".join(h) + "\n"), DerivativeDataError, ("header only",)),
    Case("not UTF-8", csv_case(lambda h, r: b"K,H1\n\xff\xfe,1\n"), DerivativeDataError, ("bad.csv", "UTF-8")),
    Case("semicolon-separated", csv_case(lambda h, r: "\n".join(";".join(x) for x in [h, *r])), DerivativeDataError,
         ("line 1", "semicolon-separated")),
    Case("from_zasso(5)", lambda tmp: FlutterDerivatives.from_zasso(5), DerivativeDataError,
         ("from_zasso", "CSV path or a pandas DataFrame")),
    Case("to_csv into a missing folder", lambda tmp: FlutterDerivatives.from_csv(STOREBAELT).to_csv(tmp / "no" / "x.csv"),
         DerivativeDataError, ("x.csv", "cannot write")),
    Case("to_csv with a 2-D K", lambda tmp: FlutterDerivatives.theodorsen().to_csv(tmp / "x.csv", K=np.ones((2, 3))),
         AnalysisInputError, ("to_csv", "1-D", "(2, 3)")),
    Case("no such file", lambda tmp: FlutterDerivatives.from_csv(tmp / "nowhere.csv"), DerivativeDataError,
         ("nowhere.csv", "no such file")),
    Case("a directory", lambda tmp: FlutterDerivatives.from_csv(tmp), DerivativeDataError, ("directory",)),
    Case("from_csv(5)", lambda tmp: FlutterDerivatives.from_csv(5), DerivativeDataError,
         ("from_csv", "file path", "int 5")),
    Case("missing='maybe'", lambda tmp: FlutterDerivatives.from_csv(STOREBAELT, missing="maybe"),
         DerivativeDataError, ("missing='maybe'",)),
    Case("extrapolate='clip'", lambda tmp: FlutterDerivatives.from_csv(STOREBAELT, extrapolate="clip"),
         DerivativeDataError, ("extrapolate='clip'", "hold")),
]


@pytest.mark.parametrize("case", DERIVATIVE_CSV, ids=lambda c: c.id)
def test_bad_derivative_csv(case, tmp_path):
    check(case, tmp_path)


# ----------------------------------------------------------------------------- model JSON

BASE_MODEL = {
    "format": "flutterlab-model", "version": 1,
    "nodes": [{"id": 1, "x": 0, "y": 0, "z": 0}, {"id": 2, "x": 25, "y": 0, "z": 0},
              {"id": 3, "x": 50, "y": 0, "z": 0}, {"id": 4, "x": 25, "y": 0, "z": 30},
              {"id": 5, "x": 25, "y": 0, "z": -2}],
    "sections": {"deck": {"E": 2.1e11, "G": 8.1e10, "area": 1.0, "I_vertical": 10.0, "I_lateral": 800.0,
                          "J": 5.0, "mass": 2.0e4, "mass_inertia": 5.4e6}},
    "decks": {"airfoil": {"B": 40, "derivatives": "theodorsen", "wind": [0, 1, 0]}},
    "elements": [
        {"id": 1, "type": "beam", "nodes": [1, 2], "section": "deck", "up": [0, 0, 1], "deck": "airfoil"},
        {"id": 2, "type": "beam", "nodes": [2, 3], "section": "deck", "up": [0, 0, 1], "deck": "airfoil"},
        {"id": 3, "type": "cable", "nodes": [4, 3], "area": 0.01, "E": 2.0e11, "mass": 80.0, "tension": 2.0e6},
    ],
    "rigid_links": [{"master": 2, "slave": 5}],
    "masses": [{"node": 5, "mass": 1000, "inertia": [0, 0, 0]}],
    "supports": [{"node": 1, "dofs": "all"}, {"node": 4, "dofs": "all"}],
}


def model_case(edit, assembled=False) -> Callable[[Path], object]:
    def run(tmp_path):
        data = copy.deepcopy(BASE_MODEL)
        text = edit(data)
        path = tmp_path / "bridge.json"
        path.write_text(text if isinstance(text, str) else json.dumps(data))
        model = read_model(path)
        return assemble(model) if assembled else model
    return run


def setter(*keys, value):
    """Edit: ``data[k0][k1]... = value``."""
    def edit(data):
        target = data
        for key in keys[:-1]:
            target = target[key]
        target[keys[-1]] = value
    return edit


def deleter(*keys):
    def edit(data):
        target = data
        for key in keys[:-1]:
            target = target[key]
        del target[keys[-1]]
    return edit


MODEL_JSON = [
    Case("E true", model_case(setter("sections", "deck", "E", value=True)), ModelError,
         ("bridge.json", "sections['deck']", "E must be a number", "bool")),
    Case("E as text", model_case(setter("sections", "deck", "E", value="2.1e11")), ModelError,
         ("sections['deck']", "E must be a number", "text '2.1e11'")),
    Case("E 1e308", model_case(setter("sections", "deck", "E", value=1e308)), ModelError,
         ("sections['deck']", "E = 1e+308", "absurd magnitude")),
    Case("J negative", model_case(setter("sections", "deck", "J", value=-5)), ModelError,
         ("sections['deck']", "J must be finite and positive")),
    Case("section key typo", model_case(lambda d: d["sections"]["deck"].update(I_vert=1.0)), ModelError,
         ("sections['deck']", "unknown key 'I_vert'", "did you mean 'I_vertical'")),
    Case("section key missing", model_case(deleter("sections", "deck", "G")), ModelError,
         ("sections['deck']", "missing key(s) ['G']")),
    Case("top-level typo", model_case(lambda d: d.update(element=[])), ModelError,
         ("top level", "unknown key 'element'", "did you mean 'elements'")),
    Case("node key typo", model_case(lambda d: d["nodes"][2].update(zz=0)), ModelError,
         ("nodes[2]", "unknown key 'zz'")),
    Case("node id true", model_case(setter("nodes", 1, "id", value=True)), ModelError,
         ("nodes[1]", "id must be an integer", "True")),
    Case("node id 2.0", model_case(setter("nodes", 1, "id", value=2.0)), ModelError,
         ("nodes[1]", "id must be an integer", "2.0")),
    Case("node id repeated", model_case(setter("nodes", 2, "id", value=2)), ModelError,
         ("nodes[2]", "node 2 already exists")),
    Case("coordinate 1e200", model_case(setter("nodes", 3, "x", value=1e200)), ModelError,
         ("nodes[3]", "node 4", "x = 1e+200", "absurd magnitude")),
    Case("coordinate as text", model_case(setter("nodes", 2, "y", value="0")), ModelError,
         ("nodes[2]", "node 3", "y must be a number", "text")),
    Case("coordinate NaN", model_case(lambda d: json.dumps(d).replace('"z": -2', '"z": NaN')), ModelError,
         ("bridge.json", "line 1", "NaN is not a number JSON allows")),
    Case("support node 1.0", model_case(setter("supports", 0, "node", value=1.0)), ModelError,
         ("supports[0]", "a node id is an integer", "1.0")),
    Case("support node missing", model_case(setter("supports", 1, "node", value=99)), ModelError,
         ("supports[1]", "node 99 does not exist")),
    Case("support DOF unknown", model_case(setter("supports", 1, "dofs", value="ux uy rw")), ModelError,
         ("supports[1]", "unknown DOF", "rw")),
    Case("support dofs a number", model_case(setter("supports", 1, "dofs", value=6)), ModelError,
         ("supports[1]", "dofs must be")),
    Case("beam node 2.0", model_case(setter("elements", 1, "nodes", value=[2.0, 3])), ModelError,
         ("elements[1]", "element 2 (beam)", "a node id is an integer")),
    Case("beam node missing", model_case(setter("elements", 0, "nodes", value=[1, 99])), ModelError,
         ("elements[0]", "element 1 (beam)", "node 99 does not exist")),
    Case("beam section unknown", model_case(setter("elements", 0, "section", value="dek")), ModelError,
         ("elements[0]", "section 'dek'", "did you mean 'deck'")),
    Case("beam section a list", model_case(setter("elements", 0, "section", value=["deck"])), ModelError,
         ("elements[0]", "section must be the name of a section")),
    Case("beam deck unknown", model_case(setter("elements", 1, "deck", value="airfoyl")), ModelError,
         ("elements[1]", "deck 'airfoyl'", "did you mean 'airfoil'")),
    Case("beam up zero", model_case(setter("elements", 1, "up", value=[0, 0, 0])), ModelError,
         ("elements[1]", "element 2 (beam)", "zero length")),
    Case("beam up parallel", model_case(setter("elements", 1, "up", value=[1, 0, 0])), ModelError,
         ("element 2 (beam)", "up=(1.0, 0.0, 0.0) is parallel")),
    Case("beam release unknown", model_case(setter("elements", 0, "releases", value="ry3")), ModelError,
         ("element 1 (beam)", "unknown release", "ry3")),
    Case("element type typo", model_case(setter("elements", 0, "type", value="bem")), ModelError,
         ("elements[0]", "'bem'", "did you mean 'beam'")),
    Case("element id 1.5", model_case(setter("elements", 2, "id", value=1.5)), ModelError,
         ("elements[2]", "element id must be a positive integer", "1.5")),
    Case("cable tension text", model_case(setter("elements", 2, "tension", value="2e6")), ModelError,
         ("elements[2]", "element 3 (cable)", "tension must be a number")),
    Case("cable tension_at typo", model_case(setter("elements", 2, "tension_at", value="middle")), ModelError,
         ("element 3 (cable)", "tension_at='middle'")),
    Case("cable mass and weight", model_case(lambda d: d["elements"][2].update(weight=785.0)), ModelError,
         ("element 3 (cable)", "not both")),
    Case("mass inertia two values", model_case(setter("masses", 0, "inertia", value=[1, 2])), ModelError,
         ("masses[0]", "mass at node 5", "inertia must be three numbers")),
    Case("mass as text", model_case(setter("masses", 0, "mass", value="1000")), ModelError,
         ("masses[0]", "mass must be a number")),
    Case("rigid link to itself", model_case(setter("rigid_links", 0, "slave", value=2)), ModelError,
         ("rigid_links[0]", "linked to itself")),
    Case("rigid link master 2.0", model_case(setter("rigid_links", 0, "master", value=2.0)), ModelError,
         ("rigid_links[0]", "a node id is an integer")),
    Case("gravity as text", model_case(setter("gravity", value=[0, 0, "-9.81"])), ModelError,
         ("gravity", "must be a number", "text")),
    Case("version true", model_case(setter("version", value=True)), ModelError, ("version", "True")),
    Case("deck B text", model_case(setter("decks", "airfoil", "B", value="40")), ModelError,
         ("decks['airfoil']", "B (deck width) must be a number")),
    Case("deck derivatives missing file", model_case(setter("decks", "airfoil", "derivatives", value="fd.csv")),
         ModelError, ("decks['airfoil']", "'fd.csv' not found")),
    Case("deck derivatives a number", model_case(setter("decks", "airfoil", "derivatives", value=5)), ModelError,
         ("decks['airfoil']", "CSV path or 'theodorsen'")),
    Case("deck wind zero", model_case(setter("decks", "airfoil", "wind", value=[0, 0, 0])), ModelError,
         ("decks['airfoil']", "zero length")),
    Case("not JSON", model_case(lambda d: "{\"nodes\": [}"), ModelError, ("bridge.json", "not valid JSON", "line 1")),
    Case("unsupported: a mechanism", model_case(lambda d: d.update(supports=[{"node": 4}]), assembled=True),
         ModelError, ("mechanism", "node 1")),
    Case("a torsion constant 1e-12", model_case(lambda d: next(iter(d["sections"].values())).update(J=1e-12),
                                                 assembled=True),
         ModelError, ("mechanism", "rx have almost no stiffness", "check the properties of the sections there, e.g. J")),
    Case("to_json into a missing folder", lambda tmp: model_case(lambda d: None)(tmp).to_json(tmp / "no" / "m.json"),
         ModelError, ("m.json", "cannot write")),
    Case("read_model(5)", lambda tmp: read_model(5), ModelError, ("read_model", "file path", "int")),
    Case("read_model(missing)", lambda tmp: read_model(tmp / "none.json"), ModelError,
         ("none.json", "cannot read")),
]


def test_base_model_is_valid(tmp_path):
    asm = model_case(lambda d: None, assembled=True)(tmp_path)
    assert asm.n > 0


@pytest.mark.parametrize("case", MODEL_JSON, ids=lambda c: c.id)
def test_bad_model_json(case, tmp_path):
    check(case, tmp_path)


# ----------------------------------------------------------------------------- modes JSON

@lru_cache(maxsize=None)
def _full_bridge() -> str:
    return FULL_BRIDGE.read_text()


def modes_case(edit, reader="from_json") -> Callable[[Path], object]:
    def run(tmp_path):
        source = FULL_BRIDGE if reader == "from_json" else SECTION_MODEL
        data = json.loads(_full_bridge() if reader == "from_json" else source.read_text())
        text = edit(data)
        path = tmp_path / ("modes.json" if reader == "from_json" else "section.json")
        path.write_text(text if isinstance(text, str) else json.dumps(data))
        if reader == "from_json":
            return Modes.from_json(path)
        return Modes.section_from_json(path)
    return run


def _zero_shape(data):
    for component in ("h", "p", "alpha"):
        data["modes"][4][component] = [0] * len(data["modes"][4][component])


def _swap_stations(data):
    nodes = data["deck_nodes"]
    nodes[10], nodes[11] = nodes[11], nodes[10]


MODES_JSON = [
    Case("top-level typo modez", modes_case(lambda d: d.update(modez=d.pop("modes"))), ModesDataError,
         ("modes.json", "unknown key 'modez'", "did you mean 'modes'")),
    Case("mode key typo omegas", modes_case(lambda d: d["modes"][3].update(omegas=1.0)), ModesDataError,
         ("modes[3]", "unknown key 'omegas'", "did you mean 'omega'")),
    Case("deck node key typo", modes_case(lambda d: d["deck_nodes"][5].update(zz=0)), ModesDataError,
         ("deck_nodes[5]", "unknown key 'zz'")),
    Case("omega as text", modes_case(setter("modes", 2, "omega", value="0.5")), ModesDataError,
         ("modes[2].omega must be a number", "text '0.5'")),
    Case("omega true", modes_case(setter("modes", 2, "omega", value=True)), ModesDataError,
         ("modes[2].omega", "True")),
    Case("omega negative", modes_case(setter("modes", 0, "omega", value=-1.0)), ModesDataError,
         ("modes[0].omega", "must be positive")),
    Case("generalized mass 1e308", modes_case(setter("modes", 1, "generalized_mass", value=1e308)), ModesDataError,
         ("modes[1].generalized_mass", "absurd magnitude")),
    Case("shape value text", modes_case(lambda d: d["modes"][0]["p"].__setitem__(4, "x")), ModesDataError,
         ("modes[0]", "p[4]", "must be a number")),
    Case("shape value 1e300", modes_case(lambda d: d["modes"][6]["h"].__setitem__(9, 1e300)), ModesDataError,
         ("modes[6]", "h[9]", "absurd magnitude")),
    Case("shape too short", modes_case(lambda d: d["modes"][1]["alpha"].pop()), ModesDataError,
         ("modes[1].alpha has 70 values", "deck_nodes has 71")),
    Case("all-zero shape", modes_case(_zero_shape), ModesDataError, ("modes.json", "mode 5", "all-zero shape")),
    Case("shape values nested", modes_case(lambda d: d["modes"][2].update(h=[[v] for v in d["modes"][2]["h"]])),
         ModesDataError, ("modes[2].h[0] is list", "one number per deck node")),
    Case("deck_axis across the deck", modes_case(lambda d: d.update(deck_axis=[0, 1, 0])), ModesDataError,
         ("modes.json: deck_axis [0.0, 1.0, 0.0] is not the direction of the deck", "of their 2696 m extent")),
    Case("no deck nodes", modes_case(lambda d: d.update(deck_nodes=[])), ModesDataError,
         ("modes.json: 0 deck nodes; the integrals along the deck need 2 at least",)),
    Case("one deck node", modes_case(lambda d: d.update(deck_nodes=d["deck_nodes"][:1])), ModesDataError,
         ("modes.json: 1 deck node;",)),
    Case("modes an object", modes_case(lambda d: d.update(modes=d["modes"][0])), ModesDataError,
         ("modes.json: modes must be a list, got dict",)),
    Case("stations swapped", modes_case(_swap_stations), ModesDataError,
         ("modes.json", "not in deck order", "nodes 10, 12 and 11", "turns back at node 12")),
    Case("coordinate 1e200", modes_case(setter("deck_nodes", 3, "x", value=1e200)), ModesDataError,
         ("deck_nodes[3].x", "absurd magnitude")),
    Case("deck node id 4.0", modes_case(setter("deck_nodes", 3, "id", value=4.0)), ModesDataError,
         ("deck_nodes[3].id", "an id is an integer")),
    Case("mode number true", modes_case(setter("modes", 0, "mode", value=True)), ModesDataError,
         ("modes[0].mode", "an id is an integer")),
    Case("rho negative", modes_case(setter("rho", value=-1.22)), ModesDataError, ("modes.json", "rho", "negative")),
    Case("damping ratio a percentage", modes_case(setter("damping_ratio", value=0.5)), ModesDataError,
         ("modes.json", "damping_ratio", "not a plausible damping ratio")),
    Case("deck node id repeated", modes_case(setter("deck_nodes", 7, "id", value=3)), ModesDataError,
         ("deck_nodes[7].id = 3 repeats deck_nodes[2]",)),
    Case("mode number repeated", modes_case(setter("modes", 1, "mode", value=1)), ModesDataError,
         ("modes[1].mode = 1 repeats modes[0]",)),
    Case("labels one short", modes_case(lambda d: d.update(labels=[f"m{k}" for k in range(11)])), ModesDataError,
         ("modes.json", "11 labels for 12 modes")),
    Case("labels not strings", modes_case(lambda d: d.update(labels=list(range(12)))), ModesDataError,
         ("labels must be a list of strings",)),
    Case("modes empty", modes_case(setter("modes", value=[])), ModesDataError, ("'modes' is empty",)),
    Case("top level a list", modes_case(lambda d: "[1, 2]"), ModesDataError, ("top level must be a JSON object",)),
    Case("Modes.from_json(5)", lambda tmp: Modes.from_json(5), ModesDataError, ("Modes.from_json", "file path")),
]

SECTION_JSON = [
    Case("omegas", modes_case(lambda d: d.update(omegas=d.pop("omega")), "section"), ModesDataError,
         ("section.json", "unknown key 'omegas'", "did you mean 'omega'")),
    Case("mass key typo", modes_case(lambda d: d["mass"].update(alfa=d["mass"].pop("alpha")), "section"),
         ModesDataError, ("section.json: mass", "unknown key 'alfa'", "did you mean 'alpha'")),
    Case("B true", modes_case(setter("B", value=True), "section"), ModesDataError, ("section.json: B must be a number", "bool True")),
    Case("omega.h zero", modes_case(setter("omega", "h", value=0), "section"), ModesDataError,
         ("omega.h", "must be positive")),
    Case("p in omega, not in mass", modes_case(deleter("mass", "p"), "section"), ModesDataError,
         ("section.json: mass", "missing 'p'")),
    Case("damping ratio 3 (percent)", modes_case(setter("damping_ratio", value=3), "section"), ModesDataError,
         ("section.json", "damping_ratio = 3", "0.03")),
]


@pytest.mark.parametrize("case", MODES_JSON + SECTION_JSON, ids=lambda c: c.id)
def test_bad_modes_json(case, tmp_path):
    check(case, tmp_path)


# ----------------------------------------------------------------------------- the public API

@lru_cache(maxsize=None)
def section():
    return Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))


SECTION = Section(E=2.1e11, G=8.1e10, area=1.0, I_vertical=10.0, I_lateral=800.0, J=5.0, mass=2e4,
                  mass_inertia=5.4e6)


def small_model(derivatives=None):
    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in (0.0, 25.0, 50.0)]
    deck = Deck(40.0, derivatives, name="deck")
    model.add_beam(nodes[0], nodes[1], SECTION, deck=deck)
    model.add_beam(nodes[1], nodes[2], SECTION, deck=deck)
    model.fix(nodes[0])
    return model


def _zero_shape_samples():
    s = np.linspace(0.0, 100.0, 11)
    h = np.column_stack([np.sin(np.pi * s / 100), 0 * s])
    return Modes.from_deck_samples([1.0, 2.0], [1.0, 1.0], s, h, 0 * h, 0 * h, B=10.0)


def _swapped_samples():
    x = np.linspace(0.0, 100.0, 11)
    x[[3, 4]] = x[[4, 3]]
    xyz = np.column_stack([x, 0 * x, 0 * x])
    h = np.sin(np.pi * np.linspace(0.0, 1.0, 11))[:, None]
    return Modes.from_deck_samples([1.0], [1.0], xyz, h, 0 * h, 0 * h, B=10.0, node_ids=list(range(101, 112)))


API = [
    Case("multimode(None)", lambda tmp: multimode(None), AnalysisInputError, ("multimode", "Modes", "NoneType")),
    Case("multimode(list)", lambda tmp: multimode([1.0, 2.0]), AnalysisInputError, ("multimode", "list")),
    Case("multimode(path)", lambda tmp: multimode("modes.json"), AnalysisInputError, ("Modes.from_json",)),
    Case("direct(path)", lambda tmp: direct("model.json"), AnalysisInputError, ("direct", "read_model")),
    Case("direct(modes)", lambda tmp: direct(section()), AnalysisInputError, ("direct", "Modes")),
    Case("modal(path)", lambda tmp: modal("model.json", 4), ModelError, ("modal", "read_model")),
    Case("Deck(derivatives=path)", lambda tmp: Deck(31.0, "file.csv"), ModelError,
         ("Deck", "derivatives must be a FlutterDerivatives", "from_csv")),
    Case("deck without derivatives", lambda tmp: direct(small_model(None)), ModelError,
         ("deck 'deck' has no flutter derivatives", "derivatives=None")),
    Case("modes without derivatives", lambda tmp: multimode(Modes.section_from_json(SECTION_MODEL)),
         AnalysisInputError, ("no flutter derivatives",)),
    Case("Modes.section(derivatives=path)",
         lambda tmp: Modes.section_from_json(SECTION_MODEL, "storebaelt.csv"), ModesDataError,
         ("derivatives must be a FlutterDerivatives", "from_csv")),
    Case("damping 1.5", lambda tmp: multimode(section(), damping=1.5), AnalysisInputError,
         ("damping = 1.5", "not a plausible damping ratio", "0.015", "'150%'")),
    Case("damping 3", lambda tmp: multimode(section(), damping=3), AnalysisInputError, ("damping = 3", "0.03")),
    Case("damping 0.5 per mode", lambda tmp: multimode(section(), damping=[0.5, 0.5, 0.5]), AnalysisInputError,
         ("every ratio is above 0.2", "'50%'")),
    Case("damping as text", lambda tmp: multimode(section(), damping="0.01"), AnalysisInputError,
         ("damping = '0.01' is text", "'0.3%'")),
    # damping=None is valid since issue 11: the modes' own damping_ratio, else 0 (tests/test_flutter_multimode.py)
    Case("damping a dict", lambda tmp: multimode(section(), damping={}), AnalysisInputError, ("damping", "dict")),
    Case("damping negative for one mode", lambda tmp: multimode(section(), damping=[0.01, -0.01, 0.01]),
         AnalysisInputError, ("damping[1] (L-1, mode 2)", "cannot be negative")),
    Case("damping one too many", lambda tmp: multimode(section(), damping=[0.01] * 4), AnalysisInputError,
         ("4 ratios for 3 selected modes",)),
    Case("direct damping 3", lambda tmp: direct(small_model(FlutterDerivatives.theodorsen()), damping=3),
         AnalysisInputError, ("damping = 3", "not a plausible damping ratio")),
    Case("direct Rayleigh pair xi 5", lambda tmp: direct(small_model(FlutterDerivatives.theodorsen()), damping=((1.0, 0.01), (3.0, 5))),
         AnalysisInputError, ("damping pair 2", "xi_2 = 5")),
    Case("rho negative", lambda tmp: multimode(section(), rho=-1.25), AnalysisInputError, ("air density rho = -1.25 kg/m^3 is negative",)),
    Case("rho as text", lambda tmp: multimode(section(), rho="1.25"), AnalysisInputError,
         ("air density rho must be a number", "text")),
    Case("rho NaN", lambda tmp: multimode(section(), rho=float("nan")), AnalysisInputError, ("rho", "not finite")),
    Case("use=[-1]", lambda tmp: multimode(section(), use=[-1]), ModeSelectionError,
         ("mode index -1 out of range", "0..2")),
    Case("use=[3]", lambda tmp: multimode(section(), use=[3]), ModeSelectionError, ("mode index 3",)),
    Case("use label unknown", lambda tmp: multimode(section(), use=["V-S-9"]), ModeSelectionError, ("'V-S-9'",)),
    Case("use=[1.0]", lambda tmp: multimode(section(), use=[1.0]), ModeSelectionError, ("1.0", "0-based")),
    Case("use=[]", lambda tmp: multimode(section(), use=[]), ModeSelectionError, ("empty",)),
    Case("use a numpy mask", lambda tmp: multimode(section(), use=np.array([True, False, True])), ModeSelectionError,
         ("mode selection True", "0-based")),
    Case("use twice", lambda tmp: multimode(section(), use=[0, 0]), ModeSelectionError, ("names mode 'V-1' twice",)),
    Case("K 2-D", lambda tmp: multimode(section(), K=np.geomspace(0.3, 1.0, 10).reshape(2, 5)),
         AnalysisInputError, ("K must be a 1-D array", "(2, 5)")),
    Case("K text", lambda tmp: multimode(section(), K=["0.5", "0.6"]), AnalysisInputError, ("K[0]", "text")),
    Case("K zero", lambda tmp: multimode(section(), K=[0.0, 0.5]), AnalysisInputError, ("K[0] = 0", "positive")),
    Case("K one value", lambda tmp: multimode(section(), K=[0.5, 0.5]), AnalysisInputError, ("two distinct",)),
    Case("K outside the measured range", lambda tmp: multimode(section(), K=[0.1, 0.5]), ExtrapolationError,
         ("measured range",)),
    Case("aero typo", lambda tmp: multimode(section(), aero="lumpd"), AnalysisInputError, ("'lumpd'",)),
    Case("evaluate text", lambda tmp: FlutterDerivatives.theodorsen().evaluate("0.5"), AnalysisInputError,
         ("K must be numbers",)),
    Case("evaluate negative", lambda tmp: FlutterDerivatives.theodorsen().evaluate([0.5, -1.0]),
         AnalysisInputError, ("finite and positive", "-1.0")),
    Case("theodorsen 2-D K", lambda tmp: FlutterDerivatives.theodorsen(K=np.ones((2, 3))), AnalysisInputError,
         ("theodorsen", "1-D", "(2, 3)")),
    Case("quasi_steady text", lambda tmp: FlutterDerivatives.quasi_steady("1", 0, 0, 0, 5.0, 1.0),
         AnalysisInputError, ("quasi_steady", "C_D must be a number")),
    Case("measured typo", lambda tmp: FlutterDerivatives.from_csv(STOREBAELT).measured("H01"), DerivativeDataError,
         ("'H01'", "did you mean 'H1'")),
    Case("from_frame(list)", lambda tmp: FlutterDerivatives.from_frame([1, 2]), DerivativeDataError,
         ("DataFrame", "list")),
    Case("Section E true", lambda tmp: Section(E=True, G=1, area=1, I_vertical=1, I_lateral=1, J=1, mass=1,
                                               mass_inertia=1), ModelError, ("Section", "E must be a number")),
    Case("add_node text", lambda tmp: Model().add_node("0", 0, 0), ModelError, ("node 1", "x must be a number")),
    Case("fix(1.0)", lambda tmp: small_model().fix(1.0), ModelError, ("support at node 1.0", "integer")),
    Case("add_mass(node True)", lambda tmp: small_model().add_mass(True, 10.0), ModelError, ("integer", "True")),
    Case("Modes.section B text", lambda tmp: Modes.section("31", 1e4, 1e6, 0.6, 1.7), ModesDataError,
         ("Modes.section", "B must be a number")),
    Case("from_deck_samples zero shape", lambda tmp: _zero_shape_samples(), ModesDataError,
         ("from_deck_samples", "mode 2", "all-zero shape")),
    Case("from_deck_samples stations swapped", lambda tmp: _swapped_samples(), ModesDataError,
         ("not in deck order", "nodes 103, 104 and 105", "turns back at node 104")),
    Case("from_deck_samples labels a string", lambda tmp: Modes.from_deck_samples(
        [1.0], [1.0], [0.0, 1.0], [[1.0], [1.0]], [[0.0], [0.0]], [[0.0], [0.0]], B=10.0, labels="V"), ModesDataError,
        ("labels must be a list of strings",)),
    Case("from_deck_samples repeated station", lambda tmp: Modes.from_deck_samples(
        [1.0], [1.0], [0.0, 0.0], [[1.0], [1.0]], [[0.0], [0.0]], [[0.0], [0.0]], B=10.0), ModesDataError,
        ("stations 0 and 1 have the same s = 0",)),
    Case("direct n_branches True", lambda tmp: direct(small_model(FlutterDerivatives.theodorsen()), n_branches=True),
         AnalysisInputError, ("n_branches", "True")),
    Case("from_deck_samples omega text", lambda tmp: Modes.from_deck_samples(
        ["1.0"], [1.0], [0.0, 1.0], [[1.0], [1.0]], [[0.0], [0.0]], [[0.0], [0.0]], B=10.0), ModesDataError,
        ("omega[0] must be a number",)),
    Case("selberg rho text", lambda tmp: classical.selberg(31.0, 2e4, 2e6, 0.6, 1.7, rho="1.25"),
         AnalysisInputError, ("rho must be a number",)),
    # the uncertainty studies (an audit of the Python API: each ran, or raised a TypeError, before)
    Case("point_std cov 5 meaning 5 %", lambda tmp: _uq().point_std(_table(), cov=5), AnalysisInputError,
         ("cov = 5 is not a plausible coefficient of variation", "for 5 %, give 0.05")),
    Case("point_std cov of an unknown derivative", lambda tmp: _uq().point_std(_table(), cov={"H11": 0.05}),
         AnalysisInputError, ("unknown derivative 'H11'", "did you mean 'H1'")),
    Case("first_order_std of an unknown derivative", lambda tmp: _uq().first_order_std(_points(), {"H9": [0.1]}),
         AnalysisInputError, ("unknown derivative 'H9'",)),
    Case("first_order_std without point rows", lambda tmp: _uq().first_order_std(
        _points()[lambda t: t["kind"] != "point"], _uq().point_std(_table(), cov=0.05)), AnalysisInputError,
         ("no point rows",)),
    Case("first_order_std a negative std", lambda tmp: _uq().first_order_std(_points(), {"H1": [-0.1] * 7}),
         AnalysisInputError, ("H1 must be one standard deviation >= 0",)),
    Case("perturbed with a seed for the generator", lambda tmp: _uq().perturbed(
        _table(), _uq().point_std(_table(), cov=0.05), 0), AnalysisInputError, ("rng must be a numpy.random.Generator",)),
    Case("monte_carlo std a number", lambda tmp: _uq().monte_carlo(
        _uq().FlutterAnalysis(section()), _table(), 0.05, 2), AnalysisInputError, ("std must be a dict", "point_std")),
    Case("FlutterAnalysis option misspelt", lambda tmp: _uq().FlutterAnalysis(section(), dampng=0.01),
         AnalysisInputError, ("multimode has no option 'dampng'", "did you mean 'damping'")),
    Case("in_wind of a path", lambda tmp: in_wind(str(SECTION_MODEL), [40.0]), AnalysisInputError,
         ("in_wind needs a flutterlab Modes object", "Modes.from_json")),
    Case("in_wind speeds as text", lambda tmp: in_wind(section(), ["50"]), AnalysisInputError,
         ("U[0] must be a number", "text '50'")),
    Case("in_wind speeds 2-D", lambda tmp: in_wind(section(), [[40.0, 50.0]]), AnalysisInputError, ("1-D",)),
    Case("in_wind tol negative", lambda tmp: in_wind(section(), [40.0], tol=-1), AnalysisInputError,
         ("tol = -1 must lie between 0 and 1",)),
    Case("in_wind max_iter 2.5", lambda tmp: in_wind(section(), [40.0], max_iter=2.5), AnalysisInputError,
         ("max_iter must be a positive integer",)),
    Case("scaled a list", lambda tmp: _table().scaled([1.0] * 18), DerivativeDataError,
         ("scaled: give {derivative name: factor}",)),
    Case("scaled by text", lambda tmp: _table().scaled({"H1": "2"}), DerivativeDataError, ("factor of H1",)),
    Case("with_values a NaN", lambda tmp: _table().with_values({"H1": [1.0, np.nan] + [1.0] * 5}), DerivativeDataError,
         ("H1[1] is not finite",)),
    Case("sensitivity of a string", lambda tmp: _sensitivity()("x"), AnalysisInputError, ("give the FlutterResult",)),
    Case("design_summary n_speeds 1", lambda tmp: _design()(section_with_wind(), 50.0, n_speeds=1), AnalysisInputError,
         ("n_speeds must be an integer >= 2",)),
    Case("design_summary beyond 0.5", lambda tmp: _design()(section_with_wind(), 50.0, beyond=0.5),
         AnalysisInputError, ("beyond = 0.5 must be >= 1",)),
]


def _uq():
    import flutterlab.uncertainty as uncertainty
    return uncertainty


def _table():
    return FlutterDerivatives.from_csv(STOREBAELT)


@lru_cache(maxsize=1)
def _points():
    from flutterlab.sensitivity import sensitivity
    return sensitivity(multimode(section()), kinds=("point", "scale"))


def _sensitivity():
    from flutterlab.sensitivity import sensitivity
    return sensitivity


def _design():
    from flutterlab.buffeting import design_summary
    return design_summary


def section_with_wind():
    return section()


def in_wind(*args, **kwargs):
    from flutterlab.flutter import in_wind as solver
    return solver(*args, **kwargs)


@pytest.mark.parametrize("case", API, ids=lambda c: c.id)
def test_bad_api_input(case, tmp_path):
    check(case, tmp_path)


# ----------------------------------------------------------------------------- doubtful, not wrong: warnings

def _modes_file_with_rho(tmp_path, rho):
    data = json.loads(SECTION_MODEL.read_text())
    data["rho"] = rho
    path = tmp_path / "section.json"
    path.write_text(json.dumps(data))
    return Modes.section_from_json(path)


WARNED = [
    ("rho 1200", lambda tmp: multimode(section(), rho=1200, K=[0.5, 0.6]), ("rho = 1200", "implausible")),
    ("rho 0.3", lambda tmp: multimode(section(), rho=0.3, K=[0.5, 0.6]), ("rho = 0.3", "implausible")),
    ("rho 0 (still air)", lambda tmp: multimode(section(), rho=0.0, K=[0.5, 0.6]), ("rho = 0", "still air")),
    ("modes file rho 1.22e-3", lambda tmp: _modes_file_with_rho(tmp, 1.22e-3), ("section.json", "implausible")),
]


@pytest.mark.parametrize("run, words", [w[1:] for w in WARNED], ids=[w[0] for w in WARNED])
def test_doubtful_input_warns_and_runs(run, words, tmp_path):
    with pytest.warns(FlutterlabWarning) as record:
        result = run(tmp_path)
    assert result is not None
    message = str(record[0].message)
    for word in words:
        assert word in message, message


def test_a_duplicated_element_warns(tmp_path):
    """Two elements of a kind on the same two nodes (a copy-paste slip) double stiffness, mass and aerodynamic
    forces; parallel members do exist, so it is a warning, naming both elements."""
    with pytest.warns(FlutterlabWarning, match=r"element 4 \(beam\) joins nodes 3 and 2, as element 2 does"):
        model_case(lambda d: d["elements"].append({**d["elements"][1], "id": 4, "nodes": [3, 2]}))(tmp_path)


def test_a_real_large_damping_ratio_is_given_as_a_percentage():
    """'50%' is the documented way to force a ratio above 0.2; it equals 0.5 given as a number."""
    from flutterlab.flutter import inputs

    np.testing.assert_array_equal(inputs.damping_ratios("50%", 3), [0.5, 0.5, 0.5])
    np.testing.assert_array_equal(inputs.damping_ratios(["3%", 0.01, "0.5%"], 3), [0.03, 0.01, 0.005])
    # a Rayleigh fit overdamps the highest modes: per-mode ratios above 0.2 are fine when not all are
    np.testing.assert_array_equal(inputs.damping_ratios([0.005, 0.005, 0.8], 3), [0.005, 0.005, 0.8])
    low = multimode(section(), damping=0.01, K=[0.5, 0.6]).branches
    marked = multimode(section(), damping="1%", K=[0.5, 0.6]).branches
    np.testing.assert_array_equal(low["damping_ratio"], marked["damping_ratio"])


def test_the_table_holds_at_least_sixty_cases():
    assert len(DERIVATIVE_CSV) + len(MODEL_JSON) + len(MODES_JSON) + len(SECTION_JSON) + len(API) >= 60


# ----------------------------------------------------------------------------- every entry point, any garbage

GARBAGE = [None, "x", "3%", 5, -1, 0, True, [], {}, float("nan"), float("inf"), 1e308, [1, "a"], (1, 2, 3), [[1], [1, 2]],
           np.ones((2, 2))]


def _entry_points():
    """One argument of every public entry point, each to be given every GARBAGE value."""
    fd = FlutterDerivatives.from_csv(STOREBAELT)
    th = FlutterDerivatives.theodorsen()
    modes = section()
    props = dict(E=2.1e11, G=8.1e10, area=1.0, I_vertical=10.0, I_lateral=800.0, J=5.0, mass=2e4, mass_inertia=5e6)

    def model():
        return small_model(th)

    def samples(**changes):
        args = dict(omega=[1.0], generalized_mass=[1.0], stations=[[0, 0, 0], [1, 0, 0]], h=[[1.0], [1.0]],
                    p=[[0.0], [0.0]], alpha=[[0.0], [0.0]], B=10.0)
        return Modes.from_deck_samples(**{**args, **changes})

    few = dict(K=[0.5, 0.6])
    return {
        "theodorsen(K)": lambda v: FlutterDerivatives.theodorsen(K=v),
        "quasi_steady(C_D)": lambda v: FlutterDerivatives.quasi_steady(v, 0, 0, 0, 5, 1),
        "from_csv(path)": lambda v: FlutterDerivatives.from_csv(v),
        "from_csv(missing)": lambda v: FlutterDerivatives.from_csv(STOREBAELT, missing=v),
        "from_frame(frame)": lambda v: FlutterDerivatives.from_frame(v),
        "from_zasso(table)": lambda v: FlutterDerivatives.from_zasso(v),
        "from_starossek(K)": lambda v: FlutterDerivatives.from_starossek(v, np.ones((4, 3, 3))),
        "from_starossek(c)": lambda v: FlutterDerivatives.from_starossek([0.2, 0.4, 0.6, 0.8], v),
        "evaluate(K)": lambda v: fd.evaluate(v),
        "coefficients(K)": lambda v: th.coefficients(v),
        "to_zasso(K)": lambda v: th.to_zasso(v),
        "measured(name)": lambda v: fd.measured(v),
        "measured_table(abscissa)": lambda v: fd.measured_table(v),
        "with_extrapolation(policy)": lambda v: fd.with_extrapolation(v),
        "add_node(x)": lambda v: Model().add_node(v, 0, 0),
        "add_node(id)": lambda v: Model().add_node(0, 0, 0, id=v),
        "add_beam(node)": lambda v: model().add_beam(1, v, SECTION),
        "add_beam(section)": lambda v: model().add_beam(1, 3, v),
        "add_beam(up)": lambda v: model().add_beam(1, 3, SECTION, up=v),
        "add_beam(deck)": lambda v: model().add_beam(1, 3, SECTION, deck=v),
        "add_beam(releases)": lambda v: model().add_beam(1, 3, SECTION, releases=v),
        "add_cable(area)": lambda v: model().add_cable(1, 3, v, 2e11, 1e6, mass=10),
        "add_cable(tension_at)": lambda v: model().add_cable(1, 3, 0.01, 2e11, 1e6, mass=10, tension_at=v),
        "add_rigid_link(slave)": lambda v: model().add_rigid_link(1, v),
        "add_mass(mass)": lambda v: model().add_mass(2, v),
        "add_mass(inertia)": lambda v: model().add_mass(2, 1.0, v),
        "fix(node)": lambda v: model().fix(v),
        "fix(dofs)": lambda v: model().fix(2, v),
        "Model(gravity)": lambda v: Model(gravity=v),
        "read_model(path)": lambda v: read_model(v),
        "Section(E)": lambda v: Section(**{**props, "E": v}),
        "Deck(B)": lambda v: Deck(v, th),
        "Deck(derivatives)": lambda v: Deck(10.0, v),
        "Deck(wind)": lambda v: Deck(10.0, th, wind=v),
        "modal(model)": lambda v: modal(v, 3),
        "modal(n_modes)": lambda v: modal(model(), v),
        "Modes.section(B)": lambda v: Modes.section(v, 1e4, 1e6, 0.6, 1.7),
        "Modes.section(omega_p)": lambda v: Modes.section(31, 1e4, 1e6, 0.6, 1.7, omega_p=v),
        "from_deck_samples(omega)": lambda v: samples(omega=v),
        "from_deck_samples(stations)": lambda v: samples(stations=v),
        "from_deck_samples(h)": lambda v: samples(h=v),
        "from_deck_samples(deck_axis)": lambda v: samples(deck_axis=v),
        "from_deck_samples(integration)": lambda v: samples(integration=v),
        "from_deck_samples(labels)": lambda v: samples(labels=v),
        "Modes.from_json(path)": lambda v: Modes.from_json(v),
        "Modes.section_from_json(path)": lambda v: Modes.section_from_json(v),
        "select(use)": lambda v: modes.select(v),
        "aero_terms(kind)": lambda v: modes.aero_terms(v),
        "multimode(modes)": lambda v: multimode(v),
        "multimode(use)": lambda v: multimode(modes, use=v, **few),
        "multimode(rho)": lambda v: multimode(modes, rho=v, **few),
        "multimode(damping)": lambda v: multimode(modes, damping=v, **few),
        "multimode(K)": lambda v: multimode(modes, K=v),
        "multimode(aero)": lambda v: multimode(modes, aero=v, **few),
        "direct(model)": lambda v: direct(v),
        "direct(rho)": lambda v: direct(model(), rho=v, **few),
        "direct(damping)": lambda v: direct(model(), damping=v, **few),
        "direct(K)": lambda v: direct(model(), K=v),
        "direct(n_branches)": lambda v: direct(model(), n_branches=v, **few),
        "selberg(m)": lambda v: classical.selberg(31, v, 2e6, 0.6, 1.7),
        "kloppel_thiele(k_range)": lambda v: classical.kloppel_thiele(31, 2e4, 2e6, 0.6, 1.7, k_range=v),
        "scanlan_two_mode(derivatives)": lambda v: classical.scanlan_two_mode(31, 2e4, 2e6, 0.6, 1.7, v),
        "scanlan_two_mode(coupling)": lambda v: classical.scanlan_two_mode(31, 2e4, 2e6, 0.6, 1.7, th, coupling=v),
    }


def test_every_entry_point_raises_only_flutterlab_errors():
    """Whatever garbage a careless caller passes, the answer is a result or a FlutterlabError with a
    readable message: never a TypeError, AttributeError or LinAlgError from deep inside."""
    failures = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FlutterlabWarning)
        warnings.simplefilter("error", RuntimeWarning)  # an overflow on the way is a fault too
        for name, call in _entry_points().items():
            for value in GARBAGE:
                try:
                    call(value)
                except FlutterlabError as error:
                    if "np." in str(error) or "array(" in str(error) or len(str(error)) > MAX_MESSAGE:
                        failures.append(f"{name} <- {value!r:.30}: unreadable message {str(error)[:120]!r}")
                except Exception as error:  # noqa: BLE001 - the point of the test
                    failures.append(f"{name} <- {value!r:.30}: {type(error).__name__}: {str(error)[:80]}")
    assert not failures, "\n".join(failures)
    assert len(_entry_points()) >= 60
