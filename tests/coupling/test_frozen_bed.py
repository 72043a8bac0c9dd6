"""Mixture momentum of the discretisation: a frozen (fixed) particle bed in the gas solver.

Summed over the gas and the particles, model A has ``-eps grad p - (1 - eps) grad p = -grad p``,
so at steady state (inlet pressure - outlet pressure) x area = the fluid force on the particles
+ the gas weight, whatever the drag law. The discrete split holds on every face control volume
only if the solid volume the kernel gives a face is ``1 - eps_f`` of the gas solver; these tests
check that identity exactly and the resulting balance in a steady gas solve (where only the
gas inertia, dropped by a vanishing density, and round-off remain).
"""

import math

import numpy as np
import pytest

from cfddem.cfd import (
    Boundaries,
    Fluid,
    FreeSlipWall,
    GasSolver,
    Grid,
    PressureOutlet,
    SolverOptions,
    VelocityInlet,
)
from cfddem.cfd.pressure import face_eps
from cfddem.coupling.coupler import Coupler
from cfddem.coupling.kernel import XFACE, YFACE

G = 9.81


def bed(grid, n, seed, top, bottom=0.0):
    """n particles of radius 4e-4 m at random between heights ``bottom`` and ``top`` (fractions
    of the grid height; 0 = resting on the inlet)."""
    rng = np.random.default_rng(seed)
    r = np.full(n, 4e-4)
    pos = np.column_stack([rng.uniform(r[0], grid.lx - r[0], n),
                           rng.uniform(max(r[0], bottom * grid.ly), top * grid.ly, n),
                           rng.uniform(r[0], grid.depth - r[0], n)])
    return pos, r


@pytest.mark.parametrize("method", ["centroid", "divided"])
@pytest.mark.parametrize("periodic", [False, True])
def test_face_solid_fraction_is_one_minus_gas_face_eps(method, periodic):
    grid = Grid(7, 11, 0.014, 0.022, depth=3e-3)
    pos, r = bed(grid, 400, 3, 0.8)
    c = Coupler(grid, 1.2, 1.8e-5, method=method, eps_min=0.0, periodic_x=periodic)
    eps = c.locate(pos, r)
    eu, ev = face_eps(eps, periodic)
    vp = 4.0 / 3.0 * math.pi * r ** 3
    for loc, ef in ((XFACE, eu), (YFACE, ev)):
        solid = c.spread_per_volume(loc, vp)
        if periodic and loc == XFACE:
            solid, ef = solid[:-1], ef[:-1]  # x-face nx is face 0
        assert np.allclose(solid, 1.0 - ef, rtol=0, atol=1e-13)
        assert np.sum(c.spread_per_volume(loc, vp) * c.face_volume(loc)) == pytest.approx(
            vp.sum(), rel=1e-13, abs=0)


@pytest.mark.parametrize(("u_s", "bottom", "mu_gas", "rel"), [
    (0.05, 0.0, 1.8e-9, 1e-6), (0.4, 0.0, 1.8e-9, 1e-6), (0.4, 0.0, 1.8e-5, 1e-4),
    (0.4, 0.25, 1.8e-5, 1e-9)])
def test_frozen_bed_pressure_drop_equals_particle_fluid_force(u_s, bottom, mu_gas, rel):
    """The drag uses mu = 1.8e-5 Pa s; the gas momentum equation ``mu_gas``. A bed away from
    the inlet and outlet leaves uniform flow there and the balance is exact; a bed on the inlet
    leaves the viscous normal stress on the inlet face out of the half-cell balance (relative
    1e-5 at mu_gas = mu; with a near-inviscid gas the balance is exact again). The kernel that
    merged the bottom half cell into the first interior face gave -5 % here."""
    grid = Grid(6, 12, 0.012, 0.024, depth=3e-3)
    pos, r = bed(grid, 500, 5, 0.5 + bottom, bottom)
    rho, mu = 1e-6, 1.8e-5  # vanishing gas density: no gas inertia, same drag (Stokes regime)
    c = Coupler(grid, rho, mu, drag_law="gidaspow", eps_min=0.0)
    eps = c.locate(pos, r)
    bcs = Boundaries(FreeSlipWall(), FreeSlipWall(), VelocityInlet(u_s / eps[:, 0]),
                     PressureOutlet(0.0))
    gas = GasSolver(grid, Fluid(rho, mu_gas, (0.0, -G)), bcs,
                    SolverOptions(tol=1e-12, max_iter=400), eps=eps)
    vel = np.zeros_like(pos)
    for _ in range(3):  # beta_p depends on the slip
        beta_u, src_u, beta_v, src_v = c.exchange(gas.u, gas.v, vel)
        info = gas.step(math.inf, eps, eps, beta_u, beta_v, src_u, src_v)
    assert info.converged
    total, drag = c.particle_forces(gas.u, gas.v, *gas.pressure_gradient())
    area = grid.lx * grid.depth
    dp = float(np.mean(gas.boundary_pressure("south")))  # outlet at 0
    gas_weight = rho * G * (grid.lx * grid.ly * grid.depth - np.sum(4 / 3 * math.pi * r ** 3))
    fluid_force = total[:, 1].sum()
    assert fluid_force > 0.5 * drag[:, 1].sum() > 0  # drag and pressure force both carry
    assert dp * area == pytest.approx(fluid_force + gas_weight, rel=rel)
    # sideways: the side walls' pressures carry the net x force (the random bed is not
    # symmetric; 5-9 % of the vertical force here), up to the viscous shear of the no-slip
    # tangential condition on the inlet and outlet faces
    side = np.sum(gas.boundary_pressure("west") - gas.boundary_pressure("east")) * grid.dy
    assert abs(total[:, 0].sum()) > 1e-2 * fluid_force
    assert total[:, 0].sum() == pytest.approx(side * grid.depth, abs=5e-4 * fluid_force)
