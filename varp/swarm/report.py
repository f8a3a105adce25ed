"""What notebook 01 calls: the swarm experiments of `data/swarm_experiments.csv`, with the
notebook's overrides, run on both cores, summarised and judged against `data/swarm_claims.csv`.

    SwarmReport(figures_dir, N=..., full_size=...)   the table's rows with the overrides, each row's
                                                     `simulate` arguments built (and so checked) at once

The studies it runs (a row's run, the (C, l) phase diagram, the size scans) are
`varp.studies.swarm_scans`.

>>> report = SwarmReport(None)
>>> sorted(report.jobs)
['mill', 'regime_collapse', 'regime_flock', 'regime_mill']
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .. import claims
from ..checks import flag, folder, positive_int
from ..batch import run_threads
from ..saving import save_into
from ..paths import DATA, FIGURES
from ..studies.swarm_scans import (
    phase_diagram,
    ring_theory,
    run_scans,
    scan_cases,
    size_scan,
    sized,
)
from .metrics import (
    diagram_metrics,
    scaling_metrics,
    summarise,
)
from .model import simulate
from .setups import (
    experiment_job,
    load_experiments,
    regime_limits,
)

#: The rows run one at a time (their N, C, l are single numbers); the others are scans and a diagram.
SINGLE_RUNS = ("mill", "regime_mill", "regime_flock", "regime_collapse")
#: The size scans of the H-stability test, catastrophic cells first.
H_STABILITY = ("hstab_collapse", "hstab_levine", "hstab_C32", "hstab_C100")
SWARM_CLAIMS = DATA / "swarm_claims.csv"
#: The metric each regime class is read by (its kind's, see `varp.swarm.setups.REGIME_KINDS`).
CLASS_METRIC = dict(collapse="nn_over_lr", flock="P", mill="M", dispersed="group")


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
        Threads for the diagram and the scans.
    full_size : bool
        False (the notebook's default, what nbval checks): the CI sizes of the table (ci_N, ci_seeds,
        ci_cells) for the diagram and the scans; True (`make figures`): N, seeds and cells.
    """

    def __init__(self, figures_dir, *, N=None, steps=None, seed=None, C=None, l=None, workers: int = 2,
                 full_size: bool = False):
        self.exps = load_experiments()
        self.limits = regime_limits()
        self.workers = positive_int("workers", workers)
        self.full_size = flag("full_size", full_size)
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
        if self.overrides and self.figures_dir is not None:   # a folder of its own, named after the run
            self.figures_dir = self.figures_dir / claims.run_folder(["swarm"], self.overrides)
        for name in SINGLE_RUNS:
            self.exps[name].update({k: v for k, v in self.overrides.items() if k in ("N", "steps", "seed")})
        self.exps["mill"].update({k: v for k, v in self.overrides.items() if k in ("C", "l")})
        # Every run's arguments are built now, so a bad value fails here, before anything runs.
        self.jobs = {name: experiment_job(self.exps[name]) for name in SINGLE_RUNS}
        self.sized = {name: sized(self.exps[name], self.full_size)
                      for name in ("phase_diagram", "mill_scaling", *H_STABILITY)}
        self.metrics = {}
        self.runs = {}   # the single runs done, whose first frames a scan may reuse (`head_of`)

    def parameters(self) -> pd.DataFrame:
        """The table's rows in short, overrides and sizes applied."""
        shown = ["N", "seeds", "steps", "h", "start", "box", "drift_x", "Ca", "la", "C", "l", "cutoff", "cells"]
        rows = {n: {**self.exps[n], **self.sized.get(n, {})} for n in self.exps}
        return pd.DataFrame({n: {k: rows[n][k] for k in shown} for n in rows}).T

    def simulate(self, *names):
        """The runs of the named single-run rows (one SwarmRun, or a {name: SwarmRun} dict), each
        summarised into `metrics`."""
        runs = run_threads(simulate, [self.jobs[n] for n in names], workers=self.workers)
        for name, run in zip(names, runs):
            self.metrics[name] = summarise(run, self.limits)
            self.runs[name] = run
        return runs[0] if len(names) == 1 else dict(zip(names, runs))

    def phase_diagram(self, name: str = "phase_diagram"):
        """The (C, l) diagram of the row (`phase_diagram`); its metrics (`diagram_metrics`) recorded."""
        table, grid = phase_diagram(self.sized[name], self.limits, workers=self.workers)
        self.metrics[name] = diagram_metrics(table)
        return table, grid

    def h_stability(self) -> pd.DataFrame:
        """The size scans of the H-stability cells, one row per run, with the cell's C, l and C l^2;
        each scan's `scaling_metrics` recorded under its row's name."""
        scans = {name: scan_cases(self.sized[name]) for name in H_STABILITY}
        # the four cells' runs share the threads, longest first, so none waits on another cell's last run
        out = iter(run_scans([j for _, jobs in scans.values() for j in jobs], self.limits, self.workers))
        tables = []
        for name, (cases, _) in scans.items():
            exp = self.sized[name]
            t = pd.DataFrame([dict(N=N, seed=s, **next(out)) for N, s in cases])
            self.metrics[name] = scaling_metrics(t)
            t.insert(0, "cell", name)
            t.insert(1, "C", exp["C"])
            t.insert(2, "l", exp["l"])
            tables.append(t)
        out = pd.concat(tables, ignore_index=True)
        out.insert(3, "C_l2", out["C"] * out["l"] ** 2)
        return out

    def fits(self) -> pd.DataFrame:
        """gamma of R_g ~ N^gamma with its 95 % interval, and the nn and R_g ratios, per H-stability cell."""
        cols = ["gamma", "gamma_low", "gamma_high", "nn_ratio", "Rg_ratio", "fixed_density_Rg_ratio", "group"]
        return pd.DataFrame({n: {c: self.metrics[n][c] for c in cols} for n in H_STABILITY}).T

    def mill_scan(self, name: str = "mill_scaling"):
        """Levine's mill against N (`size_scan` of the row) and the ring radii of the theory."""
        exp = self.sized[name]
        known = [(self.jobs[n], self.runs[n]) for n in SINGLE_RUNS if n in self.runs]
        scan = size_scan(exp, self.limits, workers=self.workers, known=known)
        return scan, ring_theory(exp, sorted(set(scan["N"])))

    def claims_of(self, *names) -> pd.DataFrame:
        """The claims about the named rows, judged on this run's metrics (what their figure shows)."""
        mine = [c for c in claims.read_claims(SWARM_CLAIMS, "swarm") if c["experiment"] in names]
        return claims.evaluate(mine, self.metrics)

    def save(self, fig, name: str):
        """Save a figure under `figures_dir` (when set); returns it, so the notebook shows it."""
        return save_into(self.figures_dir, name, fig)

    def judge(self) -> pd.DataFrame:
        """Print the claims table; hold it to the recorded verdicts unless parameters were changed.

        In a CI-sized run the diagram's and the scans' claims are judged on the smaller runs and
        printed, but only the single runs are held to data/swarm_claims.csv (`make figures` holds all).
        """
        table = claims.evaluate(claims.read_claims(SWARM_CLAIMS, "swarm"), self.metrics)
        print(claims.report(table))
        if self.overrides:
            print("verdicts not checked against data/swarm_claims.csv: parameters overridden")
            return table
        held = table if self.full_size else table[table["experiment"].isin(SINGLE_RUNS)]
        if not self.full_size:
            print("CI-sized run: the diagram's and the scans' verdicts are not checked here (make figures "
                  "checks them at full size)")
        claims.check(held)
        return table

