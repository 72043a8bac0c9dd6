"""Shared helpers of the gas-solver validations: output files and the cavity set-up.

Import this module before numpy in every script: it pins OpenBLAS to one thread (on the
shared 2-core machine a multi-threaded BLAS made each vector dot product ~50x slower).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from cfddem.cfd import (
    Boundaries,
    Fluid,
    GasSolver,
    Grid,
    NoSlipWall,
    SolverOptions,
)
from cfddem.cfd.ghia import GHIA_U, GHIA_V, SUSPECT_POINTS, centreline_profiles

HERE = Path(__file__).resolve().parent


def write_json(name: str, data: dict) -> Path:
    """Write ``validation/cfd/<name>.json`` with the machine notes added."""
    data = dict(data)
    data["machine"] = {"python": platform.python_version(), "cpus": os.cpu_count(),
                       "note": "shared 2-core machine; timings are noisy"}
    path = HERE / f"{name}.json"
    path.write_text(json.dumps(data, indent=1, default=float) + "\n")
    return path


def run_cavity(re: float, n: int, scheme: str = "vanleer", algorithm: str = "simplec",
               tol: float = 1e-8, max_iter: int = 40000, alpha_u: float | None = None,
               **options) -> dict:
    """Steady lid-driven cavity (unit square, U = 1, rho = 1, mu = 1/Re) and its Ghia errors.

    ``alpha_u`` replaces the algorithm's default momentum relaxation (SIMPLE 0.7, SIMPLEC
    0.8); further keyword arguments go to :class:`SolverOptions`.
    """
    grid = Grid(n, n, 1.0, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    relax = {"simple": (0.7, 0.3), "simplec": (0.8, 1.0)}[algorithm]
    if alpha_u is not None:
        relax = (alpha_u, relax[1])
    opts = SolverOptions(algorithm=algorithm, convection=scheme, alpha_u=relax[0],
                         alpha_p=relax[1], max_iter=max_iter, tol=tol, **options)
    solver = GasSolver(grid, Fluid(rho=1.0, mu=1.0 / re), bcs, opts)
    t0 = time.perf_counter()
    info = solver.step(math.inf)
    wall = time.perf_counter() - t0
    u, v = centreline_profiles(solver.u, solver.v)
    du = np.abs(u - GHIA_U[int(re)])
    dv = np.abs(v - GHIA_V[int(re)])
    fine = np.linspace(0.0, 1.0, 2001)
    uf, vf = centreline_profiles(solver.u, solver.v, y=fine, x=fine)
    keep_v = np.ones(dv.size, bool)
    keep_v[SUSPECT_POINTS.get(int(re), {}).get("v", [])] = False
    return {"re": re, "n": n, "scheme": scheme, "algorithm": algorithm,
            "alpha_u": relax[0], "alpha_p": relax[1], "tol": tol,
            "pressure_solver": solver.pressure_solver.method,
            "momentum_solver": opts.momentum_solver,
            "iterations": info.iterations, "converged": info.converged,
            "continuity": info.continuity, "wall_seconds": wall,
            "seconds_per_iteration": wall / info.iterations,
            "y": solver_points("y"), "u": u.tolist(), "x": solver_points("x"), "v": v.tolist(),
            "u_min": float(uf.min()), "y_at_u_min": float(fine[uf.argmin()]),
            "v_max": float(vf.max()), "x_at_v_max": float(fine[vf.argmax()]),
            "v_min": float(vf.min()), "x_at_v_min": float(fine[vf.argmin()]),
            "max_dev_u": float(du.max()), "max_dev_v": float(dv.max()),
            "max_dev": float(max(du.max(), dv.max())),
            "max_dev_without_suspect": float(max(du.max(), dv[keep_v].max()))}


def solver_points(axis: str) -> list[float]:
    from cfddem.cfd.ghia import GHIA_X, GHIA_Y
    return (GHIA_Y if axis == "y" else GHIA_X).tolist()
