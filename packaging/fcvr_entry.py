"""The desktop bundle's entry point: the ``fcvr`` command line (``fcvr open`` for the window)."""

import os
import sys
from pathlib import Path

# numba's compiled kernels (line drawings, image filters) are cached per user, so only the first
# run compiles them; the bundle's own folder may be read-only
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path.home() / ".cache" / "fcvr" / "numba"))

from fcvr_vtk.cli import main  # noqa: E402 (after the cache location is set)

if __name__ == "__main__":
    sys.exit(main())
