"""Readers of initial particle positions (and radii) written by other codes or by hand.

Three formats, each read into the file's own frame and units (metres); the mapping onto the
cfddem domain (axes, origin) and every physical check is done by the caller
(:func:`cfddem.bed.initial.file_positions`):

- ``openfoam``: an OpenFOAM ``vectorField`` list as the lagrangian ``manualInjection`` model
  reads it (``constant/kinematicCloudPositions`` of the DPMFoam tutorials): an optional
  ``FoamFile { ... }`` header, ``//`` and ``/* */`` comments, an optional entry count, then
  ``( (x y z) (x y z) ... )``. ASCII only (``format binary`` is refused). A name ending in
  ``.gz`` is read through gzip. No radii: the diameters come from the case keys.
- ``csv``: a header row naming the columns ``x, y, z`` and optionally ``r`` (radius) or ``d``
  (diameter), any order, other columns refused; ``.csv.gz`` is read through gzip.
- ``npz``: arrays ``positions`` (n, 3) and optionally ``radii`` (n,).

Every problem raises :class:`PositionsFormatError` with a short reason; the caller adds the key.
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np

FORMATS = ("auto", "openfoam", "csv", "npz")

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_VECTOR = re.compile(r"\(\s*(" + _NUMBER + r")\s+(" + _NUMBER + r")\s+(" + _NUMBER
                     + r")\s*\)")
_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)
_HEADER = re.compile(r"FoamFile\s*\{(.*?)\}", re.DOTALL)


class PositionsFormatError(ValueError):
    """A positions file that cannot be read as its format (the message says why)."""


def detect_format(path: Path) -> str:
    """The format a file name implies: ``.npz`` -> npz, ``.csv`` / ``.csv.gz`` -> csv, anything
    else (``kinematicCloudPositions``, ``*.gz``) -> openfoam."""
    name = path.name.lower()
    if name.endswith(".npz"):
        return "npz"
    if name.endswith((".csv", ".csv.gz")):
        return "csv"
    return "openfoam"


def _text(path: Path) -> str:
    raw = path.read_bytes()
    if raw[:2] == b"\x1f\x8b":  # gzip magic, whatever the name says
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise PositionsFormatError(f"damaged gzip data ({exc})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise PositionsFormatError("not a text file (binary data)") from None


def read_openfoam(path: Path) -> np.ndarray:
    """Positions (n, 3) of an OpenFOAM ASCII vector list."""
    text = _COMMENTS.sub(" ", _text(path))
    head = _HEADER.search(text)
    if head is not None:
        fmt = re.search(r"\bformat\s+(\w+)\s*;", head.group(1))
        if fmt is not None and fmt.group(1) != "ascii":
            raise PositionsFormatError(f"FoamFile format {fmt.group(1)!r}; only ascii lists are "
                                       "read (foamFormatConvert converts a binary one)")
        text = text[:head.start()] + text[head.end():]
    body = text.strip()
    m = re.match(r"(\d+)?\s*\(", body)
    if m is None or not body.endswith(")"):
        raise PositionsFormatError("no OpenFOAM list: expected [N] ( (x y z) ... )")
    inner = body[m.end():-1]
    vectors = _VECTOR.findall(inner)
    rest = _VECTOR.sub(" ", inner).strip()
    if rest:
        raise PositionsFormatError(f"an entry is not a vector of three numbers: {rest[:40]!r}")
    if not vectors:
        raise PositionsFormatError("the list holds no positions")
    x = np.array(vectors, dtype=np.float64)
    if m.group(1) is not None and int(m.group(1)) != len(x):
        raise PositionsFormatError(f"the list says {int(m.group(1))} entries but holds {len(x)}")
    return x


def read_csv(path: Path) -> tuple[np.ndarray, np.ndarray | None]:
    """Positions (n, 3) and radii (n,) or None of a CSV file with a header row."""
    import pandas as pd

    try:
        df = pd.read_csv(path, skipinitialspace=True, comment="#")
    except (ValueError, UnicodeDecodeError, pd.errors.ParserError, EOFError, OSError) as exc:
        if isinstance(exc, FileNotFoundError):
            raise
        raise PositionsFormatError(f"not a readable CSV file ({type(exc).__name__})") from None
    cols = [str(c).strip().lower() for c in df.columns]
    df.columns = cols
    allowed = {"x", "y", "z", "r", "d"}
    if not {"x", "y", "z"} <= set(cols) or not set(cols) <= allowed or len(set(cols)) != \
            len(cols) or {"r", "d"} <= set(cols):
        raise PositionsFormatError(f"columns {cols}; allowed: a header row x, y, z and "
                                   "optionally one of r (radius) or d (diameter), in metres")
    try:
        data = df.to_numpy(dtype=np.float64)
    except (ValueError, TypeError):
        raise PositionsFormatError("a value is not a number") from None
    if len(data) == 0:
        raise PositionsFormatError("the file holds no rows")
    x = data[:, [cols.index(c) for c in "xyz"]]
    if "r" in cols:
        return x, data[:, cols.index("r")].copy()
    if "d" in cols:
        return x, 0.5 * data[:, cols.index("d")]
    return x, None


def read_npz(path: Path) -> tuple[np.ndarray, np.ndarray | None]:
    """Positions (n, 3) and radii (n,) or None of an npz file (``positions``, ``radii``)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if "positions" not in names or not names <= {"positions", "radii"}:
                raise PositionsFormatError(f"arrays {sorted(names)}; allowed: positions (n, 3) "
                                           "and optionally radii (n,), in metres")
            x = np.array(data["positions"], dtype=np.float64)
            r = np.array(data["radii"], dtype=np.float64) if "radii" in names else None
    except PositionsFormatError:
        raise
    except (ValueError, OSError, EOFError, KeyError) as exc:
        if isinstance(exc, FileNotFoundError):
            raise
        raise PositionsFormatError(f"not a readable npz file ({type(exc).__name__})") from None
    if x.ndim != 2 or x.shape[1] != 3 or len(x) == 0:
        raise PositionsFormatError(f"positions has shape {x.shape}; allowed: (n, 3), n >= 1")
    if r is not None and r.shape != (len(x),):
        raise PositionsFormatError(f"radii has shape {r.shape}; allowed: ({len(x)},)")
    return x, r


def read_positions(path, fmt: str = "auto") -> tuple[np.ndarray, np.ndarray | None]:
    """``(positions (n, 3), radii (n,) or None)`` of a positions file in its own frame [m].

    Raises
    ------
    FileNotFoundError
        No such file.
    PositionsFormatError
        The file is not of the format (``fmt``, or the one its name implies), or holds
        non-finite numbers.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(path)
    if fmt not in FORMATS:
        raise PositionsFormatError(f"unknown format {fmt!r}; allowed: {FORMATS}")
    if fmt == "auto":
        fmt = detect_format(path)
    if fmt == "openfoam":
        x, r = read_openfoam(path), None
    elif fmt == "csv":
        x, r = read_csv(path)
    else:
        x, r = read_npz(path)
    if not np.all(np.isfinite(x)) or (r is not None and not np.all(np.isfinite(r))):
        raise PositionsFormatError("a position or radius is not finite (nan or inf)")
    return np.ascontiguousarray(x), r
