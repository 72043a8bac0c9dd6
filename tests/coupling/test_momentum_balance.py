"""Momentum exchange: the force on the gas plus the sum of the particle drag forces is zero to
round-off, semi-implicit and explicit; interpolation is the transpose of spreading; forces have
the model-A form; sub-step selection."""

import math

import numpy as np
import pytest

from cfddem.cfd.grid import Grid
from cfddem.coupling.coupler import Coupler
from cfddem.coupling.kernel import CELL, XFACE, YFACE
from cfddem.coupling.substeps import dem_substeps
from cfddem.physics.drag import DRAG_LAWS, drag_beta_p

RHO_F, MU = 1.2, 1.8e-5


def face_gradients(grid, p):
    dpdx = np.zeros((grid.nx + 1, grid.ny))
    dpdx[1:-1] = (p[1:] - p[:-1]) / grid.dx
    dpdy = np.zeros((grid.nx, grid.ny + 1))
    dpdy[:, 1:-1] = (p[:, 1:] - p[:, :-1]) / grid.dy
    return dpdx, dpdy


def setup(implicit, law="gidaspow", **opts):
    grid = Grid(10, 16, 0.02, 0.032, depth=3e-3)
    rng = np.random.default_rng(7)
    n = 300
    r = np.full(n, 2.5e-4)
    pos = np.column_stack([rng.uniform(r[0], grid.lx - r[0], n),
                           rng.uniform(r[0], grid.ly - r[0], n),
                           rng.uniform(r[0], grid.depth - r[0], n)])
    vel = rng.normal(0, 0.1, (n, 3))
    u = rng.normal(0.2, 0.3, (grid.nx + 1, grid.ny))
    v = rng.normal(0.5, 0.3, (grid.nx, grid.ny + 1))
    p = rng.normal(0, 10.0, (grid.nx, grid.ny))
    c = Coupler(grid, RHO_F, MU, drag_law=law, implicit=implicit, eps_min=0.05, **opts)
    c.locate(pos, r)
    return grid, c, pos, vel, u, v, p


@pytest.mark.parametrize("implicit", [True, False])
@pytest.mark.parametrize("law", sorted(DRAG_LAWS))
@pytest.mark.parametrize("method", ["centroid", "divided"])
def test_gas_force_plus_particle_drag_is_zero(implicit, law, method):
    grid, c, _pos, vel, u, v, p = setup(implicit, law, method=method)
    beta_u, src_u, beta_v, src_v = c.exchange(u, v, vel)
    u_new = u + 0.05  # any gas velocity after the step
    v_new = v - 0.02
    gas_x = np.sum((src_u - beta_u * u_new) * c.face_volume(XFACE))
    gas_y = np.sum((src_v - beta_v * v_new) * c.face_volume(YFACE))
    _total, drag = c.particle_forces(u_new, v_new, *face_gradients(grid, p))
    scale = np.sum(np.abs(drag[:, :2]))
    assert abs(gas_x + drag[:, 0].sum()) < 1e-13 * scale
    assert abs(gas_y + drag[:, 1].sum()) < 1e-13 * scale
    assert abs(drag[:, 0].sum()) > 1e-6 * scale  # a real, non-trivial exchange


def test_forces_have_model_a_form_at_uniform_fields():
    grid, c, _pos, vel, u, v, p = setup(True)
    u[:] = 0.3
    v[:] = 0.7
    dpdx, dpdy = -50.0, 120.0
    xc, yc = np.meshgrid(grid.xc, grid.yc, indexing="ij")
    p = dpdx * xc + dpdy * yc
    c.exchange(u, v, vel)
    total, drag = c.particle_forces(u, v, *face_gradients(grid, p))
    eps_p = c.gather(CELL, c.eps)
    d = 2 * c.radius
    for k in (0, 17, 299):
        slip = math.sqrt((0.3 - vel[k, 0]) ** 2 + (0.7 - vel[k, 1]) ** 2 + vel[k, 2] ** 2)
        b = drag_beta_p(DRAG_LAWS["gidaspow"], eps_p[k], slip, d[k], RHO_F, MU)
        vp = math.pi * d[k] ** 3 / 6
        assert drag[k] == pytest.approx(b * (np.array([0.3, 0.7, 0.0]) - vel[k]), rel=1e-12,
                                        abs=0)
        assert total[k] == pytest.approx(drag[k] - vp * np.array([dpdx, dpdy, 0.0]), rel=1e-9,
                                         abs=0)


def test_gather_is_transpose_of_spread():
    _grid, c, pos, _vel, u, v, p = setup(True, method="divided", kernel_width=5e-3)
    rng = np.random.default_rng(2)
    a = rng.normal(size=pos.shape[0])
    for loc, field in ((CELL, p), (XFACE, u), (YFACE, v)):
        lhs = np.sum(c.spread_per_volume(loc, a) * c.face_volume(loc) * field)
        rhs = np.sum(a * c.gather(loc, field))
        assert lhs == pytest.approx(rhs, rel=1e-12)


def test_uniform_field_gathers_exactly():
    _grid, c, _pos, _vel, u, _v, _p = setup(True, method="divided", kernel_width=8e-3)
    # 0.37 x a sum of ~256 weights (16 sub-points x the kernel's cells) that is 1 up to
    # rounding: sqrt(256) u = 1.8e-15 (measured 1.5e-16); 10x
    assert np.allclose(c.gather(XFACE, np.full_like(u, 0.37)), 0.37, rtol=1e-13, atol=0)


def test_dem_substeps():
    assert dem_substeps(1e-4, 3e-6) == (34, pytest.approx(1e-4 / 34))
    assert dem_substeps(1e-4, 1e-4)[0] == 1
    assert dem_substeps(1e-4, 3e-6, override=50)[0] == 50
    with pytest.raises(ValueError, match="dem_substeps = 10"):
        dem_substeps(1e-4, 3e-6, override=10)
