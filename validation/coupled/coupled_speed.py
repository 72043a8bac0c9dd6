"""Coupled speed against particle count: simulated seconds per wall hour and coupled
particle-steps per second, with the DEM / CFD / coupling split, on one and two threads.

usage: python validation/coupled/coupled_speed.py [--counts N ...] [--threads T ...]
       [--end-time S] [--repeats R] [--sweep-dir DIR] [--json FILE]

The beds (one cfddem.sweep of ``cases/bubbling_bed`` per thread count, ``--jobs 1``: the
measure is each run's wall time, which two runs side by side would distort): the bubbling
bed's particles, walls, drag and time steps (d = 1 mm glass, E = 2e6 Pa, pseudo-3D between
front and back walls two diameters apart, 3 mm gas cells, dt_cfd = 2e-4 s with its 44 DEM
sub-steps, 6 m/s central jet over 0.9 m/s), scaled to N particles by growing width and height
by sqrt(N / 2500) (whole 3 mm cells, nx odd for the jet cell): the depth, the particles per
cell column and the cell size stay those of the case, so the cost per particle and per cell
is compared at the same physics. The beds start as the insertion lattice at rest
(``bed.method = "place"``, fill 0.45, no settling run: a settled 50,000-particle bed would
cost more than the chart) under the full inlet velocity (``inlet.ramp_time`` 1 ms), and run
``--end-time`` (0.01 s: 50 CFD steps, 48 of them timed, 2,112 DEM steps); the lattice falls onto the
distributor meanwhile. One reference point runs the shipped settled 2,500-particle bed over
the same time, to show what the lattice start does to the cost.

Timed: the simulation's step timers (cfddem.simulation), which leave out the first two CFD
steps (numba compilation and first-touch) and the output writers. Figures per point:
``sim_seconds_per_wall_hour`` = 3600 (timed simulated time) / (DEM + CFD + coupling wall);
``particle_steps_per_s`` = N x DEM steps timed / (DEM + CFD + coupling wall) (the coupled
rate: every part of the step charged to the particle steps); ``dem_particle_steps_per_s`` =
N x DEM steps timed / DEM wall; ms per CFD step of each part. The machine is shared: every
point records ``os.getloadavg()`` at its start and end (sweep result.json), and the JSON
keeps them beside the timings. Runs of 0.3-10 s on a shared machine scatter (up to 5x at 2,500
particles between two quiet runs of the same code, session 8), so every point is run
``--repeats`` times (default 3: all sets once, then again) and the JSON rows and the chart give
the median of each figure, with every repeat's value beside it (``samples``).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, str(Path(__file__).parents[2]))

import cfddem
from cfddem.sweeps.table import read_result

HERE = Path(__file__).parent

CASE = HERE.parents[1] / "cases" / "bubbling_bed"
BASE_N, BASE_NX, BASE_NY, CELL = 2500, 15, 30, 0.003
COUNTS = [2500, 5000, 10000, 20000, 50000]
COMMON = ["run.progress=false", "output.vtk=false", "output.snapshot=false",
          "inlet.ramp_time=0.001", "output.monitors_every={steps = 50}"]
WARMUP_STEPS = 2  # cfddem.simulation.Simulation.warmup_steps


def bed_point(n: int) -> dict:
    """Case values of the scaled bed with ``n`` particles (module docstring)."""
    s = math.sqrt(n / BASE_N)
    nx = round(BASE_NX * s)
    nx += 1 - nx % 2  # odd: one cell on the axis carries the jet
    ny = round(BASE_NY * s)
    return {"particles.count": n, "domain.nx": nx, "domain.ny": ny,
            "domain.width": round(nx * CELL, 9), "domain.height": round(ny * CELL, 9),
            "bed.method": "place"}


def figures(rec: dict) -> dict:
    """The speed figures of one finished point (module docstring)."""
    s = rec["summary"]
    timed = s["dem_s"] + s["cfd_s"] + s["coupling_s"]
    steps = s["steps"] - WARMUP_STEPS
    dem_steps = steps * s["dem_substeps"]
    n = s["n_particles"]
    return {"n_particles": n, "cells": None, "threads": rec["threads"],
            "simulated_s": s["time"], "cfd_steps_timed": steps, "dem_steps_timed": dem_steps,
            "sim_seconds_per_wall_hour": s["sim_seconds_per_wall_hour"],
            "particle_steps_per_s": n * dem_steps / timed,
            "dem_particle_steps_per_s": n * dem_steps / s["dem_s"],
            "ms_per_cfd_step": {"dem": 1e3 * s["dem_s"] / steps, "cfd": 1e3 * s["cfd_s"] / steps,
                                "coupling": 1e3 * s["coupling_s"] / steps},
            "share": {"dem": s["dem_s"] / timed, "cfd": s["cfd_s"] / timed,
                      "coupling": s["coupling_s"] / timed},
            "timed_s": timed, "warmup_s": s["warmup_s"], "output_s": s["output_s"],
            "run_wall_s": rec["wall_s"], "gas_iterations_per_step":
            s["gas_iterations_per_step"], "final_bed_height": s["final_bed_height"],
            "load_start": rec.get("load_start"), "load_end": rec.get("load_end"),
            "started": rec.get("started"), "ended": rec.get("ended")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="+", default=COUNTS)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--end-time", type=float, default=0.01)
    ap.add_argument("--repeats", type=int, default=3, help="runs per point (medians)")
    ap.add_argument("--sweep-dir", default=str(HERE / "out" / "coupled_speed"))
    ap.add_argument("--json", default=None, help="write here (default: coupled_speed.json "
                    "and .png when the default counts and threads ran)")
    args = ap.parse_args(argv)
    base = Path(args.sweep_dir)
    base.mkdir(parents=True, exist_ok=True)
    (base / ".gitignore").write_text("*\n")
    over = [*COMMON, f"run.end_time={args.end_time}"]
    runs = []
    for rep, th in ((rep, th) for rep in range(args.repeats) for th in args.threads):
        sets = [("lattice", [bed_point(n) for n in args.counts]),
                ("settled", [{"particles.count": BASE_N}])]  # the shipped bed (same keys)
        for kind, points in sets:
            out = base / f"{kind}_threads{th}" / f"repeat{rep}"
            df = cfddem.sweep(CASE, points=points, out=out, overrides=over, workers=1,
                              threads=th, progress=False)
            for values, point in zip(points, df["point"]):
                rec = read_result(out / point)
                if rec["status"] != "done":
                    runs.append({"kind": kind, "threads": th, "values": values,
                                 "failed": rec["error"]})
                    print(kind, th, values, "FAILED", rec["error"], flush=True)
                    continue
                cfg = json.loads((out / point / "config.resolved.json").read_text())
                f = figures(rec)
                f.update({"kind": kind, "cells": cfg["domain"]["nx"] * cfg["domain"]["ny"],
                          "grid": [cfg["domain"]["nx"], cfg["domain"]["ny"]],
                          "width_m": cfg["domain"]["width"],
                          "height_m": cfg["domain"]["height"], "point": point,
                          "repeat": rep})
                runs.append(f)
                print(kind, th, f"repeat {rep}", f["n_particles"],
                      f"{f['sim_seconds_per_wall_hour']:.3g} s/h",
                      f"{f['particle_steps_per_s']:.3g} p-steps/s",
                      {k: round(v, 3) for k, v in f["share"].items()}, "load",
                      f["load_start"], f["load_end"], flush=True)
    rows = medians(runs)
    full = args.counts == COUNTS and sorted(args.threads) == [1, 2] and args.repeats >= 3
    target = Path(args.json) if args.json else (HERE / "coupled_speed.json" if full else None)
    res = {"command": "python validation/coupled/coupled_speed.py"
                      + ("" if full else f" --counts {' '.join(map(str, args.counts))}"
                         f" --threads {' '.join(map(str, args.threads))}")
                      + (f" --end-time {args.end_time:g}" if args.end_time != 0.01 else "")
                      + (f" --repeats {args.repeats}" if args.repeats != 3 else ""),
           "end_time": args.end_time, "repeats": args.repeats, "overrides": over,
           "rows": rows}
    if target is not None:
        target.write_text(json.dumps(res, indent=1) + "\n")
        plot(rows, target.with_suffix(".png"))
    return 0 if all("failed" not in r for r in rows) else 1


MEDIAN_KEYS = ("sim_seconds_per_wall_hour", "particle_steps_per_s", "dem_particle_steps_per_s",
               "timed_s")


def medians(runs: list) -> list:
    """One row per (kind, threads, particles): the median of each speed figure and of each
    part's ms per CFD step and share over the repeats, every repeat's value in ``samples``,
    and the loads of all repeats; failed runs kept as they are."""
    rows = [r for r in runs if "failed" in r]
    groups = {}
    for r in (r for r in runs if "failed" not in r):
        groups.setdefault((r["kind"], r["threads"], r["n_particles"]), []).append(r)
    for group in groups.values():
        row = dict(group[0])
        for k in ("repeat", "point", "load_start", "load_end", "started", "ended"):
            row.pop(k)  # one repeat's: all repeats' are in "points" and "loads"
        for k in MEDIAN_KEYS:
            row[k] = statistics.median(r[k] for r in group)
        for k in ("ms_per_cfd_step", "share"):
            row[k] = {p: statistics.median(r[k][p] for r in group) for p in group[0][k]}
        row["samples"] = {k: [r[k] for r in group] for k in MEDIAN_KEYS}
        row["loads"] = [[r["load_start"], r["load_end"]] for r in group]
        row["points"] = [r["point"] for r in group]
        rows.append(row)
    return rows


def plot(rows: list, figure: Path) -> None:
    ok = [r for r in rows if "failed" not in r]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    marks = {1: "o-", 2: "s--"}
    for th in sorted({r["threads"] for r in ok}):
        lat = sorted((r for r in ok if r["threads"] == th and r["kind"] == "lattice"),
                     key=lambda r: r["n_particles"])
        st = [r for r in ok if r["threads"] == th and r["kind"] == "settled"]
        n = [r["n_particles"] for r in lat]
        axes[0].loglog(n, [r["sim_seconds_per_wall_hour"] for r in lat], marks.get(th, "^-"),
                       label=f"{th} thread(s), lattice start")
        axes[1].loglog(n, [r["particle_steps_per_s"] for r in lat], marks.get(th, "^-"),
                       label=f"{th} thread(s): coupled")
        axes[1].loglog(n, [r["dem_particle_steps_per_s"] for r in lat], marks.get(th, "^-"),
                       alpha=0.4, label=f"{th} thread(s): DEM alone")
        for r in st:
            axes[0].plot(r["n_particles"], r["sim_seconds_per_wall_hour"], "*", ms=10,
                         label=f"{th} thread(s), settled bed")
            axes[1].plot(r["n_particles"], r["particle_steps_per_s"], "*", ms=10)
        for part, c in (("dem", "C0"), ("cfd", "C1"), ("coupling", "C2")):
            axes[2].loglog(n, [r["ms_per_cfd_step"][part] for r in lat], marks.get(th, "^-"),
                           color=c, label=f"{part}, {th} thread(s)")
    axes[0].set_ylabel("simulated s per wall hour")
    axes[1].set_ylabel("particle-steps per s")
    axes[2].set_ylabel("ms per CFD step (44 DEM sub-steps)")
    loads = [x[0] for r in ok for pair in r.get("loads", []) for x in pair if x]
    for ax in axes:
        ax.set_xlabel("particles")
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3, which="both")
    if loads:
        fig.suptitle(f"pseudo-3D bubbling beds, d = 1 mm, 3 mm cells; medians of "
                     f"{max(len(r['points']) for r in ok)} runs per point; 2-core machine, "
                     f"1-min load {min(loads):.1f}-{max(loads):.1f} during the runs", fontsize=9)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
