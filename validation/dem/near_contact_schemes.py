"""Near-contact time integration: e error vs dt and wall time per scheme, and a stability map.

usage: python validation/dem/near_contact_schemes.py [--out DIR] [--dt-factors 1 4 16]

Scenes (isolated pair, cfddem.pair.dem_run): FCC 50 um in air (Case 1, St 10), glass beads in
air (Case 2, St 10), and soft smooth glass beads in water (E = 1e7 Pa, no slip, paraboloid_r
law, St 100) at h_min = 1e-9, 1e-8, 1e-7 m. Each scheme (explicit, exponential, path) runs at
dt = factor x the automatic time step of the path scheme. A run fails if it stops with a
DEMFailure or |e_DEM - e_exact| > 0.005. The stability map plots pass/fail against the
lubrication damping number g(h_min) dt / m_eff. Writes near_contact_schemes.json and .png.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cfddem.config.keys import resolve
from cfddem.dem import DEMFailure
from cfddem.pair import scene
from cfddem.pair.dem_run import pair_dem_system, simulate_pair

TOLERANCE = 0.005
SCHEMES = ("explicit", "exponential", "path")


def scenes():
    out = {"air_fcc_case1": ({"particles": {"material": "fcc"}}, 10.0, None),
           "air_gb_case2": ({"particles": {"material": "gb"}}, 10.0, None)}
    for h in (1e-9, 1e-8, 1e-7):
        out[f"water_soft_gb_hmin{h:g}"] = (
            {"particles": {"material": "gb"}, "gas": {"mu": 1e-3, "l0": 0.0, "rho": 1000.0},
             "near_contact": {"h_min": h, "law": "paraboloid_r", "van_der_waals": "off"}},
            100.0, 1e7)
    return out


def built_for(table, st, young):
    base = {"case": {"scene": "pair"}, **{k: dict(v) for k, v in table.items()}}
    model = scene.build(resolve(base, scene.SCHEMA)).model
    base.setdefault("collision", {})["v0"] = st * model.stokes_scale / model.m_eff
    cfg = resolve(base, scene.SCHEMA)
    built = scene.build(cfg)
    if young is not None:
        built = dataclasses.replace(built, material=dataclasses.replace(built.material,
                                                                        young=young))
    return cfg, built


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).parent))
    ap.add_argument("--dt-factors", type=float, nargs="+", default=[1.0, 4.0, 16.0])
    ap.add_argument("--scenes", nargs="+", default=list(scenes()))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in args.scenes:
        table, st, young = scenes()[name]
        cfg, built = built_for(table, st, young)
        e_exact = scene.evaluate(cfg)["exact"]["e"]
        dt0 = pair_dem_system(built, "path").dt_auto
        geo, mdl = built.geometry, built.model
        g_min = mdl.resistance_at(built.h_min)
        for factor in args.dt_factors:
            dt = factor * dt0
            for scheme in SCHEMES:
                row = {"scene": name, "st": st, "scheme": scheme, "dt": dt, "dt_factor": factor,
                       "damping_number": g_min * dt / geo.m_eff, "e_exact": e_exact}
                t0 = time.perf_counter()
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        dem = simulate_pair(built, scheme, dt)
                    row.update(e_dem=dem["e_dem"], outcome=dem["outcome"],
                               error=dem["e_dem"] - e_exact)
                except DEMFailure as exc:
                    row.update(e_dem=None, outcome="failed", error=None, failure=str(exc))
                row["wall_s"] = time.perf_counter() - t0
                row["pass"] = row["error"] is not None and math.isfinite(row["error"]) \
                    and abs(row["error"]) <= TOLERANCE
                rows.append(row)
                print(json.dumps(row), flush=True)
                (out / "near_contact_schemes.json").write_text(json.dumps(
                    {"tolerance": TOLERANCE, "rows": rows}, indent=1))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.3))
    marks = {"explicit": "o", "exponential": "s", "path": "^"}
    for r in rows:
        err = abs(r["error"]) if r["error"] is not None else 1.0
        axes[0].loglog(r["dt"], err + 1e-9, marks[r["scheme"]],
                       color=f"C{list(scenes()).index(r['scene'])}")
        axes[1].loglog(r["wall_s"], err + 1e-9, marks[r["scheme"]],
                       color=f"C{list(scenes()).index(r['scene'])}")
        axes[2].semilogx(r["damping_number"], SCHEMES.index(r["scheme"]),
                         "o" if r["pass"] else "x", color="g" if r["pass"] else "r")
    for ax in axes[:2]:
        ax.axhline(TOLERANCE, color="k", ls="--")
        ax.set_ylabel("|e_DEM - e_exact| (1 = failed)")
    axes[0].set_xlabel("dt [s]")
    axes[1].set_xlabel("wall time [s]")
    axes[2].set_yticks(range(3), SCHEMES)
    axes[2].set_xlabel("g(h_min) dt / m_eff")
    axes[2].set_title("stability/accuracy map (o pass, x fail)")
    for i, name in enumerate(scenes()):
        axes[0].plot([], [], "-", color=f"C{i}", label=name)
    for s in SCHEMES:
        axes[0].plot([], [], marks[s], color="k", label=s)
    axes[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "near_contact_schemes.png", dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
