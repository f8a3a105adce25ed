"""Numbers that summarise a swarm, and its regime: mill, flock, collapse, clump or dispersed.

    radius_of_gyration, nearest_neighbour_distance, largest_group_fraction, largest_group
    classify(P, M, nn / l_r, group, limits)    the regime, by the limits of the regime kinds
    summarise(run, limits)                      final-state metrics of a run, regime included
    majority(labels)                            a cell's regime over its seeds, and its share
    power_law(N, y)                             y ~ N^gamma by least squares, with its 95 % interval
    diagram_metrics, scaling_metrics            the numbers the claims of notebook 01 use
    ring_radii(x)                               inner, mean and outer radius of a mill

The order parameters P and M are defined with the model (`varp.swarm.model.polarisation`,
`angular_momentum`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats
from scipy.sparse.csgraph import connected_components

from ..checks import check_memory, positive
from .model import SwarmRun, check_positions

#: The regimes `classify` returns.
REGIMES = ("dispersed", "collapse", "flock", "mill", "clump")
#: The limits `classify` needs, in the order it applies them: dispersed if the largest group holds
#: < `dispersed_group` of the particles; collapse if the mean nearest-neighbour distance is
#: < `collapse_nn_over_lr` l_r (particles piled up inside each other's repulsive core); flock if
#: P >= `flock_P`; mill if M >= `mill_M`; otherwise a clump (bound, unordered). They are choices, so
#: they are the thresholds of the kinds bound, collapse, flock and mill of data/claim_kinds.csv (see
#: `varp.swarm.setups.regime_limits`), so a regime is read as a claim of that kind would be.
LIMITS = ("dispersed_group", "collapse_nn_over_lr", "flock_P", "mill_M")


def radius_of_gyration(x) -> np.ndarray:
    """R_g = sqrt(mean_i |x_i - centre of mass|^2), for x of shape (..., N, 2): the swarm's size.

    >>> round(float(radius_of_gyration([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])), 6)
    0.707107
    """
    x = np.asarray(x, dtype=float)
    r = x - x.mean(axis=-2, keepdims=True)
    return np.sqrt((r ** 2).sum(axis=-1).mean(axis=-1))


def _pair_distances(x) -> np.ndarray:
    """The squared distances |x_i - x_j|^2 of one frame x (N, 2), with inf on the diagonal (no
    particle is its own neighbour or link): what `nearest_neighbour_distance` and `largest_group`
    both read, so a summary computes it once per frame."""
    x = check_positions("x", x)
    check_memory("N", len(x), 4 * len(x) ** 2 * 8, "the N x N pair distances")
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1)
    np.fill_diagonal(d2, np.inf)
    return d2


def _nearest(d2) -> float:
    return float(np.sqrt(d2.min(axis=1)).mean())


def _group(d2, cutoff) -> np.ndarray:
    _, label = connected_components(d2 < cutoff * cutoff, directed=False)
    return label == np.argmax(np.bincount(label))


def nearest_neighbour_distance(x) -> float:
    """Mean over particles of the distance to the nearest other particle, for one frame x (N, 2).

    >>> round(nearest_neighbour_distance([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]]), 6)
    3.333333
    """
    return _nearest(_pair_distances(x))


def largest_group(x, cutoff) -> np.ndarray:
    """Which particles belong to the largest group (a boolean mask), two particles being linked when
    closer than `cutoff` (groups are the connected components of that graph), for one frame x (N, 2);
    of groups of equal size, the one holding the lowest-numbered particle.

    >>> largest_group([[0.0, 0.0], [1.0, 0.0], [5.0, 0.0]], cutoff=1.5).tolist()
    [True, True, False]
    """
    d2 = _pair_distances(x)
    return _group(d2, positive("cutoff", cutoff))


def largest_group_fraction(x, cutoff) -> float:
    """Fraction of the particles in the largest group (see `largest_group`), for one frame x (N, 2).

    >>> largest_group_fraction([[0.0, 0.0], [1.0, 0.0], [5.0, 0.0], [6.0, 0.0]], cutoff=1.5)
    0.5
    """
    return float(largest_group(x, cutoff).mean())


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

    >>> from varp.swarm.model import LEVINE
    >>> x = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]])     # one frame, 4 particles
    >>> run = SwarmRun(t=np.array([0.0]), x=x, v=np.ones_like(x), params=LEVINE)
    >>> limits = dict(dispersed_group=0.5, collapse_nn_over_lr=0.1, flock_P=0.9, mill_M=0.5)
    >>> {k: round(v, 6) if isinstance(v, float) else v for k, v in summarise(run, limits).items()}
    {'P': 1.0, 'M': 0.0, 'Rg': 0.707107, 'nn': 1.0, 'nn_over_lr': 2.0, 'group': 1.0, 'regime': 'flock'}
    """
    return _summarise(run, limits, tail)[0]


def _summarise(run: SwarmRun, limits: dict, tail) -> tuple[dict, np.ndarray, np.ndarray]:
    """`summarise`, with the last frame's pair distances and largest group (a mask) it used."""
    tail = positive("tail", tail)
    k = max(1, int(round(tail * len(run.t))))
    p = run.params
    x = run.x[-1]
    d2 = _pair_distances(x)
    nn = _nearest(d2)
    lr = p["lr"] if p["Cr"] != 0.0 else math.inf
    members = _group(d2, positive("cutoff", 2.0 * p["la"])) if p["Ca"] != 0.0 else np.ones(run.N, dtype=bool)
    group = float(members.mean()) if p["Ca"] != 0.0 else 1.0
    out = dict(P=float(run.polarisation()[-k:].mean()), M=float(run.angular_momentum()[-k:].mean()),
               Rg=float(radius_of_gyration(x)), nn=nn, nn_over_lr=nn / lr, group=group)
    out["regime"] = classify(out["P"], out["M"], out["nn_over_lr"], out["group"], limits)
    return out, d2, members


def scan_summary(run: SwarmRun, limits: dict, *, tail=0.25) -> dict:
    """`summarise`, with the size measured on the bound part of the swarm: the largest group of the
    last frame (linked within 2 l_a), its R_g averaged over the last `tail` of the frames (a large
    flock breathes slowly) and its mean nearest-neighbour distance at the last frame. A straggler
    that has left the swarm does not count in its size.

    >>> from varp.swarm.model import LEVINE
    >>> x = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [20.0, 20.0]]])   # a straggler
    >>> run = SwarmRun(t=np.array([0.0]), x=x, v=np.ones_like(x), params=LEVINE)
    >>> limits = dict(dispersed_group=0.5, collapse_nn_over_lr=0.1, flock_P=0.9, mill_M=0.5)
    >>> s = scan_summary(run, limits)
    >>> s["group"], round(s["Rg"], 6), s["nn"], round(summarise(run, limits)["Rg"], 6)
    (0.8, 0.707107, 1.0, 11.048982)
    """
    out, d2, members = _summarise(run, limits, 0.1)
    k = max(1, round(positive("tail", tail) * len(run.t)))
    bound = members.sum() > 1
    out["Rg"] = float(radius_of_gyration(run.x[-k:, members]).mean()) if bound else 0.0
    if not bound:
        out["nn"] = math.nan
    elif not members.all():   # the whole swarm is bound: its nn is the one summarise measured
        out["nn"] = _nearest(d2[np.ix_(members, members)])
    return out


#: The order in which `majority` breaks a tie between regimes (with three seeds: one each): the least
#: ordered first, so that a cell counts as a mill, a flock or a collapse only by a real majority.
TIE_ORDER = ("dispersed", "clump", "collapse", "flock", "mill")


def majority(labels) -> tuple[str, float]:
    """The most frequent label and its share; a tie goes to the first in `TIE_ORDER`.

    >>> majority(["flock", "mill", "flock"]), majority(["mill", "flock", "collapse"])
    (('flock', 0.6667), ('collapse', 0.3333))
    """
    labels = list(labels)
    if not labels:
        raise ValueError("majority needs at least one label")
    counts = {r: labels.count(r) for r in dict.fromkeys(list(TIE_ORDER) + labels)}
    best = max(counts.values())
    winner = next(r for r in counts if counts[r] == best)
    return winner, round(best / len(labels), 4)


def power_law(N, y, level: float = 0.95) -> dict:
    """Fit y = a N^gamma by least squares on log y against log N; gamma with its `level` interval
    (Student's t with n - 2 degrees of freedom) from every (N, y) pair given (all seeds).

    >>> fit = power_law([10, 10, 40, 40], [1.0, 1.2, 2.0, 2.4])
    >>> round(fit["gamma"], 3), fit["gamma_low"] < 0.5 < fit["gamma_high"]
    (0.5, True)
    """
    logN = np.log(np.asarray(N, dtype=float))
    logy = np.log(np.asarray(y, dtype=float))
    if len(logN) != len(logy) or len(logN) < 3 or np.ptp(logN) == 0.0:
        raise ValueError(f"power_law needs at least 3 points over at least two N, got N = {list(N)!r}")
    fit = stats.linregress(logN, logy)
    half = stats.t.ppf(0.5 + level / 2, len(logN) - 2) * fit.stderr
    return dict(gamma=float(fit.slope), gamma_low=float(fit.slope - half), gamma_high=float(fit.slope + half))


def scaling_metrics(table) -> dict:
    """The numbers the H-stability claims need from a size scan (one row per N and seed, with Rg, nn
    and group): gamma of R_g ~ N^gamma with its interval (`power_law`), the ratios of the medians
    over seeds of R_g and nn at the largest N to those at the smallest, the ratio a swarm at fixed
    density would show (sqrt of the N ratio), and the smallest largest-group fraction.

    >>> import pandas as pd
    >>> scan = pd.DataFrame({"N": [10, 10, 40, 40], "Rg": [1.0, 1.2, 2.0, 2.4], "nn": [0.5, 0.5, 0.4, 0.4],
    ...                      "group": [1.0, 1.0, 0.95, 1.0]})
    >>> {k: round(v, 4) for k, v in scaling_metrics(scan).items()}
    {'gamma': 0.5, 'gamma_low': 0.0999, 'gamma_high': 0.9001, 'Rg_ratio': 2.0, 'nn_ratio': 0.8, 'fixed_density_Rg_ratio': 2.0, 'group': 0.95}
    """
    med = table.groupby("N")[["Rg", "nn"]].median()
    first, last = med.index.min(), med.index.max()
    return {
        **power_law(table["N"], table["Rg"]),
        "Rg_ratio": float(med.loc[last, "Rg"] / med.loc[first, "Rg"]),
        "nn_ratio": float(med.loc[last, "nn"] / med.loc[first, "nn"]),
        "fixed_density_Rg_ratio": math.sqrt(last / first),
        "group": float(table["group"].min()),
    }


def diagram_metrics(table) -> dict:
    """The numbers the (C, l) diagram's claims need, from one row per cell (its majority `regime` and
    `h_stable`): how many of mill, flock and collapse are some cell's regime; the share of
    catastrophic (and of H-stable) cells that are bound (not dispersed); and how often the cells
    agree with the boundary C l^2 = 1: collapse exactly where catastrophic, bound exactly where
    catastrophic.

    >>> import pandas as pd
    >>> cells = pd.DataFrame({"regime": ["collapse", "flock", "dispersed", "dispersed"],
    ...                       "h_stable": [False, False, True, True]})
    >>> diagram_metrics(cells)
    {'named_regimes_seen': 2.0, 'catastrophic_bound_fraction': 1.0, 'h_stable_bound_fraction': 0.0, 'collapse_agreement': 0.75, 'bound_agreement': 1.0}
    """
    regime = table["regime"]
    bound = regime != "dispersed"
    stable = table["h_stable"].astype(bool)
    return {
        "named_regimes_seen": float(sum(r in set(regime) for r in ("mill", "flock", "collapse"))),
        "catastrophic_bound_fraction": float(bound[~stable].mean()) if (~stable).any() else math.nan,
        "h_stable_bound_fraction": float(bound[stable].mean()) if stable.any() else math.nan,
        "collapse_agreement": float(((regime == "collapse") == ~stable).mean()),
        "bound_agreement": float((bound == ~stable).mean()),
    }


def ring_radii(x) -> dict:
    """Inner (10th percentile), mean and outer (90th percentile) distance of the particles from their
    centre of mass, for one frame x (N, 2): the annulus of a mill.

    >>> ring_radii([[2.0, 0.0], [0.0, 2.0], [-2.0, 0.0], [0.0, -2.0]])
    {'R_inner': 2.0, 'R_mean': 2.0, 'R_outer': 2.0}
    """
    x = check_positions("x", x)
    r = np.linalg.norm(x - x.mean(axis=0), axis=1)
    return dict(R_inner=float(np.percentile(r, 10)), R_mean=float(r.mean()), R_outer=float(np.percentile(r, 90)))
