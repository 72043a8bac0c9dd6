"""Every registered sub-model is reachable from a case file and runs: for each choice of each
registry (cfddem.physics.submodels) a small bed case is checked (``cfddem check``) and run for
two CFD steps, and every near-contact law and scheme is evaluated by the pair scene. The keys
a choice needs are the ones its registry entry declares (``Param.key``), so a model whose
parameter no case key can set fails here, naming it."""

import math
import tomllib

import pytest

from cfddem.bed import scene as bed_scene
from cfddem.bed.schema import SCHEMA as BED
from cfddem.cli import main as cli
from cfddem.config.keys import apply_overrides, resolve
from cfddem.pair import scene as pair_scene
from cfddem.physics.submodels import CONTACT_KINDS, DRAG_LAWS, LAW_IDS, REGISTRIES, SCHEME_IDS

BASE = {  # 40 FCC particles, 60 um, in a slab 3 diameters deep: seconds per run
    "case": {"scene": "bed"},
    "domain": {"width": 6e-4, "height": 2.4e-3, "depth": 1.8e-4, "nx": 4, "ny": 16},
    "particles": {"material": "fcc", "diameter": 6e-5, "count": 40, "young": 1e5},
    "bed": {"settle_time": 2e-3, "insert_fill": 0.2, "cache": False},
    "near_contact": {"law": "none", "van_der_waals": False},
    "contact": {"impact_velocity": 0.05, "max_overlap": 0.2},
    "inlet": {"velocity": 0.01},
    "run": {"end_time": 2e-4, "dt_cfd": 1e-4, "progress": False},
    "output": {"vtk": False, "snapshot": False},
}
POSITIVE = {"contact.kn_linear": 3.0, "particles.rolling_friction": 0.05}
"""A value for each parameter a model needs > 0 and whose default means 'not set'."""
CASE_KEY = {"normal": "contact.normal", "tangential": "contact.tangential",
            "rolling": "contact.rolling", "near_law": "near_contact.law",
            "near_scheme": "near_contact.scheme", "drag": "coupling.drag"}
"""The bed key that chooses a model of each kind (damping has one model and no key)."""


def _has(schema, dotted):
    sec, key = dotted.split(".")
    return key in schema.get(sec, {})


def _choices():
    out = []
    for kind, reg in REGISTRIES.items():
        for entry in reg.entries():
            out.append(pytest.param(kind, entry, id=f"{kind}={entry.name}"))
    return out


@pytest.mark.parametrize("kind, entry", _choices())
def test_every_parameter_has_a_case_key(kind, entry):
    for p in entry.params:
        assert p.key and _has(BED, p.key), f"{kind} = {entry.name!r}: {p.name} has no case key"
        sec, key = p.key.split(".")
        assert BED[sec][key].unit == p.unit, p.key
        if p.default is not None:  # a one-model parameter: its key takes the registry default
            assert BED[sec][key].default == p.default, p.key


def _overrides(kind, entry):
    sets = {}
    if kind in CASE_KEY:
        sets[CASE_KEY[kind]] = entry.name
    if kind == "near_scheme":
        sets["near_contact.law"] = "k1"
    for p in entry.params:
        if p.positive and p.default is not None:
            sets[p.key] = POSITIVE[p.key]
    return [f"{k}={v!r}".replace("'", '"') for k, v in sets.items()]


@pytest.mark.parametrize("kind, entry", _choices())
def test_every_choice_checks_and_runs_two_steps(kind, entry, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("CFDDEM_CACHE_DIR", str(tmp_path / "cache"))
    case = tmp_path / "case"
    case.mkdir()
    lines = []
    for sec, table in BASE.items():
        lines.append(f"[{sec}]")
        lines += [f"{k} = {v!r}".replace("'", '"').replace("False", "false")
                  .replace("True", "true") for k, v in table.items()]
    (case / "case.toml").write_text("\n".join(lines) + "\n")
    sets = _overrides(kind, entry)
    argv = ["check", str(case)] + [a for s in sets for a in ("--set", s)]
    assert cli(argv) == 0, capsys.readouterr().err
    config = resolve(apply_overrides(tomllib.loads((case / "case.toml").read_text()), sets),
                     BED)
    summary = bed_scene.run(case, config, tmp_path / "out")
    assert summary["status"] == "completed" and summary["steps"] == 2, summary
    assert math.isfinite(summary["final_dp_bed"])


@pytest.mark.parametrize("law", ["auto", *LAW_IDS])
def test_every_law_evaluates_in_the_pair_scene(law):
    config = resolve({"case": {"scene": "pair"}, "near_contact": {"law": law}}, pair_scene.SCHEMA)
    summary = pair_scene.evaluate(config)
    assert summary["law"] == (summary["regime"]["paper_law"] if law == "auto" else law)
    assert 0.0 <= summary["exact"]["e"] <= 1.0


def test_the_kinds_with_a_case_key_are_the_registries_with_choices():
    assert set(CASE_KEY) | {"damping"} == set(REGISTRIES)
    assert len(CONTACT_KINDS["damping"]) == 1
    assert SCHEME_IDS and DRAG_LAWS  # non-empty registries are walked above
