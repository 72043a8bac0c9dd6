"""Isolated pair: e_DEM at the default time step against the exact integration, the bound-pair
capture criterion and its energy margin, and where the explicit near-contact scheme fails
while the path-impulse scheme does not."""

import dataclasses

import pytest

from cfddem.config.keys import resolve
from cfddem.dem import DEMFailure
from cfddem.dem.layout import E_V_OUT
from cfddem.pair import scene
from cfddem.pair.dem_run import CAPTURE_ENERGY, pair_dem_system, simulate_pair, vdw_work
from cfddem.physics.constants import Z0
from cfddem.physics.pair_theory import PairModel

CASES = {
    "case1_fcc": {"particles": {"material": "fcc"}},
    "case2_gb": {"particles": {"material": "gb"}},
    "case3_gb_vdw": {"particles": {"material": "gb"}, "near_contact": {"h_min": Z0}},
    "wall_fcc": {"particles": {"material": "fcc", "wall": True}},
}


def config_for(table, st):
    base = {"case": {"scene": "pair"}, **{k: dict(v) for k, v in table.items()}}
    model = scene.build(resolve(base, scene.SCHEMA)).model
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


def test_van_der_waals_capture_is_found():
    """Case 2 at St 3: the pair touches and is held by van der Waals (e = 0 exactly); the
    bound-pair criterion ends the run (before it, the pair sat in contact until t_max)."""
    cfg = config_for(CASES["case2_gb"], 3.0)
    assert scene.evaluate(cfg)["exact"]["e"] == 0.0
    dem = simulate_pair(scene.build(cfg))
    assert dem["outcome"] == "captured" and dem["touched"] and dem["e_dem"] == 0.0
    assert dem["dt"] == dem["dt_auto"]


def test_verlet_energy_error_of_a_vdw_collision_is_inside_the_capture_margin():
    """Without lubrication and contact damping the vdW + Hertz collision conserves energy:
    the exit speed equals v0. The DEM's energy error over the collision, at the automatic
    dt, must be well inside the capture margin CAPTURE_ENERGY x W(h_min) (cfddem.pair.dem_run)."""
    built = scene.build(config_for(CASES["case3_gb_vdw"], 30.0))
    m = built.model
    built = dataclasses.replace(built, model=PairModel(built.geometry, m.mu, m.l0, "none",
                                                       m.hamaker))
    dem = pair_dem_system(built)
    while not dem.event_table().shape[0]:
        dem.advance(20000)
    v_out = dem.event_table()[0, E_V_OUT]
    m_eff, v0 = built.geometry.m_eff, built.v0
    d_energy = 0.5 * m_eff * (v_out ** 2 - v0 ** 2)
    scale = vdw_work(built, built.h_min) + 0.5 * m_eff * v0 ** 2
    assert abs(d_energy) <= 0.1 * CAPTURE_ENERGY * scale


def soft_beads_in_water(st):
    """Smooth soft glass beads in water (E = 1e7 Pa, h_min = 1 nm, no slip): at the automatic
    time step the lubrication damping rate times dt is far above the explicit limit of 2."""
    table = {"particles": {"material": "gb"}, "gas": {"mu": 1e-3, "l0": 0.0, "rho": 1000.0},
             "near_contact": {"h_min": 1e-9, "law": "paraboloid_r", "van_der_waals": "off"}}
    cfg = config_for(table, st)
    built = scene.build(cfg)
    built = dataclasses.replace(built, material=dataclasses.replace(built.material, young=1e7))
    return cfg, built


def test_explicit_scheme_fails_where_path_scheme_holds():
    cfg, built = soft_beads_in_water(100.0)
    e_exact = scene.evaluate(cfg)["exact"]["e"]
    path = simulate_pair(built, "path")
    assert abs(path["e_dem"] - e_exact) <= 0.005
    g = 6 * 3.141592653589793 * 1e-3 * built.geometry.r_eff ** 2 / 1e-9
    assert g * path["dt"] / built.geometry.m_eff > 2.0  # the stiff regime
    try:
        explicit = simulate_pair(built, "explicit", dt=path["dt"])
    except DEMFailure:
        return  # blew up: the failure is reported, not hidden
    assert abs(explicit["e_dem"] - e_exact) > 0.05
