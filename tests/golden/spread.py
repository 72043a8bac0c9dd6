"""How far a golden record moves when the run starts a few ulps away (tests.golden.runs.
perturb_case): ``PYTHONPATH=. python -m tests.golden.spread [--seeds N] [case ...]`` prints,
per case and key, the largest absolute and relative difference from the committed golden
file over N perturbed runs, beside the key's scale (tests.golden.compare.scale) and its
tolerance, as JSON. The measurement behind the tolerances of tests/golden/compare.py."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from tests.golden.compare import scales, tolerance
from tests.golden.runs import CASES, GOLDEN_DIR, run_case


def _rows(rec: dict) -> list[dict]:
    return [rec["summary"], *rec.get("monitors", [])]


def spread(name: str, seeds: int) -> dict:
    """{key: {"abs", "rel", "scale", "atol", "rtol"}} of case ``name`` over ``seeds`` runs."""
    golden = json.loads((GOLDEN_DIR / f"{name}.json").read_text())
    scale = scales(golden)
    out: dict[str, dict] = {}
    for seed in range(1, seeds + 1):
        with tempfile.TemporaryDirectory() as tmp:
            rec, _ = run_case(name, Path(tmp), perturb=seed)
        for got, want in zip(_rows(rec), _rows(golden)):
            for k, w in want.items():
                d = abs(got[k] - w)
                e = out.setdefault(k, {"abs": 0.0, "rel": 0.0})
                e["abs"] = max(e["abs"], d)
                e["rel"] = max(e["rel"], d / abs(w) if w else (0.0 if d == 0 else float("inf")))
    for k, e in out.items():
        rtol, atol = tolerance(k, scale)
        e.update(scale=scale.get(k), rtol=rtol, atol=atol)
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*")
    ap.add_argument("--seeds", type=int, default=3)
    a = ap.parse_args(argv)
    print(json.dumps({name: spread(name, a.seeds) for name in a.cases or CASES}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
