"""Speed against accuracy of the minimum-fluidization run: u_mf and plateau errors against the
gas grid and the DEM steps per CFD step, against wall time.

usage: python validation/coupled/speed_accuracy.py [--jobs N] [--sweep-dir DIR] [--set KEY=VALUE]
       [--only LABEL ...] [--json FILE]

The settings below are one sweep (cfddem.sweep) of ``cases/min_fluidization``; each point runs
in ``--sweep-dir/<hash>/`` (default ``validation/coupled/out/speed_accuracy.sweep``, not
committed) and is analysed there by validation/coupled/min_fluidization.py's ``analyse``. A
re-run skips the points already done. ``--jobs`` defaults to 1: the study's measure is the
wall time of each run, which two runs side by side on a 2-core machine would distort.
``--set`` applies to every point (e.g. a shortened inlet profile to check the chain quickly;
such runs write their JSON to ``--json`` only, never over speed_accuracy.json). Writes
speed_accuracy.json and speed_accuracy.png (each a few minutes per setting).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parents[1]))

import cfddem  # noqa: E402
from cfddem.sweeps.table import read_result  # noqa: E402

SETTINGS = [
    ("grid 4 x 12", {"domain.nx": 4, "domain.ny": 12}),
    ("grid 8 x 24 (case)", {}),
    ("grid 8 x 24, 2x DEM sub-steps", {"coupling.dem_substeps": 44}),
]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=1, help="dask workers (default 1, see above)")
    ap.add_argument("--sweep-dir", default=str(HERE / "out" / "speed_accuracy.sweep"))
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    help="case override for every point")
    ap.add_argument("--only", nargs="+", default=None, choices=[s[0] for s in SETTINGS],
                    help="run only these settings")
    ap.add_argument("--json", default=None, help="write the rows here (default: "
                    "speed_accuracy.json when all settings ran without --set)")
    args = ap.parse_args(argv)
    spec = importlib.util.spec_from_file_location("mf", HERE / "min_fluidization.py")
    mf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mf)
    settings = [s for s in SETTINGS if args.only is None or s[0] in args.only]
    sweep_dir = Path(args.sweep_dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    (sweep_dir / ".gitignore").write_text("*\n")  # run folders are not committed
    df = cfddem.sweep(mf.CASE, points=[values for _, values in settings], out=sweep_dir,
                      overrides=mf.BASE_OVERRIDES + args.overrides, workers=args.jobs)
    rows = []
    for (label, values), point in zip(settings, df["point"]):
        folder = sweep_dir / point
        result = read_result(folder)
        if result["status"] != "done":
            print(label, "FAILED:", result["error"], flush=True)
            rows.append({"label": label, "failed": result["error"]})
            continue
        cfg = json.loads((folder / "config.resolved.json").read_text())
        try:
            res = mf.analyse(folder, cfg, result["summary"], None)
        except ValueError as exc:  # e.g. no packed part to fit on a shortened profile
            print(label, "analysis FAILED:", exc, flush=True)
            rows.append({"label": label, "point": point, "failed": f"analysis: {exc}"})
            continue
        res["overrides"] = [f"{k}={v}" for k, v in values.items()] + args.overrides
        res["label"] = label
        res["point"] = point
        rows.append(res)
        print(label, res["wall_s"], res["rel_error_plateau"], res["rel_error_u_mf_vs_ergun"],
              flush=True)
    full = args.only is None and not args.overrides
    target = Path(args.json) if args.json else (HERE / "speed_accuracy.json" if full else None)
    if target is not None:
        target.write_text(json.dumps(rows, indent=1) + "\n")
    if full:
        fig, ax = plt.subplots(figsize=(6, 4))
        for r in rows:
            if "failed" in r:
                continue
            ax.plot(r["wall_s"], 100 * abs(r["rel_error_u_mf_vs_ergun"]), "o")
            ax.plot(r["wall_s"], 100 * abs(r["rel_error_plateau"]), "s", mfc="none")
            ax.annotate(r["label"], (r["wall_s"], 100 * abs(r["rel_error_u_mf_vs_ergun"])),
                        fontsize=7)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("|error| [%]  (o: u_mf vs Ergun, s: plateau vs weight)")
        fig.tight_layout()
        fig.savefig(HERE / "speed_accuracy.png", dpi=120)
    return 0 if all("failed" not in r for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
