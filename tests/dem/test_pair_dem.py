"""Isolated pair: e_DEM at the default time step against the exact integration, and where the
explicit near-contact scheme fails while the path-impulse scheme does not."""

import dataclasses

import pytest

from cfddem.config.keys import resolve
from cfddem.dem import DEMFailure
from cfddem.dem.pair_run import simulate_pair
from cfddem.pair import scene
from cfddem.physics.constants import Z0

CASES = {
    "case1_fcc": {"particle": {"material": "fcc"}},
    "case2_gb": {"particle": {"material": "gb"}},
    "case3_gb_vdw": {"particle": {"material": "gb"}, "collision": {"hmin": Z0}},
    "wall_fcc": {"particle": {"material": "fcc", "wall": True}},
}


def config_for(table, st):
    base = {"case": {"scene": "pair"}, **{k: dict(v) for k, v in table.items()}}
    model = scene.build(resolve(base, scene.SCHEMA))["model"]
    base.setdefault("collision", {})["v0"] = st * model.stokes_scale / model.m_eff
    return resolve(base, scene.SCHEMA)


@pytest.mark.parametrize("st", [100.0, 1000.0])
@pytest.mark.parametrize("case", list(CASES))
def test_pair_restitution_matches_exact(case, st):
    cfg = config_for(CASES[case], st)
    e_exact = scene.evaluate(cfg)["exact"]["e"]
    dem = simulate_pair(scene.build(cfg))
    assert dem["outcome"] == "escaped" and dem["touched"]
    assert dem["dt"] == dem["dt_auto"]
    assert abs(dem["e_dem"] - e_exact) <= 0.005


def soft_beads_in_water(st):
    """Smooth soft glass beads in water (E = 1e7 Pa, h_min = 1 nm, no slip): at the automatic
    time step the lubrication damping rate times dt is far above the explicit limit of 2."""
    table = {"particle": {"material": "gb"}, "fluid": {"mu": 1e-3, "l0": 0.0, "rho_f": 1000.0},
             "collision": {"hmin": 1e-9}, "model": {"law": "paraboloid_r", "vdw": "off"}}
    cfg = config_for(table, st)
    built = scene.build(cfg)
    built["material"] = dataclasses.replace(built["material"], youngs_modulus=1e7)
    return cfg, built


def test_explicit_scheme_fails_where_path_scheme_holds():
    cfg, built = soft_beads_in_water(100.0)
    e_exact = scene.evaluate(cfg)["exact"]["e"]
    path = simulate_pair(built, "path")
    assert abs(path["e_dem"] - e_exact) <= 0.005
    g = 6 * 3.141592653589793 * 1e-3 * built["geometry"].r_eff ** 2 / 1e-9
    assert g * path["dt"] / built["geometry"].m_eff > 2.0  # the stiff regime
    try:
        explicit = simulate_pair(built, "explicit", dt=path["dt"])
    except DEMFailure:
        return  # blew up: the failure is reported, not hidden
    assert abs(explicit["e_dem"] - e_exact) > 0.05
