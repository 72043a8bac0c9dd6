"""e_DEM vs e_exact for the isolated pair over St = 1..1000 (four cases), default time step.

usage: python validation/dem/pair_restitution.py [--out DIR] [--st 1 3 10 ...] [--scheme path]
       [--cases ...] [--jobs N] [--sweep-dir DIR] [--scheduler ADDRESS]

Cases: FCC 50 um, h_min = R/10, K1 law (paper Case 1); glass beads 50 um, h_min = R/1000,
K2 slip law (Case 2); smooth glass beads, h_min = Z0, slip law with K2 = 1.5 and van der Waals
(Case 3); FCC sphere against a plane wall (Case 1 law). e_exact is the exact integration of the
same law (cfddem.physics.pair_theory via cfddem.pair.scene), e_DEM the DEM run of the same
scene (cfddem.pair.dem_run) at the automatic time step. Pass: |e_DEM - e_exact| <= 0.005 for
every point. Writes pair_restitution.json and pair_restitution.png into --out
(default validation/dem/, the committed reference results).

The rows are one sweep (cfddem.sweep) of the pair scene ``pair_restitution.toml`` (DEM on)
over particles.material, particles.wall, near_contact.h_min and collision.st: ``--jobs N`` dask
workers (a LocalCluster), or ``--scheduler ADDRESS`` for a running cluster. Each row runs in
``--sweep-dir/<hash>/`` (default ``validation/dem/out/pair_restitution.sweep``, not committed);
a re-run skips the rows already done there. The St = 1 rows of the van der Waals cases are the
long ones: the pair creeps in for about 1.5-2.4 s of simulated time, 1e8-3e8 steps at the
automatic dt. ``run_s`` is a row's wall time in its worker (exact e, DEM run, pair.json).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import cfddem
from cfddem.physics.constants import Z0
from cfddem.sweeps.table import read_result

TOLERANCE = 0.005
CASES = {
    "case1_fcc": {"particles": {"material": "fcc"}},
    "case2_gb": {"particles": {"material": "gb"}},
    "case3_gb_vdw": {"particles": {"material": "gb"}, "near_contact": {"h_min": Z0}},
    "wall_fcc": {"particles": {"material": "fcc", "wall": True}},
}


HERE = Path(__file__).parent
BASE_CASE = HERE / "pair_restitution.toml"


def point_of(name: str, st: float, scheme: str) -> dict:
    """The sweep point of one table row: the case's keys, its Stokes number and the scheme."""
    table = CASES[name]
    point = {k: v for sec, keys in table.items() for k, v in
             ((f"{sec}.{k}", v) for k, v in keys.items())}
    point["collision.st"] = st
    point["near_contact.scheme"] = scheme
    return point


def row_of(name: str, st: float, result: dict) -> dict:
    """A table row (the same fields as the former process-pool script) from a point record."""
    if result["status"] != "done":
        return {"case": name, "st": st, "error": None, "pass": False,
                "failed": result["error"], "run_s": result["wall_s"]}
    summary = result["summary"]
    dem = dict(summary["dem"])
    err = dem.pop("e_error")
    row = {"case": name, "st": st, "e_exact": summary["exact"]["e"], **dem, "error": err,
           "run_s": result["wall_s"]}
    row["pass"] = bool(abs(row["error"]) <= TOLERANCE)
    return row


def write_outputs(out: Path, rows: list, scheme: str, n_rows: int) -> None:
    """pair_restitution.json and pair_restitution.png for the rows finished so far."""
    (out / "pair_restitution.json").write_text(json.dumps(
        {"tolerance": TOLERANCE, "scheme": scheme, "rows_planned": n_rows, "rows": rows,
         "pass": len(rows) == n_rows and all(r["pass"] for r in rows)}, indent=1))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in CASES:
        rr = [r for r in rows if r["case"] == name and "e_dem" in r]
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
    ap.add_argument("--out", default=str(HERE))
    ap.add_argument("--st", type=float, nargs="+", default=[1, 3, 10, 30, 100, 300, 1000])
    ap.add_argument("--scheme", default="path")
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--jobs", type=int, default=None,
                    help="dask workers of the LocalCluster (default: one per core)")
    ap.add_argument("--scheduler", default=None, help="address of a running dask scheduler")
    ap.add_argument("--sweep-dir", default=None,
                    help="folder of the sweep's points (default OUT/pair_restitution.sweep)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sweep_dir = Path(args.sweep_dir) if args.sweep_dir else HERE / "out" / "pair_restitution.sweep"
    sweep_dir.mkdir(parents=True, exist_ok=True)
    (sweep_dir / ".gitignore").write_text("*\n")  # run folders are not committed
    # lowest St first: the long rows start at once and run side by side
    todo = sorted(((name, st) for name in args.cases for st in args.st), key=lambda j: j[1])
    df = cfddem.sweep(BASE_CASE, points=[point_of(n, st, args.scheme) for n, st in todo],
                      out=sweep_dir, workers=args.jobs, scheduler=args.scheduler)
    rows = [row_of(n, st, read_result(sweep_dir / p))
            for (n, st), p in zip(todo, df["point"])]
    rows.sort(key=lambda r: (list(CASES).index(r["case"]), r["st"]))
    for r in rows:
        print(json.dumps(r), flush=True)
    write_outputs(out, rows, args.scheme, len(todo))
    print(json.dumps({"pass": all(r["pass"] for r in rows), "n": len(rows)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
