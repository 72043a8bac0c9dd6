"""Registry of scene kinds a case directory can hold (``[case] scene = ...`` in case.toml).

Each scene module provides ``SCHEMA`` (the nested dict of :class:`cfddem.config.Key`),
``describe(config) -> list[str]`` (the active physics, each line saying why it is on or off)
and ``run(case_dir, config, out_dir) -> dict`` (returns the run summary).
"""

from __future__ import annotations

import importlib

from .config import ConfigError
from .config.keys import apply_overrides, resolve
from .config.loader import read_case_toml

SCENES = {
    "pair": "cfddem.pair.scene",
    "bed": "cfddem.bed.scene",
}


def scene_module(raw: dict):
    """Return the scene module named by ``case.scene`` in a raw case table."""
    case = raw.get("case", {})
    name = case.get("scene") if isinstance(case, dict) else None
    if not isinstance(name, str) or name not in SCENES:
        raise ConfigError(f"case.scene = {name!r}: unknown scene; allowed: "
                          + ", ".join(repr(s) for s in SCENES))
    return importlib.import_module(SCENES[name])


def load_case(case, overrides):
    """Read a case directory, apply ``--set`` overrides and validate every key against its
    scene's schema before any work starts; returns (case_dir, scene_name, module, config)."""
    case_dir, raw = read_case_toml(case)
    raw = apply_overrides(raw, overrides)
    module = scene_module(raw)
    return case_dir, raw["case"]["scene"], module, resolve(raw, module.SCHEMA)
