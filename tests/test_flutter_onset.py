"""Onsets: the paper's interpolation (step 4), Brent refinement, every crossing recorded.

Designed single-DOF-per-branch cases (uncoupled h and alpha, see test_flutter_tracking)
whose torsional damping is a chosen function of K, so the exact crossings are known.
"""

import numpy as np
import pytest

from flutterlab.conventions import DERIVATIVE_NAMES
from flutterlab.derivatives import FlutterDerivatives
from flutterlab.flutter import multimode
from flutterlab.flutter.grid import coarse_grid, default_range
from flutterlab.modes import Modes

INDEX = {name: i for i, name in enumerate(DERIVATIVE_NAMES)}
OMEGA_ALPHA = 1.2


class TorsionalDamping:
    """Duck-typed derivatives: only A2 = a2(K) (alpha damping) and a stable H1."""

    K_range = (0.0, np.inf)
    extrapolate = "raise"

    def __init__(self, a2):
        self.a2 = a2

    def evaluate(self, K):
        K = np.asarray(K, dtype=float)
        out = np.zeros(K.shape + (18,))
        out[..., INDEX["H1"]] = -0.05
        out[..., INDEX["A2"]] = self.a2(K)
        return out


def designed(a2):
    return Modes.section(B=2.0, mass=1.0, inertia=1.0, omega_h=0.5, omega_alpha=OMEGA_ALPHA,
                         derivatives=TorsionalDamping(a2))


def test_every_crossing_is_recorded_onset_and_restabilization():
    # unstable for 0.7 < K < 1.2 only: as U grows (K falls) the branch goes unstable at 1.2, back at 0.7
    modes = designed(lambda K: 0.02 * (K - 0.7) * (1.2 - K))
    result = multimode(modes, rho=1.0, K=np.linspace(0.4, 2.0, 30))
    o = result.onsets.sort_values("K")
    assert list(o["kind"]) == ["restabilization", "onset"]
    np.testing.assert_allclose(o["K"], [0.7, 1.2], atol=1e-8)
    np.testing.assert_allclose(o["omega"], OMEGA_ALPHA, rtol=1e-8)  # A2 = 0: the still-air frequency
    assert result.critical.K == pytest.approx(1.2, abs=1e-8)
    assert result.critical.U == pytest.approx(2.0 * OMEGA_ALPHA / 1.2, rel=1e-8)


def test_interpolated_values_are_the_papers_formula():
    modes = designed(lambda K: 0.02 * (K - 0.7) * (1.2 - K))
    K = np.linspace(0.4, 2.0, 30)
    result = multimode(modes, rho=1.0, K=K)
    onset = result.onsets[result.onsets["kind"] == "onset"].iloc[0]
    rows = result.branches[result.branches["branch"] == onset["branch"]].set_index("K")
    j = np.searchsorted(K, 1.2)
    (K0, K1), (s0, s1) = K[j - 1:j + 1], rows.loc[K[j - 1:j + 1], "sigma"].to_numpy()
    w0, w1 = rows.loc[K[j - 1:j + 1], "omega"].to_numpy()
    assert onset["K_interp"] == pytest.approx((s1 * K0 - s0 * K1) / (s1 - s0), rel=1e-12)
    assert onset["omega_interp"] == pytest.approx((s1 * w0 - s0 * w1) / (s1 - s0), rel=1e-12)
    assert onset["U_interp"] == pytest.approx(2.0 * onset["omega_interp"] / onset["K_interp"], rel=1e-12)


def test_refined_flutter_speed_does_not_depend_on_the_grid():
    modes = Modes.section(B=40.0, mass=2.0e4, inertia=5.44e6, omega_h=0.888, omega_alpha=2.152,
                          derivatives=FlutterDerivatives.theodorsen())
    coarse = multimode(modes, K=np.geomspace(0.3, 3.0, 9)).critical
    fine = multimode(modes, K=np.geomspace(0.3, 3.0, 400)).critical
    default = multimode(modes).critical
    for other in (fine, default):
        assert other.U == pytest.approx(coarse.U, rel=1e-6)
        assert other.omega == pytest.approx(coarse.omega, rel=1e-6)
        assert other.K == pytest.approx(coarse.K, abs=1e-8)
    # the paper's interpolation does depend on it, and converges to the refined value
    assert abs(coarse.U_interp - coarse.U) > abs(fine.U_interp - fine.U)
    assert fine.U_interp == pytest.approx(fine.U, rel=1e-4)


def test_default_grid_finds_a_narrow_unstable_hump_between_coarse_points():
    K_lo, K_hi = default_range([(0.0, np.inf)])
    coarse = coarse_grid(K_lo, K_hi)
    centre = np.sqrt(coarse[20] * coarse[21])  # midway (geometrically) between two coarse points
    # narrower than the grid spacing, yet wide enough to leave a trace (a local maximum of sigma
    # below zero) on the coarse grid: a hump that leaves no trace is invisible to any sampling
    width = 0.5 * (coarse[21] - coarse[20])
    bump = lambda K: -0.002 + 0.004 * np.exp(-(((K - centre) / width) ** 2))  # noqa: E731
    modes = designed(bump)
    # the caller's coarse grid never sees it: sigma < 0 at every grid point
    assert multimode(modes, rho=1.0, K=coarse).critical is None
    result = multimode(modes, rho=1.0)
    K_cross = centre + width * np.sqrt(np.log(2.0)) * np.array([-1.0, 1.0])  # exp(-x^2) = 1/2
    o = result.onsets.sort_values("K")
    assert list(o["kind"]) == ["restabilization", "onset"]
    np.testing.assert_allclose(o["K"], K_cross, atol=1e-8)


def test_neutral_branch_gives_no_crossing_from_round_off():
    modes = designed(lambda K: 0.0 * K)  # alpha branch exactly undamped everywhere
    result = multimode(modes, rho=1.0, K=np.linspace(0.2, 3.0, 200))
    assert result.onsets.empty and result.critical is None


def test_the_papers_steps_6_7_pair_the_lowest_speed_with_another_crossings_frequency():
    """Errata, steps (6)-(7): omega_f taken as a minimum of its own is not the critical frequency.

    The 2-DOF model of the three-span bridge in notebook 03 (the paper's frequencies 2.471 and
    2.768 rad/s, the deck's m and I_m, overlap c = 0.95, 0.3 %) goes unstable and stable again on
    one branch; step (4) records both crossings, steps (6)-(7) take the lowest U and the lowest
    omega separately. The numbers quoted in the errata table are these.
    """
    import re

    from flutterlab.symbolic import errata

    section = Modes.section(18.0, 6400.0, 2e5, 2.471, 2.768, derivatives=FlutterDerivatives.theodorsen(),
                            coupling=0.95)
    result = multimode(section, rho=1.25, damping=0.003, K=np.geomspace(0.1, 4.0, 60))
    onsets = result.onsets
    assert set(onsets["kind"]) == {"onset", "restabilization"}
    paper_U, paper_omega = onsets["U"].min(), onsets["omega"].min()   # steps (6)-(7) as printed
    assert paper_U == pytest.approx(result.critical.U, rel=1e-12)
    assert paper_omega < result.critical.omega - 0.02
    row = next(f for f in errata.findings() if f.item == "Algorithm, steps (6)-(7)")
    onset_text, restabilization_text = map(float, re.findall(r"at ([0-9.]+) rad/s", row.consequence))
    assert onset_text == round(result.critical.omega, 3)
    assert restabilization_text == round(paper_omega, 3)


def _roots(problem, K):
    """Every root of Eq. (14) at K with oscillating motion: ``(lam, X)`` (the dense companion problem)."""
    from flutterlab.flutter.eigen import companion_roots

    mats = [m.toarray() if hasattr(m, "toarray") else np.asarray(m) for m in problem.matrices(K)]
    lam, X = companion_roots(mats[0][None], mats[1], mats[2])
    up = np.flatnonzero(lam[0].imag > 1e-8 * np.abs(lam[0]))  # not the overdamped real roots
    return lam[0][up], X[0][:, up]


def _jump(problem, K0, K1):
    """A crossing whose two ends are two different roots: at K0 the torsional branch, unstable, at
    K1 the lowest (heave) branch, stable (as where a tracked branch passes between two roots unseen)."""
    from flutterlab.flutter.onset import Crossing

    lam, X = _roots(problem, K0)
    j = np.argmax(lam.real)
    lam_b, X_b = _roots(problem, K1)
    i = np.argmin(lam_b.imag)
    (lam0, lam1) = lam[j], lam_b[i]
    s0, s1 = lam0.real, lam1.real
    K_f = (s1 * K0 - s0 * K1) / (s1 - s0)
    w_f = (s1 * lam0.imag - s0 * lam1.imag) / (s1 - s0)
    return Crossing(0, "onset", K_f, w_f, problem.B_ref * w_f / K_f, interval=(K0, K1),
                    ends=((lam0, X[:, j]), (lam1, X_b[:, i])))


def test_a_jump_between_two_roots_is_an_unresolved_crossing_never_the_critical_one():
    """Reference: the two roots themselves (the dense companion problem): the torsional one is
    unstable across the interval, the heave one stable, so no zero of one root's damping lies
    between the ends, and the refinement must not report one (on main it reported the jump, with
    sigma of the order of the jump, as an onset)."""
    from test_flutter_direct import cantilever
    from flutterlab.flutter.direct import direct_problem
    from flutterlab.flutter.onset import refine
    from flutterlab.flutter.result import critical_state

    problem = direct_problem(cantilever(8), damping=0.005, solver="dense")[0]
    K0, K1 = 0.50, 0.56  # below the torsional onset (K about 0.69): torsion unstable
    crossing = _jump(problem, K0, K1)
    (lam0, _), (lam1, _) = crossing.ends
    assert lam0.real > 0 > lam1.real and lam1.imag < 0.8 * lam0.imag  # two roots, not one
    torsion, heave = lam0, lam1
    for K in np.linspace(K0, K1, 7):  # each root followed by continuity keeps its sign
        lam, _ = _roots(problem, K)
        torsion, heave = lam[np.argmin(np.abs(lam - torsion))], lam[np.argmin(np.abs(lam - heave))]
        assert torsion.real > 0 > heave.real
    refined = refine(crossing, problem, problem.B_ref)
    assert not refined.resolved and refined.kind == "unresolved onset"
    assert (refined.U, refined.omega, refined.K) == (crossing.U_interp, crossing.omega_interp, crossing.K_interp)
    assert np.isnan(refined.sigma) and abs(refined.jump_sigma) > 1e-3 * abs(lam1)
    assert critical_state([refined], ["T-1"]) is None


def test_the_outcome_says_where_an_unresolved_onset_lies():
    import dataclasses

    from test_flutter_direct import cantilever
    from flutterlab.app.workflow import describe_result, verdict
    from flutterlab.flutter import direct
    from flutterlab.flutter.analysis import solve_grid
    from flutterlab.flutter.onset import refine
    from flutterlab.flutter.result import onset_table, summary_message

    result = direct(cantilever(8), damping=0.005, K=np.geomspace(0.5, 0.6, 3), solver="dense")
    problem = result.problem
    jump = refine(_jump(problem, 0.50, 0.56), problem, problem.B_ref)
    tracked = solve_grid(problem, np.geomspace(0.5, 0.6, 3), False)
    message = summary_message(None, [jump], tracked, problem.B_ref, (0.5, 0.6), ["V-1", "T-1"] * 15)
    (lam0, _), _ = jump.ends
    assert "no onset is resolved there" in message
    assert f"a root is unstable at {problem.B_ref * lam0.imag / 0.50:.4g} m/s" in message
    names = list(result.branches.drop_duplicates("branch").sort_values("branch")["mode"])
    outcome = dataclasses.replace(result, critical=None, onsets=onset_table([jump], names))
    assert verdict(outcome).startswith("**No onset resolved, but a root is unstable**")
    outcome = dataclasses.replace(outcome, message=message)
    lines = describe_result(outcome)
    assert lines[0].startswith("no onset resolved: ") and "no flutter" not in "\n".join(lines)
    assert "unresolved onset" in "\n".join(lines) and any("no onset is resolved there" in line for line in lines)
