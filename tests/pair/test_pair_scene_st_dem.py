"""The pair scene's ``collision.st`` (v0 from the Stokes number, eq. 20) and ``dem.run`` (e_DEM
in the summary), against the formula and against cfddem.pair.dem_run called directly."""

import math

import pytest

from cfddem.config import ConfigError
from cfddem.config.keys import resolve
from cfddem.pair import scene
from cfddem.pair.dem_run import simulate_pair


def _cfg(**collision):
    return resolve({"case": {"scene": "pair"}, "particles": {"material": "gb"},
                    "collision": collision, "dem": {"run": True}, "output": {"figure": False,
                                                                             "n_points": 20}},
                   scene.SCHEMA)


def test_st_sets_v0_by_eq_20():
    b = scene.build(_cfg(st=30.0))
    m = b.model
    # eq. 20 evaluated in another order: 11 roundings <= 1.2e-15; and back: 12 more; 10x
    assert b.v0 == pytest.approx(30.0 * 12 * math.pi * m.mu * m.r_eff ** 2 / m.m_eff,
                                    rel=1e-13, abs=0)
    assert m.stokes_number(b.v0) == pytest.approx(30.0, rel=1e-13, abs=0)
    with pytest.raises(ConfigError, match="collision.st: not allowed with collision.v0"):
        scene.build(_cfg(st=30.0, v0=0.1))


def test_dem_run_adds_e_dem_of_pair_run(tmp_path):
    cfg = _cfg(st=1000.0)
    summary = scene.run(tmp_path, cfg, tmp_path)
    direct = simulate_pair(scene.build(cfg), "path")
    assert summary["dem"]["e_dem"] == direct["e_dem"] and summary["dem"]["steps"] == direct["steps"]
    assert summary["dem"]["e_error"] == direct["e_dem"] - summary["exact"]["e"]
    assert abs(summary["dem"]["e_error"]) < 0.005
