"""Failures stop the run with a message naming the particle, the step and the setting."""

import warnings

import numpy as np
import pytest

from cfddem.dem import ContactModel, DEMFailure, DEMSystem, ParticleState, SolidMaterial, Walls

R = 5e-4


def falling(dt, max_overlap=0.1, v=-2.0):
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
    st = ParticleState.spheres([[0.0, 0.0, 2 * R], [3 * R, 0, 2 * R]], R, 2500.0,
                               v=[[0.0, 0.0, v], [0.0, 0.0, 0.0]])
    st.pid[:] = [7, 3]  # permanent ids differ from rows: the message must use the id
    lo, hi = np.array([-0.01, -0.01, 0.0]), np.array([0.01, 0.01, 0.02])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return DEMSystem(st, model, Walls.box(lo, hi, axes=(2,)), lo, hi, dt=dt,
                         max_overlap=max_overlap, sort_every=0)


def test_overlap_failure_names_particle_step_and_setting():
    dem = falling(dt=2e-4)
    with pytest.raises(DEMFailure,
                       match=r"particle 7 \(with wall 0\) at step \d+.*contact\.dt_dem"):
        dem.advance(100)


def test_leaving_the_domain_is_reported():
    dem = falling(dt=2e-3, max_overlap=10.0, v=-20.0)
    with pytest.raises(DEMFailure, match=r"particle 7 at step \d+ left the domain"):
        dem.advance(100)


def test_nan_velocity_stops_at_the_first_drift_naming_the_particle():
    """A NaN velocity makes the centre NaN in the first drift: NaN is not inside the box, so
    the domain check stops the run at step 1 on that particle (id 3, row 1), and says that the
    position blew up rather than that the particle left."""
    dem = falling(dt=1e-6)
    dem.state.v[1, 0] = np.nan
    with pytest.raises(DEMFailure, match=r"^position of particle 3 at step 1 is not finite .*"
                                         r"unstable.*contact\.dt_dem"):
        dem.advance(10)


def test_non_finite_force_is_reported_on_a_particle_of_the_contact():
    """A NaN spin of particle 3, touching particle 7: the tangential force of that contact is
    NaN on both (the NaN flag, not the domain check: centres stay finite). Which of the two is
    named is unspecified (parallel rows race for the flag); particle 5, far away, never is."""
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
    st = ParticleState.spheres([[0.0, 0.0, 5 * R], [2 * R - 1e-6, 0, 5 * R],
                                [-8 * R, 0, 5 * R]], R, 2500.0)
    st.pid[:] = [7, 3, 5]
    lo, hi = np.array([-0.01, -0.01, 0.0]), np.array([0.01, 0.01, 0.02])
    dem = DEMSystem(st, model, Walls.box(lo, hi, axes=(2,)), lo, hi, dt=1e-6, sort_every=0,
                    gravity=(0, 0, 0))
    dem.state.w[1, 0] = np.nan
    with pytest.raises(DEMFailure, match=r"^non-finite force on particle (7|3) at step \d+; "
                                         r"reduce the time step contact\.dt_dem \(now 1e-06 s\)"):
        dem.advance(10)
    assert np.all(np.isfinite(dem.state.x[dem.state.pid == 5]))  # not propagated to 5
