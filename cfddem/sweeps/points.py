"""Sweep points: ``--vary`` parsing, product or zip of the values, resolution and hashing.

A point is a dict ``{dotted key: value}`` applied on top of the case table (and of the sweep's
``--set`` overrides) before the scene's schema validates it, exactly as ``--set`` does
(:func:`cfddem.config.keys.parse_override` reads each value as TOML). Its identity is the
SHA-256 of the resolved configuration (defaults filled in), so two spellings of the same
configuration are one point, and a point's folder ``DIR/<hash[:12]>`` is found again on resume.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass
from pathlib import Path

from ..config import ConfigError
from ..config.keys import apply_overrides, parse_override, resolve, set_keys
from ..config.loader import read_case_toml
from ..scenes import scene_module

HASH_CHARS = 12  # folder name: 48 bits of the SHA-256, ample for any sweep


@dataclass(frozen=True)
class Point:
    """One resolved sweep point."""

    index: int
    values: dict  # the varied keys and their values (dotted key -> value)
    scene: str
    config: dict  # resolved configuration
    hash: str  # SHA-256 hex of the resolved configuration

    @property
    def name(self) -> str:
        """Folder name under the sweep directory."""
        return self.hash[:HASH_CHARS]


def split_values(text: str) -> list[str]:
    """Split ``V1,V2,...`` on the commas outside brackets and quotes (list values keep theirs)."""
    out, depth, quote, cur = [], 0, None, []
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append("".join(cur))
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur))
    return [v.strip() for v in out]


def parse_vary(text: str) -> tuple[str, list]:
    """``section.key=V1,V2,...`` -> (dotted key, [values]); each value read as ``--set`` reads
    it."""
    if "=" not in text:
        raise ConfigError(f"--vary {text!r}: expected section.key=V1,V2,...")
    key, raw = text.split("=", 1)
    key = key.strip()
    values = split_values(raw)
    if not key or "." not in key:
        raise ConfigError(f"--vary {text!r}: expected a dotted key such as collision.e_c")
    if any(v == "" for v in values):
        raise ConfigError(f"--vary {text!r}: empty value; allowed: V1,V2,... (comma-separated)")
    return key, [parse_override(f"{key}={v}")[1] for v in values]


def combine(vary: dict, zipped: bool = False) -> list[dict]:
    """The points of ``vary`` ({key: [values]}): the product of the lists, or with ``zipped``
    the i-th value of every list together (all lists then need the same length)."""
    if not vary:
        raise ConfigError("--vary: at least one key to vary is needed")
    keys = list(vary)
    lists = []
    for k in keys:
        v = vary[k]
        if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
            raise ConfigError(f"vary[{k!r}] = {v!r}: expected a list of values")
        lists.append(list(v))
        if not lists[-1]:
            raise ConfigError(f"vary[{k!r}]: empty list of values")
    if zipped:
        lengths = {k: len(v) for k, v in zip(keys, lists)}
        if len(set(lengths.values())) != 1:
            raise ConfigError("--zip: every --vary needs the same number of values; got "
                              + ", ".join(f"{k}: {n}" for k, n in lengths.items()))
        rows = zip(*lists)
    else:
        rows = itertools.product(*lists)
    return [dict(zip(keys, row)) for row in rows]


def config_hash(scene: str, config: dict) -> str:
    """SHA-256 (hex) of the scene name and the resolved configuration (canonical JSON)."""
    text = json.dumps({"scene": scene, "config": config}, sort_keys=True, allow_nan=True,
                      separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def resolve_points(case, points: list[dict], overrides: list[str] = ()) -> tuple[Path, list]:
    """Validate every point against its scene's schema before anything runs.

    Returns (case directory, [Point]). A bad key or value raises :class:`ConfigError` naming
    the point's values; two points with the same resolved configuration are refused.
    """
    case_dir, raw = read_case_toml(case)
    raw = apply_overrides(raw, list(overrides))
    out, seen = [], {}
    for i, values in enumerate(points):
        table = set_keys(raw, values)
        try:
            module = scene_module(table)
            config = resolve(table, module.SCHEMA)
        except ConfigError as exc:
            raise ConfigError(f"point {i} ({_label(values)}): {exc}") from None
        scene = table["case"]["scene"]
        h = config_hash(scene, config)
        if h in seen:
            raise ConfigError(f"points {seen[h]} ({_label(points[seen[h]])}) and {i} "
                              f"({_label(values)}) resolve to the same configuration")
        seen[h] = i
        out.append(Point(i, dict(values), scene, config, h))
    return case_dir, out


def _label(values: dict) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in values.items())
