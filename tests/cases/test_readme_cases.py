"""README.md's table of shipped cases agrees with the case files: every case folder is in it,
and each 'at N u_mf' equals the case's inlet velocity over cfddem's own Wen & Yu u_mf, to the
digits the README gives."""

import re
from pathlib import Path

import pytest

from cfddem.bed import build
from cfddem.bed.schema import SCHEMA
from cfddem.case import Case
from cfddem.config.typed import typed

ROOT = Path(__file__).parents[2]


def _table() -> dict:
    text = (ROOT / "README.md").read_text()
    block = text.split("Shipped cases (")[1].split("\n\n")[1]
    rows = re.finditer(r"^\| `(\w+)` \| (.*) \|$", block, re.MULTILINE)
    return {m.group(1): m.group(2) for m in rows}


def test_every_shipped_case_is_in_the_readme_table():
    assert set(_table()) == {p.parent.name for p in ROOT.glob("cases/*/case.toml")}


@pytest.mark.parametrize("name", [n for n, row in _table().items()
                                  if re.search(r"at [\d.]+ u_mf", row)])
def test_readme_inlet_over_u_mf_is_the_case_files(name):
    stated = re.search(r"at ([\d.]+) u_mf", _table()[name]).group(1)
    config = Case.load(ROOT / "cases" / name).config
    ratio = config["inlet"]["velocity"] / build.physics(typed(config, SCHEMA)).u_mf_wen_yu
    digits = len(stated.split(".")[1]) if "." in stated else 0
    assert round(ratio, digits) == float(stated), (name, ratio)
