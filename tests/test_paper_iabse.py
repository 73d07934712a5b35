"""flutterlab.paper.iabse: the benchmark's published values, and recognising the benchmark's inputs.

The published numbers themselves are checked against the p-k in tests/test_flutter_pk.py; here:
the transcription's shape, and that a comparison is offered only for the benchmark's own inputs.
"""

import numpy as np
import pytest

from flutterlab import in_wind, multimode, paper
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.errors import FlutterlabError
from flutterlab.modes import Modes


def test_published_tables_cover_the_three_steps():
    table = paper.iabse.published_in_wind()
    assert list(table.columns) == ["step", "U", "mode", "f_Hz", "damping_ratio"]
    assert set(table["step"]) == set(paper.iabse.STEPS)
    assert len(paper.iabse.published_in_wind("11a")) == 10 and len(paper.iabse.published_in_wind("2a")) == 5
    assert (table["f_Hz"] > 0).all() and (table["damping_ratio"] > 0).all()
    assert paper.iabse.published_flutter_speed("11a") == 77.45
    with pytest.raises(FlutterlabError, match="unknown IABSE TG3.1 step"):
        paper.iabse.published_in_wind("12")


@pytest.mark.parametrize("step", sorted(paper.iabse.STEPS))
def test_the_benchmark_inputs_are_recognised_and_others_are_not(step):
    modes = paper.iabse.benchmark_modes(step)
    assert paper.iabse.is_benchmark_input(modes, step, paper.iabse.RHO, paper.iabse.DAMPING)
    assert not paper.iabse.is_benchmark_input(modes, step, 1.25, paper.iabse.DAMPING)
    assert not paper.iabse.is_benchmark_input(modes, step, paper.iabse.RHO, 0.005)
    other = "2a" if step != "2a" else "11c"
    assert not paper.iabse.is_benchmark_input(modes, other, paper.iabse.RHO, paper.iabse.DAMPING)


def test_other_derivatives_or_masses_are_not_the_benchmark():
    storebaelt = FlutterDerivatives.from_csv(paper.iabse.DATA / "derivatives" / "storebaelt_derivatives.csv")
    bridge = Modes.from_json(paper.iabse.DATA / "modes" / "full_bridge_modes.json", storebaelt)
    assert not paper.iabse.is_benchmark_input(bridge, "2a", paper.iabse.RHO, paper.iabse.DAMPING)  # 2a is run with BB3
    heavier = Modes.section(B=31.0, mass=25000.0, inertia=2.47e6, omega_h=2 * np.pi * 0.1,
                            omega_alpha=1.7467255153959251, derivatives=FlutterDerivatives.theodorsen())
    assert not paper.iabse.is_benchmark_input(heavier, "11a", paper.iabse.RHO, paper.iabse.DAMPING)


def test_comparison_sits_beside_the_published_values():
    modes = paper.iabse.benchmark_modes("11a")
    table = in_wind(modes, np.arange(5.0, 80.01, 5.0), rho=paper.iabse.RHO, damping=paper.iabse.DAMPING)
    frame = paper.iabse.compare_in_wind(table, "11a", multimode(modes, rho=paper.iabse.RHO, damping=paper.iabse.DAMPING))
    assert len(frame) == 10
    row = frame[(frame["U"] == 45) & (frame["mode"] == "T-1")].iloc[0]
    assert row["zeta p-k"] == pytest.approx(table.set_index(["U", "mode"]).loc[(45.0, "T-1"), "damping_ratio"])
    assert row["zeta diff %"] == pytest.approx(100 * (row["zeta p-k"] / row["zeta benchmark"] - 1))
    assert np.isfinite(frame["zeta K sweep"]).all()


def test_a_step_is_recognised_by_the_content_of_its_files(tmp_path):
    """step_of: the shipped files (or a copy elsewhere) are their step; an edited copy, another pairing,
    another rho or damping is no step."""
    data = paper.iabse.DATA
    section, bridge = data / "modes" / "section_model.json", data / "modes" / "full_bridge_modes.json"
    storebaelt, bb3 = data / "derivatives" / "storebaelt_derivatives.csv", data / "derivatives" / "bb3_derivatives.csv"
    rho, damping = paper.iabse.RHO, paper.iabse.DAMPING
    assert paper.iabse.step_of(section, "theodorsen", rho, damping) == "11a"
    assert paper.iabse.step_of(section, storebaelt, rho, damping) == "11c"
    assert paper.iabse.step_of(bridge, bb3, rho, damping) == "2a"
    assert paper.iabse.step_of(bridge, storebaelt, rho, damping) is None  # 2a is run with BB3
    assert paper.iabse.step_of(bridge, bb3, 1.25, damping) is None
    assert paper.iabse.step_of(bridge, bb3, rho, 0.005) is None
    copy = tmp_path / "renamed.json"
    copy.write_text(bridge.read_text())
    assert paper.iabse.step_of(copy, bb3, rho, damping) == "2a"
    copy.write_text(bridge.read_text().replace('"rho"', '"rho" ', 1))  # layout only
    assert paper.iabse.step_of(copy, bb3, rho, damping) == "2a"
    edited = tmp_path / "edited.csv"
    edited.write_text(bb3.read_text().replace("\n", "\n", 1) + "99,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
    assert paper.iabse.step_of(bridge, edited, rho, damping) is None
