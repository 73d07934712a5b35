"""Model building, input validation and the JSON file format of flutterlab.fem."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from flutterlab import Deck, Model, Section

from flutterlab.fem import assemble, read_model, write_model
from flutterlab.errors import FlutterlabError, ModelError

PROPS = dict(E=2.0e11, G=8.0e10, area=0.05, I_vertical=2e-3, I_lateral=7e-3, J=1e-3, mass=400.0, mass_inertia=30.0)
MODELS = Path(__file__).resolve().parents[1] / "data" / "models"


def section(**changes):
    return Section(**{**PROPS, **changes})


def two_node_model():
    model = Model()
    a, b = model.add_node(0, 0, 0), model.add_node(10, 0, 0)
    return model, a, b


def test_node_ids_count_from_one_or_are_given():
    model = Model()
    assert model.add_node(0, 0, 0) == 1
    assert model.add_node(1, 0, 0) == 2
    assert model.add_node(2, 0, 0, id=10) == 10
    assert model.add_node(3, 0, 0) == 11
    with pytest.raises(ModelError, match="node 10 already exists"):
        model.add_node(0, 0, 0, id=10)
    with pytest.raises(ModelError, match="positive integer"):
        model.add_node(0, 0, 0, id=0)
    with pytest.raises(ModelError, match="node 12: coordinates"):
        model.add_node(0, np.nan, 0)


def test_section_names_map_to_local_axes():
    s = section()
    assert s.I_y == s.I_vertical and s.I_z == s.I_lateral


@pytest.mark.parametrize("name", list(PROPS))
def test_missing_property_is_named(name):
    props = dict(PROPS)
    del props[name]
    with pytest.raises(ModelError, match=f"Section: {name} is missing"):
        Section(**props)


@pytest.mark.parametrize("name", ["E", "G", "area", "I_vertical", "I_lateral", "J"])
@pytest.mark.parametrize("value", [0.0, -1.0, np.inf, "abc"])
def test_non_positive_stiffness_property_is_rejected(name, value):
    with pytest.raises(ModelError, match=f"Section: {name} must be"):
        section(**{name: value})


def test_mass_may_be_zero_but_not_negative():
    assert section(mass=0.0, mass_inertia=0.0).mass == 0.0
    with pytest.raises(ModelError, match="mass must be finite and non-negative"):
        section(mass=-1.0)


def test_unknown_node_is_named():
    model, a, b = two_node_model()
    with pytest.raises(ModelError, match="element 1 \\(beam\\): node 99 does not exist"):
        model.add_beam(a, 99, section())
    with pytest.raises(ModelError, match="node 42 does not exist"):
        model.add_cable(42, b, area=0.01, E=2e11, tension=1e6, mass=80.0)
    with pytest.raises(ModelError, match="node 7 does not exist"):
        model.fix(7)
    with pytest.raises(ModelError, match="node 7 does not exist"):
        model.add_mass(7, 10.0)
    with pytest.raises(ModelError, match="node 7 does not exist"):
        model.add_rigid_link(a, 7)


def test_zero_length_element_is_named():
    model, a, b = two_node_model()
    c = model.add_node(10, 0, 0)
    with pytest.raises(ModelError, match=f"element 1 \\(beam\\): zero length \\(nodes {b} and {c} coincide\\)"):
        model.add_beam(b, c, section())
    with pytest.raises(ModelError, match="both ends are node 1"):
        model.add_beam(a, a, section())


def test_orientation_vector_parallel_to_the_element_is_named():
    model, a, b = two_node_model()
    with pytest.raises(ModelError, match="element 1 \\(beam\\): the orientation vector up=.* is parallel"):
        model.add_beam(a, b, section(), up=(-3.0, 0.0, 0.0))
    vertical = model.add_node(0, 0, 5)
    with pytest.raises(ModelError, match="parallel"):
        model.add_beam(a, vertical, section())  # default up = z along a column
    assert model.add_beam(a, vertical, section(), up=(1, 0, 0)) == 1


def test_cable_needs_positive_properties_and_one_of_mass_or_weight():
    model, a, b = two_node_model()
    with pytest.raises(ModelError, match="tension must be finite and positive"):
        model.add_cable(a, b, area=0.01, E=2e11, tension=0.0, mass=80.0)
    with pytest.raises(ModelError, match="area must be"):
        model.add_cable(a, b, area=-0.01, E=2e11, tension=1e6, mass=80.0)
    with pytest.raises(ModelError, match="give the cable's mass"):
        model.add_cable(a, b, area=0.01, E=2e11, tension=1e6)
    with pytest.raises(ModelError, match="not both"):
        model.add_cable(a, b, area=0.01, E=2e11, tension=1e6, mass=80.0, weight=785.0)
    cable = model.add_cable(a, b, area=0.01, E=2e11, tension=1e6, weight=9.81 * 80.0)
    assert model.elements[cable].mass == pytest.approx(80.0)


def test_fix_accepts_all_or_a_subset():
    model, a, b = two_node_model()
    model.fix(a)
    model.fix(b, "uy uz")
    model.fix(b, ["rx"])
    assert model.supports[a] == {"ux", "uy", "uz", "rx", "ry", "rz"}
    assert model.supports[b] == {"uy", "uz", "rx"}
    with pytest.raises(ModelError, match="unknown DOF"):
        model.fix(b, "uw")


def test_release_names_are_checked():
    model, a, b = two_node_model()
    with pytest.raises(ModelError, match="unknown release"):
        model.add_beam(a, b, section(), releases="ry3")


def test_rigid_link_rules():
    model, a, b = two_node_model()
    c = model.add_node(10, 0, 2)
    model.add_rigid_link(b, c)
    with pytest.raises(ModelError, match="already the slave"):
        model.add_rigid_link(a, c)
    with pytest.raises(ModelError, match="itself"):
        model.add_rigid_link(a, a)


def test_deck_checks_width_and_wind():
    with pytest.raises(ModelError, match="B \\(deck width\\) must be"):
        Deck(-1.0, None)
    with pytest.raises(ModelError, match="zero length"):
        Deck(10.0, None, wind=(0, 0, 0))


def test_assembly_is_cached_until_the_model_changes():
    model, a, b = two_node_model()
    model.add_beam(a, b, section())
    model.fix(a)
    first = assemble(model)
    assert assemble(model) is first
    model.add_mass(b, 100.0)
    assert assemble(model) is not first


# --------------------------------------------------------------------------- JSON

def sample_model() -> Model:
    model = Model()
    nodes = [model.add_node(10.0 * k, 0, 0) for k in range(4)]
    top = model.add_node(10.0, 0, 8.0)
    deck = Deck(12.0, None, wind=(0, 1, 0), name="main")
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, section(), deck=deck)
    model.add_beam(nodes[1], top, section(mass=0.0, mass_inertia=0.0), up=(1, 0, 0), releases="ry2")
    model.add_cable(top, nodes[3], area=0.01, E=1.9e11, tension=2e6, mass=80.0)
    offset = model.add_node(30.0, 0, -1.0)
    model.add_rigid_link(nodes[3], offset)
    model.add_mass(offset, 500.0, inertia=(10.0, 20.0, 30.0))
    model.fix(nodes[0])
    model.fix(nodes[2], "uy uz")
    return model


def test_json_round_trip(tmp_path):
    model = sample_model()
    path = tmp_path / "sample.json"
    write_model(model, path)
    again = read_model(path)
    assert list(again.nodes) == list(model.nodes)
    for node in model.nodes:
        np.testing.assert_array_equal(again.nodes[node], model.nodes[node])
    assert [type(e).__name__ for e in again.elements.values()] == [type(e).__name__ for e in model.elements.values()]
    assert again.elements[4].releases == ("ry2",)
    assert again.elements[5].tension == 2e6
    assert again.rigid_links == model.rigid_links
    assert again.supports == model.supports
    assert again.masses == model.masses
    assert [d.B for d in again.decks] == [12.0]
    assert again.beams[0].section == model.beams[0].section


def test_shipped_model_files_load():
    for path in sorted(MODELS.glob("*.json")):
        model = read_model(path)
        assert model.elements, path


def write(tmp_path, data) -> Path:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    return path


def minimal():
    return {"nodes": [{"id": 1, "x": 0, "y": 0, "z": 0}, {"id": 2, "x": 5, "y": 0, "z": 0}],
            "sections": {"s": dict(PROPS)},
            "elements": [{"type": "beam", "nodes": [1, 2], "section": "s"}],
            "supports": [{"node": 1}]}


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["elements"].append({"type": "beam", "nodes": [2, 99], "section": "s"}),
     r"bad.json: elements\[1\]: element 2 \(beam\): node 99 does not exist"),
    (lambda d: d["elements"].append({"type": "beam", "nodes": [1, 2], "section": "t"}),
     r"elements\[1\]: section 't' is not defined"),
    (lambda d: d["elements"].append({"type": "truss", "nodes": [1, 2]}),
     r"elements\[1\]: type must be 'beam' or 'cable'"),
    (lambda d: d["elements"][0].update(colour="red"), r"elements\[0\]: unknown key 'colour'"),
    (lambda d: d["sections"]["s"].pop("J"), r"sections\['s'\]: missing key\(s\) \['J'\]"),
    (lambda d: d["sections"]["s"].update(E=-5), r"sections\['s'\]: Section: E must be finite and positive"),
    (lambda d: d["nodes"].append({"id": 2, "x": 1, "y": 1, "z": 1}), r"nodes\[2\]: node 2 already exists"),
    (lambda d: d["nodes"][0].pop("z"), r"nodes\[0\]: missing key\(s\) \['z'\]"),
    (lambda d: d["supports"].append({"node": 5}), r"supports\[1\]: support at node 5: node 5 does not exist"),
    (lambda d: d["supports"].append({"node": 2, "dofs": "uq"}), r"supports\[1\]: .*unknown DOF"),
    (lambda d: d.update(decks={"a": {"B": 10, "derivatives": "missing.csv"}}),
     r"decks\['a'\]: derivatives file 'missing.csv' not found"),
    (lambda d: d["elements"].append({"type": "cable", "nodes": [1, 2], "area": 0.01, "E": 2e11}),
     r"elements\[1\]: missing key\(s\) \['tension'\]"),
    (lambda d: d.pop("nodes"), r"top level: missing key\(s\) \['nodes'\]"),
])
def test_bad_json_names_file_and_entry(tmp_path, mutate, message):
    data = minimal()
    mutate(data)
    with pytest.raises(ModelError, match=message):
        read_model(write(tmp_path, data))


def test_unreadable_and_invalid_json(tmp_path):
    with pytest.raises(ModelError, match="cannot read"):
        read_model(tmp_path / "absent.json")
    path = tmp_path / "broken.json"
    path.write_text('{"nodes": [')
    with pytest.raises(ModelError, match="broken.json: not valid JSON \\(line 1"):
        read_model(path)
    path.write_text('{"nodes": [{"x": NaN, "y": 0, "z": 0}], "elements": []}')
    with pytest.raises(FlutterlabError, match="NaN"):
        read_model(path)


def test_deck_derivatives_from_csv_path_relative_to_the_file(tmp_path):
    from flutterlab.derivatives import FlutterDerivatives

    FlutterDerivatives.theodorsen().to_csv(tmp_path / "derivs.csv", K=np.linspace(0.1, 2.0, 20))
    data = minimal()
    data["decks"] = {"main": {"B": 20.0, "derivatives": "derivs.csv", "wind": [0, 1, 0]}}
    data["elements"][0]["deck"] = "main"
    model = read_model(write(tmp_path, data))
    deck = model.decks[0]
    assert deck.derivatives is not None and deck.B == 20.0
    out = tmp_path / "sub"
    out.mkdir()
    write_model(model, out / "copy.json")
    written = json.loads((out / "copy.json").read_text())
    assert written["decks"]["main"]["derivatives"] == "../derivs.csv"
    assert read_model(out / "copy.json").decks[0].derivatives is not None


def test_the_methods_of_0_1_still_work_and_say_what_to_use(tmp_path):
    """Model.from_json, model.to_json and model.assemble() of 0.1 forward to the functions, with a warning."""
    from flutterlab.errors import FlutterlabDeprecationWarning

    path = MODELS / "cantilever_airfoil.json"
    with pytest.warns(FlutterlabDeprecationWarning, match="read_model"):
        old = Model.from_json(path)
    with pytest.warns(FlutterlabDeprecationWarning, match=r"flutterlab.fem.assemble\(model\)"):
        assert old.assemble() is assemble(old)
    with pytest.warns(FlutterlabDeprecationWarning, match="write_model"):
        old.to_json(tmp_path / "copy.json")
    assert assemble(read_model(tmp_path / "copy.json")).n == assemble(read_model(path)).n
