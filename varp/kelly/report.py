"""What notebook 03 calls: run an experiment of Figures 2-14, draw it, save it, judge its claims. (The
placement study, whether the verdicts of Figs 3 and 6-10 survive moving their obstacles a little, is
`varp.studies.placement`.)

>>> report = KellyReport(experiment="fig02", figures_dir=None)
>>> report.is_selected("fig02"), report.is_selected("fig03")
(True, False)
"""

from __future__ import annotations

import pandas as pd

from ..claims import CLAIM_TABLES, ClaimsReport, claims_for, evaluate, metrics_read, read_claims, references
from ..figures import OVERRIDDEN_NOTE, caption_line, marks, parameter_text, radians_text, symbols
from ..saving import save_paper_figure
from ..paths import DATA
from ..tables import pick
from .figures import kelly_figure, obstacle_names
from .compiled import trajectory
from .metrics import metrics, plot_extent
from .setups import KELLY_TABLE, kelly_rows, kelly_setup

KELLY_CLAIMS = DATA / "kelly_claims.csv"


class KellyReport(ClaimsReport):
    """The Kelly experiments of one notebook run.

    Parameters
    ----------
    experiment : str
        "all", or one id of `data/kelly_experiments.csv` (e.g. "fig03"), or several separated by
        spaces ("fig02 fig05").
    overrides : dict
        Parameter values that replace the table's (None entries are ignored). Only with one
        experiment; such a run must write its figures outside the committed `figures/`.
    figures_dir : path or None
        Where figures are saved (None: not saved).
    method : {"euler", "rk4"}
        The integrator of every run (the paper's forward Euler by default).
    """

    def __init__(self, experiment: str = "all", overrides: dict | None = None, figures_dir=None,
                 method: str = "euler"):
        super().__init__(kelly_rows(), KELLY_CLAIMS, "kelly", overrides, figures_dir, method)
        # the Kelly model's other claims tables (Fig 8's corridor: notebook 06), read once for the figures;
        # not the robot as built's, which are judged on its machines' runs (notebook 10)
        self.other_tables = {path: read_claims(path, "kelly") for path in (DATA / f"{name}_claims.csv"
                             for name, (model, _) in CLAIM_TABLES.items() if model == "kelly" and name != "robot")
                             if path != KELLY_CLAIMS}
        if not isinstance(experiment, str):
            raise ValueError(f"experiment must be 'all' or a row of {KELLY_TABLE.name}, got {experiment!r}")
        if experiment == "all":
            if self.overrides:
                raise ValueError(f"overrides {sorted(self.overrides)} need a single experiment, "
                                 "not experiment = 'all'")
            self.select(list(self.rows))
        else:
            # one row, or several separated by spaces (make figures runs the stale rows together)
            chosen = experiment.split()
            if not chosen:
                raise ValueError(f"experiment must be 'all' or rows of {KELLY_TABLE.name}, got {experiment!r}")
            if self.overrides and len(chosen) > 1:
                raise ValueError(f"overrides {sorted(self.overrides)} need a single experiment, "
                                 f"not {len(chosen)}: {experiment!r}")
            for e in chosen:
                pick(self.rows, e, KELLY_TABLE)
            self.select(chosen)

    def build_setup(self, exp, overrides):
        return kelly_setup(exp, overrides, method=self.method)

    def compute_metrics(self, run, setup):
        return metrics(run, setup, self.settings)

    def simulate(self, setup) -> pd.DataFrame:
        """A run by the compiled loop (`varp.kelly.compiled.trajectory`): the table of
        `varp.kelly.model.simulate` bit for bit (tests/test_compiled.py), a few milliseconds instead
        of a second of Python per run of 40,000 steps."""
        return trajectory(setup)

    def parameters(self):
        return self.parameter_table(["figure", "label", "alpha", "Ca_T", "la_T", "Cr_T", "Cr_O",
                                     "lr_O", "t_final", "theta0_deg"], ("Cr_O", "lr_O"))

    def show(self, exp: str):
        """Run, draw and judge one experiment; returns its Figure (None when not selected)."""
        if not self.is_selected(exp):
            print(f"{exp}: not selected in this run (experiment = {self.selected[0]!r})")
            return None
        setup, run, m = self.setup(exp), self.run(exp), self.metrics(exp)
        row = self.rows[exp]
        title = self.overridden_title(f"{row['figure']} ({exp}): {symbols(row['label'])}")
        table = self.claims_table(exp)
        others, sources = self.other_claims(exp)
        base = base_of(exp, self.rows)
        read = metrics_read(self.claims, list(self.rows))[exp]       # what any claim reads of this run
        referrers = sorted({c["experiment"] for c in self.claims if c["reference"] == exp and c["experiment"] != exp})
        fig = kelly_figure(run, setup, title, plot_extent(setup, run), m["arrival_time"],
                           caption_parameters(setup.row)          # the run's values, overridden or not
                           + ("; the claims of " + ", ".join(referrers) + " compare with this run" if referrers else ""),
                           pd.concat([table, others], ignore_index=True) if len(others) else table,
                           base=None if base is None else (self.run(base), self.setup(base),
                                                           f"{self.rows[base]['figure']}, for comparison"),
                           names=obstacle_names(setup, None if base is None else self.setup(base)),
                           read=read, source=" and ".join(sources), settings=self.settings,
                           mean_thrust=(m["mean_thrust"], self.metrics(base)["mean_thrust"] if base else None)
                           if "mean_thrust" in read else None)
        if self.figures_dir is not None:
            save_paper_figure(fig, self.figures_dir, exp)
        self.judge(table)
        return fig

    def other_claims(self, exp: str) -> tuple:
        """The claims about `exp` in the other claims tables of the Kelly model (Fig 8's corridor and
        doorway are judged in notebook 06, data/corridor_claims.csv), judged on this run for its
        figure, and the tables the figure's verdicts come from."""
        sources = [f"data/{KELLY_CLAIMS.name}"]
        tables = []
        for path, claims in self.other_tables.items():
            mine = claims_for(claims, exp)
            if mine:
                tables.append(evaluate(mine, {e: self.metrics(e) for e in {exp} | references(mine)}))
                sources.append(f"data/{path.name}")
        return (pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()), sources


def base_of(exp: str, rows: dict):
    """The figure a variant varies (`fig03_alpha05` -> `fig03`), None for a paper figure.

    >>> from varp.kelly.setups import kelly_rows
    >>> base_of("fig10_nowall", kelly_rows()), base_of("fig10", kelly_rows())
    ('fig10', None)
    """
    stem, _, variant = exp.partition("_")
    return stem if variant and stem in rows else None


def caption_parameters(row: dict) -> str:
    """The caption's parameters of a row in the paper's symbols, then the values we chose (marked †).

    >>> from varp.kelly.setups import kelly_rows
    >>> print(caption_parameters(kelly_rows()["fig12"]))
    $\\alpha$ = 0.2, $\\beta$ = 4.5 kg/s, $C_a^T$ = 4, $\\ell_a^T$ = 5, $t_f$ = 300 s, $\\theta(0)$ = π/2 rad; start (0, 0)†, target (12, 12)†
    """
    names = ["alpha", "beta", "Ca_T", "la_T"] + (["Cr_T", "lr_T"] if row["Cr_T"] else [])
    names += ["Cr_O", "lr_O"] if row["Cr_O"] else []
    names += [n for n in ("h", "psi") if n in row.get("overridden", ())]    # shown only when a run sets them
    text = caption_line(row, names + ["t_final"], {"beta": "kg/s", "t_final": "s", "psi": "kg m²/s", "h": "s"})
    text += f", {parameter_text('theta0', radians_text(row['theta0_deg']), unit='rad')}{marks(row, 'theta0_deg')}"
    text += f"; start ({row['start_x']:g}, {row['start_y']:g}){marks(row, 'start_x', 'start_y')}"
    text += f", target ({row['target_x']:g}, {row['target_y']:g}){marks(row, 'target_x', 'target_y')}"
    if row["Cr_O"] and marks(row, "obstacles_x", "obstacles_y"):
        text += f", obstacles' places{marks(row, 'obstacles_x', 'obstacles_y')}"
    if row.get("overridden"):
        text += " " + OVERRIDDEN_NOTE
    return text
