"""Pressure-correction solve time against unknowns (1e3 .. 1e6): pyamg vs sparse direct.

    python validation/cfd/pressure_scaling.py      # pressure_scaling.json + .png

The matrix is the solver's own pressure-correction operator (``cfddem.cfd.pressure``) on an
n x n grid with walls on three sides and an outlet on the fourth (Dirichlet p' = 0), uniform
d. Direct: scipy splu (MMD on A^T + A), factorisation + solve, redone for every matrix as the
SIMPLE loop must. AMG: pyamg smoothed aggregation + CG to rtol 1e-8; setup and solve timed
apart; the SIMPLE loop pays a setup (or a factorisation) only when it refreshes its kept
pressure matrix (``SolverOptions.pressure_refresh_tol``), not per solve. Medians of
repeats; exponents fitted by least squares on log t = a + b log N for N >= 1e4.
"""

from __future__ import annotations

import argparse
import statistics
import time

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
import pyamg
import scipy.sparse.linalg as spla
from _common import HERE, write_json

from cfddem.cfd import Grid
from cfddem.cfd.linear import StencilMatrix
from cfddem.cfd.pressure import correction_rows

SIZES = (32, 64, 128, 256, 512, 1024)
REBUILD_EVERY = 50
DIRECT_LIMIT_S = 120.0   # skip larger direct solves once one takes longer than this


def pressure_matrix(n):
    grid = Grid(n, n, 1.0, 1.0, 1.0)
    du = np.full((n + 1, n), 1e-2)
    dv = np.full((n, n + 1), 1e-2)
    du[0] = du[-1] = 0.0          # walls west/east
    dv[:, 0] = 0.0                # wall south; the north faces stay: outlet (p' = 0 beyond)
    eu, ev = np.ones((n + 1, n)), np.ones((n, n + 1))
    return StencilMatrix(n, n).fill(correction_rows(grid, du, dv, eu, ev, pin=False)).copy()


def timed(fn, repeats):
    out, ts = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return out, statistics.median(ts)


def fit(ns, ts):
    ns, ts = np.asarray(ns, float), np.asarray(ts, float)
    sel = ns >= 1e4
    b, a = np.polyfit(np.log(ns[sel]), np.log(ts[sel]), 1)
    return float(b), float(np.exp(a))


def measure(n, rng, reps, direct):
    """Timings of one size (direct skipped when ``direct`` is False)."""
    a = pressure_matrix(n)
    b = rng.normal(size=a.shape[0])
    row = {"n": n, "unknowns": n * n}
    if direct:
        x, t = timed(lambda: spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b), reps)
        row["direct_s"] = t
        row["direct_residual"] = float(np.linalg.norm(b - a @ x) / np.linalg.norm(b))
    ml, t_setup = timed(lambda: pyamg.smoothed_aggregation_solver(
        a, symmetry="symmetric", max_coarse=500), reps)
    count = []

    def solve():
        count.clear()
        return spla.cg(a, b, rtol=1e-8, M=ml.aspreconditioner(cycle="V"), maxiter=500,
                       callback=lambda _: count.append(1))[0]

    x, t_solve = timed(solve, reps)
    row.update(amg_setup_s=t_setup, amg_solve_s=t_solve, amg_cg_iterations=len(count),
               amg_residual=float(np.linalg.norm(b - a @ x) / np.linalg.norm(b)),
               amg_amortised_s=t_solve + t_setup / REBUILD_EVERY)
    return row


def crossover_unknowns(rows):
    """Unknowns where amortised AMG becomes faster than direct (log-log interpolation)."""
    both = [r for r in rows if "direct_s" in r]
    f = [np.log(r["direct_s"] / r["amg_amortised_s"]) for r in both]
    if f[0] >= 0:
        return float(both[0]["unknowns"])      # AMG already faster at the smallest size
    for r0, r1, f0, f1 in zip(both, both[1:], f, f[1:]):
        if f0 < 0 <= f1:
            w = -f0 / (f1 - f0)
            return float(np.exp((1 - w) * np.log(r0["unknowns"]) + w * np.log(r1["unknowns"])))
    return None


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    rng = np.random.default_rng(1)
    rows = []
    direct_ok = True
    for n in SIZES:
        reps = 5 if n <= 128 else (2 if n <= 512 else 1)
        row = measure(n, rng, reps, direct_ok)
        direct_ok = row.get("direct_s", np.inf) < DIRECT_LIMIT_S
        print({k: (f"{v:.3g}" if isinstance(v, float) else v) for k, v in row.items()},
              flush=True)
        rows.append(row)
    nd = [r["unknowns"] for r in rows if "direct_s" in r]
    td = [r["direct_s"] for r in rows if "direct_s" in r]
    na = [r["unknowns"] for r in rows]
    exps = {"direct": fit(nd, td)[0],
            "amg_solve": fit(na, [r["amg_solve_s"] for r in rows])[0],
            "amg_setup": fit(na, [r["amg_setup_s"] for r in rows])[0],
            "amg_amortised": fit(na, [r["amg_amortised_s"] for r in rows])[0]}
    crossover = crossover_unknowns(rows)
    from cfddem.cfd.options import DIRECT_PRESSURE_MAX_CELLS
    ok = crossover is not None and all(r["amg_residual"] < 1e-8 for r in rows)
    write_json("pressure_scaling", {
        "rows": rows, "exponents": exps, "crossover_unknowns": crossover,
        "default_direct_max_cells": DIRECT_PRESSURE_MAX_CELLS, "rebuild_every": REBUILD_EVERY,
        "pass": ok})
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.loglog(nd, td, "o-", label=f"splu factor+solve (N^{exps['direct']:.2f})")
    ax.loglog(na, [r["amg_solve_s"] for r in rows], "s-",
              label=f"AMG-CG solve (N^{exps['amg_solve']:.2f})")
    ax.loglog(na, [r["amg_setup_s"] for r in rows], "^--",
              label=f"AMG setup (N^{exps['amg_setup']:.2f})")
    ax.loglog(na, [r["amg_amortised_s"] for r in rows], "k:",
              label=f"AMG solve + setup/{REBUILD_EVERY}")
    if crossover:
        ax.axvline(crossover, color="gray", lw=0.8)
    ax.set_xlabel("unknowns N")
    ax.set_ylabel("seconds")
    ax.set_title("pressure-correction solve")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "pressure_scaling.png", dpi=120)
    print("exponents", exps, "crossover", crossover)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
