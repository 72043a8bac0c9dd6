"""Kernels against their pure-Python versions, the TVD bound, errors and helpers."""

import math

import numpy as np
import pytest

from cfddem.cfd import (
    Boundaries,
    DivergenceError,
    Fluid,
    GasSolver,
    Grid,
    NoSlipWall,
    Periodic,
    PressureOutlet,
    SolverOptions,
    VelocityInlet,
)
from cfddem.cfd.blocks import (
    Frame,
    MomentumBC,
    MomentumRows,
    MomentumTables,
    SchemeChoice,
    StepTerms,
)
from cfddem.cfd.momentum import (
    N_STATIC,
    VANLEER,
    assemble_momentum,
    momentum_rows,
    momentum_static,
    van_leer_excess,
)


def kernel_args(rng, per_a=False):
    na, nb = 5, 4
    bc = np.array([4, 4, 0, 0]) if per_a else np.array([2, 3, 0, 1])
    q = rng.normal(size=(na + 1, nb))
    if per_a:
        q[-1] = q[0]
    return (q, rng.normal(size=(na, nb + 1)), rng.normal(size=(na + 1, nb)),
            rng.uniform(0.4, 1.0, (na, nb)), rng.uniform(0.4, 1.0, (na, nb)),
            rng.normal(size=(na, nb)), bc, rng.normal(size=nb), rng.normal(size=nb),
            rng.normal(size=na + 1), rng.normal(size=na + 1), 0.3, -0.2, 0.1, 0.2, 0.05,
            1.2, 1.8e-2, 10.0, 0.7, -9.81, rng.uniform(0, 5, (na + 1, nb)),
            rng.normal(size=(na + 1, nb)), VANLEER, True)


def _gas_steps(periodic_a, n_steps=2):
    """Two transient steps of a tiny two-phase gas solve (random void fraction, drag and
    source, van Leer): velocities, pressure and the reported iteration counts."""
    rng = np.random.default_rng(3)
    grid = Grid(6, 5, 0.06, 0.05)
    side = (Periodic(), Periodic()) if periodic_a else (NoSlipWall(), NoSlipWall(velocity=0.1))
    s = GasSolver(grid, Fluid(1.2, 1.8e-2), Boundaries(*side, VelocityInlet(0.3),
                                                      PressureOutlet(0.0)))
    eps = rng.uniform(0.4, 1.0, (6, 5))
    for _ in range(n_steps):
        s.step(1e-3, eps_new=eps, eps_old=eps, beta_u=rng.uniform(0, 5, (7, 5)),
               beta_v=rng.uniform(0, 5, (6, 6)), src_u=rng.normal(size=(7, 5)),
               src_v=rng.normal(size=(6, 6)))
    return {"u": s.u.copy(), "v": s.v.copy(), "p": s.p.copy()}


@pytest.mark.parametrize("periodic_a", [False, True])
def test_gas_step_compiled_equals_uncompiled(periodic_a):
    """The whole gas step (assembly, boundary rows, pressure correction) with every numba
    kernel interpreted (NUMBA_DISABLE_JIT=1 in a subprocess) against the compiled run.
    Measured: bitwise identical (no fastmath; the linear solvers are the same Python/scipy code
    in both runs), so equality is required."""
    from tests.nojit import run_uncompiled

    ref = run_uncompiled(_gas_steps, periodic_a)
    got = _gas_steps(periodic_a)
    for name, a in got.items():
        assert np.any(a != 0.0), name
        assert np.array_equal(a, ref[name]), name


BC_SETS = {"inlet-outlet a, wall-slip b": [2, 3, 0, 1], "periodic a": [4, 4, 0, 0],
           "outlets a, inlet-outlet b": [3, 3, 2, 3], "wall-slip a, periodic b": [0, 1, 4, 4]}


@pytest.mark.parametrize("bcs", list(BC_SETS))
@pytest.mark.parametrize("scheme", [0, VANLEER])
@pytest.mark.parametrize("simplec", [False, True])
def test_split_assembly_equals_the_one_pass_kernel(bcs, scheme, simplec):
    """momentum_static (per step) + momentum_rows (per iteration) give the rows of the
    one-pass reference kernel assemble_momentum, for every boundary kind."""
    args = list(kernel_args(np.random.default_rng(7), per_a=bcs == "periodic a"))
    args[6] = np.array(BC_SETS[bcs])
    args[-2], args[-1] = scheme, simplec
    (q, w, q_old, eps, eps_old, p, bc, qn_lo, qn_hi, qt_lo, qt_hi, p_lo, p_hi, da, db, depth,
     rho, mu, inv_dt, alpha, g_a, beta, src) = args[:23]
    step = StepTerms(eps, eps_old, q_old, inv_dt, g_a, beta, src)
    frame = Frame(da, db, depth, rho, mu)
    bcs_ = MomentumBC(bc, qn_lo, qn_hi, qt_lo, qt_hi, p_lo, p_hi)
    choice = SchemeChoice(alpha, scheme, simplec)
    n = q.size
    ref = MomentumRows(np.zeros((n, 5)), np.zeros(n), np.zeros(n), np.zeros(n))
    assemble_momentum(q, w, p, step, frame, bcs_, choice, ref)
    na1, nb = q.shape
    tables = MomentumTables(np.zeros(n, np.int64), np.zeros(n, np.int64),
                            np.zeros((n, N_STATIC)), np.zeros((na1, nb)),
                            np.zeros((na1 - 1, nb + 1)), np.zeros((na1, nb)),
                            np.zeros((na1, nb + 1)))
    momentum_static(step, frame, bcs_, tables)
    out = MomentumRows(*(np.zeros_like(a) for a in ref))
    momentum_rows(q, w, p, bcs_, choice, tables, out)
    for a, b in zip(ref, out):
        assert np.allclose(a, b, rtol=1e-12, atol=1e-14 * np.abs(a).max())


def test_van_leer_face_value_is_bounded_and_second_order():
    rng = np.random.default_rng(0)
    for _ in range(1000):
        qu, qc, qd, qn = rng.normal(size=4)
        face = qc + van_leer_excess(1.0, qu, qc, qd, qn, True, True)
        assert min(qc, qd) - 1e-12 <= face <= max(qc, qd) + 1e-12
    # smooth linear data: the limiter gives the exact midpoint (psi(1) = 1)
    assert van_leer_excess(1.0, 1.0, 2.0, 3.0, 4.0, True, True) == pytest.approx(0.5)
    assert van_leer_excess(-1.0, 1.0, 2.0, 3.0, 4.0, True, True) == pytest.approx(-0.5)
    assert van_leer_excess(1.0, 1.0, 2.0, 3.0, 4.0, False, True) == 0.0


def test_divergence_names_equation_location_and_settings():
    grid = Grid(16, 16, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    s = GasSolver(grid, Fluid(1.0, 0.01), bcs,
                  SolverOptions(algorithm="simple", alpha_u=1.0, alpha_p=1.0))
    with pytest.raises(DivergenceError) as err:
        s.step(math.inf)
    msg = str(err.value)
    assert "diverged" in msg and "(i, j) = (" in msg
    assert any(eq in msg for eq in ("u-momentum", "v-momentum", "continuity"))
    assert "alpha_u" in msg and "alpha_p" in msg and "dt" in msg


def test_non_finite_input_is_refused():
    grid = Grid(4, 4, 1.0, 1.0)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), NoSlipWall(), NoSlipWall(velocity=1.0))
    s = GasSolver(grid, Fluid(), bcs)
    beta = np.zeros((5, 4))
    beta[2, 1] = np.nan
    with pytest.raises(ValueError, match="beta_u"):
        s.step(1e-3, beta_u=beta)


def test_periodic_pair_and_ramp_and_helpers():
    with pytest.raises(ValueError, match="Periodic"):
        Boundaries(Periodic(), NoSlipWall(), NoSlipWall(), NoSlipWall())
    inlet = VelocityInlet(2.0, ramp_time=0.1)
    assert inlet.speed(0.05, np.zeros(3)) == pytest.approx(1.0)
    grid = Grid(6, 8, 0.06, 0.08)
    bcs = Boundaries(NoSlipWall(), NoSlipWall(), inlet, PressureOutlet(0.0))
    s = GasSolver(grid, Fluid(), bcs)
    s.step(0.05)
    assert np.allclose(s.v[:, 0], 1.0)
    # continuity: every row of y faces carries the inlet's 1 m/s x lx; the cell-centre
    # velocity then averages to 1 m/s on every row (faces: mean of two rows of the same flux)
    assert np.allclose(s.v.sum(axis=0) * grid.dx, 1.0 * grid.lx, rtol=1e-8)
    uc, vc = s.cell_velocity()
    assert uc.shape == vc.shape == (6, 8)
    assert np.allclose(vc.mean(axis=0), 1.0, rtol=1e-8)
    assert np.allclose(uc, 0.5 * (s.u[:-1] + s.u[1:]), rtol=1e-15, atol=0)
    # the docstring's differences: central inside, half a cell to the outlet pressure 0
    gx, gy = s.pressure_gradient()
    assert gx.shape == (7, 8) and gy.shape == (6, 9)
    assert np.allclose(gx[1:-1], np.diff(s.p, axis=0) / grid.dx, rtol=1e-12, atol=0)
    assert np.allclose(gy[:, 1:-1], np.diff(s.p, axis=1) / grid.dy, rtol=1e-12, atol=0)
    assert np.allclose(gy[:, -1], (0.0 - s.p[:, -1]) / (0.5 * grid.dy), rtol=1e-12, atol=0)
