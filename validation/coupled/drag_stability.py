"""Explicit against semi-implicit drag coupling: ``python validation/coupled/drag_stability.py``
writes drag_stability.png and drag_stability.json (pass: the first-step error factor of each
scheme equals its theory, 1/(1+a) or |1-a|, to 1% (SIMPLE stops at its tolerance);
explicit diverges for a > 2 where the
semi-implicit run converges to v_p; both converge for a < 1.8).
The critical CFD step here is dt = 2 eps rho / beta = 1.5e-6 s; the semi-implicit scheme is
stable at 1e-4 s (a = 135).

A gas-particle momentum relaxation problem on the real gas solver, used to show where explicit
drag coupling becomes unstable and semi-implicit coupling does not.

A periodic box (x periodic, free-slip top and bottom) holds a uniform bed of fine particles all
moving at ``v_p`` along x (held fixed: an infinitely heavy bed). The gas starts at ``u0``; the
interphase drag pulls it towards ``v_p``:  eps rho du/dt = beta (v_p - u), time constant
``tau = eps rho / beta``. With ``a = dt / tau`` one implicit-Euler step gives
``u' = (u + a v_p) / (1 + a)`` (semi-implicit drag: stable for every dt) and the explicit one
``u' = u + a (v_p - u)`` (amplification ``|1 - a|``: unstable for a > 2).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from cfddem.cfd.boundary import Boundaries, FreeSlipWall, Periodic
from cfddem.cfd.grid import Grid
from cfddem.cfd.options import Fluid, SolverOptions
from cfddem.cfd.solver import GasSolver
from cfddem.coupling.coupler import Coupler


def relaxation_run(dt: float, implicit: bool, steps: int, d: float = 50e-6,
                   eps: float = 0.45, v_p: float = 0.1, u0: float = 0.01,
                   drag_law: str = "gidaspow", rho_f: float = 1.2, mu: float = 1.8e-5,
                   seed: int = 0) -> dict:
    """Run the relaxation problem; returns the mean gas velocity after each step (stopping at
    divergence), ``a = dt beta / (eps rho)`` and whether the gas solver diverged."""
    grid = Grid(4, 4, 2e-3, 2e-3, depth=5e-4)
    r = 0.5 * d
    n_cell = round((1.0 - eps) * grid.cell_volume / (math.pi * d ** 3 / 6.0))
    rng = np.random.default_rng(seed)
    pos = np.concatenate([
        np.column_stack([rng.uniform(i * grid.dx, (i + 1) * grid.dx, n_cell),
                         rng.uniform(j * grid.dy, (j + 1) * grid.dy, n_cell),
                         rng.uniform(r, grid.depth - r, n_cell)])
        for i in range(grid.nx) for j in range(grid.ny)])
    vel = np.zeros_like(pos)
    vel[:, 0] = v_p
    gas = GasSolver(grid, Fluid(rho=rho_f, mu=mu, gravity=(0.0, 0.0)),
                    Boundaries(Periodic(), Periodic(), FreeSlipWall(), FreeSlipWall()),
                    SolverOptions(pressure_solver="direct", mass_tol=1e-6))
    coupler = Coupler(grid, rho_f, mu, drag_law=drag_law, method="centroid", implicit=implicit,
                      periodic_x=True)
    eps_cells = coupler.locate(pos, np.full(pos.shape[0], r))
    gas.u[:] = u0
    # the same beta on every face (uniform bed, centroid kernel): a from the semi-implicit fields
    probe = Coupler(grid, rho_f, mu, drag_law=drag_law, method="centroid", implicit=True,
                    periodic_x=True)
    probe.locate(pos, np.full(pos.shape[0], r))
    beta = float(np.mean(probe.exchange(gas.u, gas.v, vel).beta_u[:-1]))
    a = dt * beta / (float(np.mean(eps_cells)) * rho_f)
    history, diverged = [u0], False
    for _ in range(steps):
        drag = coupler.exchange(gas.u, gas.v, vel)
        try:
            gas.step(dt, eps_cells, eps_cells, beta_u=drag.beta_u, beta_v=drag.beta_v,
                     src_u=drag.src_u, src_v=drag.src_v)
        except (RuntimeError, FloatingPointError):  # DivergenceError or a failed projection
            diverged = True
            break
        history.append(float(np.mean(gas.u[:-1])))
    return {"u": np.array(history), "a": a, "diverged": diverged, "n_particles": pos.shape[0],
            "eps": float(np.mean(eps_cells))}


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    import json
    from pathlib import Path

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    here = Path(__file__).parent
    dts = [2e-7, 5e-7, 1e-6, 2e-6, 4e-6, 1e-5, 1e-4]
    rows = []
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for dt in dts:
        for implicit in (True, False):
            res = relaxation_run(dt, implicit, steps=25)
            u = res["u"]
            err = np.abs(u - 0.1)
            growth = float(err[1] / err[0]) if len(u) > 1 else float("inf")
            theory = 1.0 / (1.0 + res["a"]) if implicit else abs(1.0 - res["a"])
            rows.append({"dt": dt, "implicit": implicit, "a": res["a"],
                         "diverged": res["diverged"], "steps_done": len(u) - 1,
                         "growth_first_step": growth, "theory": theory,
                         "final_u": float(u[-1])})
            if dt in (5e-7, 1e-5):
                ax1.semilogy(np.arange(len(u)) * dt * 1e3, np.maximum(err, 1e-16),
                             "-o" if implicit else "--s", ms=3,
                             label=f"{'semi-implicit' if implicit else 'explicit'}, "
                                   f"dt = {dt:g} s (a = {res['a']:.2g})")
    a_vals = np.array([r["a"] for r in rows if r["implicit"]])
    for implicit, mk in ((True, "o"), (False, "s")):
        g = [r["growth_first_step"] for r in rows if r["implicit"] == implicit]
        ax2.loglog(a_vals, g, mk, label="semi-implicit" if implicit else "explicit")
    aa = np.logspace(np.log10(a_vals.min()), np.log10(a_vals.max()), 100)
    ax2.loglog(aa, np.abs(1 - aa), "k:", lw=1, label="|1 - a| (explicit theory)")
    ax2.loglog(aa, 1 / (1 + aa), "k--", lw=1, label="1 / (1 + a) (implicit theory)")
    ax2.axvline(2.0, color="r", lw=0.8)
    ax1.set_xlabel("t [ms]")
    ax1.set_ylabel("|u_gas - v_p| [m/s]")
    ax1.set_title("FCC 50 um bed, eps 0.45, Gidaspow drag")
    ax1.legend(fontsize=7)
    ax2.set_xlabel("a = dt beta / (eps rho_f)")
    ax2.set_ylabel("error growth over the first CFD step")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(here / "drag_stability.png", dpi=120)
    ok = all(abs(r["growth_first_step"] / r["theory"] - 1.0) < 1e-2 for r in rows)
    ok &= all(r["diverged"] or r["final_u"] > 1e3 for r in rows
              if not r["implicit"] and r["a"] > 2.2)
    ok &= all(not r["diverged"] and abs(r["final_u"] - 0.1) < 0.05 * 0.09 for r in rows
              if r["implicit"] or r["a"] < 1.8)  # decayed below 5% of the initial slip
    out = {"rows": rows, "pass": bool(ok)}
    (here / "drag_stability.json").write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps({"pass": bool(ok), "critical_a": 2.0,
                      "a_at_dt_1e-5": next(r["a"] for r in rows if r["dt"] == 1e-5)}))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
