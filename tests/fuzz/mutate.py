"""Seeded mutations of the shipped case.toml files, for the fuzz test (issue 12).

Each mutation is ``(kind, label, bytes)``. Kinds that are invalid by construction (an unknown
or misspelt key, a wrong type, NaN, inf, a huge value, a negative value of a key whose schema
bound is >= 0, broken TOML, binary data, wrong nesting, a bad value inside an inline table
such as a schedule, a list or table where a scalar is expected, a number written as a string,
a list of the wrong shape or element type) must be refused; the others (a key removed, zero,
a unit slip x or / 1e3 or 1e6) may be valid or not and are only required not to give a
traceback.

Run as a script for the counts: ``python -m tests.fuzz.mutate [--n 400] [--runs 6]``
(``PYTHONPATH`` picks the cfddem it checks).
"""

from __future__ import annotations

import contextlib
import copy
import io
import math
import random
import tomllib
import traceback
from pathlib import Path

CASES = Path(__file__).parents[2] / "cases"
INVALID = {"unknown_key", "misspelt_key", "wrong_type", "nan", "inf", "huge", "negative",
           "broken_toml", "binary", "wrong_nesting", "inline_value", "container_for_scalar",
           "string_number", "list_shape"}
BAD_SCHEDULES = [{"time": "0.005"}, {"time": [0.005]}, {"steps": 1.5}, {"time": -1.0},
                 {"time": {"a": 1}}, {}, {"time": 0.01, "steps": 2}, {"every": 3},
                 {"steps": True}, {"time": 0.0}]
BAD_LISTS = {
    "profile": [[[0.0]], [["a", "b"]], [0.0, 1.0], [[0.0, 1.0, 2.0]], [[0.0, {"a": 1}]],
                [[True, False]], [[-1.0, 1.0], [-0.5, 1.0]], [[0.0, 1.0], [0.0, 2.0]],
                [[0.0, -1.0]], [["0.0", "1.0"]]],
    "positions_axes": [["x", "y"], ["x", "y", "w"], [1, 2, 3], [["x"], "y", "z"],
                       ["x", "y", "z", "x"]],
    "positions_origin": [[0.0, 0.0], ["a", 0.0, 0.0], [[0.0], 0.0, 0.0], [True, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 0.0]],
}
OPEN = {"missing_key", "zero", "unit_slip"}


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def dump(table: dict) -> str:
    """A TOML text of a two-level table (sections of scalars, inline tables, lists)."""
    lines = []
    for sec, body in table.items():
        if not isinstance(body, dict):
            lines.append(f"{sec} = {_toml_value(body)}")
            continue
        lines.append(f"[{sec}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in body.items()]
    return "\n".join(lines) + "\n"


def _schema(raw):
    from cfddem.bed.schema import SCHEMA as BED
    from cfddem.pair.scene import SCHEMA as PAIR

    return PAIR if raw.get("case", {}).get("scene") == "pair" else BED


def _leaves(schema):
    return [(s, k, spec) for s, t in schema.items() for k, spec in t.items()
            if s != "case"]


def mutations(n: int, seed: int = 12):
    """``n`` seeded mutations spread over the shipped case files."""
    rng = random.Random(seed)
    cases = sorted(p for p in CASES.glob("*/case.toml"))
    texts = {p: p.read_bytes() for p in cases}
    raws = {p: tomllib.loads(texts[p].decode()) for p in cases}
    kinds = sorted(INVALID | OPEN)
    out = []
    for i in range(n):
        path = cases[i % len(cases)]
        raw = copy.deepcopy(raws[path])
        schema = _schema(raw)
        kind = kinds[rng.randrange(len(kinds))]
        sec, key, spec = rng.choice(_leaves(schema))
        label = f"{path.parent.name}: {kind} {sec}.{key}"
        if kind == "broken_toml":
            text = texts[path]
            cut = rng.randrange(1, len(text))
            data = text[:cut] + rng.choice([b"[[", b" = = ", b'"', b"]\n[x", b"\n= 1"])
            try:
                tomllib.loads(data.decode("utf-8", errors="replace"))
                data += b"\n= = broken"  # still valid TOML: break it for sure
            except tomllib.TOMLDecodeError:
                pass
            out.append((kind, f"{path.parent.name}: broken TOML at byte {cut}", data))
            continue
        if kind == "binary":
            data = bytes(rng.randrange(256) for _ in range(rng.randrange(8, 400)))
            if rng.random() < 0.5:
                data = texts[path][:40] + data
            out.append((kind, f"{path.parent.name}: binary", data))
            continue
        table = raw.setdefault(sec, {})
        current = table.get(key, spec.default)
        if kind == "missing_key":
            present = [(s, k) for s, t in raw.items() if isinstance(t, dict) for k in t
                       if s != "case"]
            sec, key = rng.choice(present)
            del raw[sec][key]
            label = f"{path.parent.name}: missing_key {sec}.{key}"
        elif kind == "unknown_key":
            raw[sec][rng.choice(["colour", "speed", "dt", "size", "n"]) + "_x"] = 1.0
        elif kind == "misspelt_key":
            j = rng.randrange(len(key))
            bad = key[:j] + key[j + 1:] if len(key) > 2 else key + "s"
            bad = bad if bad != key and bad not in schema[sec] else key + "_"
            raw[sec][bad] = current if current is not None else 1.0
            raw[sec].pop(key, None)
        elif kind == "wrong_type":
            if spec.type in (float, int):
                val = rng.choice(["fast", [1, 2], {"a": 1}, True])
            elif spec.type is str:
                val = rng.choice([1.5, 3, [1], True])
            elif spec.type is bool:
                val = rng.choice(["yes", 1, 0.0])
            else:
                val = rng.choice(["x", 2.0, True])
            raw[sec][key] = val
        elif kind == "inline_value":
            sched = [(s, k) for s, k, sp in _leaves(schema) if sp.fields is not None]
            if sched:
                sec, key = rng.choice(sched)
                raw.setdefault(sec, {})[key] = rng.choice(BAD_SCHEDULES)
            else:  # a scene without inline tables: a table inside a number instead
                sec, key, spec = rng.choice([(s, k, sp) for s, k, sp in _leaves(schema)
                                             if sp.type in (float, int)])
                raw.setdefault(sec, {})[key] = {"value": 1.0}
            label = f"{path.parent.name}: inline_value {sec}.{key}"
        elif kind == "container_for_scalar":
            sec, key, spec = rng.choice([(s, k, sp) for s, k, sp in _leaves(schema)
                                         if sp.type in (float, int, str, bool)])
            if rng.random() < 0.1:  # the scene name itself (read before any schema)
                sec, key = "case", "scene"
            cur = raw.get(sec, {}).get(key, None if sec == "case" else spec.default)
            cur = 1.0 if cur is None else cur
            raw.setdefault(sec, {})[key] = rng.choice([[cur], {"name": cur}, [cur, cur]])
            label = f"{path.parent.name}: container_for_scalar {sec}.{key}"
        elif kind == "string_number":
            sec, key, spec = rng.choice([(s, k, sp) for s, k, sp in _leaves(schema)
                                         if sp.type in (float, int)])
            cur = raw.get(sec, {}).get(key, spec.default)
            raw.setdefault(sec, {})[key] = str(1.0 if cur is None else cur)
            label = f"{path.parent.name}: string_number {sec}.{key}"
        elif kind == "list_shape":
            lists = [(s, k) for s, k, sp in _leaves(schema) if k in BAD_LISTS]
            if lists:
                sec, key = rng.choice(lists)
                raw.setdefault(sec, {})[key] = rng.choice(BAD_LISTS[key])
            else:  # a scene without list keys: a list where a number is expected
                sec, key, spec = rng.choice([(s, k, sp) for s, k, sp in _leaves(schema)
                                             if sp.type in (float, int)])
                raw.setdefault(sec, {})[key] = [[0.0, 1.0]]
            label = f"{path.parent.name}: list_shape {sec}.{key}"
        elif kind in ("nan", "inf", "huge", "negative", "zero", "unit_slip"):
            if spec.type not in (float, int):
                sec, key, spec = rng.choice([(s, k, sp) for s, k, sp in _leaves(schema)
                                             if sp.type in (float, int)])
                current = raw.get(sec, {}).get(key, spec.default)
                label = f"{path.parent.name}: {kind} {sec}.{key}"
            base = current if isinstance(current, (int, float)) and current else 1.0
            val = {"nan": math.nan, "inf": rng.choice([math.inf, -math.inf]),
                   "huge": 1e300, "negative": -abs(base), "zero": 0.0,
                   "unit_slip": base * rng.choice([1e3, 1e-3, 1e6, 1e-6])}[kind]
            if spec.type is int and kind == "unit_slip":
                val = round(val)
            if spec.type is int and kind in ("huge", "negative", "zero"):
                val = {"huge": 10 ** 30, "negative": -int(abs(base)) or -1, "zero": 0}[kind]
            if kind == "negative" and not (spec.lo is not None and spec.lo >= 0.0):
                kind = "zero"  # a key that allows negatives: not invalid by construction
            raw.setdefault(sec, {})[key] = val
        elif kind == "wrong_nesting":
            if rng.random() < 0.5:
                other = rng.choice([s for s in schema if s not in (sec, "case")])
                raw.setdefault(other, {})[key] = raw[sec].pop(key, current if current
                                                               is not None else 1.0)
                label = f"{path.parent.name}: wrong_nesting {sec}.{key} under [{other}]"
            else:
                raw[sec] = rng.choice([1.0, "table", [1, 2]])
                label = f"{path.parent.name}: wrong_nesting [{sec}] = a scalar"
        out.append((kind, label, dump(raw).encode()))
    return out


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang("no answer within the time limit")


def check_one(data: bytes, workdir: Path, timeout: int = 20):
    """Run ``cfddem check`` in-process on one case text: (exit code or None, traceback,
    stderr). A check that takes more than ``timeout`` s counts as a traceback (a hang)."""
    import signal

    from cfddem.cli import main

    case = workdir / "case"
    case.mkdir(parents=True, exist_ok=True)
    (case / "case.toml").write_bytes(data)
    err = io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(timeout)
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            code = main(["check", str(case)])
        return code, None, err.getvalue()
    except Exception:  # the fuzz test counts exactly these
        return None, traceback.format_exc(), err.getvalue()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def summarise(results) -> dict:
    counts = {"tried": len(results), "tracebacks": 0, "accepted_invalid": 0,
              "refused": 0, "accepted": 0, "multi_line_errors": 0}
    for kind, _label, code, tb, err in results:
        if tb is not None:
            counts["tracebacks"] += 1
        elif code == 0:
            counts["accepted"] += 1
            counts["accepted_invalid"] += kind in INVALID
        else:
            counts["refused"] += 1
            counts["multi_line_errors"] += len(err.strip().splitlines()) != 1
    return counts


if __name__ == "__main__":
    import argparse
    import sys
    import tempfile
    import warnings

    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("-v", action="store_true")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    import resource

    # a check that allocates past 6 GB (virtual) fails with MemoryError: counted as a traceback
    resource.setrlimit(resource.RLIMIT_AS, (6 << 30, 6 << 30))
    res = []
    with tempfile.TemporaryDirectory() as d:
        for kind, label, data in mutations(a.n, a.seed):
            code, tb, err = check_one(data, Path(d))
            res.append((kind, label, code, tb, err))
            if a.v and (tb or (code == 0 and kind in INVALID)):
                print(("TRACEBACK " + tb.strip().splitlines()[-1]) if tb else "ACCEPTED",
                      "|", label, file=sys.stderr)
    print(summarise(res))
