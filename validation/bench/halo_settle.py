"""Halo and migration of the settle benchmark bed under a domain decomposition (docs/scale-out.md).

usage: python validation/bench/halo_settle.py NX NY NZ STEPS [--every K] [--threads N]

Runs the settle benchmark (validation/bench/dem_settle.py, ../shared/docs/bench-settle.md) and,
at step 0 and every K steps, cuts the box into 2 and 4 slabs along x and into 2 x 2 blocks in
x, y (equal widths) and counts, per decomposition:

- ghosts: particles a rank must receive, those of other ranks whose centre lies within the
  halo width w of its sub-box (the sub-box grown by w along each cut axis, so faces, edges and
  corners). w = 2 r_max + reach + skin, the neighbour list's own cell width: reach = 0 dry and
  h0 = R with the near-contact model on (the skin as in the benchmark, 0.2 d);
- crossing contacts: touching pairs (overlap > 0) whose particles have different owners;
- migrants: particles whose owner changed since the previous sample (K steps earlier);
- bytes per step: ghosts x (72 + 48) B, forward x, v, omega (9 float64) and reverse force and
  torque (6 float64) of the ghosts (pairs across a cut computed once, LAMMPS' newton on); per
  migrant 112 B of particle record (x, v, omega, radius, mass, inertia, material, pid) plus
  its contacts' history (the neighbour list's history floats per slot + 2 int64 ids each).

Prints one JSON line per sample and a final one with the settled bed's figures (height, solid
fraction, ghosts per m^2 of cut for both widths) that docs/scale-out.md extrapolates.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numba
import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from dem_settle import D, settle_system

FWD_B, REV_B = 9 * 8, 6 * 8  # per ghost per step
PARTICLE_B = 14 * 8  # per migrant; per migrating contact: its history row + 2 pids (main)


def owners(x: np.ndarray, hi: np.ndarray, cuts: tuple[int, int]) -> np.ndarray:
    """Rank of each particle for px x py equal blocks in x, y (px slabs when py = 1)."""
    px, py = cuts
    ix = np.clip((x[:, 0] / hi[0] * px).astype(int), 0, px - 1)
    iy = np.clip((x[:, 1] / hi[1] * py).astype(int), 0, py - 1)
    return ix + px * iy


def ghosts(x: np.ndarray, own: np.ndarray, hi: np.ndarray, cuts, w: float) -> np.ndarray:
    """Ghosts each rank receives: other ranks' particles inside its sub-box grown by w."""
    px, py = cuts
    out = np.zeros(px * py, dtype=np.int64)
    for r in range(px * py):
        i, j = r % px, r // px
        x0, x1 = i * hi[0] / px - w, (i + 1) * hi[0] / px + w
        y0, y1 = (j * hi[1] / py - w, (j + 1) * hi[1] / py + w) if py > 1 else (-np.inf, np.inf)
        inside = (x[:, 0] >= x0) & (x[:, 0] < x1) & (x[:, 1] >= y0) & (x[:, 1] < y1)
        out[r] = int(np.count_nonzero(inside & (own != r)))
    return out


def contacts(x: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Touching pairs (i, j), i < j (overlap > 0)."""
    pairs = cKDTree(x).query_pairs(2.0 * radius.max(), output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    return pairs[d < radius[pairs[:, 0]] + radius[pairs[:, 1]]]


DECOMPOSITIONS = {"2 slabs": (2, 1), "4 slabs": (4, 1), "2x2 blocks": (2, 2)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("nx", "ny", "nz", "steps"):
        ap.add_argument(name, type=int)
    ap.add_argument("--every", type=int, default=1000, help="steps between samples")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    dem = settle_system(args.nx, args.ny, args.nz, threads=args.threads)
    hi, r_max, skin = dem.hi, float(dem.state.radius.max()), dem.skin
    contact_b = (dem.nlist.n_hist + 2) * 8  # the list's history floats per contact + 2 pids
    widths = {"dry": 2 * r_max + skin, "near_h0_R": 2 * r_max + r_max + skin}
    prev = None
    step = 0
    while True:
        x, radius = dem.state.in_id_order("x"), dem.state.in_id_order("radius")  # by pid
        pairs = contacts(x, radius)
        rec = {"step": step, "n": int(x.shape[0]), "rebuilds": int(dem.nlist.builds),
               "contacts": int(pairs.shape[0]), "bed_height_max_z": float(x[:, 2].max())}
        owner_now = {}
        for name, cuts in DECOMPOSITIONS.items():
            own = owners(x, hi, cuts)
            owner_now[name] = own
            d = {"owned_max": int(np.bincount(own).max())}
            for wname, w in widths.items():
                g = ghosts(x, own, hi, cuts, w)
                d[f"ghosts_{wname}"] = int(g.sum())
                d[f"ghosts_{wname}_max_rank"] = int(g.max())
                d[f"bytes_per_step_{wname}"] = int(g.sum() * (FWD_B + REV_B))
            d["crossing_contacts"] = int(np.count_nonzero(own[pairs[:, 0]] != own[pairs[:, 1]]))
            if prev is not None:
                moved = prev[name] != own
                d["migrants"] = int(np.count_nonzero(moved))
                mig_contacts = int(np.count_nonzero(moved[pairs[:, 0]] | moved[pairs[:, 1]]))
                d["migration_bytes"] = int(d["migrants"] * PARTICLE_B
                                           + mig_contacts * contact_b)
            rec[name] = d
        print(json.dumps(rec), flush=True)
        prev = owner_now
        if step >= args.steps:
            break
        k = min(args.every, args.steps - step)
        dem.advance(k)
        step += k
    # the settled bed: height from the solid volume, ghosts per unit cut area
    vol = float(np.sum(4.0 / 3.0 * np.pi * radius ** 3))
    z_top = float(np.quantile(x[:, 2] + radius, 0.99))
    phi = vol / (hi[0] * hi[1] * z_top)
    area = hi[1] * z_top  # one x-cut through the settled bed
    final = {"settled": True, "n": int(x.shape[0]), "d": D, "box": hi.tolist(),
             "bed_top_q99": z_top, "solid_fraction": phi, "cut_area_m2": area,
             "contacts_per_particle": 2.0 * pairs.shape[0] / x.shape[0],
             "halo_width_m": widths, "steps": step, "dt": dem.dt,
             "history_floats_per_contact": int(dem.nlist.n_hist),
             "rebuilds": int(dem.nlist.builds)}
    own = owners(x, hi, (2, 1))
    for wname, w in widths.items():
        g = ghosts(x, own, hi, (2, 1), w)
        final[f"ghosts_per_m2_of_cut_{wname}"] = float(g.sum() / (2 * area))  # both sides
    print(json.dumps(final), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
