"""Crash-safe writes, the output-folder lock, clearing an old run, and bad paths as one line."""

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from cfddem.cli import main
from cfddem.config import ConfigError
from cfddem.errors import OutputError
from cfddem.io.atomic import atomic_path, write_json, write_text
from cfddem.io.outdir import LOCK_NAME, OutputLock, clear_previous
from cfddem.io.records import MonitorLog, read_monitors
from cfddem.io.vtk import write_pvd

ROOT = Path(__file__).parents[2]


def test_failed_atomic_write_leaves_old_file_and_no_temp(tmp_path):
    p = tmp_path / "summary.json"
    write_json(p, {"status": "completed"})
    with pytest.raises(RuntimeError):
        with atomic_path(p) as tmp:
            tmp.write_text('{"sta')  # half written, then the writer dies
            raise RuntimeError("killed")
    assert json.loads(p.read_text()) == {"status": "completed"}
    assert sorted(x.name for x in tmp_path.iterdir()) == ["summary.json"]


def test_pvd_is_replaced_whole(tmp_path):
    p = tmp_path / "a.pvd"
    write_pvd(p, [(0.0, "a_000000.vtu")])
    write_pvd(p, [(0.0, "a_000000.vtu"), (0.1, "a_000001.vtu")])
    sets = ET.parse(p).getroot().find("Collection").findall("DataSet")
    assert [d.get("file") for d in sets] == ["a_000000.vtu", "a_000001.vtu"]
    assert [x.name for x in tmp_path.iterdir()] == ["a.pvd"]


def test_monitor_rows_are_whole_lines_and_resume_keeps_rows(tmp_path):
    p = tmp_path / "m.csv"
    log = MonitorLog(p, ["time", "n"])
    for k in range(4):
        log.write({"time": 0.1 * k, "n": k})
    assert p.read_text().endswith("\n") and len(p.read_text().splitlines()) == 5
    MonitorLog(p, ["time", "n"], resume_rows=2)
    assert list(read_monitors(p)["n"]) == [0.0, 1.0]
    with pytest.raises(OutputError, match="fewer"):
        MonitorLog(p, ["time", "n"], resume_rows=3)


def test_second_lock_is_refused_naming_the_pid(tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from cfddem.io.outdir import OutputLock; "
         f"l = OutputLock({str(tmp_path)!r}); l.acquire(); print('locked', flush=True); "
         "time.sleep(30)"], stdout=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        assert holder.stdout.readline().strip() == "locked"
        msg = rf"in use by another cfddem run \(pid {holder.pid}\)"
        with pytest.raises(ConfigError, match=msg):
            OutputLock(tmp_path).acquire()
    finally:
        holder.kill()
        holder.wait()
    with OutputLock(tmp_path):  # the kernel dropped the dead process's lock
        assert (tmp_path / LOCK_NAME).read_text().strip() == str(os.getpid())


def test_clear_previous_removes_only_run_outputs(tmp_path):
    for name in ("summary.json", "monitors.csv", "gas.pvd", "gas_000003.vtu", "bed.png",
                 "checkpoint_000010.npz", "notes.txt", "mine.vtu"):
        (tmp_path / name).write_text("x")
    assert clear_previous(tmp_path) == 6
    assert sorted(x.name for x in tmp_path.iterdir()) == ["mine.vtu", "notes.txt"]


def test_bad_out_and_bad_case_files_are_one_line_exit_2(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("x")
    assert main(["run", str(ROOT / "cases/pair_fcc"), "--out", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and "not a folder" in err[0]
    case = tmp_path / "case"
    case.mkdir()
    (case / "case.toml").write_bytes(b'[case]\nscene = "b\xe9d"\n')
    assert main(["check", str(case)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not UTF-8" in err[0]


def test_write_text_replaces(tmp_path):
    p = tmp_path / "t.txt"
    write_text(p, "one")
    write_text(p, "two")
    assert p.read_text() == "two"


def test_full_disk_is_one_line_exit_2(tmp_path, monkeypatch, capsys):
    import errno

    import cfddem.case as run_case  # the run the CLI calls

    def full(*a, **k):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(tmp_path / "summary.json"))

    monkeypatch.setattr(run_case, "write_json", full)
    assert main(["run", str(ROOT / "cases/pair_fcc"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"cfddem run: error: No space left on device: {tmp_path / 'summary.json'}"]


def test_atomic_write_flushes_the_data_before_the_rename(tmp_path, monkeypatch):
    """The file's data reaches the disk (fsync) before it is renamed over the target, so a
    power cut after the rename cannot leave an empty file; the new file gets the process's
    usual permissions (umask), not a private temporary file's."""
    import cfddem.io.atomic as atomic

    calls = []
    real_fsync, real_replace = os.fsync, os.replace
    monkeypatch.setattr(atomic.os, "fsync", lambda fd: (calls.append("fsync"), real_fsync(fd)))
    monkeypatch.setattr(atomic.os, "replace",
                        lambda a, b: (calls.append("replace"), real_replace(a, b)))
    old = os.umask(0o022)
    try:
        p = write_text(tmp_path / "a.txt", "new")
    finally:
        os.umask(old)
    assert calls == ["fsync", "replace"]
    assert p.read_text() == "new" and (p.stat().st_mode & 0o777) == 0o644
