import cfddem.commands.run as run_command
from cfddem.cli import main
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
