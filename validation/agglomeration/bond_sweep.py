"""Agglomerated fraction against Bond number and against St_e*: a sweep over the roughness.

    python validation/agglomeration/bond_sweep.py [--case cases/cohesive_bed] [--workers 2]

Runs ``cfddem.sweep`` over ``near_contact.h_min`` (the roughness-limited minimum gap) of the
case, each point for ``--end-time`` simulated seconds; the Bond number F_vdW(h_min)/(m g)
(eq. 17) and the isolated pair's St_e* (exact integration of the law each point runs with)
are computed from each point's resolved configuration. Writes
validation/agglomeration/bond_sweep/{bond_sweep.png, bond_sweep.json} (the run folders: in
validation/agglomeration/out/bond_sweep/, not committed).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import cfddem
from cfddem.agglomeration.theory import critical_stokes
from cfddem.bed import build
from cfddem.bed.schema import SCHEMA
from cfddem.config import resolve
from cfddem.config.typed import typed

HERE = Path(__file__).resolve().parent
H_MIN = [3e-9, 5e-9, 1e-8, 2e-8, 5e-8]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", type=Path, default=HERE.parents[1] / "cases" / "cohesive_bed")
    ap.add_argument("--end-time", type=float, default=0.05)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--out", type=Path, default=HERE / "bond_sweep")
    ap.add_argument("--runs", type=Path, default=HERE / "out" / "bond_sweep",
                    help="the sweep's run folders")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    table = cfddem.sweep(args.case, vary={"near_contact.h_min": H_MIN}, out=args.runs,
                         overrides=[f"run.end_time={args.end_time}", "output.vtk=false",
                                    "output.snapshot=false", "run.progress=false"],
                         workers=args.workers)
    rows = []
    for _, r in table.iterrows():
        point = Path(table.attrs["out"]) / r["point"]
        cfg = json.loads((point / "config.resolved.json").read_text())
        cfg = typed(resolve(cfg, SCHEMA), SCHEMA)  # keys added since the run get defaults
        ph = build.physics(cfg)
        bo = build.bond_number(ph.d, ph.rho_p, ph.hamaker, ph.h_min, cfg.near_contact.z0)
        rows.append({"h_min": ph.h_min, "bond": bo, "law": ph.near_law, "vdw": ph.vdw,
                     "st_e_theory": critical_stokes(build.pair_setting(cfg, ph))["st_e"],
                     "status": r["status"],
                     "fraction_agglomerated": r.get("fraction_agglomerated"),
                     "capture_fraction": r.get("capture_fraction"), "wall_s": r["wall_s"]})
    done = [r for r in rows if r["status"] == "done"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    a.plot([r["bond"] for r in done], [r["fraction_agglomerated"] for r in done], "o-")
    a.set_xscale("log")
    a.set_xlabel("Bond number F_vdW(h_min) / (m g)")
    b.plot([r["st_e_theory"] for r in done], [r["fraction_agglomerated"] for r in done], "o-")
    b.set_xlabel("St_e* of the isolated pair")
    for ax in (a, b):
        ax.set_ylabel(f"fraction agglomerated at t = {args.end_time:g} s")
    fig.savefig(args.out / "bond_sweep.png", dpi=120)
    (args.out / "bond_sweep.json").write_text(json.dumps(rows, indent=2, default=float) + "\n")
    print(json.dumps(rows, indent=2, default=float))
    return 0 if len(done) == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
