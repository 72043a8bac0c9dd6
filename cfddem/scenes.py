"""Registry of scene kinds a case directory can hold (``[case] scene = ...`` in case.toml).

Each scene module provides ``SCHEMA`` (the nested dict of :class:`cfddem.config.Key`),
``describe(config) -> list[str]`` (the active physics, each line saying why it is on or off)
and ``run(case_dir, config, out_dir) -> dict`` (returns the run summary).
"""

from __future__ import annotations

import importlib

from .config import ConfigError

SCENES = {
    "pair": "cfddem.pair.scene",
    "bed": "cfddem.bed.scene",
}


def scene_module(raw: dict):
    """Return the scene module named by ``case.scene`` in a raw case table."""
    case = raw.get("case", {})
    name = case.get("scene") if isinstance(case, dict) else None
    if name not in SCENES:
        raise ConfigError(f"case.scene = {name!r}: unknown scene; allowed: "
                          + ", ".join(repr(s) for s in SCENES))
    return importlib.import_module(SCENES[name])
