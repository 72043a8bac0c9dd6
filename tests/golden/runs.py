"""One short, fixed run of every shipped case (cases/*/case.toml), reduced to the numbers a
refactor must not change: the monitors of the bed scene, row by row, and the pair scene's
summary (exact solution and its DEM run). Used by tests/golden/test_golden.py to compare with
the committed tests/golden/<case>.json, and by ``python -m tests.golden.regen`` to rewrite them.

Bed cases run ``STEPS`` CFD steps of ``DT_CFD`` from their shipped settled bed (monitors every
step); the pair case evaluates the exact collision and simulates it with the DEM (path
scheme). Deterministic for a fixed thread count, and (cfddem/dem/threads.py) across thread
counts; the tolerances in test_golden.py state the measured variation.
"""

from __future__ import annotations

import csv
import math
import shutil
from pathlib import Path

import numpy as np

from cfddem.config.keys import apply_overrides, resolve
from cfddem.config.loader import read_case_toml
from cfddem.physics.materials import fluid
from cfddem.scenes import scene_module

ROOT = Path(__file__).resolve().parents[2]
CASES_DIR = ROOT / "cases"
GOLDEN_DIR = Path(__file__).resolve().parent
CASES = sorted(p.parent.name for p in CASES_DIR.glob("*/case.toml"))
STEPS, DT_CFD = 3, 1e-4
BED_OVERRIDES = [f"run.end_time={STEPS * DT_CFD:g}", f"run.dt_cfd={DT_CFD:g}", "run.progress=false",
                 "output.monitors_every={steps = 1}"]
"""The golden run of a bed case; output settings (VTK on or off) may be added: they change no
monitor (checked by tests/cases/test_shipped_cases.py, which runs with VTK every step)."""
PAIR_OVERRIDES = ["output.figure=false", "dem.run=true"]
ULPS = 4
"""Largest perturbation of :func:`perturb_case`, in units in the last place: the size of the
differences another CPU's vector paths and libm leave in the first steps of a run."""


def _nudge(a, rng: np.random.Generator) -> np.ndarray:
    """``a`` with every element moved by a random whole number of ulps in [-ULPS, ULPS]."""
    a = np.asarray(a, dtype=float)
    return a + rng.integers(-ULPS, ULPS + 1, a.shape) * np.spacing(a)


def perturb_case(case: Path, cfg: dict, seed: int) -> None:
    """Move a case's starting point by a few ulps, as another machine's rounding would: the
    positions of every settled-bed or positions file shipped in the copied case folder
    ``case`` (its hash kept, so it is still used), and in the resolved configuration ``cfg``
    (changed in place) the gas density and viscosity (every gas coefficient then differs in
    its last bits, as another CPU's arithmetic makes them), a placed bed's height and the
    pair's impact velocity."""
    rng = np.random.default_rng(seed)
    for path in sorted(case.glob("*.npz")):
        with np.load(path) as f:
            arrays = {k: f[k] for k in f.files}
        key = "x" if "x" in arrays else "positions"
        arrays[key] = _nudge(arrays[key], rng)
        np.savez(path, **arrays)
    if cfg["case"]["scene"] == "bed":
        gas = cfg["gas"]
        preset = fluid(gas["fluid"])
        gas["rho"] = float(_nudge(gas["rho"] if gas["rho"] is not None else preset.rho_f, rng))
        gas["mu"] = float(_nudge(gas["mu"] if gas["mu"] is not None else preset.mu, rng))
        if cfg["bed"]["place_height"] is not None:
            cfg["bed"]["place_height"] = float(_nudge(cfg["bed"]["place_height"], rng))
    if cfg["case"]["scene"] == "pair":
        c = cfg["collision"]
        for k in ("v0", "v0_over_ut", "st"):
            if c.get(k) is not None:
                c[k] = float(_nudge(c[k], rng))


def _load(case_dir: Path, overrides):
    _, raw = read_case_toml(case_dir)
    raw = apply_overrides(raw, list(overrides))
    scene = scene_module(raw)
    return raw["case"]["scene"], scene, resolve(raw, scene.SCHEMA)


def scene_of(name: str) -> str:
    """The scene kind (``case.scene``) of shipped case ``name``."""
    return _load(CASES_DIR / name, [])[0]


def _numbers(d, prefix=""):
    """Flatten the numeric leaves of a nested summary: {'exact.e': 0.94, ...}."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_numbers(v, key + "."))
        elif isinstance(v, bool) or (isinstance(v, (int, float)) and math.isfinite(v)):
            out[key] = float(v)
    return out


def run_case(name: str, work: Path, extra=("output.vtk=false",),
             perturb: int | None = None) -> tuple[dict, Path]:
    """Run case ``name`` short in ``work`` (a scratch directory); returns the golden record
    ``{"case", "scene", "overrides", "monitors": [row, ...]}`` (bed) or ``{..., "summary"}``
    (pair), every value a float, and the output directory. ``extra``: further overrides of
    output settings of the bed scene only (they are not part of the record). ``perturb``: a
    seed of :func:`perturb_case` (the run then starts a few ulps away from the golden one)."""
    case = work / name
    shutil.copytree(CASES_DIR / name, case, ignore=shutil.ignore_patterns("output"))
    kind = _load(case, [])[0]
    overrides = BED_OVERRIDES if kind == "bed" else PAIR_OVERRIDES
    _, scene, cfg = _load(case, [*overrides, *(extra if kind == "bed" else ())])
    if perturb is not None:
        perturb_case(case, cfg, perturb)
    out = work / f"{name}_out"
    summary = scene.run(case, cfg, out)
    rec = {"case": name, "scene": kind, "overrides": overrides}
    if kind == "bed":
        assert summary["status"] == "completed", summary
        rows = list(csv.DictReader((out / "monitors.csv").open()))
        rec["monitors"] = [{k: float(v) for k, v in r.items()} for r in rows]
        rec["summary"] = {k: float(summary[k]) for k in ("steps", "n_particles", "passages")
                          if k in summary}
    else:
        rec["summary"] = {k: v for k, v in _numbers(summary).items()
                          if not k.endswith("wall_s")}  # wall time is no result
    return rec, out
