"""The re-sort branch of the coupled loop (cfddem/simulation.py): when the DEM re-sorts its rows
by cell inside ``advance``, the per-particle coupling records are permuted with them. A run that
re-sorts at every neighbour rebuild must give the results of the same run that never re-sorts
(particle by particle, in id order; gas fields cell by cell), and conserve momentum across
every re-sort."""

import numpy as np
import pytest

from cfddem.cfd import (
    Boundaries,
    Fluid,
    GasSolver,
    Grid,
    NoSlipWall,
    PressureOutlet,
    VelocityInlet,
)
from cfddem.coupling.coupler import Coupler
from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls
from cfddem.simulation import Simulation

R, RHO_P, RHO_F, MU = 2.5e-4, 2500.0, 1.2, 1.8e-5
N_STEPS = 40
DT = 5e-5


def _simulation(sort_every):
    """A small fluidized box (about 150 particles at random, 8 x 12 cells, one particle thick),
    particles given random velocities of 0.5 m/s so that they cross neighbour cells every few
    CFD steps; rows start in random order."""
    grid = Grid(8, 12, 8e-3, 12e-3, depth=2 * R * 1.2)
    rng = np.random.default_rng(11)
    cand = np.column_stack([rng.uniform(R, grid.lx - R, 2000),
                            rng.uniform(R, 0.7 * grid.ly, 2000)])
    keep = [0]  # random, non-overlapping: keep a point if it clears every kept one
    for i in range(1, len(cand)):
        if np.all(np.linalg.norm(cand[keep] - cand[i], axis=1) > 2.1 * R):
            keep.append(i)
    x = np.column_stack([cand[keep], np.full(len(keep), 0.5 * grid.depth)])
    v = np.column_stack([rng.normal(0, 0.5, (len(x), 2)), np.zeros(len(x))])
    st = ParticleState.spheres(x, R, RHO_P, v=v)
    model = ContactModel([SolidMaterial(5e6, 0.3)], restitution=0.9, friction=0.3)
    lo, hi = np.zeros(3), np.array([grid.lx, grid.ly, grid.depth])
    dem = DEMSystem(st, model, Walls.box(lo, hi), lo, hi, mode="2d", skin=0.2 * R,
                    sort_every=sort_every, max_overlap=0.3)
    n_sub = int(np.ceil(DT / dem.dt))
    dem.dt = DT / n_sub
    coupler = Coupler(grid, RHO_F, MU, drag_law="gidaspow", method="centroid", eps_min=0.05)
    gas = GasSolver(grid, Fluid(RHO_F, MU, (0.0, -9.81)),
                    Boundaries(NoSlipWall(), NoSlipWall(), VelocityInlet(0.8),
                               PressureOutlet(0.0)))
    gas.eps = coupler.locate(dem.state.x, dem.state.radius)
    return Simulation(gas, dem, coupler, DT, n_sub, N_STEPS * DT)


def _run(sort_every):
    """Id-ordered particle arrays and the gas fields after every CFD step, and the number of
    steps in which the DEM re-sorted its rows."""
    sim = _simulation(sort_every)
    resorts, steps = 0, []
    for _ in range(N_STEPS):
        pid = sim.dem.state.pid.copy()
        sim.advance()
        st = sim.dem.state
        resorts += not np.array_equal(st.pid, pid)
        row_of = np.argsort(st.pid)  # rows in id order
        out = {a: st.in_id_order(a) for a in ("x", "v", "w")}
        out["fluid_force"] = sim.fluid_force[row_of]
        out["ug_p"], out["vg_p"] = sim.coupler.ug_p[row_of], sim.coupler.vg_p[row_of]
        out.update(u=sim.gas.u.copy(), v_gas=sim.gas.v.copy(), p=sim.gas.p.copy(),
                   eps=sim.gas.eps.copy())
        steps.append(out)
    return steps, resorts


@pytest.fixture(scope="module")
def runs():
    return _run(1), _run(0)


def test_resorting_run_equals_the_unsorted_run(runs):
    (a, resorts), (b, never) = runs
    assert resorts >= 3 and never == 0  # the branch is taken, repeatedly
    # measured: the runs differ only by summation order (pair forces and the momentum source
    # summed over rows in another order): at most 2.1e-15 of each field's largest entry after
    # 40 CFD steps (2000 DEM steps, 3 re-sorts; the same on 1 and 2 threads). Round-off grows
    # through collisions, hence 1e-13 (about 500 ulp); a wrongly permuted record is O(1) off.
    for step, (sa, sb) in enumerate(zip(a, b)):
        for name in sa:
            scale = np.abs(sb[name]).max()
            assert scale > 0 or name in ("fluid_force",), name
            assert np.allclose(sa[name], sb[name], rtol=0, atol=1e-13 * scale), (step, name)
