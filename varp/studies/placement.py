"""The placement study of notebook 03: do an experiment's verdicts survive moving its obstacles a little?

The paper gives no obstacle coordinates for Figs 3 and 6-10; ours are read off its plots
(data/kelly_experiments.csv). `placement_robustness` moves them by a few tenths of a metre and spreads
or tightens a barrier, re-runs the experiment and re-judges every claim of it on each moved run.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from ..claims import claims_for, evaluate, references, support_table
from ..kelly.compiled import trajectory
from ..kelly.metrics import metrics


def placement_robustness(report, experiments, perturbations) -> pd.DataFrame:
    """Do an experiment's verdicts survive moving its obstacles a little?

    `report` is notebook 03's `varp.kelly.report.KellyReport` (its set-ups, claims and settings).

    Each perturbation (scale, dx, dy) scales the obstacles' offsets from their centroid by `scale`
    (a barrier's spacing; nothing for a single obstacle) and then moves them all by (dx, dy) metres;
    every claim of the experiment is judged on the moved run (a reference experiment keeps the
    table's run). Returns one row per claim: the perturbed runs, the share in which the claim holds
    and its Wilson 95 % interval.
    """
    held = {}
    for exp in experiments:
        setup = report.setup(exp)
        mine = claims_for(report.claims, exp)
        P = np.array([o.position for o in setup.obstacles])
        centre = P.mean(axis=0)
        found = {e: report.metrics(e) for e in references(mine)}   # the references keep the table's runs
        for scale, dx, dy in perturbations:
            Q = centre + (P - centre) * scale + np.array([dx, dy])
            moved = replace(setup, obstacles=tuple(replace(o, position=(float(q[0]), float(q[1])))
                                                   for o, q in zip(setup.obstacles, Q)))
            found[exp] = metrics(trajectory(moved), moved, report.settings)
            for r in evaluate(mine, found).itertuples():
                held.setdefault((exp, r.claim), []).append(r.verdict == "holds")
    return support_table(held)
