"""SIMPLE stability map: where the outer iterations converge, stall or diverge.

    python validation/cfd/stability.py      # stability.json + stability.png

Lid-driven cavity, Re = 100, 32 x 32, van Leer. Panel 1: steady SIMPLE (dt = inf), alpha_u x
alpha_p, up to 1500 outer iterations to tol = 1e-6. Panel 2: transient SIMPLE, 10 steps,
alpha_u = 1 (no momentum relaxation), time step (as lid CFL = U dt / dx) x alpha_p, up to
30 iterations per step. Panel 3: transient, CFL x settings (the default SIMPLEC 0.8 / 1, SIMPLEC
0.9 / 1, SIMPLE 0.7 / 0.3), 10 steps of up to 100 iterations; total outer iterations shown.
Outcome: "converged" (every call reached tol), "stalled" (bounded but not converged) or
"diverged" (DivergenceError). Also steady SIMPLEC with alpha_p = 1 for each alpha_u.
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
    DivergenceError,
    Fluid,
    GasSolver,
    Grid,
    NoSlipWall,
    SolverOptions,
)

N = 32
ALPHA_U = (0.3, 0.5, 0.7, 0.8, 0.9, 1.0)
ALPHA_P = (0.1, 0.2, 0.3, 0.5, 0.7, 1.0)
CFL = (0.25, 1.0, 4.0, 16.0, 64.0)
CODES = {"converged": 0, "stalled": 1, "diverged": 2}


def solver(alpha_u, alpha_p, max_iter, algorithm="simple"):
    grid = Grid(N, N, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    opts = SolverOptions(algorithm=algorithm, alpha_u=alpha_u, alpha_p=alpha_p,
                         max_iter=max_iter, tol=1e-6)
    return GasSolver(grid, Fluid(1.0, 0.01), bcs, opts)


SETTINGS = (("simplec", 0.8, 1.0), ("simplec", 0.9, 1.0), ("simple", 0.7, 0.3))


def steady_converges(alpha_u, alpha_p, algorithm="simple"):
    info = solver(alpha_u, alpha_p, 1500, algorithm).step(math.inf)
    return info.converged, info.iterations


def transient_converges(cfl, alpha_p, alpha_u=1.0, algorithm="simple", max_iter=30):
    s = solver(alpha_u, alpha_p, max_iter, algorithm)
    infos = [s.step(cfl / N) for _ in range(10)]
    return all(i.converged for i in infos), sum(i.iterations for i in infos)


def outcome(fn, *args):
    """``(outcome, outer iterations)``; iterations are None after a divergence."""
    try:
        ok, its = fn(*args)
        return ("converged" if ok else "stalled"), its
    except DivergenceError as err:
        return "diverged: " + str(err).split(":")[0], None


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    steady, transient, simplec = [], [], []
    for au in ALPHA_U:
        for ap in ALPHA_P:
            res, its = outcome(steady_converges, au, ap)
            steady.append({"alpha_u": au, "alpha_p": ap, "outcome": res, "iterations": its})
            print(steady[-1], flush=True)
    for au in ALPHA_U[:-1]:
        res, its = outcome(steady_converges, au, 1.0, "simplec")
        simplec.append({"alpha_u": au, "alpha_p": 1.0, "outcome": res, "iterations": its})
        print("simplec", simplec[-1], flush=True)
    for cfl in CFL:
        for ap in ALPHA_P:
            res, its = outcome(transient_converges, cfl, ap)
            transient.append({"cfl": cfl, "dt": cfl / N, "alpha_p": ap, "outcome": res,
                              "iterations": its})
            print(transient[-1], flush=True)
    settings = []
    for cfl in CFL:
        for alg, au, ap in SETTINGS:
            res, its = outcome(transient_converges, cfl, ap, au, alg, 100)
            settings.append({"cfl": cfl, "algorithm": alg, "alpha_u": au, "alpha_p": ap,
                             "outcome": res, "iterations": its})
            print(settings[-1], flush=True)
    write_json("stability", {"case": "cavity Re=100, 32x32, vanleer", "steady_simple": steady,
                             "steady_simplec_alpha_p_1": simplec,
                             "transient_simple_alpha_u_1": transient,
                             "transient_settings": settings, "pass": True})
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(16, 4.5))
    cmap = plt.matplotlib.colors.ListedColormap(["tab:green", "tab:orange", "tab:red"])
    m1 = np.array([[CODES[r["outcome"].split(":")[0]] for r in steady
                    if r["alpha_u"] == au] for au in ALPHA_U])
    a1.imshow(m1.T, origin="lower", cmap=cmap, vmin=0, vmax=2, aspect="auto")
    a1.set_xticks(range(len(ALPHA_U)), ALPHA_U)
    a1.set_yticks(range(len(ALPHA_P)), ALPHA_P)
    a1.set_xlabel("alpha_u")
    a1.set_ylabel("alpha_p")
    a1.set_title("steady SIMPLE (green conv., orange stall, red div.)")
    m2 = np.array([[CODES[r["outcome"].split(":")[0]] for r in transient if r["cfl"] == c]
                   for c in CFL])
    a2.imshow(m2.T, origin="lower", cmap=cmap, vmin=0, vmax=2, aspect="auto")
    a2.set_xticks(range(len(CFL)), CFL)
    a2.set_yticks(range(len(ALPHA_P)), ALPHA_P)
    a2.set_xlabel("lid CFL = U dt / dx")
    a2.set_ylabel("alpha_p")
    a2.set_title("transient SIMPLE, alpha_u = 1, 30 it/step")
    m3 = np.array([[CODES[r["outcome"].split(":")[0]] for r in settings if r["cfl"] == c]
                   for c in CFL])
    a3.imshow(m3.T, origin="lower", cmap=cmap, vmin=0, vmax=2, aspect="auto")
    for r in settings:
        if r["iterations"] is not None:
            a3.text(CFL.index(r["cfl"]), SETTINGS.index((r["algorithm"], r["alpha_u"],
                                                           r["alpha_p"])),
                    str(r["iterations"]), ha="center", va="center", fontsize=8)
    a3.set_xticks(range(len(CFL)), CFL)
    a3.set_yticks(range(len(SETTINGS)), [f"{a} {u}/{p}" for a, u, p in SETTINGS])
    a3.set_xlabel("lid CFL = U dt / dx")
    a3.set_title("transient, 10 steps: total outer iterations")
    fig.tight_layout()
    fig.savefig(HERE / "stability.png", dpi=120)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
