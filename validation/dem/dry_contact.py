"""Dry-contact checks against analytic results: measured restitution vs prescribed e (Hertz with
the LIGGGHTS damping mapping, linear spring-dashpot), Hertz contact time, sliding sphere to
5/7 rolling.

usage: python validation/dem/dry_contact.py [--out DIR]

Tolerances: linear e within 2% at the automatic dt (which resolves the dashpot time m*/gamma_n,
cfddem.dem.timestep); Hertz contact time within 3%; rolling speed 5/7 v0 within 0.5%. The
Hertz e is reported against the prescribed value without a pass criterion: LIGGGHTS' beta(e)
mapping comes from the linear oscillator, so the Hertz e need not equal the prescribed one
(the number is the finding). Momentum conservation is checked in tests/dem.
Writes dry_contact.json and dry_contact.png.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls
from cfddem.physics.contact import hertz_contact_time

R, RHO, Y, NU = 5e-4, 2500.0, 1e7, 0.3


def head_on(model, v0=0.2):
    st = ParticleState.spheres(np.array([[0.0, 0, 0], [2 * R + 1e-6, 0, 0]]), R, RHO,
                               v=np.array([[v0 / 2, 0, 0], [-v0 / 2, 0, 0]]))
    dem = DEMSystem(st, model, Walls.none(), np.full(3, -0.05), np.full(3, 0.05),
                    gravity=(0, 0, 0), sort_every=0)
    t_in = None
    for _ in range(100000):
        dem.advance(1)
        gap = np.linalg.norm(dem.state.x[0] - dem.state.x[1]) - 2 * R
        if t_in is None and gap < 0:
            t_in = dem.time
        if t_in is not None and gap >= 0:
            break
    k = np.argsort(dem.state.pid)
    return (dem.state.v[k[1], 0] - dem.state.v[k[0], 0]) / v0, dem.time - t_in, dem


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).parent))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    es = [0.1, 0.3, 0.5, 0.7, 0.9, 0.99]
    res = {"hertz_liggghts_e": [], "linear_e": []}
    for e in es:
        hz = ContactModel([SolidMaterial(Y, NU)], e, 0.0, tangential="none")
        lin = ContactModel([SolidMaterial(Y, NU)], e, 0.0, normal="linear", kn_linear=500.0,
                           tangential="none")
        res["hertz_liggghts_e"].append(head_on(hz)[0])
        res["linear_e"].append(head_on(lin)[0])
    res["e_prescribed"] = es
    res["linear_pass"] = bool(np.all(np.abs(np.array(res["linear_e"]) / es - 1) <= 0.02))
    el = ContactModel([SolidMaterial(Y, NU)], 1.0, 0.0, tangential="none")
    e1, t_c, dem = head_on(el)
    t_th = hertz_contact_time(el.pp[0, 0], R / 2, dem.state.mass[0] / 2, 0.2)
    res["hertz_contact_time"] = {"dem": t_c, "theory": t_th, "e": e1,
                                 "pass": bool(abs(t_c / t_th - 1) <= 0.03)}
    model = ContactModel([SolidMaterial(Y, NU)], 0.5, 0.3)
    st = ParticleState.spheres([[0.0, 0.0, R]], R, RHO, v=[0.5, 0.0, 0.0])
    lo, hi = np.array([-1.0, -0.01, 0.0]), np.array([1.0, 0.01, 0.02])
    dem = DEMSystem(st, model, Walls.box(lo, hi, axes=(2,)), lo, hi, sort_every=0)
    ts, vs, ws = [], [], []
    for _ in range(100):
        dem.advance(int(0.002 / dem.dt))
        ts.append(dem.time)
        vs.append(dem.state.v[0, 0])
        ws.append(dem.state.w[0, 1] * R)
    res["rolling"] = {"v_final_over_v0": vs[-1] / 0.5, "theory": 5 / 7,
                      "pass": bool(abs(vs[-1] / 0.5 / (5 / 7) - 1) <= 5e-3)}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    ax.plot(es, es, "k--", label="prescribed")
    ax.plot(es, res["hertz_liggghts_e"], "o-", label="Hertz, LIGGGHTS beta(e)")
    ax.plot(es, res["linear_e"], "s-", label="linear spring-dashpot")
    ax.set_xlabel("prescribed e")
    ax.set_ylabel("measured e")
    ax.legend()
    bx.plot(ts, vs, label="v_x")
    bx.plot(ts, ws, label="R w_y")
    bx.axhline(5 / 7 * 0.5, color="k", ls="--", label="5/7 v0")
    bx.set_xlabel("t [s]")
    bx.set_ylabel("m/s")
    bx.legend()
    fig.tight_layout()
    fig.savefig(out / "dry_contact.png", dpi=120)
    res["pass"] = res["linear_pass"] and res["hertz_contact_time"]["pass"] and \
        res["rolling"]["pass"]
    (out / "dry_contact.json").write_text(json.dumps(res, indent=1))
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
