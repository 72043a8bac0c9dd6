"""Keys and values renamed for one vocabulary across scenes (issue 27), and the message that
names the new spelling when a case still uses an old one.

Each old spelling is refused (a ConfigError naming the new key), never translated: a case
file says one thing in one way. A hint is given only where the new key exists in the schema
being resolved, so an old pair-scene key in a bed case is reported as unknown there.
"""

from __future__ import annotations

RENAMED_KEYS = {
    # the pair scene's sections, spelt as the bed scene spells the same things
    "particle.material": "particles.material",
    "particle.diameter": "particles.diameter",
    "particle.diameter2": "particles.diameter2",
    "particle.wall": "particles.wall",
    "particle.rho_p": "particles.rho_p",
    "particle.roughness_over_r": "particles.roughness_over_r",
    "particle.hamaker": "near_contact.hamaker",
    "fluid.name": "gas.fluid",
    "fluid.mu": "gas.mu",
    "fluid.rho_f": "gas.rho",
    "fluid.l0": "gas.l0",
    "collision.h0": "near_contact.h0",
    "collision.h0_over_r": "near_contact.h0_over_r",
    "collision.hmin": "near_contact.h_min",
    "collision.hmin_over_r": "near_contact.h_min_over_r",
    "model.law": "near_contact.law",
    "model.vdw": "near_contact.van_der_waals",
    "dem.scheme": "near_contact.scheme",
    # the bed scene: every output schedule is output.<writer>_every
    "passages.write_every": "output.passages_every",
    "agglomerates.every": "output.agglomerates_every",
    # the shipped settled bed, apart from bed.method = 'positions' (bed.positions_file)
    "bed.file": "bed.settled_file",
}
"""Old dotted key -> new dotted key."""

RENAMED_VALUES = {
    ("bed.method", "file"): "positions",
}
"""(dotted key, old value) -> new value."""


def _has(schema: dict, dotted: str) -> bool:
    node = schema
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def _leaves(table, prefix: str):
    if isinstance(table, dict):
        for k, v in table.items():
            yield from _leaves(v, f"{prefix}.{k}")
    else:
        yield prefix


def renamed_key_message(dotted: str, value, root: dict) -> str | None:
    """The message for an unknown key ``dotted`` (holding ``value``) that is an old spelling
    of a key of the schema ``root``, else None. For an old section (``[fluid]``) the first
    key set in it names its new spelling."""
    for old in (dotted, *_leaves(value, dotted)):
        new = RENAMED_KEYS.get(old)
        if new is not None and _has(root, new):
            return (f"{old}: renamed; write {new} (the old spelling is no longer read; "
                    "README: renamed keys)")
    return None


def renamed_value_message(dotted: str, value) -> str | None:
    """The message for a value of ``dotted`` that is an old spelling, else None."""
    new = RENAMED_VALUES.get((dotted, value)) if isinstance(value, str) else None
    if new is None:
        return None
    return (f"{dotted} = {value!r}: renamed; write {dotted} = {new!r} (README: renamed keys)")
