"""Every shipped case validates, describes its physics, and runs a few CFD steps in a temporary
directory (reusing the settled bed shipped beside its case.toml), writing every output, with
monitors equal to its golden file (tests/golden)."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import pyvista as pv

from cfddem.config import ConfigError
from cfddem.config.keys import apply_overrides, resolve
from cfddem.config.loader import read_case_toml
from cfddem.scenes import scene_module
from tests.golden.compare import compare_with_golden
from tests.golden.runs import run_case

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
    """The golden run of the case (tests/golden/runs.py, 3 CFD steps) with every output on:
    all files written, and the monitors equal to the committed tests/golden/<case>.json
    within the tolerances of tests/golden/compare.py (VTK output changes no monitor)."""
    rec, out = run_case(name, tmp_path, extra=("output.vtk_every={steps = 1}",))
    assert rec["summary"]["steps"] == 3
    for f in ("config.resolved.json", "monitors.csv", "summary.json", "particles.pvd",
              "gas.pvd", "bed.png"):
        assert (out / f).is_file(), f
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_particles"] == rec["summary"]["n_particles"]
    assert len(list(out.glob("particles_*.vtu"))) >= 4
    compare_with_golden(rec)
    if "passages" in summary:  # fine-powder cases: the passage record and the agglomerates
        for f in ("agglomerates.csv", "agglomerate_sizes.csv", "agglomerate_lifetimes.csv",
                  "passages.png"):
            assert (out / f).is_file(), f
        events = pd.read_parquet(out / "passages")
        assert len(events) == summary["passages"] > 0
        assert set(events["outcome"].unique()) <= {"escaped", "captured", "released", "open"}
        closed = events["outcome"] != "open"  # open passages have no exit time yet
        assert np.all(events["t_out"][closed] >= events["t_in"][closed])
        assert events["t_out"][~closed].isna().all()
        # the impulse split closes on the recorded velocities, per passage, at the bed's own
        # DEM step with gas forces, walls and gravity (cfddem/dem/near.py; issue 23's bound
        # 1e-3 of m_eff |v_in|, of m_eff max(|v_in|, |v_out|) here: passages opened at set-up
        # in the bed at rest enter with v_in = 0; measured ~1e-12 of it). The passages closed
        # in these 3 CFD steps (none in cohesive_bed, whose 0.008 s run in
        # validation/agglomeration/bed_vs_pair.py measures it at scale)
        done = events[closed]
        m, v_in, v_out = done["m_eff"], done["v_in"], done["v_out"]
        split = done["j_pair"] + done["j_ext"] + done["j_geo"]
        scale = m * np.maximum(v_in.abs(), v_out.abs())
        assert ((m * (v_out - v_in) - split).abs() < 1e-3 * scale).all()
        last = sorted(out.glob("particles_*.vtu"))[-1]
        agg = pv.read(last).point_data["agglomerate"]
        assert agg.shape == (summary["n_particles"],)
        sizes = pd.read_csv(out / "agglomerate_sizes.csv")
        assert np.all(agg >= -1) and sizes.shape[0] > 0


def test_bad_keys_are_errors_naming_the_key():
    with pytest.raises(ConfigError, match="coupling.drag"):
        load(CASES / "bubbling_bed", ["coupling.drag=stokes"])
    with pytest.raises(ConfigError, match="particles.diamter"):
        load(CASES / "bubbling_bed", ["particles.diamter=1e-3"])
    with pytest.raises(ConfigError, match="output.vtk_every"):  # typed by the schema
        load(CASES / "bubbling_bed", ["output.vtk_every={every = 3}"])
    scene, cfg = load(CASES / "bubbling_bed", ["particles.bed_mass=0.01"])
    with pytest.raises(ConfigError, match="exactly one of particles.count"):
        scene.describe(cfg)


def test_central_jet_covers_the_cells_inside_its_width():
    from cfddem.bed.build import jet_faces
    from cfddem.config.typed import typed

    # (domain.height raised: 2500 particles need 0.105 m of insertion lattice in 0.027 m)
    scene, cfg = load(CASES / "bubbling_bed", ["domain.nx=9", "domain.width=0.027",
                                                "domain.height=0.12",
                                                "inlet.jet_width=0.004",
                                                "inlet.jet_velocity=3.0"])
    # cells 3 mm wide
    assert jet_faces(typed(cfg, scene.SCHEMA)).tolist() == [False] * 4 + [True] + [False] * 4
    assert any("central jet 3 m/s over 1 cell" in line for line in scene.describe(cfg))
    _, cfg = load(CASES / "bubbling_bed", ["domain.nx=8", "inlet.jet_width=0.002"])
    with pytest.raises(ConfigError, match="inlet.jet_width"):
        scene.describe(cfg)
