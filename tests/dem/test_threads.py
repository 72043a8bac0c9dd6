"""The force kernel sums every force in an order fixed by the neighbour list, not by the
thread count (cfddem.dem.kernels): one and two threads give bitwise identical runs, and the
serial twins the bits of the parallel kernels."""

import numba
import numpy as np
import pytest

from cfddem.dem import (
    ContactModel,
    DEMSystem,
    NearContact,
    ParticleState,
    SolidMaterial,
    Walls,
)


def falling_lattice(threads, near=None):
    """2,197 spheres (above DEMSystem.PARALLEL_MIN_PARTICLES) collapsing in a box (``near``:
    a NearContact, whose list is striped together with the contact list)."""
    n, a, r = 13, 1.1e-3, 5e-4
    k, j, i = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    x = (np.column_stack([i.ravel(), j.ravel(), k.ravel()]) + 0.5) * a
    rng = np.random.default_rng(7)
    v = np.column_stack([rng.uniform(-0.1, 0.1, (x.shape[0], 2)), np.zeros(x.shape[0])])
    st = ParticleState.spheres(x, r, 2500.0, v=v)
    lo, hi = np.zeros(3), np.array([n * a, n * a, n * a + 0.01])
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3,
                         near_contact=near)
    return DEMSystem(st, model, Walls.box(lo, hi), lo, hi, dt=3e-6, v_char=0.1,
                     skin=2e-4, threads=threads)


NEAR = NearContact(law="k1", mu=1.8e-5, h_min=2.5e-5, record=True, bond_gap=5e-5,
                   far_steps=5)


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
@pytest.mark.parametrize("near", [None, NEAR], ids=["dry", "near_record_far"])
def test_one_and_two_threads_give_bitwise_identical_runs(near):
    runs = []
    for threads in (1, 2):
        dem = falling_lattice(threads, near)
        assert dem.state.n >= DEMSystem.PARALLEL_MIN_PARTICLES
        dem.advance(600)
        order = np.argsort(dem.state.pid)
        runs.append((dem.state.x[order], dem.state.v[order], dem.state.w[order],
                     dem.nlist.builds, len(dem.stripe_start) - 1))
    (x1, v1, w1, b1, s1), (x2, v2, w2, b2, s2) = runs
    assert b1 == b2 > 1 and s1 == s2 >= 4  # rebuilt, and several stripes to share out
    assert np.array_equal(x1, x2) and np.array_equal(v1, v2) and np.array_equal(w1, w2)
    free_fall = 0.5 * 9.81 * 600 * 3e-6  # half the speed gained in free fall over the run
    assert np.max(np.abs(v1[:, 2])) > free_fall  # the lattice has been falling


def test_serial_twins_give_the_bits_of_the_parallel_kernels(monkeypatch):
    """Small systems on one thread run the serial twins (cfddem.dem.kernels._serial): forced
    onto the twins and onto the parallel kernels at one thread, a run gives the same bits."""
    from cfddem.dem import kernels, system

    runs = []
    monkeypatch.setattr(system.DEMSystem, "SERIAL_BELOW", 10 ** 9)
    for parallel in (False, True):
        if parallel:
            for name in ("pair_forces", "walls_kick_drift", "run_steps"):
                monkeypatch.setattr(system, name + "_serial", getattr(kernels, name))
        dem = falling_lattice(1)
        dem.advance(300)
        order = np.argsort(dem.state.pid)
        runs.append((dem.state.x[order], dem.state.v[order], dem.state.w[order],
                     dem.nlist.builds))
    (x1, v1, w1, b1), (x2, v2, w2, b2) = runs
    assert b1 == b2 > 1
    assert np.array_equal(x1, x2) and np.array_equal(v1, v2) and np.array_equal(w1, w2)
