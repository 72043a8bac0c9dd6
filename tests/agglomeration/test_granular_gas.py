"""Small versions of the granular-gas known-answer checks (validation/agglomeration/
granular_gas.py, haff_cooling.py; equations in validation/agglomeration/granular_common.py).

- The flux-weighted impact distribution of a Maxwellian gas (closed form) against a Monte
  Carlo of Maxwellian collisions.
- The oblique isolated-pair integration (scipy) against the DEM's own two-particle run, and
  at cosine 1 against the head-on theory.
- A small near-contact gas: its clean passages are isolated-pair passages (e within the
  measured scatter + the DEM pair accuracy), its capture fraction is what their measured
  (St, cos) predict, and its early impact distribution is the flux-weighted Maxwellian.
- A small constant-e gas (phi = 5 %, so that it cools within a few seconds of wall time):
  the collision count is the Enskog rate with the wall factor, and T(t) follows Haff's law.
"""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

VAL = Path(__file__).resolve().parents[2] / "validation" / "agglomeration"


def _load(name):
    if str(VAL) not in sys.path:
        sys.path.insert(0, str(VAL))
    spec = importlib.util.spec_from_file_location(name, VAL / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


gc = _load("granular_common")
gg = _load("granular_gas")
hc = _load("haff_cooling")

from cfddem.agglomeration.compare import wilson_interval  # noqa: E402
from cfddem.agglomeration.passages import clean, events_frame  # noqa: E402
from cfddem.agglomeration.theory import critical_stokes, restitution_curve  # noqa: E402
from cfddem.dem import (  # noqa: E402
    ContactModel,
    DEMSystem,
    NearContact,
    ParticleState,
    SolidMaterial,
    Walls,
)


@pytest.mark.parametrize("cos_min", [0.0, 0.9])
def test_flux_weighted_impact_distribution_matches_monte_carlo(cos_min):
    rng = np.random.default_rng(11)
    vn, cos = gc.flux_sample(1.0, 1_000_000, rng)
    sel = cos >= cos_min
    for v in (0.5, 1.0, 2.0, 3.0):
        p = np.mean(vn[sel] < v)
        se = math.sqrt(p * (1 - p) / sel.sum())
        assert abs(gc.flux_cdf(v, 1.0, cos_min) - p) <= 4.0 * se + 1e-12


def _dem_oblique_pair(setting, st, cos):
    """Two spheres entering h0 at (St, cos) through the DEM; returns the recorded e."""
    r = gc.RADIUS
    m = setting.model
    g = st * m.stokes_scale / m.m_eff / cos
    dist = (2.0 * r + setting.h0) * (1.0 + 1e-6)
    x = np.array([[0.0, 0.0, 0.0], [dist * math.sqrt(1 - cos * cos), 0.0, dist * cos]])
    v = np.array([[0.0, 0.0, g / 2], [0.0, 0.0, -g / 2]])
    state = ParticleState.spheres(x, r, gc.RHO_P, v=v)
    y = gc.hertz_young_for(0.016)
    nc = NearContact(law="k1", mu=gc.MU_AIR, h_min=setting.h_min, record=True,
                     capture_time=0.2)
    model = ContactModel([SolidMaterial(y, 0.3)], restitution=1.0, friction=0.0,
                         tangential="none", near_contact=nc)
    dem = DEMSystem(state, model, Walls.none(), np.full(3, -3e-3), np.full(3, 3e-3),
                    gravity=(0, 0, 0), v_char=0.016, dt_exclude=("rayleigh",), skin=2e-3,
                    sort_every=0)
    while dem.event_table().shape[0] == 0:
        dem.advance(5000)
    row = events_frame(dem.event_table(), np.full(2, r), np.full(2, gc.mass()),
                       gc.MU_AIR).iloc[0]
    return row


@pytest.mark.parametrize("st, cos", [(2.5, 0.9), (3.0, 0.95)])
def test_oblique_pair_integration_matches_the_dem_pair(st, cos):
    """Measured |difference| 1.9e-4 and 1.1e-4 (the DEM pair tolerance 0.005 allowed); the
    oblique e is far from the head-on e(St) (0.387 vs 0.194 at St 2.5, cos 0.9)."""
    s = gg.case1_setting()
    e_int = gg.oblique_pair_e(s, st, cos, 0.2)
    row = _dem_oblique_pair(s, st, cos)
    assert row["impact_cos"] == pytest.approx(cos, abs=1e-3)
    assert abs(row["e"] - e_int) <= gg.DEM_PAIR_TOL
    assert e_int - restitution_curve(s, np.array([st]))[0] > 0.05


def test_oblique_integration_at_cosine_one_is_the_head_on_theory():
    s = gg.case1_setting()
    st = np.array([2.1, 2.5, 5.0, 30.0])
    e_int = [gg.oblique_pair_e(s, x, 1.0, 1.0) for x in st]
    assert np.allclose(e_int, restitution_curve(s, st), atol=1e-6)
    assert gg.oblique_pair_e(s, 1.5, 1.0, 1.0) == 0.0  # St_c* < 1.5 < St_e*: captured


def test_passage_time_and_record_threshold():
    """Escapes just above St_e* last long (exit speed -> 0): the record's threshold for a
    capture time is above St_e*, and a pair launched at it takes that long (the integration
    checked against itself at two resolutions inside passage_time)."""
    s = gg.case1_setting()
    st_e = critical_stokes(s)["st_e"]
    st_rec = gg.record_threshold(s, 0.03)
    assert st_e < st_rec < 1.2 * st_e
    assert gg.passage_time(s, st_rec) == pytest.approx(0.03, rel=1e-3)
    assert gg.passage_time(s, 0.99 * st_e) == math.inf


@pytest.fixture(scope="module")
def small_nc_gas():
    return gg.run_gas(n=400, phi=0.01, seed=2, t_end_free=2.0, capture_time=0.03,
                      samples=20, log=lambda *a: None)


def test_small_gas_clean_passages_are_isolated_pair_passages(small_nc_gas):
    run = small_nc_gas
    s = gg.case1_setting()
    fr = events_frame(run["events"], np.full(run["n"], gc.RADIUS),
                      np.full(run["n"], gc.mass()), gc.MU_AIR)
    cl = clean(fr, gg.COS_MIN)
    assert len(cl) >= 40
    e_obl = np.array([gg.oblique_pair_e(s, a, b, run["capture_time"])
                      for a, b in zip(cl["st"], cl["impact_cos"])])
    a = gg.check_restitution(cl, e_obl)
    assert a["pass"], a["bins"]
    # captured fraction of the clean passages: what their (St, cos) predict
    cap = (cl["outcome"] == "captured").to_numpy()
    lo, hi = wilson_interval(int(cap.sum()), cap.size)
    assert lo <= np.mean(e_obl == 0.0) <= hi
    # the head-on curve e(St) is NOT what these near-head-on passages follow near St_e*
    head = gg.check_restitution(cl, restitution_curve(s, cl["st"].to_numpy()))
    assert not head["pass"]


def test_small_gas_binary_passages_are_isolated_pair_passages(small_nc_gas):
    """Passages with chi = |J_ext| / (m_eff |v_in|) < 0.05, whatever their cosine and third
    bodies, fall on the oblique isolated pair within the measured scatter + the DEM pair
    accuracy, and capture as often as it predicts."""
    run = small_nc_gas
    fr = events_frame(run["events"], np.full(run["n"], gc.RADIUS),
                      np.full(run["n"], gc.mass()), gc.MU_AIR)
    b = gg.check_binary(fr, gg.case1_setting(), run["capture_time"])
    assert b["n"] >= 100 and b["with_third_bodies"] >= 10
    assert b["pass"], b


def test_small_gas_early_impacts_are_flux_weighted_maxwellian(small_nc_gas):
    run = small_nc_gas
    fr = events_frame(run["events"], np.full(run["n"], gc.RADIUS),
                      np.full(run["n"], gc.mass()), gc.MU_AIR)
    t, temps = run["times"], run["temps"]
    t_early = t[np.argmax(temps < gg.EARLY_T * temps[0])]
    early = fr[(fr["wall"] < 0) & (fr["v_in"] < 0) & (fr["t_in"] < t_early)
               & fr["outcome"].isin(["escaped", "captured"])]
    assert len(early) >= 80
    sig = np.sqrt(np.interp(early["t_in"], t, temps))
    s = gg.case1_setting()
    v_e = critical_stokes(s)["st_e"] * s.model.stokes_scale / s.model.m_eff
    below = np.abs(early["v_in"].to_numpy()) < v_e
    lo, hi = wilson_interval(int(below.sum()), below.size)
    assert lo <= np.mean(gc.flux_cdf(v_e, sig)) <= hi


def test_small_constant_e_gas_follows_haff():
    """phi = 5 % (g0 = 1.14), N = 300, e = 0.7, run to one predicted Haff time. The fitted
    tau's relative error is about 1/sqrt(collisions) (the per-collision loss v_n^2 (1 - e^2)
    of a flux-weighted gas has a coefficient of variation 1): 3 such errors allowed. The
    collision count is a Poisson-like count: 4 sqrt(expected) allowed. Measured: tau
    +1.6 % (8.8 % allowed; without the wall correction of granular_common it would be
    -10.9 %), collisions 1165 against 1232 (-1.9 sqrt(expected))."""
    run = hc.run_haff(300, seed=5, e=0.7, phi=0.05, t_end_tau=1.0, samples=30,
                      log=lambda *a: None)
    stats = hc.collision_stats(run, 0.7)
    n_col, expected = stats["collisions"], stats["expected"]
    # the record's losses sum v_in^2 - v_out^2 against the drop of the kinetic energy:
    # measured 0.9 % short here (0.03-0.27 % in the N = 600 validation runs)
    assert stats["energy_budget"] == pytest.approx(1.0, abs=0.02)
    assert abs(n_col - expected) <= 4.0 * math.sqrt(expected)
    th = run["theory"]
    assert th.g == pytest.approx(gc.g0_carnahan_starling(th.phi))
    tau_pred = th.haff_tau(hc.SIGMA0, stats["e_contact"])
    tau_fit = hc.fit_tau(run["times"], run["temps"])
    assert abs(tau_fit / tau_pred - 1.0) <= 3.0 / math.sqrt(n_col)
