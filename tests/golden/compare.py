"""Compare a golden record (tests/golden/runs.py) with the committed tests/golden/<case>.json.

Tolerances, from the measured variation: the records of three runs of every case (one with
NUMBA_NUM_THREADS=1, two with 2 threads; loaded 2-core machine, Dec 2026) were identical to
the last digit written (monitors.csv keeps 10 significant digits, i.e. up to 5e-10 relative
rounding). Physical monitors therefore get rtol 1e-8 (20x the CSV rounding, room for a libm
or BLAS with other last bits on another machine; a change of a model, a coefficient or an
order of operations beyond round-off fails). Solver diagnostics that are themselves
round-off get an absolute floor: ``continuity`` (1e-15..1e-25, summed round-off) must stay
below 1e-12, the SIMPLE residuals (1e-12..1e-6, after a few iterations) rtol 1e-6. Counts
(iterations, clipped cells, passages, DEM steps) must be equal. Wall times are not compared.
"""

from __future__ import annotations

import json
import math

from tests.golden.runs import GOLDEN_DIR

RTOL = 1e-8
RTOL_RESIDUAL = 1e-6
ATOL = {"continuity": 1e-12}
RESIDUALS = ("residual_u", "residual_v")
EXACT = ("gas_iterations", "clipped_cells", "steps", "n_particles", "passages", "dem.steps",
         "dem.touched", "exact.contact", "exact.escape")
SKIP = ()
REGEN = "PYTHONPATH=. python -m tests.golden.regen {case}"


def _close(key: str, got: float, want: float) -> bool:
    if key in EXACT:
        return got == want
    if key in ATOL:
        return abs(got) <= ATOL[key] and abs(want) <= ATOL[key]
    rtol = RTOL_RESIDUAL if key in RESIDUALS else RTOL
    return math.isclose(got, want, rel_tol=rtol, abs_tol=0.0)


def compare_with_golden(rec: dict) -> None:
    """Assert that ``rec`` matches its golden file; the message names the case, row, key and
    both values, and how to regenerate after a deliberate change."""
    name = rec["case"]
    golden = json.loads((GOLDEN_DIR / f"{name}.json").read_text())
    hint = f"(after a deliberate change of results: {REGEN.format(case=name)})"
    assert rec["overrides"] == golden["overrides"], f"{name}: the golden run changed {hint}"
    pairs = [("summary", rec["summary"], golden["summary"])]
    if "monitors" in golden:
        assert len(rec["monitors"]) == len(golden["monitors"]), f"{name}: rows {hint}"
        pairs += [(f"monitors row {k}", a, b)
                  for k, (a, b) in enumerate(zip(rec["monitors"], golden["monitors"]))]
    for where, got, want in pairs:
        keys = set(want) - set(SKIP)
        assert set(got) - set(SKIP) == keys, f"{name} {where}: keys differ {hint}"
        bad = [f"{k}: {got[k]!r} vs golden {want[k]!r}" for k in sorted(keys)
               if not _close(k, got[k], want[k])]
        assert not bad, f"{name} {where}: " + "; ".join(bad) + f" {hint}"
