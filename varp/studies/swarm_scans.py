"""The swarm's studies (notebook 01): one row's run, the (C, l) phase diagram and the size scans of
`data/swarm_experiments.csv`, each run on the worker threads, summarised by `varp.swarm.metrics`.

    run_experiment(row, N=..., steps=...)   one row's run
    sized(row, full_size)                   the row at the CI size (ci_N, ci_seeds, ci_cells) or full size
    phase_diagram(row, limits)              the (C, l) diagram: every cell's regime over seeds, refined
                                            adaptively (`varp.studies.adaptive.refine`)
    scan_cases(row), run_scans(jobs, ...)   a size scan's runs, the long ones first
    size_scan(row, limits)                  a row's runs at each of its N and seeds
    ring_theory(row, N_values)              the rigid ring mill's radii against N (`ring_mill_radii`)
    regime_margins(table, limits)           how far each run is from its regime's limits
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import claims
from ..batch import run_threads
from ..checks import positive_int
from ..swarm.metrics import majority, ring_radii, scan_summary, summarise
from ..swarm.model import SwarmRun, h_stable, ring_mill_radii, simulate
from ..swarm.setups import REGIME_KINDS, experiment_job, seeds_of
from .adaptive import refine

#: The metric each regime class is read by (its kind's, see `varp.swarm.setups.REGIME_KINDS`).
CLASS_METRIC = dict(collapse="nn_over_lr", flock="P", mill="M", dispersed="group")


def run_experiment(exp: dict, **overrides) -> SwarmRun:
    """Simulate one experiment row; `overrides` may set N, C, l, seed or steps (None keeps the row's)."""
    exp = dict(exp)
    if overrides.get("steps") is not None:
        exp["steps"] = overrides["steps"]
    return simulate(**experiment_job(exp, N=overrides.get("N"), C=overrides.get("C"), l=overrides.get("l"),
                                     seed=overrides.get("seed")))


def _summarised(job: dict, limits: dict, scan: bool) -> dict:
    """One run, summarised at once (so that a scan does not hold every run's frames)."""
    run = simulate(**job)
    return scan_summary(run, limits) if scan else summarise(run, limits)


def sized(exp: dict, full_size: bool) -> dict:
    """The row with its CI sizes (ci_N, ci_seeds, ci_cells) in place of N, seeds, cells, unless full size."""
    if full_size:
        return dict(exp)
    return dict(exp, N=exp["ci_N"], seeds=exp["ci_seeds"], cells=exp["ci_cells"])


def diagram_axes(exp: dict, cells=None) -> tuple[np.ndarray, np.ndarray]:
    """The log-spaced C and l of a diagram row: `cells` values from its lowest to its highest C and l."""
    cells = positive_int("cells", exp["cells"] if cells is None else cells)
    (C0, C1), (l0, l1) = exp["C"], exp["l"]
    for l in (l0, l1):
        h_stable(1.0, l)   # the diagram is drawn where the criterion C l^2 = 1 holds: 0 < l < 1
    return np.geomspace(C0, C1, cells), np.geomspace(l0, l1, cells)


def phase_diagram(exp: dict, limits: dict, *, cells=None, N=None, steps=None, seeds=None, workers=2,
                  coarse=8, adaptive=True):
    """The (C, l) diagram of a row: each cell's regime over the row's seeds, its majority and share.

    Cells are run through `varp.studies.adaptive.refine`: a coarse lattice (every `coarse`-th cell),
    then only the blocks whose regimes differ, down to single cells; a block whose corners and
    neighbours agree is filled with their regime without running it (`computed` False, share NaN).

    Returns (table, grid): one row per cell (row-major, l slowest) with C, l, C_l2, h_stable,
    regime, share (of the seeds agreeing with the majority), P, M, nn_over_lr, group (medians over
    seeds) and computed; and the `RefinedGrid`.
    """
    Cs, ls = diagram_axes(exp, cells)
    n = len(Cs)
    seed_list = seeds_of(exp) if seeds is None else list(seeds)
    exp = dict(exp, steps=exp["steps"] if steps is None else steps)
    N = exp["N"] if N is None else N
    experiment_job(exp, N=N, C=Cs[-1], l=ls[-1])   # checks the row (and N) before any cell runs

    def evaluate(flat):
        cells_run = [(ls[k // n], Cs[k % n]) for k in flat]
        jobs = [dict(job=experiment_job(exp, N=N, C=C, l=l, seed=s), limits=limits, scan=False)
                for l, C in cells_run for s in seed_list]
        out = run_threads(_summarised, jobs, workers=workers)
        rows, labels = [], []
        for k, (l, C) in enumerate(cells_run):
            runs = out[k * len(seed_list):(k + 1) * len(seed_list)]
            regime, share = majority([r["regime"] for r in runs])
            labels.append(regime)
            medians = {m: float(np.median([r[m] for r in runs])) for m in ("P", "M", "nn_over_lr", "group")}
            rows.append(dict(regime=regime, share=share, **medians))
        return np.array(labels, dtype=object), pd.DataFrame(rows)

    grid = refine(n, evaluate, coarse=coarse if adaptive else 1, margin=1)
    table = grid.table.drop(columns=["regime"])
    table.insert(0, "C", np.tile(Cs, n))
    table.insert(1, "l", np.repeat(ls, n))
    table.insert(2, "C_l2", table["C"] * table["l"] ** 2)
    table.insert(3, "h_stable", [h_stable(C, l) for C, l in zip(table["C"], table["l"])])
    table.insert(4, "regime", grid.labels.ravel())
    return table, grid


def scan_cases(exp: dict, N_values=None, seeds=None, steps=None) -> tuple[list, list]:
    """The (N, seed) cases of a size scan and their `simulate` jobs, every one checked before any runs."""
    N_values = [int(v) for v in np.atleast_1d(exp["N"] if N_values is None else N_values)]
    seed_list = seeds_of(exp) if seeds is None else list(seeds)
    exp = dict(exp, steps=exp["steps"] if steps is None else steps)
    cases = [(N, s) for N in N_values for s in seed_list]
    return cases, [experiment_job(exp, N=N, seed=s) for N, s in cases]


def _cost(job: dict) -> float:
    """A run's relative cost, N^2 x steps (the pair sum of eq 2 at each step), to start the longest first."""
    return float(len(job["x0"])) ** 2 * job["steps"]


def scanned(job: dict, limits: dict, known=()) -> dict:
    """One size-scan run summarised (`scan_summary` and the last frame's `ring_radii`); a run in
    `known` that started alike and ran at least as long gives its first frames instead of a new run."""
    run = next((r for r in (head_of(k, job) for k in known) if r is not None), None)
    if run is None:
        run = simulate(**job)
    return dict(scan_summary(run, limits), **ring_radii(run.x[-1]))


def run_scans(jobs: list, limits: dict, workers=2, known=()) -> list:
    """`scanned` of every job, in the order of `jobs`, run on `workers` threads longest first (so
    that no thread is left alone with the last long runs); `known` is a list of (job, SwarmRun)."""
    order = sorted(range(len(jobs)), key=lambda k: -_cost(jobs[k]))
    out = run_threads(scanned, [dict(job=jobs[k], limits=limits, known=known) for k in order], workers=workers)
    results = [None] * len(jobs)
    for k, r in zip(order, out):
        results[k] = r
    return results


def head_of(known: tuple, job: dict):
    """The run of `job` cut from a `known` (job, SwarmRun) that started from the same state with the
    same parameters and ran at least as many steps (eq 1's steps are the same up to there, bit for
    bit); None if it does not."""
    done, run = known
    steps, every = job["steps"], job["record_every"]
    if set(done) != set(job) or done["steps"] < steps or steps % every:
        return None
    for k, value in job.items():
        if k != "steps" and not (np.array_equal(value, done[k]) if isinstance(value, np.ndarray)
                                 else value == done[k]):
            return None
    frames = steps // every + 1
    return SwarmRun(t=run.t[:frames], x=run.x[:frames], v=run.v[:frames], params=run.params)


def size_scan(exp: dict, limits: dict, *, N_values=None, seeds=None, steps=None, workers=2, known=()) -> pd.DataFrame:
    """A row's runs at each of its N (or `N_values`) and seeds, each summarised by `scan_summary`
    (the size of its bound part): one row per run with N, seed, P, M, Rg, nn, nn_over_lr, group,
    regime, and the mill's R_inner, R_mean, R_outer (`ring_radii` of the last frame). A case that a
    `known` (job, SwarmRun) already ran (`head_of`) is read from it."""
    cases, jobs = scan_cases(exp, N_values, seeds, steps)
    out = run_scans(jobs, limits, workers, known)
    return pd.DataFrame([dict(N=N, seed=s, **r) for (N, s), r in zip(cases, out)])


def ring_theory(exp: dict, N_values) -> pd.DataFrame:
    """The radii of a rigid ring mill (`ring_mill_radii`) for each N, with the row's potential."""
    job = experiment_job(exp, N=2)
    pot = {k: job[k] for k in ("alpha", "beta", "mass", "Ca", "la", "Cr", "lr")}
    return pd.DataFrame([dict(N=int(N), ring_radii=ring_mill_radii(int(N), **pot)) for N in N_values])


def regime_margins(table: pd.DataFrame, limits: dict) -> pd.DataFrame:
    """How far the cells of each regime class sit from the class's threshold: for each class, its
    kind, threshold and margin, the range of its metric over the cells (or runs) of that class, and
    the smallest distance to the threshold relative to it, against the kind's margin."""
    kinds = claims.read_kinds()
    rows = []
    for limit, kind_name in REGIME_KINDS.items():
        kind = claims.kind_of(kinds, kind_name, "swarm")
        regime = "dispersed" if kind_name == "bound" else kind_name
        values = table.loc[table["regime"] == regime, kind["metric"]].dropna()
        t = limits[limit]
        gap = float((values - t).abs().min() / abs(t)) if len(values) else np.nan
        rows.append(dict(regime=regime, kind=kind_name, metric=kind["metric"], threshold=t, margin=kind["margin"],
                         cells=len(values), lowest=values.min() if len(values) else np.nan,
                         highest=values.max() if len(values) else np.nan, closest_gap=gap,
                         inside_margin=int(((values - t).abs() <= kind["margin"] * abs(t)).sum())))
    return pd.DataFrame(rows)
