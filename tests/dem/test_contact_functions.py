"""Dry contact point functions (cfddem.physics.contact) against their formulas."""

import math

import numpy as np
import pytest

from cfddem.physics import contact as c


def test_beta_mapping_limits():
    assert c.beta_from_restitution(1.0) == 0.0
    e = 0.5
    b = c.beta_from_restitution(e)
    assert b == pytest.approx(math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2))
    with pytest.raises(ValueError):
        c.pair_params(1e7, 0.3, 1e7, 0.3, 0.0, 0.3)


def test_effective_moduli_liggghts_definitions():
    y, g = c.effective_moduli(1e7, 0.3, 2e7, 0.25)
    assert y == pytest.approx(1.0 / ((1 - 0.09) / 1e7 + (1 - 0.0625) / 2e7))
    assert g == pytest.approx(1.0 / (2 * 1.7 * 1.3 / 1e7 + 2 * 1.75 * 1.25 / 2e7))


@pytest.mark.parametrize("normal", list(c.NORMAL_IDS.values()))
def test_normal_coeffs_match_formulas(normal):
    row = c.pair_params(1e7, 0.3, 1e7, 0.3, 0.8, 0.3, kn_linear=1e3)
    args = (normal, row[c.P_YEFF], row[c.P_GEFF], row[c.P_BETA], row[c.P_KN_LIN],
            row[c.P_KT_RATIO], row[c.P_DAMP_LIN], row[c.P_DAMP_T], 2e-6, 2.5e-4, 6.5e-7)
    k_n, g_n, k_t, g_t = c.normal_coeffs(*args)
    assert g_n > 0 and g_t >= 0 and k_t > 0
    if normal == c.NORMAL_IDS["hertz"]:
        y = row[c.P_YEFF]
        assert k_n * 2e-6 == pytest.approx(4 / 3 * y * math.sqrt(2.5e-4) * 2e-6 ** 1.5)
        s_n = 2 * y * math.sqrt(2.5e-4 * 2e-6)
        assert g_n == pytest.approx(2 * math.sqrt(5 / 6) * row[c.P_BETA] * math.sqrt(s_n * 6.5e-7))
        s_t = 8 * row[c.P_GEFF] * math.sqrt(2.5e-4 * 2e-6)
        assert k_t == pytest.approx(s_t)
        assert g_t == pytest.approx(2 * math.sqrt(5 / 6) * row[c.P_BETA] * math.sqrt(s_t * 6.5e-7))
    else:  # linear spring-dashpot: gamma_n = 2 sqrt(m* k_n) (-ln e) / sqrt(pi^2 + ln^2 e)
        assert k_n == 1e3
        ln_e = math.log(0.8)
        # ~20 roundings and a log (libm: <= 1 ulp) over both forms: <= 2.3e-15; 10x
        assert g_n == pytest.approx(2 * math.sqrt(6.5e-7 * 1e3) * -ln_e
                                    / math.sqrt(math.pi ** 2 + ln_e ** 2), rel=1e-13, abs=0)
        # 2/7 x k_n both ways: 4 roundings <= 4.4e-16; 10x
        assert k_t == pytest.approx(2 / 7 * 1e3, rel=1e-14, abs=0) and g_t == 0.0


def test_coulomb_limit_against_trial_force_and_reset_spring():
    """Written out here: the trial force f* = -k_t s - g_t v_t is returned when
    |f*| <= mu |f_n|; otherwise f = mu |f_n| f*/|f*| (same direction, on the cone) and the
    spring is reset so that -k_t s' - g_t v_t = f."""
    rng = np.random.default_rng(1)
    k_t, g_t, mu = 1e3, 1e-3, 0.3
    n_capped = 0
    for _ in range(200):
        s = rng.normal(size=3) * 1e-6  # |f*| ~ 1e-3 N against mu |f_n| in 0..3e-3 N
        vt = rng.normal(size=3) * 1e-2
        f_n = rng.uniform(-1e-3, 1e-2)
        got = np.array(c.coulomb_tangential(1, mu, k_t, g_t, f_n, *s, *vt))
        f, s_new = got[:3], got[3:]
        trial = -k_t * s - g_t * vt
        f_max = mu * abs(f_n)
        if np.linalg.norm(trial) <= f_max:
            assert np.allclose(f, trial, rtol=1e-14, atol=0) and np.array_equal(s_new, s)
        else:
            n_capped += 1
            # two 3-vector norms, a quotient, products: ~16 roundings <= 1.8e-15; 10x
            assert np.linalg.norm(f) == pytest.approx(f_max, rel=1e-13, abs=0)
            assert np.allclose(f, trial * f_max / np.linalg.norm(trial), rtol=1e-13, atol=0)
            assert np.allclose(-k_t * s_new - g_t * vt, f, rtol=1e-9, atol=1e-12 * f_max)
    assert 20 < n_capped < 180  # both branches exercised
    assert c.coulomb_tangential(0, 0.3, 1e3, 1e-3, 1.0, *s, *vt) == (0.0,) * 6


def test_rolling_torque_opposes_relative_spin():
    m = np.array(c.rolling_torque(1, 0.1, 2.0, 1e-3, 3.0, -4.0, 0.0))
    assert np.linalg.norm(m) == pytest.approx(0.1 * 2.0 * 1e-3)
    assert np.dot(m, [3.0, -4.0, 0.0]) < 0
    assert c.rolling_torque(0, 0.1, 2.0, 1e-3, 3.0, -4.0, 0.0) == (0.0, 0.0, 0.0)


def test_hertz_contact_time_against_ode():
    """t_c of an undamped Hertz collision by solve_ivp equals the 2.868 closed form. Measured
    2.3e-5: the closed form's constant 2.8682 is the exact 2.868266 (sqrt(pi) Gamma(7/5) /
    Gamma(9/10) x 2 (15/16)^(2/5)) cut to 5 digits; the ODE's own error is below 1e-9."""
    from scipy.integrate import solve_ivp

    y, r, m, v0 = 5e6, 2.5e-4, 6.5e-7, 0.3

    def rhs(t, z):
        return [z[1], -4 / 3 * y * math.sqrt(r) * max(z[0], 0.0) ** 1.5 / m]

    def out(t, z):
        return z[0]
    out.terminal, out.direction = True, -1
    sol = solve_ivp(rhs, [0, 1], [0.0, v0], events=out, rtol=1e-11, atol=1e-16,
                    first_step=1e-9)
    assert sol.t_events[0][0] == pytest.approx(c.hertz_contact_time(y, r, m, v0), rel=3e-5)
