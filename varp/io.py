"""Atomic output: figures and tables are written to a temporary file in the target folder and renamed
into place, so an interrupted run never leaves a half-written file behind (figures are saved, through
`atomic_path`, by `varp.saving.save_figure`).
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path, suffix: str = ""):
    """Yield a temporary path in `path`'s folder; rename it onto `path` only if the block succeeds.

    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     with atomic_path(Path(tmp, "table.csv")) as part:
    ...         _ = part.write_text("a,b\\n")
    ...     try:
    ...         with atomic_path(Path(tmp, "broken.csv")) as part:
    ...             _ = part.write_text("half a tab")
    ...             raise RuntimeError("the run stopped")
    ...     except RuntimeError:
    ...         pass
    ...     sorted(p.name for p in Path(tmp).iterdir())     # no broken.csv, no temporary file left
    ['table.csv']
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f"{suffix}.tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(path, text: str) -> Path:
    """Write text atomically (CSV tables, JSON parameter files).

    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = write_text(Path(tmp, "run", "parameters.json"), '{"alpha": 0.5}')
    ...     path.relative_to(tmp).as_posix(), path.read_text()
    ('run/parameters.json', '{"alpha": 0.5}')
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path
