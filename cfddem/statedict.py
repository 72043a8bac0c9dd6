"""Declared state for exact restarts (no heavy imports).

A class whose objects are checkpointed lists its state explicitly (after Oceananigans'
``Checkpointer``, which names the properties it saves): ``STATE`` holds the names of the
attributes that evolve and are saved, ``REBUILT`` the names of the attributes of the same kinds
(arrays, numbers, strings, lists of arrays) that a restart rebuilds from the configuration,
and ``STATE_CHILDREN`` the attributes holding objects with their own declarations (the DEM's
``state`` and ``nlist``). :func:`declared_state` saves exactly ``STATE`` and refuses an
attribute declared in neither list, so that state added later cannot be left out of a
checkpoint unnoticed; :func:`load_declared_state` refuses a saved state whose names are not
this code's (:class:`StateFormatError`). The names are part of the checkpoint format
(``cfddem.io.checkpoint.FORMAT``): changing them means raising the format version.

:func:`encode` / :func:`decode` turn a nested state dict into ``{flat name: array}`` plus a
JSON text of everything else, and back, for ``numpy.savez`` (no pickle: floats go through
JSON's repr, which round-trips a float64 exactly, NaN and inf included).
"""

from __future__ import annotations

import json
import numbers

import numpy as np

from .errors import ConfigError


class StateFormatError(ConfigError):
    """A checkpoint's state names differ from the names this code declares."""


def _is_state(v) -> bool:
    if isinstance(v, np.ndarray):
        return True
    if isinstance(v, (bool, numbers.Number, np.generic, str)):
        return True
    return isinstance(v, (list, tuple)) and all(isinstance(x, np.ndarray) for x in v)


def _copy(v):
    if isinstance(v, np.ndarray):
        return v.copy(order="K")
    if isinstance(v, (list, tuple)):
        return type(v)(x.copy(order="K") for x in v)
    return v


def undeclared(obj) -> list[str]:
    """Attributes of ``obj`` that look like state (arrays, numbers, strings, lists of arrays)
    but are in neither ``STATE`` nor ``REBUILT`` of its class."""
    cls = type(obj)
    known = set(cls.STATE) | set(getattr(cls, "REBUILT", ())) \
        | set(getattr(cls, "STATE_CHILDREN", ()))
    return sorted(k for k, v in vars(obj).items() if k not in known and _is_state(v))


def declared_state(obj) -> dict:
    """The state of ``obj``: the attributes its class lists in ``STATE`` (copies; None for
    one not set yet) and the declared state of each of its ``STATE_CHILDREN``."""
    cls = type(obj)
    missing = undeclared(obj)
    if missing:
        raise TypeError(f"{cls.__name__}: {', '.join(missing)} in neither STATE nor REBUILT; "
                        "declare each (and raise cfddem.io.checkpoint.FORMAT if it is state)")
    out = {k: _copy(getattr(obj, k, None)) for k in cls.STATE}
    for name in getattr(cls, "STATE_CHILDREN", ()):
        out[name] = declared_state(getattr(obj, name))
    return out


def load_declared_state(obj, d: dict, where: str = "") -> None:
    """Restore :func:`declared_state` into ``obj`` (built from the same configuration); a
    saved state with other names is refused (:class:`StateFormatError`)."""
    cls = type(obj)
    where = where or cls.__name__
    children = tuple(getattr(cls, "STATE_CHILDREN", ()))
    want = set(cls.STATE) | set(children)
    if set(d) != want:
        extra, lacking = sorted(set(d) - want), sorted(want - set(d))
        raise StateFormatError(
            f"--restart: the checkpoint's state of {where} is not this cfddem's (it holds "
            f"{', '.join(extra) or 'nothing more'}; lacks {', '.join(lacking) or 'nothing'}) "
            "although its format version is the same; finish the run with the cfddem that "
            "wrote it, or start it anew without --restart", key="--restart")
    for k in cls.STATE:
        if d[k] is None and getattr(obj, k, None) is None:
            continue  # not set yet when saved (and not here either)
        setattr(obj, k, _copy(d[k]))
    for name in children:
        load_declared_state(getattr(obj, name), d[name], f"{where}.{name}")


def encode(d, arrays: dict, key: str = ""):
    """JSON-ready form of a nested state ``d``; arrays go into ``arrays`` by flat name."""
    if isinstance(d, np.ndarray):
        arrays[key] = d
        return {"__array__": key}
    if isinstance(d, dict):
        return {"__dict__": {str(k): encode(v, arrays, f"{key}/{k}") for k, v in d.items()}}
    if isinstance(d, (list, tuple)):
        return {"__seq__": [encode(v, arrays, f"{key}#{i}") for i, v in enumerate(d)],
                "tuple": isinstance(d, tuple)}
    if isinstance(d, np.generic):
        return d.item()
    return d


def decode(e, arrays):
    """Inverse of :func:`encode`."""
    if isinstance(e, dict):
        if "__array__" in e:
            return np.asarray(arrays[e["__array__"]])
        if "__dict__" in e:
            return {k: decode(v, arrays) for k, v in e["__dict__"].items()}
        if "__seq__" in e:
            seq = [decode(v, arrays) for v in e["__seq__"]]
            return tuple(seq) if e["tuple"] else seq
    return e


def dumps(d) -> tuple[str, dict]:
    """(JSON text, arrays) of a nested state dict."""
    arrays: dict = {}
    return json.dumps(encode(d, arrays)), arrays


def loads(text: str, arrays) -> dict:
    return decode(json.loads(text), arrays)
