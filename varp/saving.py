"""Saving the report's figures: `print_check`ed for the page (`varp.figures`), atomically (a temporary
file renamed into place, `varp.io.atomic_path`), with no field that varies from run to run, so the same
figure gives the same bytes; a paper figure's layout settled, rounded and frozen first, then written as
a PNG and a PDF of that one layout.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .figures import DPI, print_check
from .io import atomic_path


def save_figure(fig, path, dpi: int = DPI) -> Path:
    """Save a matplotlib Figure to `path` atomically, in the format its suffix names (PNG, or a vector
    PDF for print), without varying metadata.

    The figure must be laid out for the report's page (`varp.figures.print_check`: at most 7.2 x 9 in,
    no text under 7 pt), or nothing is written. The file's metadata records its smallest font, and the
    verdicts the figure shows (`varp.figures.header`), one per line: the PNG's 'Comment' and
    'Description', the PDF's 'Keywords' and 'Subject'.

    >>> import matplotlib.figure, tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "empty.png"
    >>> save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out).name
    'empty.png'
    >>> a = save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out.with_suffix(".pdf")).read_bytes()
    >>> a == save_figure(matplotlib.figure.Figure(figsize=(1, 1)), out.with_suffix(".pdf")).read_bytes()
    True
    >>> save_figure(matplotlib.figure.Figure(figsize=(8, 1)), out)
    Traceback (most recent call last):
    ...
    ValueError: empty.png: 8 x 1 in; the report's page takes at most 7.2 x 9 in
    """
    path = Path(path)
    return _write(fig, path, print_check(fig, path.name), dpi)


def _write(fig, path: Path, smallest: float, dpi: int = DPI) -> Path:
    """Write a figure `print_check` passed (its smallest font `smallest`) to `path`, atomically."""
    fmt = path.suffix.lstrip(".").lower() or "png"
    fonts = f"smallest font {smallest:g} pt; {fig.get_size_inches()[0]:g} x {fig.get_size_inches()[1]:g} in"
    verdicts = "\n".join(getattr(fig, "verdicts", ()))
    # No field that changes from run to run or from machine to machine: same figure, same bytes.
    metadata = {"png": {"Software": None, "Comment": fonts, **({"Description": verdicts} if verdicts else {})},
                "pdf": {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None,
                        "Keywords": fonts, **({"Subject": verdicts} if verdicts else {})},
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


def save_paper_figure(fig, figures_dir, name: str) -> Path:
    """A figure of the paper's (Figures 2-20): `name`.png for the screen and `name`.pdf, a vector copy
    for print (the potential's surface or image stays a raster inside it).

    A constrained layout with colour bars and insets settles on its second pass, so the layout runs
    twice and is then frozen: the PNG, the PDF and the notebook's preview show the same, settled,
    layout, and none of them pays for a third pass (about 0.35 s on Figs 2-14). The frozen layout is
    checked once for both copies.

    >>> import matplotlib.figure, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     png = save_paper_figure(matplotlib.figure.Figure(figsize=(1, 1)), tmp, "fig99")
    ...     png.name, sorted(p.name for p in Path(tmp).iterdir())
    ('fig99.png', ['fig99.pdf', 'fig99.png'])
    """
    settle_layout(fig)
    png = Path(figures_dir) / f"{name}.png"
    smallest = print_check(fig, png.name)
    _write(fig, png, smallest)
    _write(fig, png.with_suffix(".pdf"), smallest)
    return png


def settle_layout(fig, passes: int = 2) -> None:
    """Run a figure's layout engine `passes` times, then freeze its positions (no engine), so that
    every later draw shows this layout without recomputing it.

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure(figsize=(2, 2), layout="constrained")
    >>> ax = fig.subplots()
    >>> ax.set_axis_off()
    >>> settle_layout(fig)
    >>> before = ax.get_position().bounds
    >>> fig.draw_without_rendering()                  # a later draw moves nothing
    >>> type(fig.get_layout_engine()).__name__, [round(float(v), 3) for v in before], ax.get_position().bounds == before
    ('PlaceHolderLayoutEngine', [0.021, 0.021, 0.958, 0.958], True)
    """
    engine = fig.get_layout_engine()
    if engine is None or type(engine).__name__ == "PlaceHolderLayoutEngine":   # frozen already
        return
    fig.set_dpi(DPI)        # text extents (and so the layout) at the dpi the PNG is saved at
    for _ in range(passes):
        engine.execute(fig)
    _round_layout(fig)
    fig.set_layout_engine("none")


def _round_layout(fig, digits: int = 7) -> None:
    """Round every subfigure's box and every axes' position to `digits` decimals of the figure.

    The constrained layout of nested subfigures sums some terms in an order that follows the artists'
    memory addresses, so two runs can place a panel 1e-13 of the page apart: invisible in the PNG, but
    written into the PDF's coordinates. Rounded (1e-7 of a 7.2 in page is 0.05 µm), the same figure
    gives the same bytes.
    """
    def subfigures(f):
        for sf in f.subfigs:
            yield sf
            yield from subfigures(sf)
    for sf in subfigures(fig):
        sf.bbox_relative.set_points(np.round(sf.bbox_relative.get_points(), digits))
    for ax in fig.axes:
        ax.set_position(np.round(ax.get_position(original=True).bounds, digits), which="original")
