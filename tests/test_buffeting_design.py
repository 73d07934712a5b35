"""The design summary (flutterlab.buffeting.design_summary) against the analyses it summarizes.

* the flutter margin's U_f is the K sweep's flutter speed (multimode), a different solver of the same problem;
* a threshold crossing interpolated on the p-k grid is where an independent p-k run, on a finer grid ending at
  that speed, finds the branch's damping ratio at the threshold;
* the flat plate's 0 % crossing is its published flutter onset (IABSE TG3.1 step 11a, 77.45 m/s, to 0.5 %).
"""

import numpy as np
import pytest

from flutterlab import paper

from flutterlab import FlutterDerivatives, Modes, in_wind, multimode
from flutterlab.buffeting import design_summary
from flutterlab.errors import AnalysisInputError

from shipped import SECTION_MODEL


@pytest.fixture(scope="module")
def flat_plate():
    return Modes.section_from_json(SECTION_MODEL, FlutterDerivatives.theodorsen()).select(["V-1", "T-1"])


@pytest.fixture(scope="module")
def summary(flat_plate):
    return design_summary(flat_plate, 50.0, factor=1.2, thresholds=(0.0, 0.005, 0.02))


def test_margin_is_the_k_sweep_flutter_speed_over_the_reference(flat_plate, summary):
    U_f = multimode(flat_plate).critical.U
    assert summary.U_f == pytest.approx(U_f, rel=1e-6)
    assert summary.margin == pytest.approx(U_f / 50.0, rel=1e-6) and summary.met
    assert summary.flutter_mode == "T-1"
    # the benchmark's published flat-plate onset (data/benchmark/iabse_tg31_flutter.csv)
    assert summary.U_f == pytest.approx(paper.iabse.published_flutter_speed("11a"), rel=5e-3)
    assert not design_summary(flat_plate, 50.0, factor=1.6).met
    zero = summary.crossings[summary.crossings["threshold"] == 0.0]
    assert list(zero["mode"]) == ["T-1"] and zero["U"].iloc[0] == pytest.approx(summary.U_f, rel=1e-9)


def test_each_crossing_is_where_the_p_k_damping_is_at_the_threshold(flat_plate, summary):
    crossings = summary.crossings[summary.crossings["threshold"] > 0]
    # torsion: rises above 0.5 % and 2 % at low speed, falls below them before flutter; heave rises early
    assert {(r.mode, r.threshold, r.direction) for r in crossings.itertuples()} >= {
        ("T-1", 0.005, "falls below"), ("T-1", 0.02, "falls below"), ("T-1", 0.02, "rises above")}
    for row in crossings.itertuples():
        if row.U < 3 * summary.resolution:
            continue  # below the second grid speed: nothing to continue the branches from
        table = in_wind(flat_plate, np.linspace(row.U / 200, row.U, 200), rho=1.22, damping=0.003)
        at = table[(table["branch"] == row.branch) & np.isclose(table["U"], row.U)]
        assert at["damping_ratio"].iloc[0] == pytest.approx(row.threshold, abs=3e-4), row
    assert summary.resolution == pytest.approx(summary.U_max / 120)


def test_a_grid_speed_on_the_onset_gives_the_same_margin(flat_plate, summary):
    """With 110 speeds up to 1.1 U_f the 100th lands on the onset itself (the p-k onset equals the
    K sweep's to 1e-11): the p-k still refines it (its bracket reaches the next speed with a sign),
    so the margin needs no fallback to the linear interpolation."""
    on = design_summary(flat_plate, 50.0, factor=1.2, thresholds=(0.0,), n_speeds=110)
    assert np.min(np.abs(on.table["U"] / summary.U_f - 1)) < 1e-9  # the grid does contain the onset
    assert on.U_f == pytest.approx(summary.U_f, rel=1e-9) and on.flutter_mode == "T-1"


def test_no_onset_on_a_truncated_table_shows_the_factor_only_as_far_as_every_branch_was_searched():
    """A Theodorsen table cut to Ured 2-6: each branch leaves it where U = B omega / K_min, the heave
    branch (the lower frequency) first, so a summary without an onset may not call a factor 'met'
    beyond that speed (it did: margin inf, 'no flutter up to' the highest speed)."""
    cut = FlutterDerivatives.theodorsen(K=2 * np.pi / np.linspace(2.0, 6.0, 9))
    modes = Modes.section_from_json(SECTION_MODEL, cut).select(["V-1", "T-1"])
    summary = design_summary(modes, 20.0, factor=1.5, thresholds=(0.0,), n_speeds=40)
    assert summary.U_f is None
    ok = summary.table[summary.table["converged"]]
    highest = ok.groupby("mode")["U"].max()
    assert summary.limiting_mode == highest.idxmin() == "V-1"
    # the heave branch's last root lies within one grid step of B omega_h / K_min
    assert summary.U_shown == highest.min() < summary.U_max
    assert abs(modes.B_ref * modes.omega[0] / cut.K_range[0] - summary.U_shown) < 1.05 * summary.resolution
    assert summary.met == (summary.U_shown >= 1.5 * 20.0)
    assert "V-1 no further" in summary.lines()[0]


def test_the_summary_refuses_what_is_not_a_design_input(flat_plate):
    with pytest.raises(AnalysisInputError, match="U_ref"):
        design_summary(flat_plate, -50.0)
    with pytest.raises(AnalysisInputError, match="thresholds: 5 is not a plausible damping ratio"):
        design_summary(flat_plate, 50.0, thresholds=[0, 5])
    # 0.5 is 50 %: a slip for 0.5 %, like any damping ratio above 0.2 (flutterlab._validate.damping_ratio)
    with pytest.raises(AnalysisInputError, match="0.5 is not a plausible damping ratio .*give 0.005"):
        design_summary(flat_plate, 50.0, thresholds=[0, 0.5])
    with pytest.raises(AnalysisInputError, match="factor = 0 must be positive"):
        design_summary(flat_plate, 50.0, factor=0)


def test_lines_say_the_margin_and_every_crossing(summary):
    text = "\n".join(summary.lines())
    assert f"U_f / U_ref = {summary.U_f:.4g} / 50 = {summary.margin:.3f}" in text and "met" in text
    assert text.count(" at U = ") == len(summary.crossings)
