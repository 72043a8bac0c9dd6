"""Isolated-pair theory: the paper's stated numbers, closed forms against exact integrals."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from cfddem.physics import pair_theory as pt
from cfddem.physics.constants import Z0
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.single_sphere import min_fluidization_wen_yu, terminal_velocity

AIR = fluid("air_300K")
R = 25e-6
FCC = material("fcc")
GB = material("gb")
FCC_PAIR = PairGeometry(R, R, FCC.rho_p, FCC.rho_p)
GB_PAIR = PairGeometry(R, R, GB.rho_p, GB.rho_p)
U_T = terminal_velocity(2 * R, FCC.rho_p, AIR.rho_f, AIR.mu, "stokes")
U_T_GB = terminal_velocity(2 * R, GB.rho_p, AIR.rho_f, AIR.mu, "stokes")


def fcc(law="k1"):
    return pt.PairModel(FCC_PAIR, AIR.mu, 0.0, law)


def test_stokes_number_is_eq20_with_one_particle_mass():
    m = FCC_PAIR.m1
    # 12 roundings over both forms: <= 1.3e-15; 10x
    assert fcc().stokes_number(0.01) == pytest.approx(m * 0.01 / (6 * math.pi * AIR.mu * R ** 2),
                                                      rel=1e-13, abs=0)
    assert fcc().stokes_number(1.0) == pytest.approx(400.9, abs=0.1)


def test_fcc_paper_outcomes_fig10():
    """u_mf and u_t/50 never touch, u_t/20 touches but cannot escape, e -> 1 towards u_t."""
    model = fcc()
    u_mf = min_fluidization_wen_yu(2 * R, FCC.rho_p, AIR.rho_f, AIR.mu)
    for v0 in (u_mf, U_T / 50):
        assert pt.collide(model, v0, R, 0.1 * R).stage == "no_contact"
        assert pt.paper_closed_form(model, v0, R, 0.1 * R)["e"] == 0.0
    r20 = pt.collide(model, U_T / 20, R, 0.1 * R)
    assert r20.contact and not r20.escape
    es = [pt.collide(model, U_T / k, R, 0.1 * R).e for k in (10, 5, 2, 1)]
    assert np.all(np.diff(es) > 0) and es[-1] > 0.94


def test_fcc_characteristic_function_against_exact_k1_integral():
    crit = pt.critical_numbers(fcc(), R, 0.1 * R)
    f1 = pt.characteristic_f1(R, R) - pt.characteristic_f1(0.1 * R, R)
    assert f1 == pytest.approx(2.0025, abs=1e-4)  # eq. (26): St_e* = 2 St_c*
    assert crit["st_e"] == pytest.approx(2 * crit["st_c"])
    assert crit["st_e"] == pytest.approx(f1, rel=0.01)  # fit of the K1 integral, ~0.6 % off
    assert crit["st_e"] != pytest.approx(f1, rel=1e-3)


def test_fig9_force_ratio_about_20():
    model = fcc()
    res = pt.collide(model, U_T / 5, R, 0.1 * R)
    ratio = model.resistance_at(0.1 * R) * res.v_contact / (model.resistance_at(R) * U_T / 5)
    assert ratio == pytest.approx(20, rel=0.05)


@pytest.mark.parametrize("h_min_over_r", [0.1, 0.01, 0.001])
def test_lubrication_negligible_above_st_1000(h_min_over_r):
    model = fcc()
    v0 = 1000 * model.stokes_scale / model.m_eff
    assert 1 - pt.collide(model, v0, R, h_min_over_r * R).e < 0.01


def test_eq27_is_the_integral_of_eq14_without_k2():
    for h_min in (R / 1000, 10 * Z0):
        f2 = pt.characteristic_f2(R, R, AIR.l0) - pt.characteristic_f2(h_min, R, AIR.l0)
        slip = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip")
        assert pt.critical_numbers(slip, R, h_min)["st_e"] == pytest.approx(f2, rel=1e-9)
        k2 = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k2")
        assert pt.critical_numbers(k2, R, h_min)["st_e"] > 1.3 * f2


def test_general_contact_restitution_eq22():
    model = fcc()
    crit = pt.critical_numbers(model, R, 0.1 * R, e_c=0.8)
    v0 = 3 * crit["v_e"]
    res = pt.collide(model, v0, R, 0.1 * R, e_c=0.8)
    st = model.stokes_number(v0)
    assert res.e == pytest.approx(0.8 - 1.8 * crit["st_c"] / st, rel=1e-12)
    assert crit["st_e"] == pytest.approx(crit["st_c"] * (1 + 1 / 0.8))
    just_below = pt.collide(model, 0.999 * crit["v_e"], R, 0.1 * R, e_c=0.8)
    assert just_below.contact and not just_below.escape


def test_impulse_against_independent_quadrature_of_eq11():
    model = fcc("paraboloid_r")
    # epsabs=0: quad's default 1.5e-8 exceeds this 1e-13 N s impulse and stopped it at 3e-11
    ref = quad(lambda h: 1.5 * math.pi * AIR.mu * R ** 2 * (1 / h - 1 / (h + R)), 0.1 * R, R,
               epsabs=0, epsrel=1e-13)[0]
    assert model.impulse(R, 0.1 * R) == pytest.approx(ref, rel=1e-11, abs=0)


def test_gb_case3_collapse_distance_order_1e_minus_9():
    h = pt.collapse_distance_eq18(GB_PAIR.r_eff, AIR.mu, AIR.l0, U_T_GB / 5, GB.hamaker)
    assert 1e-9 <= h < 3e-9
    lhs = 0.75 * math.pi * AIR.mu * R ** 2 * (U_T_GB / 5) / AIR.l0 * math.log(6 * AIR.l0 / h)
    assert lhs == pytest.approx(GB.hamaker * R / (12 * h ** 2), rel=1e-9, abs=0)  # eq. (18)


def test_vdw_vanishing_hamaker_recovers_lubrication_only():
    base = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k15")
    weak = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k15", hamaker=1e-30)
    for v0 in (U_T_GB / 5, U_T_GB):
        assert pt.collide(weak, v0, R, 10 * Z0).e == pytest.approx(
            pt.collide(base, v0, R, 10 * Z0).e, abs=1e-7)


def test_vdw_adds_energy_on_approach_and_removes_it_on_rebound():
    base = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k15")
    vdw = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k15", hamaker=GB.hamaker)
    r0 = pt.collide(base, U_T_GB / 5, R, Z0)
    r1 = pt.collide(vdw, U_T_GB / 5, R, Z0)
    assert r1.v_contact > r0.v_contact and r1.e < r0.e
    assert abs(r1.e - r0.e) < 1e-3  # the paper: vdW barely changes e (Sec. 2.3)
    v_e = pt.critical_escape_velocity(vdw, R, Z0)
    assert pt.collide(vdw, 1.001 * v_e, R, Z0).escape
    assert not pt.collide(vdw, 0.999 * v_e, R, Z0).escape


def test_reduced_mass_reading_is_the_one_matching_the_paper():
    """With m instead of m/2 in eq. (2) the u_t/50 FCC pair would touch, against Fig. 10."""
    model = fcc()
    st_c = pt.critical_numbers(model, R, 0.1 * R)["st_c"]
    assert model.stokes_number(U_T / 50) < st_c  # reduced mass: never touches
    assert 2 * model.stokes_number(U_T / 50) > st_c  # full mass m: would touch


def test_sphere_wall_and_unequal_pairs():
    wall = PairGeometry(R, math.inf, FCC.rho_p, 0.0)
    assert (wall.r_eff, wall.m_eff, wall.r_cut) == (R, wall.m1, R)
    assert wall.a_cut == pytest.approx(R / 2, rel=1e-14, abs=0)  # 6 roundings <= 6.7e-16
    big = PairGeometry(R, 1e7 * R, FCC.rho_p, FCC.rho_p)
    assert big.r_eff == pytest.approx(R, rel=1e-6, abs=0) and big.m_eff == pytest.approx(wall.m1,
                                                                                  rel=1e-6, abs=0)
    for law in ("k1", "slip_k2"):
        a = pt.critical_numbers(pt.PairModel(wall, AIR.mu, AIR.l0, law), R, 0.01 * R)
        b = pt.critical_numbers(pt.PairModel(big, AIR.mu, AIR.l0, law), R, 0.01 * R)
        assert a["st_c"] == pytest.approx(b["st_c"], rel=1e-5)
    same = PairGeometry(R, R, FCC.rho_p, FCC.rho_p)
    assert (same.r_eff, same.m_eff, same.r_cut) == pytest.approx((R / 2, same.m1 / 2, R),
                                                                 rel=1e-14, abs=0)


def test_eq19_is_eq18_with_the_reduced_mass_energy_balance():
    """Solve eq. (18) with v(h) from m_eff dv = g dh of the eq. (18) law (1.5 x eq. 15),
    independently by quadrature, and compare with the eq. (19) root."""
    m, mu, l0, a = GB_PAIR.m1, AIR.mu, AIR.l0, GB.hamaker
    h0 = 20 * l0  # a short path, where the dropped h_c term stays small
    for v0 in (U_T_GB / 5, U_T_GB):
        st = m * v0 / (6 * math.pi * mu * R ** 2)
        e_hat = a * R / (6 * Z0 * m * v0 ** 2)
        h_c = pt.collapse_distance_eq19(st, e_hat, l0, Z0, h0)

        def g(h):
            return 0.75 * math.pi * mu * R ** 2 / l0 * math.log(6 * l0 / h)

        v_c = v0 - quad(g, h_c, h0, epsabs=0, epsrel=1e-12)[0] / (m / 2)
        dropped = 0.25 * h_c / l0 * math.log(h_c / l0 / 16.3) * 6 * math.pi * mu * R ** 2 / m
        # rel 5e-4: eq. (19) prints 16.3 for 6 e = 16.3097 (a 1e-4 relative effect here)
        assert g(h_c) * (v_c + dropped) == pytest.approx(a * R / (12 * h_c ** 2), rel=5e-4)


def test_collapse_on_path_is_where_vdw_equals_lubrication():
    model = pt.PairModel(GB_PAIR, AIR.mu, AIR.l0, "slip_k15", hamaker=GB.hamaker)
    v0 = U_T_GB / 5
    h_c = pt.collapse_distance_on_path(model, v0, R, Z0)
    v_c = v0 - model.impulse(R, h_c) / model.m_eff
    assert model.vdw_at(h_c) == pytest.approx(model.resistance_at(h_c) * v_c, rel=1e-8, abs=0)
    assert h_c > pt.collapse_distance(model, v0, Z0, R)  # the slower pair collapses earlier


def test_geometry_kernels_against_definitions():
    """The definitions of the pair_geometry docstring, evaluated here in plain Python (the
    exact gap as eq. 8 directly, at r where the cancellation costs nothing)."""
    from cfddem.physics import pair_geometry as pg

    for r1, r2 in ((R, R), (R, 3 * R), (R, math.inf)):
        wall = math.isinf(r2)
        r_eff = r1 if wall else r1 * r2 / (r1 + r2)
        # each: 3 roundings a side, <= 6.7e-16; 10x
        assert pg.reduced_radius(r1, r2) == pytest.approx(r_eff, rel=1e-14, abs=0)
        m1, m2 = 2e-9, (math.inf if wall else 5e-9)
        assert pg.reduced_mass(m1, m2) == pytest.approx(m1 if wall else m1 * m2 / (m1 + m2),
                                                        rel=1e-14, abs=0)
        assert pg.cut_radius(r1, r2) == min(r1, r2)
        assert pg.cut_gap(r_eff, R) == pytest.approx(R * R / (2 * r_eff), rel=1e-14, abs=0)
        r = 0.3 * R
        gap = 1e-7 + r1 - math.sqrt(r1 ** 2 - r ** 2)
        if not wall:
            gap += r2 - math.sqrt(r2 ** 2 - r ** 2)
        assert pg.exact_gap(1e-7, r, r1, r2) == pytest.approx(gap, rel=1e-12, abs=0)  # eq. (8)
    # eq. (8) for identical spheres, written without cancellation
    assert pg.exact_gap(1e-7, 0.3 * R, R, R) == pytest.approx(
        1e-7 + 2 * R - 2 * math.sqrt(R ** 2 - (0.3 * R) ** 2), rel=1e-12, abs=0)
