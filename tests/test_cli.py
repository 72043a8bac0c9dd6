import importlib.metadata
import subprocess
import sys
import warnings
from pathlib import Path

import cfddem.commands.run as run_command
from cfddem.cli import main
from cfddem.dem.timestep import check_user_time_step
from cfddem.errors import SimulationStopped


def test_stopped_run_is_one_clear_line_with_exit_1(monkeypatch, capsys):
    def unstable(args):
        raise SimulationStopped("unstable at t = 0.01 s (CFD step 100): reduce run.dt_cfd")

    monkeypatch.setattr(run_command, "main", unstable)
    assert main(["run", "cases/pair_fcc"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    expected = "cfddem run: stopped: unstable at t = 0.01 s (CFD step 100): reduce run.dt_cfd"
    assert err == [expected]


def test_bad_case_path_is_exit_2(capsys):
    assert main(["check", "no/such/case"]) == 2
    assert "no case.toml" in capsys.readouterr().err


def test_run_warning_is_one_line_naming_the_command(monkeypatch, capsys):
    """A RunWarning (here the DEM step check's) reaches the user as one line, no source line;
    the filters the CLI changed are restored after it returns."""
    def warns(args):
        check_user_time_step(5e-6, 2e-6, "hertz")
        return 0

    monkeypatch.setattr(run_command, "main", warns)
    before = warnings.showwarning
    assert main(["run", "cases/pair_fcc"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    expected = ("cfddem run: warning: contact.dt_dem = 5e-06 s is larger than the automatic "
                "time step 2e-06 s (limited by hertz); results may be inaccurate or unstable")
    assert err == [expected]
    assert warnings.showwarning is before


def _cli(*args):
    """``python -m cfddem ARGS`` in a child process, from the repository root."""
    root = Path(__file__).resolve().parents[1]
    return subprocess.run([sys.executable, "-m", "cfddem", *args], cwd=root,
                          capture_output=True, text=True, timeout=120)


def test_version_is_the_installed_distribution_s():
    """``--version`` prints the version pip installed (pyproject.toml), exit 0."""
    done = _cli("--version")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"cfddem {importlib.metadata.version('cfddem')}"


def test_python_dash_m_runs_the_cli():
    """``python -m cfddem`` is the ``cfddem`` command: a sub-command runs, a bad case is exit 2
    with the CLI's one-line error, no sub-command is argparse's usage error."""
    done = _cli("check", "no/such/case")
    assert done.returncode == 2
    assert done.stderr.startswith("cfddem check: error:") and "no case.toml" in done.stderr
    bare = _cli()
    assert bare.returncode == 2 and "usage: cfddem" in bare.stderr


def test_what_a_run_reports_is_logged_and_printed_by_the_cli(tmp_path, capsys):
    """A scene reports through logging (the pair scene's one result line); the CLI prints it
    as a plain line on stderr and leaves the ``cfddem`` logger as it found it."""
    import logging

    logger = logging.getLogger("cfddem")
    before = (logger.level, list(logger.handlers))
    assert main(["run", "cases/pair_fcc", "--out", str(tmp_path), "--set",
                 "output.figure=false"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert [x for x in err if x.startswith("pair: St = ")] == [
        x for x in err if x.endswith(f"wrote {tmp_path / 'pair.json'}")]
    assert len([x for x in err if x.startswith("pair: ")]) == 1
    assert (logger.level, list(logger.handlers)) == before
