"""``python -m cfddem``: the ``cfddem`` command line."""

import sys

from .cli import main

sys.exit(main())
