"""Lid-driven cavity at Re = 100 and 400 against Ghia, Ghia & Shin (1982), and the speed
against accuracy of both convection schemes.

    python validation/cfd/cavity.py                      # sweep: cavity.json + 2 PNGs
    python validation/cfd/cavity.py --re 100 --n 128 --json   # one run, one JSON line
    python validation/cfd/cavity.py --replot             # redraw the PNGs from cavity.json

Steady SIMPLEC (alpha_u 0.8, alpha_p 1) to normalised residuals below 1e-8 (at 1e-6 the 64^2
extrema still moved by 4e-4). Pass criterion of the sweep (stated before running): van Leer at n >=
64 within 0.01 of Ghia (Re = 100) and 0.02 (Re = 400, the suspected misprint v(0.9063) excluded).
"""

from __future__ import annotations

import argparse
import itertools
import json

import _common  # noqa: F401  (sets the BLAS threads before numpy)
import matplotlib.pyplot as plt
import numpy as np
from _common import HERE, run_cavity, write_json

from cfddem.cfd.ghia import GHIA_U, GHIA_V, GHIA_X, GHIA_Y

TOLERANCE = {100: 0.01, 400: 0.02}
GRIDS = (16, 32, 64, 128)
SCHEMES = ("upwind", "vanleer")


def sweep() -> int:
    runs = []
    for re in (100, 400):
        for scheme in SCHEMES:
            for n in GRIDS:
                r = run_cavity(re, n, scheme)
                print(f"Re={re} {scheme:8s} n={n:4d}: max dev {r['max_dev']:.4f} "
                      f"({r['iterations']} it, {r['wall_seconds']:.1f} s)", flush=True)
                runs.append(r)
    checks = []
    for r in runs:
        if r["scheme"] == "vanleer" and r["n"] >= 64:
            checks.append({"re": r["re"], "n": r["n"], "max_dev": r["max_dev_without_suspect"],
                           "tolerance": TOLERANCE[r["re"]],
                           "pass": r["max_dev_without_suspect"] <= TOLERANCE[r["re"]]})
    passed = all(c["pass"] for c in checks) and all(r["converged"] for r in runs)
    write_json("cavity", {"self_convergence": self_convergence(runs),
                          "reference": "Ghia, Ghia & Shin, J. Comput. Phys. 48 (1982) "
                          "387-411, Tables I and II", "runs": runs, "checks": checks,
                          "pass": passed})
    plot_profiles(runs)
    plot_speed_accuracy(runs)
    print("PASS" if passed else "FAIL")
    return 0 if passed else 1


def self_convergence(runs):
    """Max change of the centre-line values between grids n and 2n, and its observed order."""
    out = []
    for re in (100, 400):
        for scheme in SCHEMES:
            sel = sorted((r for r in runs if r["re"] == re and r["scheme"] == scheme),
                         key=lambda r: r["n"])
            diffs = [max(np.max(np.abs(np.subtract(a["u"], b["u"]))),
                         np.max(np.abs(np.subtract(a["v"], b["v"]))))
                     for a, b in itertools.pairwise(sel)]
            orders = [float(np.log2(d0 / d1)) for d0, d1 in itertools.pairwise(diffs)]
            out.append({"re": re, "scheme": scheme, "pairs": [[a["n"], b["n"]] for a, b in
                                                               itertools.pairwise(sel)],
                        "max_change": [float(d) for d in diffs], "observed_order": orders})
    return out


def plot_profiles(runs):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, re in zip(axes, (100, 400)):
        ax.plot(GHIA_U[re], GHIA_Y, "ko", mfc="none", label="Ghia u(y)")
        ax.plot(GHIA_X, GHIA_V[re], "ks", mfc="none", label="Ghia v(x)")
        for r in runs:
            if r["re"] == re and r["n"] == max(GRIDS):
                ls = "-" if r["scheme"] == "vanleer" else "--"
                ax.plot(r["u"], r["y"], "b" + ls, label=f"u, {r['scheme']} {r['n']}^2")
                ax.plot(r["x"], r["v"], "r" + ls, label=f"v, {r['scheme']} {r['n']}^2")
        ax.set_title(f"Re = {re}: centre lines")
        ax.set_xlabel("u/U (vs y),  x (for v)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "cavity_profiles.png", dpi=120)


def richardson_reference(runs, re):
    """Centre-line values extrapolated from van Leer 64^2 and 128^2 (order 2)."""
    by_n = {r["n"]: r for r in runs if r["re"] == re and r["scheme"] == "vanleer"}
    fine, coarse = by_n[max(GRIDS)], by_n[max(GRIDS) // 2]
    return {k: np.asarray(fine[k]) + (np.asarray(fine[k]) - np.asarray(coarse[k])) / 3.0
            for k in ("u", "v")}


def plot_speed_accuracy(runs):
    """Error against wall time: vs Ghia (suspect point excluded) and vs our extrapolation."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for col, re in enumerate((100, 400)):
        ref = richardson_reference(runs, re)
        for scheme, mk in zip(SCHEMES, ("o--", "s-")):
            sel = [r for r in runs if r["re"] == re and r["scheme"] == scheme]
            t = [r["wall_seconds"] for r in sel]
            e_ghia = [r["max_dev_without_suspect"] for r in sel]
            e_ref = [max(np.max(np.abs(np.asarray(r["u"]) - ref["u"])),
                         np.max(np.abs(np.asarray(r["v"]) - ref["v"]))) for r in sel]
            for row, e in enumerate((e_ghia, e_ref)):
                ax = axes[row, col]
                ax.loglog(t, e, mk, label=scheme)
                for r, ei in zip(sel, e):
                    ax.annotate(f"{r['n']}^2", (r["wall_seconds"], ei), fontsize=7)
        axes[0, col].set_title(f"Re = {re}: max |dev| from Ghia (misprint excluded)")
        axes[1, col].set_title(f"Re = {re}: max |dev| from Richardson(64, 128 van Leer)")
        for ax in axes[:, col]:
            ax.set_xlabel("wall time of the steady solve, s (shared CPU)")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend()
    fig.tight_layout()
    fig.savefig(HERE / "cavity_speed_accuracy.png", dpi=120)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--re", type=int, choices=(100, 400))
    ap.add_argument("--n", type=int, help="cells per side (even)")
    ap.add_argument("--scheme", default="vanleer", choices=SCHEMES)
    ap.add_argument("--algorithm", default="simplec", choices=("simple", "simplec"))
    ap.add_argument("--json", action="store_true", help="print one JSON line, write no files")
    ap.add_argument("--replot", action="store_true", help="redraw the PNGs from cavity.json")
    a = ap.parse_args()
    if a.replot:
        runs = json.loads((HERE / "cavity.json").read_text())["runs"]
        plot_profiles(runs)
        plot_speed_accuracy(runs)
        return 0
    if a.re is None and a.n is None:
        return sweep()
    r = run_cavity(a.re or 100, a.n or 64, a.scheme, a.algorithm)
    if a.json:
        print(json.dumps(r))
    else:
        print(f"max deviation from Ghia: {r['max_dev']:.4f} (u {r['max_dev_u']:.4f}, "
              f"v {r['max_dev_v']:.4f}); {r['wall_seconds']:.1f} s, {r['iterations']} it")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
