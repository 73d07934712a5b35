"""The sensitivity study of notebook 07: flutterlab.sensitivity.dropping / first_order_drop / leading,
flutterlab.uncertainty.std_contributions and flutterlab.paper.sensitivity_study.

References: finite differences that re-run the analysis, hand-built tables, the solvers' own
results on the 12-mode benchmark bridge.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from flutterlab import paper
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.paper import sensitivity_study as study
from flutterlab.sensitivity import NEGLECTED_BY_EIGHT, dropping, first_order_drop, leading, sensitivity
from flutterlab.uncertainty import FlutterAnalysis, first_order_std, std_contributions
from flutterlab.modes import Modes

DATA = Path(__file__).resolve().parents[1] / "data"
FULL_BRIDGE = DATA / "modes" / "full_bridge_modes.json"
BB3 = DATA / "derivatives" / "bb3_derivatives.csv"
STOREBAELT = DATA / "derivatives" / "storebaelt_derivatives.csv"


@pytest.fixture(scope="module")
def bridge():
    d = FlutterDerivatives.from_csv(BB3)
    analysis = FlutterAnalysis(Modes.from_json(FULL_BRIDGE, d), rho=1.22, damping=0.003)
    result = analysis()
    return analysis, d, result, sensitivity(result)


def _U(analysis, d, factors):
    return analysis(d.scaled(factors)).critical.U


# ------------------------------------------------------------------------- flutterlab.sensitivity

def test_dropping_is_the_rerun_and_its_first_order_the_finite_difference(bridge):
    analysis, d, result, table = bridge
    effect = dropping(analysis, d, table)
    assert effect["U"] == pytest.approx(result.critical.U)
    assert effect["U_dropped"] == pytest.approx(_U(analysis, d, {n: 0.0 for n in NEGLECTED_BY_EIGHT}), rel=1e-12)
    assert effect["change_percent"] == pytest.approx(100 * (effect["U_dropped"] / effect["U"] - 1))
    # first order: minus the slope of U in a common factor s on the ten, at s = 1 (central difference)
    h = 1e-3
    slope = (_U(analysis, d, {n: 1 + h for n in NEGLECTED_BY_EIGHT})
             - _U(analysis, d, {n: 1 - h for n in NEGLECTED_BY_EIGHT})) / (2 * h)
    assert effect["first_order"] == pytest.approx(-slope, rel=2e-3)


def test_first_order_drop_of_one_derivative_is_its_finite_difference(bridge):
    analysis, d, _, table = bridge
    drops = first_order_drop(table)
    assert list(drops.index) == list(NEGLECTED_BY_EIGHT)
    h = 1e-3
    slope = (_U(analysis, d, {"A5": 1 + h}) - _U(analysis, d, {"A5": 1 - h})) / (2 * h)
    assert drops["A5"] == pytest.approx(-slope, rel=2e-3)
    assert drops.sum() == pytest.approx(dropping(analysis, d, table)["first_order"])


def test_leading_ranks_by_magnitude():
    table = pd.DataFrame({"kind": ["scale"] * 4 + ["rho"], "name": ["H1", "H3", "A2", "P1", "rho"],
                          "parameter": ["H1", "H3", "A2", "P1", "air density"],
                          "elasticity": [0.1, -0.5, 0.3, -0.05, 9.0]})
    ranked = leading(table, top=3)
    assert list(ranked.index) == ["H3", "A2", "H1"] and list(ranked) == [-0.5, 0.3, 0.1]


# ------------------------------------------------------------------------- flutterlab.uncertainty

def test_std_contributions_are_root_sums_of_squares_and_add_up_to_the_total():
    table = pd.DataFrame({"kind": ["point"] * 5 + ["scale"], "deck": [0] * 6,
                          "name": ["H3", "H3", "A2", "A2", "A2", "H3"],
                          "dU_dp": [2.0, -1.0, 10.0, 0.0, -3.0, 99.0]})
    std = {"H3": np.array([0.1, 0.4]), "A2": np.array([0.01, 5.0, 0.2])}
    contributions = std_contributions(table, std)
    assert list(contributions.index) == ["A2", "H3"]
    assert contributions["H3"] == pytest.approx(np.hypot(0.2, 0.4))
    assert contributions["A2"] == pytest.approx(np.hypot(0.1, 0.6))
    assert np.sqrt(np.sum(contributions**2)) == pytest.approx(first_order_std(table, std))


# ------------------------------------------------------------------------- flutterlab.paper.sensitivity_study

def test_comparison_inputs_are_on_for_the_shipped_data_only():
    given = {name: str(DATA / shipped) for name, shipped in study.SHIPPED_FILES.items()}
    files, values = study.comparison_inputs(**given, **study.SHIPPED_VALUES)
    assert paper.decide_compare(None, files=files, values=values)
    files, values = study.comparison_inputs(**{**given, "three_span_file": ""}, **study.SHIPPED_VALUES)
    assert "three_span_file=''" in files
    assert not paper.decide_compare(None, files=files, values=values)
    files, values = study.comparison_inputs(**given, **{**study.SHIPPED_VALUES, "rho": 1.25})
    assert not paper.decide_compare(None, files=files, values=values)


def test_sets_are_named_by_deck_and_a_repeated_one_numbered(tmp_path):
    copy = tmp_path / "my_deck.csv"
    copy.write_text(BB3.read_text())
    sets, stds = study.read_sets(str(BB3), "", str(STOREBAELT), str(BB3))
    assert list(sets) == ["BB3", "Storebaelt", "BB3 (2)"]
    assert study.set_name(copy) == "BB3"  # by content, not by name
    commented = tmp_path / "commented.csv"
    commented.write_text("# a comment changes no data\n" + STOREBAELT.read_text())
    assert study.set_name(commented) == "Storebaelt"


def test_the_study_tables_on_the_benchmark_bridge(bridge):
    analysis, d, result, table = bridge
    runs, bridge_set = study.analyses(str(FULL_BRIDGE), {"BB3": d}, 1.22, 0.003)
    assert bridge_set == {"IABSE, BB3": "BB3"}
    results = {name: run() for name, run in runs.items()}
    tables, elasticities, messages = study.sensitivities(results)
    assert messages == {} and set(elasticities["analysis"]) == {"IABSE, BB3"}
    assert results["IABSE, BB3"].critical.U == pytest.approx(result.critical.U, rel=1e-12)

    frame, messages = study.eight_vs_18(runs, tables, {"BB3": d}, bridge_set)
    effect = dropping(analysis, d, table)
    assert list(frame.columns) == study.EIGHT_VS_18
    assert frame.iloc[0]["U_f, 8 (m/s)"] == pytest.approx(effect["U_dropped"], rel=1e-12)
    assert frame.iloc[0]["first order (m/s)"] == pytest.approx(effect["first_order"], rel=1e-9)

    shown = study.leading_derivatives(tables)
    assert shown.iloc[0]["sum of 18"] == pytest.approx(shown.iloc[0]["rho"], rel=1e-6)  # scaling all 18 is scaling rho
    structural = study.structural(tables, threshold=0.01)
    assert (structural["elasticity"].abs() > 0.01).all()
    omegas = table[table["kind"] == "omega"]["elasticity"]
    assert omegas.sum() == pytest.approx(1.0, rel=1e-6)  # all frequencies scaled by c scale U_f by c
    assert study.flutter_Ured(table) == pytest.approx(result.critical.U / (result.critical.omega / (2 * np.pi)) / d_B(runs))
    points = study.top_points(table, 5)
    assert len(points) == 5 and points["elasticity"].abs().is_monotonic_decreasing

    schemes = study.interpolation_schemes(runs, results, {"BB3": d}, bridge_set)
    linear = runs["IABSE, BB3"](paper.reinterpolated(d, "linear")).critical.U
    assert schemes.iloc[0]["linear"] == pytest.approx(linear, rel=1e-12)
    speeds = schemes.iloc[0, 1:].astype(float)
    assert study.spread(schemes).iloc[0] == pytest.approx(round(100 * (speeds.max() - speeds.min()) / speeds.iloc[0], 2))


def d_B(runs):
    return runs["IABSE, BB3"].structure.B_ref
