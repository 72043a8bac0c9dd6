"""Mass conservation with a void fraction varying in space and time.

    python validation/cfd/conservation.py      # conservation.json + conservation.png

Inlet south (ramped), outlet north, no-slip west / free-slip east, gravity; eps(x, y, t)
oscillates between about 0.45 and 0.95 (a travelling wave, like bubbles through a bed). 200
steps of 1 ms with each pressure solver. After every step the continuity residual
(sum over cells of |net outflow + V d(eps)/dt|) is recomputed here, independently of the
solver, relative to the inlet flux. Pass: below 1e-8 after every step for both solvers.
"""

from __future__ import annotations

import argparse

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
from _common import HERE, write_json

from cfddem.cfd import (
    Boundaries,
    Fluid,
    FreeSlipWall,
    GasSolver,
    Grid,
    NoSlipWall,
    PressureOutlet,
    SolverOptions,
    VelocityInlet,
)

STEPS, DT = 200, 1e-3


def eps_field(grid, t):
    x, y = np.meshgrid(grid.xc, grid.yc, indexing="ij")
    wave = np.sin(2 * np.pi * (y / grid.ly - 2.0 * t)) * np.cos(np.pi * x / grid.lx)
    return 0.7 + 0.25 * wave * np.cos(25.0 * t)


def independent_residual(grid, u, v, eps_new, eps_old, dt):
    e = np.pad(eps_new, 1, mode="edge")
    qx = 0.5 * (e[:-1, 1:-1] + e[1:, 1:-1]) * u * grid.dy * grid.depth
    qy = 0.5 * (e[1:-1, :-1] + e[1:-1, 1:]) * v * grid.dx * grid.depth
    r = qx[1:] - qx[:-1] + qy[:, 1:] - qy[:, :-1] + grid.cell_volume * (eps_new - eps_old) / dt
    return float(np.sum(np.abs(r)))


def run(psolver):
    grid = Grid(24, 48, 0.1, 0.2, 0.01)
    inlet = VelocityInlet(0.4, ramp_time=0.02)
    bcs = Boundaries(NoSlipWall(), FreeSlipWall(), inlet, PressureOutlet(0.0))
    s = GasSolver(grid, Fluid(1.2, 1.8e-5, (0.0, -9.81)), bcs,
                  SolverOptions(max_iter=20, pressure_solver=psolver), eps=eps_field(grid, 0))
    hist = []
    for n in range(1, STEPS + 1):
        eps_old, eps_new = s.eps, eps_field(grid, n * DT)
        info = s.step(DT, eps_new)
        q_in = float(np.sum(eps_new[:, 0] * inlet.speed(n * DT, grid.xc))) * grid.dx \
            * grid.depth
        hist.append({"step": n, "solver_continuity": info.continuity,
                     "independent": independent_residual(grid, s.u, s.v, eps_new, eps_old,
                                                         DT) / q_in,
                     "iterations": info.iterations, "converged": info.converged})
    return hist


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    out, ok = {}, True
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for psolver in ("direct", "amg"):
        hist = run(psolver)
        worst = max(h["independent"] for h in hist)
        out[psolver] = {"max_relative_residual": worst, "history": hist,
                        "steps_converged": sum(h["converged"] for h in hist)}
        ok &= worst < 1e-8
        ax.semilogy([h["step"] for h in hist], [max(h["independent"], 1e-18) for h in hist],
                    label=f"{psolver} (max {worst:.1e})")
        print(psolver, "max relative continuity residual", worst, flush=True)
    ax.axhline(1e-8, color="k", lw=0.8, ls="--", label="1e-8")
    ax.set_xlabel("step")
    ax.set_ylabel("sum |imbalance| / inlet flux")
    ax.legend()
    fig.tight_layout()
    fig.savefig(HERE / "conservation.png", dpi=120)
    write_json("conservation", {"steps": STEPS, "dt": DT, "tolerance": 1e-8, **out,
                                "pass": bool(ok)})
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
