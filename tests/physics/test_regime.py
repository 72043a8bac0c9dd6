"""Regime selection (Sec. 2.2)."""

import pytest

from cfddem.physics.constants import Z0
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.regime import select_regime
from cfddem.physics.single_sphere import terminal_velocity

AIR = fluid("air_300K")
R = 25e-6


def regime(mat, h_min, hamaker=None, l0=AIR.l0, v0_over_ut=0.2):
    m = material(mat)
    u_t = terminal_velocity(2 * R, m.rho_p, AIR.rho_f, AIR.mu, "stokes")
    a = m.hamaker if hamaker is None else hamaker
    return select_regime(PairGeometry(R, R, m.rho_p, m.rho_p), AIR.mu, l0, a, h_min, R,
                         v0_over_ut * u_t)


def test_fcc_rough_is_case1_continuum():
    r = regime("fcc", 0.1 * R)
    assert (r.case, r.law, r.slip, r.vdw) == (1, "k1", False, False)
    assert "Case 1" in r.reasons[0] and "A = 0" in r.reasons[-1]


def test_gb_rough_is_case2_slip_without_vdw():
    r = regime("gb", R / 1000)
    assert (r.case, r.law, r.slip, r.vdw) == (2, "slip_k2", True, False)
    assert abs(r.vdw_delta_e) < 1e-3
    # 1 - g_slip / g_continuum at h_min, both from the Reynolds-pressure double quadrature of
    # tests/physics/test_near_contact (eq. 14 with l0, eq. 11 with l0 = 0; same R = 25 um)
    from tests.physics.test_near_contact import R as R_NC
    from tests.physics.test_near_contact import _pressure_force

    assert R_NC == R
    want = 1 - _pressure_force(R / 1000, AIR.l0, R) / _pressure_force(R / 1000, 0.0, R)
    assert r.slip_correction == pytest.approx(want, rel=1e-7)  # quadrature epsrel 1e-11


def test_gb_smooth_is_case3():
    r = regime("gb", Z0)
    assert (r.case, r.law, r.slip, r.vdw) == (3, "slip_k15", True, True)
    assert r.h_collapse > Z0


def test_smooth_without_attraction_is_case2_and_continuum_liquid_is_case1():
    r = regime("gb", Z0, hamaker=0.0)
    assert (r.case, r.vdw) == (2, False)
    r = regime("fcc", 1e-3 * R, l0=0.0)
    assert (r.case, r.slip) == (1, False)


def test_vdw_switched_on_when_it_changes_the_outcome():
    r = regime("gb", R / 1000, v0_over_ut=0.02)  # stops without vdW, creeps to contact with it
    assert r.case == 2 and r.vdw and "outcome" in r.reasons[-1]
