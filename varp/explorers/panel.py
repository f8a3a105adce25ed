"""What the explorers of notebooks 03 and 04 share: the sliders, the base class that turns their
values into a run of varp's own compiled loop, and the widget panel that redraws when one moves.

An explorer starts from one row of an experiment table, so that its first figure has the caption's
values; each slider replaces one value of that row, and only the sliders that were moved do (a row
value beyond a slider's range, or one of several obstacles' repulsions, stays the row's until its
slider moves). In a batch run (`VARP_BATCH` set: make test, make figures) or without a person at a
frontend (papermill, nbval, nbconvert: they run the kernel with stdin off) `explore` shows that
first figure alone, as a PNG, so that a notebook's stored output is a figure and no widget state.

>>> from varp.checks import positive
>>> s = Slider("alpha", "α (N)", 0.05, 2.0, 0.05, "α, the self-propelling magnitude, N", positive)
>>> s.clip(5.0), s.clip(0.2)
(2.0, 0.2)
>>> s.checked(0.0)
Traceback (most recent call last):
...
ValueError: alpha (α, the self-propelling magnitude, N) must be > 0, got 0.0
"""

from __future__ import annotations

import html
import io
import os
import sys
import time
from dataclasses import dataclass, replace
from typing import Callable

import ipywidgets as widgets
from IPython.display import display

#: The resolution of the widget's PNG (the batch figure uses the notebook's inline settings).
WIDGET_DPI = 72


@dataclass(frozen=True)
class Slider:
    """One slider: the explorer's parameter `name`, its label, range and step, what it is (for
    error messages) and the varp check its value must pass (`varp.checks.positive`, ...).

    >>> from varp.checks import nonnegative
    >>> s = Slider("Cr_O", "C_r", 0.0, 10.0, 0.1, "C_r, the repulsive magnitude", nonnegative)
    >>> s.name, s.low, s.high, s.checked(2.5)
    ('Cr_O', 0.0, 10.0, 2.5)
    """

    name: str
    label: str
    low: float
    high: float
    step: float
    what: str
    check: Callable

    def clip(self, value: float) -> float:
        """`value` inside the slider's range (where a row's own value beyond it is shown).

        >>> from varp.checks import positive
        >>> s = Slider("alpha", "α (N)", 0.05, 2.0, 0.05, "α, the self-propelling magnitude, N", positive)
        >>> s.clip(5.0), s.clip(0.0), s.clip(0.4)
        (2.0, 0.05, 0.4)
        """
        return min(max(float(value), self.low), self.high)

    def checked(self, value) -> float:
        """`value`, checked by varp: a ValueError names the slider and what it is.

        >>> from varp.checks import positive
        >>> s = Slider("alpha", "α (N)", 0.05, 2.0, 0.05, "α, the self-propelling magnitude, N", positive)
        >>> s.checked(0.5)
        0.5
        >>> s.checked(float("nan"))
        Traceback (most recent call last):
        ...
        ValueError: alpha (α, the self-propelling magnitude, N) must be finite, got nan
        """
        return self.check(f"{self.name} ({self.what})", value)

    def widget(self, value: float) -> widgets.FloatSlider:
        """The ipywidgets slider, at `value` clipped to the range, redrawing once it is let go.

        >>> from varp.checks import positive
        >>> s = Slider("alpha", "α (N)", 0.05, 2.0, 0.05, "α, the self-propelling magnitude, N", positive)
        >>> w = s.widget(5.0)
        >>> w.value, w.min, w.max, w.description, w.continuous_update
        (2.0, 0.05, 2.0, 'α (N)', False)
        """
        # continuous_update=False: one redraw when the slider is let go, not one per pixel dragged.
        return widgets.FloatSlider(value=self.clip(value), min=self.low, max=self.high, step=self.step,
                                   description=self.label, continuous_update=False, readout_format=".3g",
                                   style={"description_width": "7em"}, layout=widgets.Layout(width="24em"))


class Explorer:
    """One row of a table, the sliders that replace its values, and a canvas that draws a run.

    A subclass sets in `__init__` `sliders` (a tuple of `Slider`, each named as the table column it
    replaces, the name papermill takes), `defaults` (the sliders' first values: the row's) and `fixed`
    (columns fixed for every redraw); it builds the set-up in `setup(overrides)`, runs it in `simulate(setup)` (varp's compiled
    loop), summarises a run in `summary(setup, run)` and makes its canvas in `make_canvas()` (an
    object with `.figure` and `.update(setup, run, title)`, from `varp.explorers.figures`).

    >>> from varp.explorers.kelly import KellyExplorer
    >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
    >>> [s.name for s in ex.sliders], ex.fixed
    (['alpha', 'Ca_T', 'la_T', 'Cr_O', 'lr_O', 'start_x', 'start_y'], {'t_final': 5})
    """

    sliders: tuple = ()

    def __init__(self):
        self._canvas = None
        self.last = None        # (set-up, run) of the last figure drawn

    @property
    def canvas(self):
        """The figure and its artists, made on the first draw and updated in place after it.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> type(ex.canvas).__name__, ex.canvas is ex.canvas       # made once
        ('KellyCanvas', True)
        """
        if self._canvas is None:
            self._canvas = self.make_canvas()
        return self._canvas

    def overrides(self, **values) -> dict:
        """The table overrides of the slider values `values`, checked: an error names its slider.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> ex.overrides(alpha=0.5, Cr_O=2.0)          # the obstacles' C_r: one value for every obstacle
        {'t_final': 5, 'alpha': 0.5, 'Cr_O': '2.0'}
        >>> ex.overrides(beta=9.0)
        Traceback (most recent call last):
        ...
        ValueError: 'beta' is not a slider of the explorer; sliders: alpha, Ca_T, la_T, Cr_O, lr_O, start_x, start_y
        """
        by_name = {s.name: s for s in self.sliders}
        out = dict(self.fixed)
        for name, value in values.items():
            if name not in by_name:
                raise ValueError(f"{name!r} is not a slider of the explorer; sliders: {', '.join(by_name)}")
            value = by_name[name].checked(value)
            # The obstacles' C_r, l_r are list columns: one value applies to every obstacle.
            out[name] = repr(value) if name.endswith("_O") else value
        return out

    def run(self, **values):
        """(set-up, run) of the row with the slider values `values` (none: the row's own).

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> setup, run = ex.run(alpha=0.5)
        >>> setup.alpha, len(run), round(float(run["t"].iloc[-1]), 6)
        (0.5, 501, 5.0)
        """
        setup = self.setup(self.overrides(**values))
        return setup, self.simulate(setup)

    def draw(self, **values):
        """Run at the slider values `values` and redraw the canvas's artists; returns the Figure.

        A value that varp refuses raises its ValueError before anything is redrawn.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> fig = ex.draw(alpha=0.5)
        >>> fig is ex.canvas.figure, ex.canvas.title.get_text(), ex.last[0].alpha
        (True, 'Fig 3 (fig03); alpha = 0.5', 0.5)
        """
        setup, run = self.run(**values)
        changed = ", ".join(f"{k} = {v:g}" for k, v in values.items())
        self.canvas.update(setup, run, self.title(setup) + (f"; {changed}" if changed else ""))
        self.last = (setup, run)
        return self.canvas.figure

    def figure(self, **values):
        """The figure at `values` (the sliders' names, e.g. `alpha=0.4`), as a matplotlib Figure, in a
        notebook or anywhere else: in a script, `KellyExplorer("fig03").figure(alpha=0.4).savefig("a.png")`.
        A value that varp refuses raises its ValueError.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> ex.figure(start_x=2.0).get_size_inches().tolist(), ex.last[0].start
        ([11.0, 4.4], (2.0, 0.0))
        """
        return self.draw(**values)

    def show(self, **values) -> None:
        """In a notebook, the figure at `values`, inline, and its summary line (what a batch run stores).
        Outside one (a script, a terminal) there is nowhere to draw it inline: the summary is printed
        with a hint to `figure`, which returns the Figure to save.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> ex.show(alpha=0.5)
        does not reach the target (within 0.5 m) in 5 s; nearest an obstacle: 12.36 m
        (not in a notebook, so nothing is drawn: KellyExplorer(...).figure(...) returns the Figure, e.g. to .savefig('explorer.png'))
        """
        fig = self.draw(**values)
        print(self.summary(*self.last))
        if in_notebook():
            display(fig)
        else:
            print(f"(not in a notebook, so nothing is drawn: {type(self).__name__}(...).figure(...) returns "
                  "the Figure, e.g. to .savefig('explorer.png'))")


def source_sliders(setup) -> dict:
    """The sliders α, C_a, ℓ_a, C_r, ℓ_r that every explorer has, named as the table's columns (the
    names papermill takes): {column: first value}. C_r and ℓ_r are the obstacles' repulsion (Cr_O,
    lr_O; the largest of several different ones, as in Fig 6) when the row has obstacles, else the
    target's own (Cr_T, lr_T).

    >>> from varp.kelly.setups import kelly_setup
    >>> source_sliders(kelly_setup("fig03"))
    {'alpha': 0.2, 'Ca_T': 4.0, 'la_T': 5.0, 'Cr_O': 3.0, 'lr_O': 0.5}
    >>> list(source_sliders(kelly_setup("fig02")))          # no obstacles: the target's C_r, l_r
    ['alpha', 'Ca_T', 'la_T', 'Cr_T', 'lr_T']
    """
    if setup.obstacles:
        return {"alpha": setup.alpha, "Ca_T": setup.target.Ca, "la_T": setup.target.la,
                "Cr_O": max(o.Cr for o in setup.obstacles), "lr_O": max(o.lr for o in setup.obstacles)}
    return {"alpha": setup.alpha, "Ca_T": setup.target.Ca, "la_T": setup.target.la, "Cr_T": setup.target.Cr,
            "lr_T": setup.target.lr}


def named_sliders(sliders: tuple, names: list) -> tuple:
    """`sliders` (α, C_a, ℓ_a, C_r, ℓ_r, then the start's two, in that order) renamed `names`: the
    columns they replace, so that a slider and the papermill parameter have one name.

    >>> from varp.explorers.kelly import SLIDERS
    >>> [s.name for s in named_sliders(SLIDERS, ["alpha", "Ca_T", "la_T", "Cr_T", "lr_T", "x0", "y0"])]
    ['alpha', 'Ca_T', 'la_T', 'Cr_T', 'lr_T', 'x0', 'y0']
    >>> named_sliders(SLIDERS, ["alpha"])
    Traceback (most recent call last):
    ...
    ValueError: 7 sliders need 7 names, got ['alpha']
    """
    if len(names) != len(sliders):
        raise ValueError(f"{len(sliders)} sliders need {len(sliders)} names, got {names}")
    return tuple(replace(s, name=n) for s, n in zip(sliders, names))


def _kernel():
    """The Jupyter kernel this code runs in, or None (a script, a terminal, plain IPython)."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return getattr(shell, "kernel", None)


def in_notebook() -> bool:
    """Whether this runs in a Jupyter kernel (a notebook, papermill, nbval), where `display` draws a
    figure inline, rather than in a script or a terminal, where it would print `Figure(1100x440)`.

    >>> in_notebook()           # a doctest runs in no Jupyter kernel
    False
    """
    return _kernel() is not None


def interactive() -> bool:
    """Whether to show sliders: in a Jupyter kernel driven by a person's frontend (JupyterLab,
    Notebook, VS Code: they let the kernel ask for input), unless VARP_BATCH is set. papermill,
    nbconvert and nbval run kernels with stdin off; their stored outputs must be the static figure.

    >>> interactive()           # no Jupyter kernel here, so no frontend to drag a slider
    False
    """
    if os.environ.get("VARP_BATCH"):
        return False
    return bool(getattr(_kernel(), "_allow_stdin", False))


def png(fig, dpi: int = WIDGET_DPI) -> bytes:
    """The figure as PNG bytes (this renders it: the canvas draw is part of a redraw's time).

    >>> from matplotlib.figure import Figure
    >>> data = png(Figure(figsize=(2, 1)), dpi=50)
    >>> data[:8], int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")    # width, height
    (b'\\x89PNG\\r\\n\\x1a\\n', 100, 50)
    """
    buf = io.BytesIO()
    # The fastest zlib level: a redraw's PNG is shown once, and level 6 costs it some 20 ms more.
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None}, pil_kwargs={"compress_level": 1})
    return buf.getvalue()


class Panel:
    """An explorer's sliders, its figure (a PNG image that each redraw replaces) and a message line
    (the run's summary and the redraw time, or the ValueError of a value varp refuses).

    `update(**values)` is what a slider does, callable from code as well: `panel.update(la_T=0.0)`
    shows varp's message and keeps the figure and the values as they were.

    >>> from varp.explorers.kelly import KellyExplorer
    >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
    >>> panel = Panel(ex, dpi=10)
    >>> list(panel.controls)[:3], panel.controls["alpha"].value, panel.values, bytes(panel.image.value[1:4])
    (['alpha', 'Ca_T', 'la_T'], 0.2, {}, b'PNG')
    """

    def __init__(self, explorer: Explorer, dpi: int = WIDGET_DPI):
        self.explorer, self.dpi = explorer, dpi
        self.values = {}         # the sliders moved so far and their values
        self.controls = {s.name: s.widget(explorer.defaults[s.name]) for s in explorer.sliders}
        self.image = widgets.Image(format="png")
        self.message = widgets.HTML()
        for name, w in self.controls.items():
            w.observe(lambda change, name=name: self.update(**{name: change["new"]}), names="value")
        # Rows: α alone, then pairs in the sliders' order (C_a ℓ_a, C_r ℓ_r, the start's two).
        w = list(self.controls.values())
        rows = [widgets.HBox(w[:1])] + [widgets.HBox(w[i:i + 2]) for i in range(1, len(w), 2)]
        self.widget = widgets.VBox([*rows, self.message, self.image])
        self.update()

    def update(self, **values) -> bool:
        """Redraw with `values` on top of the sliders moved before; False (and varp's message shown)
        when varp refuses them.

        >>> from varp.explorers.kelly import KellyExplorer
        >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
        >>> panel = Panel(ex, dpi=10)
        >>> panel.update(la_T=0.0), panel.values
        (False, {})
        >>> print(panel.message.value)
        <span style='color:#b00'>not run: la_T (ℓ_a, the target&#x27;s attractive range, m) must be &gt; 0, got 0.0</span>
        """
        wanted = {**self.values, **values}
        start = time.perf_counter()
        try:
            fig = self.explorer.draw(**wanted)
            self.image.value = png(fig, self.dpi)
        except ValueError as err:
            self.message.value = f"<span style='color:#b00'>not run: {html.escape(str(err))}</span>"
            return False
        self.values = wanted
        self.message.value = (f"{html.escape(self.explorer.summary(*self.explorer.last))} "
                              f"<span style='color:#888'>(redrawn in {time.perf_counter() - start:.2f} s)</span>")
        return True

    def _ipython_display_(self):
        display(self.widget)


def explore(explorer: Explorer, with_sliders: bool | None = None):
    """Show `explorer`'s first figure, with sliders that redraw it when `with_sliders` (None:
    `interactive()`). Returns the `Panel`, or None when only the figure is shown.

    >>> from varp.explorers.kelly import KellyExplorer
    >>> ex = KellyExplorer("fig03", t_final=5)          # Fig 3's row, a 5 s run
    >>> explore(ex, with_sliders=False)
    does not reach the target (within 0.5 m) in 5 s; nearest an obstacle: 12.61 m
    (not in a notebook, so nothing is drawn: KellyExplorer(...).figure(...) returns the Figure, e.g. to .savefig('explorer.png'))
    """
    if not (interactive() if with_sliders is None else with_sliders):
        explorer.show()
        return None
    panel = Panel(explorer)
    display(panel)
    return panel
