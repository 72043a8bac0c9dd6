"""``check`` refuses at set-up what ``run`` would fail on, one line naming the key (issue 12)."""

from pathlib import Path

import pytest

from cfddem.cli import main

CASES = Path(__file__).parents[2] / "cases"

REFUSED = [
    ("bed_2d", "coupling.dem_substeps=1", "coupling.dem_substeps"),
    ("bed_2d", "contact.rolling=cdt", "particles.rolling_friction"),
    ("bed_2d", "contact.dt_dem=1e-4", "contact.dt_dem"),
    ("bed_2d", "coupling.kernel_width=10", "coupling.kernel_width"),
    ("bed_2d", "particles.diameter=1e-6", "particles.diameter"),
    ("bed_2d", "gas.mu=1e-12", "gas.mu"),
    ("bed_2d", "gas.rho=1e4", "gas.rho"),
    ("bed_2d", "particles.friction=1e300", "particles.friction"),
    ("bed_2d", "run.end_time=1e300", "run.end_time"),
    ("bed_2d", "particles.count=100000", "particles.count"),
    ("bed_2d", "inlet.profile=[[0,0],[1,nan]]", "inlet.profile"),
    ("bubbling_bed", "domain.nx=2000", "domain.nx"),
    ("pair_fcc", "particles.rho_p=1e30", "particles.rho_p"),
]


@pytest.mark.parametrize("case, override, key", REFUSED)
def test_check_refuses_naming_the_key(case, override, key, capsys):
    assert main(["check", str(CASES / case), "--set", override]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("cfddem check: error:") and key in err[0], err


def test_bed_mass_without_count_is_bounded(tmp_path, capsys):
    case = tmp_path / "c"
    case.mkdir()
    text = (CASES / "bubbling_bed" / "case.toml").read_text().replace(
        "count = 2500", "bed_mass = 1e3")
    (case / "case.toml").write_text(text)
    assert main(["check", str(case)]) == 2
    err = capsys.readouterr().err
    assert "particles.bed_mass" in err and "720" in err  # 720,701,629 particles


def test_check_prints_the_resource_estimate(capsys):
    assert main(["check", str(CASES / "bubbling_bed")]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if "resources:" in x)
    assert "2500 particles" in line and "GB" in line
