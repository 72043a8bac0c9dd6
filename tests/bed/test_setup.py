"""The bed set-up is built once per command (:class:`cfddem.bed.setup.BedSetup`): ``check``
and ``run`` type and check the configuration once, read and check ``bed.positions_file`` once
and build each contact model once, counted by spies on the real functions."""

import collections
from pathlib import Path

import numpy as np
import pytest

import cfddem.bed.build
import cfddem.bed.scene
import cfddem.bed.setup
import cfddem.dem.model
import cfddem.io.positions
from cfddem.bed.initial import insertion_lattice
from cfddem.cli import main

CASE = Path(__file__).parents[2] / "cases" / "bed_2d"
N = 20  # particles of the small file bed


@pytest.fixture
def calls(monkeypatch):
    """Counts of the calls of each spied function; the functions still run."""
    counts = collections.Counter()

    def spy(owner, name, key):
        real = getattr(owner, name)

        def wrapper(*args, **kwargs):
            counts[key] += 1
            return real(*args, **kwargs)

        monkeypatch.setattr(owner, name, wrapper)

    spy(cfddem.io.positions, "read_positions", "read_positions")
    spy(cfddem.bed.setup, "file_positions", "file_positions")   # reads and overlap-checks
    spy(cfddem.dem.model.ContactModel, "__init__", "contact_model")
    spy(cfddem.bed.setup, "typed", "typed")
    spy(cfddem.bed.build, "physics", "physics")
    spy(cfddem.bed.scene, "bed_setup", "bed_setup")
    spy(cfddem.bed.scene, "preflight", "preflight")
    return counts


def _file_case(tmp_path) -> Path:
    """bed_2d with ``N`` particles read from a positions file (bed.method = 'positions')."""
    case = tmp_path / "case"
    case.mkdir()
    text = (CASE / "case.toml").read_text()
    text = text.replace("count = 300", f"count = {N}").replace(
        "[bed]\n", '[bed]\nmethod = "positions"\npositions_file = "bed.npz"\n')
    (case / "case.toml").write_text(text)
    # lattice in the DEM frame (x, depth, up) -> the file frame (width, up, depth)
    x = insertion_lattice(N, 0.02, 1e-3, 0.05, 1e-3, True, fill=0.3, seed=1)
    np.savez(case / "bed.npz", positions=x[:, [0, 2, 1]])
    return case


def _run_args(case, out):
    return ["run", str(case), "--out", str(out), "--set", "run.end_time=4e-4",
            "--set", "output.vtk=false", "--set", "output.snapshot=false"]


def test_check_of_a_file_bed_does_each_stage_once(tmp_path, calls, capsys):
    case = _file_case(tmp_path)
    assert main(["check", str(case)]) == 0
    assert f"bed: {N} particles from bed.positions_file" in capsys.readouterr().out
    assert calls == {"read_positions": 1, "file_positions": 1, "contact_model": 1, "typed": 1,
                     "physics": 1, "bed_setup": 1, "preflight": 1}


def test_run_of_a_file_bed_does_each_stage_once(tmp_path, calls):
    case = _file_case(tmp_path)
    assert main(_run_args(case, tmp_path / "out")) == 0
    assert (tmp_path / "out" / "summary.json").is_file()
    assert calls == {"read_positions": 1, "file_positions": 1, "contact_model": 1, "typed": 1,
                     "physics": 1, "bed_setup": 1, "preflight": 1}


def test_run_of_a_settled_bed_builds_each_contact_model_once(tmp_path, calls, monkeypatch):
    monkeypatch.setenv("CFDDEM_CACHE_DIR", str(tmp_path / "cache"))
    args = _run_args(CASE, tmp_path / "out") + ["--set", f"particles.count={N}",
                                                 "--set", "bed.settle_time=0.002"]
    assert main(args) == 0
    # the run's chain and the settling chain, once each; no positions file
    assert calls == {"contact_model": 2, "typed": 1, "physics": 1, "bed_setup": 1,
                     "preflight": 1}
