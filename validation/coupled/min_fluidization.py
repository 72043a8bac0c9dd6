"""Minimum fluidization: pressure drop against superficial velocity, up and down ramps.

``python validation/coupled/min_fluidization.py --json`` runs ``cases/min_fluidization`` and
prints one JSON line (u_mf, u_mf_ergun, u_mf_wen_yu, plateau_dp, bed_weight_per_area, SI, with
pass/fail); it also writes min_fluidization.json and min_fluidization.png.

Definitions (stated, not tuned):
- bed weight per area W = sum (m_p - rho_f V_p) g / (width depth) (buoyant weight);
- plateau_dp = mean frictional pressure drop over the hold at the top velocity;
- packed voidage eps_packed = mean cell void fraction of the settled bed over the cell rows whose
  top lies below 80 % of the bed height (the surface row is excluded);
- u_mf from the curve: the down ramp (defluidization, the usual choice) in its packed part
  (dp < 0.7 plateau) is fitted with dp = a U + b U^2 (Ergun's form) and intersected with the
  plateau;
- references: Ergun's u_mf at eps_packed and Wen & Yu's (cfddem.physics.single_sphere).
Pass: |plateau/W - 1| < 3 % and |u_mf/u_mf_ergun - 1| < 15 %.

Ensemble (``--ensemble N``, issue 13): the bed is chaotic, so one run is one draw (the same
commit gave u_mf 0.834 m/s on one machine and 0.812 on another). ``--ensemble N`` runs the
case for ``particles.seed`` = 1..N as one cfddem.sweep (validation/coupled/ensemble.py: seed
1 reuses the shipped initial_bed.npz, every other seed inserts and settles its own bed), and
judges the ensemble: pass when |mean relative error| < tolerance for both u_mf (against each
realisation's own Ergun value at its packed voidage) and the plateau; the JSON
(min_fluidization_ensemble.json) also gives the sd, the standard error, the 95 % interval of
the mean and whether it lies inside the tolerance, and how many realisations pass alone.
Seed 1's run is the single run and writes min_fluidization.json / .png as without
``--ensemble``.

Where the plateau's deficit goes (JSON ``support``, from the particle frames of the hold, every
output.vtk_every): the fluid support ``F = (sum F_fluid,y - rho_f g V_solid) / A`` (drag plus
pressure-gradient force minus buoyancy), the rate of change of the particles' vertical momentum
``dP/dt / A`` (first to last frame) and, by the particles' momentum balance, what the floor and
walls carry: ``W - F + dP/dt / A``. ``dp - F`` at the same frames is the gas-side remainder.
The plateau's standard error is that of its 0.1 s block means (the bed slugs with a period of
about 0.15 s, so this is a rough figure).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cfddem.config.typed import typed
from cfddem.io.records import read_monitors
from cfddem.physics.single_sphere import min_fluidization_ergun, min_fluidization_wen_yu
from cfddem.scenes import load_case

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "min_fluidization"
TOL_PLATEAU, TOL_UMF = 0.03, 0.15
BASE_OVERRIDES = ["run.progress=false", "output.snapshot=false"]


def packed_voidage(out: Path, cfg: dict, bed_height: float) -> float:
    """Mean cell void fraction of the first gas frame over rows whose top is below 0.8 H."""
    import pyvista as pv

    reader = pv.get_reader(str(out / "gas.pvd"))
    reader.set_active_time_value(reader.time_values[0])
    eps = reader.read()[0].cell_data["eps"]
    nx, ny = cfg["domain"]["nx"], cfg["domain"]["ny"]
    dy = cfg["domain"]["height"] / ny
    rows = int(0.8 * bed_height / dy)  # rows 0..rows-1 have their top below 0.8 H
    return float(np.mean(eps.reshape(nx, ny)[:, :rows]))


def support_balance(out: Path, t0: float, t1: float, t_mon, dp_mon, rho_p: float,
                    rho_f: float, area: float, weight: float) -> dict:
    """Vertical force balance of the particles over [t0, t1] from the particle frames [Pa]."""
    import pyvista as pv

    from cfddem.physics.constants import G

    reader = pv.get_reader(str(out / "particles.pvd"))
    times = [t for t in reader.time_values if t0 <= t <= t1]
    fluid, mom, dp = [], [], []
    for t in times:
        reader.set_active_time_value(t)
        pts = reader.read()[0]
        vol = 4.0 / 3.0 * np.pi * np.asarray(pts.point_data["radius"]) ** 3
        fluid.append((np.sum(pts.point_data["fluid_force"][:, 1]) - rho_f * G * vol.sum()) / area)
        mom.append(np.sum(rho_p * vol * pts.point_data["velocity"][:, 1]) / area)
        dp.append(dp_mon[int(np.argmin(np.abs(t_mon - t)))])
    f = float(np.mean(fluid))
    rate = (mom[-1] - mom[0]) / (times[-1] - times[0])
    return {"frames": len(times), "fluid_support": f, "momentum_rate": float(rate),
            "floor_and_walls": float(weight - f + rate),
            "dp_minus_fluid_support": float(np.mean(dp) - f)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON line")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    help="case override, e.g. domain.nx=4 (for the speed/accuracy study)")
    ap.add_argument("--ensemble", type=int, default=None, metavar="N",
                    help="run N realisations (particles.seed = 1..N) and judge their mean")
    ap.add_argument("--sweep-dir", default=str(HERE / "out" / "min_fluidization.sweep"),
                    help="run folders of the ensemble (not committed; a re-run resumes)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="ensemble realisations side by side (default 1)")
    ap.add_argument("--threads", type=int, default=None,
                    help="numba threads per realisation (default: cores // jobs)")
    args = ap.parse_args(argv)
    if args.ensemble is not None:
        return main_ensemble(args)
    _, _, scene, cfg = load_case(CASE, BASE_OVERRIDES + args.overrides)
    out = Path(tempfile.mkdtemp(prefix="min_fluidization_"))
    summary = scene.run(CASE, cfg, out)
    # the study runs of speed_accuracy.py keep the case's figure
    res = analyse(out, cfg, summary, None if args.overrides else HERE / "min_fluidization.png")
    res["overrides"] = args.overrides
    if not args.overrides:
        (HERE / "min_fluidization.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res) if args.json else json.dumps(res, indent=1))
    return 0 if res["pass"] else 1


def main_ensemble(args) -> int:
    """``--ensemble N``: the realisations as one sweep, each analysed, then the ensemble."""
    sys.path.insert(0, str(HERE))
    import ensemble

    sweep_dir = Path(args.sweep_dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    (sweep_dir / ".gitignore").write_text("*\n")
    rows = ensemble.run(CASE, BASE_OVERRIDES + args.overrides, args.ensemble, sweep_dir,
                        jobs=args.jobs, threads=args.threads)
    shipped = not args.overrides
    runs, curves = [], []
    for r in rows:
        if r["status"] != "done":
            runs.append({"seed": r["seed"], "failed": r["error"]})
            continue
        fig = HERE / "min_fluidization.png" if shipped and r["seed"] == 1 else None
        res = analyse(r["folder"], r["config"], r["summary"], fig)
        res.update({"seed": r["seed"], "point": r["folder"].name, "overrides": args.overrides})
        if fig is not None:
            res["ensemble_point"] = "seed 1 of the ensemble (the shipped bed)"
            (HERE / "min_fluidization.json").write_text(json.dumps(res, indent=1) + "\n")
        runs.append(res)
        mon = read_monitors(r["folder"] / "monitors.csv")
        curves.append((r["seed"], mon["time"], mon["inlet_velocity"], mon["dp_bed"], res))
    ok = [x for x in runs if "failed" not in x]
    e_umf = ensemble.judge([x["rel_error_u_mf_vs_ergun"] for x in ok], TOL_UMF)
    e_pl = ensemble.judge([x["rel_error_plateau"] for x in ok], TOL_PLATEAU)
    out = {"realisations_requested": args.ensemble, "realisations_done": len(ok),
           "seeds": [x["seed"] for x in ok], "seed_key": ensemble.SEED_KEY,
           "u_mf": ensemble.stats([x["u_mf"] for x in ok]),
           "u_mf_ergun": ensemble.stats([x["u_mf_ergun"] for x in ok]),
           "u_mf_wen_yu": ok[0]["u_mf_wen_yu"] if ok else None,
           "plateau_dp": ensemble.stats([x["plateau_dp"] for x in ok]),
           "bed_weight_per_area": ok[0]["bed_weight_per_area"] if ok else None,
           "eps_packed": ensemble.stats([x["eps_packed"] for x in ok]),
           "rel_error_u_mf_vs_ergun": e_umf, "rel_error_plateau": e_pl,
           "pass": bool(e_umf["pass"] and e_pl["pass"]),
           "pass_ci95": bool(e_umf["pass_ci95"] and e_pl["pass_ci95"]),
           "timing": ensemble.timing(rows), "overrides": args.overrides,
           "command": f"python validation/coupled/min_fluidization.py --ensemble {args.ensemble}"
                      + "".join(f" --set {o}" for o in args.overrides),
           "runs": runs}
    if shipped:
        (HERE / "min_fluidization_ensemble.json").write_text(json.dumps(out, indent=1) + "\n")
        plot_ensemble(curves, out, HERE / "min_fluidization_ensemble.png")
    brief = {k: out[k] for k in ("realisations_done", "u_mf", "plateau_dp",
                                 "rel_error_u_mf_vs_ergun", "rel_error_plateau", "pass",
                                 "pass_ci95")}
    print(json.dumps(brief) if args.json else json.dumps(brief, indent=1))
    return 0 if out["pass"] and len(ok) == args.ensemble else 1


def plot_ensemble(curves, out: dict, figure: Path) -> None:
    """dp against U of every realisation (down ramps) and the per-realisation figures."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, (seed, t, u, dp, res) in enumerate(curves):
        c = f"C{k % 10}"
        ax.plot(u, dp, "-", color=c, lw=0.6, alpha=0.8,
                label=f"seed {seed}: u_mf {res['u_mf']:.3f}, plateau {res['plateau_dp']:.0f}")
        ax.axvline(res["u_mf"], color=c, lw=0.6, ls="--")
    w = out["bed_weight_per_area"]
    ax.axhline(w, color="k", lw=0.8)
    ax.set_xlabel("superficial gas velocity U [m/s]")
    ax.set_ylabel("frictional pressure drop [Pa]")
    ax.set_title("every realisation, up and down ramps; dashed: u_mf of each", fontsize=8)
    ax.legend(fontsize=6, loc="lower right")
    e_u, e_p = out["rel_error_u_mf_vs_ergun"], out["rel_error_plateau"]
    for j, (e, tol, name) in enumerate(((e_u, out["rel_error_u_mf_vs_ergun"]["tolerance"],
                                         "u_mf vs Ergun"),
                                        (e_p, out["rel_error_plateau"]["tolerance"],
                                         "plateau vs weight"))):
        vals = [r["rel_error_u_mf_vs_ergun" if j == 0 else "rel_error_plateau"]
                for *_, r in curves]
        bx.plot(np.full(len(vals), j), 100 * np.array(vals), "o", mfc="none", color=f"C{j}")
        if e["mean"] is not None:
            bx.errorbar(j + 0.15, 100 * e["mean"],
                        yerr=100 * e["ci95"] if e["ci95"] is not None else None,
                        fmt="s", color=f"C{j}", capsize=4,
                        label=f"{name}: mean {100 * e['mean']:+.1f} %, sd "
                              f"{100 * (e['sd'] or 0):.1f} %, {e['realisations_passing']}/"
                              f"{e['realisations']} pass")
        bx.hlines([-100 * tol, 100 * tol], j - 0.3, j + 0.45, color=f"C{j}", lw=0.8, ls=":")
    bx.axhline(0, color="k", lw=0.6)
    bx.set_xticks([0, 1], ["u_mf / Ergun - 1", "plateau / weight - 1"])
    bx.set_ylabel("relative error [%]")
    bx.set_title(f"{out['realisations_done']} realisations (o), mean +- 95 % interval (square); "
                 "dotted: tolerances", fontsize=8)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    plt.close(fig)


def analyse(out: Path, cfg: dict, summary: dict, figure: Path | None) -> dict:
    """The figures of one run of the case (its output folder ``out``, resolved ``cfg`` and
    summary); draws the curve into ``figure`` when given."""
    from cfddem.bed import scene

    mon = read_monitors(out / "monitors.csv")
    t, u, dp = mon["time"], mon["inlet_velocity"], mon["dp_bed"]
    prof = np.array(cfg["inlet"]["profile"], dtype=float)
    u_top = prof[:, 1].max()
    hold = prof[prof[:, 1] == u_top, 0]
    in_hold = (t >= hold.min() + 0.02) & (t <= hold.max())
    plateau = float(np.mean(dp[in_hold]))
    t_h = t[in_hold]
    blocks = [np.mean(dp[in_hold][(t_h >= b) & (t_h < b + 0.1)])
              for b in np.arange(t_h.min(), t_h.max() - 0.1 + 1e-9, 0.1)]
    plateau_se = float(np.std(blocks, ddof=1) / np.sqrt(len(blocks)))
    weight = summary["bed_weight_per_area"]
    down = t > hold.max()
    up = t < hold.min()
    packed = down & (dp < 0.7 * plateau) & (u > 0)
    a, b = np.linalg.lstsq(np.column_stack([u[packed], u[packed] ** 2]), dp[packed],
                           rcond=None)[0]
    roots = np.roots([b, a, -plateau])
    roots = roots[np.isreal(roots) & (roots.real > 0)].real
    u_mf = float(roots.min())
    h0 = float(mon["bed_height"][0])
    eps_packed = packed_voidage(out, cfg, h0)
    tc = typed(cfg, scene.SCHEMA)  # what the scene's build functions take
    ph = scene.build.physics(tc)
    d = cfg["particles"]["diameter"]
    u_er = min_fluidization_ergun(d, ph.rho_p, ph.rho_f, ph.mu, eps_packed)
    u_wy = min_fluidization_wen_yu(d, ph.rho_p, ph.rho_f, ph.mu)
    support = support_balance(out, hold.min() + 0.02, hold.max(), t, dp, ph.rho_p, ph.rho_f,
                              cfg["domain"]["width"] * scene.build.depth(tc), weight)
    err_plateau = plateau / weight - 1
    err_umf = u_mf / u_er - 1
    ok = abs(err_plateau) < TOL_PLATEAU and abs(err_umf) < TOL_UMF
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(u[up], dp[up], "-", color="tab:blue", lw=1, label="increasing velocity")
    ax.plot(u[down], dp[down], "-", color="tab:orange", lw=1, label="decreasing velocity")
    uu = np.linspace(0, u_mf, 50)
    ax.plot(uu, a * uu + b * uu ** 2, "k--", lw=0.8, label="fit of the packed part (down)")
    ax.axhline(weight, color="k", lw=0.8, label=f"bed weight / area {weight:.0f} Pa")
    ax.axvline(u_mf, color="tab:green", lw=1, label=f"u_mf (curve) {u_mf:.3f} m/s")
    ax.axvline(u_er, color="tab:red", lw=1, ls=":",
               label=f"Ergun, eps {eps_packed:.3f}: {u_er:.3f} m/s")
    ax.axvline(u_wy, color="tab:purple", lw=1, ls="-.", label=f"Wen & Yu {u_wy:.3f} m/s")
    ax.set_xlabel("superficial gas velocity U [m/s]")
    ax.set_ylabel("frictional pressure drop [Pa]")
    ax.set_title(f"{summary['n_particles']} glass beads d = {d * 1e3:g} mm, pseudo-2D",
                 fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    if figure is not None:
        fig.savefig(figure, dpi=120)
    plt.close(fig)
    res = {"u_mf": u_mf, "u_mf_ergun": u_er, "u_mf_wen_yu": u_wy, "plateau_dp": plateau,
           "plateau_dp_standard_error": plateau_se, "support": support,
           "bed_weight_per_area": weight, "eps_packed": eps_packed,
           "rel_error_plateau": err_plateau, "rel_error_u_mf_vs_ergun": err_umf,
           "tolerance_plateau": TOL_PLATEAU, "tolerance_u_mf": TOL_UMF, "pass": bool(ok),
           "wall_s": summary["wall_s"], "dem_substeps": summary["dem_substeps"],
           "grid": [cfg["domain"]["nx"], cfg["domain"]["ny"]],
           "command": "python validation/coupled/min_fluidization.py --json"}
    return res


if __name__ == "__main__":
    sys.exit(main())
