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
    with pytest.raises(DEMFailure, match=r"particle 7 \(with wall 0\) at step \d+.*contact\.dt_dem"):
        dem.advance(100)


def test_leaving_the_domain_is_reported():
    dem = falling(dt=2e-3, max_overlap=10.0, v=-20.0)
    with pytest.raises(DEMFailure, match=r"particle 7 at step \d+ left the domain"):
        dem.advance(100)


def test_nan_is_reported_not_propagated():
    dem = falling(dt=1e-6)
    dem.state.v[1, 0] = np.nan
    with pytest.raises(DEMFailure, match=r"(non-finite|left the domain).*particle 3|particle 3"):
        dem.advance(10)
