"""Renamed keys (cfddem.config.renamed): every old spelling is refused, naming the new key, in
a case file and in a --set override; the new keys exist in a scene's schema."""

import pytest

from cfddem.bed.schema import SCHEMA as BED
from cfddem.config import ConfigError
from cfddem.config.keys import apply_overrides, resolve
from cfddem.config.renamed import RENAMED_KEYS, RENAMED_VALUES
from cfddem.pair.scene import SCHEMA as PAIR

SCENES = {"bed": BED, "pair": PAIR}


def _has(schema, dotted):
    node = schema
    for part in dotted.split("."):
        if part not in node:
            return False
        node = node[part]
    return True


def _scene_of(new):
    return [name for name, schema in SCENES.items() if _has(schema, new)]


@pytest.mark.parametrize("old,new", sorted(RENAMED_KEYS.items()))
def test_an_old_key_is_refused_naming_the_new_one(old, new):
    scenes = _scene_of(new)
    assert scenes, f"{new}: in no scene's schema"
    for scene in scenes:
        assert not _has(SCENES[scene], old), f"{old} is still a key of the {scene} scene"
        default = SCENES[scene]
        for part in new.split("."):
            default = default[part]
        raw = apply_overrides({"case": {"scene": scene}}, [])
        sec, key = old.split(".")
        raw.setdefault(sec, {})[key] = default.default
        with pytest.raises(ConfigError, match=f"{old}: renamed; write {new}") as exc:
            resolve(raw, SCENES[scene])
        assert exc.value.key is not None


@pytest.mark.parametrize("dotted_old,new", sorted(RENAMED_VALUES.items()))
def test_an_old_value_is_refused_naming_the_new_one(dotted_old, new):
    dotted, old = dotted_old
    assert new in BED[dotted.split(".")[0]][dotted.split(".")[1]].choices
    raw = apply_overrides({"case": {"scene": "bed"}}, [f"{dotted}={old!r}".replace("'", '"')])
    with pytest.raises(ConfigError, match=f"write {dotted} = '{new}'"):
        resolve(raw, BED)


def test_an_old_pair_key_in_a_bed_case_is_only_unknown():
    """particle.wall became particles.wall, a pair-only key: a bed case gets no hint to it."""
    with pytest.raises(ConfigError, match="unknown key") as exc:
        resolve({"particle": {"wall": True}}, BED)
    assert "renamed" not in str(exc.value)
