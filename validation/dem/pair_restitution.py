"""e_DEM vs e_exact for the isolated pair over St = 1..1000 (four cases), default time step.

usage: python validation/dem/pair_restitution.py [--out DIR] [--st 1 3 10 ...] [--scheme path]
       [--cases ...] [--jobs N]

Cases: FCC 50 um, h_min = R/10, K1 law (paper Case 1); glass beads 50 um, h_min = R/1000,
K2 slip law (Case 2); smooth glass beads, h_min = Z0, slip law with K2 = 1.5 and van der Waals
(Case 3); FCC sphere against a plane wall (Case 1 law). e_exact is the exact integration of the
same law (cfddem.physics.pair_theory via cfddem.pair.scene), e_DEM the DEM run of the same
scene (cfddem.dem.pair_run) at the automatic time step. Pass: |e_DEM - e_exact| <= 0.005 for
every point. Writes pair_restitution.json and pair_restitution.png into --out
(default validation/dem/out). ``--jobs N`` runs N rows at a time in separate processes
(the St = 1 rows of the van der Waals cases are the long ones: the pair creeps in for
about 1.5-2.4 s of simulated time, 1e8-3e8 steps at the automatic dt).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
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


def run_row(name: str, st: float, scheme: str) -> dict:
    """One table row: e_exact and the DEM run at the automatic time step."""
    cfg = config_for(CASES[name], st)
    e_exact = scene.evaluate(cfg)["exact"]["e"]
    t0 = time.perf_counter()
    dem = simulate_pair(scene.build(cfg), scheme)
    row = {"case": name, "st": st, "e_exact": e_exact, **dem,
           "error": dem["e_dem"] - e_exact, "run_s": time.perf_counter() - t0}
    row["pass"] = bool(abs(row["error"]) <= TOLERANCE)
    return row


def write_outputs(out: Path, rows: list, scheme: str, n_rows: int) -> None:
    """pair_restitution.json and pair_restitution.png for the rows finished so far."""
    (out / "pair_restitution.json").write_text(json.dumps(
        {"tolerance": TOLERANCE, "scheme": scheme, "rows_planned": n_rows, "rows": rows,
         "pass": len(rows) == n_rows and all(r["pass"] for r in rows)}, indent=1))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in CASES:
        rr = [r for r in rows if r["case"] == name]
        if not rr:
            continue
        st = [r["st"] for r in rr]
        ax.semilogx(st, [r["e_exact"] for r in rr], "-", label=f"{name} exact")
        ax.semilogx(st, [r["e_dem"] for r in rr], "o", label=f"{name} DEM")
        bx.semilogx(st, [abs(r["error"]) + 1e-8 for r in rr], "o-", label=name)
    bx.axhline(TOLERANCE, color="k", ls="--", label="tolerance")
    bx.set_yscale("log")
    ax.set_xlabel("St")
    ax.set_ylabel("e")
    bx.set_xlabel("St")
    bx.set_ylabel("|e_DEM - e_exact| (+1e-8)")
    ax.legend(fontsize=6)
    bx.legend(fontsize=6)
    fig.suptitle(f"isolated pair: DEM ({scheme} scheme, automatic dt) vs exact integration")
    fig.tight_layout()
    fig.savefig(out / "pair_restitution.png", dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).parent / "out"))
    ap.add_argument("--st", type=float, nargs="+", default=[1, 3, 10, 30, 100, 300, 1000])
    ap.add_argument("--scheme", default="path")
    ap.add_argument("--cases", nargs="+", default=list(CASES))
    ap.add_argument("--jobs", type=int, default=1, help="rows run at a time (processes)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    todo = [(name, st) for name in args.cases for st in args.st]
    rows = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        # lowest St first: the long rows start at once and run side by side
        futures = [pool.submit(run_row, *job, args.scheme)
                   for job in sorted(todo, key=lambda job: job[1])]
        for fut in as_completed(futures):  # outputs rewritten after every finished row
            rows.append(fut.result())
            print(json.dumps(rows[-1]), flush=True)
            rows.sort(key=lambda r: (list(CASES).index(r["case"]), r["st"]))
            write_outputs(out, rows, args.scheme, len(todo))
    print(json.dumps({"pass": all(r["pass"] for r in rows), "n": len(rows)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
