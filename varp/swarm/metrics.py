"""Numbers that summarise a swarm, and its regime: mill, flock, collapse, clump or dispersed.

    radius_of_gyration, nearest_neighbour_distance, largest_group_fraction
    classify(P, M, nn / l_r, group, limits)    the regime, by the limits of data/metric_settings.csv
    summarise(run, limits)                      final-state metrics of a run, regime included
    grid_metrics, scaling_metrics               the numbers the claims of notebook 01 use

The order parameters P and M are defined with the model (`varp.swarm.model.polarisation`,
`angular_momentum`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse.csgraph import connected_components

from .._checks import check_memory, positive
from .model import SwarmRun, check_positions

#: The regimes `classify` returns.
REGIMES = ("dispersed", "collapse", "flock", "mill", "clump")
#: The limits `classify` needs, in the order it applies them: dispersed if the largest group holds
#: < `dispersed_group` of the particles; collapse if the mean nearest-neighbour distance is
#: < `collapse_nn_over_lr` l_r (particles piled up inside each other's repulsive core); flock if
#: P >= `flock_P`; mill if M >= `mill_M`; otherwise a clump (bound, unordered). They are choices, so
#: they live in data/metric_settings.csv (rows `swarm`), each with its reason.
LIMITS = ("dispersed_group", "collapse_nn_over_lr", "flock_P", "mill_M")


def radius_of_gyration(x) -> np.ndarray:
    """R_g = sqrt(mean_i |x_i - centre of mass|^2), for x of shape (..., N, 2): the swarm's size."""
    x = np.asarray(x, dtype=float)
    r = x - x.mean(axis=-2, keepdims=True)
    return np.sqrt((r ** 2).sum(axis=-1).mean(axis=-1))


def nearest_neighbour_distance(x) -> float:
    """Mean over particles of the distance to the nearest other particle, for one frame x (N, 2)."""
    x = check_positions("x", x)
    check_memory("N", len(x), 4 * len(x) ** 2 * 8, "the N x N pair distances")
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1)
    np.fill_diagonal(d2, np.inf)
    return float(np.sqrt(d2.min(axis=1)).mean())


def largest_group_fraction(x, cutoff) -> float:
    """Fraction of the particles in the largest group, two particles being linked when closer than
    `cutoff` (groups are the connected components of that graph), for one frame x (N, 2)."""
    x = check_positions("x", x)
    check_memory("N", len(x), 4 * len(x) ** 2 * 8, "the N x N pair distances")
    cutoff = positive("cutoff", cutoff)
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1)
    _, label = connected_components(d2 < cutoff * cutoff, directed=False)
    return float(np.bincount(label).max() / len(x))


def classify(P, M, nn_over_lr, group, limits: dict) -> str:
    """The regime of a final state from its P, M, nearest-neighbour distance / l_r and largest group
    fraction, by the `limits` (see `LIMITS`; the set-up layer reads them from data/metric_settings.csv
    with `varp.swarm.setups.regime_limits`) taken in order.

    >>> limits = dict(dispersed_group=0.5, collapse_nn_over_lr=0.1, flock_P=0.9, mill_M=0.5)
    >>> [classify(P, M, nn, 1.0, limits) for P, M, nn in ((0.02, 0.9, 0.35), (1.0, 0.0, 0.5), (0.0, 0.1, 0.03))]
    ['mill', 'flock', 'collapse']
    """
    missing = [k for k in LIMITS if not isinstance(limits, dict) or k not in limits]
    if missing:
        raise ValueError(f"limits must be a dict holding {', '.join(LIMITS)}; missing {', '.join(missing)}")
    if group < limits["dispersed_group"]:
        return "dispersed"
    if nn_over_lr < limits["collapse_nn_over_lr"]:
        return "collapse"
    if P >= limits["flock_P"]:
        return "flock"
    if M >= limits["mill_M"]:
        return "mill"
    return "clump"


def summarise(run: SwarmRun, limits: dict, *, tail=0.1) -> dict:
    """Final-state metrics of a run: P and M averaged over the last `tail` of the frames (they
    fluctuate in a mill), and at the last frame R_g, the mean nearest-neighbour distance nn, nn / l_r,
    the largest group fraction (linked within 2 l_a, where the pull has fallen to e^-2) and the regime.
    """
    tail = positive("tail", tail)
    k = max(1, int(round(tail * len(run.t))))
    p = run.params
    x = run.x[-1]
    nn = nearest_neighbour_distance(x)
    lr = p["lr"] if p["Cr"] != 0.0 else math.inf
    group = largest_group_fraction(x, 2.0 * p["la"]) if p["Ca"] != 0.0 else 1.0
    out = dict(P=float(run.polarisation()[-k:].mean()), M=float(run.angular_momentum()[-k:].mean()),
               Rg=float(radius_of_gyration(x)), nn=nn, nn_over_lr=nn / lr, group=group)
    out["regime"] = classify(out["P"], out["M"], out["nn_over_lr"], out["group"], limits)
    return out


def grid_metrics(table) -> dict:
    """Numbers the regime-grid claims need: how many regimes appear, and which cells hold together.

    A cell is bound when its largest group holds at least half the swarm (not 'dispersed').
    """
    bound = table["regime"] != "dispersed"
    stable = table["h_stable"].astype(bool)
    return {
        "regimes_seen": float(table["regime"].nunique()),
        "catastrophic_bound_fraction": float(bound[~stable].mean()) if (~stable).any() else math.nan,
        "h_stable_bound_fraction": float(bound[stable].mean()) if stable.any() else math.nan,
    }


def scaling_metrics(table) -> dict:
    """Growth of the swarm from the smallest to the largest N of a size scan: R_g and nn ratios, and
    the ratio a swarm at fixed density would show (sqrt of the N ratio)."""
    first, last = table.iloc[0], table.iloc[-1]
    return {
        "Rg_ratio": float(last["Rg"] / first["Rg"]),
        "nn_ratio": float(last["nn"] / first["nn"]),
        "fixed_density_Rg_ratio": math.sqrt(last["N"] / first["N"]),
    }
