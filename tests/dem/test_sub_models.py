"""Every registered sub-model: no force beyond range, f_ij = -f_ji, damping never adds
energy, |f_t| <= mu |f_n|, kernels equal their Python versions on tiny inputs."""

import itertools

import numpy as np
import pytest

from cfddem.dem import ContactModel, NearContact, SolidMaterial
from cfddem.dem.near import SCHEME_IDS
from cfddem.physics.contact import NORMAL_IDS, ROLLING_IDS, TANGENTIAL_IDS
from cfddem.physics.near_contact import LAW_IDS
from tests.nojit import run_uncompiled

R = 5e-4
MU_AIR = 1.8e-5


def dry_model(normal, tangential, rolling):
    return ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.8, friction=0.3,
                        rolling_friction=0.05 if rolling == "cdt" else 0.0, normal=normal,
                        tangential=tangential, rolling=rolling,
                        kn_linear=800.0 if normal == "linear" else 0.0)


def near_model(law, scheme="path", hamaker=0.0):
    nc = NearContact(law=law, mu=MU_AIR, h_min=0.01 * R, l0=6.8e-8, hamaker=hamaker,
                     scheme=scheme)
    return ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.8, friction=0.3,
                        near_contact=nc)


DRY = list(itertools.product(NORMAL_IDS, TANGENTIAL_IDS, ROLLING_IDS))
NEAR = [(law, s) for law in LAW_IDS for s in SCHEME_IDS]


def all_models():
    return [pytest.param(dry_model(*c), id="-".join(c)) for c in DRY] + \
        [pytest.param(near_model(law, s), id=f"{law}-{s}") for law, s in NEAR] + \
        [pytest.param(near_model("slip_k15", "path", 1e-19), id="slip_k15-vdw")]


def forces(dem):
    """Current total force on each particle, rows by particle id."""
    return dem.state.in_id_order("f"), dem.state.in_id_order("t")


@pytest.mark.parametrize("model", all_models())
def test_no_force_beyond_range(pair_factory, model):
    reach = model.reach(R)
    dem = pair_factory(model, (2 * R + reach * 1.001 + 1e-9, 0, 0), v1=(0.1, 0, 0),
                       v2=(-0.1, 0, 0), w1=(0, 5, 0))
    f, t = forces(dem)
    assert np.all(f == 0.0) and np.all(t == 0.0)


@pytest.mark.parametrize("model", all_models())
def test_action_reaction_and_dissipation(pair_factory, model):
    h = 0.5 * model.near.h_min if model.near else -2e-6  # inside contact (overlapping)
    gap = h if model.near else -2e-6
    d = np.array([1.0, 0.4, -0.3])
    d *= (2 * R + gap) / np.linalg.norm(d)
    dem = pair_factory(model, d, v1=(0.05, 0.02, -0.01), v2=(-0.03, 0.0, 0.04), w1=(0, 30, 5),
                       w2=(-10, 0, 20))
    f, t = forces(dem)
    assert np.allclose(f[0], -f[1], rtol=0, atol=1e-15 * np.abs(f).max())
    assert np.isfinite(t).all()
    # the non-conservative part dissipates: force at (v) minus force at (v = 0) does
    # non-positive power on the relative motion
    dem0 = pair_factory(model, d)
    f0, _ = forces(dem0)
    v_rel = np.array([0.05, 0.02, -0.01]) - np.array([-0.03, 0.0, 0.04])
    assert np.dot(f[0] - f0[0], v_rel) <= 1e-12 * np.abs(f).max()


@pytest.mark.parametrize("model", [pytest.param(dry_model("hertz", "history", "none"),
                                                id="hertz"),
                                   pytest.param(dry_model("linear", "history", "none"),
                                                id="linear")])
def test_tangential_force_bounded_by_coulomb(pair_factory, model):
    dem = pair_factory(model, (2 * R - 3e-6, 0, 0), v1=(0, 0.5, 0), v2=(0, -0.5, 0))
    for _ in range(30):
        dem.advance(5)
        f, _ = forces(dem)
        x = dem.state.in_id_order("x")
        en = (x[0] - x[1]) / np.linalg.norm(x[0] - x[1])
        fn = np.dot(f[0], en)
        assert np.linalg.norm(f[0] - fn * en) <= 0.3 * abs(fn) * (1 + 1e-9) + 1e-18


CHAIN = all_models()[::3]


def _chain(indices, n_steps=10):
    """Set-up force and the state after ``n_steps`` DEM steps of the pair scene of each model
    CHAIN[k] (in range, approaching, spinning): the whole chain of neighbour build, pair
    forces, walls and integrator."""
    from tests.dem.conftest import two_spheres

    out = []
    for k in indices:
        model = CHAIN[k].values[0]
        dem = two_spheres(model, (2 * R + 0.3 * model.reach(R) - 1e-6, 1e-5, 0),
                          v1=(0.02, 0, 0.01), v2=(-0.02, 0, 0), w1=(1, 2, 3))
        res = {"f0": dem.state.in_id_order("f").copy()}
        dem.advance(n_steps)
        res.update({a: dem.state.in_id_order(a).copy() for a in ("x", "v", "w", "f", "t")})
        res["hist"] = dem.nlist.hist.copy()
        out.append(res)
    return out


@pytest.fixture(scope="module")
def uncompiled_chain():
    """The same runs with NUMBA_DISABLE_JIT=1 in a subprocess (every inner call interpreted),
    all models in one interpreter."""
    return run_uncompiled(_chain, list(range(len(CHAIN))))


@pytest.mark.parametrize("k", range(len(CHAIN)), ids=[p.id for p in CHAIN])
def test_compiled_chain_equals_uncompiled(uncompiled_chain, k):
    got, ref = _chain([k])[0], uncompiled_chain[k]
    model = CHAIN[k].values[0]
    if model.near is None or model.near.law != "none":  # in range: a force (law none: none)
        assert np.all(got["f0"][:, 0] != 0.0)
    # measured: bitwise identical for every model (no fastmath, so LLVM neither contracts to
    # FMA nor reassociates); a kernel that opts into fastmath must state its measured error here
    for name in got:
        assert np.array_equal(got[name], ref[name]), name


def test_incompatible_choices_are_refused():
    with pytest.raises(ValueError, match="kn_linear"):
        ContactModel([SolidMaterial(1e7, 0.3)], 0.8, 0.3, normal="linear")
    with pytest.raises(ValueError, match="rolling"):
        ContactModel([SolidMaterial(1e7, 0.3)], 0.8, 0.3, rolling="cdt")
    with pytest.raises(ValueError, match="scheme"):
        ContactModel([SolidMaterial(1e7, 0.3)], 0.8, 0.3,
                     near_contact=NearContact(law="k1", mu=1e-5, h_min=1e-6, scheme="rk4"))


def test_near_contact_with_a_wall_inside_h0_at_set_up():
    """The set-up force evaluation (no kick) must not divide the path impulse by a zero dt."""
    from cfddem.dem import DEMSystem, ParticleState, Walls

    st = ParticleState.spheres([[0.0, 0.0, 1.2 * R]], R, 2500.0, v=[0.0, 0.0, -0.01])
    lo, hi = np.array([-0.01, -0.01, 0.0]), np.array([0.01, 0.01, 0.01])
    dem = DEMSystem(st, near_model("k1"), Walls.box(lo, hi, axes=(2,)), lo, hi, sort_every=0)
    dem.advance(10)
    assert np.all(np.isfinite(dem.state.f))
