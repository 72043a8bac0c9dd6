"""The largest-overlap monitor against a brute-force numpy computation over every particle pair
and wall (not only the neighbour list's pairs)."""

import warnings

import numpy as np
import pytest

from cfddem.bed.monitors import overlap_max_over_r
from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls

LO, HI = np.zeros(3), np.array([0.01, 0.01, 0.01])


def brute_force(x, r, walls):
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    ov = (r[:, None] + r[None, :] - d) / np.minimum(r[:, None], r[None, :])
    np.fill_diagonal(ov, -np.inf)
    ov_w = (r[:, None] - walls.signed_distance(x)) / r[:, None]
    return max(float(ov.max()), float(ov_w.max()), 0.0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_largest_overlap_equals_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 300
    r = rng.uniform(2e-4, 5e-4, n)
    x = rng.uniform(4e-4, 9.6e-3, (n, 3))  # random: many overlaps, some with walls
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dem = DEMSystem(ParticleState.spheres(x, r, 2500.0), model, Walls.box(LO, HI), LO, HI,
                        max_overlap=10.0, sort_every=0)
    expected = brute_force(dem.state.x, dem.state.radius, dem.walls)
    assert expected > 0.1  # the test sees real overlaps
    # (r_i + r_j - d) / r: ~8 roundings, cancellation (r_i + r_j) / overlap <= 50 at the
    # asserted overlap > 0.1 r: <= 4.4e-14; 10x
    assert overlap_max_over_r(dem) == pytest.approx(expected, rel=1e-12, abs=0)


def test_no_overlap_is_zero():
    x = np.array([[0.002, 0.005, 0.005], [0.008, 0.005, 0.005]])
    model = ContactModel([SolidMaterial(1e7, 0.3)], restitution=0.9, friction=0.3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dem = DEMSystem(ParticleState.spheres(x, 5e-4, 2500.0), model, Walls.box(LO, HI), LO,
                        HI)
    assert overlap_max_over_r(dem) == 0.0
