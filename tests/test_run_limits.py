"""Run limits (issue 9): a bed_2d run stopped by ``run.max_steps`` (a clean stop: checkpoint,
summary status ``paused``) and continued with ``--restart`` until it completes gives the same
monitors.csv bytes, VTK frames, final state and summary as one uninterrupted run; the CLI says
which limit stopped the run, prints the command that continues it and exits with 3; a
``run.max_wall_time`` stop continued by that printed command completes the same run."""

import json
import shlex

import pytest

from cfddem.cli import main
from cfddem.commands.run import EXIT_PAUSED
from cfddem.config import ConfigError
from cfddem.io.checkpoint import list_checkpoints
from cfddem.scenes import load_case
from tests.test_restart import CASE, SETS, TIMERS, _run, _same_outputs

N_STEPS = 12  # run.end_time 2.4e-3 s / run.dt_cfd 2e-4 s


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    out = tmp_path_factory.mktemp("straight")
    return out, _run(out)


def test_max_steps_stops_cleanly_and_restarts_equal_the_straight_run(tmp_path, straight):
    full, s_full = straight
    split = tmp_path / "split"
    sets = SETS + ["run.max_steps=5"]
    steps = []
    for i in range(3):  # steps 1-5, 6-10 (max_steps counts per invocation), 11-12
        s = _run(split, sets=sets, restart="latest" if i else None)
        steps.append((s["status"], s["steps"]))
        if s["status"] == "paused":
            assert s["message"].startswith(f"paused: run.max_steps = 5 reached at t = "
                                           f"{s['time']:.6g} s (CFD step {s['steps']} of "
                                           f"{N_STEPS})")
            ck = list_checkpoints(split)[-1]
            assert s["message"].endswith(f"checkpoint {ck}") and ck.name.endswith(
                f"{s['steps']:09d}.npz")
            assert json.loads((split / "summary.json").read_text())["status"] == "paused"
    assert steps == [("paused", 5), ("paused", 10), ("completed", N_STEPS)]
    _same_outputs(full, split)
    a = {k: v for k, v in s_full.items() if k not in TIMERS}
    b = {k: v for k, v in s.items() if k not in TIMERS}
    assert a == b


def test_cli_wall_time_stop_prints_the_command_that_continues_it(tmp_path, straight, capsys):
    """max_wall_time = 1 us: an invocation stops after its first CFD step (the limit is
    checked after each step, set-up included), exits with 3 and prints the command that
    continues it; that command goes one step further, and a restart without the limit
    completes the run, equal to the straight run."""
    full, _ = straight
    out = tmp_path / "cli"
    base = ["run", str(CASE), "--out", str(out)] + [w for s in SETS for w in ("--set", s)]
    argv = base + ["--set", "run.max_wall_time=1e-6"]
    for step in (1, 2):
        assert main(argv) == EXIT_PAUSED
        err = capsys.readouterr().err.splitlines()
        line = [x for x in err if x.startswith("cfddem run: paused: ")]
        assert len(line) == 1, err
        assert line[0].startswith(f"cfddem run: paused: run.max_wall_time = 1e-06 reached at "
                                  f"t = {step * 2e-4:.6g} s (CFD step {step} of {N_STEPS}); "
                                  "checkpoint "), line[0]
        words = shlex.split(line[0].split("; continue with: ")[1])
        assert words == ["cfddem"] + argv + ([] if step > 1 else ["--restart"])
        argv = words[1:]
    assert main(base + ["--restart"]) == 0
    _same_outputs(full, out)


def test_limits_are_checked_keys():
    for bad, key in (("run.max_steps=0", "run.max_steps"), ("run.max_steps=2.5", "run.max_steps"),
                     ("run.max_wall_time=-1", "run.max_wall_time")):
        with pytest.raises(ConfigError) as info:
            load_case(CASE, [bad])
        assert info.value.key == key, bad


def test_a_paused_sweep_point_is_not_done(tmp_path, monkeypatch):
    """A sweep runs every point to run.end_time: a point that a run limit paused is failed
    (rerun on resume), not done."""
    import cfddem.bed.scene as bed_scene
    from cfddem.sweeps.runner import run_point

    msg = "paused: run.max_steps = 1 reached at t = 0.0002 s (CFD step 1 of 12); checkpoint c"
    monkeypatch.setattr(bed_scene, "run", lambda case, cfg, out: {"status": "paused",
                                                                  "message": msg})
    config = load_case(CASE, SETS)[3]
    res = run_point(str(CASE), config, str(tmp_path / "point"), 1)
    assert res["status"] == "failed" and res["error"].startswith(msg)
    monkeypatch.setattr(bed_scene, "run", lambda case, cfg, out: {"status": "completed"})
    assert run_point(str(CASE), config, str(tmp_path / "point"), 1)["status"] == "done"
