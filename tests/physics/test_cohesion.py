"""The van der Waals bond with the in-contact model (cfddem.physics.cohesion): the closed
forms against quadrature of the force laws, their limits and the softening rule (the DEM's
pair against the same energy: tests/dem/test_cohesive_bond.py)."""

import math

import pytest
from scipy.integrate import quad

from cfddem.physics.cohesion import hertz_overlap, softening_scale, vdw_bond
from cfddem.physics.contact import effective_moduli
from cfddem.physics.near_contact import vdw_force

R, RHO, A, Z0, H_MIN = 25e-6, 2650.0, 1e-19, 4e-10, 5e-9  # cases/cohesive_bed's glass
R_EFF = R / 2
Y_SOFT = effective_moduli(2e6, 0.3, 2e6, 0.3)[0]
Y_REAL = effective_moduli(8e10, 0.3, 8e10, 0.3)[0]


@pytest.mark.parametrize("y_eff", [Y_SOFT, Y_REAL])
def test_closed_forms_equal_quadrature_of_the_force_laws(y_eff):
    h0 = R
    bond = vdw_bond(A, R_EFF, y_eff, H_MIN, Z0, h0)
    f0 = vdw_force(H_MIN, R_EFF, A, Z0)

    def hertz(d):
        return 4.0 / 3.0 * y_eff * math.sqrt(R_EFF) * d ** 1.5

    assert hertz(bond.overlap) == pytest.approx(f0, rel=1e-12, abs=0)  # the equilibrium
    w_c = quad(lambda d: f0 - hertz(d), 0.0, bond.overlap, epsabs=0, epsrel=1e-12)[0]
    w_g = quad(lambda h: vdw_force(h, R_EFF, A, Z0), H_MIN, h0, epsabs=0, epsrel=1e-12,
               points=[1e-8, 1e-7, 1e-6])[0]
    # abs=0: these energies are 6e-20 and 4e-17 J, below pytest's default abs 1e-12
    assert bond.w_contact == pytest.approx(w_c, rel=1e-10, abs=0)
    assert bond.w_gap == pytest.approx(w_g, rel=1e-10, abs=0)


def test_limits():
    # A -> 0: no bond; h0 -> infinity, h_min = z0, identical spheres: eq. (21) A R / (12 Z0)
    assert vdw_bond(0.0, R_EFF, Y_SOFT, H_MIN, Z0, R).energy == 0.0
    assert vdw_bond(A, R_EFF, Y_SOFT, Z0, Z0, math.inf).w_gap == pytest.approx(
        A * R / (12 * Z0), rel=1e-14, abs=0)
    # the hand estimate of issue 24: at Y = 2e6 Pa the overlap is about 14 nm and the contact
    # part about 1.6x the non-contact well A R / (12 h_min); 1e-3 of it at the real modulus
    soft = vdw_bond(A, R_EFF, Y_SOFT, H_MIN, Z0, math.inf)
    real = vdw_bond(A, R_EFF, Y_REAL, H_MIN, Z0, math.inf)
    assert soft.overlap == pytest.approx(14e-9, rel=0.05)
    assert soft.w_contact / (A * R / (12 * H_MIN)) == pytest.approx(1.6, rel=0.05)
    assert real.w_contact / soft.w_contact == pytest.approx((Y_REAL / Y_SOFT) ** (-2 / 3),
                                                            rel=1e-12, abs=0)


def test_softening_scale_keeps_the_contact_energy_of_the_real_modulus():
    s = softening_scale(Y_SOFT, Y_REAL)
    real = vdw_bond(A, R_EFF, Y_REAL, H_MIN, Z0, R)
    kept = vdw_bond(A, R_EFF, Y_SOFT, H_MIN, Z0, R, contact_scale=s)
    assert kept.w_contact == pytest.approx(real.w_contact, rel=1e-12, abs=0)
    assert kept.w_gap == real.w_gap
    assert hertz_overlap(kept.f_pull, Y_SOFT, R_EFF) == kept.overlap
