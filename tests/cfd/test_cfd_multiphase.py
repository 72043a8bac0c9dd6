"""Void-fraction terms of model A: mass conservation with eps(x, y, t), the eps = 1 limit,
and the fixed-bed pressure gradient against Ergun (1952)."""

import math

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
    VelocityInlet,
)
from cfddem.physics.drag import ergun_beta_p, ergun_pressure_gradient, volumetric_beta


def eps_field(grid, t):
    x, y = np.meshgrid(grid.xc, grid.yc, indexing="ij")
    return 0.7 + 0.2 * np.sin(2 * np.pi * x / grid.lx) * np.cos(np.pi * y / grid.ly) \
        * np.cos(40.0 * t) + 0.05 * np.sin(60.0 * t)


def own_imbalance(grid, s, eps_new, eps_old, dt, eps_older=None):
    """Continuity residual recomputed here, independently of cfddem.cfd.pressure.

    d(eps)/dt by implicit Euler, or by BDF2 when ``eps_older`` is given."""
    e = np.pad(eps_new, 1, mode="edge")
    eu = 0.5 * (e[:-1, 1:-1] + e[1:, 1:-1])
    ev = 0.5 * (e[1:-1, :-1] + e[1:-1, 1:])
    qx = eu * s.u * grid.dy * grid.depth
    qy = ev * s.v * grid.dx * grid.depth
    if eps_older is None:
        deps = (eps_new - eps_old) / dt
    else:
        deps = (3 * eps_new - 4 * eps_old + eps_older) / (2 * dt)
    return qx[1:] - qx[:-1] + qy[:, 1:] - qy[:, :-1] + grid.cell_volume * deps


@pytest.mark.parametrize("psolver, scheme", [("direct", "euler"), ("amg", "euler"),
                                             ("direct", "bdf2")])
def test_mass_conservation_with_eps_varying_in_space_and_time(psolver, scheme):
    grid = Grid(12, 20, 0.06, 0.1, 0.01)
    inlet = VelocityInlet(0.3, ramp_time=5e-3)
    bcs = Boundaries(NoSlipWall(), FreeSlipWall(), inlet, PressureOutlet(0.0))
    opts = SolverOptions(max_iter=8, pressure_solver=psolver, time_scheme=scheme)
    s = GasSolver(grid, Fluid(1.2, 1.8e-5, (0.0, -9.81)), bcs, opts, eps=eps_field(grid, 0.0))
    dt = 1e-3
    eps_older = None
    for n in range(1, 11):
        eps_old = s.eps
        eps_new = eps_field(grid, n * dt)
        info = s.step(dt, eps_new)
        assert info.continuity < 1e-8
        q_in = np.sum(eps_new[:, 0] * inlet.speed(n * dt, grid.xc)) * grid.dx * grid.depth
        assert info.ref_flux == pytest.approx(q_in)
        res = own_imbalance(grid, s, eps_new, eps_old, dt, eps_older)
        assert np.sum(np.abs(res)) < 1e-8 * q_in
        if scheme == "bdf2":
            eps_older = eps_old


def small_cavity(eps=None, **extra):
    grid = Grid(12, 12, 1.0, 1.0, 0.1)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    # a fixed number of outer iterations (tol = 0), so that runs are comparable iterate by
    # iterate whatever the residual normalisation
    s = GasSolver(grid, Fluid(1.0, 0.01), bcs, SolverOptions(max_iter=20, tol=0.0), eps=eps)
    for _ in range(5):
        s.step(0.05, **extra)
    return s


def test_eps_one_without_sources_is_the_single_phase_solver():
    ref = small_cavity()
    z_u, z_v = np.zeros((13, 12)), np.zeros((12, 13))
    same = small_cavity(eps=np.ones((12, 12)), eps_new=np.ones((12, 12)),
                        eps_old=np.ones((12, 12)), beta_u=z_u, beta_v=z_v, src_u=z_u, src_v=z_v)
    assert np.array_equal(ref.u, same.u) and np.array_equal(ref.v, same.v)
    assert np.array_equal(ref.p, same.p)


def test_uniform_eps_cancels_from_model_a():
    """Constant eps multiplies every term of model A, so u, v and p equal single phase."""
    ref = small_cavity()
    por = small_cavity(eps=np.full((12, 12), 0.6))
    assert np.max(np.abs(por.u - ref.u)) < 1e-10
    assert np.max(np.abs(por.v - ref.v)) < 1e-10
    assert np.max(np.abs(por.p - ref.p)) < 1e-8 * np.ptp(ref.p)


@pytest.mark.parametrize("u_s", [0.01, 0.5])
def test_fixed_bed_pressure_gradient_matches_ergun(u_s):
    """Uniform upflow through a fixed bed, Ergun's beta as the implicit drag coefficient."""
    eps0, d, rho, mu, gy = 0.42, 5e-4, 1.2, 1.8e-5, -9.81
    grid = Grid(4, 30, 0.01, 0.05, 0.01)
    bcs = Boundaries(FreeSlipWall(), FreeSlipWall(), VelocityInlet(u_s / eps0),
                     PressureOutlet(0.0))
    s = GasSolver(grid, Fluid(rho, mu, (0.0, gy)), bcs, SolverOptions(max_iter=200, tol=1e-10),
                  eps=np.full((4, 30), eps0))
    for _ in range(6):   # beta depends on the slip: update it from the gas velocity
        slip = np.abs(s.v)
        beta_v = np.array([[volumetric_beta(ergun_beta_p(eps0, w, d, rho, mu), eps0, d)
                            for w in row] for row in slip])
        beta_u = np.full((5, 30), volumetric_beta(ergun_beta_p(eps0, 0.0, d, rho, mu), eps0, d))
        info = s.step(math.inf, beta_u=beta_u, beta_v=beta_v)
    assert info.converged and info.continuity < 1e-8
    dpdy = np.mean(np.diff(s.p[:, 5:-5], axis=1)) / grid.dy
    expected = -ergun_pressure_gradient(eps0, u_s, d, rho, mu) + rho * gy
    assert dpdy == pytest.approx(expected, rel=5e-3)
    gx, gyf = s.pressure_gradient()
    assert gyf.shape == (4, 31) and gx.shape == (5, 30)
    assert np.allclose(gyf[:, 1:-1], expected, rtol=5e-3)
