"""Ensembles of a chaotic case: the same case over several values of ``particles.seed``, run as
one :func:`cfddem.sweep`, and the statistics of a figure over the realisations.

Why the seed, and what it changes: a granular bed amplifies round-off (issue 13: the same
commit gave u_mf 0.834 m/s here and 0.812 on another machine), so one run is one draw. The
cases ship a settled bed (``initial_bed.npz``) whose stored hash covers the particle, domain,
bed and contact keys, ``particles.seed`` included (:mod:`cfddem.bed.initial`). Seed 1 (the
default) therefore reuses the shipped bed, and every other seed gives a new jitter of the
insertion lattice, settled by the DEM for ``bed.settle_time`` before the gas starts (and
cached under ``$CFDDEM_CACHE_DIR``): each realisation is a different packing of the same
particles, and everything after the settle is the case unchanged. Seeds are 1..n.

Statistics (:func:`stats`): mean, sample standard deviation (ddof = 1), standard error
sd / sqrt(n) and the 95 % half-width t_{0.975, n-1} sd / sqrt(n) of the mean (Student's t).
A check with tolerance ``tol`` on a relative error (:func:`judge`) reports three things:
``pass`` = |ensemble mean| < tol (the ensemble's verdict), ``pass_ci95`` = |mean| + half-width
< tol (the tolerance holds for the whole 95 % interval of the mean), and how many single
realisations pass on their own.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from scipy import stats as sps

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import cfddem
from cfddem.sweeps.table import read_result

SEED_KEY = "particles.seed"


def run(case: Path, overrides: list[str], n: int, sweep_dir: Path, jobs: int = 1,
        threads: int | None = None) -> list[dict]:
    """Run (or resume) the ``n`` realisations, seeds 1..n, as one sweep in ``sweep_dir``.

    Returns one dict per seed: seed, folder, status, error, config (resolved), summary,
    wall_s, started, ended, threads, load_start, load_end (``os.getloadavg()`` at the start
    and end of the point; None for points run before the sweeps recorded it).
    """
    if n < 1:
        raise ValueError(f"--ensemble = {n}: out of range; allowed: an integer >= 1")
    sweep_dir = Path(sweep_dir)
    sweep_dir.mkdir(parents=True, exist_ok=True)
    seeds = list(range(1, n + 1))
    df = cfddem.sweep(case, points=[{SEED_KEY: s} for s in seeds], out=sweep_dir,
                      overrides=overrides, workers=jobs, threads=threads)
    rows = []
    for seed, point in zip(seeds, df["point"]):
        folder = sweep_dir / point
        rec = read_result(folder) or {}
        rows.append({"seed": seed, "folder": folder, "status": rec.get("status"),
                     "error": rec.get("error"),
                     "config": json.loads((folder / "config.resolved.json").read_text()),
                     "summary": rec.get("summary"), "wall_s": rec.get("wall_s"),
                     "started": rec.get("started"), "ended": rec.get("ended"),
                     "threads": rec.get("threads"), "load_start": rec.get("load_start"),
                     "load_end": rec.get("load_end")})
    return rows


def stats(values) -> dict:
    """n, mean, sd (ddof 1), se, ci95 (t half-width of the mean), min, max of the finite
    values (None entries, e.g. a realisation without tracked bubbles, are left out)."""
    v = np.array([x for x in values if x is not None], dtype=float)
    v = v[np.isfinite(v)]
    n = int(v.size)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "se": None, "ci95": None, "min": None,
                "max": None}
    sd = float(np.std(v, ddof=1)) if n > 1 else None
    se = sd / np.sqrt(n) if sd is not None else None
    ci = float(sps.t.ppf(0.975, n - 1) * se) if se is not None else None
    return {"n": n, "mean": float(v.mean()), "sd": sd, "se": se, "ci95": ci,
            "min": float(v.min()), "max": float(v.max())}


def judge(rel_errors, tol: float) -> dict:
    """The ensemble check of a relative error against ``tol`` (module docstring)."""
    s = stats(rel_errors)
    errs = [e for e in rel_errors if e is not None]
    s.update({"tolerance": tol,
              "pass": bool(s["mean"] is not None and abs(s["mean"]) < tol),
              "pass_ci95": bool(s["ci95"] is not None and abs(s["mean"]) + s["ci95"] < tol),
              "realisations_passing": int(sum(abs(e) < tol for e in errs)),
              "realisations": len(errs)})
    return s


def timing(rows: list[dict]) -> list[dict]:
    """Per-realisation wall time, threads and machine load (for the JSON)."""
    return [{"seed": r["seed"], "status": r["status"], "wall_s": r["wall_s"],
             "threads": r["threads"], "load_start": r["load_start"], "load_end": r["load_end"]}
            for r in rows]
