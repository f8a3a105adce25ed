"""The swarm's pair loop compiled by numba: eqs 1-2 as plain loops, each pair visited once.

`varp.swarm.model.simulate` calls these; there is no other implementation of the forces, so this is
the model's own code, compiled. With `NUMBA_DISABLE_JIT=1` the same loops run in Python (slowly) and
give the same numbers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _potential_forces(x, k_a, l_a, k_r, l_r, force):
    """force[i] = -grad_i V (eq 2), each pair once: the force on i from j is minus the one on j from i."""
    n = x.shape[0]
    for i in range(n):
        force[i, 0] = 0.0
        force[i, 1] = 0.0
    for i in range(n - 1):
        xi = x[i, 0]
        yi = x[i, 1]
        fxi = 0.0
        fyi = 0.0
        for j in range(i + 1, n):
            dx = xi - x[j, 0]
            dy = yi - x[j, 1]
            d = math.sqrt(dx * dx + dy * dy)
            if d == 0.0:  # coincident particles: no direction, no force (as potentials.gradient)
                continue
            slope = k_a * math.exp(-d / l_a) + k_r * math.exp(-d / l_r)  # dV/dd, > 0 attracts
            g = slope / d
            fxi -= g * dx
            fyi -= g * dy
            force[j, 0] += g * dx
            force[j, 1] += g * dy
        force[i, 0] += fxi
        force[i, 1] += fyi


@njit(cache=True, nogil=True)
def _record(x, v, xs, vs, frame):
    """xs[frame] = x, vs[frame] = v, as loops: numba compiles the slice assignment ten times slower."""
    for i in range(x.shape[0]):
        for k in range(2):
            xs[frame, i, k] = x[i, k]
            vs[frame, i, k] = v[i, k]


@njit(cache=True, nogil=True)
def _integrate(x, v, steps, h, alpha, beta, mass, k_a, l_a, k_r, l_r, record_every, xs, vs):
    """Semi-implicit Euler for eq 1, in place on x, v; frames into xs, vs. Returns -1, or the failing step."""
    n = x.shape[0]
    force = np.empty((n, 2))
    _record(x, v, xs, vs, 0)
    frame = 1
    for step in range(1, steps + 1):
        _potential_forces(x, k_a, l_a, k_r, l_r, force)
        finite = True
        for i in range(n):
            vx = v[i, 0]
            vy = v[i, 1]
            speed = math.sqrt(vx * vx + vy * vy)
            fx = 0.0
            fy = 0.0
            if speed > 0.0:
                fx = vx / speed
                fy = vy / speed
            # m dv/dt = alpha f - beta v - grad V, then dx/dt with the new velocity
            vx = vx + h * (alpha * fx - beta * vx + force[i, 0]) / mass
            vy = vy + h * (alpha * fy - beta * vy + force[i, 1]) / mass
            v[i, 0] = vx
            v[i, 1] = vy
            x[i, 0] = x[i, 0] + h * vx
            x[i, 1] = x[i, 1] + h * vy
            if not (math.isfinite(x[i, 0]) and math.isfinite(x[i, 1])
                    and math.isfinite(vx) and math.isfinite(vy)):
                finite = False
        if not finite:
            return step
        if step % record_every == 0:
            _record(x, v, xs, vs, frame)
            frame += 1
    return -1
