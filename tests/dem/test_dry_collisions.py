"""Dry contact checks against analytic results, through the whole DEM step."""

import math

import numpy as np
import pytest

from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls
from cfddem.physics.contact import hertz_contact_time

R, RHO, Y, NU = 5e-4, 2500.0, 1e7, 0.3


def head_on(two_spheres, model, v0=0.2, dt=None):
    """Head-on pair; returns (e, contact duration, dem). The gap's zero crossings are
    interpolated linearly within the step (an O(dt^2) time), not rounded to whole steps."""
    dem = two_spheres(model, (2 * R + 1e-6, 0, 0), v1=(v0 / 2, 0, 0), v2=(-v0 / 2, 0, 0), dt=dt)
    t_in = t_out = None
    gap = 1e-6
    for _ in range(20000):
        gap0, t0 = gap, dem.time
        dem.advance(1)
        gap = np.linalg.norm(dem.state.x[0] - dem.state.x[1]) - 2 * R
        crossing = t0 + (dem.time - t0) * gap0 / (gap0 - gap) if gap0 != gap else dem.time
        if t_in is None and gap < 0:
            t_in = crossing
        if t_in is not None and gap >= 0:
            t_out = crossing
            break
    k = np.argsort(dem.state.pid)
    vrel = dem.state.v[k[1], 0] - dem.state.v[k[0], 0]
    return vrel / v0, t_out - t_in, dem


@pytest.mark.parametrize("e", [0.1, 0.3, 0.6, 0.9])
def test_linear_spring_dashpot_restitution_is_prescribed(pair_factory, e):
    """At the automatic dt (50 steps per contact, and gamma_n dt/m* <= 0.01 for the dashpot)
    e is within 2% of the prescribed value (measured: 1.1% at e = 0.3, 0.9% at e = 0.1) and
    converges to it: at dt/16 within 0.1% (velocity Verlet damps with the velocity at
    t + dt/2, a first-order error)."""
    model = ContactModel([SolidMaterial(Y, NU)], restitution=e, friction=0.0, normal="linear",
                         kn_linear=500.0, tangential="none")
    e_sim, _, dem = head_on(pair_factory, model)
    assert e_sim == pytest.approx(e, rel=2e-2)
    e_fine, _, _ = head_on(pair_factory, model, dt=dem.dt / 16)
    assert e_fine == pytest.approx(e, rel=1e-3)


def test_hertz_restitution_liggghts_mapping(pair_factory):
    """LIGGGHTS' beta(e) mapping for Hertz damping, e = 0.9 prescribed. Measured (v0 = 0.2 m/s):
    e - 0.9 = -3.5e-4 at the automatic dt, -1.9e-4 at dt/2, -2.5e-5 at dt/4, -2.0e-5 at dt/8:
    a first-order integrator error (velocity Verlet damps with the half-step velocity) over a
    floor of -2e-5, the mapping's own Hertz error (it is derived for a linear spring).
    Tolerances 2x: 7e-4 at dt, 4e-5 at dt/8."""
    model = ContactModel([SolidMaterial(Y, NU)], restitution=0.9, friction=0.0,
                         tangential="none")
    e_sim, _, dem = head_on(pair_factory, model)
    assert e_sim == pytest.approx(0.9, abs=7e-4)
    e_fine, _, _ = head_on(pair_factory, model, dt=dem.dt / 8)
    assert e_fine == pytest.approx(0.9, abs=4e-5)


def hertz_time_exact(y_eff, r_eff, m_eff, v0):
    """t_c = 2 (delta_max / v0) int_0^1 (1 - x^(5/2))^(-1/2) dx, delta_max from energy
    conservation with F = 4/3 Y* sqrt(R*) delta^1.5; the integral is
    sqrt(pi) Gamma(7/5) / Gamma(9/10) (Johnson 1985, sec. 11.1)."""
    from scipy.special import gamma

    delta_max = (15 * m_eff * v0 ** 2 / (16 * y_eff * math.sqrt(r_eff))) ** 0.4
    return 2 * delta_max / v0 * math.sqrt(math.pi) * gamma(1.4) / gamma(0.9)


def test_hertz_contact_time_elastic(pair_factory):
    """Elastic Hertz pair against the exact contact time. Measured (v0 = 0.2 m/s, crossings
    interpolated): rel. error -1.05e-4 at the automatic dt (69 steps per contact), -2.7e-5 at
    dt/2, -6.9e-6 at dt/4: second order in dt. Tolerance 2x at dt, and the order checked by
    the ratio of the errors at dt and dt/2 (measured 3.8; 4 for second order). e - 1 = -5e-6
    at dt (energy conserved by the symplectic step up to O(dt^2)): tolerance 1e-5."""
    model = ContactModel([SolidMaterial(Y, NU)], restitution=1.0, friction=0.0,
                         tangential="none")
    e_sim, t_c, dem = head_on(pair_factory, model, v0=0.2)
    m = dem.state.mass[0]
    t_ref = hertz_time_exact(model.pp[0, 0], R / 2, m / 2, 0.2)
    assert e_sim == pytest.approx(1.0, abs=1e-5)
    err = t_c / t_ref - 1
    assert abs(err) < 2.1e-4
    _, t_half, _ = head_on(pair_factory, model, v0=0.2, dt=dem.dt / 2)
    assert 3.0 < err / (t_half / t_ref - 1) < 5.0
    # the package's closed form rounds the constant 2 I (15/16)^(2/5) = 2.868266 to 2.8682
    assert hertz_contact_time(model.pp[0, 0], R / 2, m / 2, 0.2) == pytest.approx(t_ref,
                                                                                 rel=3e-5)


def test_momentum_conserved_to_round_off_oblique_frictional(pair_factory):
    model = ContactModel([SolidMaterial(Y, NU)], restitution=0.7, friction=0.3)
    dem = pair_factory(model, (2 * R * 0.99, 3e-4, 1e-4), v1=(0.1, 0.02, 0), v2=(-0.1, 0, 0.03),
                      w1=(0, 0, 50.0), w2=(10.0, 0, 0))
    p0 = dem.state.momentum()
    dem.advance(3000)
    scale = np.abs(dem.state.mass[:, None] * dem.state.v).sum()
    assert np.all(np.abs(dem.state.momentum() - p0) <= 1e-13 * scale)


def test_sliding_sphere_reaches_five_sevenths_rolling():
    model = ContactModel([SolidMaterial(Y, NU)], restitution=0.5, friction=0.3)
    st = ParticleState.spheres([[0.0, 0.0, R]], R, RHO, v=[0.5, 0.0, 0.0])
    lo, hi = np.array([-1.0, -0.01, 0.0]), np.array([1.0, 0.01, 0.02])
    walls = Walls.box(lo, hi, axes=(2,))
    dem = DEMSystem(st, model, walls, lo, hi, gravity=(0, 0, -9.81), sort_every=0)
    dem.advance(int(0.4 / dem.dt))  # sliding ends at t = 2 v0 / (7 mu g) = 0.049 s
    vx, wy = dem.state.v[0, 0], dem.state.w[0, 1]
    assert vx == pytest.approx(5 / 7 * 0.5, rel=5e-3)
    assert wy * R == pytest.approx(vx, rel=5e-3)  # rolling without slip


def test_auto_dt_and_user_dt_warning(pair_factory, hertz_model):
    with pytest.warns(UserWarning, match=r"larger than the automatic time step"):
        dem = pair_factory(hertz_model, (3 * R, 0, 0), dt=1e-3)
    assert dem.dt == 1e-3 and dem.dt_auto < 1e-3
    assert math.isfinite(dem.dt_auto) and dem.dt_reason in ("rayleigh", "hertz")
