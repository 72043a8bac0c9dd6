"""bed.method = 'positions': the three position formats read back what an independent writer put in
them, the axis mapping puts a known point where the docs say, and every bad file is a one-line
ConfigError naming the key before any work starts."""

import gzip
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from cfddem.bed.build import depth
from cfddem.bed.initial import file_positions
from cfddem.bed.schema import SCHEMA
from cfddem.cli import main
from cfddem.config import ConfigError
from cfddem.config.keys import resolve
from cfddem.config.typed import typed
from cfddem.io.positions import read_positions

ROOT = Path(__file__).parents[2]
TUTORIAL = Path("/usr/share/doc/openfoam-examples/examples/lagrangian/DPMFoam/Goldschmidt/"
                "constant/kinematicCloudPositions.gz")
D = 2e-3  # particle diameter of the small test beds [m]


def _points(n=7, seed=3):
    """n points on a 3 mm lattice (no overlaps at d = 2 mm) with non-round coordinates."""
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    lattice = np.column_stack([k % 4, (k // 4) % 2, k // 8]) * 3e-3 + 2e-3
    return lattice + rng.uniform(-1e-4, 1e-4, (n, 3))


def _foam_text(x, header=True, count=True):
    """An OpenFOAM vectorField written by hand (string formatting, 17 significant digits)."""
    head = ("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class vectorField;\n"
            "    object kinematicCloudPositions;\n}\n// comment\n/* block\n comment */\n"
            if header else "")
    rows = "\n".join("(" + " ".join(f"{v:.17g}" for v in p) + ")" for p in x)
    return head + (f"{len(x)}\n" if count else "") + "(\n" + rows + "\n)\n"


@pytest.mark.parametrize("variant", ["plain", "gzip", "no_header", "no_count"])
def test_openfoam_list_round_trip(tmp_path, variant):
    x = _points()
    text = _foam_text(x, header=variant != "no_header", count=variant != "no_count")
    path = tmp_path / ("kinematicCloudPositions" + (".gz" if variant == "gzip" else ""))
    if variant == "gzip":
        path.write_bytes(gzip.compress(text.encode()))
    else:
        path.write_text(text)
    got, radii = read_positions(path)
    assert radii is None
    np.testing.assert_array_equal(got, x)  # 17 digits: exact round trip of float64


@pytest.mark.parametrize("col", ["r", "d", None])
def test_csv_round_trip(tmp_path, col):
    x, r = _points(), np.linspace(0.9e-3, 1.0e-3, 7)
    names = ["z", "x", "y"] + ([col] if col else [])  # columns in any order
    lines = [", ".join(names)]
    for p, ri in zip(x, r, strict=True):
        vals = {"x": p[0], "y": p[1], "z": p[2], "r": ri, "d": 2 * ri}
        lines.append(",".join(repr(float(vals[c])) for c in names))
    path = tmp_path / "bed.csv"
    path.write_text("\n".join(lines) + "\n")
    got, radii = read_positions(path)
    np.testing.assert_array_equal(got, x)
    if col is None:
        assert radii is None
    else:
        np.testing.assert_allclose(radii, r, rtol=1e-15)


def test_npz_round_trip(tmp_path):
    x, r = _points(), np.full(7, 1e-3)
    np.savez(tmp_path / "bed.npz", positions=x, radii=r)
    got, radii = read_positions(tmp_path / "bed.npz")
    np.testing.assert_array_equal(got, x)
    np.testing.assert_array_equal(radii, r)


@pytest.mark.skipif(not TUTORIAL.is_file(), reason="openfoam-examples not installed")
def test_shipped_goldschmidt_npz_is_the_tutorial_list():
    ours, _ = read_positions(ROOT / "cases/goldschmidt/kinematicCloudPositions.npz")
    tut, _ = read_positions(TUTORIAL)
    np.testing.assert_array_equal(ours, tut)
    # independent parse: every "(a b c)" line of the gzipped text
    rows = [line.strip()[1:-1].split() for line in gzip.open(TUTORIAL, "rt")
            if line.startswith("(") and line.strip().endswith(")") and line.count(" ") == 2]
    np.testing.assert_array_equal(ours, np.array(rows, dtype=float))


def _positions(case_dir, cfg, n):
    """file_positions on the resolved dict, as the scene calls it (typed config, cell depth)."""
    cfg = typed(cfg, SCHEMA)
    return file_positions(case_dir, cfg, n, depth(cfg))


def _cfg(tmp_path, name, n, **bed):
    cfg = resolve({"case": {"scene": "bed"},
                   "domain": {"width": 0.015, "height": 0.02, "depth": 0.008},
                   "particles": {"diameter": D, "count": n},
                   "bed": {"method": "positions", "positions_file": name, **bed}}, SCHEMA)
    return cfg


def test_axis_mapping_and_origin(tmp_path):
    # a column in the OpenFOAM frame: x through the depth, y across, z up, centred on x = y = 0
    p = np.array([[-1.5e-3, 4.0e-3, 1.2e-3], [2.0e-3, -5.0e-3, 9.0e-3]])
    np.savez(tmp_path / "of.npz", positions=p)
    cfg = _cfg(tmp_path, "of.npz", 2, positions_axes=["y", "z", "x"],
               positions_origin=[-0.004, -0.0075, 0.0])
    x, r = _positions(tmp_path, cfg, 2)
    # DEM frame (across, depth, up) = (y + 7.5 mm, x + 4 mm, z)
    np.testing.assert_allclose(x, [[11.5e-3, 2.5e-3, 1.2e-3], [2.5e-3, 6.0e-3, 9.0e-3]],
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(r, [0.5 * D, 0.5 * D])


def test_goldschmidt_case_maps_into_its_column():
    from cfddem.scenes import load_case

    case_dir, _, _, cfg = load_case(ROOT / "cases/goldschmidt", [])
    x, r = _positions(case_dir, cfg, 24750)
    # tutorial lattice: 50 across (1.5 mm from the walls), 5 through the depth, 99 layers
    assert math.isclose(x[:, 0].min(), 1.5e-3, abs_tol=1e-12)
    assert math.isclose(x[:, 0].max(), 0.1485, abs_tol=1e-12)
    assert math.isclose(x[:, 1].min(), 1.5e-3, abs_tol=1e-12)
    assert math.isclose(x[:, 1].max(), 13.5e-3, abs_tol=1e-12)
    assert math.isclose(x[:, 2].max(), 0.2955, abs_tol=1e-12)
    assert [np.unique(x[:, k]).size for k in range(3)] == [50, 5, 99]


def _write(tmp_path, name, x, r=None):
    if name.endswith(".npz"):
        np.savez(tmp_path / name, positions=x, **({"radii": r} if r is not None else {}))
    else:
        (tmp_path / name).write_text(_foam_text(x))


# file frame = cfddem's (width, up, depth) with the default axes; domain 15 x 20 x 8 mm
BASE = np.array([[3e-3, 3e-3, 4e-3], [7e-3, 3e-3, 4e-3], [11e-3, 8e-3, 3e-3]])


@pytest.mark.parametrize("case,match", [
    ("missing", "bed.positions_file = 'nope.npz': no such file"),
    ("empty_name", "bed.positions_file: required"),
    ("count", "holds 3 particles but particles.count"),
    ("outside", "particle centres span .* along up"),
    ("pair_overlap", "particles 0 and 1 overlap by 0.1 of the smaller radius"),
    ("wall_overlap", "overlaps the width wall by 0.2 of its radius"),
    ("radius_range", "radii .* allowed: positive and within particles.diameter"),
    ("axes", "bed.positions_axes = \\['x', 'x', 'z'\\]"),
    ("origin", "bed.positions_origin"),
    ("binary", "FoamFile format 'binary'"),
    ("not_a_list", "no OpenFOAM list"),
    ("bad_entry", "not a vector of three numbers"),
    ("wrong_count", "the list says 5 entries but holds 3"),
    ("csv_columns", "columns \\['x', 'y', 'q'\\]"),
    ("npz_arrays", "arrays \\['pos'\\]"),
    ("nan", "not finite"),
])
def test_bad_files_are_one_line_errors_naming_the_key(tmp_path, case, match):
    name, n, bed, x, r = "bed.npz", 3, {}, BASE.copy(), None
    if case == "missing":
        name = "nope.npz"
    elif case == "empty_name":
        name = ""
    elif case == "count":
        n = 4
    elif case == "outside":
        x[2, 1] = 0.025  # above domain.height = 0.02
    elif case == "pair_overlap":
        x[1, 0] = x[0, 0] + 0.95 * D  # overlap 0.05 D = 0.1 R
    elif case == "wall_overlap":
        x[0, 0] = 0.8e-3  # 0.2 R into the x = 0 wall
    elif case == "radius_range":
        r = np.array([1e-3, 1e-3, 1.2e-3])
    elif case == "axes":
        bed["positions_axes"] = ["x", "x", "z"]
    elif case == "origin":
        bed["positions_origin"] = [0.0, 0.0]
    elif case == "nan":
        x[1, 1] = np.nan
    if case in ("binary", "not_a_list", "bad_entry", "wrong_count"):
        name = "kinematicCloudPositions"
        text = {"binary": _foam_text(x).replace("ascii", "binary"),
                "not_a_list": "FoamFile { format ascii; }\n3 { 1 2 3 }\n",
                "bad_entry": _foam_text(x).replace(f"({x[1, 0]:.17g}", f"({x[1, 0]:.17g} 1"),
                "wrong_count": _foam_text(x).replace("\n3\n(", "\n5\n(")}[case]
        (tmp_path / name).write_text(text)
    elif case == "csv_columns":
        name = "bed.csv"
        (tmp_path / name).write_text("x,y,q\n1,2,3\n")
    elif case == "npz_arrays":
        np.savez(tmp_path / name, pos=x)
    elif case not in ("missing", "empty_name"):
        _write(tmp_path, name, x, r)
    with pytest.raises(ConfigError, match=match) as err:  # origin: refused by the schema
        _positions(tmp_path, _cfg(tmp_path, name, n, **bed), n)
    msg = str(err.value)
    assert "\n" not in msg
    assert "bed.positions" in msg


def test_within_the_allowed_overlap_is_accepted(tmp_path):
    x = BASE.copy()
    x[1, 0] = x[0, 0] + 0.996 * D  # overlap 0.008 R < 0.01
    _write(tmp_path, "bed.npz", x)
    _positions(tmp_path, _cfg(tmp_path, "bed.npz", 3), 3)
    with pytest.raises(ConfigError, match="positions_max_overlap = 0.005"):
        _positions(tmp_path, _cfg(tmp_path, "bed.npz", 3, positions_max_overlap=0.005), 3)


def test_cfddem_check_refuses_a_missing_positions_file(tmp_path, capsys):
    case = tmp_path / "gold"
    shutil.copytree(ROOT / "cases/goldschmidt", case, ignore=shutil.ignore_patterns("output"))
    assert main(["check", str(case)]) == 0
    (case / "kinematicCloudPositions.npz").unlink()
    assert main(["check", str(case)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bed.positions_file = 'kinematicCloudPositions.npz'" in err[0]
