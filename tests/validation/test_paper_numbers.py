"""The numbers Zhang, Noda & Horio (2005) state, computed here from ``cfddem.physics`` and held
to the paper's criteria (docs/physics-notes.md "Numbers the paper states"; the same criteria as
validation/paper/reproduce.py, which writes them with the figures). Nothing is read from
validation/paper/results.json for a pass: the last tests only check that the committed JSON and
README table are the current output of the code (re-run ``python validation/paper/reproduce.py``
after a change of a law). Grids are coarser than the reproduction's where a criterion allows it
(monotonicity of e(v0) on 40 instead of 140 velocities); about 2 s.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from cfddem.physics import near_contact as nc
from cfddem.physics import pair_theory as pt
from cfddem.physics.constants import Z0
from cfddem.physics.lubrication_quadrature import numerical_ratio
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.regime import select_regime
from cfddem.physics.single_sphere import min_fluidization_wen_yu, terminal_velocity

PAPER_DIR = Path(__file__).resolve().parents[2] / "validation" / "paper"
AIR = fluid("air_300K")
FCC, GB = material("fcc"), material("glass_beads")
D = 50e-6
R = 0.5 * D


def _geometry(mat):
    return PairGeometry(R, R, mat.rho_p, mat.rho_p)


def _model(mat, law, l0=0.0, hamaker=0.0):
    return pt.PairModel(_geometry(mat), AIR.mu, l0, law, hamaker=hamaker)


def _u_t(mat):  # the paper's u_t is the Stokes value
    return terminal_velocity(D, mat.rho_p, AIR.rho_f, AIR.mu, law="stokes")


K1_FCC = _model(FCC, "k1")


def test_sec3_regimes_of_the_three_examples():
    """Sec. 3.1-3.3: FCC (h_r = 0.1 R) Case 1, GB (0.001 R) Case 2, smooth GB Case 3."""
    cases = [select_regime(_geometry(mat), AIR.mu, AIR.l0, mat.hamaker, h_min, R,
                           _u_t(mat) / 5).case
             for mat, h_min in ((FCC, 0.1 * R), (GB, 1e-3 * R), (GB, Z0))]
    assert cases == [1, 2, 3]


def test_fig3_caption_terminal_velocity():
    """u_t = 0.098 m/s for FCC, d = 50 um: within 1 %."""
    assert abs(_u_t(FCC) / 0.098 - 1) < 0.01


def test_sec31_contact_and_capture_outcomes():
    """Sec. 3.1 (FCC, K1 law, h0 = R, h_min = 0.1 R): at u_mf and u_t/50 the pair never
    touches; at u_t/20 it touches and cannot escape."""
    ut = _u_t(FCC)
    u_mf = min_fluidization_wen_yu(D, FCC.rho_p, AIR.rho_f, AIR.mu)
    for v0 in (u_mf, ut / 50):
        assert not pt.collide(K1_FCC, v0, R, 0.1 * R).contact, v0
    res = pt.collide(K1_FCC, ut / 20, R, 0.1 * R)
    assert res.contact and not res.escape


def test_fig10_e_tends_to_one_at_u_t_and_increases_with_v0():
    ut = _u_t(FCC)
    u_mf = min_fluidization_wen_yu(D, FCC.rho_p, AIR.rho_f, AIR.mu)
    v_e = pt.critical_numbers(K1_FCC, R, 0.1 * R)["v_e"]
    v = np.unique(np.concatenate((np.geomspace(u_mf, ut, 40), [v_e * 1.001, v_e * 1.01])))
    e = np.array([pt.collide(K1_FCC, vv, R, 0.1 * R).e for vv in v])
    assert e[-1] > 0.9
    assert np.all(np.diff(e) >= -1e-12)
    assert e[0] == 0.0 and np.any((e > 0) & (e < 0.5))  # the grid spans capture to escape


def test_fig9_force_at_contact_about_twenty_times_force_at_h0():
    """F_L(h_min) / F_L(h0) within 15 % of 20 at v0 = u_t/5: g(h) v(h) on the approach, with
    v(h_min) = v0 - int g dh / m_eff (the path's impulse)."""
    v0 = _u_t(FCC) / 5
    res = pt.collide(K1_FCC, v0, R, 0.1 * R)
    ratio = K1_FCC.resistance(0.1 * R) * res.v_contact / (K1_FCC.resistance(R) * v0)
    assert abs(ratio / 20 - 1) < 0.15
    v_c = v0 - K1_FCC.impulse(R, 0.1 * R) / K1_FCC.m_eff
    assert res.v_contact == pytest.approx(v_c, rel=1e-9)


def test_fig3_integrating_to_r_halves_the_force_at_h0_r():
    ratio = _model(FCC, "paraboloid_r").resistance(R) / _model(FCC, "classical").resistance(R)
    assert abs(ratio / 0.5 - 1) < 0.01


def test_case3_collapse_distance_eq18_is_about_one_nanometre():
    """Eq. (18), GB, d = 50 um, v0 = u_t/5: same order as the stated 1e-9 m."""
    h_c = pt.collapse_distance_eq18(0.5 * R, AIR.mu, AIR.l0, _u_t(GB) / 5, GB.hamaker)
    assert 3e-10 < h_c < 3e-9


@pytest.mark.parametrize("hr", [0.1, 0.05, 0.02, 0.01])
def test_fig12_lubrication_negligible_above_st_1000(hr):
    v1000 = 1000 * K1_FCC.stokes_scale / K1_FCC.m_eff
    assert K1_FCC.stokes_number(v1000) == pytest.approx(1000, rel=1e-12)
    assert 1 - pt.collide(K1_FCC, v1000, R, hr * R).e < 0.01


def test_fig6_k1_and_k2_fits_against_the_paper_centre_quadrature():
    """K1 (eq. 10) within 1.5 % over 0.01 < h/R < 1 and K2 (eq. 13) within 1 % over
    1e-5 < h/R < 1e-2 of the exact-gap quadrature with the paper's central pressure (the
    reproduction's grids: 41 and 25 points; measured 1.44 % and 0.44 %)."""
    x1 = np.geomspace(0.01, 1.0, 41)
    k1 = max(abs(nc.k1_factor(x) / numerical_ratio(x * R, R, R, 0.0, bc="paper_centre") - 1)
             for x in x1)
    x2 = np.geomspace(1e-6, 1.0, 49)
    x2 = x2[(x2 >= 1e-5 * (1 - 1e-9)) & (x2 <= 1e-2 * (1 + 1e-9))]
    k2 = max(abs(nc.k2_factor(x) / numerical_ratio(x * R, R, R, AIR.l0, bc="paper_centre") - 1)
             for x in x2)
    assert k1 < 0.015 and k2 < 0.01


# --- the committed reproduction output is current (not a pass criterion) -----------------

@pytest.fixture(scope="module")
def results():
    return json.loads((PAPER_DIR / "results.json").read_text())


def test_results_json_is_the_current_output(results):
    """A few JSON numbers re-derived: if a law changes, this fails until reproduce.py is
    re-run, so the README's table never shows numbers of an older code."""
    so = results["results"]["stated_outcomes"]
    assert pt.critical_numbers(K1_FCC, R, 0.1 * R)["st_e"] == pytest.approx(
        so["St_e_exact"], rel=1e-9)
    assert so["u_t_stokes"]["u_t"] == pytest.approx(_u_t(FCC), rel=1e-12)
    h_c = pt.collapse_distance_eq18(0.5 * R, AIR.mu, AIR.l0, _u_t(GB) / 5, GB.hamaker)
    assert results["results"]["fig07"]["h_collapse_eq18_at_v0"] == pytest.approx(h_c, rel=1e-9,
                                                                                 abs=0)
    k2 = pt.critical_numbers(_model(GB, "slip_k2", AIR.l0), R, 1e-3 * R)["st_e"]
    assert results["results"]["closed_forms"]["eq27"]["h_min_over_R_0.001"][
        "St_e_exact_slip_k2"] == pytest.approx(k2, rel=1e-9)
    assert math.isfinite(k2)


def test_readme_table_matches_json(results):
    sys.path.insert(0, str(PAPER_DIR))
    try:
        import reproduce
    finally:
        sys.path.remove(str(PAPER_DIR))
    readme = (PAPER_DIR / "README.md").read_text()
    table = reproduce.readme_table(results["stated_numbers"])
    assert f"{reproduce.README_START}\n{table}\n{reproduce.README_END}" in readme
