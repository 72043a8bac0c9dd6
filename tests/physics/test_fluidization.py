"""The fine-powder correlations (cfddem.physics.fluidization) against each other and their
papers: Abrahamsen & Geldart's ratio form is their u_mb over Baeyens & Geldart's u_mf (three
formulas typed apart), the Richardson & Zaki pieces join where the paper joins them, and the
Geldart A / B verdicts of the shipped powders."""

import pytest

from cfddem.physics.fluidization import (
    bubbling_ratio_abrahamsen_geldart,
    min_bubbling_abrahamsen_geldart,
    min_fluidization_baeyens_geldart,
    richardson_zaki_exponent,
)
from cfddem.physics.materials import fluid, material

AIR = fluid("air_300K")


@pytest.mark.parametrize("d, name, fines", [(60e-6, "fcc", 0.0), (50e-6, "glass_beads", 0.3),
                                             (500e-6, "glass_beads", 0.0)])
def test_ratio_form_is_u_mb_over_baeyens_geldart_u_mf(d, name, fines):
    rho_p = material(name).rho_p
    u_mb = min_bubbling_abrahamsen_geldart(d, AIR.rho_f, AIR.mu, fines)
    u_mf = min_fluidization_baeyens_geldart(d, rho_p, AIR.rho_f, AIR.mu)
    ratio = bubbling_ratio_abrahamsen_geldart(d, rho_p, AIR.rho_f, AIR.mu, fines)
    # 2.07 x 1111 = 2299.8, printed 2300 in the paper: 1e-4
    assert u_mb / u_mf == pytest.approx(ratio, rel=2e-4)


def test_geldart_groups_of_the_shipped_powders():
    # FCC 60 um and glass 50 um in air: group A (a homogeneous window); glass 1 mm: group B
    fcc = bubbling_ratio_abrahamsen_geldart(60e-6, 1400.0, AIR.rho_f, AIR.mu)
    gb = bubbling_ratio_abrahamsen_geldart(50e-6, 2650.0, AIR.rho_f, AIR.mu)
    big = bubbling_ratio_abrahamsen_geldart(1e-3, 2650.0, AIR.rho_f, AIR.mu)
    assert fcc > 2.0 and gb > 1.5 and big < 1.0


def test_richardson_zaki_pieces_join():
    n = richardson_zaki_exponent
    assert n(0.1) == 4.65
    assert n(0.2) == pytest.approx(4.65, rel=0.01)   # 4.61: the paper's pieces meet to 1 %
    assert n(1.0 - 1e-12) == pytest.approx(n(1.0), rel=1e-9)
    assert n(500.0 - 1e-9) == pytest.approx(2.4, rel=0.02)  # 2.36
    assert n(1e4) == 2.4
