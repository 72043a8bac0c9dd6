"""Cost per step of the isolated-pair DEM run (two particles, or a particle and a wall).

usage: python validation/bench/pair_step.py [--st 100 1000] [--repeats 3]

For each pair case of tests/pair/test_pair_dem.py (Case 1 fcc, Case 2 gb, Case 3 gb with van
der Waals, a fcc sphere on a wall) and each Stokes number, runs
:func:`cfddem.pair.dem_run.simulate_pair` (path scheme, automatic dt; compilation excluded by
a warm-up run) and prints one JSON line: steps, process CPU time per step [us] (median of
``--repeats``), wall time per step [us], and e_DEM as ``repr`` so that two versions of the
code can be compared digit by digit.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cfddem.config.keys import resolve
from cfddem.pair import scene
from cfddem.pair.dem_run import simulate_pair
from cfddem.physics.constants import Z0

CASES = {
    "case1_fcc": {"particles": {"material": "fcc"}},
    "case2_gb": {"particles": {"material": "gb"}},
    "case3_gb_vdw": {"particles": {"material": "gb"}, "near_contact": {"h_min": Z0}},
    "wall_fcc": {"particles": {"material": "fcc", "wall": True}},
}


def config_for(table: dict, st: float) -> dict:
    """The pair configuration of ``table`` with v0 set for Stokes number ``st``."""
    base = {"case": {"scene": "pair"}, **{k: dict(v) for k, v in table.items()}}
    model = scene.build(resolve(base, scene.SCHEMA)).model
    base.setdefault("collision", {})["v0"] = st * model.stokes_scale / model.m_eff
    return resolve(base, scene.SCHEMA)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--st", type=float, nargs="+", default=[100.0, 1000.0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    simulate_pair(scene.build(config_for(CASES["case1_fcc"], 100.0)))  # compile: excluded
    for name, table in CASES.items():
        for st in args.st:
            built = scene.build(config_for(table, st))
            cpu, wall = [], []
            for _ in range(args.repeats):
                c0, t0 = time.process_time(), time.perf_counter()
                res = simulate_pair(built)
                cpu.append(time.process_time() - c0)
                wall.append(time.perf_counter() - t0)
            steps = res["steps"]
            print(json.dumps({
                "case": name, "st": st, "steps": steps, "outcome": res["outcome"],
                "cpu_us_per_step": 1e6 * statistics.median(cpu) / steps,
                "wall_us_per_step": 1e6 * statistics.median(wall) / steps,
                "e_dem": repr(res["e_dem"])}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
