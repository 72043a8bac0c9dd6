"""The near-wall masks (cfddem.dem.kernels.near_walls) against the geometry they stand for: the
step visits only the walls whose bit is set, so at every force evaluation between two
neighbour-list builds each particle within reach of a wall (its gap below the wall reach, 0
dry, max(h0, h_min) with the near-contact sub-model on walls) must have that wall's bit set.
Checked step by step in a box of fast particles, computed with numpy from the positions."""

import warnings

import numpy as np
import pytest

from cfddem.dem import ContactModel, DEMSystem, NearContact, ParticleState, SolidMaterial, Walls

R, RHO = 5e-4, 2500.0
LO, HI = np.zeros(3), np.array([0.006, 0.006, 0.006])


def gas_box(near: bool) -> DEMSystem:
    rng = np.random.default_rng(7)
    g = (np.arange(5) + 0.5) * 1.2e-3
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    v = rng.normal(0.0, 0.3, x.shape)  # fast enough to cross the skin between builds
    nc = NearContact(law="k1", mu=1.8e-5, h_min=0.05 * R, l0=0.0, h0_over_r=0.5,
                     walls=True) if near else None
    model = ContactModel([SolidMaterial(1e8, 0.3)], restitution=0.9, friction=0.3,
                         near_contact=nc)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return DEMSystem(ParticleState.spheres(x, R, RHO, v=v), model, Walls.box(LO, HI), LO,
                         HI, gravity=(0.0, 0.0, 0.0), dt=2e-6, threads=1)


@pytest.mark.parametrize("near", [False, True])
def test_every_particle_in_reach_of_a_wall_has_its_bit(near):
    dem = gas_box(near)
    reach = max(0.5 * R, 0.05 * R) if near else 0.0
    bits = 1 << np.arange(dem.walls.count)
    builds0, touching, missed = dem.nlist.builds, 0, 0
    for _ in range(3000):
        dem.advance(1)
        st = dem.state
        in_reach = dem.walls.signed_distance(st.x) - st.radius[:, None] < reach
        has_bit = (dem.wall_near[:, None] & bits) != 0
        touching += int(in_reach.sum())
        missed += int((in_reach & ~has_bit).sum())
    assert dem.nlist.builds - builds0 >= 20  # the masks were rebuilt many times
    assert touching >= 1000  # and walls were reached often
    assert missed == 0


def test_more_walls_than_mask_bits_is_refused():
    n = np.tile([[0.0, 0.0, 1.0]], (64, 1))
    walls = Walls(n, np.zeros(64))
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
    with pytest.raises(ValueError, match="at most 63"):
        DEMSystem(ParticleState.spheres([[0.003, 0.003, 0.003]], R, RHO), model, walls, LO, HI)
