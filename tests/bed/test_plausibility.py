"""What cannot be meant is a one-line ConfigError naming the key; what is merely implausible (a
unit slip, a key the chosen method does not read) is a one-line RunWarning from ``check``; no
shipped case gives either."""

import math
import shutil
import warnings
from pathlib import Path

import pytest

from cfddem.bed import build
from cfddem.bed.plausibility import implausible, resting_overlap
from cfddem.bed.schema import SCHEMA
from cfddem.bed.setup import bed_setup
from cfddem.cli import main as cli
from cfddem.config import ConfigError
from cfddem.config.keys import apply_overrides, resolve
from cfddem.config.loader import read_case_toml
from cfddem.config.typed import typed
from cfddem.physics.constants import G
from cfddem.physics.contact import effective_moduli
from cfddem.scenes import scene_module

CASES = Path(__file__).parents[2] / "cases"
BED_CASES = sorted(p.parent.name for p in CASES.glob("*/case.toml")
                   if scene_module(read_case_toml(p.parent)[1]).SCHEMA is SCHEMA)


def _config(case, *overrides):
    case_dir, raw = read_case_toml(CASES / case)
    return case_dir, resolve(apply_overrides(raw, list(overrides)), SCHEMA)


def _warnings(case, *overrides):
    case_dir, config = _config(case, *overrides)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # bed_setup issues them; the lines are checked here
        setup = bed_setup(config, case_dir)
    return implausible(setup.cfg, setup.physics, case_dir)


@pytest.mark.parametrize("case", BED_CASES)
def test_no_shipped_case_is_implausible(case):
    assert _warnings(case) == []


@pytest.mark.parametrize("override, key", [
    ("domain.width=20.0", "domain.width"),             # 0.02 m written as mm
    ("particles.diameter=1e-6", "particles.diameter"),  # 1 mm written as um
    ("domain.height=50.0", "domain.height"),
    ("particles.young=2", "particles.young"),           # 2e6 Pa written as MPa
    ("bed.settled_file='other.npz'", "bed.settled_file"),
    ("inlet.jet_width=0.001", "inlet.jet_width"),
    ("bed.positions_file='a.npz'", "bed.positions_file"),
    ("bed.place_height=0.01", "bed.place_height"),
])
def test_implausible_values_give_one_line_naming_the_key(override, key):
    (line,) = _warnings("bed_2d", override)
    assert key in line and "\n" not in line


@pytest.mark.parametrize("override, fragment", [
    ("bed.settled_file=''", "bed.settled_file = ''"),
    ("bed.settled_file='.'", "bed.settled_file = '.'"),
    ("bed.settled_file='case.toml'", "bed.settled_file = 'case.toml'"),
    ("bed.settled_file='beds/'", "bed.settled_file = 'beds/'"),
    ("inlet.jet_width=0.0175", "inlet.jet_width = 0.0175 m covers every gas cell"),
    ("inlet.jet_velocity=3.0", "inlet.jet_velocity = 3 m/s needs inlet.jet_width > 0"),
])
def test_what_cannot_be_meant_is_an_error(override, fragment):
    case_dir, config = _config("bed_2d", override)
    with pytest.raises(ConfigError, match="allowed") as exc:
        bed_setup(config, case_dir)
    assert fragment in str(exc.value)


def test_resting_overlap_is_the_hertz_solution():
    """The overlap puts back the load through F = (4/3) Y* sqrt(R*) delta^(3/2) (Hertz)."""
    _, config = _config("bed_2d")
    cfg = typed(config, SCHEMA)
    ph = build.physics(cfg)
    layers = 7.0
    delta = resting_overlap(cfg, ph, layers) * 0.5 * ph.d
    y_eff, _ = effective_moduli(ph.young, ph.poisson, ph.young, ph.poisson)
    force = 4.0 / 3.0 * y_eff * math.sqrt(0.25 * ph.d) * delta ** 1.5
    weight = layers * ph.rho_p * math.pi * ph.d ** 3 / 6.0 * G
    assert force == pytest.approx(weight, rel=1e-12)


def test_check_prints_a_warning_as_one_line(tmp_path, capsys):
    case = tmp_path / "bed_2d"
    shutil.copytree(CASES / "bed_2d", case, ignore=shutil.ignore_patterns("output"))
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        assert cli(["check", str(case), "--set", "particles.young=2"]) == 0
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip()]
    assert len(err) == 1 and err[0].startswith("cfddem check: warning: particles.young = 2 Pa")
