"""What notebook 01 calls: the swarm experiments of `data/swarm_experiments.csv`, with the
notebook's overrides, run on both cores, summarised and judged against `data/swarm_claims.csv`.

    SwarmReport(figures_dir, N=..., C=...)   the table's rows with the overrides, each row's
                                             `simulate` arguments built (and so checked) at once
    run_experiment(row, N=..., steps=...)    one row's run
    regime_grid(row, limits)                 the (C, l) grid of a row, every cell summarised
    size_scaling(row, limits)                a row's runs at each of its N

>>> report = SwarmReport(None)
>>> sorted(report.jobs)
['mill', 'regime_collapse', 'regime_flock', 'regime_mill']
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .. import claims
from .._checks import folder, positive_int
from ..batch import run_threads
from ..io import save_figure
from ..paths import DATA, FIGURES
from .metrics import grid_metrics, scaling_metrics, summarise
from .model import SwarmRun, h_stable, simulate
from .setups import experiment_job, load_experiments, regime_limits

#: The rows run one at a time (their N, C, l are single numbers); the others are a grid and a scan.
SINGLE_RUNS = ("mill", "regime_mill", "regime_flock", "regime_collapse")
SWARM_CLAIMS = DATA / "swarm_claims.csv"


def run_experiment(exp: dict, **overrides) -> SwarmRun:
    """Simulate one experiment row; `overrides` may set N, C, l or steps (None keeps the row's value)."""
    exp = dict(exp)
    if overrides.get("steps") is not None:
        exp["steps"] = overrides["steps"]
    return simulate(**experiment_job(exp, N=overrides.get("N"), C=overrides.get("C"), l=overrides.get("l")))


def regime_grid(exp: dict, limits: dict, *, C_values=None, l_values=None, N=None, steps=None,
                workers=2, return_runs=False):
    """Run the (C, l) grid of an experiment row (its list-valued C and l) and summarise every cell.

    Returns a pandas DataFrame, one row per cell: C, l, C_l2 (= C l^2), h_stable, P, M, Rg, nn,
    nn_over_lr, group, regime; with `return_runs`, also the {(C, l): SwarmRun} of the cells.
    """
    C_values = exp["C"] if C_values is None else C_values
    l_values = exp["l"] if l_values is None else l_values
    cells = [(float(C), float(l)) for l in np.atleast_1d(l_values) for C in np.atleast_1d(C_values)]
    exp = dict(exp, steps=exp["steps"] if steps is None else steps)
    stable = [h_stable(C, l) for C, l in cells]     # checks every l before any cell runs
    runs = run_threads(simulate, [experiment_job(exp, N=N, C=C, l=l) for C, l in cells], workers=workers)
    rows = []
    for (C, l), s, run in zip(cells, stable, runs):
        rows.append(dict(C=C, l=l, C_l2=C * l * l, h_stable=s, **summarise(run, limits)))
    table = pd.DataFrame(rows)
    return (table, dict(zip(cells, runs))) if return_runs else table


def size_scaling(exp: dict, limits: dict, *, N_values=None, steps=None, workers=2):
    """Final R_g and mean nearest-neighbour distance for each N of an experiment row (its list-valued N).

    Returns a DataFrame: N, P, M, Rg, nn, nn_over_lr, group, regime.
    """
    N_values = exp["N"] if N_values is None else N_values
    N_values = [int(n) for n in np.atleast_1d(N_values)]
    exp = dict(exp, steps=exp["steps"] if steps is None else steps)
    runs = run_threads(simulate, [experiment_job(exp, N=n) for n in N_values], workers=workers)
    return pd.DataFrame([dict(N=n, **summarise(run, limits)) for n, run in zip(N_values, runs)])


class SwarmReport:
    """The swarm experiments of one notebook run.

    Parameters
    ----------
    figures_dir : path or None
        Where figures are saved (None: not saved). With overrides it must not be `figures/`.
    N, steps, seed : optional
        Replace the table's values in the single runs (None keeps them).
    C, l : optional
        Replace the mill run's ratios C = C_r/C_a and l = l_r/l_a.
    workers : int
        Threads for the grid and the size scan.
    """

    def __init__(self, figures_dir, *, N=None, steps=None, seed=None, C=None, l=None, workers: int = 2):
        self.exps = load_experiments()
        self.limits = regime_limits()
        self.workers = positive_int("workers", workers)
        figures_dir = folder("figures_dir", figures_dir)
        self.figures_dir = Path(figures_dir) if figures_dir is not None else None
        if steps is not None:
            steps = positive_int("steps", steps)
        self.overrides = {k: v for k, v in dict(N=N, steps=steps, seed=seed, C=C, l=l).items()
                          if v is not None}
        # Overrides change the runs, so such a run must not write the committed figures.
        if (self.overrides and self.figures_dir is not None
                and self.figures_dir.resolve() == FIGURES.resolve()):
            raise ValueError(f"a run with overridden parameters {sorted(self.overrides)} must not write "
                             "into figures/")
        for name in SINGLE_RUNS:
            self.exps[name].update({k: v for k, v in self.overrides.items() if k in ("N", "steps", "seed")})
        self.exps["mill"].update({k: v for k, v in self.overrides.items() if k in ("C", "l")})
        # Every run's arguments are built now, so a bad value fails here, before anything runs.
        self.jobs = {name: experiment_job(self.exps[name]) for name in SINGLE_RUNS}
        self.metrics = {}

    def parameters(self) -> pd.DataFrame:
        """The table's rows in short, overrides applied."""
        shown = ["N", "steps", "h", "seed", "drift_x", "alpha", "beta", "Ca", "la", "C", "l"]
        return pd.DataFrame({n: {k: self.exps[n][k] for k in shown} for n in self.exps}).T

    def simulate(self, *names):
        """The runs of the named single-run rows (one SwarmRun, or a {name: SwarmRun} dict), each
        summarised into `metrics`."""
        runs = run_threads(simulate, [self.jobs[n] for n in names], workers=self.workers)
        for name, run in zip(names, runs):
            self.metrics[name] = summarise(run, self.limits)
        return runs[0] if len(names) == 1 else dict(zip(names, runs))

    def regime_grid(self, name: str = "regime_grid") -> pd.DataFrame:
        table = regime_grid(self.exps[name], self.limits, workers=self.workers)
        self.metrics[name] = grid_metrics(table)
        return table

    def size_scaling(self, name: str = "collapse_scaling") -> pd.DataFrame:
        table = size_scaling(self.exps[name], self.limits, workers=self.workers)
        self.metrics[name] = scaling_metrics(table)
        return table

    def save(self, fig, name: str):
        """Save a figure under `figures_dir` (when set); returns it, so the notebook shows it."""
        if self.figures_dir is not None:
            save_figure(fig, self.figures_dir / name)
        return fig

    def judge(self) -> pd.DataFrame:
        """Print the claims table; hold it to the recorded verdicts unless parameters were changed."""
        table = claims.evaluate(claims.read_claims(SWARM_CLAIMS, "swarm"), self.metrics)
        print(claims.report(table))
        if self.overrides:
            print("verdicts not checked against data/swarm_claims.csv: parameters overridden")
        else:
            claims.check(table)
        return table
