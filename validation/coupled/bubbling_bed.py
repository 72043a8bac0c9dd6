"""The bubbling bed: pressure-drop signal, void-fraction frames (bubbles), pyvista snapshot and
performance (simulated seconds per wall hour, DEM / CFD / coupling breakdown).

``python validation/coupled/bubbling_bed.py`` runs ``cases/bubbling_bed`` and writes
bubbling_bed.png (pressure drop and bed height against time; void fraction at four times),
bubbling_bed_snapshot.png (pyvista, off-screen) and bubbling_bed.json.
Pass: the coupling (void fraction, interpolation, exchange) costs < 20 % of the DEM, and the mean
pressure drop after the start-up (t > 0.15 s) is within 10 % of the bed weight per area.
Timings depend on the machine load (2 cores shared): the JSON records them as measured.
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pyvista as pv

from cfddem.scenes import load_case

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "bubbling_bed"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="KEY=VALUE", help="case override, e.g. run.end_time=0.1 (repeatable)")
    args = ap.parse_args(argv)
    _, _, scene, cfg = load_case(CASE, ["run.progress=false"] + args.overrides)
    out = Path(tempfile.mkdtemp(prefix="bubbling_bed_"))
    summary = scene.run(CASE, cfg, out)
    with open(out / "monitors.csv") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    dp = np.array([float(r["dp_bed"]) for r in rows])
    hb = np.array([float(r["bed_height"]) for r in rows])
    w = summary["bed_weight_per_area"]
    late = t > 0.15
    dp_mean, dp_std = float(np.mean(dp[late])), float(np.std(dp[late]))
    reader = pv.get_reader(str(out / "gas.pvd"))
    times = np.array(reader.time_values)
    picks = [times[np.argmin(np.abs(times - s))] for s in np.linspace(0.2, times[-1], 4)]
    nx, ny = cfg["domain"]["nx"], cfg["domain"]["ny"]
    fig = plt.figure(figsize=(11, 4.8))
    ax1 = fig.add_subplot(1, 3, 1)
    ax1.plot(t, dp, lw=0.8)
    ax1.axhline(w, color="k", lw=0.8, label=f"bed weight / area {w:.0f} Pa")
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("frictional pressure drop [Pa]")
    ax1.legend(fontsize=7)
    ax2 = ax1.twinx()
    ax2.plot(t, hb * 1e3, color="tab:orange", lw=0.8)
    ax2.set_ylabel("bed height (99 % of tops) [mm]", color="tab:orange")
    ext = [0, cfg["domain"]["width"] * 1e3, 0, cfg["domain"]["height"] * 1e3]
    for k, tp in enumerate(picks):
        reader.set_active_time_value(tp)
        eps = reader.read()[0].cell_data["eps"].reshape(nx, ny)
        ax = fig.add_subplot(1, 6, 3 + k)
        im = ax.imshow(eps.T, origin="lower", extent=ext, vmin=0.35, vmax=1.0, cmap="viridis")
        ax.set_title(f"t = {tp:.2f} s", fontsize=8)
        ax.set_xticks([])
        if k:
            ax.set_yticks([])
        else:
            ax.set_ylabel("y [mm]")
    fig.colorbar(im, ax=fig.axes[-4:], shrink=0.8, label="void fraction")
    fig.savefig(HERE / "bubbling_bed.png", dpi=120)
    if (out / "bed.png").is_file():
        shutil.copy(out / "bed.png", HERE / "bubbling_bed_snapshot.png")
    timed = summary["dem_s"] + summary["cfd_s"] + summary["coupling_s"]
    res = {"n_particles": summary["n_particles"], "simulated_s": summary["time"],
           "wall_s": summary["wall_s"], "warmup_s": summary["warmup_s"],
           "sim_seconds_per_wall_hour": summary["sim_seconds_per_wall_hour"],
           "dem_s": summary["dem_s"], "cfd_s": summary["cfd_s"],
           "coupling_s": summary["coupling_s"], "output_s": summary["output_s"],
           "share_dem": summary["dem_s"] / timed, "share_cfd": summary["cfd_s"] / timed,
           "share_coupling": summary["coupling_s"] / timed,
           "coupling_over_dem": summary["coupling_over_dem"],
           "dem_substeps": summary["dem_substeps"], "dt_cfd": summary["dt_cfd"],
           "gas_iterations_per_step": summary["gas_iterations_per_step"],
           "dp_mean_after_0.15s": dp_mean, "dp_std_after_0.15s": dp_std,
           "bed_weight_per_area": w, "rel_dp_mean_minus_weight": dp_mean / w - 1,
           "pass_coupling_overhead": bool(summary["coupling_over_dem"] < 0.2),
           "pass_dp_mean": bool(abs(dp_mean / w - 1) < 0.1),
           "command": "python validation/coupled/bubbling_bed.py"}
    (HERE / "bubbling_bed.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res))
    return 0 if res["pass_coupling_overhead"] and res["pass_dp_mean"] else 1


if __name__ == "__main__":
    sys.exit(main())
