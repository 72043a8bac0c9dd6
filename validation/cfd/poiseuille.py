"""Plane Poiseuille flow: profile against the analytic solution and the order of convergence.

    python validation/cfd/poiseuille.py      # poiseuille.json + poiseuille.png

Channel of height H between no-slip walls, periodic in x, driven by a body force rho g_x:
u(y) = rho g_x y (H - y) / (2 mu). Steady SIMPLEC solve for ny = 8 .. 128. Pass: observed
order of the max error >= 1.9 between every pair of grids (second order), and max error at
ny = 128 below 1e-4 of the centre-line speed.
"""

from __future__ import annotations

import argparse
import math

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
from _common import HERE, write_json

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, Periodic, SolverOptions

RHO, MU, H, GX = 1.2, 1.8e-5, 0.01, 0.05
GRIDS = (8, 16, 32, 64, 128)


def run(ny):
    grid = Grid(4, ny, 0.01, H)
    bcs = Boundaries(Periodic(), Periodic(), NoSlipWall(), NoSlipWall())
    opts = SolverOptions(algorithm="simplec", alpha_u=0.95, alpha_p=1.0, max_iter=20000,
                         tol=1e-11)
    s = GasSolver(grid, Fluid(RHO, MU, (GX, 0.0)), bcs, opts)
    info = s.step(math.inf)
    exact = RHO * GX * grid.yc * (H - grid.yc) / (2.0 * MU)
    umax = RHO * GX * H**2 / (8.0 * MU)
    return grid, s.u[0].copy(), exact, umax, info


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    rows, profiles = [], []
    for ny in GRIDS:
        grid, u, exact, umax, info = run(ny)
        err = float(np.max(np.abs(u - exact)) / umax)
        rows.append({"ny": ny, "max_error_rel": err, "iterations": info.iterations,
                     "converged": info.converged})
        profiles.append((grid.yc, u))
        print(rows[-1], flush=True)
    errs = np.array([r["max_error_rel"] for r in rows])
    orders = np.log2(errs[:-1] / errs[1:]).tolist()
    ok = (min(orders) >= 1.9 and errs[-1] < 1e-4 and all(r["converged"] for r in rows))
    write_json("poiseuille", {"rows": rows, "observed_orders": orders, "pass": bool(ok)})
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    y = np.linspace(0, H, 200)
    a1.plot(RHO * GX * y * (H - y) / (2 * MU), y, "k-", label="analytic")
    for (yc, u), ny in zip(profiles[:3], GRIDS):
        a1.plot(u, yc, "o", ms=4, label=f"ny = {ny}")
    a1.set_xlabel("u, m/s")
    a1.set_ylabel("y, m")
    a1.legend()
    a2.loglog(GRIDS, errs, "o-", label="max |u - u_exact| / u_max")
    a2.loglog(GRIDS, errs[0] * (GRIDS[0] / np.array(GRIDS)) ** 2, "k--", label="slope 2")
    a2.set_xlabel("ny")
    a2.legend()
    a2.set_title(f"observed order {orders[-1]:.2f}")
    fig.tight_layout()
    fig.savefig(HERE / "poiseuille.png", dpi=120)
    print("orders", orders, "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
