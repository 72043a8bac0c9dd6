"""Where the gas solver's time goes: cProfile breakdown of a SIMPLE iteration.

    python validation/cfd/profile_step.py          # profile_step.json

Two workloads, each after a warm-up (numba JIT, first factorisation):
- ``cavity``: the steady lid-driven cavity of cavity.py (Re 100, 128^2, van Leer, SIMPLEC
  alpha_u 0.9), ``CAVITY_ITERATIONS`` outer iterations from rest;
- ``bed``: the bubbling-bed gas step (15 x 30 cells) replayed from a recorded coupled run
  (step_cost.py's recording, ``BED_STEPS`` steps after the inlet ramp).

Parts (cumulative time of the functions named, from cProfile):
assembly (momentum_static, momentum_rows), momentum solves (Gauss-Seidel / BiCGStab / LU),
pressure solves (triangular solves or AMG cycles), pressure factorisation / AMG setup,
continuity and correction kernels, residual and divergence checks, and the rest of
``GasSolver.step`` (Python overhead: argument checks, array copies, BC values). cProfile adds
its own overhead to every Python call, so the shares of the Python-heavy parts are upper
bounds; the JSON also has the unprofiled wall time per iteration / step.
"""

from __future__ import annotations

import argparse
import cProfile
import math
import os
import pstats
import sys
import time

import _common  # noqa: F401  (sets the BLAS threads before numpy)
from _common import write_json

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, SolverOptions

CAVITY_N = 128
CAVITY_ITERATIONS = 300
BED_STEPS = 100
PARTS = {
    "assembly": ("momentum_static", "momentum_rows", "assemble_momentum"),
    "momentum_solves": ("momentum_sweeps", "solve_momentum"),
    "pressure_factorisation_or_amg_setup": ("splu", "smoothed_aggregation_solver"),
    "pressure_solves": ("PressureSolver.solve",),
    "continuity_and_correction": ("imbalance_kernel", "face_coefficients_kernel",
                                  "correction_matrix_kernel", "correct_velocities_kernel",
                                  "max_relative_change"),
    "residuals_and_checks": ("stencil_residual", "field_extent", "_check"),
}


def breakdown(stats: pstats.Stats, total: float) -> dict:
    cum = {}
    for (_file, _line, name), (_cc, _nc, _tt, ct, _callers) in stats.stats.items():
        cum[name] = cum.get(name, 0.0) + ct
    cum["PressureSolver.solve"] = cum.get("solve", 0.0)
    out = {}
    for part, names in PARTS.items():
        if part == "pressure_solves":
            # PressureSolver.solve minus the factorisations / setups it triggers
            solve = sum(ct for (f, _l, n), (_c, _n, _t, ct, _cl) in stats.stats.items()
                        if n == "solve" and f.endswith("cfd/linear.py"))
            out[part] = solve - out["pressure_factorisation_or_amg_setup"]
        else:
            out[part] = sum(cum.get(n, 0.0) for n in names)
    out["python_overhead_rest_of_step"] = total - sum(out.values())
    return {k: {"s": v, "share": v / total} for k, v in out.items()}


def cavity_solver(n, iterations):
    grid = Grid(n, n, 1.0, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    opts = SolverOptions(alpha_u=0.9, alpha_p=1.0, max_iter=iterations, tol=1e-8)
    return GasSolver(grid, Fluid(rho=1.0, mu=0.01), bcs, opts)


def profile_cavity() -> dict:
    cavity_solver(16, 5).step(math.inf)
    s = cavity_solver(CAVITY_N, CAVITY_ITERATIONS)
    t0 = time.perf_counter()
    s.step(math.inf)
    wall = time.perf_counter() - t0
    s = cavity_solver(CAVITY_N, CAVITY_ITERATIONS)
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    info = s.step(math.inf)
    prof.disable()
    total = time.perf_counter() - t0
    return {"cells": CAVITY_N**2, "iterations": info.iterations,
            "unprofiled_ms_per_iteration": 1e3 * wall / info.iterations,
            "profiled_ms_per_iteration": 1e3 * total / info.iterations,
            "pressure_solver": s.pressure_solver.method,
            "parts": breakdown(pstats.Stats(prof), total)}


def profile_bed() -> dict:
    import step_cost
    rec, _loop, cfg, _summary = step_cost.record(end=(step_cost.WINDOW[0] + BED_STEPS + 10)
                                                 * 2e-4)
    lo = step_cost.WINDOW[0]
    gas, inlet = step_cost.make_solver(cfg, 1, "auto", rec[lo])

    def run(a, b):
        for n in range(a, b):
            *fields, inl = step_cost.tiled_inputs(rec[n], 1)
            inlet["v"] = inl
            gas.step(rec[n]["dt"], *fields)

    run(lo, lo + 5)
    t0 = time.perf_counter()
    run(lo + 5, lo + 5 + BED_STEPS // 2)
    wall = (time.perf_counter() - t0) / (BED_STEPS // 2)
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    run(lo + 5 + BED_STEPS // 2, lo + 5 + BED_STEPS)
    prof.disable()
    total = time.perf_counter() - t0
    steps = BED_STEPS - BED_STEPS // 2
    return {"cells": gas.grid.n_cells, "steps": steps,
            "unprofiled_ms_per_step": 1e3 * wall, "profiled_ms_per_step": 1e3 * total / steps,
            "pressure_solver": gas.pressure_solver.method,
            "parts": breakdown(pstats.Stats(prof), total)}


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    sys.path.insert(0, os.path.dirname(__file__))
    out = {"cavity": profile_cavity(), "bed": profile_bed(),
           "loadavg_1m": os.getloadavg()[0],
           "note": "shared 2-core machine, other jobs running: loaded timings; cProfile "
                   "overhead inflates the Python parts"}
    for name in ("cavity", "bed"):
        print(name, {k: f"{v['share']:.1%}" for k, v in out[name]["parts"].items()})
    write_json("profile_step", out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
