"""What every figure of the report shares: one matplotlib style (`report.mplstyle`), the colour
scale of a potential, and titles that carry a caption's parameters in the paper's symbols.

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


def with_chosen_note(title: str, *texts: str) -> str:
    """`title`, and a line saying what † means when it or any of `texts` (panel titles) has one.

    >>> with_chosen_note("Fig 2", "target (12, 12)†").splitlines()[-1] == CHOSEN_NOTE
    True
    >>> with_chosen_note("Fig 2", "alpha = 0.2")
    'Fig 2'
    """
    return title + (f"\n{CHOSEN_NOTE}" if any("†" in t for t in (title, *texts)) else "")


def styled(draw):
    """Draw a figure under the report's style (a decorator for the figure functions)."""
    @functools.wraps(draw)
    def wrapper(*args, **kwargs):
        with style.context(STYLE):
            return draw(*args, **kwargs)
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
    if the run's override set it."""
    text = f"${SYMBOLS.get(name, name)}$ = {value if isinstance(value, str) else _number(value)}"
    return text + (f" {unit}" if unit else "") + ("†" if chosen else "") + (OVERRIDDEN_MARK if overridden else "")


def radians_text(degrees: float) -> str:
    """An angle given in degrees, in radians as the paper writes them: a multiple of π/2 as a
    fraction of π, any other to two decimals."""
    q = Fraction(degrees / 180.0).limit_denominator(2)
    if math.isclose(float(q) * 180.0, degrees, abs_tol=1e-9):
        if q == 0:
            return "0"
        num = "" if q.numerator == 1 else str(q.numerator)
        return f"{num}π" + ("" if q.denominator == 1 else f"/{q.denominator}")
    return f"{math.radians(degrees):.2f}"


def caption_line(row: dict, names, units: dict | None = None) -> str:
    """The parameters `names` of a table row, comma-separated, the chosen ones marked."""
    units = units or {}
    chosen = set(row.get("chosen", ()))
    overridden = set(row.get("overridden", ()))
    return ", ".join(parameter_text(n, row[n], n in chosen, units.get(n, ""), n in overridden) for n in names)


_GREEK = re.compile(r"\b(alpha|beta|psi|mu|theta|omega)\b")
_RANGES = re.compile(r"\b([Cl])_([ar])(\^[OT])?")
_PI = re.compile(r"(?<![A-Za-z])pi(?![A-Za-z])")


def symbols(text: str) -> str:
    """A table's plain-text label with the paper's symbols in mathtext: alpha, C_a, l_r^O, ..."""
    text = _PI.sub("π", _GREEK.sub(lambda m: f"$\\{m.group(1)}$", text))
    return _RANGES.sub(lambda m: "$" + ("C" if m.group(1) == "C" else "\\ell") + f"_{m.group(2)}"
                       + (m.group(3) or "") + "$", text)
