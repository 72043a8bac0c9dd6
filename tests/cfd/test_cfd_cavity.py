"""Lid-driven cavity at Re = 100 on a coarse grid against Ghia, Ghia & Shin (1982)."""

import math

import numpy as np
import pytest

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, SolverOptions
from cfddem.cfd.ghia import GHIA_U, GHIA_V, centreline_profiles
from cfddem.cfd.momentum import CONVECTION_IDS

# Max |deviation| from Ghia allowed on a 32 x 32 grid: first-order upwind carries an O(h)
# numerical viscosity (measured 0.022); van Leer is second order (measured 0.006, about the
# scatter of Ghia's own 129 x 129 solution around grid-converged results).
TOLERANCE_32 = {"upwind": 0.03, "vanleer": 0.01}


def cavity(n, scheme, algorithm="simple"):
    grid = Grid(n, n, 1.0, 1.0, 0.1)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    relax = {"simple": (0.7, 0.3), "simplec": (0.8, 1.0)}[algorithm]
    opts = SolverOptions(algorithm=algorithm, convection=scheme, alpha_u=relax[0],
                         alpha_p=relax[1], max_iter=3000, tol=1e-6)
    s = GasSolver(grid, Fluid(rho=1.0, mu=0.01), bcs, opts)
    return s, s.step(math.inf)


@pytest.mark.parametrize("scheme", sorted(CONVECTION_IDS))
def test_cavity_re100_vs_ghia(scheme):
    s, info = cavity(32, scheme)
    assert info.converged
    assert info.continuity < 1e-8
    u, v = centreline_profiles(s.u, s.v)
    dev = max(np.max(np.abs(u - GHIA_U[100])), np.max(np.abs(v - GHIA_V[100])))
    assert dev < TOLERANCE_32[scheme]


def test_simplec_converges_to_the_same_solution_faster():
    s1, i1 = cavity(24, "vanleer", "simple")
    s2, i2 = cavity(24, "vanleer", "simplec")
    assert i1.converged and i2.converged
    assert i2.iterations < i1.iterations
    assert np.max(np.abs(s1.u - s2.u)) < 1e-4
