"""Every configuration key named in an error, stop or warning message of the package exists in
a scene schema (a message that names ``dem.dt`` when the key is ``contact.dt_dem`` sends the
user nowhere).

The messages are read from the source: every string constant (f-string parts included) that
is not a docstring (messages are often built in a variable before the ``raise``). A dotted
word whose first part is a schema section (or ``dem``, a section that does not exist) must be
a schema key.
"""

import ast
import re
from pathlib import Path

from cfddem.bed.schema import SCHEMA as BED
from cfddem.pair.scene import SCHEMA as PAIR

PKG = Path(__file__).parents[1] / "cfddem"
SECTIONS = set(BED) | set(PAIR) | {"dem"}
KEYS = {f"{s}.{k}" for schema in (BED, PAIR) for s, table in schema.items() for k in table}
DOTTED = re.compile(r"(?<![\w.])([a-z_]+)\.([a-z_][a-z0-9_]*)")
FILE_SUFFIXES = {"toml", "png", "py", "json", "csv", "npz", "vtu", "pvd"}  # file names
OLD_SPELLINGS = PKG / "config" / "renamed.py"  # names the old keys to refuse them


def _message_strings(tree):
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and id(node) not in docstrings:
            yield node


def named_keys():
    found = []
    for path in sorted(PKG.rglob("*.py")):
        if path == OLD_SPELLINGS:
            continue
        tree = ast.parse(path.read_text())
        for const in _message_strings(tree):
            if not isinstance(const.value, str):
                continue
            for m in DOTTED.finditer(const.value):
                if m.group(1) in SECTIONS and m.group(2) not in FILE_SUFFIXES:
                    found.append((path.relative_to(PKG.parent), const.lineno, m.group(0)))
    return found


def test_messages_name_schema_keys():
    found = named_keys()
    assert len(found) > 50  # the scan does see the messages
    bad = [f"{p}:{line}: {key}" for p, line, key in found if key not in KEYS]
    assert not bad, "messages name keys that are not in any schema:\n" + "\n".join(bad)


def test_the_scan_catches_a_wrong_key():
    tree = ast.parse('raise ValueError(f"reduce dem.dt (now {dt} s)")')
    keys = [m.group(0) for c in _message_strings(tree)
            for m in DOTTED.finditer(c.value) if m.group(1) in SECTIONS]
    assert keys == ["dem.dt"] and "dem.dt" not in KEYS
