"""The bubbling bed: pressure-drop signal, void-fraction frames (bubbles), pyvista snapshot and
performance (simulated seconds per wall hour, DEM / CFD / coupling breakdown).

``python validation/coupled/bubbling_bed.py`` runs ``cases/bubbling_bed`` and writes
bubbling_bed.png (pressure drop and bed height against time; particles over the gas void
fraction at six times),
bubbling_bed_snapshot.png (pyvista, off-screen), bubbling_bed_bubbles.png (pressure-drop
signal, its spectrum, the bubble tracks) and bubbling_bed.json.

Averaging window, fixed before running from the inputs alone: the statistics start at
``t_start = t_ramp + 3 H_0 / (U - u_mf)`` (``--t-start`` overrides): the inlet ramp, then
three bed-expansion times, the time the excess gas U - u_mf takes to sweep the settled bed
height H_0 (bed height of the initial state, Wen & Yu u_mf). For the shipped case (H_0 = 27.0
mm, U = 0.9 m/s, u_mf = 0.546 m/s) one expansion time is 0.076 s and the window starts at
0.05 + 5 x 0.076 = 0.43 s. Why five: with three (0.28 s) the 0.4 s run of issue 13 showed
the start-up slug rising to 55 mm at 0.21 s and only back at 39 mm at 0.28 s, i.e. lift and
fall-back alone took the three expansion times and the window began at the end of the
collapse with no margin; two more expansion times are that margin, and a 1.5 s run still
leaves more than 1 s of window. (This count was fixed before any 1.5 s run was analysed.)
The earlier fixed 0.15 s was ramp + 1.4 expansion times: the window then began inside the
eruption, whose pressure dip pulled the mean 12.5 % below the bed weight.

Bubbles (from the gas void-fraction frames, ``--frame-every`` s apart): cells with eps >
``EPS_BUBBLE`` (0.8) below the bed surface (the bed height monitor at that time), grouped
into 4-connected components by scipy.ndimage.label; components of fewer than
``MIN_CELLS`` cells are noise; components touching the distributor row are the jet, those
touching the bed surface are erupting: both are counted, not measured. Equivalent diameter
D = sqrt(4 A / pi) of the component area A (2-D bubbles); a bubble is tracked to the nearest
component of the next frame whose centroid lies within max(D, 2 cells) and not more than a
cell lower; rise velocity = least-squares slope of the centroid height over tracks of >= 3
frames; frequency = tracks crossing half the settled bed height per second.

Pass: the coupling (void fraction, interpolation, exchange) costs < 20 % of the DEM, and the mean
pressure drop over the window is within 10 % of the bed weight per area. The bubble figures
are reported, not judged. Timings depend on the machine load (2 cores shared): the JSON records
them as measured.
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
from scipy import ndimage, signal

from cfddem.io.records import read_monitors
from cfddem.scenes import load_case

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "bubbling_bed"
EPS_BUBBLE = 0.8
MIN_CELLS = 2
EXPANSION_TIMES = 5
G = 9.81


def window_start(cfg: dict, h0: float, u_mf: float) -> float:
    """t_ramp + EXPANSION_TIMES * H_0 / (U - u_mf), s (module docstring)."""
    inl = cfg["inlet"]
    excess = inl["velocity"] - u_mf
    if excess <= 0.0:
        raise ValueError(f"inlet.velocity = {inl['velocity']:g} m/s is not above u_mf = "
                         f"{u_mf:.3g} m/s: no bubbling window")
    return inl["ramp_time"] + EXPANSION_TIMES * h0 / excess


def detect_bubbles(eps: np.ndarray, dx: float, dy: float, h_bed: float) -> tuple[list, int, int]:
    """Bubbles in one void-fraction frame ``eps`` (nx, ny): list of dicts (x, y centroid m,
    area m^2, d_eq m, cells), and the counts of jet and erupting components."""
    top = int(min(eps.shape[1], max(1, round(h_bed / dy))))
    mask = eps[:, :top] > EPS_BUBBLE
    labels, n = ndimage.label(mask)
    out, jets, erupting = [], 0, 0
    for k in range(1, n + 1):
        ii, jj = np.nonzero(labels == k)
        if ii.size < MIN_CELLS:
            continue
        if jj.min() == 0:
            jets += 1
            continue
        if jj.max() == top - 1:
            erupting += 1
            continue
        area = ii.size * dx * dy
        out.append({"x": float((ii.mean() + 0.5) * dx), "y": float((jj.mean() + 0.5) * dy),
                    "area": area, "d_eq": float(np.sqrt(4.0 * area / np.pi)),
                    "cells": int(ii.size)})
    return out, jets, erupting


def track_bubbles(frames: list, times: np.ndarray, dx: float, dy: float) -> list:
    """Chain bubbles frame to frame (module docstring); returns tracks as lists of
    (t, bubble)."""
    tracks, open_ = [], []
    for t, bubbles in zip(times, frames):
        taken, new_open = set(), []
        for tr in open_:
            _, last = tr[-1]
            best, best_d = None, np.inf
            for m, b in enumerate(bubbles):
                if m in taken or b["y"] < last["y"] - dy:
                    continue
                dist = np.hypot(b["x"] - last["x"], b["y"] - last["y"])
                if dist <= max(last["d_eq"], 2.0 * max(dx, dy)) and dist < best_d:
                    best, best_d = m, dist
            if best is None:
                tracks.append(tr)
            else:
                taken.add(best)
                tr.append((t, bubbles[best]))
                new_open.append(tr)
        for m, b in enumerate(bubbles):
            if m not in taken:
                new_open.append([(t, b)])
        open_ = new_open
    return tracks + open_


def bubble_statistics(out: Path, cfg: dict, mon: dict, t_start: float, h0: float) -> dict:
    """Bubble figures over the window from the gas frames of a run folder."""
    nx, ny = cfg["domain"]["nx"], cfg["domain"]["ny"]
    dx, dy = cfg["domain"]["width"] / nx, cfg["domain"]["height"] / ny
    gas_r = pv.get_reader(str(out / "gas.pvd"))
    times = np.array([tv for tv in gas_r.time_values if tv >= t_start])
    frames, jets, erupt = [], 0, 0
    for tv in times:
        gas_r.set_active_time_value(tv)
        eps = gas_r.read()[0].cell_data["eps"].reshape(nx, ny)  # cells i-major: eps[i, j]
        h = float(np.interp(tv, mon["time"], mon["bed_height"]))
        b, nj, ne = detect_bubbles(eps, dx, dy, h)
        frames.append(b)
        jets += nj
        erupt += ne
    tracks = track_bubbles(frames, times, dx, dy)
    long_ = [tr for tr in tracks if len(tr) >= 3]
    rise = [float(np.polyfit([t for t, _ in tr], [b["y"] for _, b in tr], 1)[0]) for tr in long_]
    d_tr = [float(np.mean([b["d_eq"] for _, b in tr])) for tr in long_]
    y_ref = 0.5 * h0
    crossings = sum(1 for tr in tracks
                    if any(a["y"] < y_ref <= b["y"] for (_, a), (_, b) in zip(tr, tr[1:])))
    span = float(times[-1] - times[0]) if times.size > 1 else 0.0
    all_d = [b["d_eq"] for f in frames for b in f]
    res = {"frames": int(times.size), "frame_interval_s": float(np.mean(np.diff(times)))
           if times.size > 1 else None, "window_s": span,
           "eps_threshold": EPS_BUBBLE, "min_cells": MIN_CELLS,
           "bubbles_per_frame": float(np.mean([len(f) for f in frames])) if frames else 0.0,
           "jet_components_per_frame": jets / max(len(frames), 1),
           "erupting_components_per_frame": erupt / max(len(frames), 1),
           "tracks": len(tracks), "tracks_3_frames_or_more": len(long_),
           "d_eq_mean_m": float(np.mean(d_tr)) if d_tr else None,
           "d_eq_sd_m": float(np.std(d_tr)) if d_tr else None,
           "d_eq_all_frames_mean_m": float(np.mean(all_d)) if all_d else None,
           "rise_velocity_mean_m_s": float(np.mean(rise)) if rise else None,
           "rise_velocity_sd_m_s": float(np.std(rise)) if rise else None,
           "rise_over_sqrt_g_d": float(np.mean(rise) / np.sqrt(G * np.mean(d_tr)))
           if rise else None,
           "frequency_hz_at_half_h0": crossings / span if span > 0 else None,
           "y_ref_m": y_ref, "cell_size_m": [dx, dy]}
    res["_tracks"] = [[(float(t), b["y"]) for t, b in tr] for tr in long_]
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="KEY=VALUE", help="case override, e.g. run.end_time=0.1 (repeatable)")
    ap.add_argument("--output", metavar="DIR", help="analyse the output folder of an earlier "
                    "run of the case instead of running it")
    ap.add_argument("--t-start", type=float, default=None, metavar="S",
                    help="start of the statistics window, s (default: the rule of the "
                         "module docstring)")
    ap.add_argument("--end-time", type=float, default=1.5, metavar="S",
                    help="simulated time, s (default 1.5; the case file says 0.5)")
    ap.add_argument("--frame-every", type=float, default=0.005, metavar="S",
                    help="gas/particle frame interval for the bubble tracking, s")
    args = ap.parse_args(argv)
    if args.output:
        out = Path(args.output)
        cfg = json.loads((out / "config.resolved.json").read_text())
        summary = json.loads((out / "summary.json").read_text())
    else:
        _, _, scene, cfg = load_case(CASE, ["run.progress=false",
                                            f"run.end_time={args.end_time}",
                                            f"output.vtk_every={{time = {args.frame_every}}}"]
                                     + args.overrides)
        out = Path(tempfile.mkdtemp(prefix="bubbling_bed_"))
        summary = scene.run(CASE, cfg, out)
    mon = read_monitors(out / "monitors.csv")
    t, dp, hb = mon["time"], mon["dp_bed"], mon["bed_height"]
    h0 = float(hb[0])
    rule_t_start = window_start(cfg, h0, summary["u_mf_wen_yu"])
    t_start = rule_t_start if args.t_start is None else args.t_start
    w = summary["bed_weight_per_area"]
    late = t > t_start
    if np.count_nonzero(late) < 8:
        raise SystemExit(f"the run ends at {t[-1]:.3g} s, before the window start "
                         f"{t_start:.3g} s leaves 8 monitor samples: run longer (--end-time)")
    dp_mean, dp_std = float(np.mean(dp[late])), float(np.std(dp[late]))
    late_t, late_dp = t[late], dp[late]
    fs = 1.0 / float(np.mean(np.diff(late_t)))
    freqs, psd = signal.welch(late_dp - late_dp.mean(), fs=fs,
                              nperseg=min(late_dp.size, max(16, late_dp.size // 2)))
    f_dom = float(freqs[1 + np.argmax(psd[1:])])
    bubbles = bubble_statistics(out, cfg, mon, t_start, h0)
    tracks = bubbles.pop("_tracks")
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
    plot_bubbles(t, dp, w, t_start, freqs, psd, f_dom, tracks, bubbles, h0)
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
           "t_start": t_start, "t_start_rule": rule_t_start, "settled_bed_height_m": h0,
           "window_rule": f"t_ramp + {EXPANSION_TIMES} H_0 / (U - u_mf)",
           "window_s": float(t[-1] - t_start),
           "dp_mean_after_t_start": dp_mean, "dp_std_after_t_start": dp_std,
           "dp_dominant_frequency_hz": f_dom, "dp_spectrum": "Welch, scipy.signal.welch",
           "bubbles": bubbles,
           "bed_weight_per_area": w, "rel_dp_mean_minus_weight": dp_mean / w - 1,
           "pass_coupling_overhead": bool(summary["coupling_over_dem"] < 0.2),
           "pass_dp_mean": bool(abs(dp_mean / w - 1) < 0.1),
           "command": "python validation/coupled/bubbling_bed.py"
                      f" --end-time {cfg['run']['end_time']:g}"
                      f" --frame-every {cfg['output']['vtk_every']['time']:g}"
                      + "".join(f" --set {o}" for o in args.overrides)
                      + (f" --t-start {args.t_start:g}" if args.t_start is not None else "")}
    (HERE / "bubbling_bed.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res))
    return 0 if res["pass_coupling_overhead"] and res["pass_dp_mean"] else 1


def plot_bubbles(t, dp, w, t_start, freqs, psd, f_dom, tracks, bubbles, h0):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    ax = axes[0]
    ax.plot(t, dp, lw=0.7)
    ax.axvspan(t_start, t[-1], color="tab:green", alpha=0.1, label="averaging window")
    ax.axhline(w, color="k", lw=0.8, label=f"bed weight / area {w:.0f} Pa")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("pressure drop [Pa]")
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.semilogy(freqs[1:], psd[1:])
    ax.axvline(f_dom, color="r", lw=0.8, label=f"peak {f_dom:.1f} Hz")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD of the pressure drop [Pa^2/Hz]")
    ax.legend(fontsize=7)
    ax = axes[2]
    for tr in tracks:
        ax.plot([a for a, _ in tr], [1e3 * b for _, b in tr], lw=0.8)
    ax.axhline(0.5e3 * h0, color="k", lw=0.6, ls="--", label="half the settled bed height")
    d = bubbles["d_eq_mean_m"]
    ub = bubbles["rise_velocity_mean_m_s"]
    ax.set_title(("no tracks of >= 3 frames" if d is None else
                  f"{bubbles['tracks_3_frames_or_more']} tracks: D_eq {1e3 * d:.1f} mm, "
                  f"u_b {ub:.2f} m/s, f {bubbles['frequency_hz_at_half_h0']:.1f} Hz"),
                 fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("bubble centroid height [mm]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "bubbling_bed_bubbles.png", dpi=120)


if __name__ == "__main__":
    sys.exit(main())
