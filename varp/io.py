"""Atomic, byte-stable output: figures and tables are written to a temporary file in the target folder
and renamed into place, so an interrupted run never leaves a half-written file behind.

PNG files are saved without the 'Software' metadata (which names the matplotlib version and would be
the only varying bytes), at a fixed dpi, so the same inputs give the same bytes.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

DPI = 100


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


def save_figure(fig, path, dpi: int = DPI) -> Path:
    """Save a matplotlib Figure to `path` atomically, in the format its suffix names (PNG, or a vector
    PDF for print), without varying metadata.

    >>> import matplotlib.figure, tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "empty.png"
    >>> save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out).name
    'empty.png'
    >>> a = save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out.with_suffix(".pdf")).read_bytes()
    >>> a == save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out.with_suffix(".pdf")).read_bytes()
    True
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    # No field that changes from run to run or from machine to machine: same figure, same bytes.
    metadata = {"png": {"Software": None},
                "pdf": {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None},
                "svg": {"Creator": None, "Date": None}}.get(fmt)
    with atomic_path(path, suffix=f".{fmt}") as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=metadata)
    return path


def save_into(figures_dir, name: str, fig):
    """Save `fig` as `figures_dir`/`name` (atomically, as `save_figure`) and return it, so that a
    notebook cell shows it; with `figures_dir` None (nbval's runs) nothing is drawn or written.

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure(figsize=(1, 1))
    >>> save_into(None, "nothing.png", fig) is fig
    True
    """
    if figures_dir is not None:
        save_figure(fig, Path(figures_dir) / name)
    return fig


def write_text(path, text: str) -> Path:
    """Write text atomically (CSV tables, JSON parameter files)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path


def save_paper_figure(fig, figures_dir, name: str) -> Path:
    """A figure of the paper's (Figures 2-20): `name`.png for the screen and `name`.pdf, a vector copy
    for print (the potential's surface or image stays a raster inside it).

    A constrained layout with colour bars and insets settles on its second pass, so the layout runs
    twice and is then frozen: the PNG, the PDF and the notebook's preview show the same, settled,
    layout, and none of them pays for a third pass (about 0.35 s on Figs 2-14)."""
    settle_layout(fig)
    png = save_figure(fig, Path(figures_dir) / f"{name}.png")
    save_figure(fig, Path(figures_dir) / f"{name}.pdf")
    return png


def settle_layout(fig, passes: int = 2) -> None:
    """Run a figure's layout engine `passes` times, then freeze its positions (no engine), so that
    every later draw shows this layout without recomputing it."""
    engine = fig.get_layout_engine()
    if engine is None or type(engine).__name__ == "PlaceHolderLayoutEngine":   # frozen already
        return
    for _ in range(passes):
        engine.execute(fig)
    fig.set_layout_engine("none")
