"""Temporal order of the time schemes: start-up of a body-force-driven channel flow."""

import functools

import numpy as np
import pytest

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, Periodic, SolverOptions

T_END = 0.5


@functools.cache
def startup(scheme, nsteps):
    grid = Grid(4, 12, 0.01, 0.01)
    bcs = Boundaries(Periodic(), Periodic(), NoSlipWall(), NoSlipWall())
    opts = SolverOptions(time_scheme=scheme, algorithm="simplec", alpha_u=1.0, alpha_p=1.0,
                         max_iter=50, tol=1e-12)
    s = GasSolver(grid, Fluid(1.2, 1.8e-5, (0.05, 0.0)), bcs, opts)
    for _ in range(nsteps):
        s.step(T_END / nsteps)
    u = s.u[0].copy()
    u.flags.writeable = False
    return u


@pytest.mark.parametrize("scheme, order", [("euler", 1.0), ("bdf2", 2.0)])
def test_time_scheme_order(scheme, order):
    ref = startup("bdf2", 320)    # same grid, 16x smaller step than the finest below
    errs = np.array([np.max(np.abs(startup(scheme, n) - ref)) for n in (10, 20)])
    observed = np.log2(errs[0] / errs[1])
    assert abs(observed - order) < 0.15, (errs, observed)
