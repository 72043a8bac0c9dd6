"""DEMSystem.wall_forces (the walls' solid-contact force on the particles) against statics and
Coulomb's law, independently of the contact chain: a sphere resting on the floor carries m g,
and a sphere pushed against a side wall and sliding down feels mu times the normal force
upwards, the normal force balancing the push."""

import warnings

import numpy as np
import pytest

from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls

R, RHO, G = 5e-4, 2500.0, 9.81
LO, HI = np.zeros(3), np.array([0.01, 0.01, 0.01])


def system(x, friction=0.3, restitution=0.5, v=None):
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=restitution, friction=friction)
    st = ParticleState.spheres(x, R, RHO, v=v)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return DEMSystem(st, model, Walls.box(LO, HI), LO, HI, gravity=(0.0, 0.0, -G),
                         sort_every=0)


def test_a_resting_sphere_is_carried_by_the_floor():
    dem = system([[0.005, 0.005, R]])
    dem.advance(40000)  # the bounce dies out (restitution 0.5)
    m = dem.state.mass[0]
    f = dem.wall_forces()
    floor = np.flatnonzero(dem.walls.normal[:, 2] > 0.5)[0]
    # at rest the overlap balances the weight: measured equal to the last bit
    assert f[floor, 2] == pytest.approx(m * G, rel=1e-12, abs=0)
    assert np.abs(np.delete(f, floor, axis=0)).max() == 0.0  # no other wall touched
    assert np.abs(f[floor, :2]).max() < 1e-12 * m * G


def test_a_sphere_sliding_down_a_side_wall_feels_mu_p():
    """Pushed against the x = 0 wall by P (half its weight), it slides (mu P < m g): the
    wall's upward force is the Coulomb limit mu P once the normal contact has settled."""
    mu = 0.3
    dem = system([[R, 0.005, 0.008]], friction=mu)
    m = dem.state.mass[0]
    push = np.array([[-0.5 * m * G, 0.0, 0.0]])
    dem.advance(8000, push)
    f = dem.wall_forces()
    side = np.flatnonzero(dem.walls.normal[:, 0] > 0.5)[0]
    assert dem.state.v[0, 2] < 0  # sliding down
    assert f[side, 2] == pytest.approx(mu * f[side, 0], rel=1e-12, abs=0)  # at the Coulomb limit
    # the normal force balances P up to its decaying oscillation: measured 3.9e-4 at 8,000
    # steps (-6.2e-3 at 4,000)
    assert f[side, 0] == pytest.approx(0.5 * m * G, rel=1e-3)
