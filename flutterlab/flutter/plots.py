"""Branch diagrams: log decrement and frequency against wind speed (Figs. 4, 6 and 11).

A real model has dozens of branches; a diagram of all of them hides the one that
flutters.  By default the diagram shows the branches that matter: the critical one,
the ``n`` lowest (by frequency at the lowest wind speed) and any other that changes
sign within the wind speeds drawn; the vertical axis covers their decrements between
:data:`DELTA_FLOOR` and :data:`DELTA_CEILING`, not the overdamped roots far above.
"""

from __future__ import annotations

import numpy as np

#: Default number of lowest branches drawn besides the critical one and those that change sign.
LOWEST_BRANCHES = 4
#: The log-decrement window of the diagram: strongly damped (delta > 2, zeta > 0.3) or fast-growing
#: (delta < -1) motion is beyond what the diagram is for, the neighbourhood of delta = 0.
DELTA_FLOOR, DELTA_CEILING = -1.0, 2.0


def _lowest_first(branches) -> list[int]:
    """Branch numbers ordered by their frequency at the lowest wind speed."""
    first = branches.sort_values("U").groupby("branch", sort=False).head(1)
    return [int(b) for b in first.sort_values("omega")["branch"]]


def chosen_branches(result, branches=None, U_max=np.inf) -> list[int]:
    """The branch numbers a diagram draws.

    ``branches``: None (the critical branch, the :data:`LOWEST_BRANCHES` lowest and every
    branch with an onset below ``U_max``), an int n (the same with the n lowest),
    ``"all"``, or an explicit list of branch numbers.
    """
    table = result.branches
    if isinstance(branches, str):
        if branches != "all":
            raise ValueError(f"branches={branches!r}: give None, a number, a list of branch numbers or 'all'")
        return sorted(int(b) for b in table["branch"].unique())
    if branches is not None and not isinstance(branches, (int, np.integer)):
        return [int(b) for b in branches]
    n = LOWEST_BRANCHES if branches is None else int(branches)
    chosen = set(_lowest_first(table)[:n])
    if result.critical is not None:
        chosen.add(int(result.critical.branch))
    onsets = result.onsets
    if len(onsets):
        chosen.update(int(b) for b in onsets.loc[onsets["U"] <= U_max, "branch"])
    return sorted(chosen)


def _limits(values, floor=-np.inf, ceiling=np.inf):
    """A padded (lo, hi) of the finite ``values`` clipped to [floor, ceiling], with 0 inside; None if empty."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if not values.size:
        return None
    lo, hi = min(max(values.min(), floor), 0.0), max(min(values.max(), ceiling), 0.0)
    pad = 0.06 * (hi - lo) if hi > lo else 0.1
    return lo - pad, hi + pad


def plot_branches(result, ax=None, branches=None):
    """Two panels sharing U: ``delta = -2 pi sigma / omega`` and ``omega`` per branch.

    ``branches`` chooses what is drawn (:func:`chosen_branches`; ``"all"`` for every
    branch).  ``ax`` may be a pair of matplotlib Axes to draw into; otherwise a new
    Figure (not registered with pyplot) is created, the legend to the right of the
    axes.  The critical point is marked.
    """
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(9.0, 6.0), layout="constrained")
        ax = fig.subplots(2, 1, sharex=True)
        own = True
    else:
        fig, own = ax[0].figure, False
    top, bottom = ax
    critical = result.critical
    U_lo, U_hi = result.U_searched
    U_max = U_hi if critical is None or not np.isfinite(U_hi) else min(U_hi, 2.5 * critical.U)
    chosen = chosen_branches(result, branches, U_max)
    table = result.branches[result.branches["branch"].isin(chosen)]
    window = table[table["U"] <= U_max] if np.isfinite(U_max) else table
    # a branch named by its mode, numbered from 1 as in the modes file and the console
    numbers = result.mode_numbers
    for (branch, mode), rows in table.groupby(["branch", "mode"], sort=True):
        rows = rows.sort_values("U")
        name = f"{int(numbers[mode])}: {mode}" if mode in numbers else str(mode)
        label = name + (" (critical)" if critical is not None and branch == critical.branch else "")
        line, = top.plot(rows["U"], rows["log_decrement"], lw=1.6 if "critical" in label else 1.2, label=label)
        bottom.plot(rows["U"], rows["omega"], lw=1.2, color=line.get_color())
    top.axhline(0.0, color="0.3", lw=0.8)
    if critical is not None:
        top.plot([critical.U], [0.0], "o", mfc="none", mec="k", ms=9, label=f"U_f = {critical.U:.4g} m/s")
        bottom.plot([critical.U], [critical.omega], "o", mfc="none", mec="k", ms=9)
        for a in ax:
            a.axvline(critical.U, color="k", lw=0.6, ls=":")
    if np.isfinite(U_max):
        bottom.set_xlim(0.0, U_max)
    delta = _limits(window["log_decrement"], DELTA_FLOOR, DELTA_CEILING)
    if delta is not None:
        top.set_ylim(*delta)
    omega = _limits(window["omega"])
    if omega is not None:
        bottom.set_ylim(0.0, omega[1])
    top.set_ylabel("logarithmic decrement  δ = -2πσ/ω")
    bottom.set_ylabel("frequency  ω (rad/s)")
    bottom.set_xlabel("wind speed  U (m/s)")
    n_all = result.branches["branch"].nunique()
    shown = "" if len(chosen) == n_all else f"; {len(chosen)} of {n_all} branches shown"
    top.set_title(f"{result.method} ({result.aero}): {'no flutter' if critical is None else 'flutter'}{shown}")
    handles, labels = top.get_legend_handles_labels()
    if own:
        fig.legend(handles, labels, loc="outside right upper", fontsize="small", title="mode")
    else:
        top.legend(handles, labels, fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0),
                   borderaxespad=0.0)
    return fig
