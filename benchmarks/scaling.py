"""The direct solver's scaling, read back from what benchmarks/bench_direct.py --scaling measured (issue 22).

``benchmarks/results/direct_scaling.csv`` holds one row per size of the multi-pylon family (CPU seconds
per K of the sweep and its parts, the floor, K solved, peak memory, and bench_cluster.py's serial
against 2 worker processes where it has run); ``direct_scaling.json`` the machine and the commit and
command of each row.  This module reads them, fits the exponent of the cost per K against DOFs (least
squares on log-log) and draws the figure and the tables of the book's performance page
(``book/performance.md``, through the Sphinx extension ``book/_ext/scaling_page.py``): nothing on
that page is typed in.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
CSV = RESULTS / "direct_scaling.csv"
PROVENANCE = RESULTS / "direct_scaling.json"
#: Issue 22's targets: cost per K at most ~ DOFs^1.1, under 20 floors, peak memory under 2 GB at 24k DOFs.
TARGET_EXPONENT = 1.1
TARGET_FLOORS = 20.0
TARGET_MEMORY_MB = 2048.0
TARGET_MEMORY_DOFS = 24_000
#: The parts of a K as the figure stacks them: (label, CSV columns summed), CPU s per K.
PARTS = [("assembly of T(s)", ["assembly_s"]),
         ("sparse LU factorizations", ["factorization_s"]),
         ("LU solves", ["lu_solves_s"]),
         ("Ritz eigen-solve (2p x 2p)", ["small_eig_s"]),
         ("dense n x p work", ["dense_other_s", "matching_s"]),
         ("Arnoldi (K the projection left)", ["arpack_s"]),
         ("tracking", ["tracking_s"])]
#: The parts table's short headers, in PARTS' order.
SHORT = ["assembly", "LUs", "solves", "Ritz eig", "n x p", "Arnoldi", "tracking"]


def read(path: Path = CSV):
    """The multi-pylon rows of the scaling CSV, by DOFs, with the per-K parts summed as the figure shows them."""
    import pandas as pd

    table = pd.read_csv(path)
    table = table[table["kind"] == "multi-pylon"].sort_values("DOFs").reset_index(drop=True)
    for label, columns in PARTS:
        table[label] = table[columns].fillna(0.0).sum(axis=1)
    return table


def provenance(path: Path = PROVENANCE) -> dict:
    return json.loads(path.read_text())


def exponent(table, values=None) -> float:
    """The exponent a of ``values`` ~ DOFs^a (default the cost per K), least squares on log-log over
    the rows.  Linear in the logarithms: the exponent of a product is the sum of its factors'."""
    values = table["cpu_per_K_s"] if values is None else values
    return float(np.polyfit(np.log(table["DOFs"]), np.log(values), 1)[0])


def figure(table):
    """Left: CPU s per K against DOFs (log-log) with the floor, 20 floors, the fitted power law and the
    DOFs^1.1 target through the smallest size; right: where a K's time goes at each size."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = table["DOFs"].to_numpy(float)
    cost = table["cpu_per_K_s"].to_numpy(float)
    floor = table["floor_s"].to_numpy(float)
    slope = exponent(table)
    fit = np.exp(np.polyval(np.polyfit(np.log(n), np.log(cost), 1), np.log(n)))
    # one column, as wide as the book's text (about 700 px): the page shows it unscaled at 1280 px
    fig, (left, right) = plt.subplots(2, 1, figsize=(7.2, 10.0), dpi=100, gridspec_kw={"height_ratios": [1.15, 1]})
    left.loglog(n, cost, "o-", color="C0", lw=2, label="measured: CPU s per K of the sweep")
    left.loglog(n, fit, "--", color="C0", lw=1, label=f"least squares: DOFs^{slope:.2f}")
    left.loglog(n, cost[0] * (n / n[0]) ** TARGET_EXPONENT, ":", color="k",
                label=f"target DOFs^{TARGET_EXPONENT} (through the smallest)")
    left.loglog(n, TARGET_FLOORS * floor, "-.", color="C2", label=f"target: {TARGET_FLOORS:.0f} floors")
    left.loglog(n, floor, "s-", color="C2", label="floor: one sparse LU of T(s) + one solve")
    left.set_xlabel("DOFs (multi-pylon bridge, r = 16)")
    left.set_ylabel("CPU seconds")
    left.set_xticks(n)
    left.set_xticklabels([f"{int(v):,}" for v in n])
    left.minorticks_off()
    left.grid(True, which="major", alpha=0.3)
    left.set_title("cost per K against model size")
    left.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=9.5, frameon=False)
    bottom = np.zeros(len(n))
    positions = np.arange(len(n))
    for i, (label, _) in enumerate(PARTS):
        values = table[label].to_numpy(float)
        right.bar(positions, values, bottom=bottom, color=f"C{i}", label=label, width=0.6)
        bottom += values
    right.set_xticks(positions)
    right.set_xticklabels([f"{int(v):,}" for v in n])
    right.set_xlabel("DOFs")
    right.set_ylabel("CPU seconds per K")
    right.set_title("where a K's time goes")
    right.grid(True, axis="y", alpha=0.3)
    right.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=9.5, frameon=False)
    fig.tight_layout()
    return fig


def _number(value, digits=3):
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}" if abs(value) < 1000 else f"{value:,.0f}"


def cost_rows(table):
    """(header, rows) of the cost table: per size, K solved, CPU s per K, sparse LUs per K, the floor and
    the ratio, total time, peak memory, and serial against 2 workers where bench_cluster.py ran."""
    header = ["DOFs", "K", "s / K", "LUs / K", "floor, s", "floors", "run, s", "peak MB", "2 workers"]
    rows = []
    for _, r in table.iterrows():
        speedup = r.get("speedup_2_workers", np.nan)
        rows.append([f"{int(r['DOFs']):,}", f"{int(r['n_K'])}", _number(r["cpu_per_K_s"]), _number(r["LUs_per_K"]),
                     _number(r["floor_s"]), _number(r["ratio_to_floor"]), _number(r["total_wall_s"]),
                     _number(r["peak_rss_MB"]),
                     "-" if not np.isfinite(speedup) else f"{speedup:.2f}x"])
    return header, rows


def parts_rows(table):
    """(header, rows) of the parts table: CPU s per K of each part, at each size."""
    header = ["DOFs"] + SHORT + ["all"]
    rows = [[f"{int(r['DOFs']):,}"] + [f"{r[label]:.2f}" for label, _ in PARTS] + [f"{r['cpu_per_K_s']:.2f}"]
            for _, r in table.iterrows()]
    return header, rows


def summary(table, record) -> dict:
    """The figures the page's text quotes: exponent, floors, memory at the size nearest 24k, machine."""
    near = table.iloc[int(np.argmin(np.abs(table["DOFs"] - TARGET_MEMORY_DOFS)))]
    commits = sorted({run["commit"] for run in record["runs"].values()})
    dates = sorted(run["date"] for run in record["runs"].values())
    largest = table.iloc[-1]
    lu_share = (largest["factorization_s"] + largest["lu_solves_s"]) / largest["cpu_per_K_s"]
    # the cost per K is (LUs per K) x (cost per LU, everything else in the K included): which one grows
    return {"exponent": exponent(table), "sizes": len(table),
            "LU_exponent": exponent(table, table["LUs_per_K"]),
            "per_LU_exponent": exponent(table, table["cpu_per_K_s"] / table["LUs_per_K"]),
            "floor_exponent": exponent(table, table["floor_s"]),
            "LUs_range": (float(table["LUs_per_K"].min()), float(table["LUs_per_K"].max())),
            "ratio_min": float(table["ratio_to_floor"].min()), "ratio_max": float(table["ratio_to_floor"].max()),
            "memory_dofs": int(near["DOFs"]), "memory_MB": float(near["peak_rss_MB"]),
            "largest_dofs": int(largest["DOFs"]), "largest_MB": float(largest["peak_rss_MB"]),
            "largest_LUs": float(largest["LUs_per_K"]), "largest_lu_share": float(lu_share),
            "commits": commits, "dates": (dates[0], dates[-1]), "machine": record["machine"],
            "note": record.get("note", "")}
