"""Single-sphere drag, u_t and u_mf."""

import math

import pytest

from cfddem.physics import single_sphere as ss
from cfddem.physics.materials import fluid, material

AIR = fluid("air_300K")
FCC = material("fcc")


def test_paper_terminal_velocity_is_the_stokes_value():
    u = ss.terminal_velocity(50e-6, FCC.rho_p, AIR.rho_f, AIR.mu, "stokes")
    assert u == pytest.approx(0.098, abs=5e-4)  # Fig. 3 caption
    assert AIR.rho_f * u * 50e-6 / AIR.mu == pytest.approx(0.293, abs=1e-3)  # Re of Sec. 2.1


@pytest.mark.parametrize("law", ["schiller_naumann", "dallavalle"])
def test_terminal_velocity_balances_weight_and_drag(law):
    d = 50e-6
    u = ss.terminal_velocity(d, FCC.rho_p, AIR.rho_f, AIR.mu, law)
    re = AIR.rho_f * u * d / AIR.mu
    cd = ss.drag_coefficient_single(re, ss.CD_LAWS[law])
    weight = math.pi / 6 * d ** 3 * (FCC.rho_p - AIR.rho_f) * ss.G
    assert cd * math.pi / 8 * d ** 2 * AIR.rho_f * u ** 2 == pytest.approx(weight, rel=1e-10, abs=0)
    assert u < ss.terminal_velocity(d, FCC.rho_p, AIR.rho_f, AIR.mu, "stokes")


def test_schiller_naumann_tends_to_stokes_for_small_particles():
    d = 1e-6
    u_sn = ss.terminal_velocity(d, FCC.rho_p, AIR.rho_f, AIR.mu)
    u_st = ss.terminal_velocity(d, FCC.rho_p, AIR.rho_f, AIR.mu, "stokes")
    assert u_sn == pytest.approx(u_st, rel=1e-4)


def test_drag_coefficient_against_the_published_formulas():
    """C_D written out here from the papers (Stokes 24/Re; Schiller & Naumann 1933,
    24/Re (1 + 0.15 Re^0.687) below Re = 1000 and 0.44 above; Dallavalle 1948,
    (0.63 + 4.8/sqrt(Re))^2)."""
    refs = {"stokes": lambda re: 24.0 / re,
            "schiller_naumann": lambda re: 24.0 / re * (1 + 0.15 * re ** 0.687) if re < 1000
            else 0.44,
            "dallavalle": lambda re: (0.63 + 4.8 / math.sqrt(re)) ** 2}
    assert set(refs) == set(ss.CD_LAWS)
    for name, law in ss.CD_LAWS.items():
        for re in (1e-3, 0.3, 50.0, 999.0, 2000.0):
            assert ss.drag_coefficient_single(re, law) == pytest.approx(refs[name](re),
                                                                        rel=1e-12), (name, re)
    assert ss.drag_coefficient_single(0.5, ss.CD_STOKES) == 48.0


def test_minimum_fluidization():
    d = 50e-6
    u = ss.min_fluidization_wen_yu(d, FCC.rho_p, AIR.rho_f, AIR.mu)
    ar = ss.archimedes_number(d, FCC.rho_p, AIR.rho_f, AIR.mu)
    re = AIR.rho_f * u * d / AIR.mu
    assert 1650 * re + 24.5 * re ** 2 == pytest.approx(ar, rel=2e-3)  # Wen & Yu: 1650, 24.5
    assert u == pytest.approx(1.07e-3, rel=0.01)
    eps = 0.45
    u_e = ss.min_fluidization_ergun(d, FCC.rho_p, AIR.rho_f, AIR.mu, eps)
    re = AIR.rho_f * u_e * d / AIR.mu
    lhs = 1.75 / eps ** 3 * re ** 2 + 150 * (1 - eps) / eps ** 3 * re
    assert lhs == pytest.approx(ar, rel=1e-10)
    with pytest.raises(ValueError, match="allowed"):
        ss.terminal_velocity(d, FCC.rho_p, AIR.rho_f, AIR.mu, "newton")
