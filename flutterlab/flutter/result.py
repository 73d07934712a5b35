r"""The outcome of a flutter analysis: tidy tables, the critical state, a plain message.

For a branch eigenvalue ``lambda = sigma + i omega`` at reduced frequency K:

* wind speed ``U = B_ref omega / K``,
* logarithmic decrement ``delta = -2 pi sigma / omega`` (positive when stable),
* damping ratio ``zeta = -sigma / |lambda|``.

The critical state is the onset (to unstable) with the lowest wind speed; both
the paper's linearly interpolated values (step 4) and the refined ones are kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import linear_sum_assignment

from .onset import UNRESOLVED_ONSET
from .plots import plot_branches
from .sensitivity import sensitivity as onset_sensitivity


@dataclass(frozen=True)
class CriticalState:
    """The lowest-U onset: refined ``U``, ``omega``, ``K`` and the paper's interpolated ones."""

    U: float
    omega: float
    K: float
    branch: int
    mode: str
    U_interp: float
    omega_interp: float
    K_interp: float
    vector: np.ndarray = field(repr=False, compare=False, default=None)

    @property
    def frequency_hz(self) -> float:
        return self.omega / (2 * np.pi)


def branch_table(tracked, B_ref: float, names) -> pd.DataFrame:
    """Tidy table: one row per (branch, K), the grid's and a branch's local points."""
    n = tracked.lam.shape[1]
    series = [tracked.series(b)[:2] for b in range(n)]
    branch = np.concatenate([np.full(len(K), b) for b, (K, _) in enumerate(series)])
    K = np.concatenate([K for K, _ in series])
    lam = np.concatenate([lam for _, lam in series])
    sigma, omega = lam.real, lam.imag
    with np.errstate(divide="ignore", invalid="ignore"):
        table = pd.DataFrame({
            "branch": branch,
            "mode": np.asarray(names, dtype=object)[branch],
            "K": K,
            "U": B_ref * omega / K,
            "sigma": sigma,
            "omega": omega,
            "log_decrement": -2 * np.pi * sigma / omega,
            "damping_ratio": -sigma / np.abs(lam),
        })
    return table.sort_values(["branch", "K"], ignore_index=True)


ONSET_COLUMNS = ["branch", "mode", "kind", "U", "omega", "K", "U_interp", "omega_interp", "K_interp", "sigma"]


def onset_table(crossings, names) -> pd.DataFrame:
    rows = [{
        "branch": c.branch, "mode": names[c.branch], "kind": c.kind,
        "U": c.U, "omega": c.omega, "K": c.K,
        "U_interp": c.U_interp, "omega_interp": c.omega_interp, "K_interp": c.K_interp,
        "sigma": c.sigma,
    } for c in crossings]
    table = pd.DataFrame(rows, columns=ONSET_COLUMNS)
    return table.sort_values("U", ignore_index=True) if len(table) else table


def critical_state(crossings, names) -> CriticalState | None:
    onsets = [c for c in crossings if c.kind == "onset"]
    if not onsets:
        return None
    c = min(onsets, key=lambda c: c.U)
    return CriticalState(c.U, c.omega, c.K, c.branch, names[c.branch],
                         c.U_interp, c.omega_interp, c.K_interp, c.vector)


@dataclass
class FlutterResult:
    """What :func:`multimode` and :func:`direct` return.

    ``branches`` and ``onsets`` are tidy DataFrames, ``critical`` a
    :class:`CriticalState` or ``None`` (then ``message`` says what was searched),
    ``participation`` the structural modes' share of the critical eigenvector.
    """

    branches: pd.DataFrame
    onsets: pd.DataFrame
    critical: CriticalState | None
    participation: pd.DataFrame
    K_searched: tuple[float, float]
    message: str
    method: str = ""
    aero: str = "consistent"
    #: the assembled problem (``mass_stack``, ``damping``, ``stiffness``, ``terms``, ``rho``, ``B_ref``)
    #: that :mod:`.sensitivity` (``flutterlab.sensitivity``) differentiates at the critical state
    problem: object = field(default=None, repr=False, compare=False)
    #: the air density and damping used and where they came from (``rho``, ``rho_source``,
    #: ``damping``, ``damping_source``; ``rho_file``/``damping_file`` when the caller overrode a file)
    inputs: dict = field(default_factory=dict)
    #: the structural damping each mode actually got (:func:`modal_damping_table`): the ratios given,
    #: or, for a direct analysis, the Rayleigh ratios a0 / (2 omega) + a1 omega / 2 of its modes
    modal_damping: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(columns=["mode", "label", "omega", "damping_ratio"]),
                                        repr=False, compare=False)
    #: the wind speeds each branch was searched at (:func:`searched_ranges`): branch, mode, U_min, U_max
    searched: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(columns=["branch", "mode", "U_min", "U_max"]),
                                   repr=False, compare=False)

    @property
    def mode_numbers(self) -> dict:
        """``{label: number}`` of the modes analysed, numbered from 1 as in their file (and in
        ``flutterlab check``): how a branch is named to a user, by the mode it continues."""
        return dict(zip(self.modal_damping["label"], self.modal_damping["mode"]))

    @property
    def U_searched(self) -> tuple[float, float]:
        U = self.branches["U"].to_numpy()
        U = U[np.isfinite(U) & (U > 0)]
        return (float(U.min()), float(U.max())) if U.size else (np.nan, np.nan)

    def plot(self, ax=None, branches=None):
        """Log decrement and frequency against U (the paper's Figs. 4, 6, 11); returns the Figure.

        By default the branches that matter: the critical one, the four lowest and any that
        changes sign in the speeds drawn; ``branches`` an int for more lowest ones, a list of
        branch numbers, or ``"all"`` (:func:`flutterlab.flutter.plots.chosen_branches`).
        """
        return plot_branches(self, ax=ax, branches=branches)

    def sensitivity(self, **options):
        """Exact first-order sensitivities of the critical onset: :func:`flutterlab.sensitivity.sensitivity`."""
        return onset_sensitivity(self, **options)

    def __repr__(self):
        return f"FlutterResult({self.method}, {self.aero}: {self.message})"


@dataclass(frozen=True)
class SolvedRun:
    """What :func:`.analysis.run` found: the tracked branches and the tables a result reports."""

    tracked: object
    branches: pd.DataFrame
    onsets: pd.DataFrame
    critical: CriticalState | None
    K_searched: tuple[float, float]
    message: str
    searched: pd.DataFrame


def reported(solved: SolvedRun, participation, method: str, aero: str, problem, modal_damping,
             inputs=None) -> FlutterResult:
    """The :class:`FlutterResult` of a solved run."""
    return FlutterResult(solved.branches, solved.onsets, solved.critical, participation,
                         solved.K_searched, solved.message, method=method, aero=aero, problem=problem,
                         inputs=inputs or {}, searched=solved.searched, modal_damping=modal_damping)


MODAL_PARTICIPATION_COLUMNS = ["mode", "label", "omega", "amplitude", "mass_weighted", "phase_deg"]
DIRECT_PARTICIPATION_COLUMNS = MODAL_PARTICIPATION_COLUMNS + ["energy_share"]


def modal_participation(modes, vector, numbers) -> pd.DataFrame:
    """The modes' share of a multi-mode eigenvector (modal coordinates): one row per mode."""
    if vector is None:
        return pd.DataFrame(columns=MODAL_PARTICIPATION_COLUMNS)
    mass = np.asarray(modes.generalized_mass, dtype=float)
    y = np.asarray(vector)
    amplitude = np.abs(y)
    weighted = np.sqrt(mass) * amplitude
    return pd.DataFrame({
        "mode": numbers,  # the modes' numbers in the file, from 1 (a selection keeps them)
        "label": list(modes.labels),
        "omega": np.asarray(modes.omega, dtype=float),
        "amplitude": amplitude / amplitude.max(),
        "mass_weighted": weighted / weighted.max(),
        "phase_deg": _phases(y, int(np.argmax(weighted))),
    })


def _phases(y, reference: int) -> np.ndarray:
    """Phase (deg) of each coordinate relative to ``y[reference]``: that one's exactly 0 (``y/y`` in floating
    point can leave -1e-17 of an angle, which a table prints as "-0.000")."""
    phases = np.degrees(np.angle(y / y[reference]))
    phases[reference] = 0.0
    return phases


def distinct_names(shares, labels, captured=None, beyond=None) -> list:
    """One structural mode per branch: ``shares[b, r]`` is mode r's share of branch b (rows sum to
    at most 1), and each branch is named after a mode of its own, the one-to-one assignment of
    branches to modes with the largest total share (:func:`scipy.optimize.linear_sum_assignment`).

    Naming each branch after its largest share alone can name two branches after one mode: where
    the derivatives couple a torsional branch to a vertical mode strongly already at the lowest wind
    speed, the vertical mode dominates both.  Where every branch's largest share is its own, the
    assignment is exactly that.  A branch with ``captured[b]`` below one half is not named after a
    mode: ``beyond`` (e.g. "beyond mode 30"), and, when several are, numbered in order of
    frequency ("beyond mode 30 (2)")."""
    shares = np.asarray(shares, dtype=float)
    inside = np.arange(shares.shape[0]) if captured is None else np.flatnonzero(np.asarray(captured) >= 0.5)
    rows, cols = linear_sum_assignment(-shares[inside])
    names = [None] * shares.shape[0]
    for b, r in zip(inside[rows], cols):
        names[b] = labels[r]
    outside = [b for b in range(shares.shape[0]) if names[b] is None]  # more branches than modes, or beyond
    for i, b in enumerate(outside):
        names[b] = beyond if len(outside) == 1 else f"{beyond} ({i + 1})"
    return names


def modal_branch_names(modes):
    """``names_of(tracked)``: each multi-mode branch named after a structural mode of its own, the one
    that dominates it at the lowest wind speed (:func:`distinct_names`: mass-weighted shares)."""
    labels = list(modes.labels)
    mass = np.sqrt(np.asarray(modes.generalized_mass, dtype=float))

    def names_of(tracked):
        weighted = np.abs(mass[:, None] * tracked.vectors[-1]) ** 2
        return distinct_names((weighted / weighted.sum(axis=0)).T, labels,
                              beyond=f"beyond mode {len(labels)}")

    return names_of


def _modal_coordinates(modes, asm, vectors):
    """``y = Phi^T M Delta`` (mass-normalized Phi) for vectors (n, k)."""
    return modes.shapes.T @ (asm.M @ vectors)


def direct_branch_names(modes, asm):
    """``names_of(tracked)``: each direct branch named after a natural mode of its own, the one that
    dominates it at the lowest wind speed (:func:`distinct_names`: shares of the mass norm), or
    "beyond mode m" when the computed modes capture less than half of it."""
    def names_of(tracked):
        vectors = tracked.vectors[-1]
        y = _modal_coordinates(modes, asm, vectors)
        mnorm = np.real(np.einsum("ib,ib->b", vectors.conj(), asm.M @ vectors))
        shares = (np.abs(y) ** 2 / mnorm).T
        return distinct_names(shares, list(modes.labels), captured=shares.sum(axis=1),
                              beyond=f"beyond mode {len(modes.labels)}")

    return names_of


def direct_participation(modes, asm, vector) -> pd.DataFrame:
    """The natural modes' share of a direct eigenvector (projected on them): one row per mode."""
    if vector is None:
        return pd.DataFrame(columns=DIRECT_PARTICIPATION_COLUMNS)
    y = _modal_coordinates(modes, asm, vector[:, None])[:, 0]
    amplitude = np.abs(y)
    mnorm = np.real(vector.conj() @ (asm.M @ vector))
    return pd.DataFrame({
        "mode": np.arange(1, len(y) + 1),  # numbered from 1, as everywhere a user reads them
        "label": list(modes.labels),
        "omega": modes.omega,
        "amplitude": amplitude / amplitude.max(),
        "mass_weighted": amplitude / amplitude.max(),
        "phase_deg": _phases(y, int(np.argmax(amplitude))),
        "energy_share": amplitude**2 / mnorm,
    })


def modal_damping_table(labels, omega, damping_ratio, numbers=None) -> pd.DataFrame:
    """One row per mode: its number (from 1; ``numbers`` where the modes are a selection), label,
    omega (rad/s) and the damping ratio it gets (-)."""
    omega = np.asarray(omega, dtype=float)
    numbers = np.arange(1, omega.size + 1) if numbers is None else np.asarray(numbers)
    return pd.DataFrame({"mode": numbers, "label": list(labels), "omega": omega,
                         "damping_ratio": np.broadcast_to(np.asarray(damping_ratio, dtype=float), omega.shape)})


def searched_ranges(tracked, B_ref, names=None) -> pd.DataFrame:
    """The wind speeds each branch was searched at: ``U = B omega_b(K) / K`` over the K solved.

    One row per branch: ``branch``, ``mode``, ``U_min``, ``U_max`` (m/s).  A branch's onset can
    only be found within its own range: a torsional branch of high frequency reaches the low K of
    high speeds last, so a table that stops at a moderate reduced velocity searches it least far.
    """
    U = B_ref * tracked.omega / tracked.K[:, None]
    rows = []
    for b in range(U.shape[1]):
        u = U[:, b][np.isfinite(U[:, b]) & (U[:, b] > 0)]
        rows.append({"branch": b, "mode": names[b] if names is not None else "",
                     "U_min": float(u.min()) if u.size else np.nan, "U_max": float(u.max()) if u.size else np.nan})
    return pd.DataFrame(rows)


def limiting_branch(ranges):
    """The row of :func:`searched_ranges` whose highest searched speed is the lowest: every branch
    was searched up to its ``U_max``, this one no further.  None when no branch was searched."""
    ranges = ranges.dropna(subset=["U_min", "U_max"]) if len(ranges) else ranges
    return ranges.loc[ranges["U_max"].idxmin()] if len(ranges) else None


def partial_search(ranges) -> bool:
    """Whether some branch was searched to a lower speed than the others reached (its frequency left
    the derivative table sooner): "no flutter" then holds only up to that branch's highest speed."""
    limiting = limiting_branch(ranges)
    return limiting is not None and float(limiting["U_max"]) < 0.999 * float(ranges["U_max"].max())


def _no_flutter_verdict(where, ranges) -> str:
    """'No flutter', and up to which speed that holds on every branch: the lowest of the branches'
    highest searched speeds, on the branch that has it (``result.searched`` has them all)."""
    limiting = limiting_branch(ranges)
    if limiting is None:
        return f"no branch becomes unstable for {where}"
    high = float(limiting["U_max"])
    name = f"the branch of {limiting['mode']}" if limiting["mode"] else f"branch {int(limiting['branch'])}"
    if not partial_search(ranges):
        return f"no branch becomes unstable for {where}"
    # on three lines, so that neither a console nor a notebook page has to scroll sideways
    return (f"no branch becomes unstable for {where};\n"
            f"  but each branch is searched at its own speeds, {name} from {limiting['U_min']:.4g} to "
            f"{high:.4g} m/s only:\n  flutter above {high:.4g} m/s is not excluded (to search higher: a "
            f"derivative table that reaches lower K,\n  or an explicit extrapolation)")


def _unresolved_note(crossings, critical, named, B_ref) -> str:
    """Where the tracked damping turns positive by a jump between two roots (no onset is resolved
    there: :func:`.onset.unresolved`), below the critical speed or with none: the lowest such place."""
    below = [c for c in crossings if c.kind == UNRESOLVED_ONSET and (critical is None or c.U < critical.U)]
    if not below:
        return ""
    c = min(below, key=lambda c: c.U)
    (lam0, _), (lam1, _) = c.ends
    K0, K1 = c.interval
    U0, U1 = B_ref * lam0.imag / K0, B_ref * lam1.imag / K1
    unstable_U = U0 if lam0.real > 0 else U1
    return (f"note: between U = {min(U0, U1):.4g} and {max(U0, U1):.4g} m/s (K from {K0:.4g} to {K1:.4g}) "
            f"{named(c.branch)} passes from a stable root to an unstable one that it does not continue "
            f"(sigma {min(lam0.real, lam1.real):.3g} to {max(lam0.real, lam1.real):.3g} 1/s): no onset is "
            f"resolved there, but a root is unstable at {unstable_U:.4g} m/s (a finer K grid about it, "
            f"--K KMIN,KMAX,N, may resolve it)")


def summary_message(critical, crossings, tracked, B_ref, K_searched, names=None) -> str:
    """A plain statement of the outcome, with the range searched (per branch when nothing flutters),
    and where an unresolved crossing (a jump between two roots) lies below it."""
    message = _summary(critical, crossings, tracked, B_ref, K_searched, names)
    named = (lambda b: f"the branch of {names[b]}") if names is not None else (lambda b: f"branch {b}")  # noqa: E731
    note = _unresolved_note(crossings, critical, named, B_ref)
    if not note:
        return message
    # on a line of its own (describe_result prints what follows "note:" again below the onsets)
    return f"{message};\n  {note}" if "note:" not in message else f"{message};\n  {note[len('note: '):]}"


def _summary(critical, crossings, tracked, B_ref, K_searched, names=None) -> str:
    U = B_ref * tracked.omega / tracked.K[:, None]
    finite = U[np.isfinite(U) & (U > 0)]
    U_lo, U_hi = (finite.min(), finite.max()) if finite.size else (np.nan, np.nan)
    where = f"K in [{K_searched[0]:.4g}, {K_searched[1]:.4g}] (U from {U_lo:.4g} to {U_hi:.4g} m/s)"
    unstable = np.flatnonzero(tracked.sigma[-1] > 0)
    named = (lambda b: f"the branch of {names[b]}") if names is not None else (lambda b: f"branch {b}")  # noqa: E731
    if critical is not None:
        note = ""
        if unstable.size:
            note = (f"; note: {named(int(unstable[0]))} is already unstable at the lowest wind speed "
                    f"searched (K = {tracked.K[-1]:.4g}), an onset may lie below the range")
        return (f"flutter at U = {critical.U:.6g} m/s, omega = {critical.omega:.6g} rad/s, "
                f"K = {critical.K:.6g} on the branch of {critical.mode}; searched {where}{note}")
    if unstable.size:
        b = int(unstable[0])
        return (f"no onset found for {where}: {named(b)} is already unstable at the lowest wind speed "
                f"searched (U = {U[-1, b]:.4g} m/s at K = {tracked.K[-1]:.4g}); the onset lies below the range")
    return _no_flutter_verdict(where, searched_ranges(tracked, B_ref, names))
