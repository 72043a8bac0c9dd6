"""Checkpoint files: ``checkpoint_<step>.npz`` in the output folder, written aside and renamed
(:mod:`cfddem.io.atomic`), the last ``KEEP`` kept.

A checkpoint holds the simulation's ``state_dict`` (:mod:`cfddem.statedict` encoding: arrays
by name, the rest as JSON; each writer's state in it says how far its files reached), the
resolved configuration, a hash of the configuration without the keys a restart may change
(``RESTART_FREE_KEYS``), and the cfddem version and source hash. :func:`load_checkpoint`
refuses a checkpoint of another case, configuration or version with one line naming it.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import numpy as np

from ..config import ConfigError
from ..statedict import dumps, loads
from ..version import SOURCE_HASH, __version__
from .atomic import atomic_path

KEEP = 2
PATTERN = re.compile(r"checkpoint_(\d+)\.npz$")
# keys a restart may change: how far to run (end time, step and wall-time limits of one
# invocation) and whether to draw a progress bar
RESTART_FREE_KEYS = (("run", "end_time"), ("run", "max_steps"), ("run", "max_wall_time"),
                     ("run", "progress"))


def case_key(cfg: dict) -> str:
    """Hash of the resolved configuration without ``RESTART_FREE_KEYS``."""
    sub = json.loads(json.dumps(cfg, default=str))
    for sec, key in RESTART_FREE_KEYS:
        sub.get(sec, {}).pop(key, None)
    return hashlib.sha256(json.dumps(sub, sort_keys=True).encode()).hexdigest()[:16]


def _version() -> tuple[str, str]:
    return __version__, SOURCE_HASH


def checkpoint_path(out_dir, step: int) -> Path:
    return Path(out_dir) / f"checkpoint_{step:09d}.npz"


def list_checkpoints(out_dir) -> list[Path]:
    """Checkpoints in ``out_dir``, oldest first."""
    found = [(int(m.group(1)), p) for p in Path(out_dir).glob("checkpoint_*.npz")
             if (m := PATTERN.search(p.name))]
    return [p for _, p in sorted(found)]


def save_checkpoint(out_dir, step: int, state: dict, cfg: dict) -> Path:
    """Write ``checkpoint_<step>.npz`` atomically and delete all but the newest ``KEEP``."""
    version, source = _version()
    meta = {"state": state, "config": json.loads(json.dumps(cfg, default=str)),
            "case_key": case_key(cfg), "version": version, "source_hash": source,
            "step": step}
    text, arrays = dumps(meta)
    path = checkpoint_path(out_dir, step)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, __meta__=np.array(text), **arrays)
    for old in list_checkpoints(out_dir)[:-KEEP]:
        old.unlink(missing_ok=True)
    return path


def find_checkpoint(out_dir, which: str) -> Path:
    """The checkpoint named by ``--restart`` (``latest``: the newest in ``out_dir``)."""
    if which != "latest":
        p = Path(which)
        if not p.is_file():
            raise ConfigError(f"--restart {which}: no such checkpoint file")
        return p
    found = list_checkpoints(out_dir)
    if not found:
        raise ConfigError(f"--restart: no checkpoint_*.npz in {out_dir} (give the output "
                          "folder of the interrupted run with --out, or a checkpoint file)")
    return found[-1]


def load_checkpoint(path, cfg: dict) -> dict:
    """The checkpoint's content, after checking it belongs to this case and version."""
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        meta = loads(str(arrays.pop("__meta__")), arrays)
    except Exception as exc:  # zip, format or JSON errors all mean "not a checkpoint"
        raise ConfigError(f"--restart {path}: not a readable checkpoint "
                          f"({type(exc).__name__})") from None
    version, source = _version()
    if meta["version"] != version or meta["source_hash"] != source:
        raise ConfigError(f"--restart {path}: written by cfddem {meta['version']} (source "
                          f"{meta['source_hash']}), this is {version} (source {source}); a "
                          "restart continues only with the code that wrote the checkpoint")
    if meta["case_key"] != case_key(cfg):
        old, new = meta["config"], json.loads(json.dumps(cfg, default=str))
        diff = sorted(f"{s}.{k}" for s in set(old) | set(new)
                      for k in set(old.get(s, {})) | set(new.get(s, {}))
                      if old.get(s, {}).get(k) != new.get(s, {}).get(k)
                      and (s, k) not in RESTART_FREE_KEYS)
        raise ConfigError(f"--restart {path}: written for another case or configuration "
                          f"(differs in {', '.join(diff[:6]) or 'the case'}); only "
                          + " and ".join(f"{s}.{k}" for s, k in RESTART_FREE_KEYS)
                          + " may change on a restart")
    return meta
