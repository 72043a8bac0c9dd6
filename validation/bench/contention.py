"""The DEM beside other CPU-bound work: settle benchmark at 1, 2 and automatic threads, alone
and beside busy loops (``python3 -c "while True: pass"``), run one after the other.

    python validation/bench/contention.py [--size 20 20 20] [--steps 5000] [--busy 0 1 2]

Prints JSON: per number of busy loops, the wall time of each thread setting (median of
``--repeats``) and whether two threads or the automatic choice were ever slower than one
thread (the automatic choice, the default, should never be much slower than the better fixed
setting: it measures both and keeps the faster, cfddem.dem.threads).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

SETTLE = Path(__file__).with_name("dem_settle.py")


def settle(size, steps, threads) -> float:
    cmd = [sys.executable, str(SETTLE), *map(str, size), str(steps)]
    cmd += ["--threads", str(threads or 0)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])["wall_s"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, nargs=3, default=[20, 20, 20])
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--busy", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    results = {}
    for busy in args.busy:
        loops = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                 for _ in range(busy)]
        try:
            row = {}
            for name, threads in (("1", 1), ("2", 2), ("auto", None)):
                row[name] = statistics.median(settle(args.size, args.steps, threads)
                                              for _ in range(args.repeats))
            row["two_slower_than_one"] = row["2"] > row["1"]
            row["auto_over_best_fixed"] = row["auto"] / min(row["1"], row["2"])
            results[f"busy_{busy}"] = row
        finally:
            for p in loops:
                p.kill()
    print(json.dumps({"size": args.size, "steps": args.steps, "wall_s": results}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
