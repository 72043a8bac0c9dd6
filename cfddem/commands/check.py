"""``cfddem check CASE``: validate a case and print the active physics and why."""

from __future__ import annotations

from ..config.keys import apply_overrides, resolve
from ..config.loader import read_case_toml
from ..scenes import scene_module


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key before checking (repeatable)")


def main(args) -> int:
    _, raw = read_case_toml(args.case)
    raw = apply_overrides(raw, args.overrides)
    scene = scene_module(raw)
    config = resolve(raw, scene.SCHEMA)
    print(f"{args.case}: valid ({raw['case']['scene']} scene)")
    for line in scene.describe(config):
        print("  " + line)
    return 0
