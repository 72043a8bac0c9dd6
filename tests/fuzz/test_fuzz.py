"""Fuzz: seeded mutations of the shipped case.toml files through ``cfddem check`` (in-process)
and a sample through ``cfddem run`` for a few steps (subprocesses): no traceback, no hang, no
invalid input accepted, every refusal one line (issue 12). The generator is
``tests/fuzz/mutate.py`` (run it as a script for the counts)."""

import os
import random
import resource
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from .mutate import INVALID, check_one, mutations, summarise

ROOT = Path(__file__).parents[2]
N_CHECK = 250
MEMORY_GROWTH_BOUND = 1 << 30  # peak RSS of the test process may grow by at most 1 GiB
RUN_TIMEOUT = 300  # s per sampled run (a few CFD steps; includes numba cache loading)
RUN_MEMORY = 8 << 30  # address-space limit of a sampled run


@pytest.fixture(scope="module")
def checked(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    res = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for kind, label, data in mutations(N_CHECK, seed=12):
            code, tb, err = check_one(data, d)
            res.append((kind, label, code, tb, err, data))
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return res, rss1 - rss0


def test_check_never_tracebacks_and_refuses_the_invalid(checked):
    res, growth = checked
    counts = summarise([r[:5] for r in res])
    print(counts)
    assert counts["tried"] == N_CHECK
    assert {r[0] for r in res} >= INVALID  # every kind was tried
    tracebacks = [f"{label}\n{tb}" for _, label, _, tb, _, _ in res if tb]
    assert not tracebacks, tracebacks[0]
    accepted = [label for kind, label, code, _, _, _ in res if code == 0 and kind in INVALID]
    assert not accepted, accepted
    multi = [(label, err) for _, label, code, tb, err, _ in res
             if code not in (0, None) and len(err.strip().splitlines()) != 1]
    assert not multi, multi[0]
    assert growth < MEMORY_GROWTH_BOUND, f"check grew the process by {growth / 1e9:.2f} GB"


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (RUN_MEMORY, RUN_MEMORY))


def test_a_sample_runs_a_few_steps_without_traceback(checked, tmp_path):
    res, _ = checked
    rng = random.Random(5)
    accepted = [r for r in res if r[2] == 0 and "pair_fcc" not in r[1]
                and "settling_sphere" not in r[1]]
    refused = [r for r in res if r[2] == 2]
    sample = rng.sample(accepted, 2) + rng.sample(refused, 1)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for k, (kind, label, code, _, _, data) in enumerate(sample):
        case = tmp_path / f"case{k}"
        case.mkdir()
        (case / "case.toml").write_bytes(data)
        src = ROOT / "cases" / label.split(":")[0] / "initial_bed.npz"
        if src.is_file():
            (case / "initial_bed.npz").write_bytes(src.read_bytes())
        cmd = [sys.executable, "-m", "cfddem.cli", "run", str(case), "--out",
               str(tmp_path / f"out{k}"), "--set", "run.end_time=6e-4", "--set",
               "run.dt_cfd=2e-4", "--set", "run.progress=false", "--set",
               "output.snapshot=false", "--set", "bed.settle_time=0.002"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT, env=env,
                           preexec_fn=_limit_memory)
        assert "Traceback" not in p.stderr, f"{label}\n{p.stderr[-3000:]}"
        assert p.returncode in (0, 1, 2), (label, p.returncode, p.stderr[-2000:])
        if code == 2:
            assert p.returncode == 2, label
