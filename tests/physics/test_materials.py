"""Table 1 presets and overrides."""

import pytest

from cfddem.physics.materials import fluid, material


def test_table1_presets():
    fcc, gb, air = material("fcc"), material("gb"), fluid("air_300K")
    assert (fcc.rho_p, fcc.young, fcc.poisson, fcc.roughness_over_r,
            fcc.hamaker) == (1400.0, 1.0e11, 0.28, 0.1, 0.0)
    assert (gb.rho_p, gb.young, gb.poisson, gb.roughness_over_r,
            gb.hamaker) == (2650.0, 8.0e10, 0.3, 1e-3, 1e-19)
    assert gb == material("glass_beads")
    assert (air.mu, air.rho_f, air.l0) == (1.94e-5, 1.16, 7.15e-8)


def test_overrides_and_errors():
    assert material("fcc", rho_p=1500, hamaker=None).rho_p == 1500.0
    assert fluid(l0=0.0).l0 == 0.0
    with pytest.raises(ValueError, match="allowed: 'fcc'"):
        material("steel")
    with pytest.raises(ValueError, match="allowed"):
        material("fcc", density=1.0)
