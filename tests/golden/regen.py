"""Rewrite the golden files: ``PYTHONPATH=. python -m tests.golden.regen [case ...]`` (all
shipped cases without arguments). Only for a deliberate change of results: say in the commit
why the numbers moved. The test never calls this."""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from tests.golden.runs import CASES, GOLDEN_DIR, run_case


def main(argv: list[str]) -> int:
    names = argv or CASES
    unknown = sorted(set(names) - set(CASES))
    if unknown:
        print(f"unknown case(s) {unknown}; allowed: {', '.join(CASES)}", file=sys.stderr)
        return 2
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            rec, _ = run_case(name, Path(tmp))
        path = GOLDEN_DIR / f"{name}.json"
        path.write_text(json.dumps(rec, indent=1) + "\n")
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
