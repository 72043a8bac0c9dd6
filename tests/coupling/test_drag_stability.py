"""Explicit drag coupling diverges at a CFD step where the semi-implicit one is stable (fine FCC
bed on the real gas solver; validation/coupled/drag_stability.py draws the chart)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

_path = Path(__file__).parents[2] / "validation" / "coupled" / "drag_stability.py"
_spec = importlib.util.spec_from_file_location("drag_stability", _path)
drag_stability = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(drag_stability)


def test_explicit_unstable_where_semi_implicit_is_stable():
    dt = 1e-5  # a = dt beta / (eps rho) ~ 13 for FCC 50 um at eps 0.45 (critical a = 2)
    semi = drag_stability.relaxation_run(dt, True, steps=8)
    expl = drag_stability.relaxation_run(dt, False, steps=8)
    assert semi["a"] > 10
    err_s, err_e = np.abs(semi["u"] - 0.1), np.abs(expl["u"] - 0.1)
    assert err_s[1] / err_s[0] == pytest.approx(1 / (1 + semi["a"]), rel=1e-2)
    assert err_e[1] / err_e[0] == pytest.approx(semi["a"] - 1, rel=1e-2)
    assert err_s[-1] < 1e-6 and not semi["diverged"]
    assert expl["diverged"] or err_e[-1] > 1e6 * err_e[0]


def test_both_schemes_converge_below_the_explicit_limit():
    dt = 5e-7  # a ~ 0.67
    for implicit in (True, False):
        run = drag_stability.relaxation_run(dt, implicit, steps=6)
        err = np.abs(run["u"] - 0.1)
        factor = 1 / (1 + run["a"]) if implicit else 1 - run["a"]
        assert err[1] / err[0] == pytest.approx(factor, rel=1e-2)
        assert err[-1] < err[0] * 0.1
