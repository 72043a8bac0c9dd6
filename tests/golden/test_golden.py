"""Golden regression of the shipped cases that are not bed runs (the bed cases are compared in
tests/cases/test_shipped_cases.py, in the run that also checks their outputs): a refactor
that changes their results fails here. Regenerate deliberately with
``PYTHONPATH=. python -m tests.golden.regen <case>``; this test never writes a golden file."""

import pytest

from tests.golden.compare import compare_with_golden
from tests.golden.runs import CASES, GOLDEN_DIR, run_case, scene_of


def test_every_shipped_case_has_a_golden_file():
    assert CASES and all((GOLDEN_DIR / f"{name}.json").is_file() for name in CASES)


@pytest.mark.parametrize("name", [c for c in CASES if scene_of(c) != "bed"])
def test_case_matches_golden(name, tmp_path):
    rec, _ = run_case(name, tmp_path)
    compare_with_golden(rec)
