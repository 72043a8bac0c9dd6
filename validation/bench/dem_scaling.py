"""Cost per particle-step of the settle benchmark from 2,000 to 100,000 particles.

usage: python validation/bench/dem_scaling.py [--threads N] [--warm 1500] [--steps 1000]

Columns of NZ = 20 layers (N = NX x NY x 20 with NX = NY = 10, 20, 40, 71), so that every size
has the same per-column dynamics; after ``--warm`` steps (the lattice starts to collapse) the
next ``--steps`` are timed (wall and process CPU time, compilation excluded). Pass: the CPU
cost per particle-step at every size is within 25% of its value at 8,000 particles. Prints one
JSON line per size and a summary line; writes validation/bench/out/dem_scaling.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numba

sys.path.insert(0, str(Path(__file__).resolve().parent))

from dem_settle import settle_system

SIZES = (10, 20, 40, 71)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--warm", type=int, default=1500)
    ap.add_argument("--steps", type=int, default=1000)
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    settle_system(2, 2, 2).advance(5)  # compile or load the cache: excluded
    rows = []
    for nx in SIZES:
        dem = settle_system(nx, nx, 20, threads=args.threads)
        dem.advance(args.warm)
        t0, c0 = time.perf_counter(), time.process_time()
        dem.advance(args.steps)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        n = dem.state.n
        row = {"n": n, "steps": args.steps, "threads": args.threads, "wall_s": wall,
               "cpu_s": cpu, "wall_ns_per_particle_step": 1e9 * wall / (n * args.steps),
               "cpu_ns_per_particle_step": 1e9 * cpu / (n * args.steps)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    ref = next(r for r in rows if r["n"] == 8000)["cpu_ns_per_particle_step"]
    ok = all(abs(r["cpu_ns_per_particle_step"] / ref - 1) <= 0.25 for r in rows)
    out = Path(__file__).parent / "out"
    out.mkdir(exist_ok=True)
    (out / "dem_scaling.json").write_text(json.dumps({"rows": rows, "pass": ok}, indent=1))
    print(json.dumps({"pass": ok, "ref_cpu_ns_at_8000": ref}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
