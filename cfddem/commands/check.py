"""``cfddem check CASE``: validate a case and print the active physics and why."""

from __future__ import annotations

from ..scenes import load_case


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key before checking (repeatable)")


def main(args) -> int:
    _, name, scene, config = load_case(args.case, args.overrides)
    print(f"{args.case}: valid ({name} scene)")
    for line in scene.describe(config):
        print("  " + line)
    return 0
