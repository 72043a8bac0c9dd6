"""Read a case directory's ``case.toml`` (validation against its scene's schema:
:func:`cfddem.scenes.load_case`)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from .keys import ConfigError


def read_case_toml(case: str | Path) -> tuple[Path, dict]:
    """Return (case directory, raw table) for a case directory or a path to its case.toml."""
    path = Path(case)
    if path.is_dir():
        path = path / "case.toml"
    if not path.is_file():
        raise ConfigError(f"case: no case.toml at {path} (give a case directory holding case.toml)")
    try:
        with open(path, "rb") as f:
            table = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start}); a case.toml must be "
                          "UTF-8 TOML") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot be read ({exc.strerror})") from None
    return path.parent, table

