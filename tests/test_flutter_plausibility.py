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

from shipped import BB3, CANTILEVER, FULL_BRIDGE_MODES, SECTION_MODEL, STOREBAELT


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
