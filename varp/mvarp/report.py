"""What notebook 04 calls: run the S^2 panels of Figures 15-20, draw them, save them, judge the claims;
(notebook 07 re-judges them across the unstated values and ±5 % changes: varp.studies.support).

>>> report = SphereReport(experiment="fig15", figures_dir=None)
>>> report.panels_of("fig15")
['fig15a', 'fig15b', 'fig15c', 'fig15d']
"""

from __future__ import annotations

import pandas as pd

from .. import claims as C
from ..figures import OVERRIDDEN_NOTE, caption_line, marks
from ..saving import save_paper_figure
from ..paths import DATA
from .figures import potential_extremes, sphere_figure
from .metrics import metrics
from .setups import SPHERE_TABLE, figure_of, sphere_rows, sphere_setup

SPHERE_CLAIMS = DATA / "sphere_claims.csv"


class SphereReport(C.ClaimsReport):
    """The S^2 experiments of one notebook run.

    Parameters
    ----------
    experiment : str
        "all", a figure ("fig15": all its panels) or one panel ("fig15d"), or several of these
        separated by spaces.
    overrides : dict
        Values replacing the table's for the selected panels (None entries are ignored); not with
        "all". Such a run must write its figures outside the committed `figures/`.
    figures_dir : path or None
        Where figures are saved (None: not saved).
    method : str
        The integrator passed to `mvarp.simulate` ("euler", eq 52, by default).

    >>> report = SphereReport("fig15d", {"steps": 10})
    >>> report.selected, report.setup("fig15d").steps, report.figures_dir
    (['fig15d'], 10, None)
    >>> SphereReport("all", {"steps": 10})
    Traceback (most recent call last):
    ...
    ValueError: overrides ['steps'] need a figure or a panel, not experiment = 'all'
    """

    def __init__(self, experiment: str = "all", overrides: dict | None = None, figures_dir=None,
                 method: str = "euler"):
        super().__init__(sphere_rows(), SPHERE_CLAIMS, "sphere", overrides, figures_dir, method)
        figures = sorted({figure_of(p) for p in self.rows})
        if not isinstance(experiment, str):
            raise ValueError(f"experiment must be 'all', a figure or a panel of {SPHERE_TABLE.name}, "
                             f"got {experiment!r}")
        if experiment == "all":
            if self.overrides:
                raise ValueError(f"overrides {sorted(self.overrides)} need a figure or a panel, "
                                 "not experiment = 'all'")
            self.select(list(self.rows))
        elif experiment.split() and all(e in figures or e in self.rows for e in experiment.split()):
            # figures and panels, separated by spaces (make figures runs the stale figures together)
            chosen = [p for e in experiment.split() for p in (self.panels_of(e) if e in figures else [e])]
            if self.overrides and len({figure_of(p) for p in chosen}) > 1:
                raise ValueError(f"overrides {sorted(self.overrides)} need a figure or a panel, "
                                 f"not {experiment!r}")
            self.select(list(dict.fromkeys(chosen)))
        else:
            raise ValueError(f"experiment {experiment!r} is neither a figure nor a panel of "
                             f"{SPHERE_TABLE}; figures: {', '.join(figures)}; panels: {', '.join(self.rows)}")

    def build_setup(self, panel, overrides):
        """The `MvarpSetup` of `panel` with `overrides` (`varp.mvarp.setups.sphere_setup`).

        >>> setup = SphereReport("fig15a").build_setup("fig15a", {"steps": 10})
        >>> setup.steps, setup.alpha, setup.row["overridden"]
        (10, 1.0, ('steps',))
        """
        return sphere_setup(panel, overrides, method=self.method)

    def compute_metrics(self, run, setup):
        """The metrics of `varp.mvarp.metrics.metrics` of one run, with the report's settings.

        >>> report = SphereReport("fig15d", {"steps": 10})
        >>> setup = report.setup("fig15d")
        >>> m = report.compute_metrics(report.simulate(setup), setup)
        >>> len(m), round(m["min_target_distance"], 4), m["captured"]
        (23, 0.7271, 0.0)
        """
        return metrics(run, setup, self.settings)

    def panels_of(self, figure: str) -> list:
        """The panels (rows of the table) of `figure`, in the table's order.

        >>> report = SphereReport("fig20")
        >>> report.panels_of("fig20"), report.panels_of("fig17")
        (['fig20a', 'fig20b', 'fig20c', 'fig20d'], ['fig17'])
        """
        return [p for p in self.rows if figure_of(p) == figure]

    def parameters(self) -> pd.DataFrame:
        """The parameters of every panel, one row each, with the run's overrides and the obstacles.

        >>> table = SphereReport("fig15d", {"steps": 10}).parameters()
        >>> table.loc[["fig15d", "fig20b"], ["alpha", "steps", "Cr_O", "overridden", "obstacles"]]
                alpha  steps Cr_O overridden  obstacles
        fig15d    4.0     10    -   steps=10          0
        fig20b    2.0   3000    2          -          3
        """
        out = self.parameter_table(["alpha", "mu", "steps", "Ca_T", "la_T", "Cr_T", "lr_T", "Cr_O",
                                    "lr_O"], ("Cr_O", "lr_O"))
        out["obstacles"] = [len(self.rows[p]["obstacle_lat"]) for p in self.rows]
        return out

    def _panel_title(self, panel: str) -> str:
        return panel_title(panel, self.setup(panel).row)

    def show(self, figure: str):
        """Run, draw and judge every selected panel of a figure; returns the Figure (or None)."""
        panels = [p for p in self.panels_of(figure) if self.is_selected(p)]
        if not panels:
            print(f"{figure}: not selected in this run")
            return None
        rows = [self.setup(p).row for p in panels]
        number, _, variant = figure[3:].partition("_")
        name = f"Figure {number}" + (f" (variant: {variant})" if variant else "")
        title = self.overridden_title(f"{name} (S²-VARP): {scene(rows)}")
        table = pd.concat([self.claims_table(p) for p in panels], ignore_index=True)
        # a claim comparing with another figure's panel (Fig 18 with Fig 17): that panel is drawn beside
        compared = [p for p in dict.fromkeys(x for q in panels for x in sorted(C.references(C.claims_for(self.claims, q))))
                    if figure_of(p) != figure]
        shown = panels + compared
        shared = shared_names([self.setup(p).row for p in shown])
        group = next((g for g in SCALE_GROUPS if figure in g), (figure,))
        extremes = potential_extremes([self.setup(p) for p in self.rows if figure_of(p) in group])
        own = f"Fig {figure[3:]}: " if compared else ""
        fig = sphere_figure([(self.run(p), self.setup(p), own + panel_title(p, self.setup(p).row, shared))
                             for p in panels],
                            title, self.settings["arrival_radius"], table,
                            caption_line(rows[0], shared) + marks_note(rows), extremes,
                            [(self.run(p), self.setup(p), f"Fig {figure_of(p)[3:]}: " +
                              panel_title(p, self.setup(p).row, shared)) for p in compared],
                            self.settings["capture_radius"])
        if self.figures_dir is not None:
            save_paper_figure(fig, self.figures_dir, figure)
        self.judge(table)
        return fig


#: Figures that share one colour scale, so a reader can compare their pits and spikes (Figs 17-19:
#: one target, with one obstacle, a stronger one, two).
SCALE_GROUPS = (("fig17", "fig17_core", "fig18", "fig19"),)
#: A panel's parameters, in the order its title or the caption line shows them.
PANEL_NAMES = ("alpha", "Ca_T", "la_T", "Cr_T", "lr_T", "mu", "h", "steps", "Cr_O", "lr_O")


def shared_names(rows) -> list:
    """The parameters every panel of a figure has with the same value (the caption line shows them
    once; the panel titles keep what differs). A run's override of mu or h shows either way.

    >>> from varp.mvarp.setups import sphere_rows
    >>> r = sphere_rows()
    >>> shared_names([r["fig15a"], r["fig15b"]])
    ['Ca_T', 'la_T', 'Cr_T', 'lr_T', 'steps']
    """
    out = []
    for n in PANEL_NAMES:
        if n in ("mu", "h") and not any(n in r.get("overridden", ()) for r in rows):
            continue
        if n in ("Cr_O", "lr_O") and not all(r["obstacle_lat"] for r in rows):
            continue
        if len({str(r[n]) for r in rows}) == 1 and len({marks(r, n) for r in rows}) == 1:
            out.append(n)
    return out


def marks_note(rows) -> str:
    """The note that explains the marks of overridden values, when a row has some (else nothing).

    >>> marks_note([{"overridden": ()}]), marks_note([{"overridden": ("mu",)}, {}])
    ('', ' (* set by this run)')
    """
    return (" " + OVERRIDDEN_NOTE) if any(r.get("overridden") for r in rows) else ""


NUMBERS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five"}


def scene(rows) -> str:
    """What a figure shows, from its rows' obstacles (the caption's italic title).

    >>> scene([{"obstacle_lat": ()}]), scene([{"obstacle_lat": (0.0, 0.0)}])
    ('single target, no obstacles', 'target and two obstacles')
    """
    n = max(len(r["obstacle_lat"]) for r in rows)
    if n == 0:
        return "single target, no obstacles"
    if n <= 2:
        return f"target and {NUMBERS[n]} obstacle" + ("s" if n > 1 else "")
    return f"potential wall (or 'barrier') of {NUMBERS.get(n, n)} obstacles"


def panel_title(panel: str, row: dict, shared=()) -> str:
    """A panel's parameters in the paper's symbols, the values we chose marked † (Fig 18 and 19
    share theirs, and differ by the number of obstacles, which the title says); `shared` names the
    parameters the figure's caption line shows once instead.

    >>> from varp.mvarp.setups import sphere_rows
    >>> panel_title("fig17_core", sphere_rows()["fig17_core"]).startswith("$\\\\alpha$")
    True
    >>> print(panel_title("fig20b", sphere_rows()["fig20b"]))
    (b) $\\alpha$ = 2, $C_a^T$ = 5, $\\ell_a^T$ = 0.2†, $C_r^T$ = 0.5†, $\\ell_r^T$ = 0.2†, 3000 steps†
    $C_r^O$ = 2, $\\ell_r^O$ = 0.07, three obstacles†
    >>> print(panel_title("fig20b", sphere_rows()["fig20b"], ["Ca_T", "la_T", "Cr_T", "lr_T", "steps", "Cr_O", "lr_O"]))
    (b) $\\alpha$ = 2, three obstacles†
    """
    head = f"({panel[-1]}) " if figure_of(panel) != panel else ""    # fig20b, not fig17_core
    overridden = row.get("overridden", ())
    shown = [n for n in ("alpha", "Ca_T", "la_T", "Cr_T", "lr_T") if n not in shared]
    shown += [n for n in ("mu", "h") if n in overridden and n not in shared]
    parts = [caption_line(row, shown)] if shown else []
    if "steps" not in shared:
        parts.append(f"{row['steps']} steps" + marks(row, "steps"))
    text = head + ", ".join(parts)
    n = len(row["obstacle_lat"])
    if n:
        obstacles = [caption_line(row, [c for c in ("Cr_O", "lr_O") if c not in shared])] if not {"Cr_O", "lr_O"} <= set(shared) else []
        obstacles.append(f"{NUMBERS.get(n, n)} obstacle" + ("s" if n > 1 else "") + marks(row, "obstacle_lat", "obstacle_lon"))
        text += ("\n" if len(obstacles) > 1 else ", ") * bool(parts) + ", ".join(obstacles)
    if overridden:
        text += " " + OVERRIDDEN_NOTE
    return text.strip()
