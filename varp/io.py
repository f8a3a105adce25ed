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
    """Yield a temporary path in `path`'s folder; rename it onto `path` only if the block succeeds."""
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
    """Write text atomically (CSV tables, JSON parameter files)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path
