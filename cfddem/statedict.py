"""Generic state dictionaries for exact restarts (no heavy imports).

The rule, used by ``DEMSystem`` and ``Coupler`` (so that state added later is checkpointed
without further edits): every instance attribute (``vars(obj)``) whose value is a numpy
array, a number (int, float, bool, numpy scalar), a string, or a list / tuple of numpy arrays
is state; other values (models, walls, grids, dicts of views, None) are rebuilt from the
configuration. ``children`` names attributes holding objects whose own attributes follow the
same rule (e.g. the DEM's ``state`` and ``nlist``).

:func:`encode` / :func:`decode` turn a nested state dict into ``{flat name: array}`` plus a
JSON text of everything else, and back, for ``numpy.savez`` (no pickle: floats go through
JSON's repr, which round-trips a float64 exactly, NaN and inf included).
"""

from __future__ import annotations

import json
import numbers

import numpy as np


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


def generic_state(obj, children=()) -> dict:
    """The state of ``obj`` by the module's rule (copies)."""
    out = {k: _copy(v) for k, v in vars(obj).items() if k not in children and _is_state(v)}
    for name in children:
        out[name] = generic_state(getattr(obj, name))
    return out


def load_generic_state(obj, d: dict, children=()) -> None:
    """Set the attributes of ``obj`` (and of its ``children``) from :func:`generic_state`."""
    for k, v in d.items():
        if k in children:
            load_generic_state(getattr(obj, k), v)
        else:
            setattr(obj, k, _copy(v))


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
