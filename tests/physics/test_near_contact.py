"""Near-contact laws against independent numerics and their limits."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from cfddem.physics import near_contact as nc
from cfddem.physics.lubrication_quadrature import numerical_resistance

R = 25e-6
MU = 1.94e-5
L0 = 7.15e-8
R_EFF, R_CUT = R / 2, R


def table_for(name, l0=L0, r2=R):
    return nc.law_table(name, R, r2, l0)


@pytest.mark.parametrize("name", list(nc.LAW_IDS))
def test_impulse_is_integral_of_resistance(name):
    lid = nc.LAW_IDS[name]
    t = table_for(name)
    for h_b, h_a in [(1e-9, 1e-7), (2.5e-8, 2.5e-5), (2.5e-6, 2.5e-5)]:
        kinks = [math.log(0.01 * R)] if h_b < 0.01 * R < h_a else []
        if name == "numerical":  # piecewise in ln h: split at the table nodes
            nodes = t[nc.T_U0] + t[nc.T_DU] * np.arange(int(t[nc.T_N])) + math.log(R)
            kinks = list(nodes[(nodes > math.log(h_b)) & (nodes < math.log(h_a))])
        ref = quad(lambda u: math.exp(u) * nc.lub_resistance(lid, math.exp(u), R_EFF, R_CUT, MU,
                                                            L0, t),
                   math.log(h_b), math.log(h_a), epsabs=0, epsrel=1e-12,
                   limit=max(200, 4 * len(kinks)), points=kinks or None)[0]
        got = nc.lub_impulse(lid, h_a, h_b, R_EFF, R_CUT, MU, L0, t)
        assert got == pytest.approx(ref, rel=1e-8, abs=1e-30)


def _pressure_force(h, l0, upper):
    """Independent route: eq. (5)-type pressure (p -> 0 at infinity, paraboloid gap) by
    quadrature of dp/dr, then F = int_0^upper 2 pi r p dr (double quadrature)."""
    a = 6 * l0

    def p(r):  # int_r^inf 6 mu s / (H^2 (H + a)) ds, with H = H(r) t, dH = 2 s ds / R
        gap = h + r * r / R
        return 3 * MU * R / gap ** 2 * quad(lambda t: 1 / (t * t * (t + a / gap)), 1, np.inf,
                                            epsabs=0, epsrel=1e-13)[0]

    return quad(lambda q: 2 * math.pi * math.exp(2 * q) * p(math.exp(q)), math.log(1e-7 * R),
                math.log(upper), epsabs=0, epsrel=1e-11, points=[math.log(math.sqrt(h * R))],
                limit=200)[0]


@pytest.mark.parametrize("h", [0.01 * R, 0.3 * R, R])
def test_eq11_and_eq14_against_pressure_quadrature(h):
    assert nc.lub_resistance(nc.LAW_PARABOLOID_R, h, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE) == \
        pytest.approx(_pressure_force(h, 0.0, R), rel=1e-8, abs=0)
    assert nc.lub_resistance(nc.LAW_SLIP, h, R_EFF, R_CUT, MU, L0, nc.EMPTY_TABLE) == \
        pytest.approx(_pressure_force(h, L0, R), rel=1e-8, abs=0)


def _k1(x):  # eq. (10), as printed, clamped to its fitted range 0.01 <= h/R <= 1
    lg = math.log10(min(max(x, 0.01), 1.0))
    return 1.041 - 0.281 * lg - 0.035 * lg ** 2


def _k2(x):  # eq. (13), as printed
    lg = math.log10(min(x, 1.0))
    return 1.309 - 0.082 * lg - 0.009 * lg ** 2


@pytest.mark.parametrize("h", [1e-3 * R, 0.05 * R, 0.5 * R])
def test_every_law_against_its_paper_formula(h):
    """Identical spheres (r_eff = R/2, integrated to R): eq. (6), eq. (11), K1 x eq. (11),
    eq. (14) (as the pressure quadrature above), K2 x eq. (14), 1.5 x eq. (14), the exact-gap
    quadrature, and no force for ``none``."""
    eq11 = 1.5 * math.pi * MU * R ** 2 * (1 / h - 1 / (h + R))
    eq14 = _pressure_force(h, L0, R)
    want = {"none": 0.0, "classical": 1.5 * math.pi * MU * R ** 2 / h, "paraboloid_r": eq11,
            "k1": _k1(h / R) * eq11, "slip": eq14, "slip_k2": _k2(h / R) * eq14,
            "slip_k15": 1.5 * eq14,
            "numerical": numerical_resistance(h, R, R, MU, L0)}
    # measured: closed forms within 4e-12 of the quadrature (its epsrel 1e-11: tolerance 1e-10);
    # the numerical law's cubic-Hermite table within 1.3e-8 at h = 0.5 R (tolerance 5e-8)
    assert set(want) == set(nc.LAW_IDS)
    for name, lid in nc.LAW_IDS.items():
        got = nc.lub_resistance(lid, h, R_EFF, R_CUT, MU, L0, table_for(name))
        rel = 5e-8 if name == "numerical" else 1e-10
        assert got == pytest.approx(want[name], rel=rel, abs=0), name


def test_eq6_and_fig3_half_at_h_equal_r():
    assert nc.lub_resistance(nc.LAW_CLASSICAL, 0.1 * R, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE) == \
        pytest.approx(1.5 * math.pi * MU * R ** 2 / (0.1 * R), rel=1e-13, abs=0)  # 11 roundings
    ratio = nc.lub_resistance(nc.LAW_PARABOLOID_R, R, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE) \
        / nc.lub_resistance(nc.LAW_CLASSICAL, R, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE)
    assert ratio == pytest.approx(0.5, rel=1e-12)  # Fig. 3: integrating to R halves F at h0 = R


def test_numerical_law_table_against_direct_quadrature():
    for l0 in (0.0, L0):
        t = nc.law_table("numerical", R, R, l0)
        for h in (4e-10, 3e-8, 2.5e-6, 1.3e-5, R):
            got = nc.lub_resistance(nc.LAW_NUMERICAL, h, R_EFF, R_CUT, MU, l0, t)
            assert got == pytest.approx(numerical_resistance(h, R, R, MU, l0), rel=1e-7, abs=0)


def test_slip_tends_to_continuum_as_l0_vanishes():
    for h in (1e-3 * R, 0.1 * R, R):
        cont = nc.lub_resistance(nc.LAW_PARABOLOID_R, h, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE)
        for l0 in (1e-8, 1e-10, 1e-12):
            dev = abs(nc.lub_resistance(nc.LAW_SLIP, h, R_EFF, R_CUT, MU, l0,
                                        nc.EMPTY_TABLE) / cont - 1)
            assert 0.5 * l0 / h < dev < 3.0 * l0 / h  # first order in l0/h (about 2 l0/h)
        cimp = nc.lub_impulse(nc.LAW_PARABOLOID_R, R, h, R_EFF, R_CUT, MU, 0, nc.EMPTY_TABLE)
        simp = nc.lub_impulse(nc.LAW_SLIP, R, h, R_EFF, R_CUT, MU, 1e-12, nc.EMPTY_TABLE)
        # first order in l0/h as the force above: the impulse from h on within 3 l0 / h
        # (measured 1.3e-5 at h = 1e-3 R against 1.2e-4; rel=1e-6 held only through pytest's
        # default abs 1e-12, above these 1e-13 N s impulses)
        assert simp == pytest.approx(cimp, rel=3 * 1e-12 / h, abs=0)


def test_eq15_is_the_small_gap_limit_of_eq14():
    l0 = 1e-4  # l0 >> h, and 6 l0 << R so the (h + R) term is small
    r = 1.0
    for h in (1e-9, 1e-8):
        g14 = nc.lub_resistance(nc.LAW_SLIP, h, r / 2, r, MU, l0, nc.EMPTY_TABLE)
        g15 = nc.slip_limit_resistance(h, r / 2, MU, l0)
        # eq. (15) drops the O(1) term: g14 / g15 = 1 - 1 / ln(6 l0 / h) + ...
        assert g14 / g15 == pytest.approx(1 - 1 / math.log(6 * l0 / h), abs=1e-4)


def test_sphere_wall_limit():
    """R2 -> inf: the pair laws tend to the sphere-wall laws (r_eff = r_cut = R1)."""
    from cfddem.physics.pair_geometry import cut_gap, reduced_radius

    wall_table = nc.law_table("numerical", R, math.inf, L0)
    for name in nc.LAW_IDS:
        lid = nc.LAW_IDS[name]
        t_wall = nc.law_table(name, R, math.inf, L0) if name != "numerical" else wall_table
        g_wall = nc.lub_resistance(lid, 0.01 * R, R, R, MU, L0, t_wall)
        r2 = 1e6 * R
        r_eff = reduced_radius(R, r2)
        g_big = nc.lub_resistance(lid, 0.01 * R, r_eff, R, MU, L0,
                                  nc.law_table(name, R, r2, L0))
        assert g_big == pytest.approx(g_wall, rel=1e-5)
    assert cut_gap(R, R) == pytest.approx(R / 2, rel=1e-14, abs=0)  # 6 roundings <= 6.7e-16
    # sphere-wall classical law is the well-known 6 pi mu R^2 / h
    assert nc.lub_resistance(nc.LAW_CLASSICAL, 1e-7, R, R, MU, 0, nc.EMPTY_TABLE) == \
        pytest.approx(6 * math.pi * MU * R ** 2 / 1e-7)


def test_vdw_force_and_energy():
    a = 1e-19
    # eq. (17); 3 roundings a side
    assert nc.vdw_force(1e-9, R / 2, a, nc.Z0) == pytest.approx(a * R / (12e-18), rel=1e-14,
                                                                abs=0)
    assert nc.vdw_force(1e-11, R / 2, a, nc.Z0) == nc.vdw_force(nc.Z0, R / 2, a, nc.Z0)
    assert nc.vdw_force(1e-9, R / 2, 0.0, nc.Z0) == 0.0
    # in ln h up to e^40 Z0 (the tail beyond is 4e-18 of it), epsabs=0: with quad's default
    # epsabs 1.5e-8 over (Z0, inf) the 5e-16 J integral came out 3e-22, and pytest's default
    # abs 1e-12 still passed it
    e = quad(lambda q: nc.vdw_force(math.exp(q), R / 2, a, nc.Z0) * math.exp(q),
             math.log(nc.Z0), math.log(nc.Z0) + 40.0, epsabs=0, epsrel=1e-12, limit=200)[0]
    assert nc.vdw_energy(nc.Z0, R / 2, a, nc.Z0) == pytest.approx(e, rel=1e-10, abs=0)
    assert nc.vdw_energy(nc.Z0, R / 2, a, nc.Z0) == pytest.approx(a * R / (12 * nc.Z0),
                                                                  rel=1e-14, abs=0)


def test_table_validity_check():
    t = nc.law_table("slip_k2", R, R, L0)
    assert nc.table_matches(t, "slip_k2", R, R, L0)
    assert not nc.table_matches(t, "slip_k2", 2 * R, 2 * R, L0)
    assert nc.table_matches(nc.law_table("k1", R, R, 0), "k1", 3 * R, math.inf, L0)
    with pytest.raises(ValueError, match="allowed"):
        nc.law_id("kone")
