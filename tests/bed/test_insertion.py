"""The insertion lattice keeps every gap (particle-particle and particle-wall) above the
roughness-set minimum gap, so that a fine-powder bed does not start in contact."""

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from cfddem.bed.initial import insertion_lattice
from cfddem.bed.schema import SCHEMA
from cfddem.config.keys import resolve


@pytest.mark.parametrize("fill", [0.2, 0.35, 0.5])
@pytest.mark.parametrize("planar", [False, True])
def test_every_gap_exceeds_h_min(fill, planar):
    cfg = resolve({"case": {"scene": "bed"}, "bed": {"insert_fill": fill}}, SCHEMA)
    d, gap = 60e-6, 3e-6  # FCC 60 um, h_min = 0.1 R
    width, depth, height = 3e-3, (d if planar else 1.8e-4), 2e-2
    x = insertion_lattice(2000, width, depth, height, d, planar, gap,
                          fill=cfg["bed"]["insert_fill"], seed=cfg["particles"]["seed"])
    assert np.min(pdist(x)) - d > gap
    walls = [x[:, 0], width - x[:, 0], x[:, 2]]
    if not planar:
        walls += [x[:, 1], depth - x[:, 1]]
    assert min(float(np.min(w)) for w in walls) - 0.5 * d > gap
