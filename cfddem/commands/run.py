"""``cfddem run CASE [--out DIR] [--set key=value ...]``."""

from __future__ import annotations

from pathlib import Path

from ..config.keys import apply_overrides, resolve
from ..config.loader import read_case_toml
from ..scenes import scene_module


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--out", default=None, help="output folder (default: CASE/output)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key, e.g. --set run.end_time=0.05 (repeatable)")


def main(args) -> int:
    case_dir, raw = read_case_toml(args.case)
    raw = apply_overrides(raw, args.overrides)
    scene = scene_module(raw)
    config = resolve(raw, scene.SCHEMA)  # every key checked before any work starts
    out_dir = Path(args.out) if args.out else case_dir / "output"
    scene.run(case_dir, config, out_dir)
    return 0
