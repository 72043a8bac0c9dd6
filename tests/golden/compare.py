"""Compare a golden record (tests/golden/runs.py) with the committed tests/golden/<case>.json.

Every compared number is either physics or round-off, and is compared as such:

- **Physics** (monitors such as the pressure drop, bed height, kinetic energy, overlap, void
  fraction; the pair's restitution and critical numbers): ``|got - want| <= RTOL * scale``,
  where the scale is the key's own size in the golden file (the largest magnitude of the key
  over its rows) or, for keys that are parts of one balance, the largest of the group
  (``GROUPS``: the bed pressure drop and the wall supports are all force per bed area, and a
  wall support that is zero up to round-off is measured against the bed's weight, not
  against itself; the pair DEM's error ``e_DEM - e`` against e). A quantity near zero is so
  compared at the precision of its scale, not of its own last digits.
- **Round-off** (``FLOOR``: the SIMPLE residuals and the continuity residual, each normalised,
  dimensionless): at or below the floor, any two values are equal (their last digits are the
  CPU's vector paths and libm, not the code); above it, within ``RTOL_RESIDUAL``. The floors
  follow from the quantities' scale: a momentum residual is sum |a u - b| / (sum a_P U), and
  each row's |a u - b| is computed with an error of about eps sum |a_ij u_j| ~ eps a_P U, so a
  field solved to round-off reads a few eps (1e-15); floor 1e-13, 450 eps. The continuity
  residual sums one such error per cell (2,700 cells in goldschmidt: 6e-13): floor 1e-12.
- **Counts** (``EXACT``: iterations, clipped cells, passages, steps, the pair's contact and
  escape flags and regime) must be equal.

Measured (``PYTHONPATH=. python -m tests.golden.spread --seeds 3``: every case started 3 times
from points moved by up to 4 ulps, tests.golden.runs.perturb_case; tests/golden/README.md has
the table): the physical keys moved by at most 2.3e-10 of their scale (cohesive_bed's kinetic
energy: one unit in the 10th digit that monitors.csv keeps; the pair DEM's e_DEM 8.3e-11 after
600,000 steps, settling_sphere's pressure drop 1.0e-13 of the hydrostatic 4.5 Pa), so
RTOL = 1e-8 is 44x the largest and 10x a flip of the CSV's last digit, while a change of a
model, a coefficient or an order of operations beyond round-off moves them by far more. The
residuals moved by at most 1.0e-16 absolute (2e-6 .. 0.05 relative where they are 5e-15) and
the continuity residual, round-off throughout (1e-25 .. 1e-14), by at most 4.8e-15: both
within their floors by 1,000x and 200x. Counts never changed. The perturbed runs are in the
default suite (tests/golden/test_perturbed.py), so a tolerance too tight for another machine
fails here first. Wall times are not compared.
"""

from __future__ import annotations

import json
import math

from tests.golden.runs import GOLDEN_DIR

RTOL = 1e-8
RTOL_RESIDUAL = 1e-6
FLOOR = {"residual_u": 1e-13, "residual_v": 1e-13, "continuity": 1e-12}
EXACT = ("gas_iterations", "clipped_cells", "steps", "n_particles", "passages", "dem.steps",
         "dem.touched", "exact.contact", "exact.escape", "regime.case", "regime.slip",
         "regime.vdw")
GROUPS = {"dp_bed": "force per bed area", "wall_side_support": "force per bed area",
          "wall_floor_support": "force per bed area", "dem.e_error": "exact.e"}
"""Keys measured against a shared scale: the group's largest magnitude over the golden rows
(a group named after a key: that key's)."""
REGEN = "PYTHONPATH=. python -m tests.golden.regen {case}"


def _rows(golden: dict) -> list[dict]:
    return [golden["summary"], *golden.get("monitors", [])]


def scales(golden: dict) -> dict[str, float]:
    """The scale of every key of a golden record: its largest magnitude over the rows, or its
    group's (``GROUPS``)."""
    own: dict[str, float] = {}
    for row in _rows(golden):
        for k, v in row.items():
            own[k] = max(own.get(k, 0.0), abs(v))
    group: dict[str, float] = {}
    for k, g in GROUPS.items():
        if k in own:
            group[g] = max(group.get(g, 0.0), own[k], own.get(g, 0.0))
    return {k: group.get(GROUPS.get(k), own[k]) for k in own}


def tolerance(key: str, scale: dict[str, float]) -> tuple[float, float]:
    """``(rtol, atol)`` of ``key``: ``|got - want| <= max(rtol |want|, atol)``."""
    if key in EXACT:
        return 0.0, 0.0
    if key in FLOOR:
        return RTOL_RESIDUAL, FLOOR[key]
    return 0.0, RTOL * scale[key]


def _allowed(key: str, want: float, scale: dict[str, float]) -> float:
    rtol, atol = tolerance(key, scale)
    return max(rtol * abs(want), atol)


def _close(key: str, got: float, want: float, scale: dict[str, float]) -> bool:
    return got == want or abs(got - want) <= _allowed(key, want, scale)


def compare_with_golden(rec: dict) -> None:
    """Assert that ``rec`` matches its golden file; the message names the case, row, key and
    both values, and how to regenerate after a deliberate change."""
    name = rec["case"]
    golden = json.loads((GOLDEN_DIR / f"{name}.json").read_text())
    hint = f"(after a deliberate change of results: {REGEN.format(case=name)})"
    assert rec["overrides"] == golden["overrides"], f"{name}: the golden run changed {hint}"
    scale = scales(golden)
    pairs = [("summary", rec["summary"], golden["summary"])]
    if "monitors" in golden:
        assert len(rec["monitors"]) == len(golden["monitors"]), f"{name}: rows {hint}"
        pairs += [(f"monitors row {k}", a, b)
                  for k, (a, b) in enumerate(zip(rec["monitors"], golden["monitors"]))]
    for where, got, want in pairs:
        assert set(got) == set(want), f"{name} {where}: keys differ {hint}"
        bad = [f"{k}: {got[k]!r} vs golden {want[k]!r} (allowed {_allowed(k, want[k], scale):.3g})"
               for k in sorted(want)
               if not (math.isfinite(got[k]) and _close(k, got[k], want[k], scale))]
        assert not bad, f"{name} {where}: " + "; ".join(bad) + f" {hint}"
