"""Fleets of Kelly robots under VARP (section 2.2's multi-vehicle rule (the definitions of eq 3)): "in the case of multiple
vehicle control, each vehicle other than the i-th one will be considered as an obstacle for the i-th
vehicle".

Each robot's fans follow eqs 20-23 in the potential of the sources plus, for every other robot j, the
eq 4 potential of a source centred on robot j's position at the same step, with the pair's own
magnitudes and lengths (Ca_pair, la_pair, Cr_pair, lr_pair). Each plant is eq 5, advanced by forward
Euler (eqs 29-32), all robots together from the states of step n.

    simulate(sources, starts, theta0, alpha, t_final, h, *, Cr_pair, lr_pair, ...)
                               the reference loop (the model's own functions, robot by robot); with
                               compiled=True the numba twin of varp.kelly.compiled, bit for bit
    check_fleet(...)           every input checked (and named) before any step
    pair_distance(run)         the smallest distance between two robots at each step
    agent(run, i)              one robot's rows as a varp.kelly.simulate table

One robot is exactly `varp.kelly.simulate`; with Ca_pair = Cr_pair = 0 the robots are independent
runs, bit for bit (tests/test_fleet.py).

>>> from varp.potentials import Source
>>> run = simulate([Source((5.0, 0.0), Ca=4.0, la=5.0)], [(0.0, 1.0), (0.0, -1.0)], [0.0, 0.0],
...                alpha=0.2, t_final=1.0, Cr_pair=1.0, lr_pair=0.5)
>>> run.shape, sorted(set(run["agent"]))
((202, 10), [0, 1])
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..elementary import cos_sin
from ..checks import check_memory, finite_real, non_finite_state, positive
from ..potentials import Source, check_sources, planar_gradient, planar_terms, slope_columns
from . import compiled
from .model import (
    APPLIED,
    COLUMNS,
    IDEAL_FANS,
    KELLY,
    Robot,
    check_allocation,
    check_fan_limits,
    check_run,
    check_start,
    fan_outputs,
    plant_rates,
    run_columns,
    thrusts_from_gradient,
    wrap_angle,
)

FLEET_COLUMNS = ["t", "agent", *COLUMNS[1:]]


def _per_agent(name: str, value, n: int) -> np.ndarray:
    """A number for every robot, or one number for all of them."""
    arr = np.atleast_1d(np.asarray(value, dtype=float)) if not isinstance(value, str) else None
    if arr is None or arr.ndim != 1 or arr.size not in (1, n):
        raise ValueError(f"{name} must be a number or one number per robot ({n}), got {value!r}")
    for k, v in enumerate(arr):
        finite_real(f"{name}[{k}]" if arr.size > 1 else name, float(v))
    return np.broadcast_to(arr, (n,)).astype(float)


def check_fleet(sources, starts, theta0, alpha, t_final, h, Ca_pair, la_pair, Cr_pair, lr_pair,
                u0=0.0, v0=0.0, omega0=0.0, robot: Robot = KELLY, own_sources=None) -> dict:
    """Every input of a fleet run, checked before any step: a ValueError names the bad one.

    >>> target = [Source((5.0, 0.0), Ca=4.0, la=5.0)]
    >>> c = check_fleet(target, [(0.0, 1.0), (0.0, -1.0)], [0.0, 0.0], 0.2, 1.0, 0.01, 0.0, 1.0, 1.0, 0.5)
    >>> c["steps"], c["active"], c["theta0"].tolist(), c["u0"].tolist()
    (100, True, [0.0, 0.0], [0.0, 0.0])
    >>> check_fleet(target, [(0.0, 1.0), (0.0, -1.0)], [0.0], 0.2, 1.0, 0.01, 0.0, 1.0, 1.0, 0.5)
    Traceback (most recent call last):
    ...
    ValueError: theta0 must hold one heading per robot: 2 starts, got theta0 = [0.0]
    """
    sources = check_sources(sources, dim=2)
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a varp.kelly.Robot, got {robot!r}")
    try:
        P = np.asarray(starts, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"starts must be a list of (x, y) points, got {starts!r}") from None
    if P.ndim != 2 or P.shape[1] != 2 or P.shape[0] < 1:
        raise ValueError(f"starts must hold at least one (x, y) point (N >= 1), got shape {P.shape}")
    n = P.shape[0]
    if own_sources is None:
        own = [()] * n
    else:
        if isinstance(own_sources, str) or len(own_sources) != n:
            raise ValueError(f"own_sources must hold one list of sources per robot ({n}), got {own_sources!r}")
        own = [tuple(check_sources(o, dim=2)) for o in own_sources]
        if len({len(o) for o in own}) > 1:
            raise ValueError(f"own_sources must give every robot as many sources, got {[len(o) for o in own]}")
    for i, p in enumerate(P):
        check_start(sources + tuple(own[i]), tuple(p))
    if isinstance(theta0, str) or np.ndim(theta0) != 1 or len(theta0) != n:
        raise ValueError(f"theta0 must hold one heading per robot: {n} starts, got theta0 = {theta0!r}")
    th = _per_agent("theta0", theta0, n)
    pair = Source((0.0, 0.0), Ca=Ca_pair, la=la_pair, Cr=Cr_pair, lr=lr_pair)   # checks the magnitudes
    active = pair.Ca != 0.0 or pair.Cr != 0.0
    if active:
        for i in range(n):
            for j in range(i + 1, n):
                if P[i, 0] == P[j, 0] and P[i, 1] == P[j, 1]:
                    raise ValueError(f"starts[{i}] and starts[{j}] are the same point {tuple(P[i])!r}: the pair "
                                     "potential between them has no direction there")
    alpha = positive("alpha", alpha)
    h = positive("h", h)
    steps = check_run(positive("t_final", t_final), h, robot)
    check_memory("t_final / h", steps * n, (steps + 1) * n * len(FLEET_COLUMNS) * 8 * 2,
                 f"the fleet's table of {len(FLEET_COLUMNS)} columns per robot and step")
    return dict(sources=sources, own=own, starts=P, theta0=th, alpha=alpha, h=h, steps=steps, pair=pair,
                active=active, u0=_per_agent("u0", u0, n), v0=_per_agent("v0", v0, n),
                omega0=_per_agent("omega0", omega0, n), robot=robot)


def _table(out: np.ndarray, h: float) -> pd.DataFrame:
    steps1, n, _ = out.shape
    flat = out.reshape(steps1 * n, out.shape[2])
    table = pd.DataFrame(flat, columns=FLEET_COLUMNS + (APPLIED if out.shape[2] > len(FLEET_COLUMNS) else []))
    table["t"] = np.repeat(np.arange(steps1) * h, n)
    table["agent"] = np.tile(np.arange(n), steps1)
    table["theta"] = wrap_angle(table["theta"].to_numpy())
    return table


def simulate(sources, starts, theta0, alpha: float, t_final: float, h: float = 0.01, *,
             Ca_pair: float = 0.0, la_pair: float = 1.0, Cr_pair: float, lr_pair: float,
             u0=0.0, v0=0.0, omega0=0.0, robot: Robot = KELLY, own_sources=None,
             compiled_loop: bool = False, fan_limits=IDEAL_FANS, allocation: str = "clip") -> pd.DataFrame:
    """Simulate N Kelly robots, each steered by eqs 20-23 with the others as sources (section 2.2),
    each plant advanced by forward Euler (eqs 29-32) from the states of the same step.

    Parameters
    ----------
    sources : sequence of Source
        Targets and obstacles (m).
    starts : (N, 2) array-like
        Every robot's z(0), in m.
    theta0 : sequence of N floats
        Every robot's theta(0), in rad.
    alpha, t_final, h : float
        As `varp.kelly.simulate`.
    Ca_pair, la_pair, Cr_pair, lr_pair : float
        The eq 4 potential each robot sees round every other one (Cr_pair > 0: they repel).
    u0, v0, omega0 : float or N floats
        Initial velocities (m/s, m/s, rad/s).
    own_sources : N lists of Source, optional
        Sources each robot alone sees, after the shared ones (its own target, say), as many for each.
    compiled_loop : bool
        Run the numba twin (`varp.kelly.compiled.fleet_record`): the same numbers, bit for bit.
    fan_limits, allocation
        Every robot's fans, as `varp.kelly.simulate`'s: the plant sees the thrusts they apply
        (`fan_outputs`), and a limited run's table adds FR_applied, FL_applied.

    Returns
    -------
    pandas.DataFrame
        t agent x y u v theta omega FR FL, one row per robot and step ((steps + 1) N rows, by step
        then robot), theta wrapped to [0, 2 pi).

    >>> target, starts = [Source((5.0, 0.0), Ca=4.0, la=5.0)], [(0.0, 1.0), (0.0, -1.0)]
    >>> apart = simulate(target, starts, [0.0, 0.0], 0.2, 1.0, Cr_pair=1.0, lr_pair=0.5)
    >>> alone = simulate(target, starts, [0.0, 0.0], 0.2, 1.0, Cr_pair=0.0, lr_pair=0.5)
    >>> list(apart.columns)
    ['t', 'agent', 'x', 'y', 'u', 'v', 'theta', 'omega', 'FR', 'FL']
    >>> round(float(pair_distance(apart)[-1]), 6), round(float(pair_distance(alone)[-1]), 6)  # repelled
    (1.99997, 1.999914)
    """
    c = check_fleet(sources, starts, theta0, alpha, t_final, h, Ca_pair, la_pair, Cr_pair, lr_pair,
                    u0, v0, omega0, robot, own_sources)
    n, steps, h, alpha, robot = len(c["starts"]), c["steps"], c["h"], c["alpha"], c["robot"]
    lo, hi = check_fan_limits(fan_limits)
    torque_first = check_allocation(allocation)
    limited = len(run_columns(fan_limits, allocation)) > len(COLUMNS)
    state0 = np.column_stack([c["starts"], c["u0"], c["v0"], c["theta0"], c["omega0"]])
    out = np.empty((steps + 1, n, len(FLEET_COLUMNS) + (2 if limited else 0)))
    if compiled_loop:
        src = np.array([[compiled.source_row(s) for s in c["sources"] + own] for own in c["own"]]).reshape(n, -1, 6)
        p = c["pair"]
        pair = np.array(slope_columns(p.Ca, p.la, p.Cr, p.lr))   # a zero magnitude pads to (0, 1): no term
        failed = compiled.fleet_record(np.ascontiguousarray(state0), alpha, src, pair,
                                       compiled.robot_array(robot, (lo, hi), allocation), h, steps, out)
        if failed >= 0:
            raise non_finite_state("kelly.fleet.simulate", int(failed), {"step": int(failed)})
        return _table(out, h)
    terms = [planar_terms(c["sources"] + own) for own in c["own"]]
    p = c["pair"]
    pair_terms = tuple(float(k) for k in slope_columns(p.Ca, p.la, p.Cr, p.lr)) if c["active"] else ()
    states = [tuple(row) for row in state0]
    for k in range(steps + 1):
        rates = []
        for i, (x, y, u, v, th, om) in enumerate(states):
            gx, gy = planar_gradient(terms[i], x, y)              # eq 7 over the sources
            if pair_terms and n > 1:                              # ... and over the other robots
                px, py = planar_gradient(tuple((s[0], s[1], pair_terms) for j, s in enumerate(states)
                                               if j != i), x, y)
                gx += px
                gy += py
            cs, sn = cos_sin(th)
            FR, FL = thrusts_from_gradient(gx, gy, cs, sn, alpha)                      # eqs 20-23
            aR, aL = fan_outputs(FR, FL, lo, hi, torque_first)                          # the fans
            rates.append(plant_rates(u, v, om, aR, aL, cs, sn, robot.m, robot.mu, robot.J,
                                     robot.psi, robot.r_f))                            # eq 5
            out[k, i, 2:8] = (x, y, u, v, th, om)
            out[k, i, 8:10] = (FR, FL)
            if limited:
                out[k, i, 10:12] = (aR, aL)
        if k == steps:
            break
        states = [tuple(s + h * r for s, r in zip(state, rate)) for state, rate in zip(states, rates)]
        if not all(math.isfinite(sum(s)) for s in states):
            raise non_finite_state("kelly.fleet.simulate", k + 1, {"step": k + 1})
    return _table(out, h)


def agent(run: pd.DataFrame, i: int) -> pd.DataFrame:
    """Robot i's rows of a fleet run, as the table `varp.kelly.simulate` returns.

    >>> from varp.kelly.model import simulate as simulate_one
    >>> target = [Source((5.0, 0.0), Ca=4.0, la=5.0)]
    >>> run = simulate(target, [(0.0, 1.0), (0.0, -1.0)], [0.0, 0.0], 0.2, 1.0, Cr_pair=0.0, lr_pair=0.5)
    >>> agent(run, 1).equals(simulate_one(target, (0.0, -1.0), 0.0, 0.2, 1.0))   # no pair term: alone
    True
    >>> agent(run, 2)
    Traceback (most recent call last):
    ...
    ValueError: the run has no robot 2; it has [0, 1]
    """
    rows = run[run["agent"] == i]
    if rows.empty:
        raise ValueError(f"the run has no robot {i!r}; it has {sorted(set(run['agent'].astype(int)))}")
    return rows.drop(columns="agent").reset_index(drop=True)


def pair_distance(run: pd.DataFrame) -> np.ndarray:
    """The smallest distance between two robots at each step (inf for a lone robot).

    >>> target = [Source((5.0, 0.0), Ca=4.0, la=5.0)]
    >>> run = simulate(target, [(0.0, 1.0), (0.0, -1.0)], [0.0, 0.0], 0.2, 0.02, Cr_pair=1.0, lr_pair=0.5)
    >>> pair_distance(run).round(6).tolist()
    [2.0, 2.0, 2.0]
    >>> pair_distance(simulate(target, [(0.0, 1.0)], [0.0], 0.2, 0.02, Cr_pair=1.0, lr_pair=0.5)).tolist()
    [inf, inf, inf]
    """
    n = int(run["agent"].max()) + 1
    Z = run[["x", "y"]].to_numpy().reshape(-1, n, 2)
    if n < 2:
        return np.full(Z.shape[0], math.inf)
    d = np.linalg.norm(Z[:, :, None, :] - Z[:, None, :, :], axis=-1)
    d[:, np.arange(n), np.arange(n)] = math.inf
    return d.min(axis=(1, 2))
