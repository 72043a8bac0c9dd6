"""Residual normalisation when nothing but the particles drives the gas: gas at rest, no
gravity, no moving boundary, a semi-implicit drag coefficient and a void fraction that changes
in time (the particles moved). The velocity scale of the residuals must then come from the
gas displacement speed of d(eps)/dt, not from a zero reference flux."""

import numpy as np
import pytest

from cfddem.cfd import (
    Boundaries,
    Fluid,
    FreeSlipWall,
    GasSolver,
    Grid,
    NoSlipWall,
    PressureOutlet,
    SolverOptions,
)


@pytest.mark.parametrize("deps", [-0.02, 0.01])
def test_dilation_alone_drives_a_converged_step(deps):
    """Uniform eps change in a column closed at the bottom, open at the top: continuity
    d(eps)/dt + d(eps v)/dy = 0 with v(0) = 0 gives eps v(y) = -y d(eps)/dt exactly."""
    grid = Grid(4, 10, 0.01, 0.03, depth=2e-3)
    bcs = Boundaries(FreeSlipWall(), FreeSlipWall(), NoSlipWall(), PressureOutlet(0.0))
    gas = GasSolver(grid, Fluid(1.2, 1.8e-5, (0.0, 0.0)), bcs, SolverOptions())
    dt = 1e-4
    eps_old = np.full((grid.nx, grid.ny), 0.45)
    eps_new = eps_old + deps
    beta_u = np.full((grid.nx + 1, grid.ny), 2e5)   # packed-bed drag, kg/(m^3 s)
    beta_v = np.full((grid.nx, grid.ny + 1), 2e5)
    info = gas.step(dt, eps_new, eps_old, beta_u, beta_v)
    assert info.converged and info.continuity < 1e-8
    y_faces = np.arange(grid.ny + 1) * grid.dy
    v_exact = -y_faces * (deps / dt) / eps_new[0, 0]
    np.testing.assert_allclose(gas.v, np.broadcast_to(v_exact, gas.v.shape),
                               atol=1e-6 * np.max(np.abs(v_exact)))
    assert np.max(np.abs(gas.u)) < 1e-6 * np.max(np.abs(v_exact))
    # residuals are measured against the displacement speed |d(eps)/dt| / eps max(dx, dy),
    # not against the 1e-30 floor
    speed = abs(deps / dt) / eps_new[0, 0] * max(grid.dx, grid.dy)
    assert info.ref_flux == pytest.approx(speed * grid.ly * grid.depth, rel=1e-12, abs=0)
