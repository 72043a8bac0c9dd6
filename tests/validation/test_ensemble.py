"""validation/coupled/ensemble.py: the ensemble statistics against hand values and a table of
Student's t, and the claim that seed 1 reuses the shipped bed while other seeds settle their
own (the stored hash of the committed initial_bed.npz)."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from cfddem.bed.initial import bed_hash
from cfddem.bed.schema import SCHEMA
from cfddem.config.typed import typed
from cfddem.scenes import load_case

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("ensemble_validation",
                                               ROOT / "validation" / "coupled" / "ensemble.py")
ens = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ens)


def test_stats_against_hand_values():
    s = ens.stats([1.0, 2.0, 3.0, 4.0, 5.0, None])  # None: a realisation without the figure
    assert s["n"] == 5
    assert s["mean"] == 3.0
    assert s["sd"] == pytest.approx(math.sqrt(2.5), rel=1e-15)
    assert s["se"] == pytest.approx(math.sqrt(2.5 / 5), rel=1e-14, abs=0)  # 3 roundings
    # t_{0.975, 4} = 2.776 (printed tables, e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2)
    assert s["ci95"] == pytest.approx(2.776 * math.sqrt(0.5), rel=2e-4)
    assert (s["min"], s["max"]) == (1.0, 5.0)


def test_stats_of_one_and_of_none():
    assert ens.stats([2.0])["sd"] is None and ens.stats([2.0])["mean"] == 2.0
    assert ens.stats([None])["n"] == 0


def test_judge_mean_interval_and_count():
    errs = [0.02, -0.01, 0.04, 0.005, 0.015]  # mean 0.014, sd 0.0186
    j = ens.judge(errs, 0.03)
    assert j["mean"] == pytest.approx(0.014)
    assert j["pass"] is True
    half = 2.776 * np.std(errs, ddof=1) / math.sqrt(5)
    assert j["ci95"] == pytest.approx(half, rel=2e-4)
    assert j["pass_ci95"] is False and 0.014 + half > 0.03  # 0.014 + 0.023
    assert j["realisations_passing"] == 4 and j["realisations"] == 5
    assert ens.judge([0.05, 0.04], 0.03)["pass"] is False


@pytest.mark.parametrize("case", ["min_fluidization", "bubbling_bed"])
def test_seed_one_is_the_shipped_bed_and_other_seeds_are_not(case):
    shipped = str(np.load(ROOT / "cases" / case / "initial_bed.npz")["hash"])
    hashes = []
    for seed in (1, 2, 3):
        cfg = load_case(ROOT / "cases" / case, [f"{ens.SEED_KEY}={seed}"])[3]
        hashes.append(bed_hash(typed(cfg, SCHEMA)))
    assert hashes[0] == shipped
    assert len(set(hashes)) == 3  # every other seed: a bed of its own
