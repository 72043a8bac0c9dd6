"""Speed against accuracy of the minimum-fluidization run: u_mf and plateau errors against the
gas grid and the DEM steps per CFD step, against wall time.

``python validation/coupled/speed_accuracy.py`` runs validation/coupled/min_fluidization.py once
per setting below (each a few minutes) and writes speed_accuracy.json and speed_accuracy.png.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = Path(__file__).parent
SETTINGS = [
    ("grid 4 x 12", ["domain.nx=4", "domain.ny=12"]),
    ("grid 8 x 24 (case)", []),
    ("grid 8 x 24, 2x DEM sub-steps", ["coupling.dem_substeps=44"]),
]


def main() -> int:
    spec = importlib.util.spec_from_file_location("mf", HERE / "min_fluidization.py")
    mf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mf)
    rows = []
    for label, overrides in SETTINGS:
        args = ["--json"] + [a for o in overrides for a in ("--set", o)]
        import contextlib
        import io

        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            mf.main(args)
        res = json.loads(buf.getvalue().strip().splitlines()[-1])
        res["label"] = label
        rows.append(res)
        print(label, res["wall_s"], res["rel_error_plateau"], res["rel_error_u_mf_vs_ergun"],
              flush=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in rows:
        ax.plot(r["wall_s"], 100 * abs(r["rel_error_u_mf_vs_ergun"]), "o")
        ax.plot(r["wall_s"], 100 * abs(r["rel_error_plateau"]), "s", mfc="none")
        ax.annotate(r["label"], (r["wall_s"], 100 * abs(r["rel_error_u_mf_vs_ergun"])),
                    fontsize=7)
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("|error| [%]  (o: u_mf vs Ergun, s: plateau vs weight)")
    fig.tight_layout()
    fig.savefig(HERE / "speed_accuracy.png", dpi=120)
    (HERE / "speed_accuracy.json").write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
