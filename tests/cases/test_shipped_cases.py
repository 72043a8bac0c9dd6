"""Every shipped case validates, describes its physics, and runs a few CFD steps in a temporary
directory (reusing the settled bed shipped beside its case.toml), writing every output."""

import csv
import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
import pyvista as pv

from cfddem.config import ConfigError
from cfddem.config.keys import apply_overrides, resolve
from cfddem.config.loader import read_case_toml
from cfddem.scenes import scene_module

CASES = Path(__file__).parents[2] / "cases"
BED_CASES = sorted(p.parent.name for p in CASES.glob("*/case.toml")
                   if 'scene = "bed"' in p.read_text())


def load(case_dir, overrides=()):
    _, raw = read_case_toml(case_dir)
    raw = apply_overrides(raw, list(overrides))
    scene = scene_module(raw)
    return scene, resolve(raw, scene.SCHEMA)


@pytest.mark.parametrize("name", BED_CASES)
def test_case_checks_and_describes(name):
    scene, cfg = load(CASES / name)
    lines = scene.describe(cfg)
    assert any(line.startswith("near contact") for line in lines)
    assert any(line.startswith("drag") for line in lines)
    mode = next(line for line in lines if line.startswith("mode:"))
    assert f"domain.mode = '{cfg['domain']['mode']}'" in mode


@pytest.mark.parametrize("name", BED_CASES)
def test_case_runs_a_few_steps(name, tmp_path):
    case = tmp_path / name
    shutil.copytree(CASES / name, case, ignore=shutil.ignore_patterns("output"))
    scene, cfg = load(case, [f"run.end_time={3 * 1e-4}", "run.dt_cfd=1e-4",
                             "run.progress=false", "output.vtk_every={steps = 1}",
                             "output.monitors_every={steps = 1}"])
    out = tmp_path / "out"
    summary = scene.run(case, cfg, out)
    assert summary["status"] == "completed" and summary["steps"] == 3
    for f in ("config.resolved.json", "monitors.csv", "summary.json", "particles.pvd",
              "gas.pvd", "bed.png"):
        assert (out / f).is_file(), f
    rows = list(csv.DictReader((out / "monitors.csv").open()))
    assert len(rows) >= 4 and all(float(r["max_overlap"]) < 0.5 for r in rows)
    assert json.loads((out / "summary.json").read_text())["n_particles"] == summary["n_particles"]
    assert len(list(out.glob("particles_*.vtu"))) >= 4
    if "passages" in summary:  # fine-powder cases: the passage record and the agglomerates
        for f in ("agglomerates.csv", "agglomerate_sizes.csv", "agglomerate_lifetimes.csv",
                  "passages.png"):
            assert (out / f).is_file(), f
        events = pd.read_parquet(out / "passages")
        assert len(events) == summary["passages"] > 0
        assert set(events["outcome"].unique()) <= {"escaped", "captured", "released", "open"}
        last = sorted(out.glob("particles_*.vtu"))[-1]
        assert pv.read(last).point_data["agglomerate"].shape == (summary["n_particles"],)


def test_bad_keys_are_errors_naming_the_key():
    with pytest.raises(ConfigError, match="coupling.drag"):
        load(CASES / "bubbling_bed", ["coupling.drag=stokes"])
    with pytest.raises(ConfigError, match="particles.diamter"):
        load(CASES / "bubbling_bed", ["particles.diamter=1e-3"])
    scene, cfg = load(CASES / "bubbling_bed", ["output.vtk_every={every = 3}"])
    with pytest.raises(ConfigError, match="output.vtk_every"):
        scene.describe(cfg)
    scene, cfg = load(CASES / "bubbling_bed", ["particles.bed_mass=0.01"])
    with pytest.raises(ConfigError, match="exactly one of particles.count"):
        scene.describe(cfg)


def test_central_jet_covers_the_cells_inside_its_width():
    from cfddem.bed.build import jet_faces

    # (domain.height raised: 2500 particles need 0.105 m of insertion lattice in 0.027 m)
    scene, cfg = load(CASES / "bubbling_bed", ["domain.nx=9", "domain.width=0.027",
                                                "domain.height=0.12",
                                                "inlet.jet_width=0.004",
                                                "inlet.jet_velocity=3.0"])
    assert jet_faces(cfg).tolist() == [False] * 4 + [True] + [False] * 4  # cells 3 mm wide
    assert any("central jet 3 m/s over 1 cell" in line for line in scene.describe(cfg))
    _, cfg = load(CASES / "bubbling_bed", ["domain.nx=8", "inlet.jet_width=0.002"])
    with pytest.raises(ConfigError, match="inlet.jet_width"):
        scene.describe(cfg)
