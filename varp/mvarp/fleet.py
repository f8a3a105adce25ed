"""Fleets on a manifold: N vehicles under M-VARP, each an obstacle for the others (the paper's
future-work item, section 5; the multi-vehicle rule of section 2.2, stated with
eq 3: "each vehicle other than the i-th one will be considered as an obstacle for the i-th vehicle").

Agent i follows the control field of eq 42 in the potential of the sources plus, for every other
agent j != i, the eq 40 profile of a source centred on agent j's position at the same step, with the
pair's own magnitudes and lengths (Ca_pair, la_pair, Cr_pair, lr_pair):

    u_i = alpha v_i/|v_i| + sum_s dV_s/dd(d_is) log_{x_i}(q_s)/d_is
                          + sum_{j != i} dV_pair/dd(d_ij) log_{x_i}(x_j)/d_ij,   d_ij = d(x_i, x_j)  (eq 42)

and every agent advances by eq 52 from the states of step k, all together:

    x_i^{k+1} = exp_{x_i^k}(h v_i^k),   v_i^{k+1} = P^{x_i^k -> x_i^{k+1}}((1 - h mu) v_i^k + h u_i^k).

    simulate(manifold, sources, x0, v0, alpha, mu, steps, h, *, Cr_pair, lr_pair, ...)
                              the fleet's run: every agent per step at once, through the model's own
                              `ControlField` (which takes (N, k) states) and `euler_step` (eq 52)
    check_fleet(...)          every input checked (and named) before any step
    pair_force(...)           the pair sum of eq 42 for every agent at once
    pair_distance(M, run)     the smallest distance d(x_i, x_j) between two agents at each step
    agent(run, i)             one agent's rows as a `varp.mvarp.model.simulate` table

One agent is exactly `varp.mvarp.model.simulate`; with Ca_pair = Cr_pair = 0 the agents are
independent runs of it, bit for bit (tests/test_fleet_sphere.py): the batch runs the same arithmetic,
element by element, as one state.

>>> from varp.manifolds import Sphere, latlon_to_point
>>> S2, q = Sphere(2), latlon_to_point(0, 45)
>>> x0 = latlon_to_point([10, -10], [0, 0])
>>> v0 = [[0.0, 0.5, 0.0], [0.0, 0.5, 0.0]]
>>> run = simulate(S2, [Source(tuple(q), Ca=3, la=0.2)], x0, v0, alpha=1.0, mu=4.0, steps=10,
...                Cr_pair=1.0, lr_pair=0.1)
>>> run.shape, list(run.columns[:3])
((22, 9), ['step', 't', 'agent'])
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..checks import NonFiniteValue, check_memory, finite_array, non_finite_state
from ..manifolds import Manifold
from ..potentials import Source, check_magnitudes, profile_slope
from .model import ControlField, check_manifold, check_resolution, check_run, check_start, columns, euler_step

__all__ = ["simulate", "check_fleet", "pair_force", "pair_distance", "agent", "fleet_columns", "METHODS"]

#: Only eq 52: the model's Heun step evaluates its predictor slope with the others held at step k,
#: which is not Heun's rule for the coupled fleet, so it is not offered.
METHODS = ("euler",)

PAIR_NAMES = ("Ca_pair", "la_pair", "Cr_pair", "lr_pair")


def fleet_columns(k: int) -> list[str]:
    """The columns of a fleet run in ambient dimension k: step t agent x1..xk v1..vk."""
    base = columns(k)
    return base[:2] + ["agent"] + base[2:]


def _states(name: str, value, k: int) -> np.ndarray:
    """`value` as an (N, k) float array of finite numbers, N >= 1."""
    arr = finite_array(name, value)
    if arr.ndim != 2 or arr.shape[1] != k or arr.shape[0] < 1:
        raise ValueError(f"{name} must hold one row of {k} coordinates per agent (shape (N, {k}), N >= 1), "
                         f"got shape {arr.shape}")
    return arr


def check_fleet(manifold, sources, x0, v0, alpha, mu, steps, h, Ca_pair, la_pair, Cr_pair, lr_pair,
                method="euler") -> dict:
    """Every input of a fleet run, checked before any step: a ValueError names the bad one.

    The checks are the model's (`ControlField`, `check_run`, `check_resolution`, `check_start`, the
    manifold's `check_point`/`check_tangent`) agent by agent, plus the pair's: magnitudes as
    `check_magnitudes`, and, where the pair potential is on, no two agents at distance 0 (no direction
    for their repulsion) or where log is undefined (antipodal on a sphere). The sphere's step bound
    counts every other agent as one more source, and the memory check the whole fleet's table.
    """
    manifold = check_manifold(manifold)
    field = ControlField(manifold, sources, alpha)
    k = manifold.ambient_dim
    X = _states("x0", x0, k)
    V = _states("v0", v0, k)
    if V.shape != X.shape:
        raise ValueError(f"v0 must have the shape of x0 {X.shape} (one velocity per agent), got {V.shape}")
    n = X.shape[0]
    steps, h, mu = check_run(steps, h, mu, k)
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {METHODS} for a fleet, got {method!r}")
    pair = check_magnitudes(Ca_pair, la_pair, Cr_pair, lr_pair, names=PAIR_NAMES)
    active = pair[0] != 0.0 or pair[2] != 0.0
    xs = [manifold.check_point(f"x0[{i}]", X[i]) for i in range(n)]
    vs = [manifold.check_tangent(f"v0[{i}]", xs[i], V[i]) for i in range(n)]
    for i in range(n):
        try:
            check_start(manifold, field.sources, xs[i])
        except ValueError as err:
            raise ValueError(f"x0[{i}]: {err}") from None
    if active:
        for i in range(n):
            for j in range(i + 1, n):
                try:
                    manifold.log(xs[i], xs[j])
                except ValueError as err:
                    raise ValueError(f"x0[{i}] = {xs[i].tolist()!r} and x0[{j}] = {xs[j].tolist()!r} have no "
                                     "geodesic between them (antipodal?), so "
                                     f"their pair potential has no direction: {err}") from None
                if float(manifold.dist(xs[i], xs[j])) == 0.0:
                    raise ValueError(f"x0[{i}] and x0[{j}] are the same point {xs[i].tolist()!r} (distance 0): "
                                     "the pair potential between them has no direction there")
    others = (Source(tuple(xs[0]), *pair),) * (n - 1) if active else ()
    try:
        check_resolution(manifold, field.sources + others, field.alpha, mu, h,
                         max(float(manifold.norm(x, v)) for x, v in zip(xs, vs)))
    except ValueError as err:
        raise ValueError(f"{err} (sources[{len(field.sources)}:] are the {n - 1} other agents, "
                         f"with Ca_pair/la_pair = {pair[0]!r}/{pair[1]!r}, Cr_pair/lr_pair = "
                         f"{pair[2]!r}/{pair[3]!r})" if others else str(err)) from None
    width = len(fleet_columns(k))
    check_memory("steps", steps, (steps + 1) * n * width * 8 * 2,
                 f"the fleet's table of {n} agents x {steps + 1} steps x {width} columns")
    return dict(manifold=manifold, field=field, x=xs, v=vs, steps=steps, h=h, mu=mu, pair=pair,
                active=active)


def pair_force(manifold: Manifold, X, Ca_pair, la_pair, Cr_pair, lr_pair) -> np.ndarray:
    """sum_{j != i} dV_pair/dd(d_ij) log_{x_i}(x_j) / d_ij for every agent i (the pair part of eq 42).

    X has shape (N, k); the result too. All N^2 logarithms at once (the manifold verbs broadcast);
    an agent at distance 0 from another, itself included, gets 0 from it, as a source at d = 0 in
    `ControlField.potential_force`.
    """
    logs = manifold.log(X[:, None, :], X[None, :, :])            # (N, N, k): log_{x_i}(x_j)
    d = manifold.norm(X[:, None, :], logs)                        # (N, N): d(x_i, x_j)  (eq 33)
    slope = profile_slope(d, Ca_pair, la_pair, Cr_pair, lr_pair)
    factor = np.where(d > 0.0, slope / np.where(d > 0.0, d, 1.0), 0.0)
    return (factor[:, :, None] * logs).sum(axis=1)


def simulate(manifold: Manifold, sources, x0, v0, alpha: float, mu: float, steps: int, h: float = 0.01,
             *, Ca_pair: float = 0.0, la_pair: float = 1.0, Cr_pair: float, lr_pair: float,
             method: str = "euler") -> pd.DataFrame:
    """Simulate N agents under M-VARP on a manifold, each one an obstacle for the others (the
    multi-vehicle rule of section 2.2 / eq 3, with eq 42's distance and log), all advanced together
    by eq 52 from the states of step k.

    Parameters
    ----------
    manifold : Manifold
        The state space: `Sphere(2)`, `Euclidean(2)`, ...
    sources : sequence of Source
        Targets and obstacles every agent sees.
    x0, v0 : (N, k) array-like
        Every agent's start on the manifold and velocity in its tangent space (N >= 1).
    alpha, mu, steps, h : as `varp.mvarp.model.simulate`.
    Ca_pair, la_pair, Cr_pair, lr_pair : float
        The eq 40 profile each agent sees round every other one (Cr_pair > 0: they repel). With
        Ca_pair = Cr_pair = 0 no pair term is added at all.
    method : {"euler"}
        Eq 52, the paper's scheme (the only one offered for a fleet; see `METHODS`).

    Returns
    -------
    pandas.DataFrame
        Columns ``step t agent x1..xk v1..vk``, (steps + 1) N rows ordered by step then agent.

    Raises
    ------
    ValueError
        On bad input (see `check_fleet`), before any step; if log becomes undefined between an
        agent and a source or another agent (antipodal); if the state stops being finite.
    """
    c = check_fleet(manifold, sources, x0, v0, alpha, mu, steps, h, Ca_pair, la_pair, Cr_pair, lr_pair,
                    method)
    M, field, steps, h, mu, pair = c["manifold"], c["field"], c["steps"], c["h"], c["mu"], c["pair"]
    X, V = np.array(c["x"]), np.array(c["v"])
    n, k = X.shape
    coupled = c["active"] and n > 1
    out = np.empty((steps + 1, n, 3 + 2 * k))
    out[0, :, 3:3 + k] = X
    out[0, :, 3 + k:] = V
    damp = 1.0 - h * mu
    with np.errstate(over="ignore", invalid="ignore"):
        for step in range(steps):
            try:
                U = field(X, V)                                  # eq 42 for every agent
                if coupled:
                    U = U + pair_force(M, X, *pair)
                X_next, V_next = euler_step(M, X, V, U, h, damp)   # eq 52 for every agent
            except NonFiniteValue:
                raise non_finite_state("mvarp.fleet.simulate", step + 1, {"x": X.tolist(), "v": V.tolist()}) from None
            except ValueError as err:
                raise ValueError(f"mvarp.fleet.simulate: step {step + 1}: {_failing_agent(M, field, X, V, pair, coupled, h, damp)}"
                                 f"{err}") from None
            finite = np.isfinite(X_next).all(axis=1) & np.isfinite(V_next).all(axis=1)
            if not finite.all():
                i = int(np.flatnonzero(~finite)[0])
                raise non_finite_state("mvarp.fleet.simulate", step + 1,
                                       {"agent": i, "x": X_next[i].tolist(), "v": V_next[i].tolist()})
            X, V = X_next, V_next
            out[step + 1, :, 3:3 + k] = X
            out[step + 1, :, 3 + k:] = V
    out[:, :, 0] = np.arange(steps + 1)[:, None]
    out[:, :, 1] = out[:, :, 0] * h
    out[:, :, 2] = np.arange(n)[None, :]
    run = pd.DataFrame(out.reshape((steps + 1) * n, 3 + 2 * k), columns=fleet_columns(k))
    run["step"] = run["step"].astype(int)
    run["agent"] = run["agent"].astype(int)
    return run


def _failing_agent(M, field, X, V, pair, coupled, h, damp) -> str:
    """'agent i: ' for the first agent whose step, taken alone through the one-state faces, raises
    (the batch's error names a point, not its agent); '' when none does alone."""
    try:
        P = pair_force(M, X, *pair) if coupled else np.zeros_like(X)
    except ValueError:
        return ""           # two agents antipodal: the error names both points
    for i in range(len(X)):
        try:
            euler_step(M, X[i], V[i], field(X[i], V[i]) + P[i], h, damp)
        except ValueError:
            return f"agent {i}: "
    return ""


def agent(run: pd.DataFrame, i: int) -> pd.DataFrame:
    """Agent i's rows of a fleet run, as the table `varp.mvarp.model.simulate` returns."""
    rows = run[run["agent"] == i]
    if rows.empty:
        raise ValueError(f"the run has no agent {i!r}; it has {sorted(set(run['agent'].astype(int)))}")
    return rows.drop(columns="agent").reset_index(drop=True)


def pair_distance(manifold: Manifold, run: pd.DataFrame) -> np.ndarray:
    """The smallest distance d(x_i, x_j), i != j, at each step of a fleet run (inf for a lone agent)."""
    manifold = check_manifold(manifold)
    k = manifold.ambient_dim
    n = int(run["agent"].max()) + 1
    X = run[[f"x{c}" for c in range(1, k + 1)]].to_numpy().reshape(-1, n, k)
    if n < 2:
        return np.full(X.shape[0], np.inf)
    d = manifold.dist(X[:, :, None, :], X[:, None, :, :])
    d[:, np.arange(n), np.arange(n)] = np.inf
    return d.min(axis=(1, 2))
