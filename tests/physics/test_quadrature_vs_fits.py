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


def _ratio_p_zero_at_r(h):
    """F_num / F_ana of identical spheres written out here: Reynolds' equation with the exact
    gap H(r) = h + 2 (R - sqrt(R^2 - r^2)) (eq. 8) gives dp/dr = -6 mu V r / H^3; with p(R) = 0,
    by parts F = int_0^R 2 pi r p dr = 6 pi mu V int_0^R r^3 / H^3 dr. Over eq. (11),
    F_ana = 3/2 pi mu V R^2 (1/h - 1/(h + R)) (mu = V = 1)."""
    from scipy.integrate import quad

    def f(r):
        gap = h + 2 * r * r / (R + np.sqrt(R * R - r * r))  # = eq. (8), without cancellation
        return r ** 3 / gap ** 3

    num = 6 * np.pi * quad(f, 0, R, epsabs=0, epsrel=1e-12, limit=200)[0]
    return num / (1.5 * np.pi * R ** 2 * (1 / h - 1 / (h + R)))


def test_k1_reproduced_by_paper_centre_condition_only():
    xs = np.geomspace(0.01, 1.0, 9)
    centre = np.array([numerical_ratio(x * R, R, R, 0.0, "paper_centre") for x in xs])
    k1 = np.array([nc.k1_factor(x) for x in xs])
    assert np.max(np.abs(centre / k1 - 1)) < 0.016  # paper: fit error < 1.5 %
    zero = np.array([numerical_ratio(x * R, R, R, 0.0, "zero_at_cut") for x in xs])
    assert zero[-1] == pytest.approx(_ratio_p_zero_at_r(R), rel=1e-6) and np.all(zero < 1)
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
