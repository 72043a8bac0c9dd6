"""Linear solvers: AMG hierarchy reuse policy, direct/AMG agreement, size-based default."""

import numpy as np
import pyamg

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall
from cfddem.cfd.linear import PressureSolver
from cfddem.cfd.options import DIRECT_PRESSURE_MAX_CELLS


def test_amg_reuses_hierarchy_until_the_matrix_drifts():
    a = pyamg.gallery.poisson((40, 40), format="csr")
    b = np.random.default_rng(0).normal(size=a.shape[0])
    ps = PressureSolver("amg", 1e-10, rebuild_every=3, rebuild_tol=0.2)
    x = ps.solve(a, b)
    assert ps.n_builds == 1
    assert np.linalg.norm(a @ x - b) < 1e-9 * np.linalg.norm(b)
    ps.solve(1.1 * a, b)                      # 10 % change: hierarchy reused
    assert ps.n_builds == 1
    x = ps.solve(1.5 * a, b)                  # 50 % change: rebuilt
    assert ps.n_builds == 2
    assert np.linalg.norm(1.5 * a @ x - b) < 1e-9 * np.linalg.norm(b)
    for _ in range(3):                        # rebuild_every reached
        ps.solve(1.5 * a, b)
    assert ps.n_builds == 3
    xd = PressureSolver("direct", 0, 1, 0).solve(1.5 * a, b)
    assert np.allclose(x, xd, rtol=1e-7, atol=1e-9 * np.abs(xd).max())


def test_auto_pressure_solver_follows_the_measured_crossover():
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    n_small = int(np.sqrt(DIRECT_PRESSURE_MAX_CELLS))
    small = GasSolver(Grid(n_small, n_small, 1.0, 1.0), Fluid(), bcs)
    large = GasSolver(Grid(n_small + 1, n_small + 1, 1.0, 1.0), Fluid(), bcs)
    assert small.pressure_solver.method == "direct"
    assert large.pressure_solver.method == "amg"
