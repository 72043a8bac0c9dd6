"""Cost of the transient gas step of the coupled loop against the number of gas cells.

    python validation/cfd/step_cost.py                 # step_cost.json + step_cost.png
    python validation/cfd/step_cost.py --quick         # 450 .. 7,200 cells only

1. ``cases/bubbling_bed`` (15 x 30 gas cells, dt = 2e-4 s) runs for ``RECORD_END`` s of
   simulated time; every call of ``GasSolver.step`` inside the coupled loop is timed there
   (``in_loop``) and its inputs (eps, eps_old, drag beta and source on the faces, the inlet
   velocities) and the gas state before it are recorded.
2. The steps of the window ``WINDOW`` (after the inlet ramp, while the bed expands and
   erupts: the hardest steps of the run) are replayed through a fresh ``GasSolver`` on the
   15 x 30 grid and on k x k tilings of it (``k = 1, 2, 4, 8, 15``: 450 .. 101,250 cells;
   the same cell size, time step and local flow, k^2 copies of the bed side by side and on
   top of each other, so the cost per cell at equal local physics is what changes). The gas
   starts from the recorded (tiled) state at the window's start; the first ``WARMUP`` steps
   (numba JIT, first factorisation / hierarchy) are left out. Each size is replayed
   ``REPEATS`` times; the figures are the medians over the repeats of the median step time.

Pass (stated before running): in the coupled loop the gas step takes at most 3 ms per CFD
step for the 450 cells, and the replayed cost per cell and step of the default solver
(``pressure_solver = "auto"``) stays within a factor 2 of the 450-cell figure up to 1e5 cells
(our reading of "flat"). The machine is shared (2 cores, other jobs running): the JSON
records the load average with each figure.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
from _common import HERE, write_json

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, SolverOptions
from cfddem.cfd.boundary import PressureOutlet, VelocityInlet
from cfddem.scenes import load_case

CASE = HERE.parents[1] / "cases" / "bubbling_bed"
RECORD_END = 0.1          # s simulated (500 CFD steps)
WINDOW = (250, 490)       # recorded steps replayed (t = 0.05 .. 0.098 s)
WARMUP = 5
REPEATS = 3
TILES = (1, 2, 4, 8, 15)
STEPS = {1: 240, 2: 240, 4: 120, 8: 60, 15: 30}     # replayed steps per size (after warm-up)
TARGET_MS_450 = 3.0
FLAT_FACTOR = 2.0
FIELDS = ("eps_new", "eps_old", "beta_u", "beta_v", "src_u", "src_v")


def record(end: float = RECORD_END):
    """Run the case to ``end`` s; returns (per-step inputs, in-loop step seconds, config)."""
    rec, times = [], []
    orig = GasSolver.step

    def step(self, dt, eps_new=None, eps_old=None, beta_u=None, beta_v=None, src_u=None,
             src_v=None):
        entry = {"dt": dt, "eps_new": np.array(eps_new), "eps_old": np.array(eps_old),
                 "beta_u": np.array(beta_u), "beta_v": np.array(beta_v),
                 "src_u": np.array(src_u), "src_v": np.array(src_v),
                 "inlet": np.array(self.bcs.normal_values(self.grid, self.t + dt)["south"]),
                 "u": self.u.copy(), "v": self.v.copy(), "p": self.p.copy()}
        t0 = time.perf_counter()
        info = orig(self, dt, eps_new, eps_old, beta_u, beta_v, src_u, src_v)
        times.append(time.perf_counter() - t0)
        entry["iterations"] = info.iterations
        rec.append(entry)
        return info

    GasSolver.step = step
    try:
        _, _, scene, cfg = load_case(CASE, ["run.progress=false", f"run.end_time={end}",
                                            "output.vtk=false", "output.snapshot=false"])
        with tempfile.TemporaryDirectory(prefix="step_cost_") as out:
            summary = scene.run(CASE, cfg, out)
    finally:
        GasSolver.step = orig
    return rec, np.array(times), cfg, summary


def tile_cell(a, k):
    """(nx, ny) cell field -> (k nx, k ny)."""
    return np.tile(a, (k, k))


def tile_xface(a, k):
    """(nx+1, ny) x-face field -> (k nx + 1, k ny): tiles of the first nx faces, last face kept
    (the copies meet on an interior face that takes the west wall's neighbour value)."""
    body = np.tile(a[:-1], (k, k))
    return np.concatenate([body, np.tile(a[-1:], (1, k))], axis=0)


def tile_yface(a, k):
    """(nx, ny+1) y-face field -> (k nx, k ny + 1)."""
    body = np.tile(a[:, :-1], (k, k))
    return np.concatenate([body, np.tile(a[:, -1:], (k, 1))], axis=1)


def tiled_inputs(entry, k):
    return (tile_cell(entry["eps_new"], k), tile_cell(entry["eps_old"], k),
            tile_xface(entry["beta_u"], k), tile_yface(entry["beta_v"], k),
            tile_xface(entry["src_u"], k), tile_yface(entry["src_v"], k),
            np.tile(entry["inlet"], k))


def make_solver(cfg, k, pressure_solver, first):
    dom = cfg["domain"]
    grid = Grid(k * dom["nx"], k * dom["ny"], k * dom["width"], k * dom["height"],
                depth=dom["depth"])
    inlet = {"v": None}
    bcs = Boundaries(west=NoSlipWall(), east=NoSlipWall(),
                     south=VelocityInlet(velocity=lambda t, s: inlet["v"]),
                     north=PressureOutlet(0.0))
    from cfddem.bed import build
    from cfddem.bed.schema import SCHEMA
    from cfddem.config.typed import typed
    ph = build.physics(typed(cfg, SCHEMA))
    opts = SolverOptions(max_iter=cfg["run"]["gas_max_iter"], tol=cfg["run"]["gas_tol"],
                         pressure_solver=pressure_solver)
    gas = GasSolver(grid, Fluid(rho=ph.rho_f, mu=ph.mu, gravity=(0.0, -9.81)), bcs, opts,
                    eps=tile_cell(first["eps_old"], k))
    gas.u[...] = tile_xface(first["u"], k)
    gas.v[...] = tile_yface(first["v"], k)
    gas.p[...] = tile_cell(first["p"], k)
    return gas, inlet


def replay(rec, cfg, k, pressure_solver, n_steps):
    lo = WINDOW[0]
    hi = min(WINDOW[1], lo + WARMUP + n_steps)
    gas, inlet = make_solver(cfg, k, pressure_solver, rec[lo])
    times, iters = [], []
    for n in range(lo, hi):
        e = rec[n]
        *fields, inl = tiled_inputs(e, k)
        inlet["v"] = inl
        t0 = time.perf_counter()
        info = gas.step(e["dt"], *fields)
        if n - lo >= WARMUP:
            times.append(time.perf_counter() - t0)
            iters.append(info.iterations)
    return {"median_s": statistics.median(times), "mean_s": float(np.mean(times)),
            "iterations_per_step": float(np.mean(iters)), "steps": len(times),
            "pressure_refreshes": gas.n_pressure_refresh,
            "pressure_method": gas.pressure_solver.method}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tilings 1, 2, 4 only; no JSON/PNG")
    a = ap.parse_args(argv)
    tiles = TILES[:3] if a.quick else TILES
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    rec, loop_s, cfg, summary = record()
    print(f"recorded {len(rec)} steps in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    loop = loop_s[WARMUP:]
    in_loop = {"median_ms": 1e3 * float(np.median(loop)), "mean_ms": 1e3 * float(loop.mean()),
               "p90_ms": 1e3 * float(np.percentile(loop, 90)), "steps": int(loop.size),
               "iterations_per_step": float(np.mean([e["iterations"] for e in rec[WARMUP:]])),
               "coupled_run_cfd_s": summary["cfd_s"], "coupled_run_dem_s": summary["dem_s"],
               "coupled_run_coupling_s": summary["coupling_s"],
               "loadavg_1m": os.getloadavg()[0]}
    print(f"in the coupled loop (450 cells): median {in_loop['median_ms']:.2f} ms per step, "
          f"{in_loop['iterations_per_step']:.2f} SIMPLE iterations", flush=True)
    rows = []
    for k in tiles:
        cells = k * k * cfg["domain"]["nx"] * cfg["domain"]["ny"]
        for method in ("auto", "direct", "amg"):
            reps = [replay(rec, cfg, k, method, STEPS[k]) for _ in range(REPEATS)]
            med = statistics.median(r["median_s"] for r in reps)
            row = {"tiles": k, "cells": cells, "pressure_solver": method,
                   "resolved": reps[0]["pressure_method"], "median_ms": 1e3 * med,
                   "us_per_cell": 1e6 * med / cells,
                   "repeats_ms": [1e3 * r["median_s"] for r in reps],
                   "iterations_per_step": reps[0]["iterations_per_step"],
                   "steps": reps[0]["steps"], "pressure_refreshes": reps[0]["pressure_refreshes"],
                   "loadavg_1m": os.getloadavg()[0]}
            rows.append(row)
            print(f"{cells:7d} cells {method:6s} ({row['resolved']}): {row['median_ms']:9.2f} ms "
                  f"per step, {row['us_per_cell']:.2f} us per cell, "
                  f"{row['iterations_per_step']:.2f} it/step, "
                  f"{row['pressure_refreshes']} matrix refreshes", flush=True)
    auto = [r for r in rows if r["pressure_solver"] == "auto"]
    base = auto[0]["us_per_cell"]
    spread = max(r["us_per_cell"] for r in auto) / min(r["us_per_cell"] for r in auto)
    checks = [{"check": "in-loop gas step at 450 cells <= 3 ms (median)",
               "value_ms": in_loop["median_ms"], "pass": in_loop["median_ms"] <= TARGET_MS_450},
              {"check": f"auto: max/min cost per cell over {auto[0]['cells']} .. "
                        f"{auto[-1]['cells']} cells <= {FLAT_FACTOR}",
               "value": spread, "base_us_per_cell": base,
               "pass": spread <= FLAT_FACTOR}]
    passed = all(c["pass"] for c in checks)
    for c in checks:
        value = c.get('value_ms', c.get('value'))
        print(("PASS " if c["pass"] else "FAIL ") + c["check"] + f": {value:.3g}")
    if a.quick:
        return 0 if passed else 1
    write_json("step_cost", {
        "case": "cases/bubbling_bed gas step (15 x 30 cells, dt 2e-4 s) and k x k tilings",
        "window_steps": list(WINDOW), "warmup_steps": WARMUP, "repeats": REPEATS,
        "in_loop": in_loop, "rows": rows, "checks": checks, "pass": passed,
        "loadavg_1m_at_start": load0,
        "note": "shared 2-core machine with other engineers' jobs: timings are loaded"})
    plot(rows, in_loop)
    return 0 if passed else 1


def plot(rows, in_loop):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for method, mk in (("auto", "o-"), ("direct", "s--"), ("amg", "^:")):
        sel = [r for r in rows if r["pressure_solver"] == method]
        ax.loglog([r["cells"] for r in sel], [r["us_per_cell"] for r in sel], mk,
                  label=f"pressure_solver = {method}")
    ax.loglog([450], [1e3 * in_loop["median_ms"] / 450], "k*", ms=10,
              label="in the coupled loop (450 cells)")
    ax.axhline(1e3 * TARGET_MS_450 / 450, color="r", lw=0.8, label="3 ms per step at 450 cells")
    ax.set_xlabel("gas cells")
    ax.set_ylabel("wall time per CFD step per cell [us]")
    ax.set_title("bubbling-bed gas step, tiled grids (loaded 2-core machine)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "step_cost.png", dpi=120)


if __name__ == "__main__":
    raise SystemExit(main())
