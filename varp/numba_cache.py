"""Where numba keeps varp's compiled loops: a folder named after the code they compile from other files.

numba stamps a cached function with its own file only. The loops of varp/*/compiled.py also compile
functions and constants of other files (`varp.potentials.slope`, `varp.kelly.model.thrusts_from_gradient`,
the S^2 operators of `varp.manifolds.compiled`, `varp.batch.NON_FINITE`), so after one of those files
changed, numba would load a loop built from the old code. `configure`, called by `import varp`, points
NUMBA_CACHE_DIR at build/numba/<hash of COMPILED_FROM>: changing one of those files compiles the loops
afresh, a change anywhere else keeps them. A NUMBA_CACHE_DIR set by the caller is left as it is.
(`make clean` removes build/, old caches included.)

>>> len(cache_dir().name), cache_dir().parent.name
(12, 'numba')
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

from .paths import ROOT
#: The files (under varp/) whose code the compiled loops of other files compile in
#: (tests/test_layout.py checks the list against the compiled modules' imports).
COMPILED_FROM = ("elementary.py", "potentials.py", "batch.py", "kelly/model.py", "manifolds/compiled.py")


def cache_dir(root=ROOT) -> Path:
    """build/numba/<the first 12 hex digits of the SHA-256 of COMPILED_FROM's bytes> under `root`.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     for name in COMPILED_FROM:
    ...         (Path(tmp) / "varp" / name).parent.mkdir(parents=True, exist_ok=True)
    ...         _ = (Path(tmp) / "varp" / name).write_text("x = 1\\n")
    ...     before = cache_dir(tmp).name
    ...     _ = (Path(tmp) / "varp" / "potentials.py").write_text("x = 2\\n")
    ...     before != cache_dir(tmp).name
    True
    """
    digest = hashlib.sha256()
    for name in COMPILED_FROM:
        digest.update(name.encode() + b"\0" + (Path(root) / "varp" / name).read_bytes())
    return Path(root) / "build" / "numba" / digest.hexdigest()[:12]


def configure() -> None:
    """Set NUMBA_CACHE_DIR to this tree's `cache_dir()` (also in numba's config, if numba was imported
    before varp). A NUMBA_CACHE_DIR the caller set is kept; one that varp set in a parent process
    (marked by VARP_NUMBA_CACHE, and inherited by a notebook's kernel or a copy of the project) is
    computed again, for the tree this process imports."""
    current = os.environ.get("NUMBA_CACHE_DIR")
    if current and current != os.environ.get("VARP_NUMBA_CACHE"):
        return
    os.environ["NUMBA_CACHE_DIR"] = os.environ["VARP_NUMBA_CACHE"] = str(cache_dir())
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
