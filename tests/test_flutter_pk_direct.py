"""The full-order p-k method (flutterlab.flutter.pk_direct) on the cantilevered airfoil.

References: the modal p-k (:func:`in_wind`) with every mode of the model, an exact change of
coordinates, so the two must give the same roots; and the full-order K sweep (:func:`direct`),
whose onset the p-k onset must reproduce to 1e-6 (the two force forms coincide where the damping
vanishes). The model is data/models/cantilever_airfoil.json (tests/test_flutter_direct.py).
"""

from pathlib import Path

import numpy as np
import pytest

import flutterlab
from flutterlab.errors import AnalysisInputError
from flutterlab.fem import modal, Model, read_model
from flutterlab.flutter import direct, in_wind, in_wind_direct
from flutterlab.flutter.pk import COLUMNS

MODEL = Path(__file__).resolve().parents[1] / "data" / "models" / "cantilever_airfoil.json"
SPEEDS = np.arange(40.0, 130.01, 3.0)


@pytest.fixture(scope="module")
def model():
    return read_model(MODEL)


@pytest.fixture(scope="module")
def full_order(model):
    return in_wind_direct(model, SPEEDS, rho=1.25, n_branches=7)


def test_full_order_roots_equal_the_modal_pk_with_every_mode(model, full_order):
    every_mode = modal(model, 48)
    modal_pk = in_wind(every_mode, SPEEDS, rho=1.25, follow=list(range(7))).set_index(["U", "mode"])
    ours = full_order.set_index(["U", "mode"])
    common = ours.index.intersection(modal_pk.index)
    both = common[ours.loc[common, "converged"].to_numpy() & modal_pk.loc[common, "converged"].to_numpy()]
    assert len(both) >= 0.9 * len(ours)
    # 1e-7: the heave branch near its end, where the p-k map is nearly tangent, amplifies the 1e-11
    # convergence tolerance (measured 6e-9); elsewhere the roots agree to 1e-10
    np.testing.assert_allclose(ours.loc[both, "omega"], modal_pk.loc[both, "omega"], rtol=1e-7)
    np.testing.assert_allclose(ours.loc[both, "sigma"], modal_pk.loc[both, "sigma"],
                               atol=1e-7 * ours.loc[both, "omega"].max())


@pytest.mark.parametrize("damping", [0.0, 0.01])
def test_full_order_onset_agrees_with_direct(model, damping):
    table = in_wind_direct(model, SPEEDS, rho=1.25, damping=damping, n_branches=4)
    sweep = direct(model, rho=1.25, damping=damping).critical
    pk = table.attrs["critical"]
    assert pk.U == pytest.approx(sweep.U, rel=1e-6)
    assert pk.omega == pytest.approx(sweep.omega, rel=1e-6)
    assert pk.mode == sweep.mode
    assert table.attrs["method"] == "p-k direct"


def test_table_contract(full_order):
    assert list(full_order.columns) == COLUMNS
    failed = full_order[~full_order["converged"]]
    assert failed["omega"].isna().all() and (failed["status"] != "converged").all()
    assert flutterlab.in_wind_direct is in_wind_direct


def test_bad_arguments_raise_flutterlab_errors(model):
    with pytest.raises(AnalysisInputError):
        in_wind_direct(model, [50.0], n_branches=0)
    with pytest.raises(AnalysisInputError):
        in_wind_direct(model, [-1.0])
    with pytest.raises(AnalysisInputError):
        in_wind_direct(model, [50.0], damping=[0.01, 0.02, 0.03])
