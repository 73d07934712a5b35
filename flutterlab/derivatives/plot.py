"""Figures of flutter derivatives (the paper's Fig. 3 and Fig. 10 layout)."""

from __future__ import annotations

import numpy as np

from ..conventions import DERIVATIVE_NAMES

_FAMILIES = (("H", "vertical: $H_i^*$"), ("P", "lateral: $P_i^*$"), ("A", "torsional: $A_i^*$"))


def plot_derivatives(fd, Ured=None, title=None):
    """Three panels (H*, P*, A*) against Ured = 2 pi / K; returns the Figure."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (family, label) in zip(axes, _FAMILIES):
        for i in range(1, 7):
            name = f"{family}{i}"
            color = colors[(i - 1) % len(colors)]
            K_points, values = fd.measured(name)
            if fd.is_analytic:
                ured = np.linspace(0.5, 20.0, 300) if Ured is None else np.asarray(Ured, dtype=float)
            elif K_points.size:
                lo, hi = 2 * np.pi / K_points.max(), 2 * np.pi / K_points.min()
                ured = np.linspace(lo, hi, 200) if Ured is None else np.asarray(Ured, dtype=float)
            else:
                continue  # absent (taken as zero): nothing measured to show
            curve = fd.with_extrapolation("hold" if fd.extrapolate == "raise" else fd.extrapolate)
            line = curve.evaluate(2 * np.pi / ured)[..., DERIVATIVE_NAMES.index(name)]
            if fd.is_analytic and not np.any(line):
                continue  # identically zero in this theory
            ax.plot(ured, line, "-", color=color, label=f"${family}_{i}^*$")
            if K_points.size:
                ax.plot(2 * np.pi / K_points, values, "o", color=color, ms=4)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_xlabel(r"$U_{red} = U/(fB) = 2\pi/K$")
        ax.set_title(label)
        if ax.get_legend_handles_labels()[0]:
            # under the panel, not over the curves: measured derivatives fill the whole panel
            ax.legend(fontsize=8, ncol=6, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False,
                      handlelength=1.5, columnspacing=1.0)
        else:
            ax.text(0.5, 0.5, "all zero", transform=ax.transAxes, ha="center", va="center", color="0.4")
            ax.set_yticks([])
    fig.suptitle(title or fd.name)
    return fig
