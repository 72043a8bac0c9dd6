"""The paper's K1/K2 fits against our quadrature of eqs. (4)/(12) with the exact gap (eq. 8).

Finding (reported, not forced): with the pressure vanishing at r = R (the notes' boundary
condition) the ratio F_num/F_ana is below 1 (0.39 at h = R, tending to 1 as h -> 0), far from
K1 and K2. The fits are reproduced (within their stated 1.5 % and about 1 %) only when the
central pressure is taken from the paraboloid solution (eq. 5) and eq. (4)/(12) integrated
outwards with the exact gap ('paper_centre'), which leaves a non-zero pressure at r = R.
"""

import numpy as np
import pytest

from cfddem.physics import near_contact as nc
from cfddem.physics.lubrication_quadrature import numerical_ratio

R = 25e-6
L0 = 7.15e-8


def test_k1_reproduced_by_paper_centre_condition_only():
    xs = np.geomspace(0.01, 1.0, 9)
    centre = np.array([numerical_ratio(x * R, R, R, 0.0, "paper_centre") for x in xs])
    k1 = np.array([nc.k1_factor(x) for x in xs])
    assert np.max(np.abs(centre / k1 - 1)) < 0.016  # paper: fit error < 1.5 %
    zero = np.array([numerical_ratio(x * R, R, R, 0.0, "zero_at_cut") for x in xs])
    assert zero[-1] == pytest.approx(0.3896, abs=1e-3) and np.all(zero < 1)
    assert np.all(np.diff(zero) < 0)


def test_k2_reproduced_by_paper_centre_condition_only():
    xs = np.geomspace(1e-5, 0.01, 7)
    centre = np.array([numerical_ratio(x * R, R, R, L0, "paper_centre") for x in xs])
    k2 = np.array([nc.k2_factor(x) for x in xs])
    assert np.max(np.abs(centre / k2 - 1)) < 0.01  # paper: fit error < 1 %
    zero = np.array([numerical_ratio(x * R, R, R, L0, "zero_at_cut") for x in xs])
    assert np.all((zero > 0.9) & (zero < 1))


def test_zero_at_cut_ratio_tends_to_one_as_gap_closes():
    assert numerical_ratio(1e-5 * R, R, R, 0.0) == pytest.approx(1.0, abs=1e-3)
