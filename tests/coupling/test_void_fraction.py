"""Void fraction from particles: bounds, exact conservation of solid volume, the divided sphere
against the analytic sphere-slab overlap, clipping warning, kernel == py_func."""

import math
import warnings

import numpy as np
import pytest

from cfddem.cfd.grid import Grid
from cfddem.coupling import kernel
from cfddem.coupling.coupler import Coupler

METHODS = [{"method": "centroid"}, {"method": "divided"},
           {"method": "divided", "kernel_width": 6e-3}]


def random_bed(n, grid, r, seed=1):
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(r, grid.lx - r, n), rng.uniform(r, grid.ly - r, n),
                           rng.uniform(r, grid.depth - r, n)])
    return pos, np.full(n, r)


@pytest.mark.parametrize("opts", METHODS)
@pytest.mark.parametrize("periodic", [False, True])
def test_solid_volume_conserved_and_bounded(opts, periodic):
    grid = Grid(12, 20, 0.024, 0.04, depth=4e-3)
    pos, rad = random_bed(400, grid, 5e-4)
    c = Coupler(grid, 1.2, 1.8e-5, eps_min=0.05, periodic_x=periodic, **opts)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        eps = c.locate(pos, rad)
    solid = np.sum((1 - eps) * grid.cell_volume)
    assert solid == pytest.approx(np.sum(4 / 3 * math.pi * rad ** 3), rel=1e-12)
    assert np.all(eps > 0) and np.all(eps <= 1)


def test_particle_straddling_a_wall_with_wide_kernel_keeps_its_volume():
    grid = Grid(8, 8, 0.008, 0.008, depth=1e-3)
    pos = np.array([[0.0004, 0.0004, 5e-4], [0.0079, 0.004, 5e-4]])
    rad = np.array([4e-4, 3e-4])
    c = Coupler(grid, 1.2, 1.8e-5, method="divided", kernel_width=5e-3, eps_min=0.0)
    eps = c.locate(pos, rad)
    assert np.sum((1 - eps) * grid.cell_volume) == pytest.approx(
        np.sum(4 / 3 * math.pi * rad ** 3), rel=1e-12)


@pytest.mark.parametrize("delta_over_r", [0.0, 0.3, 0.7])
def test_divided_sphere_matches_analytic_slab_overlap(delta_over_r):
    """A sphere whose centre is delta from a cell face: the volume beyond the face is the cap
    pi h^2 (3R - h) / 3, h = R - delta (analytic)."""
    r = 1e-3
    grid = Grid(4, 4, 0.02, 0.02, depth=3e-3)
    x_face = 2 * grid.dx
    pos = np.array([[x_face - delta_over_r * r, 0.5 * grid.dy, 1.5e-3]])
    c = Coupler(grid, 1.2, 1.8e-5, method="divided", n_shells=8, n_directions=64)
    eps = c.locate(pos, np.array([r]))
    beyond = np.sum((1 - eps[2:]) * grid.cell_volume) / (4 / 3 * math.pi * r ** 3)
    h = r - delta_over_r * r
    cap = math.pi * h ** 2 * (3 * r - h) / 3 / (4 / 3 * math.pi * r ** 3)
    assert beyond == pytest.approx(cap, abs=0.02)
    if delta_over_r > 0:  # the centroid puts it all on one side
        centroid = Coupler(grid, 1.2, 1.8e-5, method="centroid").locate(pos, np.array([r]))
        assert np.sum(1 - centroid[2:]) == 0.0


def test_clipping_warns_and_floors():
    grid = Grid(4, 4, 0.004, 0.004, depth=1e-3)
    pos = np.array([[5e-4, 5e-4, 5e-4]] * 3)
    c = Coupler(grid, 1.2, 1.8e-5, method="centroid", eps_min=0.3)
    with pytest.warns(RuntimeWarning, match="eps_min"):
        eps = c.locate(pos, np.full(3, 5e-4))
    assert eps.min() == 0.3 and c.n_clipped == 1


def test_kernels_match_py_func():
    grid = Grid(5, 7, 0.01, 0.014, depth=2e-3)
    pos, rad = random_bed(30, grid, 4e-4, seed=3)
    offs = kernel.sphere_subpoints(2, 5)
    args = (pos, 0, 1, np.maximum(rad, 1e-3), offs, grid.dx, grid.dy, grid.nx, grid.ny, False)
    a = [np.empty((30, m), dtype=np.int32) for m in (10, 10, 20, 20, 20, 20)]
    b = [np.empty((30, m), dtype=np.int32) for m in (10, 10, 20, 20, 20, 20)]
    kernel.locate(*args, *a)
    kernel.locate.py_func(*args, *b)
    assert all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))
    ic, jc, iu, ju, iv, jv = a
    # each sub-point's halves sit on the two faces of its cell
    assert np.array_equal(iu[:, ::2], ic) and np.array_equal(iu[:, 1::2], ic + 1)
    assert np.array_equal(jv[:, ::2], jc) and np.array_equal(jv[:, 1::2], jc + 1)
    assert np.array_equal(ju[:, ::2], jc) and np.array_equal(iv[:, 1::2], ic)
    amount = np.linspace(1, 2, 30)
    for (ii, jj), shape in (((ic, jc), (5, 7)), ((iu, ju), (6, 7)), ((iv, jv), (5, 8))):
        f1, f2, f3 = np.zeros(shape), np.zeros(shape), np.zeros(shape)
        kernel.spread(ii, jj, amount, f1)
        kernel.spread.py_func(ii, jj, amount, f2)
        kernel.spread2(ii, jj, amount, 2 * amount, f2, f3)
        assert np.allclose(2 * f1, f2, rtol=1e-14) and np.allclose(2 * f1, f3, rtol=1e-14)
        g1, g2 = np.empty(30), np.empty(30)
        kernel.gather(ii, jj, f1, g1)
        kernel.gather.py_func(ii, jj, f1, g2)
        assert np.allclose(g1, g2, rtol=1e-14)


def test_subpoints_equal_volume_shells():
    pts = kernel.sphere_subpoints(4, 16)
    r = np.linalg.norm(pts, axis=1)
    assert pts.shape == (64, 3) and np.all(r < 1)
    assert np.allclose(np.mean(pts, axis=0), 0, atol=0.02)  # centred
    # second moment of a uniform ball: <x^2> = R^2 / 5
    assert np.mean(pts[:, 0] ** 2) == pytest.approx(0.2, rel=0.05)
