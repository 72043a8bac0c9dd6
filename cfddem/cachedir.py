"""The user cache directory of cfddem (settled beds, numba kernels); no heavy imports.

``$CFDDEM_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/cfddem``, else ``~/.cache/cfddem``.
Nothing is ever cached inside the repository's case folders.
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir(*parts: str) -> Path:
    """``<cache root>/<parts...>`` (not created)."""
    root = os.environ.get("CFDDEM_CACHE_DIR")
    if not root:
        xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"),
                                                                 ".cache")
        root = os.path.join(xdg, "cfddem")
    return Path(root, *parts)
