"""cfddem against OpenFOAM's DPMFoam on the Goldschmidt column (tutorial
lagrangian/DPMFoam/Goldschmidt, OpenFOAM v1912 from Debian's openfoam / openfoam-examples).

``python validation/coupled/dpmfoam_goldschmidt.py`` runs ``cases/goldschmidt`` twice over
``--end-time`` (default 0.3 s; the committed comparison runs both codes to 0.95 s: ``--end-time 0.95
--dpmfoam-dir DIR --cfddem-dir DIR --cfddem-dpm-dir DIR --perturbed-dir DIR``): at cfddem's default
DEM step and at DPMFoam's (its mean move-collide sub-step, ``DPM_DT_DEM``), each on ``--threads``
numba threads (default 1), reads DPMFoam's results and prints both codes' figures side by side as
JSON (``dpmfoam_goldschmidt.json``), with ``dpmfoam_goldschmidt.png`` (pressure drop and bed height
against time) and ``dpmfoam_goldschmidt_snapshot.png`` (final particles coloured by speed).

Where DPMFoam's results come from: ``--run-dpmfoam`` runs the tutorial (needs OpenFOAM; measured
7,703 CPU s for the first 0.25 s and 4,237 for the next 0.1 s, 3.3 CPU hours for 0.35 s) unchanged
except ``endTime``, ``writeInterval`` = end time, ASCII output and a bottom-patch area average of p
written every step (the set-up of ``../shared/bench/run_dpmfoam_goldschmidt.sh``), and keeps its
case folder; ``--dpmfoam-dir DIR`` reads such a kept folder (log.DPMFoam,
postProcessing/pBottom/*/surfaceFieldValue.dat, the latest written time's lagrangian positions and
U; a run continued from a written time with ``startFrom latestTime`` adds a ``log.DPMFoam.restart*``
and a pressure folder per segment, which are joined); without either, the copy committed in
``dpmfoam_goldschmidt_data/`` (extracted from the kept folder by ``--dpmfoam-dir``: the pressure
series, the log figures and the final particles) is used, so the figures can be rebuilt without
OpenFOAM. ``--cfddem-dir`` / ``--cfddem-dpm-dir`` read earlier cfddem output folders instead of
running (their ``cpu.json`` holds the CPU time measured when they ran).

Figures of each code:

- simulated seconds per CPU hour on one core: end time / process CPU time (DPMFoam: its
  ``ExecutionTime``, CPU seconds of the solver; cfddem: user + sys CPU of the ``cfddem run``
  process on one numba thread, start-up, numba cache loading and outputs included, numba
  compilation not: the script first runs one CFD step (reported apart) so that the timed runs
  load compiled kernels; for an earlier run read with ``--cfddem-dir`` that compiled, its
  ``cpu.json`` gives ``compile_cpu_s``, the CPU of a one-step run on an empty cache minus that
  of one on a warm cache, which is subtracted);
- DEM steps: DPMFoam the sum of its move-collide sub-cycles, cfddem CFD steps x sub-steps;
- the pressure drop against time and its mean over the window below. Both are the
  frictional drop: DPMFoam's bottom-patch mean of rho p (p = 0 at the top) minus the gas
  head rho_g g H (DPMFoam's gas carries its full weight: the gravity flux of its pressure
  equation), cfddem's ``dp_bed`` monitor (inlet-face pressure minus the gas head);
- the bed height: the height below which 99 % of the particle tops lie (cfddem's monitor;
  for DPMFoam from its final positions, the only particle output of the run);
- a snapshot of each at the end, particles coloured by speed.

Averaging window, fixed before running from the inputs alone: from ``t_fall`` to the end,
``t_fall = sqrt(2 (z_top - H_0) / g)``, the free-fall time from the top of the initial
lattice z_top (highest particle top of the positions file) to the packed bed height
``H_0 = N V_p / (W D (1 - EPS_PACKED))``. Free fall is the fastest the loose lattice (solid
fraction 0.30) can collapse onto the distributor (the gas only slows it), so before t_fall
every code is still in the start-up collapse. When the DPMFoam run read is shorter than the
end time (a run still going), both codes are also compared over the window cut at its end
(``window_common_to_both``). For the tutorial: z_top = 0.297 m, H_0 = 0.150 m,
t_fall = 0.173 s: the window is 0.173 s to the end. The rule proved too early for this bed
(the gas slows the collapse: the lattice lands at 0.21-0.26 s and DPMFoam's packed plug
lifts after that); it is kept as fixed, and the spread of the signal over it is reported.

Late windows, each fixed before the data it averages existed and reported as a judgement
from the earlier data, not a rule from the inputs (``LATE_WINDOWS``, JSON ``late_windows``):

- from 0.4 s to the end, fixed at 16:59 UTC on 2026-12-16 (session 6), before DPMFoam's run
  had passed 0.362 s and before the cfddem runs to 0.5 s were started. By 0.35 s neither code
  had passed the start-up (DPMFoam's packed plug was still being lifted at 0.30-0.35 s, mean
  drop 1.22 of the weight); 0.4 s is the end of that span plus the 0.05 s the lift had lasted.
- from 0.6 s to the end, fixed at 19:14 UTC on 2026-12-16 (session 7), when DPMFoam's run
  was at 0.562 s (none of its data past 0.55 s read) and the cfddem runs past 0.5 s had just
  been started. The 0.4 s window still held DPMFoam's plug lift (bed top 190 -> 275 mm
  from 0.35 to 0.5 s, rising at 0.5 m/s at the end); 0.6 s is 0.1 s past that, twice the
  grace of the first window.
- from 0.8 s to the end, fixed at 22:05 UTC on 2026-12-16 (session 8), when DPMFoam's run
  had been restarted from its 0.8 s fields towards 1.0 s and none of its data past 0.75 s had
  been read, and before any cfddem run past 0.75 s. At 0.6-0.75 s DPMFoam's lifted plug was
  falling back (bed top 309 -> 259 mm from 0.65 to 0.75 s) and a void was forming: the start of
  bubbling; 0.8 s leaves 0.05 s after the last change seen, the grace of the first window.

Fixed bed or lifted plug, from Ergun alone (JSON ``fixed_bed_ergun``): the gas lifts the
collapsed bed as a block only if it packed denser than the voidage at which a uniform fixed bed
of all the spheres carries its weight at the inlet velocity (0.507 for the tutorial, 182 mm);
for each run the lowest bed height after ``t_fall``, the Ergun support there and the largest
0.01 s mean of the measured drop.

Perturbed starts (``--perturbed N``; ``--perturbed-dir`` reads an earlier set): from the exact
lattice cfddem's bed jams in columns (cases/goldschmidt/README.md), and one perturbed
realisation is one draw of a chaotic bed. N runs at DPMFoam's DEM step start from the lattice
with every coordinate moved by an independent U(-0.1, 0.1) mm (seeds 1..N; ``PERTURBATION``);
JSON ``perturbed_ensemble`` gives, for the window from the inputs and each late window, every
member's mean pressure drop over the weight, the members' mean, sample standard deviation,
range and standard error, and the same for the wall supports and the closure.

Targets (reported, not tuned): cfddem >= 30x DPMFoam's simulated seconds per CPU hour at its
default DEM step, and the ratio at DPMFoam's DEM step; mean pressure drop within 5 % of the
bed weight per area (2,230 Pa for the tutorial's 24,750 spheres).
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
CASE = ROOT / "cases" / "goldschmidt"
DATA = HERE / "dpmfoam_goldschmidt_data"
TUTORIAL = Path("/usr/share/doc/openfoam-examples/examples/lagrangian/DPMFoam/Goldschmidt")
G = 9.81
EPS_PACKED = 0.4  # packed-bed voidage of the window rule (build.EPS_MF_NOMINAL)
LATE_WINDOWS = (  # (start [s], when it was fixed): the late windows of the module docstring
    (0.4, "fixed at 16:59 UTC 2026-12-16 before the data past 0.362 s (docstring)"),
    (0.6, ("fixed at 19:14 UTC 2026-12-16 before DPMFoam's data past 0.55 s and cfddem's "
           "past 0.5 s were read (docstring)")),
    (0.8, ("fixed at 22:05 UTC 2026-12-16 before DPMFoam's data past 0.75 s and cfddem's "
           "past 0.75 s were read (docstring)")),
)
SPEED_TARGET = 30.0
DP_TOLERANCE = 0.05
STARTUP_WINDOW = 0.035  # s: the first CFD steps, compared with lattice_startup
# DPMFoam's DEM step: dt 2e-5 s over its mean move-collide sub-cycles (3.40 over the first
# 1,082 steps of the 0.3 s run, read before the cfddem runs); 34 cfddem sub-steps of 2e-4 s.
DPM_DT_DEM = 5.8824e-6
# cfddem refuses a DEM step above 2.5 x its automatic one (>= 20 steps per Hertz contact at
# contact.impact_velocity); DPMFoam takes 12 at its fastest particle. To be allowed DPMFoam's
# step the run declares a slower design impact (0.4 m/s: automatic step 2.41e-6 s); that key
# only sets the automatic step, no force.
DPM_OVERRIDES = [f"contact.dt_dem={DPM_DT_DEM}", "contact.impact_velocity=0.4"]
# Perturbed starts (--perturbed N): every coordinate of the tutorial's lattice moved by an
# independent uniform draw in [-PERTURBATION, PERTURBATION] (0.1 mm, 4 % of d: the smallest
# the case README found to buckle the lattice's columns), seeds 1..N, run at DPMFoam's step.
PERTURBATION = 1e-4
# DPMFoam frame (x depth, y across, z up; centred on x = y = 0) -> cfddem's (width, up, depth)
DPM_AXES, DPM_ORIGIN = (1, 2, 0), np.array([-0.0075, -0.075, 0.0])


# ----------------------------------------------------------------------------- inputs
def load_config():
    from cfddem.scenes import load_case

    case_dir, _, _, cfg = load_case(CASE, [])
    return case_dir, cfg


def case_positions(case_dir, cfg, n):
    """The case's bed.positions_file in the DEM frame, read as the scene reads it."""
    from cfddem.bed.build import depth
    from cfddem.bed.initial import file_positions
    from cfddem.bed.schema import SCHEMA
    from cfddem.config.typed import typed

    tc = typed(cfg, SCHEMA)
    return file_positions(case_dir, tc, n, depth(tc))


def averaging_window(case_dir, cfg, end_time: float) -> dict:
    """The window of the module docstring, from the case inputs alone, to ``end_time``."""
    p, dom = cfg["particles"], cfg["domain"]
    n = p["count"]
    x, r = case_positions(case_dir, cfg, n)
    z_top = float(np.max(x[:, 2] + r))
    v_solid = float(np.sum(4.0 / 3.0 * math.pi * r ** 3))
    h0 = v_solid / (dom["width"] * dom["depth"] * (1.0 - EPS_PACKED))
    t_fall = math.sqrt(2.0 * (z_top - h0) / G)
    return {"t0": t_fall, "t1": end_time, "z_top_m": z_top, "h0_m": h0,
            "rule": "t_fall = sqrt(2 (z_top - H_0) / g) to the end; H_0 = N V_p / (W D (1 - "
                    f"{EPS_PACKED}))"}


def ergun_gradient(eps, u, d, rho, mu):
    """Ergun (1952) frictional pressure gradient [Pa/m] at superficial velocity u."""
    return (150.0 * (1.0 - eps) ** 2 * mu * u / (eps ** 3 * d * d)
            + 1.75 * (1.0 - eps) * rho * u * u / (eps ** 3 * d))


def lattice_startup(case_dir, cfg, t_end=STARTUP_WINDOW) -> dict:
    """What the first steps should give, independently of both codes: the Ergun pressure drop
    of the initial lattice at the inlet velocity, (a) uniform at the lattice's mean voidage, and
    (b) as DPMFoam's centroid void fraction sees it: each particle's volume in its 7.5 x 5 x 5
    mm cell (2 x 30 x 90; the lattice puts 2 to 12 centres in a cell), the gas split over the
    60 vertical cell columns so that every column has the same Ergun drop (parallel channels,
    no cross-flow: a lower bound of the drop through a non-uniform bed)."""
    from scipy.optimize import brentq

    p, dom, gas = cfg["particles"], cfg["domain"], cfg["gas"]
    d, rho, mu, u = p["diameter"], gas["rho"], gas["mu"], cfg["inlet"]["velocity"]
    x, r = case_positions(case_dir, cfg, p["count"])  # DEM frame (width, depth, up)
    top = float(np.max(x[:, 2] + r))
    v_p = math.pi / 6.0 * d ** 3
    eps0 = 1.0 - len(x) * v_p / (dom["width"] * dom["depth"] * top)
    uniform = ergun_gradient(eps0, u, d, rho, mu) * top
    ncell = (2, dom["nx"], dom["ny"])
    size = (dom["depth"] / 2, dom["width"] / dom["nx"], dom["height"] / dom["ny"])
    # a lattice plane on the depth-cell face (the tutorial's x = 0) goes to the first cell
    idx = tuple(np.minimum(np.ceil(x[:, k] / size[i] - 1e-9).astype(int) - 1, ncell[i] - 1)
                .clip(0) for i, k in enumerate((1, 0, 2)))
    count = np.zeros(ncell)
    np.add.at(count, idx, 1.0)
    alpha = 1.0 - count * v_p / math.prod(size)
    cols = alpha.reshape(-1, ncell[2])
    dz = size[2]

    def col_dp(c, uc):
        e = c[c < 1.0]
        return float(np.sum(dz * ergun_gradient(e, uc, d, rho, mu)))

    def col_u(c, dp):
        return brentq(lambda uc: col_dp(c, uc) - dp, 1e-9, 100.0)

    dp_par = brentq(lambda dp: np.mean([col_u(c, dp) for c in cols]) - u, 1.0, 1e5)
    inside = alpha[:, :, : int(top / dz)]
    h0 = len(x) * v_p / (dom["width"] * dom["depth"] * (1.0 - EPS_PACKED))
    return {"lattice_voidage": eps0, "lattice_top_m": top, "ergun_dp_uniform_Pa": uniform,
            "ergun_dp_packed_bed_Pa": ergun_gradient(EPS_PACKED, u, d, rho, mu) * h0,
            "dpmfoam_cell_alpha_range": [float(inside.min()), float(inside.max())],
            "ergun_dp_parallel_columns_Pa": dp_par, "window_s": [0.0, t_end]}


def fixed_bed_ergun(cfg, t_from: float, series: dict) -> dict:
    """Whether the gas can lift the bed as a packed block, from Ergun (1952) alone: all N
    spheres as a uniform fixed bed of height h (voidage eps = 1 - N V_p / (W D h)) at the inlet
    velocity carry ``ergun_gradient(eps) h`` / weight of their weight; above 1 the block lifts,
    below it rests on the distributor. ``eps_lift`` / ``h_lift_m``: where that ratio is 1.
    ``series`` maps a run's name to (t, h, t_dp, dp): bed height and pressure drop against
    time; per run, from ``t_from`` on, the lowest bed height (the densest the collapsed bed
    got), the Ergun ratio there, and the largest 0.01 s mean of the measured drop over the
    weight, to set beside it."""
    from scipy.optimize import brentq

    p, dom, gas = cfg["particles"], cfg["domain"], cfg["gas"]
    d, u = p["diameter"], cfg["inlet"]["velocity"]
    v_s = p["count"] * math.pi / 6.0 * d ** 3
    area = dom["width"] * dom["depth"]
    weight = bed_weight(cfg)

    def support(h):
        eps = 1.0 - v_s / (area * h)
        return ergun_gradient(eps, u, d, gas["rho"], gas["mu"]) * h / weight

    h_lift = brentq(lambda h: support(h) - 1.0, 1.01 * v_s / area, 10.0)
    out = {"eps_lift": 1.0 - v_s / (area * h_lift), "h_lift_m": h_lift, "runs": {}}
    for name, (t, h, t_dp, dp) in series.items():
        sel = t >= t_from
        if not np.any(sel) or len(t_dp) < 2:
            continue
        k = int(np.argmin(np.where(sel, h, np.inf)))
        n = max(1, round(0.01 / float(np.median(np.diff(t_dp)))))
        run_mean = np.convolve(dp, np.ones(n) / n, mode="valid")
        late = t_dp[n - 1:] >= t_from
        out["runs"][name] = {
            "t_of_lowest_s": float(t[k]), "bed_height_lowest_m": float(h[k]),
            "voidage_at_lowest": 1.0 - v_s / (area * float(h[k])),
            "ergun_support_at_lowest": support(float(h[k])),
            "dp_max_0.01s_mean_over_weight": float(np.max(run_mean[late])) / weight
            if np.any(late) else None}
    return out


def bed_weight(cfg) -> float:
    """Bed weight per distributor area [Pa] (buoyancy 0.05 %: left out, as DPMFoam has none)."""
    p, dom = cfg["particles"], cfg["domain"]
    m = p["count"] * p["rho_p"] * math.pi / 6.0 * p["diameter"] ** 3
    return m * G / (dom["width"] * dom["depth"])


def bed_height(up: np.ndarray, r: np.ndarray) -> float:
    """Height below which 99 % of the particle tops lie [m] (cfddem.bed.monitors.bed_height)."""
    return float(np.percentile(up + r, 99.0))


def _mean_to(d, t_end) -> float:
    """Mean pressure drop of a series over (0, t_end] s."""
    sel = (d["t"] > 0.0) & (d["t"] <= t_end)
    return float(np.mean(d["dp"][sel]))


def late_windows(end_time, dpm, runs, extras, weight) -> list[dict]:
    """Mean pressure drop of every run over each late window (module docstring), each run cut
    at its own end; None for a run that ends before the window starts."""
    def stats(d, t0):
        t1 = min(end_time, float(d["t"][-1]))
        if t1 <= t0:
            return None
        win = {"t0": t0, "t1": t1}
        return {"t1": t1, **window_stats(d["t"], d["dp"], win, weight),
                **wall_stats(d, win, weight)}

    return [{"t0": t0, "rule": rule, "dpmfoam": stats(dpm, t0),
             **{f"cfddem_{name}": stats(d, t0) for name, _, d in runs},
             **{label: stats(d, t0) for label, d in extras}}
            for t0, rule in LATE_WINDOWS if t0 < end_time]


def window_stats(t, dp, win, weight) -> dict:
    sel = (t >= win["t0"]) & (t <= win["t1"] + 1e-12)
    m = float(np.mean(dp[sel]))
    return {"dp_mean_Pa": m, "dp_sd_Pa": float(np.std(dp[sel])), "samples": int(sel.sum()),
            "dp_mean_over_weight": m / weight, "within_5pct": abs(m / weight - 1) <= DP_TOLERANCE}


# ----------------------------------------------------------------------------- cfddem
def run_cfddem(out: Path, end_time: float, threads: int, overrides: list[str]) -> Path:
    """``cfddem run cases/goldschmidt`` in a child process; writes ``out/cpu.json`` (the
    caller warms numba's cache first: :func:`warm_up`)."""
    env = {**os.environ, "NUMBA_NUM_THREADS": str(threads), "OPENBLAS_NUM_THREADS": "1",
           "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    cmd = [sys.executable, "-m", "cfddem.cli", "run", str(CASE), "--out", str(out), "--set",
           f"run.end_time={end_time}", "--set", "run.progress=false"]
    for o in overrides:
        cmd += ["--set", o]
    print("running:", " ".join(cmd), file=sys.stderr)
    r0, load0, w0 = resource.getrusage(resource.RUSAGE_CHILDREN), os.getloadavg(), time.time()
    subprocess.run(cmd, check=True, env=env)
    r1, load1, w1 = resource.getrusage(resource.RUSAGE_CHILDREN), os.getloadavg(), time.time()
    cpu = {"wall_s": w1 - w0, "user_s": r1.ru_utime - r0.ru_utime,
           "sys_s": r1.ru_stime - r0.ru_stime, "threads": threads,
           "load_avg_start": load0[0], "load_avg_end": load1[0], "measured_by": "getrusage"}
    (out / "cpu.json").write_text(json.dumps(cpu, indent=1))
    return out


def warm_up(out: Path, threads: int) -> dict:
    """One CFD step of the case, so that the timed runs load compiled kernels (its CPU time,
    compilation included when the cache was cold, is reported apart)."""
    run_cfddem(out, 2e-4, threads, [])
    return json.loads((out / "cpu.json").read_text())


def perturbed_positions(case_dir, cfg, seed: int, folder: Path) -> Path:
    """The case's positions file with every coordinate moved by U(-PERTURBATION,
    PERTURBATION) (generator seed ``seed``), written as ``folder/positions_seed<seed>.npz``
    in the file's own frame (radii kept when the file has them)."""
    from cfddem.io.positions import read_positions

    raw, radius = read_positions(Path(case_dir) / cfg["bed"]["positions_file"])
    moved = raw + np.random.default_rng(seed).uniform(-PERTURBATION, PERTURBATION, raw.shape)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"positions_seed{seed}.npz"
    extra = {} if radius is None else {"radius": radius}
    np.savez_compressed(path, positions=moved, **extra)
    return path


PERTURBED_RUN = "perturbed_seed"  # run folder of seed k: PERTURBED_RUN + str(k)


def run_perturbed(case_dir, cfg, out: Path, seeds, end_time: float, threads: int) -> list[Path]:
    """One cfddem run at DPMFoam's DEM step from each seed's perturbed lattice
    (``out/perturbed_seed<seed>``)."""
    runs = []
    for seed in seeds:
        pos = perturbed_positions(case_dir, cfg, seed, out / "perturbed_positions")
        runs.append(run_cfddem(out / f"{PERTURBED_RUN}{seed}", end_time, threads,
                               DPM_OVERRIDES + [f"bed.positions_file={pos}"]))
    return runs


def perturbed_runs_in(folder: Path) -> list[Path]:
    """The run folders :func:`run_perturbed` wrote into ``folder``, in seed order."""
    return sorted(folder.glob(f"{PERTURBED_RUN}*"),
                  key=lambda f: int(f.name.removeprefix(PERTURBED_RUN)))


def read_monitor_run(folder: Path) -> dict:
    """Pressure drop, bed height, wall supports and the final particles of a cfddem output
    folder read for plotting and window statistics (no speed figures)."""
    from cfddem.io.records import read_monitors

    mon = read_monitors(Path(folder) / "monitors.csv")
    d = {"t": mon["time"], "dp": mon["dp_bed"], "h": mon["bed_height"], "folder": str(folder)}
    if "wall_side_support" in mon:
        d.update(side=mon["wall_side_support"], floor=mon["wall_floor_support"])
    vtus = list(Path(folder).glob("particles_*.vtu"))
    if vtus:
        import meshio

        mesh = meshio.read(max(vtus))
        d["pos"] = mesh.points[:, :2].astype(np.float32)
        d["speed"] = np.linalg.norm(mesh.point_data["velocity"], axis=1).astype(np.float32)
    return d


def ensemble_stats(members: list[dict], windows: list[dict], weight: float) -> dict:
    """Mean and spread over the perturbed realisations: per window the members' mean pressure
    drop over the weight (each member's window mean), their mean, sample standard deviation
    (ddof 1), range, and the standard error of the mean; wall supports and closure alike; the
    final bed heights, and the highest bed after the first window's start and when it was
    reached. A member that ends before a window's end is cut at its own end."""
    def spread(vals):
        v = np.asarray(vals, dtype=float)
        sd = float(np.std(v, ddof=1)) if len(v) > 1 else float("nan")
        return {"members": v.tolist(), "mean": float(np.mean(v)), "sd": sd,
                "min": float(np.min(v)), "max": float(np.max(v)),
                "sem": sd / math.sqrt(len(v)) if len(v) > 1 else float("nan")}

    late = [m["t"] >= windows[0]["t0"] for m in members]  # after the collapse (t_fall)
    peak = [int(np.argmax(np.where(sel, m["h"], -np.inf))) for m, sel in zip(members, late,
                                                                              strict=True)]
    out = {"n": len(members), "amplitude_m": PERTURBATION,
           "folders": [m["folder"] for m in members],
           "bed_height_final_m": spread([float(m["h"][-1]) for m in members]),
           "bed_height_peak_m": spread([float(m["h"][k]) for m, k in zip(members, peak,
                                                                          strict=True)]),
           "t_of_peak_s": spread([float(m["t"][k]) for m, k in zip(members, peak, strict=True)]),
           "windows": []}
    for w in windows:
        rows = []
        for m in members:
            t1 = min(w["t1"], float(m["t"][-1]))
            if t1 > w["t0"]:
                cut = {"t0": w["t0"], "t1": t1}
                rows.append({**window_stats(m["t"], m["dp"], cut, weight),
                             **wall_stats(m, cut, weight)})
        entry = {"t0": w["t0"], "t1": w["t1"], "members_in_window": len(rows)}
        if rows:
            for key in ("dp_mean_over_weight", "wall_side_over_weight", "wall_floor_over_weight",
                        "dp_plus_walls_over_weight"):
                if key in rows[0]:
                    entry[key] = spread([r[key] for r in rows])
            entry["members_within_5pct"] = sum(r["within_5pct"] for r in rows)
        out["windows"].append(entry)
    return out


def read_cfddem(out: Path) -> dict:
    """Run figures (summary.json, cpu.json), monitor series and the final particles of a
    cfddem output folder (:func:`read_monitor_run`)."""
    return {**read_monitor_run(out), "summary": json.loads((out / "summary.json").read_text()),
            "cpu": json.loads((out / "cpu.json").read_text())}


def cfddem_figures(d: dict, win: dict, weight: float, span: dict) -> dict:
    """Figures of one cfddem run; CPU without numba compilation (``compile_cpu_s`` of cpu.json:
    0 when the run found a warm cache), statistics over the window and over ``span`` (the
    window cut at DPMFoam's end time when its run is shorter)."""
    s, cpu = d["summary"], d["cpu"]
    cpu_s = cpu["user_s"] + cpu["sys_s"] - cpu.get("compile_cpu_s", 0.0)
    out = {"status": s["status"], "end_time_s": s["time"], "cfd_steps": s["steps"],
           "dt_cfd_s": s["dt_cfd"], "dem_substeps": s["dem_substeps"], "dt_dem_s": s["dt_dem"],
           "dem_steps": s["steps"] * s["dem_substeps"], "cpu_s": cpu_s, "wall_s": cpu["wall_s"],
           "threads": cpu["threads"], "sim_s_per_cpu_hour": 3600.0 * s["time"] / cpu_s,
           "cpu_s_process": cpu["user_s"] + cpu["sys_s"],
           "compile_cpu_s_excluded": cpu.get("compile_cpu_s", 0.0),
           "compile_note": cpu.get("compile_note", ""),
           "run_wall_s": s["wall_s"], "warmup_s": s["warmup_s"], "dem_s": s["dem_s"],
           "cfd_s": s["cfd_s"], "coupling_s": s["coupling_s"],
           "load_avg": [cpu.get("load_avg_start"), cpu.get("load_avg_end")],
           "cpu_measured_by": cpu.get("measured_by"),
           "bed_height_final_m": float(d["h"][-1]),
           "bed_height_window_mean_m": float(np.mean(d["h"][d["t"] >= win["t0"]])),
           "dp_final_Pa": float(d["dp"][-1])}
    out.update(window_stats(d["t"], d["dp"], win, weight))
    out.update(wall_stats(d, win, weight))
    out["over_dpmfoam_span"] = {"t1": span["t1"], **window_stats(d["t"], d["dp"], span, weight),
                                **wall_stats(d, span, weight)}
    return out


def wall_stats(d: dict, win: dict, weight: float) -> dict:
    """Window means of cfddem's wall-support monitors over the bed weight, and the closure
    (dp + side walls + floor) / weight (1 up to the particles' mean acceleration); empty for a
    run without those monitors."""
    if "side" not in d:
        return {}
    sel = (d["t"] >= win["t0"]) & (d["t"] <= win["t1"] + 1e-12)
    side, floor = float(np.mean(d["side"][sel])), float(np.mean(d["floor"][sel]))
    return {"wall_side_over_weight": side / weight, "wall_floor_over_weight": floor / weight,
            "dp_plus_walls_over_weight": (float(np.mean(d["dp"][sel])) + side + floor) / weight}


# ----------------------------------------------------------------------------- DPMFoam
def run_dpmfoam(end_time: float) -> Path:
    """Run the tutorial in a kept temporary folder (module docstring); returns the folder."""
    if shutil.which("DPMFoam") is None or not TUTORIAL.is_dir():
        raise SystemExit("--run-dpmfoam: DPMFoam or the openfoam-examples tutorial is not "
                         "installed (Debian: apt-get install openfoam openfoam-examples)")
    work = Path(tempfile.mkdtemp(prefix="goldschmidt."))
    shutil.copytree(TUTORIAL, work, dirs_exist_ok=True)
    gz = work / "constant" / "kinematicCloudPositions.gz"
    (work / "constant" / "kinematicCloudPositions").write_bytes(gzip.decompress(gz.read_bytes()))
    gz.unlink()
    ctl = work / "system" / "controlDict"
    text = ctl.read_text()
    for key, val in (("endTime", end_time), ("writeInterval", end_time),
                     ("writeFormat", "ascii")):
        text = re.sub(rf"^{key}\s+.*;", f"{key} {val};", text, flags=re.MULTILINE)
    text = text.rstrip().rsplit("\n", 1)[0] + """
functions
{
    pBottom
    {
        type surfaceFieldValue; libs ("libfieldFunctionObjects.so");
        writeControl timeStep; writeInterval 1; log false; writeFields false;
        regionType patch; name bottom; operation areaAverage; fields (p);
    }
}
"""
    ctl.write_text(text)
    env = {**os.environ, "WM_PROJECT_DIR": os.environ.get("WM_PROJECT_DIR",
                                                          "/usr/share/openfoam")}
    with open(work / "log.blockMesh", "w") as f:
        subprocess.run(["blockMesh"], cwd=work, stdout=f, stderr=subprocess.STDOUT, check=True,
                       env=env)
    t0 = time.time()
    with open(work / "log.DPMFoam", "w") as f:
        subprocess.run(["DPMFoam"], cwd=work, stdout=f, stderr=subprocess.STDOUT, check=True,
                       env=env)
    (work / "wall.json").write_text(json.dumps({"wall_s": time.time() - t0}))
    print(f"DPMFoam case kept in {work}", file=sys.stderr)
    return work


def _foam_vectors(path: Path) -> np.ndarray:
    """The leading (a b c) of every entry of an ASCII lagrangian field (positions: '(x y z)
    celli'; U: '(u v w)')."""
    text = path.read_text()
    body = text[text.index("(", text.index("}")):]  # after the FoamFile header
    num = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
    rows = re.findall(rf"\(\s*({num})\s+({num})\s+({num})\s*\)", body)
    return np.array(rows, dtype=np.float64)


def _log_segments(work: Path) -> list[tuple[float, str]]:
    """``(first time step, text)`` of the solver logs of a kept folder in run order:
    ``log.DPMFoam``, then the logs of runs continued from a written time
    (``log.DPMFoam.restart*``, OpenFOAM's ``startFrom latestTime``)."""
    logs = [work / "log.DPMFoam", *work.glob("log.DPMFoam.restart*")]
    texts = [f.read_text() for f in logs if f.is_file()]
    first = [float(re.search(r"^Time = ([0-9.eE+-]+)", t, re.MULTILINE).group(1))
             for t in texts]
    return sorted(zip(first, texts))


def _pressure_rows(work: Path) -> np.ndarray:
    """(time, bottom-patch mean kinematic p) of every step, over all run segments (one
    ``postProcessing/pBottom/<start time>/`` folder each; a segment's steps past the next
    segment's start are dropped, as are its log's in :func:`extract_dpmfoam`)."""
    files = sorted(work.glob("postProcessing/pBottom/*/surfaceFieldValue.dat"),
                   key=lambda f: float(f.parent.name))
    ends = [float(f.parent.name) for f in files[1:]] + [math.inf]  # the next segment's start
    rows = []
    for f, end in zip(files, ends):  # a segment may run on past the write the next one uses
        for line in f.read_text().splitlines():
            if line.strip() and not line.startswith("#"):
                t, p = (float(x) for x in line.split()[:2])
                if t <= end + 1e-12:
                    rows.append((t, p))
    return np.array(rows, dtype=np.float64)


def extract_dpmfoam(work: Path, rho: float, height: float) -> dict:
    """Log figures, the pressure series and the final particles of a kept DPMFoam folder.

    A run continued from a written time (``startFrom latestTime``) adds a log and a pressure
    folder per segment: steps and sub-cycles are concatenated, CPU and clock times summed
    (each segment's ``ExecutionTime`` starts at 0). The continued segment starts from the
    fields and particles as written (``writePrecision`` 6 digits): a perturbation of the
    chaotic bed of relative size 1e-6, not a bit-exact continuation."""
    segments = _log_segments(work)
    times, subs, cpu, clock, parcels, per_segment = [], [], 0.0, 0.0, [], []
    for k, (_, log) in enumerate(segments):
        t_k = [float(t) for t in re.findall(r"^Time = ([0-9.eE+-]+)", log, re.MULTILINE)]
        s_k = [int(s) for s in re.findall(r"(\d+) move-collide subCycles", log)]
        c_k = [float(s) for s in re.findall(r"ExecutionTime = ([0-9.eE+-]+) s", log)]
        w_k = [float(s) for s in re.findall(r"ClockTime = ([0-9.eE+-]+) s", log)]
        n_k = min(len(t_k), len(c_k))  # a running log may end inside a step
        if k + 1 < len(segments):  # stopped after the write the next segment starts from
            n_k = sum(1 for t in t_k[:n_k] if t < segments[k + 1][0] - 1e-12)
        t_prev = times[-1] if times else 0.0
        times += t_k[:n_k]
        subs += s_k[:n_k]
        cpu += c_k[n_k - 1]
        per_segment.append({"t0_s": t_prev, "t1_s": t_k[n_k - 1], "steps": n_k,
                            "dem_steps": int(sum(s_k[:n_k])), "cpu_s": c_k[n_k - 1],
                            "mean_subcycles": sum(s_k[:n_k]) / n_k,
                            "sim_s_per_cpu_hour": 3600.0 * (t_k[n_k - 1] - t_prev)
                            / c_k[n_k - 1]})
        clock += w_k[n_k - 1]
        parcels += [int(s) for s in re.findall(r"Current number of parcels\s*=\s*(\d+)", log)]
    dt = float(re.search(r"^deltaT\s+([0-9.eE+-]+);",
                         (work / "system" / "controlDict").read_text(), re.MULTILINE).group(1))
    rows = _pressure_rows(work)
    ctl = (work / "system" / "controlDict").read_text()
    end = float(re.search(r"^endTime\s+([0-9.eE+-]+);", ctl, re.MULTILINE).group(1))
    tdirs = sorted((d for d in work.iterdir() if re.fullmatch(r"[0-9.eE+-]+", d.name)
                    and (d / "lagrangian" / "kinematicCloud" / "positions").is_file()),
                   key=lambda d: float(d.name))
    last, q, u = None, np.zeros((0, 3)), np.zeros((0, 3))
    if tdirs:  # a run still going may have written no particles yet
        last = tdirs[-1]
        cloud = last / "lagrangian" / "kinematicCloud"
        pos, u = _foam_vectors(cloud / "positions"), _foam_vectors(cloud / "U")
        if not len(pos) == len(u) == parcels[-1]:
            raise SystemExit(f"--dpmfoam-dir: {cloud} holds {len(pos)} positions and {len(u)} "
                             f"velocities for {parcels[-1]} parcels")
        q = pos[:, DPM_AXES] - DPM_ORIGIN[list(DPM_AXES)]  # (width, up, depth)
    # the up coordinate of the particles at every written time, for the bed height
    up_written = [(float(d.name), _foam_vectors(d / "lagrangian" / "kinematicCloud" /
                                                "positions")[:, DPM_AXES[1]]) for d in tdirs]
    wall = json.loads((work / "wall.json").read_text())["wall_s"] if \
        (work / "wall.json").is_file() else None
    hist = {str(k): subs.count(k) for k in sorted(set(subs))}
    n_log = len(times)
    return {"log": {"steps": n_log, "end_time_s": times[-1], "dt_cfd_s": dt,
                    "complete": abs(times[-1] - end) < 0.5 * dt, "endTime_s": end,
                    "segments": len(segments), "per_segment": per_segment,
                    "subcycles_histogram": hist, "dem_steps": int(sum(subs)),
                    "cpu_s": cpu, "clock_s": clock, "wall_s": wall,
                    "n_particles": parcels[-1],
                    "final_time_dir": last.name if last is not None else None,
                    "particles_time_s": float(last.name) if last is not None else None},
            "t": rows[: n_log, 0], "dp": rho * rows[: n_log, 1] - rho * G * height,
            "pos": q[:, :2].astype(np.float32),
            "speed": np.linalg.norm(u, axis=1).astype(np.float32),
            "written_t": np.array([t for t, _ in up_written]),
            "written_up": np.array([z for _, z in up_written], dtype=np.float32)}


def save_dpmfoam_data(d: dict, source: str) -> None:
    DATA.mkdir(exist_ok=True)
    np.savez_compressed(DATA / "dpmfoam_series_and_particles.npz", t=d["t"], dp=d["dp"],
                        pos=d["pos"], speed=d["speed"], written_t=d["written_t"],
                        written_up=d["written_up"])
    (DATA / "dpmfoam_log.json").write_text(json.dumps({**d["log"], "source": source},
                                                      indent=1))


def load_dpmfoam_data() -> dict:
    with np.load(DATA / "dpmfoam_series_and_particles.npz") as z:
        d = {k: z[k] for k in z.files}
    d["log"] = json.loads((DATA / "dpmfoam_log.json").read_text())
    return d


def save_cfddem_data(name: str, d: dict) -> None:
    DATA.mkdir(exist_ok=True)
    walls = {k: d[k] for k in ("side", "floor") if k in d}
    np.savez_compressed(DATA / f"cfddem_{name}.npz", t=d["t"], dp=d["dp"], h=d["h"],
                        pos=d["pos"], speed=d["speed"], **walls)


def dpmfoam_figures(d: dict, win: dict, weight: float, r: float) -> dict:
    lg = d["log"]
    out = {"end_time_s": lg["end_time_s"], "cfd_steps": lg["steps"], "dt_cfd_s": lg["dt_cfd_s"],
           "dem_steps": lg["dem_steps"], "subcycles_histogram": lg["subcycles_histogram"],
           "mean_dt_dem_s": lg["end_time_s"] / lg["dem_steps"], "cpu_s": lg["cpu_s"],
           "clock_s": lg["clock_s"], "wall_s": lg.get("wall_s"),
           "sim_s_per_cpu_hour": 3600.0 * lg["end_time_s"] / lg["cpu_s"],
           "per_run_segment": lg.get("per_segment"),
           "n_particles": lg["n_particles"],
           "complete": lg.get("complete"), "bed_height_final_m": d["h_final"],
           "bed_height_at_written_times_m": {f"{t:g}": float(h) for t, h in
                                             zip(d["written_t"], d["h_written"])},
           "dp_final_Pa": float(d["dp"][-1])}
    out.update(window_stats(d["t"], d["dp"], win, weight))
    return out


# ----------------------------------------------------------------------------- figures
def plot_series(path, runs, dpm, win, weight, members=()):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for k, m in enumerate(members):  # the perturbed realisations, thin, over the exact lattice
        lab = f"cfddem, {len(members)} perturbed starts" if k == 0 else None
        a.plot(m["t"], m["dp"], lw=0.7, color="tab:purple", alpha=0.7, label=lab, zorder=3)
        b.plot(m["t"], 1e3 * m["h"], lw=0.7, color="tab:purple", alpha=0.7, label=lab,
               zorder=3)
    a.plot(dpm["t"], dpm["dp"], lw=0.6, color="k", label="DPMFoam v1912 (every step)")
    colours = ["tab:red", "tab:blue", "tab:green", "tab:orange"]
    for (label, d), c in zip(runs, colours, strict=False):
        a.plot(d["t"], d["dp"], lw=0.8, color=c, label=f"cfddem, {label}")
        b.plot(d["t"], 1e3 * d["h"], lw=0.8, color=c, label=f"cfddem, {label}")
    if len(dpm["h_written"]):
        b.plot(dpm["written_t"], 1e3 * dpm["h_written"], "ko",
               label="DPMFoam (written particles)")
    if len(dpm["t"]) > 1:  # DPMFoam's every-step signal is noisy: its 0.01 s running mean
        k = max(1, round(0.01 / float(np.median(np.diff(dpm["t"])))))
        a.plot(dpm["t"][k - 1:], np.convolve(dpm["dp"], np.ones(k) / k, mode="valid"), lw=1.2,
               color="0.45", label="DPMFoam, 0.01 s running mean")
    t_end = max(float(dpm["t"][-1]), *(float(d["t"][-1]) for _, d in runs))
    for ax in (a, b):
        ax.axvspan(win["t0"], win["t1"], color="0.9", zorder=0)
        for t0, _ in LATE_WINDOWS:
            if t0 < t_end:
                ax.axvline(t0, color="0.3", ls=":", lw=0.9)
    a.axhline(weight, color="0.4", ls="--", lw=0.8, label=f"bed weight {weight:.0f} Pa")
    a.set_ylim(0, 2.8 * weight)
    a.set_ylabel("pressure drop [Pa]")
    a.legend(fontsize=7, loc="upper right")
    b.set_ylabel("bed height (99 % of tops) [mm]")
    b.set_xlabel("time [s] (shaded: averaging window, fixed from the inputs; "
                 "dotted: late windows' starts)")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plot_snapshots(path, panels, r, width, height):
    vmax = max(float(np.percentile(p["speed"], 99)) for _, p in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(2.6 * len(panels) + 1, 6.5), sharey=True)
    for ax, (title, p) in zip(axes, panels, strict=True):
        sc = ax.scatter(p["pos"][:, 0], p["pos"][:, 1], s=0.8, c=p["speed"], cmap="viridis",
                        vmin=0.0, vmax=vmax, linewidths=0)
        ax.set_xlim(0, width)
        ax.set_ylim(0, height)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=7)
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("height [m]")
    fig.colorbar(sc, ax=list(axes), label="particle speed [m/s]", shrink=0.8)
    fig.savefig(path, dpi=130)
    plt.close(fig)


# ----------------------------------------------------------------------------- main
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--end-time", type=float, default=0.3, help="simulated time [s]")
    ap.add_argument("--threads", type=int, default=1, help="numba threads of the cfddem runs")
    ap.add_argument("--run-dpmfoam", action="store_true", help="run DPMFoam (needs OpenFOAM)")
    ap.add_argument("--dpmfoam-dir", type=Path, help="kept DPMFoam case folder to read "
                    "(and copy into dpmfoam_goldschmidt_data/)")
    ap.add_argument("--cfddem-dir", type=Path, help="earlier cfddem output (default DEM step)")
    ap.add_argument("--cfddem-dpm-dir", type=Path, help="earlier cfddem output at DPMFoam's "
                    "DEM step")
    ap.add_argument("--extra", action="append", default=[], metavar="LABEL=DIR",
                    help="another cfddem output folder of this case to plot and summarise "
                    "beside the two (e.g. a run from perturbed positions); repeatable")
    ap.add_argument("--perturbed", type=int, default=0, metavar="N",
                    help="also run N realisations from the lattice perturbed by +-0.1 mm "
                    "(seeds 1..N, DPMFoam's DEM step) and report their mean and spread")
    ap.add_argument("--perturbed-dir", type=Path, help="read the perturbed_seed* folders of "
                    "an earlier --perturbed run from this folder instead of running them")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "dpmfoam_goldschmidt",
                    help="where the cfddem runs write")
    ap.add_argument("--json", type=Path, default=HERE / "dpmfoam_goldschmidt.json")
    a = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    case_dir, cfg = load_config()
    win = averaging_window(case_dir, cfg, a.end_time)
    startup = lattice_startup(case_dir, cfg)
    weight = bed_weight(cfg)
    load_start = os.getloadavg()
    # DPMFoam: run, read a kept folder, or the committed copy
    if a.run_dpmfoam:
        a.dpmfoam_dir = run_dpmfoam(a.end_time)
    if a.dpmfoam_dir is not None:
        dpm = extract_dpmfoam(a.dpmfoam_dir, cfg["gas"]["rho"], cfg["domain"]["height"])
        save_dpmfoam_data(dpm, f"kept DPMFoam folder {a.dpmfoam_dir}")
    dpm = load_dpmfoam_data()
    if abs(dpm["log"]["end_time_s"] - a.end_time) > 1e-9:
        print(f"note: DPMFoam ran to {dpm['log']['end_time_s']:g} s, cfddem to {a.end_time:g} s",
              file=sys.stderr)
    r = 0.5 * cfg["particles"]["diameter"]
    dpm["h_final"] = (bed_height(dpm["pos"][:, 1].astype(np.float64), np.full(len(dpm["pos"]), r))
                      if len(dpm["pos"]) else None)
    if "written_t" not in dpm:  # data extracted before the heights were kept
        dpm["written_t"] = np.zeros(0)
        dpm["written_up"] = np.zeros((0, 0))
    dpm["h_written"] = np.array([bed_height(z.astype(np.float64), np.full(len(z), r))
                                 for z in dpm["written_up"]])
    # cfddem: the default DEM step and DPMFoam's
    runs, warm = [], None
    if a.cfddem_dir is None or a.cfddem_dpm_dir is None:
        warm = warm_up(a.out / "warm_up", a.threads)
    for name, label, given, overrides in (
            ("default", "default DEM step", a.cfddem_dir, []),
            ("dpmfoam_dem_step", "DPMFoam's DEM step", a.cfddem_dpm_dir, DPM_OVERRIDES)):
        out = given if given is not None else run_cfddem(a.out / name, a.end_time, a.threads,
                                                         overrides)
        d = read_cfddem(out)
        save_cfddem_data(name, d)
        runs.append((name, label, d))
    extras = []
    for item in a.extra:
        label, _, folder = item.partition("=")
        extras.append((label, read_monitor_run(Path(folder))))
    if a.perturbed_dir is not None:
        folders = perturbed_runs_in(a.perturbed_dir)
    else:
        folders = run_perturbed(case_dir, cfg, a.out, range(1, a.perturbed + 1), a.end_time,
                                a.threads) if a.perturbed else []
    members = [read_monitor_run(f) for f in folders]
    span = dict(win, t1=min(win["t1"], dpm["log"]["end_time_s"]))
    figs = {name: cfddem_figures(d, win, weight, span) for name, _, d in runs}
    dpm_figs = dpmfoam_figures(dpm, span, weight, r)
    speed = {name: f["sim_s_per_cpu_hour"] / dpm_figs["sim_s_per_cpu_hour"]
             for name, f in figs.items()}
    # cfddem at exactly DPMFoam's DEM resolution: CPU = A + B x (DEM steps) through the two runs
    # (same CFD steps), at DPMFoam's DEM steps per simulated second
    f0, f1 = figs["default"], figs["dpmfoam_dem_step"]
    n_dpm = dpm_figs["dem_steps"] / dpm_figs["end_time_s"] * f0["end_time_s"]
    if f0["dem_steps"] != f1["dem_steps"] and f0["end_time_s"] == f1["end_time_s"]:
        slope = (f0["cpu_s"] - f1["cpu_s"]) / (f0["dem_steps"] - f1["dem_steps"])
        cpu_at = f1["cpu_s"] + slope * (n_dpm - f1["dem_steps"])
        rate_at = 3600.0 * f0["end_time_s"] / cpu_at
        speed["at_dpmfoam_mean_dem_step_interpolated"] = rate_at / dpm_figs["sim_s_per_cpu_hour"]
        interp = {"dem_steps": n_dpm, "cpu_s": cpu_at, "cpu_s_per_dem_step": slope,
                  "sim_s_per_cpu_hour": rate_at}
    else:
        interp = None
    result = {
        "case": "cases/goldschmidt vs OpenFOAM v1912 DPMFoam tutorial lagrangian/DPMFoam/"
                "Goldschmidt", "end_time_s": a.end_time, "bed_weight_per_area_Pa": weight,
        "window": win, "window_common_to_both": span,
        "machine": {"cores": os.cpu_count(), "load_avg_script_start": load_start,
                    "load_avg_script_end": os.getloadavg()},
        "cfddem": figs, "dpmfoam": dpm_figs,
        "speed_ratio_cfddem_over_dpmfoam": speed,
        "dem_step_ratio_dpmfoam_over_cfddem": {name: dpm_figs["mean_dt_dem_s"] / f["dt_dem_s"]
                                               for name, f in figs.items()},
        "cfddem_at_dpmfoam_mean_dem_step": interp,
        "cfddem_extra_runs": {label: {"folder": d["folder"], "end_time_s": float(d["t"][-1]),
                                      "bed_height_final_m": float(d["h"][-1]),
                                      "over_window": {**window_stats(d["t"], d["dp"], w_e, weight),
                                                      **wall_stats(d, w_e, weight)},
                                      "over_dpmfoam_span": {
                                          **window_stats(d["t"], d["dp"], span, weight),
                                          **wall_stats(d, span, weight)}}
                              for label, d in extras
                              for w_e in [dict(win, t1=min(win["t1"], float(d["t"][-1])))]},
        "late_windows": late_windows(a.end_time, dpm, runs, extras, weight),
        "fixed_bed_ergun": fixed_bed_ergun(cfg, win["t0"], {
            "dpmfoam (written particles only)": (dpm["written_t"], dpm["h_written"], dpm["t"],
                                                 dpm["dp"]),
            **{f"cfddem_{name}": (d["t"], d["h"], d["t"], d["dp"]) for name, _, d in runs},
            **{label: (d["t"], d["h"], d["t"], d["dp"]) for label, d in extras},
            **{f"perturbed seed {k + 1}": (m["t"], m["h"], m["t"], m["dp"])
               for k, m in enumerate(members)}}),
        "perturbed_ensemble": ensemble_stats(
            members, [span] + [{"t0": t0, "t1": a.end_time} for t0, _ in LATE_WINDOWS
                               if t0 < a.end_time], weight) if members else None,
        "startup": {**startup, "dpmfoam_dp_mean_Pa": _mean_to(dpm, STARTUP_WINDOW),
                    **{f"cfddem_{name}_dp_mean_Pa": _mean_to(d, STARTUP_WINDOW)
                       for name, _, d in runs}},
        "targets": {"speed_30x_at_default": speed["default"] >= SPEED_TARGET,
                    "dp_within_5pct": {"dpmfoam": dpm_figs["within_5pct"],
                                       **{k: f["within_5pct"] for k, f in figs.items()}}},
        "dpmfoam_source": dpm["log"].get("source"), "cfddem_warm_up_run": warm,
    }
    a.json.write_text(json.dumps(result, indent=1))
    plot_series(HERE / "dpmfoam_goldschmidt.png", [(lbl, d) for _, lbl, d in runs] + extras,
                dpm, win, weight, members)
    panels = [(f"cfddem, {lbl}\nt = {d['summary']['time']:.3g} s", d) for _, lbl, d in runs]
    panels += [(f"cfddem, {label}\nt = {d['t'][-1]:.3g} s".replace(", DPMFoam's DEM step", ""),
                d) for label, d in extras if "pos" in d]
    if members and "pos" in members[0]:
        panels.append((f"cfddem, perturbed seed 1\nt = {members[0]['t'][-1]:.3g} s",
                       members[0]))
    if len(dpm["pos"]):
        t_p = dpm["log"].get("particles_time_s") or dpm["log"]["end_time_s"]
        panels.append((f"DPMFoam v1912\nt = {t_p:.3g} s", dpm))
    plot_snapshots(HERE / "dpmfoam_goldschmidt_snapshot.png", panels, r,
                   cfg["domain"]["width"], cfg["domain"]["height"])
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
