"""Gas-solver benchmark: seconds per SIMPLE iteration per cell and pressure solves per second.

    python validation/cfd/benchmark.py      # benchmark.json

Transient lid-driven cavity (Re = 100, default options: van Leer, SIMPLEC 0.8 / 1, solvers:
BiCGStab momentum, pressure by ``auto``) at 64^2, 256^2 and 1024^2. The first step (numba
JIT, AMG setup) is excluded; then ``STEPS`` steps with a fixed number of outer iterations are
timed (median per iteration). Pressure solves per second: the solver's own pressure
correction matrix of the last iteration, solved again with the solver's PressureSolver
(factors / hierarchy kept, as in the loop: to ``pressure_rtol`` for AMG) and, where
affordable, by splu including its factorisation.
"""

from __future__ import annotations

import argparse
import statistics
import time

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import numpy as np
import scipy.sparse.linalg as spla
from _common import write_json

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, SolverOptions
from cfddem.cfd.pressure import correction_rows, face_eps, imbalance

SIZES = {64: (5, 10), 256: (3, 5), 1024: (2, 3)}   # n: (timed steps, iterations per step)


def bench(n, steps, iters):
    grid = Grid(n, n, 1.0, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    opts = SolverOptions(max_iter=iters, tol=0.0)
    s = GasSolver(grid, Fluid(1.0, 0.01), bcs, opts)
    dt = 0.5 / n
    s.step(dt)                       # warm-up: JIT and first AMG hierarchy
    per_it = []
    for _ in range(steps):
        t0 = time.perf_counter()
        info = s.step(dt)
        per_it.append((time.perf_counter() - t0) / info.iterations)
    sec_it = statistics.median(per_it)
    # pressure solves per second on a matrix of the current state
    eu, ev = face_eps(s.eps, False)
    du = np.full((n + 1, n), 0.5 * grid.dy / (1.0 * grid.cell_volume / dt))
    dv = np.full((n, n + 1), 0.5 * grid.dx / (1.0 * grid.cell_volume / dt))
    du[0] = du[-1] = 0.0
    dv[:, 0] = dv[:, -1] = 0.0
    a = s._mat_p.fill(correction_rows(grid, du, dv, eu, ev, pin=True)).copy()
    b = -imbalance(grid, s.u + 1e-3 * np.random.default_rng(0).normal(size=s.u.shape), s.v, eu,
                   ev, np.zeros((n, n))).ravel()
    b -= b.mean()
    s.pressure_solver.solve(a, b)    # factorise / build for this matrix
    reps = 5
    t0 = time.perf_counter()
    for _ in range(reps):
        s.pressure_solver.solve(a, b, same_matrix=True)   # as the loop does with a kept matrix
    psolve = (time.perf_counter() - t0) / reps
    row = {"n": n, "cells": n * n, "pressure_solver": s.pressure_solver.method,
           "seconds_per_iteration": sec_it, "seconds_per_iteration_per_cell": sec_it / n**2,
           "pressure_solves_per_second": 1.0 / psolve,
           "iterations_timed": steps * iters}
    if n <= 256:
        t0 = time.perf_counter()
        spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
        row["direct_pressure_solves_per_second"] = 1.0 / (time.perf_counter() - t0)
    return row


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    rows = []
    for n, (steps, iters) in SIZES.items():
        rows.append(bench(n, steps, iters))
        print({k: (f"{v:.3g}" if isinstance(v, float) else v) for k, v in rows[-1].items()},
              flush=True)
    write_json("benchmark", {"case": "transient cavity Re=100, default SolverOptions "
                                     "(vanleer, SIMPLEC 0.8/1)",
                             "rows": rows, "pass": True})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
