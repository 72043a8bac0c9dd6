"""``cfddem check CASE``: validate a case and print the active physics and why
(:meth:`cfddem.case.Case.check` gives the same as data)."""

from __future__ import annotations

from ..case import Case


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key before checking (repeatable)")


def main(args) -> int:
    print(Case.load(args.case, args.overrides).check())
    return 0
