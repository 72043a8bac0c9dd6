"""validation/paper/results.json and its README table must match the package as it is now.

Re-derives a few of the JSON numbers from ``cfddem.physics`` (if a law changes, this fails
until ``python validation/paper/reproduce.py`` is re-run) and checks the paper's stated
numbers still pass.
"""

import json
import math
import sys
from pathlib import Path

import pytest

from cfddem.physics import pair_theory as pt
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.single_sphere import terminal_velocity

PAPER_DIR = Path(__file__).resolve().parents[2] / "validation" / "paper"
AIR = fluid()
D = 50e-6
R = 0.5 * D


@pytest.fixture(scope="module")
def results():
    return json.loads((PAPER_DIR / "results.json").read_text())


def _model(name, law, l0, hamaker=0.0):
    mat = material(name)
    return pt.PairModel(PairGeometry(R, R, mat.rho_p, mat.rho_p), AIR.mu, l0, law,
                        hamaker=hamaker)


def test_stated_numbers_pass(results):
    stated = [c for c in results["stated_numbers"] if c["kind"] == "stated"]
    assert len(stated) >= 11
    assert all(c["pass"] for c in stated), [c["statement"] for c in stated if not c["pass"]]
    assert results["all_stated_pass"]


def test_k1_critical_stokes_numbers_are_current(results):
    got = pt.critical_numbers(_model("fcc", "k1", 0.0), R, 0.1 * R)
    so = results["results"]["stated_outcomes"]
    assert got["st_e"] == pytest.approx(so["St_e_exact"], rel=1e-6)
    assert got["v_e"] == pytest.approx(so["v_e_star"], rel=1e-6)
    ut = terminal_velocity(D, 1400.0, AIR.rho_f, AIR.mu, law="stokes")
    assert so["u_t_stokes"]["u_t"] == pytest.approx(ut, rel=1e-9)
    assert so["u_t_stokes"]["cases"]["u_t/20"]["St"] < got["st_e"]


def test_eq27_and_k2_law_numbers_are_current(results):
    gb = results["results"]["closed_forms"]["eq27"]["h_min_over_R_0.001"]
    k2 = pt.critical_numbers(_model("gb", "slip_k2", AIR.l0), R, 1e-3 * R)["st_e"]
    paper = pt.paper_closed_form(_model("gb", "slip_k2", AIR.l0), 1.0, R, 1e-3 * R)["st_e"]
    assert k2 == pytest.approx(gb["St_e_exact_slip_k2"], rel=1e-6)
    assert paper == pytest.approx(gb["St_e_eq27"], rel=1e-9)


def test_collapse_distance_is_current(results):
    gb = material("gb")
    v0 = terminal_velocity(D, gb.rho_p, AIR.rho_f, AIR.mu, law="stokes") / 5
    h_c = pt.collapse_distance_eq18(0.5 * R, AIR.mu, AIR.l0, v0, gb.hamaker)
    assert h_c == pytest.approx(results["results"]["fig07"]["h_collapse_eq18_at_v0"], rel=1e-9)
    assert math.isfinite(h_c)


def test_readme_table_matches_json(results):
    sys.path.insert(0, str(PAPER_DIR))
    try:
        import reproduce
    finally:
        sys.path.remove(str(PAPER_DIR))
    readme = (PAPER_DIR / "README.md").read_text()
    table = reproduce.readme_table(results["stated_numbers"])
    assert f"{reproduce.README_START}\n{table}\n{reproduce.README_END}" in readme
