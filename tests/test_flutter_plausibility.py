"""Plausibility warnings (issue 23): each unit slip the issue met is named, with its value and range;
the shipped inputs raise none; ``--strict`` makes them errors.

The references are the inputs themselves, altered by the slip: generalized masses in tonnes (1000
times too small), a deck width in millimetres, frequencies in Hz written as rad/s.
"""

import json
import warnings

import numpy as np
import pytest

from flutterlab.app.command import main
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import FlutterlabWarning
from flutterlab.fem import modal, Model, read_model
from flutterlab.flutter import multimode
from flutterlab.flutter.plausibility import check_modes, equivalent_section
from flutterlab.modes import Modes

from shipped import BB3, CANTILEVER, FULL_BRIDGE_MODES, SECTION_MODEL, STOREBAELT, THREE_SPAN


def _messages(modes, rho=1.22):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_modes(modes, rho)
    assert all(issubclass(w.category, FlutterlabWarning) for w in caught)
    return [str(w.message) for w in caught]


def _modes_file(tmp_path, change):
    data = json.loads(FULL_BRIDGE_MODES.read_text(encoding="utf-8"))
    change(data)
    path = tmp_path / "changed.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def test_the_shipped_inputs_are_plausible():
    d = FlutterDerivatives.from_csv(BB3)
    assert _messages(Modes.from_json(FULL_BRIDGE_MODES, d)) == []
    assert _messages(Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))) == []
    assert _messages(modal(read_model(CANTILEVER), 8), rho=1.25) == []
    # a mode is bending where the deck translates more than its edges move by the rotation: the full
    # bridge's lowest of each kind (T-S-1 and T-A-1 sway the deck too, by less than they twist it)
    _, _, bending, torsion = equivalent_section(Modes.from_json(FULL_BRIDGE_MODES, d))
    labels = list(Modes.from_json(FULL_BRIDGE_MODES, d).labels)
    assert (labels[bending], labels[torsion]) == ("L-S-1", "T-S-1")


def test_a_section_models_mass_is_its_equivalent_mass():
    section = Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.from_csv(STOREBAELT))
    data = json.loads(SECTION_MODEL.read_text(encoding="utf-8"))
    m, I, _, _ = equivalent_section(section)
    assert m == pytest.approx(data["mass"]["h"], rel=1e-12) and I == pytest.approx(data["mass"]["alpha"], rel=1e-12)


def test_masses_in_tonnes(tmp_path):
    def tonnes(data):
        for mode in data["modes"]:
            mode["generalized_mass"] /= 1000.0
    modes = Modes.from_json(_modes_file(tmp_path, tonnes), FlutterDerivatives.from_csv(BB3))
    messages = _messages(modes)
    assert any("mass ratio m / (rho B^2) = 0.0194" in m and "tonnes" in m for m in messages), messages
    assert any("inertia ratio" in m for m in messages)


def test_a_width_in_millimetres(tmp_path):
    def millimetres(data):
        data["B"] *= 1000.0
    messages = _messages(Modes.from_json(_modes_file(tmp_path, millimetres), FlutterDerivatives.from_csv(BB3)))
    assert any("deck width B = 31000 m" in m and "millimetres" in m for m in messages), messages


def test_frequencies_in_hz_written_as_rad_s(tmp_path):
    def hertz(data):
        for mode in data["modes"]:
            mode["omega"] /= 2 * np.pi
    messages = _messages(Modes.from_json(_modes_file(tmp_path, hertz), FlutterDerivatives.from_csv(BB3)))
    lowest = json.loads(FULL_BRIDGE_MODES.read_text(encoding="utf-8"))["modes"][0]["omega"] / (2 * np.pi)
    assert any(f"omega = {lowest:.4g} rad/s" in m and "Hz written as rad/s" in m for m in messages), messages


def test_an_air_density_in_grams_is_warned_once_and_blamed_for_the_mass_ratios(tmp_path):
    """rho = 1225 (g/m^3) in a modes file: its reader warns, the analysis does not again (the same value),
    and the mass and inertia ratios it makes implausible point at rho, not at the masses or B."""
    path = _modes_file(tmp_path, lambda data: data.update(rho=1225.0))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        modes = Modes.from_json(path, FlutterDerivatives.from_csv(BB3))
        multimode(modes)
    messages = [str(w.message) for w in caught]
    assert sum("air density rho = 1225 kg/m^3 is implausible" in m for m in messages) == 1, messages
    ratios = [m for m in messages if "ratio" in m]
    assert len(ratios) == 2 and all("check the air density" in m and "tonnes" not in m for m in ratios), ratios
    with warnings.catch_warnings(record=True) as caught:  # a caller's rho is the caller's: warned
        warnings.simplefilter("always")
        multimode(Modes.from_json(FULL_BRIDGE_MODES, FlutterDerivatives.from_csv(BB3)), rho=1225.0)
    assert sum("air density rho = 1225 kg/m^3" in str(w.message) for w in caught) == 1


def test_the_analyses_warn_and_strict_refuses(tmp_path, capsys):
    def tonnes(data):
        for mode in data["modes"]:
            mode["generalized_mass"] /= 1000.0
    path = _modes_file(tmp_path, tonnes)
    with pytest.warns(FlutterlabWarning, match="mass ratio"):
        multimode(Modes.from_json(path, FlutterDerivatives.from_csv(BB3)))
    status = main(["flutter", "--modes", str(path), "--derivatives", str(BB3)])
    err = capsys.readouterr().err
    assert status == 0 and "flutterlab: warning: multimode: mass ratio" in err
    assert ".py:" not in err  # no Python file and line in what the user reads
    status = main(["flutter", "--modes", str(path), "--derivatives", str(BB3), "--strict"])
    err = capsys.readouterr().err
    assert status == 1 and "error: multimode: mass ratio" in err


def test_a_mode_that_hardly_moves_the_deck_does_not_set_its_mass():
    """The three-span bridge's 30 modes hold pylon modes that barely move the deck (L-A-1 at 6.544 rad/s:
    its equivalent mass per deck length is 2.6e9 kg/m). Listed first, such a mode was taken as "the lowest
    bending mode", and the warning told a user to check the units of a valid model (--strict refused it).
    The lowest mode of each kind that moves the deck is taken, whatever the order of the modes."""
    modes = modal(read_model(THREE_SPAN), 30)
    labels = list(modes.labels)
    m, I, bending, torsion = equivalent_section(modes)
    # the deck section's mass and mass inertia (6400 kg/m, 2e5 kg m^2/m), which a deck mode carries plus the
    # stays' and pylons' share (and less the 1-2 % of the quadrature on the deck's nodes)
    section = next(iter(json.loads(THREE_SPAN.read_text(encoding="utf-8"))["sections"].values()))
    assert 0.98 <= m / section["mass"] <= 1.15 and 0.98 <= I / section["mass_inertia"] <= 1.15, (m, I)
    assert _messages(modes, rho=1.25) == []
    for first in range(len(labels)):
        reordered = modes.select([labels[first]] + labels[:first] + labels[first + 1:])
        assert _messages(reordered, rho=1.25) == [], labels[first]
        assert equivalent_section(reordered)[:2] == pytest.approx((m, I), rel=1e-12)
    # a pair of a pylon mode and a torsional one has no bending mode that moves the deck: a single mode
    # cannot tell a unit slip from a mode off the deck, so it is warned, naming both causes
    alone = [equivalent_section(modes.select([label]))[0] for label in labels]
    pylon = int(np.nanargmax(alone))
    assert alone[pylon] > 1e4 * m
    messages = _messages(modes.select([labels[pylon], labels[torsion]]), rho=1.25)
    assert any("mass ratio" in text and f"(mode 1, {labels[pylon]}, the lowest bending mode" in text
               and "whether that mode moves the deck" in text for text in messages), messages
