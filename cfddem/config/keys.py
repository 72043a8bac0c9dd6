"""Declarative configuration keys and the resolver that validates a user's table against them.

A schema is a nested ``dict`` whose leaves are :class:`Key` objects. :func:`resolve` walks a
user table (from ``case.toml`` or ``--set`` overrides) against it, fills in defaults and raises
:class:`ConfigError` naming the dotted key and the allowed values for anything unknown, of the
wrong type or out of range. Nothing is computed before the whole table has been checked.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import ConfigError  # the configuration family of cfddem.errors
from .renamed import renamed_key_message, renamed_value_message

MAX_MAGNITUDE = 1e20  # a number beyond this in SI units is a slip, whatever the key

_TYPE_NAMES = {float: "a number", int: "an integer", str: "a string", bool: "true/false",
               list: "a list", dict: "a table"}


@dataclass(frozen=True)
class Key:
    """One configuration key.

    Parameters
    ----------
    default : object
        Value used when the key is absent; ``None`` means "required" only if ``required``.
    unit : str
        SI unit, ``"-"`` for dimensionless, ``""`` for names and flags.
    doc : str
        One-line description.
    type : type
        ``float``, ``int``, ``str``, ``bool``, ``list`` or ``dict``. Integers are accepted for
        floats.
    lo, hi : float, optional
        Bounds; ``lo_open`` / ``hi_open`` make them strict.
    choices : tuple, optional
        Allowed values for strings.
    required : bool
        The key must be given (no default).
    nullable : bool
        ``None`` (key absent, no default) is allowed and means "not set / derive it".
    item : Key, optional
        For a list: the key every element is checked against (a list of any length).
    items : tuple of Key, optional
        For a list of fixed length: element i is checked against ``items[i]``.
    fields : dict of str to Key, optional
        For a table: its allowed fields, each checked against its key (none filled in).
    one_of : bool
        For a table with ``fields``: exactly one field must be given (a schedule).
    """

    default: Any
    unit: str
    doc: str
    type: type = float
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple | None = None
    required: bool = False
    nullable: bool = False
    item: Key | None = field(default=None, compare=False)
    items: tuple | None = field(default=None, compare=False)
    fields: dict | None = field(default=None, compare=False)
    one_of: bool = False

    def allowed(self) -> str:
        """Human-readable description of the allowed values."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.items is not None:
            return "a list [" + ", ".join(f"{k.doc}: {k.allowed()}" for k in self.items) + "]"
        if self.item is not None:
            return f"a list of {self.item.allowed()}"
        if self.fields is not None:
            parts = [f"{{{name} = {k.allowed()}}}" for name, k in self.fields.items()]
            return " or ".join(parts) if self.one_of else "a table " + ", ".join(parts)
        parts = [_TYPE_NAMES.get(self.type, self.type.__name__)]
        if self.lo is not None:
            parts.append(("> " if self.lo_open else ">= ") + f"{self.lo:g}")
        if self.hi is not None:
            parts.append(("< " if self.hi_open else "<= ") + f"{self.hi:g}")
        text = " ".join(parts[:1]) + (" " + " and ".join(parts[1:]) if parts[1:] else "")
        if self.unit not in ("", "-"):
            text += f" (unit {self.unit})"
        return text

    def check(self, name: str, value: Any) -> Any:
        """Return the validated (type-normalised) value or raise :class:`ConfigError` (its
        ``key`` is ``name``)."""
        try:
            return self._check(name, value)
        except ConfigError as exc:
            if exc.key is None:
                exc.key = name
            raise

    def _check(self, name: str, value: Any) -> Any:
        if value is None:
            if self.nullable:
                return None
            raise ConfigError(f"{name}: a value is required; allowed: {self.allowed()}")
        t = self.type
        if t is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(f"{name} = {value!r}: wrong type; allowed: {self.allowed()}")
            value = float(value)
            if not math.isfinite(value):
                raise ConfigError(f"{name} = {value!r}: not finite; allowed: {self.allowed()}")
            if abs(value) > MAX_MAGNITUDE and self.hi is None:
                raise ConfigError(f"{name} = {value!r}: absurdly large (no quantity of a case "
                                  f"exceeds {MAX_MAGNITUDE:g} in SI units); allowed: "
                                  f"{self.allowed()}")
        elif t is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigError(f"{name} = {value!r}: wrong type; allowed: {self.allowed()}")
        elif t is bool:
            if not isinstance(value, bool):
                raise ConfigError(f"{name} = {value!r}: wrong type; allowed: {self.allowed()}")
        elif not isinstance(value, t):
            raise ConfigError(f"{name} = {value!r}: wrong type; allowed: {self.allowed()}")
        elif t is list:
            value = self._check_elements(name, value)
        elif t is dict and self.fields is not None:
            value = self._check_fields(name, value)
        if self.choices is not None and value not in self.choices:
            renamed = renamed_value_message(name, value)
            if renamed is not None:
                raise ConfigError(renamed)
            raise ConfigError(f"{name} = {value!r}: unknown value; allowed: {self.allowed()}")
        if self.lo is not None and (value <= self.lo if self.lo_open else value < self.lo):
            raise ConfigError(f"{name} = {value!r}: out of range; allowed: {self.allowed()}")
        if self.hi is not None and (value >= self.hi if self.hi_open else value > self.hi):
            raise ConfigError(f"{name} = {value!r}: out of range; allowed: {self.allowed()}")
        return value


    def _check_elements(self, name: str, value: list) -> list:
        if self.items is not None:
            if len(value) != len(self.items):
                raise ConfigError(f"{name} = {value!r}: {len(value)} element(s), expected "
                                  f"{len(self.items)}; allowed: {self.allowed()}")
            return [k._check(f"{name}[{i}]", v)
                    for i, (k, v) in enumerate(zip(self.items, value, strict=True))]
        if self.item is not None:
            return [self.item._check(f"{name}[{i}]", v) for i, v in enumerate(value)]
        return value

    def _check_fields(self, name: str, value: dict) -> dict:
        unknown = [k for k in value if k not in self.fields]
        if unknown or (self.one_of and len(value) != 1):
            what = f"unknown field {unknown[0]!r}" if unknown else \
                f"{len(value)} fields, expected one"
            raise ConfigError(f"{name} = {value!r}: {what}; allowed: {self.allowed()}")
        return {k: self.fields[k]._check(f"{name}.{k}", v) for k, v in value.items()}


SCHEDULE_FIELDS = {
    "time": Key(None, "s", "every so many simulated seconds", lo=0.0, lo_open=True, hi=1e4),
    "steps": Key(None, "-", "every so many CFD steps", type=int, lo=1, hi=10**9),
}


def schedule_key(default: dict, doc: str) -> Key:
    """A schedule key: ``{time = seconds}`` or ``{steps = n}``
    (:class:`cfddem.io.schedule.Schedule`)."""
    return Key(default, "", doc, type=dict, fields=SCHEDULE_FIELDS, one_of=True)


def _unknown(name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name.rsplit(".", 1)[-1], known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"{name}: unknown key{hint}; allowed keys here: {', '.join(sorted(known))}"


def resolve(user: dict, schema: dict, prefix: str = "", root: dict | None = None) -> dict:
    """Validate ``user`` against ``schema`` and return a new table with defaults filled in.
    (``root``: the whole schema, when ``schema`` is one of its sections.)

    Raises
    ------
    ConfigError
        For an unknown key, a wrong type or an out-of-range value, naming the dotted key; for
        an old spelling of a renamed key (:mod:`cfddem.config.renamed`), naming the new key.
    """
    root = schema if root is None else root
    if not isinstance(user, dict):
        raise ConfigError(f"{prefix.rstrip('.') or 'case'}: expected a table, got {user!r}",
                          key=prefix.rstrip(".") or None)
    for name, value in user.items():
        if name not in schema:
            renamed = renamed_key_message(prefix + name, value, root)
            raise ConfigError(renamed or _unknown(prefix + name, list(schema)),
                              key=prefix + name)
    out = {}
    for name, spec in schema.items():
        dotted = prefix + name
        if isinstance(spec, dict):
            out[name] = resolve(user.get(name, {}), spec, dotted + ".", root)
        else:
            if name in user:
                out[name] = spec.check(dotted, user[name])
            elif spec.required:
                raise ConfigError(f"{dotted}: missing required key; allowed: {spec.allowed()}",
                                  key=dotted)
            else:
                out[name] = spec.check(dotted, spec.default) if spec.default is not None \
                    else spec.check(dotted, None)
    return out


def parse_override(text: str) -> tuple[list[str], Any]:
    """Parse one ``--set section.key=value`` override; the value is read as a TOML value
    (numbers, booleans, quoted or bare strings, lists)."""
    import tomllib

    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected section.key=value")
    path, raw = text.split("=", 1)
    keys = [k.strip() for k in path.strip().split(".") if k.strip()]
    if not keys:
        raise ConfigError(f"--set {text!r}: empty key")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()  # a bare word: a string such as a model name
    return keys, value


def apply_overrides(user: dict, overrides: list[str]) -> dict:
    """Return a copy of ``user`` with each ``section.key=value`` override applied."""
    import copy

    out = copy.deepcopy(user)
    for text in overrides:
        keys, value = parse_override(text)
        node = out
        for k in keys[:-1]:
            node = node.setdefault(k, {})
            if not isinstance(node, dict):
                raise ConfigError(f"--set {text!r}: {k} is not a table")
        node[keys[-1]] = value
    return out


def set_keys(user: dict, values: dict) -> dict:
    """Return a copy of ``user`` with each dotted key of ``values`` set to its (Python)
    value, as :func:`apply_overrides` sets ``--set`` strings."""
    out = apply_overrides(user, [])
    for dotted, value in values.items():
        keys = [k for k in dotted.split(".") if k]
        if not keys:
            raise ConfigError(f"{dotted!r}: empty key")
        node = out
        for k in keys[:-1]:
            node = node.setdefault(k, {})
            if not isinstance(node, dict):
                raise ConfigError(f"{dotted}: {k} is not a table", key=dotted)
        node[keys[-1]] = value
    return out
