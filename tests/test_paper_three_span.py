"""flutterlab.paper.three_span: notebook 03's analyses against independent references.

The references are closed forms (the torsion of a shaft held at the pylons, discretized by linear
elements; Rayleigh damping at its two fitting modes), another solver of the same problem (Scanlan's
k-method determinant for the 2-DOF model of the paper's bridge), the paper's own naming of its two
states ("mode 2", "mode 4") and the rows declared in data/paper/coverage.csv.  The direct analysis of
the 244-DOF model takes about a minute; where its onsets are needed the tests use the multi-mode
analysis with all 30 modes and the same Rayleigh ratios, which agrees with it to 1e-5 on this model
(tests/test_flutter_direct.py; the notebook prints both).
"""

import numpy as np
import pandas as pd
import pytest

from flutterlab import paper
from flutterlab.paper import three_span

MODEL = paper.shipped(three_span.SHIPPED)
COVERAGE = pd.read_csv(paper.PAPER_TABLES / "coverage.csv", comment="#", keep_default_na=False)


@pytest.fixture(scope="module")
def study():
    study = three_span.load(MODEL)
    study.direct_result = study.all_modes  # stands in for the direct analysis (see the module docstring)
    return study


def _declared(name):
    rows = COVERAGE[(COVERAGE["table"] == name) & (COVERAGE["status"] == "compared")]
    return set(zip(rows["item"], rows["quantity"]))


def test_the_comparison_is_on_for_the_shipped_inputs_only(study):
    assert study.compare
    assert not three_span.load(MODEL, n_K=24).compare
    assert not three_span.load(MODEL, damping=0.01).compare
    assert not three_span.load(paper.shipped("models/cantilever_airfoil.json")).compare


def test_the_default_grid_is_the_papers_within_the_measured_derivatives():
    """K_min, K_max None: the paper's 0.25 and 4 for the shipped bridge (Theodorsen's closed form has no
    range), and within the measured range of a model whose deck carries a table (the asymmetric bridge's
    Storebaelt girder, its own width the analysis'), so that notebook 03 runs on it as it is; a given end is
    kept, and a range left empty is refused by name."""
    from flutterlab.errors import AnalysisInputError
    from flutterlab.fem import read_model

    assert three_span.grid_range(read_model(MODEL)) == (0.25, 4.0)
    asymmetric = read_model(paper.shipped("models/asymmetric_cable_stayed.json"))
    measured = asymmetric.decks[0].derivatives.K_range
    assert three_span.grid_range(asymmetric) == (max(0.25, measured[0]), min(4.0, measured[1]))
    assert three_span.grid_range(asymmetric, K_max=1.0) == (0.25, 1.0)
    assert three_span.grid_range(asymmetric, K_min=2.0, K_max=3.0) == (2.0, 3.0)  # given: the analysis refuses it
    with pytest.raises(AnalysisInputError, match=r"K range \[2, 1.25"):
        three_span.grid_range(asymmetric, K_min=2.0)
    assert three_span.load(MODEL, K_min=0.25, K_max=4.0).compare  # the published grid, given or not


def test_torsional_frequencies_are_the_shaft_held_at_the_pylons(study):
    """Single-plane stays give no torsional restraint: the main span twists as a shaft fixed at both
    pylons, here 16 linear elements with consistent inertia: omega_n^2 = (c/h)^2 6(1 - cos t)/(2 + cos t),
    t = n pi / 16 (the fixed-fixed chain's closed form)."""
    s = study.deck_section
    h, N = 385.0 / 16, 16
    theta = np.array([1, 2]) * np.pi / N
    closed = np.sqrt(s.G * s.J / s.mass_inertia) / h * np.sqrt(6 * (1 - np.cos(theta)) / (2 + np.cos(theta)))
    rows = study.table_5_rows()
    ours = rows[rows["quantity"].str.endswith("Starossek")].set_index("item")["this_work"]
    np.testing.assert_allclose(ours[["T-S-1", "T-A-1"]], closed, rtol=2e-4)


def test_table_5_rows_are_the_declared_ones_within_their_tolerances(study):
    rows = study.table_5_rows()
    assert set(zip(rows["item"], rows["quantity"])) == _declared("table_5")
    # a reconstructed model: regression rows, each within half a unit of its recorded sixth digit
    assert set(rows["check"]) == {"regression"}
    assert ((100 * (rows["this_work"] / rows["reference"] - 1)).abs() <= rows["tolerance_percent"]).all()
    assert (rows["tolerance_percent"] < 1e-3).all()


def test_rayleigh_damping_is_the_ratio_at_its_two_modes(study):
    xi = study.rayleigh_xi
    assert xi[0] == pytest.approx(study.damping, rel=1e-12)
    assert xi[study.rayleigh_modes - 1] == pytest.approx(study.damping, rel=1e-12)
    assert (xi[study.rayleigh_modes:] > study.damping).all()  # stiffness-proportional part above the pair


def test_the_two_states_are_the_papers_mode_2_and_mode_4(study):
    states = study.states
    assert [states[1]["mode"], states[2]["mode"]] == ["T-S-1", "T-A-1"]
    assert states[1]["U"] == pytest.approx(study.direct_result.critical.U)
    # the paper numbers its roots by frequency at each K: state 1 on "mode 2", state 2 on "mode 4"
    assert study.rank_among_deck_branches(states[1]) == 2
    assert study.rank_among_deck_branches(states[2]) == 4


def test_table_6_and_7_rows_are_the_declared_ones_within_their_tolerances(study, tmp_path, monkeypatch):
    """Regression rows.  The stand-in for the direct analysis (all 30 modes with the same Rayleigh ratios)
    agrees with it to 1e-5 relative (module docstring), so here the recorded values of Tables 6 and 7 are
    read at 4 significant digits (half a unit: at least 5e-5 relative); every other digit as shipped."""
    from flutterlab.paper import comparison

    recorded = paper.regression_references().drop(columns="tolerance_percent")
    stand_in = recorded["table"].isin(["table_6", "table_7"])
    recorded.loc[stand_in, "value"] = [f"{float(v):.{max(3 - int(np.floor(np.log10(float(v)))), 0)}f}"
                                       for v in recorded.loc[stand_in, "value"]]
    recorded.to_csv(tmp_path / "regression.csv", index=False)
    monkeypatch.setattr(comparison, "REGRESSION_FILE", tmp_path / "regression.csv")
    for name, rows in (("table_6", study.table_6_rows()), ("table_7", study.table_7_rows())):
        assert set(zip(rows["item"], rows["quantity"])) == _declared(name), name
        assert set(rows["check"]) == {"regression"}, name
        assert ((100 * (rows["this_work"] / rows["reference"] - 1)).abs() <= rows["tolerance_percent"]).all(), name


@pytest.mark.parametrize("coupling", [1.0, 0.95])
def test_undamped_two_dof_model_is_scanlans_determinant(study, coupling):
    """The 2-DOF model of the paper's bridge by the multi-mode method = the classical k-method."""
    critical = study.two_dof(0.0, coupling).critical
    U, omega, _ = study.scanlan(coupling, study.paper_omegas)
    assert critical.U == pytest.approx(U, rel=1e-3)
    assert critical.omega == pytest.approx(omega, rel=1e-3)


def test_damping_raises_the_onset_of_the_section(study):
    onsets = [study.two_dof(xi, 1.0).critical.U for xi in (0.0, 0.0015, 0.003)]
    assert onsets == sorted(onsets)
    assert study.section_damped.U == pytest.approx(onsets[-1])


def test_nothing_about_the_paper_on_other_inputs(tmp_path):
    other = three_span.load(paper.shipped("models/cantilever_airfoil.json"), damping=0.0, n_modes=8, n_K=24)
    other.direct_result = other.all_modes
    assert not other.compare and not other.compare_states
    assert other.states is None
    for method in (other.damping_table, other.frequency_scan, other.damping_sweep, other.plot_damping_sweep,
                   other.section_check, other.state_2_participation):
        assert method() is None
    for name, rows in (("table_5", other.table_5_rows), ("table_6", other.table_6_rows)):
        assert paper.reproduce(other.compare_states, name, rows, tmp_path) is None
    assert not list(tmp_path.iterdir())
    assert "skipped" in repr(other.describe_states())


def test_compare_states_is_off_when_the_model_lacks_the_states():
    forced = three_span.load(paper.shipped("models/cantilever_airfoil.json"), damping=0.0, n_modes=8, n_K=24,
                             compare=True)
    forced.direct_result = forced.all_modes
    assert forced.compare and not forced.compare_states


def test_the_branch_plot_draws_the_critical_branch_whatever_its_rank(study):
    """Fig. 6 draws the lowest branches and the one that flutters, even where it is not among them (on the
    asymmetric bridge in notebook 03 the critical branch was the tenth: the figure said "5 of 8 branches
    shown", drew four, and marked U_f on none); the title counts the model's branches."""
    import matplotlib.pyplot as plt

    critical = study.direct_result.critical
    n = int(critical.branch)  # the lowest n branches leave the critical one out
    fig = study.branch_plot(n_branches=n)
    labels = [line.get_label() for line in fig.axes[0].get_lines() if not line.get_label().startswith("_")]
    assert any(label.endswith(f"{critical.mode} (critical)") for label in labels), labels
    n_all = study.direct_result.branches["branch"].nunique()
    assert f"of {n_all} branches shown" in fig.axes[0].get_title()
    plt.close(fig)
