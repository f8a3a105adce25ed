"""The S^2 fleet's step loop with every agent advanced in one array operation (`simulate`), the twin
of `varp.mvarp.fleet.simulate` for the support study, which re-runs the fleet once per draw.

The reference advances agent after agent, each through the manifold's checked verbs, in a loop of
N agents x steps Python calls. Here each step is the same arithmetic on arrays of all N agents:

    u_i       = alpha v_i/|v_i| + dV/dd(d_i) log_{x_i}(q)/d_i + (pair sum of eq 42)       (eq 42)
    x_i^{k+1} = exp_{x_i^k}(h v_i^k),   v_i^{k+1} = P^{x_i^k -> x_i^{k+1}}((1 - h mu) v_i^k + h u_i^k)  (eq 52)

with the formulas of `varp.manifolds.Sphere` (eq 53) and `varp.mvarp.model.ControlField` written out
for a batch, element by element the same operations in the same order, so the numbers are the
reference's bit for bit (tests/test_fleet_sphere.py pins them on the table's fleet and on drawn
formations). The reference's step checks (a point off the sphere, an antipodal pair, a non-finite
state) are not repeated per step: a state that would fail one (non-finite, or a pair |x + y| below
the sphere's antipodal tolerance) makes `simulate` return None, and the caller runs the reference,
which raises the error it names.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..manifolds import Sphere
from ..mvarp import fleet as mvarp_fleet
from ..potentials import profile_slope


def _norm(a):
    return np.sqrt((a * a).sum(axis=-1, keepdims=True))      # varp.manifolds.base._norm


def _dot(a, b):
    return (a * b).sum(axis=-1, keepdims=True)               # varp.manifolds.base._dot


def _log(x, y):
    """Sphere.log for broadcast x, y (eq 53), and |x + y| (the antipodal test's number)."""
    diff = y - x
    s = _norm(y + x)
    w = diff - _dot(x, diff) * x
    nw = _norm(w)
    d = 2.0 * np.arctan2(_norm(diff), s)
    return np.where(nw > 0.0, d / np.where(nw > 0.0, nw, 1.0), 0.0) * w, s


def _exp(x, v):
    """Sphere.exp (eq 53)."""
    t = _norm(v)
    safe = np.where(t > 0.0, t, 1.0)
    sinc = np.where(t > 0.0, np.sin(safe) / safe, 1.0)
    return x * np.cos(t) + v * sinc


def _transport(x, y, v):
    """Sphere.transport (eq 53), and |x + y|."""
    return v - (x + y) * (_dot(y, v) / (1.0 + _dot(x, y))), _norm(y + x)


def _pair_force(X, pair):
    """`varp.mvarp.fleet.pair_force` on S^2 (the pair sum of eq 42), and every |x_i + x_j|."""
    logs, s = _log(X[:, None, :], X[None, :, :])                 # (N, N, k): log_{x_i}(x_j)
    d = np.sqrt((logs * logs).sum(axis=-1))                       # Sphere.norm
    slope = profile_slope(d, *pair)
    factor = np.where(d > 0.0, slope / np.where(d > 0.0, d, 1.0), 0.0)
    return (factor[:, :, None] * logs).sum(axis=1), s


def _off(M, X, *tangents) -> bool:
    """Whether the reference's checks would refuse a step from X: a point off the sphere, or one of
    `tangents` not tangent at its point (`Sphere._on`, `Sphere._tangent_at`)."""
    if (np.abs(_norm(X) - 1.0) > M.point_tol).any():
        return True
    return any((np.abs(_dot(X, v)) > M.point_tol * np.maximum(1.0, _norm(v))).any() for v in tangents)


def _slopes(field, d):
    """ControlField.slopes for every agent: d of shape (N, sources) -> (N, sources), the terms of
    a source added in their order from 0 (as its np.bincount)."""
    out = np.zeros(d.shape)
    terms = field._coef * np.exp(-d[:, field._owner] * field._inv_length)
    for t, j in enumerate(field._owner):
        out[:, j] = out[:, j] + terms[:, t]
    return out


def simulate(manifold, sources, x0, v0, alpha, mu, steps, h=0.01, *, Ca_pair=0.0, la_pair=1.0, Cr_pair, lr_pair):
    """`varp.mvarp.fleet.simulate` on S^2 (the same arguments, checked by its `check_fleet`), all
    agents per step at once: the same table, bit for bit, or None when a state would make the
    reference raise (run it for the error)."""
    c = mvarp_fleet.check_fleet(manifold, sources, x0, v0, alpha, mu, steps, h, Ca_pair, la_pair,
                                Cr_pair, lr_pair)
    M, field, steps, h, mu = c["manifold"], c["field"], c["steps"], c["h"], c["mu"]
    if not isinstance(M, Sphere) or M.dim != 2 or field.terms or field._n == 0:
        return None
    X, V, pair = np.array(c["x"]), np.array(c["v"]), c["pair"]
    n, k = X.shape
    coupled = c["active"] and n > 1
    Q = field.Q[None, :, :]
    tol = M.antipodal_tol
    out = np.empty((steps + 1, n, 3 + 2 * k))
    out[0, :, 3:3 + k] = X
    out[0, :, 3 + k:] = V
    damp = 1.0 - h * mu
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for step in range(steps):
            if _off(M, X, h * V):
                return None
            if coupled:
                P, s = _pair_force(X, pair)
                if (s < tol).any():
                    return None
            logs, s = _log(X[:, None, :], Q)                          # (N, S, k): log_{x_i}(q_j)
            if (s < tol).any():
                return None
            d = np.sqrt((logs * logs).sum(axis=-1))                     # Sphere.norm
            factor = np.where(d > 0.0, _slopes(field, d) / np.where(d > 0.0, d, 1.0), 0.0)
            speed = np.sqrt((V * V).sum(axis=-1))
            v_hat = np.where(speed[:, None] > 0.0, V / np.where(speed > 0.0, speed, 1.0)[:, None], 0.0)
            force = np.array([factor[i] @ logs[i] for i in range(n)])  # ControlField.potential_force
            U = field.alpha * v_hat + force
            if coupled:
                U = U + P
            X_next = _exp(X, h * V)
            W = damp * V + h * U
            if not (np.isfinite(X_next).all() and np.isfinite(W).all()) or _off(M, X_next) or _off(M, X, W):
                return None
            V_next, s = _transport(X, X_next, W)
            if (s < tol).any() or not np.isfinite(V_next).all():
                return None
            X, V = X_next, V_next
            out[step + 1, :, 3:3 + k] = X
            out[step + 1, :, 3 + k:] = V
    out[:, :, 0] = np.arange(steps + 1)[:, None]
    out[:, :, 1] = out[:, :, 0] * h
    out[:, :, 2] = np.arange(n)[None, :]
    run = pd.DataFrame(out.reshape((steps + 1) * n, 3 + 2 * k), columns=mvarp_fleet.fleet_columns(k))
    run["step"] = run["step"].astype(int)
    run["agent"] = run["agent"].astype(int)
    return run
