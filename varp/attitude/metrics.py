"""The numbers the attitude claims use (data/attitude_claims.csv, kinds of model so3 in data/claim_kinds.csv).

    min_target_distance       the closest the attitude comes to the target's, d(R, R_T) in rad (eq 33)
    closest_obstacle_over_lr  the closest approach to a forbidden attitude over its l_r (inf: none)
    min_sun_angle_over_cone   the boresight's smallest angle to the Sun over the cone's half-angle
    subgroup_offset           the largest part of log(R0^T R(t)) off the axis of the initial velocity (rad)
    arrival_time              when the attitude first comes within the arrival radius (nan: never)
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..manifolds.so3 import angle_axis
from ..mvarp.metrics import positions
from .model import boresight

#: The run's rotations, flattened: shape (steps + 1, 9) (the states of any M-VARP run).
attitudes = positions


def target_distance(run: pd.DataFrame, setup) -> np.ndarray:
    """d(R(t), R_T) at every step.

    >>> from varp.attitude.setups import attitude_setup
    >>> setup = attitude_setup("slew", {"steps": 10})
    >>> np.round(target_distance(setup.simulate(), setup)[[0, -1]], 6).tolist()    # 2 rad to go at the start
    [1.999995, 1.995639]
    """
    return setup.manifold.dist(attitudes(run), np.asarray(setup.target.position))


def sun_angle_deg(run: pd.DataFrame, setup) -> np.ndarray:
    """The boresight's angle to the Sun at every step, in degrees.

    >>> from varp.attitude.setups import attitude_setup
    >>> setup = attitude_setup("slew", {"steps": 10})
    >>> np.round(sun_angle_deg(setup.simulate(), setup)[[0, -1]], 3).tolist()
    [57.478, 57.255]
    """
    return np.degrees(setup.scene["cone"].sun_angle(attitudes(run)))


def subgroup_offset(run: pd.DataFrame, setup) -> float:
    """max_t |w(t) - (w(t).u) u|, w(t) = vee(log(R0^T R(t))), u the axis of w0: 0 on the subgroup
    R0 exp(s u^) (rounding aside), whatever s(t) does.

    >>> from varp.attitude.setups import attitude_setup
    >>> on, off = attitude_setup("subgroup", {"steps": 10}), attitude_setup("slew", {"steps": 10})
    >>> round(subgroup_offset(on.simulate(), on), 6), round(subgroup_offset(off.simulate(), off), 6)
    (0.0, 0.000499)
    """
    w0 = np.asarray(setup.row["w0"], dtype=float)
    u = w0 / np.linalg.norm(w0)
    R = attitudes(run).reshape(-1, 3, 3)
    R0 = R[0]
    _, w = angle_axis(R0.T @ R)
    off = w - (w @ u)[:, None] * u
    return float(np.sqrt((off * off).sum(axis=1)).max())


def metrics(run: pd.DataFrame, setup, settings: dict) -> dict:
    """Every metric of the attitude claims for one run.

    >>> from varp.attitude.setups import attitude_setup
    >>> setup = attitude_setup("slew", {"steps": 10})
    >>> m = metrics(setup.simulate(), setup, {"arrival_radius": 0.1})
    >>> round(m["min_target_distance"], 6), m["closest_obstacle_over_lr"], m["arrival_time"]   # 0.1 s: not there
    (1.995639, inf, nan)
    """
    d = target_distance(run, setup)
    R = attitudes(run)
    closest = math.inf
    for s in setup.obstacles:
        closest = min(closest, float(setup.manifold.dist(R, np.asarray(s.position)).min()) / s.lr)
    arrived = np.flatnonzero(d <= settings["arrival_radius"])
    sun = setup.scene["cone"].sun_angle(R)
    return dict(min_target_distance=float(d.min()), final_target_distance=float(d[-1]),
                closest_obstacle_over_lr=closest,
                min_sun_angle_over_cone=float(sun.min()) / math.radians(setup.scene["cone"].cone_deg),
                min_sun_angle_deg=math.degrees(float(sun.min())),
                subgroup_offset=subgroup_offset(run, setup),
                arrival_time=float(run["t"].iloc[arrived[0]]) if arrived.size else math.nan,
                final_boresight=tuple(boresight(R[-1]).round(6)))
