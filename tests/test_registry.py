"""The sub-model registries (cfddem.physics.submodels) and what is derived from them.

Every registered model must be reachable by name from the case-file schemas and the CLI, its
id must select its own branch in the kernels (checked against the formulas written out here,
not against the kernels themselves), an unknown id must not fall back to another model, and a
new entry must be accepted or refused by the same rules as the shipped ones.
"""

import math

import numpy as np
import pytest

from cfddem.bed.schema import SCHEMA as BED
from cfddem.cli import build_parser
from cfddem.dem.model import ContactModel, NearContact, SolidMaterial
from cfddem.dem.timestep import time_step_limits
from cfddem.pair.scene import SCHEMA as PAIR
from cfddem.physics import contact, drag, near_contact
from cfddem.physics.submodels import (
    CONTACT_KINDS,
    DRAG_LAWS,
    LAW_IDS,
    NORMAL_IDS,
    REGISTRIES,
    ROLLING_IDS,
    SCHEME_IDS,
    TANGENTIAL_IDS,
    Param,
    SubModel,
)


def _choices(option: str):
    parser = build_parser()
    pair = parser._subparsers._group_actions[0].choices["pair"]
    return next(a for a in pair._actions if option in a.option_strings).choices


def test_every_entry_is_a_schema_and_cli_choice():
    assert BED["contact"]["normal"].choices == tuple(NORMAL_IDS)
    assert BED["contact"]["tangential"].choices == tuple(TANGENTIAL_IDS)
    assert BED["contact"]["rolling"].choices == tuple(ROLLING_IDS)
    assert BED["near_contact"]["law"].choices == ("auto",) + tuple(LAW_IDS)
    assert BED["near_contact"]["scheme"].choices == tuple(SCHEME_IDS)
    assert BED["coupling"]["drag"].choices == tuple(DRAG_LAWS)
    assert PAIR["near_contact"]["law"].choices == ("auto",) + tuple(LAW_IDS)
    assert PAIR["near_contact"]["scheme"].choices == tuple(SCHEME_IDS)
    assert tuple(_choices("--dem-scheme")) == tuple(SCHEME_IDS)
    assert _choices("--law") is None or tuple(_choices("--law")) == ("auto",) + tuple(LAW_IDS)


@pytest.mark.parametrize("kind", sorted(REGISTRIES))
def test_ids_unique_and_declarations_valid(kind):
    from cfddem.dem import layout

    reg = REGISTRIES[kind]
    ids = [e.id for e in reg.entries()]
    assert len(set(ids)) == len(ids)
    for e in reg.entries():
        assert reg.name_of(e.id) == e.name and e.kind == reg.kind
        for col in e.history:
            assert isinstance(getattr(layout, col), int), col
        for p in e.params:
            assert p.unit, (e.name, p.name)


def test_registry_refuses_bad_entries():
    toy = SubModel("normal", "toy", NORMAL_IDS.next_id(), "toy law",
                   params=(Param("k_toy", "N/m", "stiffness", default=0.0, positive=True),))
    reg = NORMAL_IDS.with_entry(toy)
    assert reg["toy"] == max(NORMAL_IDS.values()) + 1 and "toy" not in NORMAL_IDS
    with pytest.raises(ValueError, match="'hertz'.*taken|taken by 'hertz'"):
        NORMAL_IDS.with_entry(SubModel("normal", "toy", NORMAL_IDS["hertz"], "clash"))
    with pytest.raises(ValueError, match="twice"):
        NORMAL_IDS.with_entry(SubModel("normal", "hertz", 99, "again"))
    with pytest.raises(ValueError, match="not normal"):
        NORMAL_IDS.with_entry(SubModel("drag", "toy", 99, "wrong kind"))
    with pytest.raises(ValueError, match="reach"):
        NORMAL_IDS.with_entry(SubModel("normal", "toy", 99, "toy", reach="far"))
    with pytest.raises(ValueError, match="normal = 'toy'.*allowed: hertz, linear"):
        NORMAL_IDS.entry("toy")
    with pytest.raises(ValueError, match="drag id 17"):
        DRAG_LAWS.name_of(17)


def _normal_by_formula(name, y, g, e, kn, ratio, delta, r_eff, m_eff):
    """(k_n, gamma_n, k_t, gamma_t) written out from the cited formulas (contact.py docstring)."""
    le = math.log(e)
    beta = -le / math.sqrt(le * le + math.pi ** 2)
    if name == "hertz":
        s_n = 2.0 * y * math.sqrt(r_eff * delta)
        s_t = 8.0 * g * math.sqrt(r_eff * delta)
        g_n = 2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(s_n * m_eff)
        return 4.0 / 3.0 * y * math.sqrt(r_eff * delta), g_n, s_t, \
            2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(s_t * m_eff)
    return kn, 2.0 * math.sqrt(m_eff * kn) * beta, ratio * kn, 0.0


@pytest.mark.parametrize("name", list(NORMAL_IDS))
def test_normal_id_selects_its_law(name):
    row = contact.pair_params(1e7, 0.3, 2e7, 0.25, 0.7, 0.3, kn_linear=800.0, kt_ratio=0.4)
    y, g = contact.effective_moduli(1e7, 0.3, 2e7, 0.25)
    args = (row[contact.P_YEFF], row[contact.P_GEFF], row[contact.P_BETA],
            row[contact.P_KN_LIN], row[contact.P_KT_RATIO], row[contact.P_DAMP_LIN],
            row[contact.P_DAMP_T], 1e-6, 2e-4, 3e-6)
    got = contact.normal_coeffs(NORMAL_IDS[name], *args)
    want = _normal_by_formula(name, y, g, 0.7, 800.0, 0.4, 1e-6, 2e-4, 3e-6)
    assert np.allclose(got, want, rtol=1e-12, atol=0.0)


def test_unknown_ids_fall_back_to_nothing():
    """The dispatch itself (``py_func``: the branches on the id; no new numba compilation in
    a process where an earlier test may have changed NUMBA_NUM_THREADS)."""
    bad = 1 + max(max(r.values()) for r in REGISTRIES.values())
    assert contact.normal_coeffs.py_func(bad, 1e7, 4e6, 0.2, 1e3, 0.3, 0.2, 1.0, 1e-6, 1e-4,
                                         1e-6) == (0.0, 0.0, 0.0, 0.0)
    assert contact.coulomb_tangential.py_func(bad, 0.3, 1e3, 0.0, 1.0, 1e-6, 0.0, 0.0, 1.0,
                                              0.0, 0.0) == (0.0,) * 6
    assert contact.rolling_torque.py_func(bad, 0.1, 1.0, 1e-4, 1.0, 0.0, 0.0) == (0.0,) * 3
    assert near_contact.lub_ghat.py_func(bad, 0.1, 0.0, near_contact.EMPTY_TABLE) == 0.0
    # drag: NaN (the coupler turns it into NonFiniteDrag), not the last law of the chain
    assert math.isnan(drag.drag_beta_p.py_func(bad, 0.5, 1.0, 1e-3, 1.2, 1.8e-5))
    for name, law in DRAG_LAWS.items():
        assert math.isfinite(drag.drag_beta_p(law, 0.5, 1.0, 1e-3, 1.2, 1.8e-5)), name


@pytest.mark.parametrize("name", list(NORMAL_IDS))
def test_time_step_limits_follow_the_registry(name):
    kw = {"kn_linear": 800.0} if name == "linear" else {}
    model = ContactModel([SolidMaterial(1e7, 0.3)], 0.7, 0.3, normal=name, **kw)
    limits = time_step_limits(model, np.full(2, 1e-3), np.full(2, 1e-5), 1.0)
    declared = set(NORMAL_IDS.entry(name).limits) | {"damping"}
    assert set(limits) == declared
    assert all(v > 0.0 and math.isfinite(v) for v in limits.values())


def test_only_the_explicit_scheme_has_a_lubrication_limit():
    for scheme in SCHEME_IDS:
        nc = NearContact(law="classical", mu=1.8e-5, h_min=1e-6, scheme=scheme)
        model = ContactModel([SolidMaterial(1e7, 0.3)], 0.7, 0.3, near_contact=nc)
        limits = time_step_limits(model, np.full(2, 1e-4), np.full(2, 1e-8), 1.0)
        assert ("lubrication" in limits) == ("lubrication" in SCHEME_IDS.entry(scheme).limits)


@pytest.mark.parametrize("kind", sorted(CONTACT_KINDS))
def test_parameters_of_models_not_chosen_are_refused(kind):
    """Each declared parameter with a 'not set' default is refused, naming the model that
    reads it, when another model of its kind is chosen."""
    reg = CONTACT_KINDS[kind]
    for owner in reg.entries():
        for p in owner.params:
            if p.default is None:
                continue
            for other in reg.entries():
                if p in other.params:
                    continue
                kw = {kind: other.name, p.name: p.default + 1.0}
                if kind == "normal" and other.name == "linear":
                    kw["kn_linear"] = kw.get("kn_linear", 800.0)
                with pytest.raises(ValueError, match=f"{p.key or p.name} is a parameter of "
                                                     f"{kind} = '{owner.name}'"):
                    _model(**kw)


def _model(**kw):
    e = kw.pop("restitution", 0.7)
    mu = kw.pop("friction", 0.3)
    return ContactModel([SolidMaterial(1e7, 0.3)], e, mu, **kw)
