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
are reported, not judged. Runs with the wall-support monitors also report the window means of
the side walls' and the floor's upward force per bed area and the closure
``(dp + side + floor) / weight - 1`` (zero up to the particles' mean acceleration): the share
of the weight the walls carry is the part of the pressure-drop deficit they explain.

Ensemble (``--ensemble N``, issue 13): the bed is chaotic, so one run is one draw.
``--ensemble N`` runs the case for ``particles.seed`` = 1..N as one cfddem.sweep
(validation/coupled/ensemble.py: seed 1 reuses the shipped initial_bed.npz, every other seed
inserts and settles its own bed, so H_0 and with it the window start differ slightly between
realisations; each window follows the rule above from its own H_0). Each realisation is
analysed as a single run; the ensemble reports the mean, sd and 95 % interval of the dp mean,
dp sd, spectral peak and bubble figures, the peak of the realisations' averaged Welch
spectrum (common segment length), and passes the dp check when |mean of the realisations'
relative errors| < 10 % (also reported: whether the 95 % interval lies inside, and how many
realisations pass alone) and every realisation's coupling share < 20 % of the DEM. Seed 1
writes the single-run files (bubbling_bed.json, the figures); the ensemble writes
bubbling_bed_ensemble.json / .png. Timings depend on the machine load (2 cores shared): the JSON
records them as measured.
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
TOL_DP = 0.1
WALL_KEYS = ("wall_side_support_mean", "wall_floor_support_mean", "rel_walls_over_weight",
             "rel_dp_plus_walls_minus_weight")  # from the wall-support monitors, when written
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
    ap.add_argument("--ensemble", type=int, default=None, metavar="N",
                    help="run N realisations (particles.seed = 1..N) as one sweep and report "
                         "the mean and spread (module docstring)")
    ap.add_argument("--sweep-dir", default=str(HERE / "out" / "bubbling_bed.sweep"),
                    help="run folders of the ensemble (not committed; a re-run resumes)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="ensemble realisations side by side (default 1)")
    ap.add_argument("--threads", type=int, default=None,
                    help="numba threads per realisation (default: cores // jobs)")
    args = ap.parse_args(argv)
    overrides = ["run.progress=false", f"run.end_time={args.end_time}",
                 f"output.vtk_every={{time = {args.frame_every}}}"] + args.overrides
    if args.ensemble is not None:
        return main_ensemble(args, overrides)
    if args.output:
        out = Path(args.output)
        cfg = json.loads((out / "config.resolved.json").read_text())
        summary = json.loads((out / "summary.json").read_text())
    else:
        _, _, scene, cfg = load_case(CASE, overrides)
        out = Path(tempfile.mkdtemp(prefix="bubbling_bed_"))
        summary = scene.run(CASE, cfg, out)
    res = analyse(out, cfg, summary, args.t_start)
    res["command"] = command(cfg, args)
    figures(out, cfg, res)
    write_json(HERE / "bubbling_bed.json", res)
    print(json.dumps(public(res)))
    return 0 if res["pass_coupling_overhead"] and res["pass_dp_mean"] else 1


def command(cfg: dict, args, ensemble: int | None = None) -> str:
    """The command line that reproduces the run (or the ensemble)."""
    return ("python validation/coupled/bubbling_bed.py"
            + (f" --ensemble {ensemble}" if ensemble else "")
            + f" --end-time {cfg['run']['end_time']:g}"
            f" --frame-every {cfg['output']['vtk_every']['time']:g}"
            + "".join(f" --set {o}" for o in args.overrides)
            + (f" --t-start {args.t_start:g}" if args.t_start is not None else ""))


def public(res: dict) -> dict:
    """``res`` without the arrays kept for the figures (keys starting with '_')."""
    return {k: v for k, v in res.items() if not k.startswith("_")}


def write_json(path: Path, res: dict) -> None:
    path.write_text(json.dumps(public(res), indent=1) + "\n")


def welch(t: np.ndarray, dp: np.ndarray, nperseg: int | None = None):
    """Welch spectrum of the dp fluctuation (scipy.signal.welch; default segment: half the
    samples, at least 16), its frequencies and the peak above the zero bin."""
    fs = 1.0 / float(np.mean(np.diff(t)))
    if nperseg is None:
        nperseg = min(dp.size, max(16, dp.size // 2))
    freqs, psd = signal.welch(dp - dp.mean(), fs=fs, nperseg=nperseg)
    return freqs, psd, float(freqs[1 + np.argmax(psd[1:])]), nperseg


def analyse(out: Path, cfg: dict, summary: dict, t_start_override: float | None = None) -> dict:
    """The figures of one run folder: window, dp mean / sd / spectrum, bubbles, timings. Keys
    starting with '_' hold the arrays for the figures."""
    mon = read_monitors(out / "monitors.csv")
    t, dp, hb = mon["time"], mon["dp_bed"], mon["bed_height"]
    h0 = float(hb[0])
    rule_t_start = window_start(cfg, h0, summary["u_mf_wen_yu"])
    t_start = rule_t_start if t_start_override is None else t_start_override
    w = summary["bed_weight_per_area"]
    late = t > t_start
    if np.count_nonzero(late) < 8:
        raise SystemExit(f"the run ends at {t[-1]:.3g} s, before the window start "
                         f"{t_start:.3g} s leaves 8 monitor samples: run longer (--end-time)")
    dp_mean, dp_std = float(np.mean(dp[late])), float(np.std(dp[late]))
    freqs, psd, f_dom, nperseg = welch(t[late], dp[late])
    bubbles = bubble_statistics(out, cfg, mon, t_start, h0)
    tracks = bubbles.pop("_tracks")
    timed = summary["dem_s"] + summary["cfd_s"] + summary["coupling_s"]
    walls = {}
    if "wall_side_support" in mon:  # runs since the wall-support monitors (session 6)
        side = float(np.mean(mon["wall_side_support"][late]))
        floor = float(np.mean(mon["wall_floor_support"][late]))
        walls = {"wall_side_support_mean": side, "wall_floor_support_mean": floor,
                 "rel_walls_over_weight": (side + floor) / w,
                 "rel_dp_plus_walls_minus_weight": (dp_mean + side + floor) / w - 1}
    return {"n_particles": summary["n_particles"], "simulated_s": summary["time"],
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
            "dp_dominant_frequency_hz": f_dom,
            "dp_spectrum": f"Welch, scipy.signal.welch, {nperseg}-sample segments "
                           f"(resolution {freqs[1]:.2g} Hz)",
            "bubbles": bubbles,
            "bed_weight_per_area": w, "rel_dp_mean_minus_weight": dp_mean / w - 1,
            "pass_coupling_overhead": bool(summary["coupling_over_dem"] < 0.2),
            "pass_dp_mean": bool(abs(dp_mean / w - 1) < TOL_DP), **walls,
            "_t": t, "_dp": dp, "_hb": hb, "_freqs": freqs, "_psd": psd, "_tracks": tracks}


def figures(out: Path, cfg: dict, res: dict) -> None:
    """bubbling_bed.png (dp, bed height, six frames), bubbling_bed_bubbles.png and the
    snapshot of one run folder."""
    t, dp, hb = res["_t"], res["_dp"], res["_hb"]
    t_start, w = res["t_start"], res["bed_weight_per_area"]
    dp_mean, dp_std, f_dom = (res["dp_mean_after_t_start"], res["dp_std_after_t_start"],
                              res["dp_dominant_frequency_hz"])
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
    ax1.set_title(f"after {t_start:.3g} s: mean {dp_mean:.0f} Pa, sd {dp_std:.0f} Pa, "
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
    plt.close(fig)
    plot_bubbles(t, dp, w, t_start, res["_freqs"], res["_psd"], f_dom, res["_tracks"],
                 res["bubbles"], res["settled_bed_height_m"])
    if (out / "bed.png").is_file():
        shutil.copy(out / "bed.png", HERE / "bubbling_bed_snapshot.png")


def main_ensemble(args, overrides: list[str]) -> int:
    """``--ensemble N``: the realisations as one sweep, each analysed; seed 1 (the shipped
    bed) also writes the single-run figures and bubbling_bed.json; the ensemble goes to
    bubbling_bed_ensemble.json / .png."""
    sys.path.insert(0, str(HERE))
    import ensemble

    sweep_dir = Path(args.sweep_dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    (sweep_dir / ".gitignore").write_text("*\n")
    rows = ensemble.run(CASE, overrides, args.ensemble, sweep_dir, jobs=args.jobs,
                        threads=args.threads)
    runs = []
    for r in rows:
        if r["status"] != "done":
            runs.append({"seed": r["seed"], "failed": r["error"]})
            continue
        res = analyse(r["folder"], r["config"], r["summary"], args.t_start)
        res.update({"seed": r["seed"], "point": r["folder"].name, "_cfg": r["config"],
                    "load_start": r["load_start"], "load_end": r["load_end"],
                    "threads": r["threads"]})
        if r["seed"] == 1:
            res["command"] = command(r["config"], args)
            res["ensemble_point"] = f"seed 1 of {command(r['config'], args, args.ensemble)}"
            figures(r["folder"], r["config"], res)
            write_json(HERE / "bubbling_bed.json", res)
        runs.append(res)
    ok = [x for x in runs if "failed" not in x]
    if not ok:
        print(json.dumps({"realisations_done": 0, "failed": [x["failed"] for x in runs]}))
        return 1
    # one spectrum for the ensemble: every realisation's window with the shortest one's
    # segment length, so that the frequencies coincide, and the PSDs averaged
    nseg = min(x["_dp"][x["_t"] > x["t_start"]].size // 2 for x in ok)
    psds = []
    for x in ok:
        late = x["_t"] > x["t_start"]
        freqs, psd, _, _ = welch(x["_t"][late], x["_dp"][late], max(16, nseg))
        psds.append(psd)
    psd_mean = np.mean(psds, axis=0)
    f_peak = float(freqs[1 + np.argmax(psd_mean[1:])])
    b = [x["bubbles"] for x in ok]

    def key(k):
        return ensemble.stats([bb[k] for bb in b])

    judge = ensemble.judge([x["rel_dp_mean_minus_weight"] for x in ok], TOL_DP)
    coupling = ensemble.stats([x["coupling_over_dem"] for x in ok])
    pooled_tracks = sum(bb["tracks_3_frames_or_more"] for bb in b)
    pooled_d = [bb["d_eq_mean_m"] * bb["tracks_3_frames_or_more"] for bb in b
                if bb["d_eq_mean_m"] is not None]
    pooled_u = [bb["rise_velocity_mean_m_s"] * bb["tracks_3_frames_or_more"] for bb in b
                if bb["rise_velocity_mean_m_s"] is not None]
    out = {"realisations_requested": args.ensemble, "realisations_done": len(ok),
           "seeds": [x["seed"] for x in ok], "seed_key": ensemble.SEED_KEY,
           "simulated_s": [x["simulated_s"] for x in ok],
           "window_rule": ok[0]["window_rule"], "t_start": ensemble.stats(
               [x["t_start"] for x in ok]), "window_s": ensemble.stats(
               [x["window_s"] for x in ok]),
           "settled_bed_height_m": ensemble.stats([x["settled_bed_height_m"] for x in ok]),
           "bed_weight_per_area": ok[0]["bed_weight_per_area"],
           "dp_mean_after_t_start": ensemble.stats([x["dp_mean_after_t_start"] for x in ok]),
           "dp_std_after_t_start": ensemble.stats([x["dp_std_after_t_start"] for x in ok]),
           "rel_dp_mean_minus_weight": judge,
           **{k: ensemble.stats([x[k] for x in ok]) for k in WALL_KEYS
              if all(k in x for x in ok)},
           "dp_dominant_frequency_hz": ensemble.stats(
               [x["dp_dominant_frequency_hz"] for x in ok]),
           "dp_peak_of_mean_spectrum_hz": f_peak,
           "mean_spectrum": f"Welch PSDs of the {len(ok)} windows ({max(16, nseg)}-sample "
                            f"segments, resolution {freqs[1]:.2g} Hz), averaged",
           "bubbles": {"d_eq_m": key("d_eq_mean_m"),
                       "rise_velocity_m_s": key("rise_velocity_mean_m_s"),
                       "rise_over_sqrt_g_d": key("rise_over_sqrt_g_d"),
                       "frequency_hz_at_half_h0": key("frequency_hz_at_half_h0"),
                       "bubbles_per_frame": key("bubbles_per_frame"),
                       "jet_components_per_frame": key("jet_components_per_frame"),
                       "erupting_components_per_frame": key("erupting_components_per_frame"),
                       "tracks_3_frames_or_more": key("tracks_3_frames_or_more"),
                       "pooled_tracks_3_frames_or_more": pooled_tracks,
                       "pooled_d_eq_m": sum(pooled_d) / pooled_tracks if pooled_tracks
                       else None,
                       "pooled_rise_velocity_m_s": sum(pooled_u) / pooled_tracks
                       if pooled_tracks else None,
                       "detection": f"eps > {EPS_BUBBLE:g} below the bed surface, "
                                    "scipy.ndimage.label (4-connected), "
                                    f">= {MIN_CELLS} cells, not touching the "
                                    "distributor row or the surface; tracked frame to frame "
                                    "(module docstring); per-realisation means, then their "
                                    "mean and sd over the realisations; pooled: over all "
                                    "tracks of >= 3 frames"},
           "coupling_over_dem": coupling,
           "pass_dp_mean": judge["pass"], "pass_dp_mean_ci95": judge["pass_ci95"],
           "pass_coupling_overhead": bool(all(x["pass_coupling_overhead"] for x in ok)),
           "sim_seconds_per_wall_hour": ensemble.stats(
               [x["sim_seconds_per_wall_hour"] for x in ok]),
           "timing": ensemble.timing(rows),
           "command": command(ok[0]["_cfg"], args, args.ensemble),
           "runs": [public(x) for x in ok] + [x for x in runs if "failed" in x]}
    shipped = not args.overrides and args.t_start is None
    if shipped:
        (HERE / "bubbling_bed_ensemble.json").write_text(json.dumps(out, indent=1) + "\n")
        plot_ensemble(ok, freqs, psds, psd_mean, f_peak, out, HERE / "bubbling_bed_ensemble.png")
    print(json.dumps({k: out[k] for k in ("realisations_done", "dp_mean_after_t_start",
                                          "rel_dp_mean_minus_weight",
                                          "dp_peak_of_mean_spectrum_hz", "pass_dp_mean",
                                          "pass_coupling_overhead")}))
    return 0 if (out["pass_dp_mean"] and out["pass_coupling_overhead"]
                 and len(ok) == args.ensemble) else 1


def plot_ensemble(ok, freqs, psds, psd_mean, f_peak, out, figure: Path) -> None:
    """dp signals of every realisation, their spectra and the mean spectrum, and the
    per-realisation dp means and bubble figures."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    w = out["bed_weight_per_area"]
    for k, x in enumerate(ok):
        ax.plot(x["_t"], x["_dp"], lw=0.5, alpha=0.7, color=f"C{k % 10}",
                label=f"seed {x['seed']}: mean {x['dp_mean_after_t_start']:.0f} Pa "
                      f"({100 * x['rel_dp_mean_minus_weight']:+.1f} %)")
        ax.axvline(x["t_start"], color=f"C{k % 10}", lw=0.6, ls="--")
    ax.axhline(w, color="k", lw=0.8)
    j = out["rel_dp_mean_minus_weight"]
    ax.set_title(f"{len(ok)} realisations; window from the dashed lines; mean "
                 f"{100 * j['mean']:+.1f} % of the weight {w:.0f} Pa, sd "
                 f"{100 * (j['sd'] or 0):.1f} %", fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("pressure drop [Pa]")
    ax.legend(fontsize=6, loc="lower right")
    ax = axes[1]
    for k, psd in enumerate(psds):
        ax.semilogy(freqs[1:], psd[1:], lw=0.5, alpha=0.6, color=f"C{k % 10}")
    ax.semilogy(freqs[1:], psd_mean[1:], "k", lw=1.4, label=f"mean, peak {f_peak:.1f} Hz")
    ax.set_xlim(0, min(freqs[-1], 60))
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD of the pressure drop [Pa^2/Hz]")
    ax.legend(fontsize=7)
    ax = axes[2]
    names = [("d_eq_mean_m", 1e3, "D_eq [mm]"), ("rise_velocity_mean_m_s", 100,
                                                  "u_b [cm/s]"),
             ("frequency_hz_at_half_h0", 1, "f [Hz]"), ("bubbles_per_frame", 10,
                                                        "bubbles/frame x10")]
    for i, (k, scale, label) in enumerate(names):
        vals = [x["bubbles"][k] for x in ok]
        v = np.array([np.nan if a is None else a for a in vals], dtype=float) * scale
        ax.plot(np.full(v.size, i), v, "o", mfc="none", color=f"C{i}")
        if np.isfinite(v).sum():
            m, sd = np.nanmean(v), (np.nanstd(v, ddof=1) if np.isfinite(v).sum() > 1 else 0)
            ax.errorbar(i + 0.15, m, yerr=sd, fmt="s", color=f"C{i}", capsize=4)
            ax.annotate(f"{m:.3g} +- {sd:.2g}", (i + 0.2, m), fontsize=7)
    ax.set_xticks(range(len(names)), [n[2] for n in names], fontsize=7)
    ax.set_title("bubbles per realisation (o) and mean +- sd (square)", fontsize=8)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    plt.close(fig)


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
    ax.set_xlim(0, min(freqs[-1], 60.0))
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
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
