"""The golden comparison itself (tests/golden/compare.py), on the committed settling-sphere
record: round-off below the floors passes (the value another CPU gave), a physical change at
the size a real change of code makes fails, and so does a changed count."""

import copy
import json

import pytest

from tests.golden.compare import compare_with_golden
from tests.golden.runs import GOLDEN_DIR

GOLDEN = json.loads((GOLDEN_DIR / "settling_sphere.json").read_text())


def _with(row: int, key: str, value: float) -> dict:
    rec = copy.deepcopy(GOLDEN)
    rec["monitors"][row][key] = value
    return rec


def test_round_off_of_another_cpu_passes():
    # an AMD EPYC run of this record (issue 22): residual_u 5.384571661e-15 against the
    # golden 5.384581318e-15, both a few eps, i.e. round-off
    assert GOLDEN["monitors"][1]["residual_u"] == 5.384581318e-15
    compare_with_golden(_with(1, "residual_u", 5.384571661e-15))
    compare_with_golden(_with(1, "continuity", 1e-13))


@pytest.mark.parametrize("row, key, factor", [
    (2, "dp_bed", 1e-6),          # 1e-6 of the hydrostatic 4.5 Pa: a changed coefficient
    (3, "kinetic_energy", 1e-7),  # of the sphere's kinetic energy
    (1, "residual_v", 1e-2),      # 3.4e-10 is above the floor: 1 % is a changed iteration
])
def test_changes_beyond_round_off_fail(row, key, factor):
    scale = max(abs(r[key]) for r in GOLDEN["monitors"])
    want = GOLDEN["monitors"][row][key]
    with pytest.raises(AssertionError, match=key):
        compare_with_golden(_with(row, key, want + factor * (scale if key == "dp_bed" else want)))


def test_changed_count_fails():
    with pytest.raises(AssertionError, match="gas_iterations"):
        compare_with_golden(_with(1, "gas_iterations", GOLDEN["monitors"][1]["gas_iterations"] + 1))
