"""Fixed porous bed: pressure gradient against the Ergun (1952) equation.

    python validation/cfd/porous.py      # porous.json + porous.png

Uniform upflow (inlet south, outlet north, free-slip side walls) through a bed of constant
eps; the implicit drag coefficient is Ergun's beta (Gidaspow 1994, via
``cfddem.physics.drag.ergun_beta_p`` and ``volumetric_beta``), recomputed from the solver's gas
velocity until the pressure stops changing. With gravity; the expected gradient is
dp/dy = -(Ergun) + rho g_y. Pass: relative error below 0.5% at every point of a sweep over
eps in {0.4, 0.5, 0.6} and superficial velocity 1e-3 .. 3 m/s (particle Re 0.03 .. 100).
"""

from __future__ import annotations

import argparse
import math

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
from _common import HERE, write_json

from cfddem.cfd import (
    Boundaries,
    Fluid,
    FreeSlipWall,
    GasSolver,
    Grid,
    PressureOutlet,
    SolverOptions,
    VelocityInlet,
)
from cfddem.physics.drag import ergun_beta_p, ergun_pressure_gradient, volumetric_beta

D, RHO, MU, GY = 5e-4, 1.2, 1.8e-5, -9.81
EPS = (0.4, 0.5, 0.6)
U_S = (1e-3, 1e-2, 0.1, 0.5, 1.0, 3.0)


def beta_of(eps, slip):
    return np.vectorize(lambda w: volumetric_beta(ergun_beta_p(eps, w, D, RHO, MU), eps, D))(
        slip)


def run(eps, u_s):
    grid = Grid(4, 40, 0.01, 0.05, 0.01)
    bcs = Boundaries(FreeSlipWall(), FreeSlipWall(), VelocityInlet(u_s / eps),
                     PressureOutlet(0.0))
    s = GasSolver(grid, Fluid(RHO, MU, (0.0, GY)), bcs,
                  SolverOptions(max_iter=500, tol=1e-11), eps=np.full((4, 40), eps))
    p_prev = None
    for sweep in range(50):
        info = s.step(math.inf, beta_u=beta_of(eps, np.abs(s.u)),
                      beta_v=beta_of(eps, np.abs(s.v)))
        if p_prev is not None and np.max(np.abs(s.p - p_prev)) <= 1e-12 * np.ptp(s.p):
            break
        p_prev = s.p.copy()
    dpdy = float(np.mean(np.diff(s.p[:, 5:-5], axis=1)) / grid.dy)
    expected = float(-ergun_pressure_gradient(eps, u_s, D, RHO, MU) + RHO * GY)
    return {"eps": eps, "u_s": u_s, "re_p": RHO * u_s * D / MU, "dpdy": dpdy,
            "dpdy_ergun": expected, "rel_error": abs(dpdy / expected - 1.0),
            "beta_updates": sweep + 1, "continuity": info.continuity}


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    rows = []
    for eps in EPS:
        for u_s in U_S:
            rows.append(run(eps, u_s))
            print({k: f"{v:.4g}" for k, v in rows[-1].items()}, flush=True)
    worst = max(r["rel_error"] for r in rows)
    ok = worst < 5e-3
    write_json("porous", {"reference": "Ergun, Chem. Eng. Prog. 48 (1952) 89-94; beta as in "
                          "Gidaspow (1994) eq. 5.78", "d": D, "rho": RHO, "mu": MU,
                          "rows": rows, "max_rel_error": worst, "tolerance": 5e-3,
                          "pass": bool(ok)})
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for eps in EPS:
        sel = [r for r in rows if r["eps"] == eps]
        us = np.array([r["u_s"] for r in sel])
        ax.loglog(us, [-(r["dpdy"] - RHO * GY) for r in sel], "o", label=f"solver eps={eps}")
        uu = np.logspace(-3, np.log10(3), 100)
        ax.loglog(uu, [ergun_pressure_gradient(eps, x, D, RHO, MU) for x in uu], "k-", lw=0.8)
    ax.set_xlabel("superficial velocity, m/s")
    ax.set_ylabel("-dp/dy - rho |g|, Pa/m")
    ax.set_title(f"fixed bed vs Ergun (lines); max error {worst:.1e}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(HERE / "porous.png", dpi=120)
    print("max rel error", worst, "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
