"""Lid-driven cavity, Re 100, 128^2: our steady SIMPLEC against OpenFOAM's simpleFoam
(SIMPLEC), run back to back on the same machine.

    python validation/cfd/cavity_vs_openfoam.py            # cavity_vs_openfoam.json
    python validation/cfd/cavity_vs_openfoam.py --ours-only

OpenFOAM (Debian's ``openfoam`` package, v1912) runs through
``/work/shared/bench/run_openfoam_cavity.sh 100 128 simplec`` (or ``$OPENFOAM_CAVITY``):
simpleFoam, SIMPLEC (consistent yes, U relaxed 0.9, p 1), central differences, GAMG pressure
to relTol 0.05, symGaussSeidel U to relTol 0.1, stop when its normalised initial residuals
of p, Ux, Uy are all < 1e-6. Without simpleFoam on the PATH only our figures are printed.
Ours: ``cavity.py``'s set-up (van Leer, SIMPLEC, our normalised residuals < 1e-8, the
pressure-correction matrix kept with its splu factors while its coefficients move < 20 %,
symmetric Gauss-Seidel momentum sweeps) in two settings (the converged solution does not
depend on either):

- ``like_for_like``: OpenFOAM's relaxation 0.9, our default of at most 3 sweeps;
- ``more_sweeps``: relaxation 0.95 and up to 6 sweeps: fewer outer iterations than OpenFOAM
  (1,098 against 1,174), each dearer; faster than ``like_for_like`` in three of four sessions.

The runs alternate (like-for-like, more sweeps, OpenFOAM, like-for-like, ...) ``REPEATS``
times; medians of the wall times (ours: the steady solve; OpenFOAM: the solver process alone,
as the harness reports it). Pass (stated before running): the like-for-like median wall time
at most 0.5 x OpenFOAM's, and our max deviation from Ghia et al. (1982) within 0.01, as
cavity.py requires at Re 100.
The machine is shared with other engineers' jobs: both codes' timings are loaded, which is
why they are taken alternately and the load average is recorded with each run.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess

import _common  # noqa: F401  (sets the BLAS threads before numpy)
from _common import run_cavity, write_json

HARNESS = os.environ.get("OPENFOAM_CAVITY", "/work/shared/bench/run_openfoam_cavity.sh")
RE, N = 100, 128
REPEATS = 3
CONFIGS = {"like_for_like": {"alpha_u": 0.9},
           "more_sweeps": {"alpha_u": 0.95, "momentum_max_sweeps": 6}}
HEADLINE = "like_for_like"
RATIO_TARGET = 0.5
GHIA_TOL = 0.01
KEEP = ("iterations", "converged", "wall_seconds", "seconds_per_iteration", "max_dev",
        "max_dev_u", "max_dev_v", "continuity", "pressure_solver", "momentum_solver",
        "alpha_u", "tol")


def ours(config: str) -> dict:
    r = run_cavity(RE, N, "vanleer", "simplec", **CONFIGS[config])
    out = {k: r[k] for k in KEEP}
    out["options"] = CONFIGS[config]
    out["loadavg_1m"] = os.getloadavg()[0]
    return out


def openfoam() -> dict:
    res = subprocess.run([HARNESS, str(RE), str(N), "simplec"], capture_output=True,
                         text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ours-only", action="store_true")
    ap.add_argument("--repeats", type=int, default=REPEATS)
    a = ap.parse_args(argv)
    have_of = shutil.which("simpleFoam") is not None and os.path.exists(HARNESS)
    run_cavity(RE, 16)   # numba JIT / cache load, not timed
    runs = {c: [] for c in CONFIGS}
    runs_of = []
    for k in range(a.repeats):
        for c in CONFIGS:
            r = ours(c)
            runs[c].append(r)
            print(f"ours {c:13s} run {k + 1}: {r['wall_seconds']:7.2f} s, {r['iterations']} it, "
                  f"max dev {r['max_dev']:.4f}, load {r['loadavg_1m']:.2f}", flush=True)
        if have_of and not a.ours_only:
            runs_of.append(openfoam())
            print(f"OpenFOAM           run {k + 1}: {runs_of[-1]['wall_s']:7.2f} s, "
                  f"{runs_of[-1]['iterations']} it, max dev "
                  f"{max(runs_of[-1]['max_dev_u_ghia'], runs_of[-1]['max_dev_v_ghia']):.4f}, "
                  f"load {runs_of[-1]['loadavg_1m_at_start']:.2f}", flush=True)
    med = {c: statistics.median(r["wall_seconds"] for r in runs[c]) for c in CONFIGS}
    dev = max(r["max_dev"] for c in CONFIGS for r in runs[c])
    out = {"case": f"lid-driven cavity Re {RE}, {N}^2", "repeats": a.repeats,
           "ours": {c: {"median_wall_s": med[c], "iterations": runs[c][0]["iterations"],
                        "runs": runs[c]} for c in CONFIGS},
           "checks": [{"check": f"ours within {GHIA_TOL} of Ghia", "value": dev,
                       "pass": dev <= GHIA_TOL}],
           "note": "shared 2-core machine, other engineers' jobs running: loaded timings, "
                   "taken alternately"}
    for c in CONFIGS:
        print(f"ours {c:13s}: median {med[c]:6.2f} s ({runs[c][0]['iterations']} SIMPLEC "
              f"iterations, {med[c] / runs[c][0]['iterations'] * 1e3:.2f} ms each)")
    print(f"ours: max deviation from Ghia {dev:.4f}")
    if runs_of:
        t_of = statistics.median(r["wall_s"] for r in runs_of)
        dev_of = max(max(r["max_dev_u_ghia"], r["max_dev_v_ghia"]) for r in runs_of)
        out["openfoam"] = {"median_wall_s": t_of, "iterations": runs_of[0]["iterations"],
                           "max_dev": dev_of, "runs": runs_of}
        out["ratio_ours_over_openfoam"] = {c: med[c] / t_of for c in CONFIGS}
        out["ratio_per_run_pair"] = {c: [r["wall_seconds"] / o["wall_s"]
                                         for r, o in zip(runs[c], runs_of)] for c in CONFIGS}
        out["checks"].append({"check": f"{HEADLINE} / OpenFOAM wall time <= {RATIO_TARGET}",
                              "value": med[HEADLINE] / t_of,
                              "pass": med[HEADLINE] / t_of <= RATIO_TARGET})
        print(f"OpenFOAM          : median {t_of:6.2f} s ({runs_of[0]['iterations']} iterations, "
              f"{t_of / runs_of[0]['iterations'] * 1e3:.2f} ms each), max dev from Ghia "
              f"{dev_of:.4f}")
        for c in CONFIGS:
            print(f"ratio ours ({c}) / OpenFOAM: {med[c] / t_of:.3f}")
    else:
        print("simpleFoam not found: OpenFOAM not run (apt-get install openfoam)")
    out["pass"] = all(c["pass"] for c in out["checks"])
    if not a.ours_only:
        write_json("cavity_vs_openfoam", out)
    print("PASS" if out["pass"] else "FAIL")
    return 0 if out["pass"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
