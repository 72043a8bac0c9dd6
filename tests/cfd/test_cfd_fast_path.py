"""The SIMPLE loop's numba kernels against independent forms, and the kept pressure matrix."""

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from cfddem.cfd import Boundaries, Fluid, GasSolver, Grid, NoSlipWall, SolverOptions
from cfddem.cfd.linear import (
    PressureSolver,
    StencilMatrix,
    momentum_sweeps,
    sgs_solve,
    stencil_residual,
)
from cfddem.cfd.pressure import (
    correct_velocities,
    correct_velocities_kernel,
    correction_matrix_kernel,
    correction_rows,
    face_coefficients_kernel,
    face_eps,
    imbalance,
    imbalance_kernel,
    max_relative_change,
)

PATTERNS = {"plain": {}, "periodic 1 + twin": {"wrap1": 6, "tie_last": True},
            "periodic 2": {"wrap2": True}}


def dominant_rows(mat, rng, margin=1.05):
    """Random rows with a_P = margin * sum |a_nb| on the pattern of ``mat``."""
    vals = -rng.uniform(0.1, 1.0, (mat.n, 5))
    vals[mat.cols < 0] = 0.0
    vals[:, 0] = 0.0
    vals[:, 0] = margin * np.abs(vals).sum(axis=1) + 1e-3
    return vals


@pytest.mark.parametrize("pattern", list(PATTERNS))
def test_gauss_seidel_converges_to_the_lu_solution(pattern):
    mat = StencilMatrix(7, 5, **PATTERNS[pattern])
    rng = np.random.default_rng(1)
    vals = dominant_rows(mat, rng)
    rhs = rng.normal(size=mat.n)
    exact = spla.spsolve(mat.fill(vals).tocsc(), rhs)
    x = np.zeros(mat.n)
    res = np.empty(mat.n)
    r0 = stencil_residual(vals, mat.cols, x, rhs, res)
    assert np.allclose(res, rhs - mat.fill(vals) @ x)
    sweeps = momentum_sweeps(mat, vals, x, rhs, r0, 1e-12, 500)
    assert sweeps < 500
    assert np.allclose(x, exact, rtol=1e-9, atol=1e-11 * np.abs(exact).max())
    if mat.structured:   # the index-arithmetic kernel and the column-table kernel agree
        y = np.zeros(mat.n)
        sgs_solve(vals, mat.cols, y, rhs, r0, 0.0, 7)
        z = np.zeros(mat.n)
        momentum_sweeps(mat, vals, z, rhs, r0, 0.0, 7)
        assert np.allclose(y, z, rtol=1e-13, atol=1e-15)


def test_gauss_seidel_stops_at_the_relative_tolerance():
    mat = StencilMatrix(20, 20)
    rng = np.random.default_rng(2)
    vals = dominant_rows(mat, rng, margin=1.5)
    rhs = rng.normal(size=mat.n)
    x = np.zeros(mat.n)
    res = np.empty(mat.n)
    r0 = stencil_residual(vals, mat.cols, x, rhs, res)
    k = momentum_sweeps(mat, vals, x, rhs, r0, 0.1, 100)
    r1 = stencil_residual(vals, mat.cols, x, rhs, res)
    assert 1 <= k < 100
    assert r1 <= 0.1 * r0


@pytest.mark.parametrize("periodic", [False, True])
@pytest.mark.parametrize("pin", [False, True])
def test_pressure_kernels_equal_the_numpy_forms(periodic, pin):
    nx, ny = 6, 5
    grid = Grid(nx, ny, 0.06, 0.05, depth=0.01)
    rng = np.random.default_rng(3)
    eps = rng.uniform(0.4, 1.0, (nx, ny))
    eu, ev = face_eps(eps, periodic)
    du = rng.uniform(0.1, 1.0, (nx + 1, ny))
    dv = rng.uniform(0.1, 1.0, (nx, ny + 1))
    dv[:, 0] = 0.0      # a wall south
    if periodic:
        du[-1] = du[0]
    else:
        du[0] = 0.0     # a wall west; east faces stay: an outlet
    u, v = rng.normal(size=(nx + 1, ny)), rng.normal(size=(nx, ny + 1))
    deps = rng.normal(size=(nx, ny))
    ax, ay = grid.dx * grid.depth, grid.dy * grid.depth
    div = np.empty((nx, ny))
    total = imbalance_kernel(u, v, eu, ev, deps, ax, ay, grid.cell_volume, div)
    ref = imbalance(grid, u, v, eu, ev, deps)
    assert np.allclose(div, ref, rtol=1e-13, atol=1e-18)
    assert total == pytest.approx(np.abs(ref).sum(), rel=1e-13, abs=0)
    cx, cy = np.empty_like(du), np.empty_like(dv)
    face_coefficients_kernel(du, dv, eu, ev, ax, ay, cx, cy)
    mat = StencilMatrix(nx, ny, wrap1=nx if periodic else 0)
    expect = mat.fill(correction_rows(grid, du, dv, eu, ev, pin)).toarray()
    correction_matrix_kernel(cx, cy, pin, mat.pos, mat.matrix.data)
    assert np.allclose(mat.matrix.toarray(), expect, rtol=1e-13, atol=0.0)
    pc = rng.normal(size=(nx, ny))
    u1, v1 = u.copy(), v.copy()
    correct_velocities(u1, v1, du, dv, pc, periodic)
    u2, v2 = u.copy(), v.copy()
    correct_velocities_kernel(u2, v2, cx, cy, eu, ev, ax, ay, pc, periodic)
    assert np.allclose(u1, u2, rtol=1e-12, atol=1e-15)
    assert np.allclose(v1, v2, rtol=1e-12, atol=1e-15)
    assert max_relative_change(1.1 * cx, cx) == pytest.approx(0.1)
    assert max_relative_change(cx, 0.0 * cx) == math.inf


def test_direct_factors_are_reused_only_for_the_same_matrix():
    mat = StencilMatrix(6, 6)
    rng = np.random.default_rng(4)
    a = mat.fill(dominant_rows(mat, rng, margin=1.2)).copy()
    b = rng.normal(size=mat.n)
    ps = PressureSolver("direct", 0.0, 1, 0.0)
    x = ps.solve(a, b)
    ps.solve(a, b, same_matrix=True)
    assert ps.n_builds == 1
    y = ps.solve(2.0 * a, b)
    assert ps.n_builds == 2
    assert np.allclose(y, 0.5 * x)


def cavity(n, **opts):
    grid = Grid(n, n, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    s = GasSolver(grid, Fluid(1.0, 0.01), bcs,
                  SolverOptions(max_iter=3000, tol=1e-9, **opts))
    info = s.step(math.inf)
    assert info.converged
    return s


@pytest.mark.parametrize("psolver", ["direct", "amg"])
def test_kept_pressure_matrix_converges_to_the_textbook_solution(psolver):
    """The converged SIMPLE solution does not depend on how long the pressure matrix is
    kept: refreshed at every iteration (tol 0, LU) or kept while it moves < 50 %."""
    exact = cavity(10, pressure_refresh_tol=0.0, pressure_solver="direct")
    kept = cavity(10, pressure_refresh_tol=0.5, pressure_solver=psolver)
    assert kept.n_pressure_refresh < exact.n_pressure_refresh
    scale = np.abs(exact.u).max()
    assert np.allclose(kept.u, exact.u, atol=1e-7 * scale)
    assert np.allclose(kept.v, exact.v, atol=1e-7 * scale)


def test_momentum_solvers_agree():
    gs = cavity(10)
    for method in ("bicgstab", "direct"):
        other = cavity(10, momentum_solver=method)
        assert np.allclose(other.u, gs.u, atol=1e-7)


@pytest.mark.parametrize("key, value", [("momentum_solver", "jacobi"),
                                        ("momentum_max_sweeps", 0),
                                        ("pressure_refresh_every", 0),
                                        ("pressure_refresh_tol", -1.0)])
def test_bad_options_are_refused(key, value):
    with pytest.raises(ValueError, match=key):
        SolverOptions(**{key: value})
