"""e_DEM vs e_exact for the isolated pair over St = 1..1000 (four cases), default time step.

usage: python validation/dem/pair_restitution.py [--out DIR] [--st 1 3 10 ...] [--scheme path]

Cases: FCC 50 um, h_min = R/10, K1 law (paper Case 1); glass beads 50 um, h_min = R/1000,
K2 slip law (Case 2); smooth glass beads, h_min = Z0, slip law with K2 = 1.5 and van der Waals
(Case 3); FCC sphere against a plane wall (Case 1 law). e_exact is the exact integration of the
same law (cfddem.physics.pair_theory via cfddem.pair.scene), e_DEM the DEM run of the same
scene (cfddem.dem.pair_run) at the automatic time step. Pass: |e_DEM - e_exact| <= 0.005 for
every point. Writes pair_restitution.json and pair_restitution.png into --out
(default validation/dem/out).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cfddem.config.keys import resolve
from cfddem.dem.pair_run import simulate_pair
from cfddem.pair import scene
from cfddem.physics.constants import Z0

TOLERANCE = 0.005
CASES = {
    "case1_fcc": {"particle": {"material": "fcc"}},
    "case2_gb": {"particle": {"material": "gb"}},
    "case3_gb_vdw": {"particle": {"material": "gb"}, "collision": {"hmin": Z0}},
    "wall_fcc": {"particle": {"material": "fcc", "wall": True}},
}


def config_for(table: dict, st: float) -> dict:
    """The scene configuration with v0 set so that the Stokes number is ``st``."""
    base = {"case": {"scene": "pair"}, **{k: dict(v) for k, v in table.items()}}
    model = scene.build(resolve(base, scene.SCHEMA))["model"]
    base.setdefault("collision", {})["v0"] = st * model.stokes_scale / model.m_eff
    return resolve(base, scene.SCHEMA)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).parent / "out"))
    ap.add_argument("--st", type=float, nargs="+", default=[1, 3, 10, 30, 100, 300, 1000])
    ap.add_argument("--scheme", default="path")
    ap.add_argument("--cases", nargs="+", default=list(CASES))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in args.cases:
        for st in args.st:
            cfg = config_for(CASES[name], st)
            e_exact = scene.evaluate(cfg)["exact"]["e"]
            t0 = time.perf_counter()
            dem = simulate_pair(scene.build(cfg), args.scheme)
            row = {"case": name, "st": st, "e_exact": e_exact, **dem,
                   "error": dem["e_dem"] - e_exact, "run_s": time.perf_counter() - t0}
            row["pass"] = bool(abs(row["error"]) <= TOLERANCE)
            rows.append(row)
            print(json.dumps(row), flush=True)
            (out / "pair_restitution.json").write_text(json.dumps(
                {"tolerance": TOLERANCE, "scheme": args.scheme, "rows": rows,
                 "pass": all(r["pass"] for r in rows)}, indent=1))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in args.cases:
        rr = [r for r in rows if r["case"] == name]
        st = [r["st"] for r in rr]
        ax.semilogx(st, [r["e_exact"] for r in rr], "-", label=f"{name} exact")
        ax.semilogx(st, [r["e_dem"] for r in rr], "o", label=f"{name} DEM")
        bx.semilogx(st, [abs(r["error"]) + 1e-8 for r in rr], "o-", label=name)
    bx.axhline(TOLERANCE, color="k", ls="--", label="tolerance")
    bx.set_yscale("log")
    ax.set_xlabel("St")
    ax.set_ylabel("e")
    bx.set_xlabel("St")
    bx.set_ylabel("|e_DEM - e_exact|")
    ax.legend(fontsize=6)
    bx.legend(fontsize=6)
    fig.suptitle(f"isolated pair: DEM ({args.scheme} scheme, automatic dt) vs exact integration")
    fig.tight_layout()
    fig.savefig(out / "pair_restitution.png", dpi=120)
    print(json.dumps({"pass": all(r["pass"] for r in rows), "n": len(rows)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
