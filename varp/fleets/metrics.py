"""From a fleet run to the numbers its claims use: the worst robot (the claim must hold for every one),
the closest pair, the mill order and how much the law asks of the fans.

    metrics(run, setup, settings)   {name: number} for one fleet run (a `varp.kelly.fleet` table)
    sphere_metrics(run, setup)      the same for an S^2 fleet (`varp.mvarp.fleet`); both take names=[...]
    closest_pair(Z)                 the smallest distance between two robots over a run

Per-robot measures are `varp.kelly.metrics`'s (distance to its own target, arrival, turns round it);
the mill order M is `varp.swarm`'s normalised angular momentum about the fleet's centre.

>>> from varp.fleets.setups import fleet_setup
>>> from varp.tables import read_settings
>>> from varp.paths import SETTINGS
>>> setup = fleet_setup("fleet_swap", {"t_final": 20.0})
>>> m = metrics(setup.simulate(), setup, read_settings(SETTINGS, "kelly"))
>>> 6.0 < m["min_pair_distance"] < 8.0     # 20 s in: closing in from the 8 m square's corners
True
"""

from __future__ import annotations

import math

import numpy as np

from ..trajectory import arrival_index, distance_to, lateral_deviation, outside_share, turns_about, wanted
from ..manifolds import Sphere
from ..mvarp import fleet as mvarp_fleet
from ..swarm.model import angular_momentum

NAN = float("nan")


#: The metrics of `metrics` and of `sphere_metrics`, by name (what `names` may ask for).
METRICS = ("min_target_distance", "arrival_time", "turns_after_arrival", "ends_on_start_side",
           "min_pair_distance", "min_pair_distance_over_lr", "M", "thrust_outside_limits_share",
           "max_thrust", "min_thrust", "max_excess")
SPHERE_METRICS = ("min_target_distance", "min_pair_distance", "min_pair_distance_over_lr")


def metrics(run, setup, settings: dict, names=None) -> dict:
    """Every metric of data/fleet_claims.csv, from one run of `setup`; with `names`, only those
    (the same numbers, bit for bit).

    >>> from varp.fleets.setups import fleet_setup
    >>> setup = fleet_setup("fleet_swap", {"t_final": 1.0})
    >>> run = setup.simulate(compiled_loop=False)
    >>> m = metrics(run, setup, {"arrival_radius": 0.5, "settle_time": 20.0}, names=["min_pair_distance", "max_excess"])
    >>> {k: round(v, 6) for k, v in m.items()}      # 1 s in: still near the 8 m square's corners
    {'min_pair_distance': 7.9705, 'max_excess': 0.0}
    """
    names, want = wanted(names, METRICS)
    n = setup.n
    h = setup.h
    Z = run[["x", "y"]].to_numpy().reshape(-1, n, 2)
    # the thrusts the fans exert: the law's on ideal fans, the applied ones on limited fans (notebook 10)
    F = run[["FR_applied", "FL_applied"] if "FR_applied" in run else ["FR", "FL"]].to_numpy().reshape(-1, n, 2)
    t = run["t"].to_numpy()[::n]
    closest, arrivals, turns, start_side = [], [], [], []
    obstacles = [o for o in setup.obstacles if o not in setup.walls]
    for i, target in enumerate(setup.targets):
        q = target.position
        d = distance_to(Z[:, i, 0], Z[:, i, 1], q)
        closest.append(float(d.min()))
        ia = arrival_index(d, settings["arrival_radius"])
        arrivals.append(float(t[ia]) if ia is not None else NAN)
        if ia is not None:
            if want("turns_after_arrival"):
                settle = min(ia + int(round(settings["settle_time"] / h)), len(t) - 1)
                turns.append(abs(turns_about(Z[settle:, i, 0], Z[settle:, i, 1], q)))
        else:
            turns.append(NAN)
        if len(obstacles) > 1:
            a, b = obstacles[0].position, obstacles[-1].position
            side = lateral_deviation(np.array([Z[0, i, 0], Z[-1, i, 0]]), np.array([Z[0, i, 1], Z[-1, i, 1]]), a, b)
            start_side.append(float(np.sign(side[0]) == np.sign(side[1])))
    out = {"min_target_distance": max(closest),                       # the worst robot's closest approach
           "arrival_time": max(arrivals) if all(math.isfinite(a) for a in arrivals) else NAN,
           "ends_on_start_side": max(start_side) if start_side else NAN}
    if want("turns_after_arrival"):
        out["turns_after_arrival"] = min(turns) if all(math.isfinite(x) for x in turns) else NAN
    if want("min_pair_distance", "min_pair_distance_over_lr"):
        out["min_pair_distance"] = closest_pair(Z)
        out["min_pair_distance_over_lr"] = out["min_pair_distance"] / setup.pair[3]
    if want("M"):
        V = run[["u", "v"]].to_numpy().reshape(-1, n, 2)
        tail = slice(len(t) - max(2, len(t) // 10), len(t))
        out["M"] = float(np.mean(angular_momentum(Z[tail], V[tail]))) if n > 1 else NAN
    limit = setup.row["fan_limit"]
    out["thrust_outside_limits_share"] = outside_share(F, 0.0, limit)
    out["max_thrust"] = float(F.max())
    out["min_thrust"] = float(F.min())
    out["max_excess"] = float(max(F.max() - limit, -F.min(), 0.0))
    return out if names is None else {k: out[k] for k in METRICS if k in names}


def closest_pair(Z) -> float:
    """The smallest distance between two robots over a whole run, Z of shape (steps, N, 2) (inf for
    a lone robot): `varp.kelly.fleet.pair_distance`'s minimum (the same number, bit for bit: each
    squared distance is the same dx dx + dy dy as its norm's, and the square root of the smallest
    is the smallest root, sqrt being correctly rounded hence monotone), robot i against every later
    one instead of all N^2 pairs of every step at once.

    >>> closest_pair(np.array([[[0.0, 0.0], [3.0, 4.0], [0.0, 10.0]]]))
    5.0
    """
    X = np.ascontiguousarray(Z[:, :, 0])
    Y = np.ascontiguousarray(Z[:, :, 1])
    best = math.inf
    for i in range(Z.shape[1] - 1):
        dx = X[:, i + 1:] - X[:, i:i + 1]
        dy = Y[:, i + 1:] - Y[:, i:i + 1]
        best = min(best, float((dx * dx + dy * dy).min()))
    return math.sqrt(best)


def sphere_metrics(run, setup, names=None) -> dict:
    """The metrics of data/sphere_fleet_claims.csv from one S^2 fleet run: the worst agent's closest
    approach to the target (rad) and the closest pair over the pair potential's l_r.

    >>> from varp.fleets.setups import sphere_fleet_setup
    >>> setup = sphere_fleet_setup("sphere_fleet", {"steps": 10})
    >>> {k: round(v, 6) for k, v in sphere_metrics(setup.simulate(), setup).items()}
    {'min_target_distance': 0.756989, 'min_pair_distance': 0.068011, 'min_pair_distance_over_lr': 1.360222}
    """
    names, _ = wanted(names, SPHERE_METRICS)
    S2 = Sphere(2)
    n = setup.n
    X = run[["x1", "x2", "x3"]].to_numpy().reshape(-1, n, 3)
    q = np.asarray(setup.target.position)
    closest = [float(S2.dist(X[:, i], q).min()) for i in range(n)]
    pair = mvarp_fleet.pair_distance(S2, run)
    out = {"min_target_distance": max(closest), "min_pair_distance": float(pair.min()),
           "min_pair_distance_over_lr": float(pair.min()) / setup.row["lr_pair"]}
    return out if names is None else {k: out[k] for k in SPHERE_METRICS if k in names}
