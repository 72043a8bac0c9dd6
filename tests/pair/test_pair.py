"""Isolated-pair reference integrator, the pair scene and the ``cfddem pair`` command."""

import json
from pathlib import Path

import pytest

from cfddem.cli import main as cli
from cfddem.pair.integrator import collide_time_domain, pair_path
from cfddem.physics.constants import Z0
from cfddem.physics.materials import fluid, material
from cfddem.physics.pair_geometry import PairGeometry
from cfddem.physics.pair_theory import PairModel, collide

AIR = fluid("air_300K")
R = 25e-6

CASES = [  # (material, law, l0, hamaker, h_min, v0 values)
    ("fcc", "k1", 0.0, 0.0, 0.1 * R, (0.002, 0.0049, 0.02, 0.05)),
    ("fcc", "numerical", 0.0, 0.0, 0.1 * R, (0.0049, 0.02)),
    ("gb", "slip_k2", AIR.l0, 0.0, R / 1000, (0.005, 0.02, 0.05)),
    ("gb", "slip_k15", AIR.l0, 1e-19, Z0, (0.004, 0.02, 0.05)),
]


@pytest.mark.parametrize("mat,law,l0,hamaker,h_min,v0s", CASES)
def test_exact_e_agrees_with_time_domain_ode(mat, law, l0, hamaker, h_min, v0s):
    rho = material(mat).rho_p
    model = PairModel(PairGeometry(R, R, rho, rho), AIR.mu, l0, law, hamaker)
    for v0 in v0s:
        exact = collide(model, v0, R, h_min)
        ode = collide_time_domain(model, v0, R, h_min, rtol=1e-10)
        assert exact.stage == ode.stage
        assert exact.e == pytest.approx(ode.e, abs=1e-4)
        assert exact.v_contact == pytest.approx(ode.v_contact, rel=1e-6, abs=1e-12)


def test_path_is_consistent_with_outcome():
    rho = material("fcc").rho_p
    model = PairModel(PairGeometry(R, R, rho, rho), AIR.mu, 0.0, "k1")
    res, stages = pair_path(model, 0.02, R, 0.1 * R, n=50)
    assert stages[0]["v"][0] == 0.02 and stages[0]["v"][-1] == pytest.approx(res.v_contact)
    assert stages[1]["v"][-1] == pytest.approx(res.v_escape, rel=1e-10)
    assert all(a >= b for a, b in zip(stages[0]["v"], stages[0]["v"][1:]))


def test_case_runs_and_checks(tmp_path, capsys):
    case = str(Path(__file__).parents[2] / "cases" / "pair_fcc")
    assert cli(["check", case]) == 0
    assert "Case 1" in capsys.readouterr().out
    assert cli(["run", case, "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "pair.json").read_text())
    s = data["summary"]
    assert s["regime"]["case"] == 1 and s["law"] == "k1" and s["exact"]["escape"]
    assert s["fig9_force_ratio"] == pytest.approx(20, rel=0.05)
    assert (tmp_path / "pair_fig9.png").stat().st_size > 10000
    assert data["config"]["near_contact"]["h_min_over_r"] == 0.1


def test_pair_command_json(capsys):
    assert cli(["pair", "--material", "fcc", "--diameter", "50e-6", "--v0", "0.0049",
                "--h-min-over-r", "0.1", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["exact"]["stage"] == "captured" and s["paper_closed_form"]["e"] == 0.0
    assert cli(["pair", "--material", "gb", "--wall", "--law", "numerical", "--v0", "0.05"]) == 0
    assert "Case 2" in capsys.readouterr().out


@pytest.mark.parametrize("argv,named", [
    (["--diameter=-1e-6"], "--diameter"),
    (["--h-min-over-r", "0.5", "--h0-over-r", "0.2"], "--h-min-over-r"),
    (["--h-min", "1e-3"], "--h-min"),
    (["--material", "steel"], "--material"),
    (["--law", "stokes"], "--law"),
    (["--e-c", "1.5"], "--e-c"),
    (["--wall", "--diameter2", "1e-5"], "--diameter2"),
])
def test_pair_command_bad_input_exit_2(argv, named, capsys):
    assert cli(["pair", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err and "allowed" in err
