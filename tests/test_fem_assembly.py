"""Assembly: constraints (supports, rigid links), releases, mechanisms, decks and aerodynamic bases."""

from __future__ import annotations

import numpy as np
import pytest

from flutterlab import Deck, Model, Section

from flutterlab.fem import assemble
from flutterlab.conventions import nodal_section_matrix, section_motion_matrix
from flutterlab.errors import ModelError
from flutterlab.fem.modal import natural_modes

E, G, AREA, I_V, I_L, J, MASS, I_M = 2.0e11, 8.0e10, 0.05, 2.0e-3, 7.0e-3, 1.0e-3, 400.0, 30.0
SECTION = Section(E=E, G=G, area=AREA, I_vertical=I_V, I_lateral=I_L, J=J, mass=MASS, mass_inertia=I_M)
MASSLESS = Section(E=E, G=G, area=AREA, I_vertical=I_V, I_lateral=I_L, J=J, mass=0.0, mass_inertia=0.0)


def beam_line(n, length=10.0, section=SECTION, deck=None):
    model = Model()
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, length, n + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, section, deck=deck)
    return model, nodes


# --------------------------------------------------------------------------- DOFs and supports

def test_reduced_dofs_exclude_supports_and_expand_back():
    model, nodes = beam_line(2)
    model.fix(nodes[0])
    model.fix(nodes[2], "uz")
    asm = assemble(model)
    assert asm.n == 18 - 6 - 1
    assert asm.C.shape == (18, asm.n) and asm.K.shape == (asm.n, asm.n) and asm.M.shape == (asm.n, asm.n)
    x = np.arange(1.0, asm.n + 1.0)
    full = asm.expand(x)
    assert np.all(full[:6] == 0) and full[asm.dof_index(nodes[2], "uz")] == 0
    np.testing.assert_array_equal(np.sort(full[full != 0]), x)
    assert asm.dof_index(nodes[1], "uz") == 6 + 2
    assert asm.node_ids == nodes
    with pytest.raises(ModelError, match="node 99 does not exist"):
        asm.dof_index(99, "uz")
    with pytest.raises(ModelError, match="unknown DOF"):
        asm.dof_index(nodes[0], "uw")
    # K and M are symmetric; K = C^T K_full C
    assert abs(asm.K - asm.K.T).max() < 1e-6 * abs(asm.K).max()
    np.testing.assert_allclose((asm.C.T @ asm.K_full @ asm.C).toarray(), asm.K.toarray())


def test_everything_fixed_is_an_error():
    model, nodes = beam_line(1)
    model.fix(nodes[0])
    model.fix(nodes[1])
    with pytest.raises(ModelError, match="every DOF"):
        assemble(model)


def test_point_mass_and_rotary_inertia_enter_the_mass_diagonal():
    model, nodes = beam_line(1, section=MASSLESS)
    model.fix(nodes[0])
    model.add_mass(nodes[1], 250.0, inertia=(1.0, 2.0, 3.0))
    asm = assemble(model)
    np.testing.assert_allclose(asm.M.diagonal(), [250.0] * 3 + [1.0, 2.0, 3.0])


def test_cantilever_with_tip_mass_closed_form():
    """Massless cantilever, tip mass M: omega = sqrt(3 E I / (M L^3)) (static stiffness, exact)."""
    model, nodes = beam_line(3, section=MASSLESS)
    model.fix(nodes[0])
    model.add_mass(nodes[-1], 1000.0)
    asm = assemble(model)
    omega, _ = natural_modes(asm, 2)
    expected = np.sqrt(3 * E * np.array([I_V, I_L]) / (1000.0 * 10.0 ** 3))
    np.testing.assert_allclose(np.sort(omega), np.sort(expected), rtol=1e-9)


# --------------------------------------------------------------------------- rigid links

def test_rigid_link_kinematics():
    """Slave translations = master translations + theta_master x r; slave rotations = master's."""
    model, nodes = beam_line(1)
    model.fix(nodes[0])
    r = np.array([1.5, -2.0, 3.0])
    slave = model.add_node(*(model.nodes[nodes[1]] + r))
    model.add_rigid_link(nodes[1], slave)
    asm = assemble(model)
    assert asm.n == 6  # the slave adds no DOF
    rng = np.random.default_rng(3)
    q = rng.standard_normal(6)
    full = asm.expand(q)
    master = full[6:12]
    moved = full[asm.dof_index(slave, "ux"):asm.dof_index(slave, "ux") + 6]
    np.testing.assert_allclose(moved[:3], master[:3] + np.cross(master[3:], r), rtol=1e-12)
    np.testing.assert_allclose(moved[3:], master[3:], rtol=1e-12)


def test_rigid_link_carries_a_point_mass_as_a_rigid_body():
    """Mass m at offset r from the master: C^T M C = m [[I, -[r]x], [[r]x, -[r]x^2]]."""
    model, nodes = beam_line(1, section=MASSLESS)
    model.fix(nodes[0])
    r = np.array([0.5, 1.0, -2.0])
    slave = model.add_node(*(model.nodes[nodes[1]] + r))
    model.add_rigid_link(nodes[1], slave)
    model.add_mass(slave, 80.0)
    asm = assemble(model)
    skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    expected = 80.0 * np.block([[np.eye(3), -skew], [skew, -skew @ skew]])
    np.testing.assert_allclose(asm.M.toarray(), expected, atol=1e-12)


def test_rigid_link_carries_motion_torsional_pendulum():
    """A massless shaft (torsion only free) with a mass m on a rigid arm e: omega^2 = (GJ/L)/(m e^2)."""
    model, nodes = beam_line(2, section=MASSLESS)
    model.fix(nodes[0])
    for node in nodes[1:]:
        model.fix(node, "ux uy uz ry rz")
    arm = model.add_node(10.0, 0.0, 2.0)
    model.add_rigid_link(nodes[-1], arm)
    model.add_mass(arm, 300.0)
    asm = assemble(model)
    omega, shapes = natural_modes(asm, 1)
    assert omega[0] == pytest.approx(np.sqrt(G * J / 10.0 / (300.0 * 2.0 ** 2)), rel=1e-9)
    full = asm.expand(shapes[:, 0])
    theta = full[asm.dof_index(nodes[-1], "rx")]
    # the arm along +z turning about +x moves along -y
    assert full[asm.dof_index(arm, "uy")] == pytest.approx(-2.0 * theta)


def test_chained_rigid_links_compose():
    model, nodes = beam_line(1)
    model.fix(nodes[0])
    b = model.add_node(10.0, 1.0, 0.0)
    c = model.add_node(10.0, 1.0, 2.0)
    model.add_rigid_link(nodes[1], b)
    model.add_rigid_link(b, c)
    asm = assemble(model)
    q = np.arange(1.0, 7.0)
    full = asm.expand(q)
    r = model.nodes[c] - model.nodes[nodes[1]]
    np.testing.assert_allclose(full[asm.dof_index(c, "ux"):][:3], q[:3] + np.cross(q[3:], r))


def test_rigid_link_loops_and_supported_slaves_are_errors():
    model, nodes = beam_line(2)
    model.fix(nodes[0])
    model.add_rigid_link(nodes[1], nodes[2])
    model.fix(nodes[2], "uz")
    with pytest.raises(ModelError, match=f"node {nodes[2]} is the slave of a rigid link and cannot be supported"):
        assemble(model)
    model, nodes = beam_line(2)
    model.fix(nodes[0])
    model.add_rigid_link(nodes[1], nodes[2])
    model.add_rigid_link(nodes[2], nodes[1])
    with pytest.raises(ModelError, match="loop"):
        assemble(model)


# --------------------------------------------------------------------------- releases

def test_end_moment_releases_make_a_simply_supported_span():
    """Both ends clamped, vertical end moments released (ry1 first element, ry2 last): the vertical
    modes are those of a simply supported beam, the lateral ones those of a clamped beam."""
    model, nodes = beam_line(24, length=12.0)
    first, last = model.beams[0], model.beams[-1]
    first.releases, last.releases = ("ry1",), ("ry2",)
    model.fix(nodes[0])
    model.fix(nodes[-1])
    asm = assemble(model)
    omega, shapes = natural_modes(asm, 6)
    full = asm.expand(shapes)
    vertical = omega[np.abs(full[2::6]).sum(axis=0) > np.abs(full[1::6]).sum(axis=0)]
    lateral = omega[np.abs(full[1::6]).sum(axis=0) > np.abs(full[2::6]).sum(axis=0)]
    scale = np.sqrt(E / (MASS * 12.0 ** 4))
    assert vertical[0] == pytest.approx(np.pi ** 2 * np.sqrt(I_V) * scale, rel=1e-4)
    assert lateral[0] == pytest.approx(4.730040745 ** 2 * np.sqrt(I_L) * scale, rel=1e-4)


def test_a_release_on_both_sides_of_a_node_is_a_mechanism():
    model, nodes = beam_line(2)
    model.beams[0].releases = ("rx2",)
    model.beams[1].releases = ("rx1",)
    model.fix(nodes[0])
    model.fix(nodes[-1])
    with pytest.raises(ModelError, match=f"mechanism: the DOFs node {nodes[1]} rx"):
        assemble(model)


# --------------------------------------------------------------------------- mechanisms

def test_unsupported_model_is_a_mechanism_naming_dofs():
    model, nodes = beam_line(3)
    with pytest.raises(ModelError, match="mechanism: .* move freely .*zero pivot at node"):
        assemble(model)


def test_missing_torsional_support_names_rx():
    model, nodes = beam_line(3)
    model.fix(nodes[0], "ux uy uz ry rz")
    with pytest.raises(ModelError) as info:
        assemble(model)
    message = str(info.value)
    assert "mechanism" in message
    assert all(f"node {n} rx" in message for n in nodes)
    assert "uy" not in message and "uz" not in message


def test_node_with_no_element_is_a_mechanism():
    model, nodes = beam_line(2)
    model.fix(nodes[0])
    lonely = model.add_node(0.0, 5.0, 0.0)
    model.add_mass(lonely, 10.0)
    with pytest.raises(ModelError, match=f"node {lonely} ux, node {lonely} uy, node {lonely} uz have no stiffness"):
        assemble(model)


def test_rotations_of_nodes_without_beams_are_dropped():
    """Rotations that no beam, rigid link or rotary inertia touches carry nothing: not in q."""
    model, nodes = beam_line(1)
    model.fix(nodes[0])
    lonely = model.add_node(5.0, 3.0, 0.0)
    model.fix(lonely, "ux uy uz")
    asm = assemble(model)  # no singular rotation of `lonely` is left
    assert asm.n == 6
    assert asm.expand(np.ones(6))[asm.dof_index(lonely, "rx")] == 0


# --------------------------------------------------------------------------- decks

def test_wind_parallel_to_the_deck_axis_is_named():
    deck = Deck(20.0, None, wind=(1.0, 0.0, 0.0))
    model, nodes = beam_line(2, deck=deck)
    model.fix(nodes[0])
    with pytest.raises(ModelError, match=r"element 1 \(deck beam\): the wind direction .* parallel to the deck axis"):
        assemble(model)


@pytest.mark.parametrize("turn", [180.0, 120.0])
def test_a_deck_that_turns_back_is_named_at_its_node(turn):
    # a mistyped coordinate: the deck's next element points back (the axis at the node, the mean of its
    # elements' directions, is then zero or far from both); no bridge deck turns by more than 90 degrees
    deck = Deck(20.0, None, wind=(0.0, 1.0, 0.0))
    model = Model()
    angle = np.radians(180.0 - turn)
    pts = [(0, 0, 0), (10, 0, 0), (10 - 5 * np.cos(angle), 5 * np.sin(angle), 0), (0, 20, 0)]
    nodes = [model.add_node(*p) for p in pts]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, deck=deck)
    model.fix(nodes[0])
    with pytest.raises(ModelError, match=rf"deck node {nodes[1]}: the deck turns back by {turn:.0f} degrees "
                                         rf"between its elements to nodes {nodes[0]} and {nodes[2]}"):
        assemble(model).deck_stations()


def test_deck_stations_and_section_matrices():
    deck = Deck(20.0, None, wind=(0.0, 1.0, 0.0))
    model = Model()
    # a deck that turns: s is the length along it
    pts = [(0, 0, 0), (10, 0, 0), (20, 0, 0), (20 + 6, 8, 0)]
    nodes = [model.add_node(*p) for p in pts]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_beam(a, b, SECTION, deck=deck)
    model.fix(nodes[0])
    asm = assemble(model)
    stations = asm.deck_stations()
    assert list(stations["node"]) == nodes
    np.testing.assert_allclose(stations["s"], [0, 10, 20, 30])
    assert set(stations["deck"]) == {0}
    np.testing.assert_allclose(stations["mass"], MASS)
    np.testing.assert_allclose(stations["inertia"], I_M)
    np.testing.assert_allclose(asm.deck_section_matrix(nodes[1]), nodal_section_matrix((1, 0, 0), (0, 1, 0)))
    # h positive down, p downwind, alpha about the deck axis (conventions owns the signs)
    S = asm.deck_section_matrix(nodes[0])
    np.testing.assert_allclose(S[0, :3], [0, 0, -1])
    np.testing.assert_allclose(S[1, :3], [0, 1, 0])
    with pytest.raises(ModelError, match="not a deck node"):
        asm.deck_section_matrix(999)
    # all stations' matrices at once, in the stations' order (the turning node's axis is the mean one)
    together = asm.deck_section_matrices
    assert together.shape == (4, 3, 6) and not together.flags.writeable
    for k, node in enumerate(nodes):
        np.testing.assert_array_equal(together[k], asm.deck_section_matrix(node))


def test_aero_bases_are_the_sum_of_element_matrices():
    from flutterlab import _generated as gen

    deck = Deck(20.0, None, wind=(0.0, 1.0, 0.0))
    model, nodes = beam_line(3, length=30.0, deck=deck)
    model.fix(nodes[0])
    asm = assemble(model)
    for kind, function in (("consistent", gen.consistent_aero_basis), ("lumped", gen.lumped_aero_basis)):
        terms = asm.aero_terms(kind)
        assert asm.aero_terms(kind) is terms  # built once
        assert len(terms) == 1 and terms[0].B == 20.0
        basis = terms[0].basis
        assert len(basis) == 18 and all(b.shape == (asm.n, asm.n) and b.dtype == complex for b in basis)
        T = section_motion_matrix((1, 0, 0), (0, 1, 0))
        A_e = np.einsum("ai,kab,bj->kij", T, np.asarray(function(10.0, 20.0)), T)
        expected = np.zeros((18, 24, 24), dtype=complex)
        for e in range(3):
            expected[:, 6 * e:6 * e + 12, 6 * e:6 * e + 12] += A_e
        for k in range(18):
            np.testing.assert_allclose(basis[k].toarray(), expected[k, 6:, 6:], atol=1e-12)
    with pytest.raises(ModelError, match="unknown aerodynamic formulation"):
        asm.aero_terms("quasi")


def test_two_decks_give_two_terms_and_stations():
    a, b = Deck(20.0, None, name="a"), Deck(10.0, None, name="b")
    model = Model()
    n = [model.add_node(x, 0, 0) for x in (0, 10, 20)]
    m = [model.add_node(x, 30, 0) for x in (0, 10)]
    model.add_beam(n[0], n[1], SECTION, deck=a)
    model.add_beam(n[1], n[2], SECTION, deck=a)
    model.add_beam(m[0], m[1], SECTION, deck=b)
    model.fix(n[0])
    model.fix(m[0])
    asm = assemble(model)
    assert [t.B for t in asm.aero_terms()] == [20.0, 10.0]
    stations = asm.deck_stations()
    assert list(stations["deck"]) == [0, 0, 0, 1, 1]
    assert asm.B_ref == 20.0


# --------------------------------------------------------------------------- cables

def string_of_cables(n, length=100.0, tension=2.0e6, mass=80.0, gravity=(0.0, 0.0, 0.0)):
    model = Model(gravity=gravity)
    nodes = [model.add_node(x, 0.0, 0.0) for x in np.linspace(0.0, length, n + 1)]
    for a, b in zip(nodes[:-1], nodes[1:]):
        model.add_cable(a, b, area=0.01, E=2.0e11, tension=tension, mass=mass)
    model.fix(nodes[0])
    model.fix(nodes[-1])
    return model, nodes


def test_pretensioned_cables_give_the_taut_string_frequencies():
    """N weightless cable elements with lumped mass: the discrete string,
    omega_k = (2 / h) sqrt(T / m) sin(k pi / (2 N)) (exact), -> k pi / L sqrt(T / m).
    ``mass`` is per unstressed length (flutterlab.fem.cable): per stretched length it is
    m = mass / (1 + T / EA)."""
    n, length, tension, mass_unstressed = 20, 100.0, 2.0e6, 80.0
    model, nodes = string_of_cables(n, length, tension, mass_unstressed)
    mass = mass_unstressed / (1.0 + tension / (2.0e11 * 0.01))
    asm = assemble(model)
    assert asm.n == 3 * (n - 1)  # cable-only nodes keep their translations only
    omega, shapes = natural_modes(asm, 8)
    h = length / n
    k = np.arange(1, 5)
    discrete = 2.0 / h * np.sqrt(tension / mass) * np.sin(k * np.pi / (2 * n))
    # each transverse frequency twice (y and z), the axial ones far higher
    np.testing.assert_allclose(omega, np.repeat(discrete, 2), rtol=1e-6)
    # the string's fundamental, within the discretization error (pi / 2N)^2 / 6 = 1.0e-3
    string = np.pi / length * np.sqrt(tension / mass)
    assert omega[0] == pytest.approx(string, rel=1.1e-3)


def test_cable_mass_and_tension_location_are_passed_on():
    model, nodes = string_of_cables(1, gravity=(0.0, 0.0, -9.81))
    with pytest.raises(ModelError, match="tension_at"):
        model.add_cable(nodes[0], nodes[1], area=0.01, E=2e11, tension=1e6, mass=80.0, tension_at="top")
    model.fix(nodes[0])
    asm = assemble(string_of_cables(2, gravity=(0.0, 0.0, -9.81))[0])
    # lumped: the middle node carries the mass of half of each element (unstressed length ~ chord)
    np.testing.assert_allclose(asm.M.diagonal()[:3], 80.0 * 50.0, rtol=2e-3)
