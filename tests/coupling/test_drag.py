"""Drag closures against their published formulas (written out independently, in two-fluid
beta form) and against the single-sphere limit eps -> 1."""

import math

import numpy as np
import pytest

from cfddem.physics import drag

MU, RHO_F = 1.8e-5, 1.2
CASES = [(eps, slip, d) for eps in (0.36, 0.45, 0.6, 0.79, 0.81, 0.95, 1.0)
         for slip in (1e-4, 0.05, 1.0, 20.0) for d in (50e-6, 5e-4, 3e-3)]


def v_p(d):
    return math.pi * d ** 3 / 6.0


def re_of(eps, slip, d):
    return eps * RHO_F * d * slip / MU


def cd_schiller_naumann(re):
    return 24.0 / re * (1.0 + 0.15 * re ** 0.687) if re < 1000.0 else 0.44


def beta_wen_yu_reference(eps, slip, d):
    # Gidaspow (1994) eq. 5.79, two-fluid form
    cd = cd_schiller_naumann(re_of(eps, slip, d))
    return 0.75 * cd * eps * (1 - eps) * RHO_F * slip / d * eps ** -2.65


def beta_ergun_reference(eps, slip, d):
    return 150.0 * (1 - eps) ** 2 * MU / (eps * d ** 2) + 1.75 * (1 - eps) * RHO_F * slip / d


def force_di_felice_reference(eps, slip, d):
    # Di Felice (1994): F = C_D rho pi d^2/8 U^2 eps^-chi with the superficial slip U = eps slip
    re = re_of(eps, slip, d)
    cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
    chi = 3.7 - 0.65 * math.exp(-((1.5 - math.log10(re)) ** 2) / 2)
    return cd * RHO_F * math.pi * d ** 2 / 8 * (eps * slip) ** 2 * eps ** -chi


def beta_beetstra_reference(eps, slip, d):
    # beta = 18 mu eps (1 - eps) F / d^2 with F from Beetstra et al. (2007) eq. 11
    re = re_of(eps, slip, d)
    phi = 1 - eps
    f = (10 * phi / eps ** 2 + eps ** 2 * (1 + 1.5 * phi ** 0.5)
         + 0.413 * re / (24 * eps ** 2) * (1 / eps + 3 * eps * phi + 8.4 * re ** -0.343)
         / (1 + 10 ** (3 * phi) * re ** (-(1 + 4 * phi) / 2)))
    return 18 * MU * eps * (1 - eps) * f / d ** 2


@pytest.mark.parametrize("eps,slip,d", [c for c in CASES if c[0] < 1.0])
def test_laws_match_published_formulas(eps, slip, d):
    to_p = v_p(d) / (1 - eps)  # beta -> beta_p
    assert drag.wen_yu_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(
        beta_wen_yu_reference(eps, slip, d) * to_p, rel=1e-12, abs=0)
    ref_gid = (beta_ergun_reference if eps < 0.8 else beta_wen_yu_reference)(eps, slip, d)
    assert drag.gidaspow_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(ref_gid * to_p,
                                                                          rel=1e-12, abs=0)
    assert drag.di_felice_beta_p(eps, slip, d, RHO_F, MU) * slip == pytest.approx(
        force_di_felice_reference(eps, slip, d), rel=1e-12, abs=0)
    assert drag.beetstra_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(
        beta_beetstra_reference(eps, slip, d) * to_p, rel=1e-12, abs=0)
    beta_p = drag.beetstra_beta_p(eps, slip, d, RHO_F, MU)
    assert drag.volumetric_beta(beta_p, eps, d) == pytest.approx(
        beta_beetstra_reference(eps, slip, d), rel=1e-12, abs=0)


def beta_p_reference(name, eps, slip, d):
    """beta_p [kg/s] of law ``name`` from the references above (beta v_p / (1 - eps)); at
    eps = 1 the isolated-sphere limit of the same formula ((1 - eps) cancelled by hand)."""
    if eps < 1.0:
        to_p = v_p(d) / (1 - eps)
        if name == "di_felice":
            return force_di_felice_reference(eps, slip, d) / slip
        ref = {"wen_yu": beta_wen_yu_reference, "beetstra": beta_beetstra_reference,
               "gidaspow": beta_ergun_reference if eps < 0.8 else beta_wen_yu_reference}[name]
        return ref(eps, slip, d) * to_p
    re = RHO_F * d * slip / MU
    if name in ("wen_yu", "gidaspow"):
        return 3 * math.pi * MU * d * cd_schiller_naumann(re) * re / 24
    if name == "di_felice":
        return 3 * math.pi * MU * d * (0.63 + 4.8 / math.sqrt(re)) ** 2 * re / 24
    f = 1 + 0.413 * re / 24 * (1 + 8.4 * re ** -0.343) / (1 + re ** -0.5)  # eq. 11, phi = 0
    return 3 * math.pi * MU * d * f


@pytest.mark.parametrize("name", sorted(drag.DRAG_LAWS))
def test_dispatch_by_id_gives_the_named_law(name):
    """drag_beta_p(id) against the written-out formula of the law with that name, also at
    eps = 1 (an unknown-id fallback or a swapped id fails here)."""
    assert set(drag.DRAG_LAWS) == {"wen_yu", "gidaspow", "di_felice", "beetstra"}
    law = drag.DRAG_LAWS[name]
    for eps, slip, d in CASES:
        got = drag.drag_beta_p(law, eps, slip, d, RHO_F, MU)
        assert got == pytest.approx(beta_p_reference(name, eps, slip, d), rel=1e-12, abs=0), \
            (eps, slip, d)


def stokes_single_sphere(slip, d, f):
    return 3 * math.pi * MU * d * f


@pytest.mark.parametrize("slip,d", [(s, d) for s in (1e-4, 0.05, 1.0, 20.0)
                                    for d in (50e-6, 5e-4, 3e-3)])
def test_single_sphere_limit(slip, d):
    """eps -> 1: each law gives the isolated-sphere drag 3 pi mu d C_D Re / 24 of its C_D."""
    re = RHO_F * d * slip / MU
    sn = cd_schiller_naumann(re) * re / 24
    dv = (0.63 + 4.8 / math.sqrt(re)) ** 2 * re / 24
    for eps in (1.0, 1 - 1e-9):
        ref_sn = stokes_single_sphere(slip, d, sn)
        assert drag.wen_yu_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(ref_sn, rel=1e-7, abs=0)
        assert drag.gidaspow_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(ref_sn, rel=1e-7,
                                                                              abs=0)
        assert drag.di_felice_beta_p(eps, slip, d, RHO_F, MU) == pytest.approx(
            stokes_single_sphere(slip, d, dv), rel=1e-7, abs=0)


def test_beetstra_single_sphere_limit():
    """Beetstra et al. at eps = 1: Stokes drag exactly as Re -> 0. At finite Re their
    isolated-sphere limit is their own fit, not Schiller & Naumann: measured ratio to
    Schiller & Naumann 0.94 at Re = 1, 1.16 at Re = 100, 1.37 at Re = 300, 1.68 at Re = 1000
    (the correlation over-predicts dilute drag at high Re; documented, not corrected)."""
    d = 1e-3
    assert drag.beetstra_beta_p(1.0, 0.0, d, RHO_F, MU) == pytest.approx(
        3 * math.pi * MU * d, rel=1e-14, abs=0)
    assert drag.beetstra_beta_p(1.0, 1e-9, d, RHO_F, MU) == pytest.approx(
        3 * math.pi * MU * d, rel=1e-4)

    def ratio(re):
        slip = re * MU / (RHO_F * d)
        return drag.beetstra_beta_p(1.0, slip, d, RHO_F, MU) / stokes_single_sphere(
            slip, d, cd_schiller_naumann(re) * re / 24)

    assert max(abs(ratio(re) - 1) for re in np.logspace(-3, 2, 51)) < 0.17
    # at Re = 1000 Schiller & Naumann is C_D = 0.44; Beetstra's eq. 11 at phi = 0 is
    # F = 1 + 0.413 Re/24 (1 + 8.4 Re^-0.343) / (1 + Re^-1/2) (both written out in the test)
    f_beetstra = 1 + 0.413 * 1000 / 24 * (1 + 8.4 * 1000 ** -0.343) / (1 + 1000 ** -0.5)
    assert ratio(1000.0) == pytest.approx(f_beetstra / (0.44 * 1000 / 24), rel=1e-12)
    assert 1.6 < ratio(1000.0) < 1.7  # the over-prediction stated above


def test_zero_slip_is_finite_stokes_like():
    for name, law in drag.DRAG_LAWS.items():
        b = drag.drag_beta_p(law, 0.5, 0.0, 1e-3, RHO_F, MU)
        assert np.isfinite(b) and b > 3 * math.pi * MU * 1e-3, name


def test_ergun_pressure_gradient_is_gidaspow_packed_bed_balance():
    """Steady packed bed in model A: eps dp/dx + beta u = 0 with u = U / eps the interstitial
    velocity, so -dp/dx = beta U / eps^2 must equal Ergun's equation."""
    d = 5e-4
    for eps in (0.36, 0.42, 0.5, 0.7):
        for u_s in (1e-3, 0.1, 0.8):
            beta = drag.volumetric_beta(drag.gidaspow_beta_p(eps, u_s / eps, d, RHO_F, MU),
                                        eps, d)
            assert drag.ergun_pressure_gradient(eps, u_s, d, RHO_F, MU) == pytest.approx(
                beta * u_s / eps ** 2, rel=1e-12)
    assert drag.ergun_pressure_gradient(0.4, -0.1, d, RHO_F, MU) == pytest.approx(
        -drag.ergun_pressure_gradient(0.4, 0.1, d, RHO_F, MU))
