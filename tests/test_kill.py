"""Short kill test (the full one: validation/reliability/kill_test.py): SIGKILL a bed_2d run
with VTK output every step just after its first checkpoint; every file left parses, and
``--restart`` finishes the run with every monitor row and VTK frame."""

import importlib.util
import signal
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).parents[1]
_spec = importlib.util.spec_from_file_location(
    "kill_test", ROOT / "validation" / "reliability" / "kill_test.py")
kt = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(kt)


def test_sigkill_leaves_parsable_files_and_restart_finishes(tmp_path):
    out = tmp_path / "out"
    p = subprocess.Popen(kt._cmd(out), env=kt._env(), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    t0 = time.time()
    while not list(out.glob("checkpoint_*.npz")) and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.05)
    time.sleep(0.3)  # somewhere in the steps after the first checkpoint
    killed = p.poll() is None
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert killed, "the run ended before the kill"
    assert kt.check_folder(out) == []
    r = subprocess.run(kt._cmd(out, restart=True), env=kt._env(), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr[-2000:]
    assert kt.check_folder(out) == []
    n_steps = 30  # run.end_time 0.006 s / dt_cfd 2e-4 s
    assert len((out / "monitors.csv").read_text().splitlines()) == 1 + n_steps + 1
    assert len(list(out.glob("particles_*.vtu"))) == n_steps + 1


def test_sigint_and_sigterm_stop_cleanly_with_one_line(tmp_path):
    import json

    for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        out = tmp_path / sig.name
        p = subprocess.Popen(kt._cmd(out), env=kt._env(), stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        t0 = time.time()
        while not list(out.glob("checkpoint_*.npz")) and p.poll() is None \
                and time.time() - t0 < 300:
            time.sleep(0.05)
        p.send_signal(sig)
        err = p.communicate(timeout=120)[1]
        assert p.returncode == code, err[-2000:]
        lines = [x for x in err.splitlines() if x.startswith("cfddem run:")]
        assert len(lines) == 1 and f"interrupted by {sig.name} at t = " in lines[0], err[-2000:]
        assert "Traceback" not in err
        summary = json.loads((out / "summary.json").read_text())
        assert summary["status"] == "interrupted"
        assert kt.check_folder(out) == []
