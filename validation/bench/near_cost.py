"""Where the near-contact cost goes: the settle bed dry and with near contact (h0 = R,
h_min = R/10, issue 11), per particle.

    python validation/bench/near_cost.py [--size 10] [--steps 4000] [--repeats 30]

One thread. For each variant (``dry``; near contact with law ``none`` (the larger range
only), ``k1`` with the ``exponential`` scheme (one g evaluation per pair), ``k1`` with the
``path`` scheme (the default: three g evaluations, Newton when the Simpson bound fails)) the
bed of SIZE^3 particles is advanced STEPS steps; then the force kernel alone (pair_forces)
is timed on that frozen state, 50 calls per repeat, the fastest repeat kept (the least
disturbed on a shared machine: CPU time), and the list slots, pairs within the near range
and pairs in solid contact are counted. The whole run's CPU per particle-step is printed
too (with compilation excluded, but noisier). One JSON line per variant, then the ratios to
dry.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from cfddem.dem import (  # noqa: I001
    ContactModel, DEMSystem, NearContact, SolidMaterial, Walls)
from cfddem.dem.kernels import pair_forces
import dem_settle

VARIANTS = ("dry", "none-path", "k1-exponential", "k1-path")
H_MIN = 0.05 * dem_settle.D  # R/10, as dem_settle.py --near-contact


def system(n: int, variant: str) -> DEMSystem:
    state, hi = dem_settle.settle_state(n, n, n)
    nc = None
    if variant != "dry":
        law, scheme = variant.split("-")
        nc = NearContact(law=law, mu=1.8e-5, h_min=H_MIN, l0=0.0, scheme=scheme)
    model = ContactModel([SolidMaterial(1.0e7, 0.3)], restitution=0.9, friction=0.3,
                         near_contact=nc)
    lo = np.zeros(3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the benchmark's dt is above the automatic one
        return DEMSystem(state, model, Walls.box(lo, hi), lo, hi, dt=dem_settle.DT,
                         v_char=0.1, skin=0.2 * dem_settle.D, threads=1)


def measure(n: int, steps: int, repeats: int, variant: str) -> dict:
    system(2, variant).advance(5)  # compile (or load the cache): excluded
    dem = system(n, variant)
    c0 = time.process_time()
    dem.advance(steps)
    run_cpu = time.process_time() - c0
    st, nl = dem.state, dem.passage_list
    b = dem._blocks()

    def forces():
        pair_forces(b.particles, b.nbrs, b.near, b.contact, dem.dt, dem.time, b.fail,
                    b.passages)

    forces()
    best = np.inf
    for _ in range(repeats):
        c = time.process_time()
        for _ in range(50):
            forces()
        best = min(best, (time.process_time() - c) / 50)
    owner = np.repeat(np.arange(st.n), np.diff(nl.start))
    j = nl.nbr[:nl.n_slots]
    h = np.linalg.norm(st.x[owner] - st.x[j], axis=1) - (st.radius[owner] + st.radius[j])
    h_touch = 0.0 if variant == "dry" else H_MIN
    return {"variant": variant, "n": st.n, "steps": steps,
            "run_ns_per_particle_step_cpu": 1e9 * run_cpu / (st.n * steps),
            "force_kernel_ns_per_particle": 1e9 * best / st.n,
            "contact_list_slots": int(dem.nlist.n_slots), "list_slots": int(nl.n_slots),
            "pairs_in_near_range": int((h < 0.5 * dem_settle.D).sum()) if variant != "dry"
            else None, "pairs_in_contact": int((h < h_touch).sum()),
            "final_ke": st.kinetic_energy()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, default=10, help="particles per lattice edge")
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=30)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    rows = [measure(args.size, args.steps, args.repeats, v) for v in VARIANTS]
    for r in rows:
        print(json.dumps(r))
    dry = rows[0]
    print(json.dumps({f"{r['variant']}_over_dry": {
        "run": r["run_ns_per_particle_step_cpu"] / dry["run_ns_per_particle_step_cpu"],
        "force_kernel": r["force_kernel_ns_per_particle"] / dry["force_kernel_ns_per_particle"]}
        for r in rows[1:]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
