"""Case configuration: one declarative schema (default, unit, bounds, doc per key) and a loader."""

from .keys import ConfigError, Key, resolve

__all__ = ["ConfigError", "Key", "resolve"]
