"""A multi-pylon cable-stayed bridge built from the three-span model's members (issue 9's 24,000-DOF case).

``multi_pylon(n_pylons, refinement)`` strings ``n_pylons`` copies of the pylon of
data/models/build_three_span.py (fixed 20 m below the deck, 102 m above it, the deck on a sliding
bearing at its cross-beam) along one continuous deck of that model's section and derivatives:
a 130 m side span, ``n_pylons - 1`` main spans, a 130 m side span.  Every pylon carries the
three-span model's two fans of six stays (same area, modulus, mass per length, anchors at the same
nodes of the r = 1 mesh, dead-load tension of the same tributary deck length): an end pylon a side
fan and a main fan, an interior pylon two main fans.  ``n_pylons = 2`` with 385 m between the
pylons is the shipped three-span bridge (to round-off at ``refinement = 1``).

A real bridge of 24,000 DOFs has more members, not shorter ones: ``refinement`` r meshes the deck
r times finer than the paper's 30 elements and the pylons in elements of at most 25 / r m, as the
cable-stayed family of bench_direct.py does; r = 16 (deck elements of 1.16 m in the side spans and
main span / 256 in a main span, pylon elements of 1.54 m) is as fine as that family goes, so the
benchmark's models are never finer than a model it already trusts.

**Unequal main spans.**  The stays are in one plane on the deck's axis and the bearings hold the
deck in torsion at every pylon, so the torsion of each main span is decoupled from everything else:
equal main spans would give exactly (n_pylons - 1)-fold degenerate torsion modes (as the piers of
the uniform viaduct do), which no real bridge has and which makes following a torsion branch
ambiguous.  By default the main spans are therefore ``385 m x (1 + 0.01 p_j)`` with ``p`` the
non-palindromic permutation ``p_j = 5 j mod (n_pylons - 1)`` of 0 .. n_pylons - 2: lengths 385 to
about 1.1 x 385 m, no two equal, no mirror symmetry (a symmetric bridge would pair equal spans), and
adjacent torsion frequencies at least 1 % apart.  The stays of a main span keep their r = 1 anchor
nodes, so they land at the same fractions of the span (a fan scaled with its span).  Pass
``main_spans=[385.0] * (n_pylons - 1)`` for a Millau-like bridge of equal spans.
"""

from __future__ import annotations

import importlib.util
import math
from functools import lru_cache
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


@lru_cache(maxsize=None)
def three_span():
    """The builder module data/models/build_three_span.py (its constants, sections and pylon)."""
    spec = importlib.util.spec_from_file_location("build_three_span", ROOT / "data" / "models" / "build_three_span.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def staggered_spans(n_pylons: int, step: float = 0.01) -> list[float]:
    """Main spans ``MAIN_SPAN (1 + step p_j)``, ``p_j = 5 j mod (n_pylons - 1)``: distinct and not
    mirror-symmetric (for n_pylons - 1 prime to 5; otherwise ``7 j``, then ``11 j``)."""
    count = n_pylons - 1
    multiplier = next(m for m in (5, 7, 11, 13) if math.gcd(m, count) == 1 or count == 1)
    return [three_span().MAIN_SPAN * (1.0 + step * (multiplier * j % count)) for j in range(count)]


def deck_stations(main_spans, refinement: int):
    """Deck x coordinates and the indices of the pylons' deck nodes: the side spans in 7 r
    elements, each main span in 16 r (the three-span mesh r times finer)."""
    ts = three_span()
    side = ts.SIDE_ELEMENTS * refinement
    main = ts.MAIN_ELEMENTS * refinement
    pieces = [np.linspace(0.0, ts.SIDE_SPAN, side + 1)]
    pylons = [side]
    for length in main_spans:
        start = pieces[-1][-1]
        pieces.append(np.linspace(start, start + length, main + 1)[1:])
        pylons.append(pylons[-1] + main)
    start = pieces[-1][-1]
    pieces.append(np.linspace(start, start + ts.SIDE_SPAN, side + 1)[1:])
    return np.concatenate(pieces), pylons


def _fans(pylon, outward_spans, refinement, n_stations):
    """(deck node index, tributary length, span element count) of the stays of one pylon: per side
    the three-span anchors (r = 1 node numbers, times r), a side fan where the span is a side span."""
    ts = three_span()
    stays = []
    for direction, span in outward_spans:
        if span is None:  # side span: the backstay lands on the end pier, which carries half its tributary
            anchors, spacing = ts.SIDE_ANCHOR_NODES, ts.SIDE_SPAN / ts.SIDE_ELEMENTS
        else:
            anchors, spacing = ts.MAIN_ANCHOR_NODES, span / ts.MAIN_ELEMENTS
        for k in anchors:
            index = pylon + direction * k * refinement
            end_pier = index in (0, n_stations - 1)
            stays.append((index, spacing * (0.5 if end_pier else 1.0)))
    return stays


def multi_pylon(n_pylons: int, refinement: int = 16, main_spans=None):
    """The multi-pylon cable-stayed bridge as a :class:`flutterlab.Model` (see the module docstring).

    ``n_pylons`` >= 2; ``refinement`` r >= 1 (r = 16: about 2,000 DOFs per pylon and main span);
    ``main_spans``: the n_pylons - 1 main spans [m], default :func:`staggered_spans`.
    """
    from flutterlab import Deck, Model
    from flutterlab.fem import assemble
    from flutterlab.derivatives import FlutterDerivatives

    if n_pylons < 2:
        raise ValueError(f"a multi-pylon bridge needs at least 2 pylons, got {n_pylons}")
    ts = three_span()
    spans = staggered_spans(n_pylons) if main_spans is None else [float(s) for s in main_spans]
    if len(spans) != n_pylons - 1:
        raise ValueError(f"{n_pylons} pylons need {n_pylons - 1} main spans, got {len(spans)}")
    model = Model(gravity=(0.0, 0.0, 0.0))  # as the three-span model: straight stays, no sag
    xs, pylons = deck_stations(spans, refinement)
    deck_nodes = [model.add_node(x, 0.0, 0.0) for x in xs]
    deck = Deck(ts.WIDTH, FlutterDerivatives.theodorsen(), wind=(0.0, 1.0, 0.0), name="deck", source="theodorsen")
    section = ts.deck_section()
    for a, b in zip(deck_nodes[:-1], deck_nodes[1:]):
        model.add_beam(a, b, section, up=(0.0, 0.0, 1.0), deck=deck)
    tower = ts.tower_section()
    for j, index in enumerate(pylons):
        top, _ = ts._add_pylon(model, xs[index], ts.TOWER_HEIGHT, ts.TOWER_DEPTH, 25.0 / refinement, tower)
        model.fix(deck_nodes[index], "uy uz rx")  # the three-span model's "vertical" bearing
        outward = [(-1, spans[j - 1] if j > 0 else None), (1, spans[j] if j < len(spans) else None)]
        for node_index, tributary in _fans(index, outward, refinement, len(xs)):
            tension = ts.cable_tension(xs[node_index] - xs[index], ts.TOWER_HEIGHT, tributary)
            model.add_cable(top, deck_nodes[node_index], area=ts.CABLE["area"], E=ts.CABLE["E"], tension=tension,
                            mass=ts.CABLE_MASS)
    for index in (0, len(xs) - 1):
        model.fix(deck_nodes[index], "uy uz rx ux")  # end piers, holding the deck longitudinally too
    return model


def n_pylons_for(dofs: int, refinement: int = 16) -> int:
    """The number of pylons whose bridge has about ``dofs`` DOFs (after constraints)."""
    two, three = (assemble(multi_pylon(n, refinement)).n for n in (2, 3))
    return 2 + max(0, round((dofs - two) / (three - two)))


def element_lengths(model) -> dict:
    """Shortest and longest beam of the deck and of the pylons [m]."""
    lengths = {"deck": [], "pylon": []}
    for beam in model.beams:
        a, b = (model.nodes[node] for node in beam.nodes)
        lengths["deck" if beam.deck is not None else "pylon"].append(float(np.linalg.norm(b - a)))
    return {kind: (min(values), max(values)) for kind, values in lengths.items()}


def well_posedness(n_pylons: int, coarse: int = 8, fine: int = 16, n_modes: int = 30):
    """Print what makes the bridge a sensible flutter benchmark: DOFs and element lengths, the
    change of the first ten natural frequencies from refinement ``coarse`` to ``fine``, the
    ``n_modes`` lowest modes, and multimode's U_f with 30, 60 and 120 modes (0.3 % Rayleigh)."""
    import resource
    import time

    from bench_direct import multimode_by_count

    from flutterlab.fem import modal

    start = time.perf_counter()
    model = multi_pylon(n_pylons, fine)
    modes = modal(model, 120)
    elapsed = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{n_pylons} pylons, main spans {', '.join(f'{s:.1f}' for s in staggered_spans(n_pylons))} m")
    print(f"r = {fine}: {assemble(model).n} DOFs; build + modal(120) {elapsed:.1f} s, peak {peak:.0f} MB")
    for kind, (low, high) in element_lengths(model).items():
        print(f"  {kind} elements {low:.3f} to {high:.3f} m")
    omega_coarse = modal(multi_pylon(n_pylons, coarse), 10).omega
    change = np.abs(omega_coarse / modes.omega[:10] - 1)
    print(f"first 10 frequencies, r = {coarse} against r = {fine}: relative change "
          + " ".join(f"{c:.1e}" for c in change))
    print(modes.table[["label", "omega", "dominant"]].head(n_modes).T.to_string())
    for m, c in multimode_by_count(modes, (30, 60, 120), 0.003):
        print(f"multimode, {m:>3} modes: " + ("no flutter" if c is None else
              f"U_f = {c.U:.4f} m/s, omega_f = {c.omega:.5f} rad/s, K_f = {c.K:.5f} ({c.mode})"), flush=True)


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    well_posedness(int(sys.argv[1]) if len(sys.argv) > 1 else 12)
