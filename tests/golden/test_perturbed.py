"""The golden tolerances against another machine's rounding, checked on this one: every
shipped case, started a few ulps away from its golden run (tests.golden.runs.perturb_case:
shipped bed positions, a placed bed's height, the pair's impact velocity, each moved by up to
4 ulps), must still pass the golden comparison. A tolerance tighter than what rounding alone
moves fails here, not first on a user's CPU."""

import pytest

from tests.golden.compare import compare_with_golden
from tests.golden.runs import CASES, run_case


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_perturbed_start_matches_golden(name, tmp_path):
    rec, _ = run_case(name, tmp_path, perturb=1)
    compare_with_golden(rec)
