"""How fast a round-off difference grows in the settle benchmark bed (docs/scale-out.md).

usage: python validation/bench/settle_roundoff.py NX NY NZ STEPS [--every K]

Runs the settle benchmark (validation/bench/dem_settle.py) twice side by side, the second
with every initial x coordinate moved by one ulp (numpy.nextafter), and prints, every K
steps, the largest particle-position difference between the two (by particle id) in units
of the diameter d, and the relative difference of the kinetic energies. A decomposed run
whose sums are taken in another order differs from the serial run by such round-off at every
step, so this growth says what "equal to the serial run to round-off" can mean after N steps.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from dem_settle import D, settle_system


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("nx", "ny", "nz", "steps"):
        ap.add_argument(name, type=int)
    ap.add_argument("--every", type=int, default=1000)
    args = ap.parse_args(argv)
    a = settle_system(args.nx, args.ny, args.nz, threads=1)
    b = settle_system(args.nx, args.ny, args.nz, threads=1)
    b.state.x[:, 0] = np.nextafter(b.state.x[:, 0], np.inf)
    step = 0
    while step < args.steps:
        k = min(args.every, args.steps - step)
        a.advance(k)
        b.advance(k)
        step += k
        dx = np.abs(a.state.in_id_order("x") - b.state.in_id_order("x")).max() / D
        ka, kb = a.state.kinetic_energy(), b.state.kinetic_energy()
        print(json.dumps({"step": step, "max_dx_over_d": float(dx),
                          "ke_rel_diff": float(abs(ka - kb) / max(ka, 1e-300))}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
