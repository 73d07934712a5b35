"""The scripted search behind the starred numbers of build_asymmetric_cable_stayed.py (Table 8).

Run from the repository root:
    .venv/bin/python data/models/search_asymmetric_cable_stayed.py [out.csv]
(about 5 minutes on an idle core; 15 on the shared 2-core machine under load)

Each model's first ``N_MODES`` modes are labelled like Table 8
(:func:`flutterlab.paper.region_labels`) and compared by label with Table 8's MIDAS column.
For every combination of the discrete and secondary unknowns (``GRID``: auxiliary piers in each
side span and what they hold, the pylon stiffness factor, the area of the two bundle cables, the
deck's radius of gyration) the three fundamental modes are first fitted, each by the unknown that
governs it (``KNOBS``: L-S-1 by the deck's lateral I, T-S-1 by its torsion constant J, V-S-1 by
the stays' dead-load stress, i.e. their area), by a few fixed-point steps omega^2 ~ knob; the
combination is then scored by

    score = max(miss of L-S-1, V-S-1, T-S-1) + median(miss over the 30; a label not found = 100 %)

The chosen combination (the lowest median among those with the three fundamental modes within
``KEY_LIMIT``) is re-fitted with the other two splits of the 494 m of side spans (``SPLITS``); the
layout with the lowest median is then fitted again with the secondary unknowns pushed further
(``WIDE``), and the final choice made by the same rule.  It prints the best of each pier layout and the final model's Table 8, and writes
every fitted model to the CSV; asymmetric_cable_stayed.md records the output.  Nothing but
build()'s arguments varies.
"""

from __future__ import annotations

import csv
import itertools
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import build_asymmetric_cable_stayed as bridge  # noqa: E402

from flutterlab import modal, paper  # noqa: E402
from flutterlab.paper import paper_table  # noqa: E402

TABLE8 = paper_table("table_8")
MIDAS = dict(zip(TABLE8["shape"], TABLE8["midas_2004"]))
KEY = ("L-S-1", "V-S-1", "T-S-1")
N_MODES = 45
SPLITS = (262.0, 272.0, 282.0)  # m, large side span (the small one is 494 m minus it)
#: mode: (the unknown that governs it, exponent p in omega^2 ~ unknown^p)
KNOBS = {"L-S-1": ("i_lateral", 1.0), "T-S-1": ("j", 1.0), "V-S-1": ("stay_stress", -1.0)}
BOUNDS = {"i_lateral": (5.0, 200.0), "j": (0.5, 20.0), "stay_stress": (150e6, 900e6)}
GRID = {
    "piers": [(a, b) for a in (0, 1, 2) for b in (0, 1, 2)],  # auxiliary piers in (LS, SS)
    "pier_dofs": ("uy uz rx", "uz rx"),  # held laterally too, or laterally sliding
    "pylon_stiffness": (1.0, 1.5, 2.2),
    "bundle_area_factor": (3.0, 10.0),
    "gyration": (5.0, 6.0),
}
#: stage 3: around the layout with the best median, the secondary unknowns pushed further
WIDE = {"pylon_stiffness": (2.2, 3.0, 4.0), "bundle_area_factor": (10.0, 20.0), "gyration": (5.0, 6.0)}
FIT_STEPS = 5
#: the chosen model must have the three fundamental modes within this of Table 8 (the issue's 3 %)
KEY_LIMIT = 0.03


def spans(large):
    """The region arguments of :func:`flutterlab.paper.region_labels` for a split."""
    x_high, x_low = large, large + bridge.MAIN_SPAN
    return dict(main_span=(x_high, x_low), side_spans={"LS": (0.0, x_high), "SS": (x_low, bridge.CABLE_STAYED_LENGTH)},
                pylons={"HP": x_high, "LP": x_low})


def build(large, piers, pier_dofs, **options):
    return bridge.build(large_side_span=large, auxiliary_piers={"LS": piers[0], "SS": piers[1]},
                        pier_dofs=pier_dofs, **options)


def labelled(model, large, n_modes=N_MODES):
    """(labels, omega) of the first modes, labelled like Table 8."""
    modes = modal(model, n_modes)
    table = paper.region_labels(modes, model, **spans(large))
    return list(table["label"]), modes.omega


def misses(labels, omega, reference=MIDAS) -> dict[str, float]:
    """Relative miss of every Table 8 mode by label (100 % at most, and where the label is not among ours)."""
    found = dict(zip(labels, omega))
    return {k: min(abs(found[k] / v - 1), 1.0) if k in found else 1.0 for k, v in reference.items()}


def score(miss) -> float:
    return max(miss[k] for k in KEY) + float(np.median(list(miss.values())))


def fit(large, piers, pier_dofs, options, steps=FIT_STEPS):
    """Fit L-S-1, T-S-1 and V-S-1 by their knobs (fixed-point omega^2 ~ knob^p); returns (options, miss)."""
    options = dict(options)
    miss = None
    for _ in range(steps):
        labels, omega = labelled(build(large, piers, pier_dofs, **options), large)
        miss = misses(labels, omega)
        found = dict(zip(labels, omega))
        if all(miss[k] < 0.003 for k in KEY):
            break
        for key, (knob, power) in KNOBS.items():
            if key in found:
                factor = np.clip((MIDAS[key] / found[key]) ** (2 / power), 0.5, 2.0)
                options[knob] = float(np.clip(options[knob] * factor, *BOUNDS[knob]))
    return options, miss


def record(rows, writer, layout, options, miss):
    """Keep a fitted model and write it to the CSV."""
    rows.append((score(miss), layout, options, miss))
    large, piers, dofs = layout
    writer.writerow([large, *piers, dofs, *(f"{options[n]:.5g}" for n in ("pylon_stiffness", "bundle_area_factor",
                                                                             "gyration")),
                     *(f"{options[knob]:.5g}" for knob, _ in KNOBS.values()),
                     *(f"{miss[k]:.4f}" for k in KEY), f"{np.median(list(miss.values())):.4f}", f"{score(miss):.4f}"])


def chosen(rows):
    """The row with the lowest median miss among those whose fundamental modes are within KEY_LIMIT
    (the lowest score when none is)."""
    within = [r for r in rows if max(r[3][k] for k in KEY) <= KEY_LIMIT]
    if within:
        return min(within, key=lambda r: np.median(list(r[3].values())))
    return min(rows, key=lambda r: r[0])


def line(tag, options, miss) -> str:
    keys = " ".join(f"{k} {100 * miss[k]:.1f} %" for k in KEY)
    shown = " ".join(f"{n}={v:.3g}" for n, v in options.items())
    return f"{tag:34s} score {score(miss):.3f} | {keys} | median {100 * np.median(list(miss.values())):.1f} % | {shown}"


def main(out_path):
    started = time.time()
    start = {"i_lateral": bridge.DECK_I_LATERAL, "j": bridge.DECK_J, "stay_stress": bridge.STAY_STRESS}
    rows = []
    with open(out_path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["large_side_span", "piers_LS", "piers_SS", "pier_dofs", "pylon_stiffness",
                         "bundle_area_factor", "gyration", *(knob for knob, _ in KNOBS.values()),
                         *(f"miss_{k}" for k in KEY), "median_miss", "score"])
        large = SPLITS[1]
        for piers, dofs, pylon, bundle, gyration in itertools.product(*GRID.values()):
            if piers == (0, 0) and dofs != GRID["pier_dofs"][0]:
                continue  # no pier: what it would hold does not matter
            secondary = dict(pylon_stiffness=pylon, bundle_area_factor=bundle, gyration=gyration)
            try:
                options, miss = fit(large, piers, dofs, {**start, **secondary})
            except Exception as error:  # an unstable or slack model scores nothing
                print("skipped", piers, dofs, secondary, error)
                continue
            record(rows, writer, (large, piers, dofs), options, miss)
        print(f"stage 1: best of each pier layout (large side span {large:.0f} m), {len(rows)} models fitted:")
        for piers, dofs in itertools.product(GRID["piers"], GRID["pier_dofs"]):
            mine = [r for r in rows if r[1][1:] == (piers, dofs)]
            if mine:
                best = min(mine, key=lambda r: r[0])
                print(line(f"piers {piers}, {dofs!r}", best[2], best[3]), flush=True)
        best = chosen(rows)
        print(f"[{time.time() - started:.0f} s]\nstage 2: the chosen layout with the other splits:")
        for other in SPLITS[::2]:
            layout = (other, *best[1][1:])
            options, miss = fit(*layout, best[2])
            record(rows, writer, layout, options, miss)
            print(line(f"large side span {other:.0f} m", options, miss))
        median_best = min(rows, key=lambda r: np.median(list(r[3].values())))
        print(f"[{time.time() - started:.0f} s]\nstage 3: the layout with the best median, "
              f"LS {median_best[1][0]:.0f} m, piers {median_best[1][1]}, {median_best[1][2]!r}, wider secondary values:")
        for large in SPLITS[1:]:
            for pylon, bundle, gyration in itertools.product(*WIDE.values()):
                layout = (large, *median_best[1][1:])
                secondary = dict(pylon_stiffness=pylon, bundle_area_factor=bundle, gyration=gyration)
                try:
                    options, miss = fit(*layout, {**median_best[2], **secondary})
                except Exception as error:
                    print("skipped", layout, secondary, error)
                    continue
                record(rows, writer, layout, options, miss)
                print(line(f"LS {large:.0f} m", options, miss), flush=True)
        score_, layout, options, miss = chosen(rows)
        print(f"[{time.time() - started:.0f} s]\nchosen (lowest median with L-S-1, V-S-1, T-S-1 within "
              f"{100 * KEY_LIMIT:.0f} %): large side span {layout[0]:.0f} m, piers {layout[1]}, {layout[2]!r}")
        print(line("", options, miss))
        labels, omega = labelled(build(*layout, **options), layout[0])
        found = dict(zip(labels, omega))
        print("Table 8 by label (MIDAS, this model, miss):")
        for k, v in MIDAS.items():
            print(f"  {k:10s} {v:7.3f} {found.get(k, np.nan):7.3f} {100 * miss[k]:6.1f} %")
        print("unmatched labels of this model's first 30:", [lab for lab in labels[:30] if lab not in MIDAS])


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/asymmetric_search.csv")
