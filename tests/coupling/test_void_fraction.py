"""Void fraction from particles: bounds, exact conservation of solid volume, the divided sphere
against the analytic sphere-slab overlap, clipping warning, kernels against numpy."""

import math
import warnings

import numpy as np
import pytest

from cfddem.cfd.grid import Grid
from cfddem.coupling import kernel
from cfddem.coupling.coupler import Coupler
from cfddem.errors import RunWarning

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
    assert solid == pytest.approx(np.sum(4 / 3 * math.pi * rad ** 3), rel=1e-12, abs=0)
    assert np.all(eps > 0) and np.all(eps <= 1)


def test_particle_straddling_a_wall_with_wide_kernel_keeps_its_volume():
    grid = Grid(8, 8, 0.008, 0.008, depth=1e-3)
    pos = np.array([[0.0004, 0.0004, 5e-4], [0.0079, 0.004, 5e-4]])
    rad = np.array([4e-4, 3e-4])
    c = Coupler(grid, 1.2, 1.8e-5, method="divided", kernel_width=5e-3, eps_min=0.0)
    eps = c.locate(pos, rad)
    assert np.sum((1 - eps) * grid.cell_volume) == pytest.approx(
        np.sum(4 / 3 * math.pi * rad ** 3), rel=1e-12, abs=0)


@pytest.mark.parametrize("delta_over_r,tol", [(0.0, 1.2e-2), (0.3, 7e-3), (0.7, 7.5e-3)])
def test_divided_sphere_matches_analytic_slab_overlap(delta_over_r, tol):
    """A sphere whose centre is delta from a cell face: the volume beyond the face is the cap
    pi h^2 (3R - h) / 3, h = R - delta (analytic). 8 shells x 64 directions = 512 sub-points of
    1/512 = 2.0e-3 of the volume each: a sampling error of a few sub-points, without a clean
    order in the resolution (measured at 16 x 128: 1.5e-3, 5e-4, 1.7e-3; at 32 x 256: 3.9e-3,
    1.1e-4, 4.1e-4). Measured here 5.9e-3 (delta = 0: sub-points on the face plane count
    beyond), 3.4e-3, 3.7e-3; tolerance 2x each."""
    r = 1e-3
    grid = Grid(4, 4, 0.02, 0.02, depth=3e-3)
    x_face = 2 * grid.dx
    pos = np.array([[x_face - delta_over_r * r, 0.5 * grid.dy, 1.5e-3]])
    c = Coupler(grid, 1.2, 1.8e-5, method="divided", n_shells=8, n_directions=64)
    eps = c.locate(pos, np.array([r]))
    beyond = np.sum((1 - eps[2:]) * grid.cell_volume) / (4 / 3 * math.pi * r ** 3)
    h = r - delta_over_r * r
    cap = math.pi * h ** 2 * (3 * r - h) / 3 / (4 / 3 * math.pi * r ** 3)
    assert beyond == pytest.approx(cap, abs=tol)
    if delta_over_r > 0:  # the centroid puts it all on one side
        centroid = Coupler(grid, 1.2, 1.8e-5, method="centroid").locate(pos, np.array([r]))
        assert np.sum(1 - centroid[2:]) == 0.0


def test_clipping_warns_and_floors():
    grid = Grid(4, 4, 0.004, 0.004, depth=1e-3)
    pos = np.array([[5e-4, 5e-4, 5e-4]] * 3)
    c = Coupler(grid, 1.2, 1.8e-5, method="centroid", eps_min=0.3)
    with pytest.warns(RunWarning, match="eps_min"):
        eps = c.locate(pos, np.full(3, 5e-4))
    assert eps.min() == 0.3 and c.n_clipped == 1


def _cells_numpy(s, length, h, n, periodic):
    """Cell index of coordinates s, written here: wrapped if periodic, else mirrored at the
    walls (a sub-point outside the domain counts where its image is), clamped to 0..n-1."""
    if periodic:
        s = np.mod(s, length)
    else:
        s = np.abs(s)
        s = np.where(s > length, 2 * length - s, s)
    return np.clip((s / h).astype(np.int64), 0, n - 1)


@pytest.mark.parametrize("periodic", [False, True])
def test_kernels_against_numpy(periodic):
    """The cell lists of ``locate`` and the coupler's spreads and gathers at the three staggered
    locations against the sub-point rule written here with numpy (every sub-point into its
    cell, half of it onto each of the cell's two faces; np.add.at, fancy indexing), with kernel
    radii large enough to put sub-points beyond the walls."""
    grid = Grid(5, 7, 0.01, 0.014, depth=2e-3)
    pos, rad = random_bed(30, grid, 4e-4, seed=3)
    pos[0, :2], pos[1, :2] = (2e-4, 2e-4), (grid.lx - 2e-4, grid.ly - 2e-4)  # in the corners
    c = Coupler(grid, 1.2, 1.8e-5, method="divided", kernel_width=2e-3, n_shells=2,
                n_directions=5, eps_min=0.0, periodic_x=periodic)
    c.locate(pos, rad)
    offs = kernel.sphere_subpoints(2, 5)
    r_k = np.maximum(rad, 1e-3)
    sx = pos[:, 0, None] + r_k[:, None] * offs[None, :, 0]
    sy = pos[:, 1, None] + r_k[:, None] * offs[None, :, 1]
    for sv, length in ((sx, grid.lx), (sy, grid.ly)):  # the mirror / wrap is exercised
        assert (sv < 0).any() and (sv > length).any()
    ic = _cells_numpy(sx, grid.lx, grid.dx, grid.nx, periodic)
    jc = _cells_numpy(sy, grid.ly, grid.dy, grid.ny, False)
    # each particle's cells listed once, with the number of its sub-points in each
    cl = c._cells
    for q in range(30):
        want = dict(zip(*np.unique(ic[q] * grid.ny + jc[q], return_counts=True)))
        k = cl["count"][q]
        assert dict(zip(cl["cell"][q, :k], cl["hits"][q, :k])) == want
    east = (ic + 1) % grid.nx if periodic else ic + 1
    nodes = {kernel.CELL: ((ic, jc),), kernel.XFACE: ((ic, jc), (east, jc)),
             kernel.YFACE: ((ic, jc), (ic, jc + 1))}  # a sub-point's node(s) at each location
    amount = np.linspace(1, 2, 30)
    rng = np.random.default_rng(0)
    for loc, parts in nodes.items():
        shape = {kernel.CELL: (5, 7), kernel.XFACE: (6, 7), kernel.YFACE: (5, 8)}[loc]
        ref = np.zeros(shape)
        for ii, jj in parts:
            np.add.at(ref, (ii, jj), np.repeat(amount[:, None] / (10 * len(parts)), 10, axis=1))
        vol = c.face_volume(loc)
        one = c.spread_per_volume(loc, amount) * vol
        two = [a * vol for a in c.spread_per_volume(loc, amount, 2 * amount)]
        # summation order differs from np.add.at: up to 300 positive terms a node, sqrt(300) u
        # = 1.9e-15 (measured <= 6.6e-16 relative); 10x
        for got, k in ((one, 1), (two[0], 1), (two[1], 2)):
            assert np.allclose(got, k * ref, rtol=1e-13, atol=0)
        field = rng.normal(size=shape)
        if loc == kernel.XFACE and periodic:
            field[-1] = field[0]  # x face nx is face 0
        want = np.mean([field[ii, jj] for ii, jj in parts], axis=0).mean(axis=1)
        # a mean of up to 20 unit-scale values in another order (measured 3.8e-15 relative); 10x,
        # and the same absolute floor where the mean cancels
        assert np.allclose(c.gather(loc, field), want, rtol=1e-13, atol=1e-13)


def test_subpoints_equal_volume_shells():
    pts = kernel.sphere_subpoints(4, 16)
    r = np.linalg.norm(pts, axis=1)
    assert pts.shape == (64, 3) and np.all(r < 1)
    assert np.allclose(np.mean(pts, axis=0), 0, atol=0.02)  # centred
    # second moment of a uniform ball: <x^2> = R^2 / 5
    assert np.mean(pts[:, 0] ** 2) == pytest.approx(0.2, rel=0.05)
