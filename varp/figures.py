"""What every figure of the report shares: one matplotlib style (`report.mplstyle`), the page it is
laid out for (7.2 in wide, no text under 7 pt: `print_check`), a header with each claim's verdict
(`header`), the colour scale of a potential, titles that carry a caption's parameters in the paper's
symbols (saving them, checked, is `varp.saving`).

A title marks with a dagger (†) the values the paper does not state, which we chose (each table's
`chosen` column says which, its `why` column why):

>>> parameter_text("alpha", 0.2), parameter_text("Cr_O", (2.0, 3.0, 3.0, 2.0), chosen=True)
('$\\\\alpha$ = 0.2', '$C_r^O$ = (2, 3, 3, 2)†')
>>> radians_text(270.0), radians_text(46.0)
('3π/2', '0.80')
>>> print(symbols("theta(0) = 3pi/2 rad, psi = 0"))
$\\theta$(0) = 3π/2 rad, $\\psi$ = 0
>>> print(symbols("variant: Fig 9 with C_a and l_a swapped, alpha = 0.5, C_r^O = 0"))
variant: Fig 9 with $C_a$ and $\\ell_a$ swapped, $\\alpha$ = 0.5, $C_r^O$ = 0
"""

from __future__ import annotations

import functools
import math
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
from matplotlib import colors, style
from matplotlib.backends.backend_agg import RendererAgg
from matplotlib.cm import ScalarMappable
from matplotlib.figure import FigureBase
from matplotlib.font_manager import FontProperties
from matplotlib.text import Text


STYLE = Path(__file__).with_name("report.mplstyle")
CHOSEN_NOTE = "† our choice: the paper does not state it"

# The paper's symbols for the tables' columns (mathtext).
SYMBOLS = {"alpha": r"\alpha", "beta": r"\beta", "psi": r"\psi", "mu": r"\mu", "h": "h",
           "Ca_T": "C_a^T", "la_T": r"\ell_a^T", "Cr_T": "C_r^T", "lr_T": r"\ell_r^T",
           "Ca_O": "C_a^O", "Cr_O": "C_r^O", "lr_O": r"\ell_r^O", "t_final": "t_f",
           "theta0": r"\theta(0)", "steps": r"\mathrm{steps}"}

# The potential's colours: the target's pit blue and the obstacles' spikes brown, as the paper's
# captions describe them (the red of the trajectory stays distinct from both), white in between.
POTENTIAL_CMAP = colors.LinearSegmentedColormap.from_list(
    "varp_potential", ["#08306b", "#2171b5", "#9ecae1", "#f7f7f7", "#fdd0a2", "#e6550d", "#7f2704"])
PIT_CMAP = colors.ListedColormap(POTENTIAL_CMAP(np.linspace(0.0, 0.5, 128)), name="varp_potential_pit")
SPIKE_CMAP = colors.ListedColormap(POTENTIAL_CMAP(np.linspace(0.5, 1.0, 128)), name="varp_potential_spike")


def styled(draw):
    """Draw a figure under the report's style (a decorator for the figure functions); a figure title
    too long for the page is wrapped.

    >>> import matplotlib.figure
    >>> @styled
    ... def draw(title):
    ...     fig = matplotlib.figure.Figure(figsize=(3, 2))
    ...     _ = fig.suptitle(title)
    ...     return fig
    >>> print(draw("a title far too long to fit on one line of a figure three inches wide").get_suptitle())
    a title far too long to fit on one line of a
    figure three inches wide
    """
    @functools.wraps(draw)
    def wrapper(*args, **kwargs):
        with style.context(STYLE):
            fig = draw(*args, **kwargs)
            title = fig.get_suptitle() if isinstance(fig, FigureBase) else ""
            if title:
                width = fig.get_size_inches()[0] - 0.25
                fig.suptitle("\n".join(line for part in title.split("\n")
                                        for line in wrap(part, 9.0, width=width, indent="")))
            return fig
    return wrapper


def potential_scale(V, centre=None) -> tuple:
    """The colour map and norm of a potential: its full range, unclipped, with the far field at the
    scale's white centre, so the pit and the spikes each get their half of the colours and neither
    saturates the other. The far field is `centre` if given (e.g. 0 on S^2, where every source's
    potential decays to 0), else V's median. A potential that is all pit (or all spikes) gets only
    the blue (or brown) half of the colours, from its extreme to the white far field.

    >>> cmap, norm = potential_scale([-2.5, -1.0, -0.001], centre=0.0)
    >>> cmap.name, float(norm(0.0))
    ('varp_potential_pit', 1.0)
    >>> cmap, norm = potential_scale([-2.0, 0.0, 3.0], centre=0.0)
    >>> cmap.name, float(norm(0.0))
    ('varp_potential', 0.5)
    """
    V = np.asarray(V, dtype=float)
    lo, hi = float(V.min()), float(V.max())
    mid = float(np.median(V)) if centre is None else float(centre)
    span = max(hi - lo, 1e-12)
    if mid >= hi - 1e-3 * span:
        return PIT_CMAP, colors.Normalize(vmin=lo, vmax=max(mid, hi))
    if mid <= lo + 1e-3 * span:
        return SPIKE_CMAP, colors.Normalize(vmin=min(mid, lo), vmax=hi)
    return POTENTIAL_CMAP, colors.TwoSlopeNorm(vmin=lo, vcenter=mid, vmax=hi)


def _number(v) -> str:
    if isinstance(v, (tuple, list)):
        if len(set(v)) == 1:
            return _number(v[0])
        return "(" + ", ".join(_number(x) for x in v) + ")"
    return f"{v:g}" if isinstance(v, float) else str(v)


#: How a figure marks a value that a run's override set (the caption line ends with OVERRIDDEN_NOTE).
OVERRIDDEN_MARK = "*"
OVERRIDDEN_NOTE = "(* set by this run)"


def marks(row: dict, *columns) -> str:
    """The marks of a value a caption shows from `columns` of a row: † if we chose one of them, * if
    the run's override set one.

    >>> marks({"chosen": ("start_y",), "overridden": ("start_x",)}, "start_x", "start_y"), marks({}, "h")
    ('†*', '')
    """
    chosen = set(columns) & set(row.get("chosen", ()))
    overridden = set(columns) & set(row.get("overridden", ()))
    return ("†" if chosen else "") + (OVERRIDDEN_MARK if overridden else "")


def parameter_text(name: str, value, chosen: bool = False, unit: str = "", overridden: bool = False) -> str:
    """'$\\alpha$ = 0.2', in the paper's symbol, with its unit, a dagger if we chose it, and a star
    if the run's override set it.

    >>> parameter_text("t_final", 400.0, unit="s", overridden=True)
    '$t_f$ = 400 s*'
    """
    text = f"${SYMBOLS.get(name, name)}$ = {value if isinstance(value, str) else _number(value)}"
    return text + (f" {unit}" if unit else "") + ("†" if chosen else "") + (OVERRIDDEN_MARK if overridden else "")


def radians_text(degrees: float) -> str:
    """An angle given in degrees, in radians as the paper writes them: a multiple of π/2 as a
    fraction of π, any other to two decimals.

    >>> radians_text(90.0), radians_text(180.0), radians_text(0.0), radians_text(30.0)
    ('π/2', 'π', '0', '0.52')
    """
    q = Fraction(degrees / 180.0).limit_denominator(2)
    if math.isclose(float(q) * 180.0, degrees, abs_tol=1e-9):
        if q == 0:
            return "0"
        num = "" if q.numerator == 1 else str(q.numerator)
        return f"{num}π" + ("" if q.denominator == 1 else f"/{q.denominator}")
    return f"{math.radians(degrees):.2f}"


def caption_line(row: dict, names, units: dict | None = None) -> str:
    """The parameters `names` of a table row, comma-separated, the chosen ones marked.

    >>> print(caption_line({"alpha": 0.2, "h": 0.01, "chosen": ("h",)}, ["alpha", "h"], {"h": "s"}))
    $\\alpha$ = 0.2, $h$ = 0.01 s†
    """
    units = units or {}
    chosen = set(row.get("chosen", ()))
    overridden = set(row.get("overridden", ()))
    return ", ".join(parameter_text(n, row[n], n in chosen, units.get(n, ""), n in overridden) for n in names)


_GREEK = re.compile(r"\b(alpha|beta|psi|mu|theta|omega)\b")
_RANGES = re.compile(r"\b([Cl])_([ar])(\^[OT])?")
_PI = re.compile(r"(?<![A-Za-z])pi(?![A-Za-z])")


def symbols(text: str) -> str:
    """A table's plain-text label with the paper's symbols in mathtext: alpha, C_a, l_r^O, ...

    >>> print(symbols("alpha = 0.5, l_r^O = 2"))
    $\\alpha$ = 0.5, $\\ell_r^O$ = 2
    """
    text = _PI.sub("π", _GREEK.sub(lambda m: f"$\\{m.group(1)}$", text))
    return _RANGES.sub(lambda m: "$" + ("C" if m.group(1) == "C" else "\\ell") + f"_{m.group(2)}"
                       + (m.group(3) or "") + "$", text)


# ---------------------------------------------------------------- print size
#: The page a figure is laid out for (inches): a journal's full text width, and a page's height
#: less its caption. No text of a saved figure is smaller than SMALLEST_FONT points at that size.
PAGE_WIDTH = 7.2
PAGE_HEIGHT = 9.0
SMALLEST_FONT = 7.0
DPI = 150     # the PNGs': a 7.2 in figure is 1080 px wide, 7 pt text 15 px tall

#: Okabe and Ito's palette, safe for the common colour-vision deficiencies (the style's colour cycle).
OKABE_ITO = {"blue": "#0072B2", "orange": "#E69F00", "green": "#009E73", "vermillion": "#D55E00",
             "purple": "#CC79A7", "sky": "#56B4E9", "yellow": "#F0E442", "black": "#000000"}

#: A verdict's mark and colour: the mark tells it without the colour.
VERDICT_MARK = {"holds": "✓", "fails": "✗", "inconclusive": "?"}
VERDICT_COLOUR = {"holds": OKABE_ITO["green"], "fails": OKABE_ITO["vermillion"], "inconclusive": "0.35"}


def texts_of(fig) -> list:
    """Every non-empty text a drawing of the figure draws (titles, labels, tick labels, legends):
    recorded as matplotlib draws them, so a hidden axis' labels do not count.

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure(figsize=(2, 2))
    >>> _ = fig.suptitle("hello", fontsize=8)
    >>> [t.get_text() for t in texts_of(fig)]
    ['hello']
    """
    drawn = []
    draw = Text.draw

    def recording(self, renderer):
        if self.get_visible() and self.get_text().strip():
            drawn.append(self)
        return draw(self, renderer)
    Text.draw = recording
    try:
        fig.draw_without_rendering()
    finally:
        Text.draw = draw
    return list(dict.fromkeys(drawn))


def print_check(fig, name: str = "figure") -> float:
    """Refuse a figure that is not laid out for the report's page: wider than PAGE_WIDTH, taller than
    PAGE_HEIGHT, or with any text under SMALLEST_FONT points at that size. Returns its smallest font.

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure(figsize=(7.2, 3))
    >>> _ = fig.suptitle("seven points", fontsize=7)
    >>> print_check(fig)
    7.0
    >>> _ = fig.text(0.5, 0.5, "six points", fontsize=6)
    >>> print_check(fig, "fig99.png")
    Traceback (most recent call last):
    ...
    ValueError: fig99.png: text under 7 pt at print size: 'six points' at 6 pt
    >>> _ = fig.texts[-1].set(fontsize=8, x=0.97)
    >>> print_check(fig, "fig99.png")
    Traceback (most recent call last):
    ...
    ValueError: fig99.png: text cut at the figure's edge: 'six points'
    >>> print_check(matplotlib.figure.Figure(figsize=(15, 11.2)), "fig03.png")
    Traceback (most recent call last):
    ...
    ValueError: fig03.png: 15 x 11.2 in; the report's page takes at most 7.2 x 9 in
    """
    w, h = (float(v) for v in fig.get_size_inches())
    if w > PAGE_WIDTH + 1e-9 or h > PAGE_HEIGHT + 1e-9:
        raise ValueError(f"{name}: {w:g} x {h:g} in; the report's page takes at most "
                         f"{PAGE_WIDTH:g} x {PAGE_HEIGHT:g} in")
    texts = texts_of(fig)
    if not texts:
        return SMALLEST_FONT
    small = min(texts, key=lambda t: t.get_fontsize())
    if small.get_fontsize() < SMALLEST_FONT - 1e-9:
        raise ValueError(f"{name}: text under {SMALLEST_FONT:g} pt at print size: "
                         f"{small.get_text()[:60]!r} at {small.get_fontsize():g} pt")
    box = fig.bbox
    cut = [t for t in texts if not _inside(t.get_window_extent(), box)]
    if cut:
        raise ValueError(f"{name}: text cut at the figure's edge: " + "; ".join(repr(t.get_text()[:60]) for t in cut[:3]))
    return float(small.get_fontsize())


def _inside(extent, box, slack: float = 2.0) -> bool:
    """Whether a text's extent (display units) lies within the figure's box, give or take `slack` px."""
    return (extent.x0 >= box.x0 - slack and extent.x1 <= box.x1 + slack
            and extent.y0 >= box.y0 - slack and extent.y1 <= box.y1 + slack)


# ---------------------------------------------------------------- the header: title, caption, verdicts
@functools.lru_cache(maxsize=1)
def _measurer() -> RendererAgg:
    return RendererAgg(10, 10, DPI)      # at the PNG's dpi: its hinted glyphs are some 4 % wider than the PDF's


def _width(text: str, font) -> float:
    """The width in points of a line of text (mathtext included) in `font`, as the PNG draws it.

    >>> 30 < _width("hello world", FontProperties(size=7)) < 45
    True
    """
    w = _measurer().get_text_width_height_descent(text, font, ismath=text.count("$") >= 2)[0]
    return 72.0 * float(w) / DPI


def wrap(text: str, size: float, width: float = PAGE_WIDTH - 0.25, indent: str = "    ",
         weight: str = "normal") -> list:
    """Lines of `text` that each fit `width` inches at `size` points (words kept whole; mathtext spans,
    which hold no spaces, too); a continued line starts with `indent`.

    >>> wrap("short", 7)
    ['short']
    >>> len(wrap("word " * 60, 7)) > 1
    True
    """
    lines = []
    with style.context(STYLE):
        font = FontProperties(size=size, weight=weight)
        for paragraph in text.split("\n"):
            line = ""
            for word in paragraph.split(" "):
                trial = f"{line} {word}" if line else word
                if line and _width(trial, font) > 72.0 * width:
                    lines.append(line)
                    line = indent + word
                else:
                    line = trial
            lines.append(line)
    return lines


def verdict_line(r) -> tuple:
    """One claim's verdict as a figure shows it: (verdict, text), with the measured value against the
    rule, from a row of a claims table (`varp.claims.evaluate`).

    >>> verdict_line({"verdict": "fails", "claim": "reaches the target by t_f", "metric": "min_target_distance",
    ...               "value": 10.1, "rule": "<= 0.5 ±10%", "cls": "absolute", "source": "implied"})
    ('fails', '✗ fails: (implied) reaches the target by t_f. Measured: min target distance = 10.1; holds if <= 0.5 ±10%')
    """
    value = r["value"]
    shown = "undefined" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.3g}"
    source = r.get("source", "stated")
    claim = r["claim"] if source == "stated" or r["claim"].startswith("(") else f"({source}) {r['claim']}"
    note = " [by construction: follows from the parameters]" if r.get("cls") == "construction" else ""
    return r["verdict"], (f"{VERDICT_MARK[r['verdict']]} {r['verdict']}: {claim}. Measured: "
                          f"{r['metric'].replace('_', ' ')} = {shown}; holds if {r['rule']}{note}")


def verdict_summary(table) -> str:
    """'3 of 5 claims hold, 2 fail' (by-construction claims counted apart).

    >>> import pandas as pd
    >>> verdict_summary(pd.DataFrame({"verdict": ["holds", "fails", "holds"], "cls": ["absolute"] * 3}))
    'claims: 2 of 3 hold, 1 fails'
    """
    judged = table[table["cls"] != "construction"]
    counts = judged["verdict"].value_counts()
    parts = [f"{counts.get('holds', 0)} of {len(judged)} hold"]
    parts += [f"{counts[v]} {'fails' if counts[v] == 1 else 'fail'}" if v == "fails" else f"{counts[v]} {v}"
              for v in ("fails", "inconclusive") if counts.get(v, 0)]
    built = len(table) - len(judged)
    return "claims: " + ", ".join(parts) + (f"; {built} by construction" if built else "")


HEADER_SIZES = {"title": 9.0, "caption": 7.0, "verdict": 7.0}
LINE_SPACING = 1.32
MATH_SPACING = 1.55


def header(fig, title: str, caption: str = "", table=None, source: str = "", texts=(), body_height=None):
    """Split `fig` into a header and a body and return the body (a subfigure to draw the panels in);
    with `body_height` (inches) the figure is made as tall as the header and that body (at most the
    page's height).

    The header holds the title (the outcome first: how many claims hold), the caption's parameters in
    one line (shared by every panel, so panel titles keep only what differs; with what † means when
    it, the title or any of `texts`, the panel titles, has one) and one line per claim of `table` (a
    claims table, `varp.claims.evaluate`): its verdict, mark and colour, the measured value and the rule. The lines are kept on the figure (`fig.verdicts`) for the saved file's metadata.

    >>> import matplotlib.figure, pandas as pd
    >>> fig = matplotlib.figure.Figure(figsize=(7.2, 3))
    >>> table = pd.DataFrame([dict(experiment="fig03", claim="reaches the target", verdict="holds", cls="absolute",
    ...                            metric="min_target_distance", value=0.12, rule="<= 0.5 ±10%")])
    >>> body = header(fig, "Fig 3", "alpha = 0.2", table)
    >>> type(body).__name__, fig.verdicts
    ('SubFigure', ['fig03: holds: reaches the target'])
    >>> [t.get_text() for t in fig.subfigs[0].texts][:2]
    ['Fig 3 — claims: 1 of 1 hold', 'alpha = 0.2']
    """
    lines = []
    if any("†" in t for t in (title, caption, *texts)):     # what the dagger means, once per figure
        caption = (caption + "; " if caption else "") + CHOSEN_NOTE
    if table is not None and len(table):
        title = f"{title} — {verdict_summary(table)}"
    lines += [(t, "title", "black") for t in wrap(title, HEADER_SIZES["title"], weight="bold")]
    if caption:
        lines += [(t, "caption", "0.25") for t in wrap(caption, HEADER_SIZES["caption"])]
    fig.verdicts = []
    if table is not None:
        several = table["experiment"].nunique() > 1      # a figure of panels: say whose claim it is
        for r in table.to_dict("records"):
            verdict, text = verdict_line(r)
            text = f"{r['experiment']} {text}" if several else text
            fig.verdicts.append(f"{r['experiment']}: {verdict}: {r['claim']}")
            lines += [(t, "verdict", VERDICT_COLOUR[verdict]) for t in wrap(symbols(text), HEADER_SIZES["verdict"])]
        if source:
            lines.append((f"verdicts: {source}, judged by varp.claims on this run" if len(table)
                          else f"no claim about this figure in {source}: a study of ours, not judged",
                          "caption", "0.35"))
    # a line with mathtext (sub- and superscripts) takes more room, or its scripts touch the next line
    heights = [HEADER_SIZES[kind] * (MATH_SPACING if "$" in text else LINE_SPACING) / 72.0 for text, kind, _ in lines]
    top_in = sum(heights) + 0.1
    if body_height is not None:
        fig.set_size_inches(fig.get_size_inches()[0], min(PAGE_HEIGHT, top_in + body_height))
    W, H = fig.get_size_inches()
    head, body = fig.subfigures(2, 1, height_ratios=[top_in, H - top_in], hspace=0.0)
    y = 1.0 - 0.05 / top_in
    for (text, kind, colour), h in zip(lines, heights):
        head.text(0.08 / W, y, text, fontsize=HEADER_SIZES[kind], color=colour, ha="left", va="top",
                  fontweight="bold" if kind == "title" else "normal")
        y -= h / top_in
    return body


def joined_legend(*axes) -> tuple:
    """(handles, labels) of several axes' legend entries, one after another, for one legend of a row.

    >>> import matplotlib.figure
    >>> a, b = matplotlib.figure.Figure().subplots(1, 2)
    >>> _ = a.plot([0], label="x"), b.plot([0], label="y")
    >>> joined_legend(a, b)[1]
    ['x', 'y']
    """
    handles, labels = [], []
    for ax in axes:
        h, lab = ax.get_legend_handles_labels()
        handles += h
        labels += lab
    return handles, labels


def titled(fig, title, claims=None, source: str = "", body_height=None):
    """A figure's title: a plain title when no claims are given, else the header of `header` (the title
    with how many claims hold and one line per claim); returns what to draw the panels in.

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure()
    >>> titled(fig, "Fig 2") is fig, fig.get_suptitle()
    (True, 'Fig 2')
    """
    if claims is None:
        if title:
            fig.suptitle(title)
        return fig
    return header(fig, title or "", "", claims, source, body_height=body_height)


def potential_colorbar(fig, norm, cmap, ax, label: str, **kwargs):
    """A potential's colour bar, ticked on both halves of a two-slope scale (the pit below the far
    field, the spikes above it, each linear on its own half, so the bar says it is not linear).

    >>> import matplotlib.figure
    >>> fig = matplotlib.figure.Figure()
    >>> cmap, norm = potential_scale([-2.0, 0.0, 3.0], centre=0.0)
    >>> bar = potential_colorbar(fig, norm, cmap, fig.subplots(), "V")
    >>> [t.get_text() for t in bar.ax.get_yticklabels()], bar.ax.get_ylabel()
    (['-2', '-1', '0', '1.5', '3'], 'V\\nnon-linear: each side of 0 linear')
    """
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, **kwargs)
    if isinstance(norm, colors.TwoSlopeNorm):
        lo, mid, hi = float(norm.vmin), float(norm.vcenter), float(norm.vmax)
        bar.set_ticks([lo, (lo + mid) / 2, mid, (mid + hi) / 2, hi],
                      labels=[f"{v:.2g}" for v in (lo, (lo + mid) / 2, mid, (mid + hi) / 2, hi)])
        label += f"\nnon-linear: each side of {mid:g} linear"
    bar.set_label(label, fontsize=7)
    bar.ax.tick_params(labelsize=7)
    return bar
