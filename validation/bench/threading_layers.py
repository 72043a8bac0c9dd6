"""Cost of launching one numba parallel region under each threading layer.

usage: python validation/bench/threading_layers.py [--n 8000] [--launches 5000]

The DEM launches two or three parallel regions per step (cfddem.dem.kernels), so at a few
thousand particles the launch cost is a visible part of the step. For each available layer
(OpenMP, TBB, workqueue; each in its own process, since a process can load only one) and for
1 and 2 threads, a kernel touching ``--n`` floats is launched ``--launches`` times from a
jitted loop, as run_steps does; the median over 5 repeats of the time per launch is printed
as one JSON line per layer. cfddem picks OpenMP first (cfddem/__init__.py).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

LAYERS = ("omp", "tbb", "workqueue")

PROBE = """
import json, statistics, sys, time
import numba
import numpy as np
from numba import njit, prange

@njit(parallel=True)
def touch(a):
    for i in prange(a.shape[0]):
        a[i] += 1.0

@njit
def launches(a, k):
    for _ in range(k):
        touch(a)

n, k = int(sys.argv[1]), int(sys.argv[2])
a = np.zeros(n)
row = {}
for threads in (1, 2):
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    launches(a, 10)
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        launches(a, k)
        times.append((time.perf_counter() - t0) / k)
    row[f"us_per_launch_{threads}_threads"] = 1e6 * statistics.median(times)
row["loaded"] = numba.threading_layer()
print(json.dumps(row))
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=8000)
    ap.add_argument("--launches", type=int, default=5000)
    args = ap.parse_args(argv)
    for layer in LAYERS:
        env = dict(os.environ, NUMBA_THREADING_LAYER=layer)
        run = subprocess.run([sys.executable, "-c", PROBE, str(args.n), str(args.launches)],
                             env=env, capture_output=True, text=True, check=False)
        if run.returncode != 0:
            print(json.dumps({"layer": layer, "available": False}))
            continue
        row = json.loads(run.stdout.strip().splitlines()[-1])
        print(json.dumps({"layer": layer, "available": True, "n": args.n, **row}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
