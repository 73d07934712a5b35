"""Time the assembly and modal analysis of a ~10,000-DOF space frame (not a test).

    .venv/bin/python benchmarks/bench_modal.py [--bays 12] [--storeys 11] [--modes 20]

A regular building frame: (bays + 1)^2 steel columns per storey, beams both ways,
fixed at the base.  Prints the model size and the wall-clock time of each stage:
building the Model, assembling (element matrices, sparse assembly, constraints,
mechanism check by sparse LU) and ARPACK shift-invert for the lowest modes.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from flutterlab import Model, Section

from flutterlab.fem import assemble
from flutterlab.fem.modal import natural_modes

COLUMN = Section(E=2.1e11, G=8.1e10, area=0.02, I_vertical=4e-4, I_lateral=3e-4, J=1e-4, mass=160.0,
                 mass_inertia=2.0)
GIRDER = Section(E=2.1e11, G=8.1e10, area=0.012, I_vertical=3e-4, I_lateral=5e-5, J=2e-5, mass=900.0,
                 mass_inertia=10.0)


def frame(bays: int, storeys: int) -> Model:
    model = Model()
    node = {}
    for level in range(storeys + 1):
        for i in range(bays + 1):
            for j in range(bays + 1):
                node[i, j, level] = model.add_node(6.0 * i, 6.0 * j, 3.5 * level)
                if level == 0:
                    model.fix(node[i, j, level])
                    continue
                model.add_beam(node[i, j, level - 1], node[i, j, level], COLUMN, up=(1.0, 0.0, 0.0))
                if i:
                    model.add_beam(node[i - 1, j, level], node[i, j, level], GIRDER)
                if j:
                    model.add_beam(node[i, j - 1, level], node[i, j, level], GIRDER)
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bays", type=int, default=12)
    parser.add_argument("--storeys", type=int, default=11)
    parser.add_argument("--modes", type=int, default=20)
    args = parser.parse_args()

    t0 = time.perf_counter()
    model = frame(args.bays, args.storeys)
    t1 = time.perf_counter()
    asm = assemble(model)
    t2 = time.perf_counter()
    omega, shapes = natural_modes(asm, args.modes)
    t3 = time.perf_counter()
    residual = np.linalg.norm(asm.K @ shapes - (asm.M @ shapes) * omega ** 2, axis=0) / np.linalg.norm(
        asm.K @ shapes, axis=0)

    print(f"model: {len(model.nodes)} nodes, {len(model.beams)} beams, {asm.n} free DOFs, "
          f"K with {asm.K.nnz} non-zeros")
    print(f"build model      {t1 - t0:8.3f} s")
    print(f"assemble + check {t2 - t1:8.3f} s")
    print(f"modal ({args.modes} modes) {t3 - t2:8.3f} s")
    print(f"omega (rad/s): {np.array2string(omega[:6], precision=4)} ... {omega[-1]:.4f}")
    print(f"max relative residual |K phi - w^2 M phi| / |K phi| = {residual.max():.1e}")


if __name__ == "__main__":
    main()
