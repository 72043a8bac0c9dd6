"""Plane Poiseuille flow: body-force-driven periodic channel and inlet/outlet channel."""

import math

import numpy as np
import pytest

from cfddem.cfd import (
    Boundaries,
    Fluid,
    GasSolver,
    Grid,
    NoSlipWall,
    Periodic,
    PressureOutlet,
    SolverOptions,
    VelocityInlet,
)

RHO, MU, H = 1.2, 1.8e-5, 0.01


def periodic_channel(ny, g=0.05):
    grid = Grid(4, ny, 0.01, H)
    bcs = Boundaries(Periodic(), Periodic(), NoSlipWall(), NoSlipWall())
    opts = SolverOptions(algorithm="simplec", alpha_u=0.95, alpha_p=1.0, max_iter=2000, tol=1e-10)
    s = GasSolver(grid, Fluid(RHO, MU, (g, 0.0)), bcs, opts)
    info = s.step(math.inf)
    exact = RHO * g * grid.yc * (H - grid.yc) / (2.0 * MU)
    return s, info, exact


def test_poiseuille_profile_and_second_order():
    errs = []
    for ny in (8, 16, 32):
        s, info, exact = periodic_channel(ny)
        assert info.converged
        # periodic in x: every column identical, no cross flow
        assert np.allclose(s.u, s.u[:1], rtol=0, atol=1e-9 * exact.max())
        assert np.max(np.abs(s.v)) < 1e-10 * exact.max()
        errs.append(np.max(np.abs(s.u[0] - exact)) / exact.max())
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert errs[-1] < 2e-3
    assert np.all(order > 1.9), (errs, order)


def test_inlet_outlet_channel_keeps_parabola_and_pressure_drop():
    """A parabolic inlet profile (callable) is carried to the outlet with dp/dx = -12 mu U/H^2."""
    nx, ny, ubar = 24, 16, 0.02   # Re = rho U H / mu ~ 13
    grid = Grid(nx, ny, 0.06, H)

    def profile(t, y):
        return 6.0 * ubar * y * (H - y) / H**2

    bcs = Boundaries(VelocityInlet(profile), PressureOutlet(0.0), NoSlipWall(), NoSlipWall())
    s = GasSolver(grid, Fluid(RHO, MU), bcs, SolverOptions(max_iter=2000, tol=1e-9))
    info = s.step(math.inf)
    assert info.converged
    assert info.continuity < 1e-8
    inlet = profile(0.0, grid.yc)
    # outlet profile = inlet parabola up to the O(dy^2) discretisation error, (dy/H)^2 = 0.004
    assert np.max(np.abs(s.u[-1] - inlet)) < 4e-3 * inlet.max()
    dpdx = np.mean(np.diff(s.p[4:-4], axis=0)) / grid.dx
    assert dpdx == pytest.approx(-12.0 * MU * ubar / H**2, rel=2e-2)
