"""The bubbling bed: pressure-drop signal, void-fraction frames (bubbles), pyvista snapshot and
performance (simulated seconds per wall hour, DEM / CFD / coupling breakdown).

``python validation/coupled/bubbling_bed.py`` runs ``cases/bubbling_bed`` and writes
bubbling_bed.png (pressure drop and bed height against time; particles over the gas void
fraction at six times),
bubbling_bed_snapshot.png (pyvista, off-screen) and bubbling_bed.json.
Pass: the coupling (void fraction, interpolation, exchange) costs < 20 % of the DEM, and the mean
pressure drop after the start-up (t > 0.15 s) is within 10 % of the bed weight per area.
Timings depend on the machine load (2 cores shared): the JSON records them as measured.
"""

from __future__ import annotations

import argparse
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

from cfddem.io.records import read_monitors
from cfddem.scenes import load_case

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "bubbling_bed"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="KEY=VALUE", help="case override, e.g. run.end_time=0.1 (repeatable)")
    ap.add_argument("--output", metavar="DIR", help="analyse the output folder of an earlier "
                    "run of the case instead of running it")
    ap.add_argument("--t-start", type=float, default=0.15, metavar="S",
                    help="start-up left out of the statistics and frames, s (default 0.15)")
    args = ap.parse_args(argv)
    t_start = args.t_start
    if args.output:
        out = Path(args.output)
        cfg = json.loads((out / "config.resolved.json").read_text())
        summary = json.loads((out / "summary.json").read_text())
    else:
        _, _, scene, cfg = load_case(CASE, ["run.progress=false"] + args.overrides)
        out = Path(tempfile.mkdtemp(prefix="bubbling_bed_"))
        summary = scene.run(CASE, cfg, out)
    mon = read_monitors(out / "monitors.csv")
    t, dp, hb = mon["time"], mon["dp_bed"], mon["bed_height"]
    w = summary["bed_weight_per_area"]
    late = t > t_start
    dp_mean, dp_std = float(np.mean(dp[late])), float(np.std(dp[late]))
    late_t, late_dp = t[late], dp[late]
    spec = np.abs(np.fft.rfft(late_dp - late_dp.mean()))
    freqs = np.fft.rfftfreq(late_dp.size, d=float(np.mean(np.diff(late_t))))
    f_dom = float(freqs[1 + np.argmax(spec[1:])])
    gas_r = pv.get_reader(str(out / "gas.pvd"))
    part_r = pv.get_reader(str(out / "particles.pvd"))
    times = np.array(gas_r.time_values)
    picks = [times[np.argmin(np.abs(times - s))] for s in np.linspace(t_start, times[-1], 6)]
    nx, ny = cfg["domain"]["nx"], cfg["domain"]["ny"]
    wdt, hgt = cfg["domain"]["width"] * 1e3, cfg["domain"]["height"] * 1e3
    fig = plt.figure(figsize=(13, 5.0))
    gs = fig.add_gridspec(1, 9, width_ratios=[3.2, 0.9] + [1.0] * 6 + [0.12], wspace=0.08,
                          left=0.06, right=0.93)
    ax1 = fig.add_subplot(gs[0])
    ax1.plot(t, dp, lw=0.8)
    ax1.axhline(w, color="k", lw=0.8, label=f"bed weight / area {w:.0f} Pa")
    ax1.set_xlabel("t [s]")
    ax1.set_ylabel("pressure drop across the bed [Pa]")
    ax1.set_title(f"after {t_start:g} s: mean {dp_mean:.0f} Pa, sd {dp_std:.0f} Pa, "
                  f"peak {f_dom:.1f} Hz", fontsize=8)
    ax1.legend(fontsize=7, loc="lower right")
    ax2 = ax1.twinx()
    ax2.plot(t, hb * 1e3, color="tab:orange", lw=0.8)
    ax2.set_ylabel("bed height (99 % of tops) [mm]", color="tab:orange")
    for k, tp in enumerate(picks):
        gas_r.set_active_time_value(tp)
        part_r.set_active_time_value(tp)
        eps = gas_r.read()[0].cell_data["eps"].reshape(nx, ny).T  # cells i-major
        pts = part_r.read()[0]
        ax = fig.add_subplot(gs[2 + k])
        ax.imshow(eps, origin="lower", extent=[0, wdt, 0, hgt], vmin=0.0, vmax=1.0,
                  cmap="Greys_r", alpha=0.5, aspect="equal")
        ax.set_xlim(0, wdt)
        ax.set_ylim(0, hgt)
        pt_per_mm = ax.get_window_extent().width * 72.0 / fig.dpi / wdt
        size = (2e3 * pts.point_data["radius"] * pt_per_mm) ** 2  # markers at particle size
        sc = ax.scatter(pts.points[:, 0] * 1e3, pts.points[:, 1] * 1e3, s=size, lw=0,
                        c=pts.point_data["velocity"][:, 1], cmap="coolwarm", vmin=-0.4,
                        vmax=0.4)
        ax.set_title(f"t = {tp:.2f} s", fontsize=8)
        ax.set_xticks([])
        if k:
            ax.set_yticks([])
        else:
            ax.set_ylabel("y [mm]; gas void fraction grey (white = 1)")
    fig.colorbar(sc, cax=fig.add_subplot(gs[8]), label="particle vertical velocity [m/s]")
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
           "t_start": t_start, "dp_mean_after_t_start": dp_mean, "dp_std_after_t_start": dp_std,
           "dp_dominant_frequency_hz": f_dom,
           "bed_weight_per_area": w, "rel_dp_mean_minus_weight": dp_mean / w - 1,
           "pass_coupling_overhead": bool(summary["coupling_over_dem"] < 0.2),
           "pass_dp_mean": bool(abs(dp_mean / w - 1) < 0.1),
           "command": "python validation/coupled/bubbling_bed.py"
                      + "".join(f" --set {o}" for o in args.overrides)}
    (HERE / "bubbling_bed.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res))
    return 0 if res["pass_coupling_overhead"] and res["pass_dp_mean"] else 1


if __name__ == "__main__":
    sys.exit(main())
