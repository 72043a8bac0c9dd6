"""The passage record's impulse split (cfddem/dem/near.py) against the recorded velocities.

Per passage, m_eff (v_out - v_in) = J_pair + J_ext + J_geo and m_eff (v_out^2 - v_in^2) / 2 =
W_pair + W_ext + W_geo (the discrete identity of the kick-drift-kick step). The left-hand sides
come from the entry and exit velocities the record writes, the right-hand sides from the force
sums accumulated each step: two different computations. The issue's bound is 1e-3 of
m_eff |v_in| (of m_eff v_in^2 / 2 for the energy); measured: round-off, below 1e-9 wherever
|v_in| is not itself at round-off level.

- a few-particle cluster with gravity, friction, walls and lubrication, at the automatic time
  step of the shipped fine-powder beds' softened FCC (young 1e5 Pa, impact velocity 0.05 m/s);
- an isolated head-on pair: everything is the pair's own (chi = 0, no turning);
- an event shell narrower than the range: the entry velocity is the isolated pair's velocity
  at that gap (exact impulse) and e is the pair integrated from it;
- the record changes no trajectory (bitwise: the record only reads what the step computes).
The shipped beds themselves are checked in tests/cases/test_shipped_cases.py.
"""

import math

import numpy as np
import pytest

from cfddem.agglomeration.passages import events_frame
from cfddem.dem import ContactModel, DEMSystem, NearContact, ParticleState, SolidMaterial, Walls
from cfddem.pair import scene
from cfddem.pair.dem_run import pair_dem_system
from cfddem.physics.pair_theory import collide, velocity_along
from tests.pair.test_pair_dem import CASES, config_for

CLOSURE_TOL = 1e-3  # issue 23: per passage, of m_eff |v_in|
DEM_PAIR_TOL = 0.005  # tests/pair/test_pair_dem.py
R, RHO, MU = 30e-6, 1400.0, 1.94e-5  # FCC of cases/fcc_bed
YOUNG, V_CHAR = 1e5, 0.05  # the beds' softened stiffness and impact velocity


def closure(frame):
    """Per passage: the impulse and energy closure, each over m_eff |v_in| (m_eff v_in^2 / 2)."""
    m, vi, vo = frame["m_eff"], frame["v_in"], frame["v_out"]
    j = frame["j_pair"] + frame["j_ext"] + frame["j_geo"]
    w = frame["w_pair"] + frame["w_ext"] + frame["w_geo"]
    dj = (m * (vo - vi) - j).abs() / (m * vi.abs())
    dw = (0.5 * m * (vo ** 2 - vi ** 2) - w).abs() / (0.5 * m * vi ** 2)
    return dj.to_numpy(), dw.to_numpy()


def _cluster(record, seed=3, steps=30000, far_steps=1, far_tol=1e-4):
    """27 FCC spheres of the fcc_bed, in a 3 x 3 x 3 lattice with gaps of 0.3 R and random
    velocities (0.03 m/s), falling in a box onto its floor: lubrication, friction and
    rotation, walls with the near-contact law, gravity, many neighbour rebuilds; pairs
    above the far gap (``far_tol``) evaluated every ``far_steps`` steps (cfddem.dem.far)."""
    rng = np.random.default_rng(seed)
    g = np.arange(3) * 2.3 * R
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3) + 2.0 * R
    x += rng.uniform(-0.1 * R, 0.1 * R, x.shape)
    v = rng.normal(0.0, 0.03, x.shape)
    st = ParticleState.spheres(x, R, RHO, v=v)
    nc = NearContact(law="k1", mu=MU, h_min=0.1 * R, record=record, capture_time=2e-3,
                     far_steps=far_steps, far_tol=far_tol)
    model = ContactModel([SolidMaterial(YOUNG, 0.3)], restitution=0.9, friction=0.3,
                         near_contact=nc)
    lo, hi = np.zeros(3), np.full(3, 9.0 * R)
    dem = DEMSystem(st, model, Walls.box(lo, hi), lo, hi, v_char=V_CHAR)
    dem.advance(steps)
    return dem


@pytest.fixture(scope="module")
def cluster():
    dem = _cluster(True)
    s = dem.state
    return dem, events_frame(dem.event_table(), s.in_id_order("radius"),
                             s.in_id_order("mass"), MU)


def test_cluster_split_closes_on_the_recorded_velocities(cluster):
    dem, fr = cluster
    assert dem.nlist.builds >= 20
    done = fr[np.isfinite(fr["v_out"]) & (fr["v_in"].abs() > 0.0)]
    pairs, walls = done[done["wall"] < 0], done[done["wall"] >= 0]
    assert len(pairs) >= 50 and len(walls) >= 10
    dj, dw = closure(done)
    assert dj.max() < CLOSURE_TOL and dw.max() < CLOSURE_TOL
    # not a binary gas: neighbours, walls and gravity matter, and lines of centres turn
    assert (pairs["chi"] > 0.1).sum() >= 10
    assert (pairs["j_geo"].abs() > 0.01 * pairs["m_eff"] * pairs["v_in"].abs()).sum() >= 10
    # a wall does not turn
    assert np.all(walls["j_geo"].abs() <= 1e-9 * walls["m_eff"] * walls["v_in"].abs())


def test_cluster_split_closes_with_far_pairs():
    """The same cluster with pairs above the far gap (0.34 R) evaluated every 10 steps: a far
    pair's force is 0 at the skipped steps and its owed impulse at the evaluations, and the
    record follows the pair every step, so the split still closes."""
    dem = _cluster(True, far_steps=10, far_tol=1e-3)
    assert dem.h_far < 0.5 * R  # far pairs inside the range h0 = R
    s = dem.state
    fr = events_frame(dem.event_table(), s.in_id_order("radius"), s.in_id_order("mass"), MU)
    done = fr[np.isfinite(fr["v_out"]) & (fr["v_in"].abs() > 0.0)]
    assert (done["wall"] < 0).sum() >= 50
    dj, dw = closure(done)
    assert dj.max() < CLOSURE_TOL and dw.max() < CLOSURE_TOL


def test_the_record_changes_no_trajectory(cluster):
    dem, _ = cluster
    dry = _cluster(False)
    for name in ("x", "v", "w"):
        a = getattr(dem.state, name)[np.argsort(dem.state.pid)]
        b = getattr(dry.state, name)[np.argsort(dry.state.pid)]
        assert np.array_equal(a, b), name


def test_isolated_pair_is_all_its_own():
    """Head-on FCC pair at St 100, no gravity: J_ext and J_geo vanish (chi = 0 up to
    round-off), J_pair is the whole change and W_pair the whole energy change."""
    cfg = config_for(CASES["case1_fcc"], 100.0)
    built = scene.build(cfg)
    dem = pair_dem_system(built)
    while dem.event_table().shape[0] == 0:
        dem.advance(20000)
    s = dem.state
    row = events_frame(dem.event_table(), s.in_id_order("radius"), s.in_id_order("mass"),
                       built.model.mu).iloc[0]
    scale = row["m_eff"] * abs(row["v_in"])
    assert row["chi"] < 1e-9 and abs(row["j_geo"]) < 1e-9 * scale
    assert row["j_pair"] == pytest.approx(row["m_eff"] * (row["v_out"] - row["v_in"]),
                                          abs=1e-9 * scale)


@pytest.mark.parametrize("shell", [0.3, 0.1])
def test_narrow_shell_entry_is_the_pair_at_that_gap(shell):
    """The same pair with the event shell at h_s = shell x R: it enters the shell at the
    isolated pair's velocity at h_s (exact impulse from h0 = R), and its e measured at h_s is
    the pair integrated from h_s with that velocity (the DEM pair tolerance)."""
    cfg = config_for(CASES["case1_fcc"], 30.0)
    built = scene.build(cfg)
    dem = pair_dem_system(built, shell_over_r=shell)
    while dem.event_table().shape[0] == 0:
        dem.advance(20000)
    s = dem.state
    row = events_frame(dem.event_table(), s.in_id_order("radius"), s.in_id_order("mass"),
                       built.model.mu).iloc[0]
    h_s = shell * built.geometry.r_cut
    v_s = float(velocity_along(built.model, np.array([built.h0, h_s]), built.v0)[-1])
    assert abs(row["v_in"]) == pytest.approx(v_s, rel=1e-3)
    e_shell = collide(built.model, abs(row["v_in"]), h_s, built.h_min, built.e_c).e
    assert row["outcome"] == "escaped" and abs(row["e"] - e_shell) <= DEM_PAIR_TOL
    assert math.isfinite(row["chi"]) and row["chi"] < 1e-9
