"""Write the input sets of tests/test_notebook_inputs.py: data that are NOT the shipped defaults.

Run from the repository root: ``.venv/bin/python tests/data/build_inputs.py``.  The files are
committed; this script says how each was made.

* ``quasi_steady_bluff_k.csv`` -- quasi-steady derivatives of a bluff deck (static coefficients
  below, pitch lever B/4), abscissa ``k = b omega / U``, nine uneven reduced velocities, rows in
  decreasing Ured.
* ``storebaelt_perturbed_v.csv`` -- the Storebaelt table with every value changed by a fixed
  pseudo-random 1-4 %, abscissa ``v = U / (omega B)``, rows reversed, a comment line among the
  rows and one empty cell (H5 at Ured 20).
* ``quasi_steady_round_ured.csv`` -- quasi-steady derivatives of a streamlined deck on round
  Ured = 2, 4, 6, 8, 10: the benchmark's section model does not flutter in this range.
* ``four_mode_deck.json`` -- a modes file of our own: a 1200 m simply supported deck sampled at
  49 stations, four sine modes (lateral, vertical, second vertical, torsional) with labels.
* ``four_mode_section.json`` -- its section model (same masses per metre and frequencies).
* ``cantilever_stiffer.json`` -- the cantilever of notebook 02 with 30 % more torsional stiffness
  and 10 % more mass per metre (so not the paper's model).
* ``three_span_lighter.json`` -- the three-span bridge of notebook 03 with 15 % less deck mass
  and mass inertia.
* ``four_mode_wind.json``, ``four_mode_coefficients.csv`` -- written by hand (not by this script): a wind
  file for the four-mode deck (Kaimal spectra, Sears' admittance) whose coefficients are a table
  beside it, at 0.5 deg incidence.
"""

import json
from pathlib import Path

import numpy as np

from flutterlab import FlutterDerivatives, paper
from flutterlab.fem import Model, read_model, write_model

HERE = Path(__file__).resolve().parent
DATA = HERE.parents[1] / "data"


def quasi_steady_bluff_k():
    ured = np.array([3.0, 3.7, 5.0, 6.2, 8.5, 11.0, 14.3, 19.0, 26.0])
    qs = FlutterDerivatives.quasi_steady(C_D=1.2, C_L=-0.2, C_M=0.02, dC_D=0.3, dC_L=4.0, dC_M=1.2,
                                         pitch_lever=0.25, K=2 * np.pi / ured)
    path = HERE / "quasi_steady_bluff_k.csv"
    qs.to_csv(path, abscissa="k", comment="quasi-steady bluff deck: C_D 1.2, C_L -0.2, C_M 0.02, "
                                           "slopes 0.3, 4.0, 1.2 per rad, pitch lever B/4 (tests/data/build_inputs.py)")
    lines = path.read_text().splitlines()
    header = [i for i, line in enumerate(lines) if line.startswith("k,")][0]
    path.write_text("\n".join(lines[:header + 1] + lines[header + 1:][::-1]) + "\n")


def storebaelt_perturbed_v():
    fd = FlutterDerivatives.from_csv(DATA / "derivatives" / "storebaelt_derivatives.csv")
    table = fd.measured_table("Ured")
    rng = np.random.default_rng(11)
    factor = 1 + rng.choice([-1, 1], table.shape) * rng.uniform(0.01, 0.04, table.shape)
    table = table * factor
    table.loc[20.0, "H5"] = np.nan
    lines = ["# Storebaelt girder, every value perturbed by 1-4 % (tests/data/build_inputs.py); v = U/(omega B)",
             ",".join(["v", *table.columns])]
    for i, (ured, row) in enumerate(table.iloc[::-1].iterrows()):
        cells = ["" if np.isnan(v) else f"{v:.6g}" for v in row]
        lines.append(",".join([repr(ured / (2 * np.pi)), *cells]))
        if i == 2:
            lines.append("# a comment among the rows")
    (HERE / "storebaelt_perturbed_v.csv").write_text("\n".join(lines) + "\n")


def quasi_steady_round_ured():
    ured = np.array([2.0, 4.0, 6.0, 8.0, 10.0])
    qs = FlutterDerivatives.quasi_steady(C_D=0.08, C_L=0.1, C_M=0.01, dC_D=0.0, dC_L=5.5, dC_M=1.3,
                                         pitch_lever=0.25, K=2 * np.pi / ured)
    qs.to_csv(HERE / "quasi_steady_round_ured.csv", abscissa="Ured",
              comment="quasi-steady streamlined deck on round Ured (tests/data/build_inputs.py)")


def four_mode_deck():
    L, n, B = 1200.0, 49, 25.0
    m, I_m = 15000.0, 1.6e6
    x = np.linspace(-L / 2, L / 2, n)
    xi = (x + L / 2) / L
    zero = np.zeros(n)
    first, second = np.sin(np.pi * xi), np.sin(2 * np.pi * xi)
    shapes = [("lateral 1", 0.42, m, (zero, first, zero)),
              ("vertical 1", 0.75, m, (first, zero, zero)),
              ("vertical 2", 1.35, m, (second, zero, zero)),
              ("torsion 1", 2.10, I_m, (zero, zero, first / (B / 2)))]
    weights = np.full(n, x[1] - x[0])
    weights[[0, -1]] /= 2  # the trapezoidal rule, as flutterlab integrates sampled shapes
    modes = []
    for number, (label, omega, mass, (h, p, alpha)) in enumerate(shapes, start=1):
        generalized = mass * float(np.sum(weights * (h ** 2 + p ** 2 + alpha ** 2)))
        modes.append({"mode": number, "omega": omega, "generalized_mass": round(generalized, 3),
                      "h": np.round(h, 6).tolist(), "p": np.round(p, 6).tolist(), "alpha": np.round(alpha, 8).tolist()})
    data = {"description": "tests/data/build_inputs.py: 1200 m simply supported deck, four sine modes "
                           "(h down, p downwind, alpha nose-up)",
            "B": B, "rho": 1.25, "damping_ratio": 0.005,
            "deck_nodes": [{"id": i + 1, "x": float(v), "y": 0.0, "z": 0.0} for i, v in enumerate(x)],
            "modes": modes, "labels": [s[0] for s in shapes]}
    (HERE / "four_mode_deck.json").write_text(json.dumps(data, indent=1))
    section = {"description": "section model of four_mode_deck.json", "B": B, "rho": 1.25, "damping_ratio": 0.005,
               "mass": {"p": m, "h": m, "alpha": I_m}, "omega": {"p": 0.42, "h": 0.75, "alpha": 2.10}}
    (HERE / "four_mode_section.json").write_text(json.dumps(section, indent=1))


def scaled_models():
    cantilever = read_model(DATA / "models" / "cantilever_airfoil.json")
    write_model(paper.with_scaled_sections(cantilever, J=1.3, mass=1.1), HERE / "cantilever_stiffer.json")
    three_span = read_model(DATA / "models" / "three_span_cable_stayed.json")
    write_model(paper.with_scaled_sections(three_span, mass=0.85, mass_inertia=0.85), HERE / "three_span_lighter.json")


if __name__ == "__main__":
    quasi_steady_bluff_k()
    storebaelt_perturbed_v()
    quasi_steady_round_ured()
    four_mode_deck()
    scaled_models()
