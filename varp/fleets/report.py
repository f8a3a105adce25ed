"""What notebook 08 calls: run a fleet of data/fleet_experiments.csv, draw it, judge its claims
(data/fleet_claims.csv), tabulate what the law asks of the fans, and re-judge every claim over the
formation the paper leaves unstated (`support`).

>>> report = FleetReport("fleet_swap", figures_dir=None)
>>> report.selected
['fleet_swap']
"""

from __future__ import annotations

import re

import pandas as pd

from .. import claims as C
from ..checks import whole_number
from ..saving import save_into
from ..paths import DATA
from ..studies.support import support
from .figures import fleet_figure, sphere_fleet_figure
from .metrics import metrics, sphere_metrics
from .setups import FLEET_TABLE, fleet_rows, fleet_setup, sphere_fleet_setup

FLEET_CLAIMS = DATA / "fleet_claims.csv"
SPHERE_FLEET_CLAIMS = DATA / "sphere_fleet_claims.csv"


def unlettered(label: str) -> str:
    """A row's label without the letter notebook 08's list gives it, which a figure's panel letters
    would contradict.

    >>> unlettered("(a') Fig 2's robot alone"), unlettered("five robots")
    ("Fig 2's robot alone", 'five robots')
    """
    return re.sub(r"^\([a-z]'?\)\s*", "", label)


def check_parameters(experiment, figures_dir, support_draws) -> tuple:
    """Notebook 08's parameters, checked before any run: (its FleetReport, support_draws as a whole
    number >= 0); a ValueError naming the first bad one."""
    support_draws = whole_number("support_draws", support_draws, 0)
    return FleetReport(experiment, figures_dir), support_draws


def show_sphere_fleet(experiment: str = "sphere_fleet", figures_dir=None):
    """Run, draw and judge the S^2 fleet (data/sphere_fleet_experiments.csv, data/sphere_fleet_claims.csv)."""
    setup = sphere_fleet_setup(experiment)
    run = setup.simulate()
    claims = C.read_claims(SPHERE_FLEET_CLAIMS, "sphere_fleet")
    keep = C.kind_of(C.read_kinds(), "keeps_apart", "sphere_fleet")["threshold"] * setup.row["lr_pair"]
    table = C.evaluate(C.claims_for(claims, experiment), {experiment: sphere_metrics(run, setup)})
    fig = sphere_fleet_figure(run, setup, f"{unlettered(setup.row['label'])} ({experiment})", keep, table)
    save_into(figures_dir, f"{experiment}.png", fig)
    print(C.report(table))
    C.check(table)
    return fig


class FleetReport(C.ClaimsReport):
    """The fleets of one notebook run: "all", one row of data/fleet_experiments.csv, or several
    separated by spaces."""

    def __init__(self, experiment: str = "all", figures_dir=None):
        super().__init__(fleet_rows(), FLEET_CLAIMS, "fleet", None, figures_dir, "euler", settings_model="kelly")
        chosen = list(self.rows) if experiment == "all" else str(experiment).split()
        unknown = [e for e in chosen if e not in self.rows]
        if not chosen or unknown:
            raise ValueError(f"experiment must be 'all' or rows of {FLEET_TABLE.name}, got {experiment!r}; "
                             f"rows: {', '.join(self.rows)}")
        self.select(chosen)
        self.safety = C.kind_of(C.read_kinds(), "keeps_apart", "fleet")["threshold"]

    def build_setup(self, exp, overrides):
        return fleet_setup(exp, overrides, rows=self.rows)

    def compute_metrics(self, run, setup):
        return metrics(run, setup, self.settings)

    def show(self, exp: str):
        """Run, draw and judge one fleet; returns its Figure (None when not selected)."""
        if not self.is_selected(exp):
            print(f"{exp}: not selected in this run")
            return None
        table = self.claims_table(exp)
        fig = fleet_figure(self.run(exp), self.setup(exp), f"{unlettered(self.rows[exp]['label'])} ({exp})",
                           self.safety, table)
        save_into(self.figures_dir, f"{exp}.png", fig)
        if len(table):
            self.judge(table)
        return fig

    def fan_limits(self) -> pd.DataFrame:
        """How often, and by how much, the law asks of a fan more than it can give (0 to 4.5 N)."""
        rows = []
        for e in self.selected:
            m = self.metrics(e)
            rows.append({"experiment": e, "robot-steps outside [0, 4.5] N": f"{100 * m['thrust_outside_limits_share']:.1f} %",
                         "largest thrust (N)": round(m["max_thrust"], 2), "smallest (N)": round(m["min_thrust"], 2)})
        return pd.DataFrame(rows)

    def support(self, draws: int, seed: int = 0, workers: int = 2) -> pd.DataFrame:
        """Every claim of the selected fleets re-judged in `draws` draws of the formation (spacing,
        orientation, headings: data/unstated_priors.csv, model fleet), by `varp.studies.support`."""
        out = support("fleet", whole_number("support_draws", draws, 1), seed=seed, workers=workers, progress=False)
        return out[out["experiment"].isin(self.selected)].reset_index(drop=True)
