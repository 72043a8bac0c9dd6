"""Kill test (issue 12): SIGKILL a bed_2d run with VTK output every CFD step at random moments;
afterwards every file in the output folder must parse (the .pvd as XML, every .vtu it lists
with pyvista, monitors.csv as complete rows, the JSON files, the checkpoints), and
``cfddem run --restart`` must finish the run with monitors.csv and .pvd equal, byte for
byte, to those of an uninterrupted run.

Hidden temporary files (``.<name>.<pid>.tmp``, the files being written when the kill came)
may remain; they are never listed by a .pvd and the next run into the folder removes them.

    python validation/reliability/kill_test.py --kills 20 --seed 1    # writes kill_test.json
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "bed_2d"
END_TIME = 0.006  # s; the script's --end-time sets a longer run
SETS = ["run.progress=false", "output.snapshot=false",
        "output.vtk_every={steps = 1}", "output.monitors_every={steps = 1}",
        "output.checkpoint_every={steps = 5}"]


def _cmd(out, restart=False):
    cmd = [sys.executable, "-m", "cfddem.cli", "run", str(CASE), "--out", str(out)]
    for s in SETS + [f"run.end_time={END_TIME}"]:
        cmd += ["--set", s]
    return cmd + (["--restart"] if restart else [])


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def check_folder(out: Path) -> list[str]:
    """Problems with the files in ``out`` (empty: every file parses)."""
    import numpy as np
    import pyvista as pv

    problems = []
    for p in sorted(out.iterdir()):
        if p.name.startswith("."):
            continue  # the lock file and temporary files of writes cut off by the kill
        try:
            if p.suffix == ".pvd":
                sets = ET.parse(p).getroot().find("Collection").findall("DataSet")
                for d in sets:
                    mesh = pv.read(out / d.get("file"))
                    if mesh.n_points == 0:
                        problems.append(f"{d.get('file')}: no points")
            elif p.suffix == ".json":
                json.loads(p.read_text())
            elif p.suffix == ".csv":
                text = p.read_text()
                if text and not text.endswith("\n"):
                    problems.append(f"{p.name}: last row incomplete")
                rows = list(csv.reader(text.splitlines()))
                width = len(rows[0])
                for r in rows[1:]:
                    if len(r) != width:
                        problems.append(f"{p.name}: a row of {len(r)} of {width} columns")
                    [float(x) for x in r]
            elif p.suffix == ".npz":
                with np.load(p, allow_pickle=False) as z:
                    [z[k] for k in z.files]
            elif p.suffix == ".vtu":
                pv.read(p)
        except Exception as exc:  # any failure to parse is the finding
            problems.append(f"{p.name}: {type(exc).__name__}: {exc}")
    return problems


def kill_once(out: Path, t_kill: float, timeout: float = 600) -> dict:
    """Start a run into a fresh ``out``, SIGKILL it after ``t_kill`` s, check the folder, then
    ``--restart`` (or, with no checkpoint yet, run afresh) to the end."""
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.Popen(_cmd(out), env=_env(), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(t_kill)
    finished = p.poll() is not None
    if not finished:
        p.send_signal(signal.SIGKILL)
    p.wait()
    problems = check_folder(out) if out.is_dir() else []
    has_ck = out.is_dir() and any(out.glob("checkpoint_*.npz"))
    r = subprocess.run(_cmd(out, restart=has_ck), env=_env(), capture_output=True, text=True,
                       timeout=timeout)
    return {"t_kill": t_kill, "finished_before_kill": finished, "problems": problems,
            "restarted": has_ck, "rc": r.returncode,
            "traceback": "Traceback" in r.stderr, "stderr_tail": r.stderr[-500:]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="/tmp/cfddem_kill_test")
    ap.add_argument("--end-time", type=float, default=0.02)
    a = ap.parse_args()
    global END_TIME
    END_TIME = a.end_time
    work = Path(a.work)
    ref = work / "reference"
    shutil.rmtree(ref, ignore_errors=True)
    subprocess.run(_cmd(ref), env=_env(), check=True, capture_output=True)  # numba cache warm
    t0 = time.perf_counter()
    subprocess.run(_cmd(ref), env=_env(), check=True, capture_output=True)
    t_run = time.perf_counter() - t0
    rng = random.Random(a.seed)
    results = []
    for k in range(a.kills):
        res = kill_once(work / "killed", rng.uniform(0.3, 1.0) * t_run)
        out = work / "killed"
        res["monitors_equal"] = (out / "monitors.csv").read_bytes() == \
            (ref / "monitors.csv").read_bytes()
        res["pvd_equal"] = all((out / f).read_bytes() == (ref / f).read_bytes()
                               for f in ("particles.pvd", "gas.pvd"))
        res["after_problems"] = check_folder(out)
        results.append(res)
        print(json.dumps({k: v for k, v in res.items() if k != "stderr_tail"}), flush=True)
    summary = {
        "case": "bed_2d " + " ".join(SETS + [f"run.end_time={END_TIME}"]),
        "reference_run_s": t_run, "kills": a.kills,
        "seed": a.seed,
        "killed_mid_run": sum(not r["finished_before_kill"] for r in results),
        "folders_with_unparsable_files": sum(bool(r["problems"]) for r in results),
        "restarted_from_checkpoint": sum(r["restarted"] for r in results),
        "finished_ok": sum(r["rc"] == 0 for r in results),
        "tracebacks": sum(r["traceback"] for r in results),
        "monitors_equal_to_uninterrupted": sum(r["monitors_equal"] for r in results),
        "pvd_equal_to_uninterrupted": sum(r["pvd_equal"] for r in results),
        "note": "loaded machine (2 cores shared); kill moments uniform in 0.3-1.0 x the "
                "reference run time",
    }
    print(json.dumps(summary, indent=1))
    (Path(__file__).parent / "kill_test.json").write_text(json.dumps(
        {"summary": summary, "runs": results}, indent=1) + "\n")
    return 0 if (summary["folders_with_unparsable_files"] == 0 and summary["tracebacks"] == 0
                 and summary["finished_ok"] == a.kills) else 1


if __name__ == "__main__":
    sys.exit(main())
