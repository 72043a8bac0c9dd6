"""Small DEM scenes shared by the DEM tests."""

from __future__ import annotations

import numpy as np
import pytest

from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls


def two_spheres(model, x2, v1=(0, 0, 0), v2=(0, 0, 0), w1=(0, 0, 0), w2=(0, 0, 0), r=5e-4,
                rho=2500.0, dt=None, r2=None):
    """Sphere 1 at the origin, sphere 2 at x2; no gravity, no walls."""
    radius = np.array([r, r if r2 is None else r2])
    st = ParticleState.spheres(np.array([[0.0, 0.0, 0.0], x2]), radius, rho,
                               v=np.array([v1, v2], dtype=float),
                               w=np.array([w1, w2], dtype=float))
    lo, hi = np.full(3, -0.05), np.full(3, 0.05)
    return DEMSystem(st, model, Walls.none(), lo, hi, gravity=(0, 0, 0), dt=dt, sort_every=0)


@pytest.fixture
def pair_factory():
    """The :func:`two_spheres` builder."""
    return two_spheres


@pytest.fixture
def hertz_model():
    return ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
