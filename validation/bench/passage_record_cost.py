"""Cost of the passage record: the fine-powder bed's DEM with the record on and off.

    python validation/bench/passage_record_cost.py [--case cases/fcc_bed] [--steps 3000]

The settled bed of the case (its ``initial_bed.npz``), the case's contact chain with the
near-contact law on, gas forces off, one thread (so CPU time measures the work even on a
shared machine). Each variant (record off, record on) runs ``--steps`` steps three times,
alternating; prints JSON with the medians of wall and CPU time per particle-step and their
ratio (target: record on at most 1.10 x record off). Numba compilation is excluded (a
warm-up call first).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cfddem.bed import build
from cfddem.bed.schema import SCHEMA
from cfddem.config.typed import typed
from cfddem.dem import ContactModel, DEMSystem, ParticleState, Walls
from cfddem.scenes import load_case


def system(cfg, ph, bed, record: bool) -> DEMSystem:
    model = build.contact_model(typed(cfg, SCHEMA), ph)
    near = dataclasses.replace(model.near, record=record,
                               bond_gap=model.near.bond_gap if record else 0.0)
    model = ContactModel(model.materials, cfg["particles"]["restitution"],
                         cfg["particles"]["friction"], near_contact=near)
    dom = cfg["domain"]
    lo, hi = np.zeros(3), np.array([dom["width"], build.depth(typed(cfg, SCHEMA)), dom["height"]])
    st = ParticleState.spheres(bed["x"], bed["radius"], ph.rho_p)
    return DEMSystem(st, model, Walls.box(lo, hi), lo, hi, gravity=build.gravity_dem(),
                     v_char=cfg["contact"]["impact_velocity"], mode="slab",
                     max_overlap=cfg["contact"]["max_overlap"], threads=1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", type=Path, default=Path(__file__).parents[2] / "cases" / "fcc_bed")
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args(argv)
    case_dir, _, _, cfg = load_case(args.case, [])
    ph = build.physics(typed(cfg, SCHEMA))
    bed = np.load(case_dir / cfg["bed"]["settled_file"])
    times = {False: [], True: []}
    for rep in range(4):
        for record in (False, True):
            dem = system(cfg, ph, bed, record)
            dem.advance(10)
            w0, c0 = time.perf_counter(), time.process_time()
            dem.advance(args.steps)
            if rep:  # the first round compiles and warms caches
                times[record].append((time.perf_counter() - w0, time.process_time() - c0))
    n = bed["x"].shape[0] * args.steps
    med = {r: (statistics.median(w for w, _ in t) / n, statistics.median(c for _, c in t) / n)
           for r, t in times.items()}
    out = {"case": str(args.case), "particles": int(bed["x"].shape[0]), "steps": args.steps,
           "off_wall_s_per_particle_step": med[False][0],
           "on_wall_s_per_particle_step": med[True][0],
           "off_cpu_s_per_particle_step": med[False][1],
           "on_cpu_s_per_particle_step": med[True][1],
           "ratio_cpu": med[True][1] / med[False][1], "ratio_wall": med[True][0] / med[False][0],
           "target_ratio": 1.10}
    out["pass"] = out["ratio_cpu"] <= out["target_ratio"]
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
