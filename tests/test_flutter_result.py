"""The outcome's tables: how branches are named.

A branch is named after the structural mode it continues.  Reference for the direct case: with
the Storebaelt derivatives (strong heave-torsion coupling already at the table's highest K) on the
three-span bridge, the largest share alone named the torsional branch at 2.55 rad/s after V-S-1,
like the vertical branch below it: two branches "V-S-1" (and 12 duplicated names in all).
"""

from pathlib import Path

import numpy as np
import pytest

from flutterlab.derivatives import FlutterDerivatives
from flutterlab.fem import modal, read_model
from flutterlab.flutter import direct, multimode
from flutterlab.flutter.result import distinct_names

DATA = Path(__file__).resolve().parents[1] / "data"


def test_the_largest_share_names_each_branch_when_that_is_one_to_one():
    rng = np.random.default_rng(3)
    order = rng.permutation(6)
    shares = 0.3 * rng.random((6, 6))
    shares[np.arange(6), order] = 0.7
    labels = [f"M{i}" for i in range(6)]
    assert distinct_names(shares, labels) == [labels[r] for r in order]


def test_two_branches_one_mode_dominates_get_a_mode_each():
    # the second branch's largest share is the first mode's, but the first branch has it more
    shares = np.array([[0.9, 0.1], [0.6, 0.4]])
    assert distinct_names(shares, ["V-S-1", "T-S-1"]) == ["V-S-1", "T-S-1"]


def test_branches_beyond_the_computed_modes_are_numbered():
    shares = np.array([[0.9, 0.0], [0.2, 0.1], [0.0, 0.3]])
    names = distinct_names(shares, ["A", "B"], captured=shares.sum(axis=1), beyond="beyond mode 2")
    assert names == ["A", "beyond mode 2 (1)", "beyond mode 2 (2)"]
    assert distinct_names(shares[:2], ["A", "B"], captured=shares[:2].sum(axis=1), beyond="beyond mode 2") \
        == ["A", "beyond mode 2"]


@pytest.fixture(scope="module")
def coupled():
    """The three-span bridge with the Storebaelt table, at the table's top K (the branches' start)."""
    table = FlutterDerivatives.from_csv(DATA / "derivatives" / "storebaelt_derivatives.csv")
    model = read_model(DATA / "models" / "three_span_cable_stayed.json").with_derivatives(table)
    return model, table, np.geomspace(1.1, table.K_range[1], 3)


@pytest.mark.filterwarnings("ignore:air density")
@pytest.mark.filterwarnings("ignore:direct. mass ratio")
@pytest.mark.filterwarnings("ignore:direct. inertia ratio")
def test_every_direct_branch_has_a_name_of_its_own(coupled):
    model, table, K = coupled
    result = direct(model, damping=0.005, K=K)
    start = result.branches[result.branches["K"] == K.max()].sort_values("branch")
    assert start["mode"].is_unique, start["mode"].tolist()
    # still air: the same bridge with no wind force names its branches after the modes in order
    modes = modal(model, 30)
    calm = direct(model, damping=0.005, K=K, rho=1e-9)
    still = calm.branches[calm.branches["K"] == K.max()].sort_values("omega")
    natural = dict(zip(modes.labels, modes.omega))
    # (two pairs of modes share a frequency: compared by frequency, not by order)
    modulus = np.hypot(still["sigma"], still["omega"])  # |lambda| of a damped mode is its natural frequency
    np.testing.assert_allclose([natural[m] for m in still["mode"]], modulus, rtol=1e-6)
    assert still["mode"].is_unique
    # the torsional branch (its still-air frequency is T-S-1's) is T-S-1 in the wind too
    torsion = int(still.loc[still["mode"] == "T-S-1", "branch"].iloc[0])
    assert start.loc[start["branch"] == torsion, "mode"].item() == "T-S-1"


def test_every_multimode_branch_has_a_name_of_its_own(coupled):
    model, table, K = coupled
    modes = modal(model, 30)
    result = multimode(modes, damping=0.005, K=K)
    start = result.branches[result.branches["K"] == K.max()]
    assert start["mode"].is_unique, start["mode"].tolist()
