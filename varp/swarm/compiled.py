"""The swarm's pair loop compiled by numba: eqs 1-2 as plain loops, each pair visited once.

`varp.swarm.model.simulate` calls these; there is no other implementation of the forces, so this is
the model's own code, compiled. With `NUMBA_DISABLE_JIT=1` the same loops run in Python (slowly) and
give the same numbers.

Two pair loops: `potential_forces` sums every pair (N (N - 1) / 2 per step), `cutoff_forces` only the
pairs closer than a cut-off r_c, found through a cell list (a hashed grid of buckets of side r_c, so a
particle's partners lie in its own bucket and the eight round it). Beyond r_c = k max(l_a, l_r) every
term of eq 2's slope is below e^-k of its value at contact; `tests/test_swarm.py` holds the cut-off sum
to the all-pairs sum, and `benchmarks/swarm_cutoff.py` times the two.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..potentials import slope


_exponential_slope = njit(cache=True, nogil=True)(slope)     # eq 2's dV/dd, varp.potentials.slope


@njit(cache=True, nogil=True)
def _slope(d, k_a, l_a, k_r, l_r, p):
    """dV/dd of eq 2 at d, > 0 where it attracts (`varp.potentials.slope`); with another exponent p
    (section 2.1's other forms, `varp.potentials.decay_slope`) each exponential takes p (d/l)^(p-1)
    and (d/l)^p."""
    if p == 1.0:
        return _exponential_slope(d, k_a, l_a, k_r, l_r)
    ra = d / l_a
    rr = d / l_r
    return k_a * p * ra ** (p - 1.0) * math.exp(-ra ** p) + k_r * p * rr ** (p - 1.0) * math.exp(-rr ** p)


@njit(cache=True, nogil=True)
def potential_forces(x, k_a, l_a, k_r, l_r, force, p=1.0):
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
            slope = _slope(d, k_a, l_a, k_r, l_r, p)  # dV/dd, > 0 attracts
            g = slope / d
            fxi -= g * dx
            fyi -= g * dy
            force[j, 0] += g * dx
            force[j, 1] += g * dy
        force[i, 0] += fxi
        force[i, 1] += fyi


@njit(cache=True, nogil=True)
def _pair(x, i, j, k_a, l_a, k_r, l_r, cutoff, force, p=1.0):
    """Add the pair force of i and j (eq 2) to both when they are closer than `cutoff` (and apart)."""
    dx = x[i, 0] - x[j, 0]
    dy = x[i, 1] - x[j, 1]
    d = math.sqrt(dx * dx + dy * dy)
    if d == 0.0 or d >= cutoff:
        return
    g = _slope(d, k_a, l_a, k_r, l_r, p) / d
    force[i, 0] -= g * dx
    force[i, 1] -= g * dy
    force[j, 0] += g * dx
    force[j, 1] += g * dy


@njit(cache=True, nogil=True)
def _bucket(value, cutoff, buckets):
    """The bucket, 0 .. buckets - 1, of a coordinate: its cell of side `cutoff`, wrapped (in floats,
    so that a far straggler cannot overflow an integer; wrapped cells only share a bucket, and the
    distance test sorts them out)."""
    cell = math.floor(value / cutoff)
    return int(cell - buckets * math.floor(cell / buckets))


@njit(cache=True, nogil=True)
def cutoff_forces(x, k_a, l_a, k_r, l_r, cutoff, force, head, following, p=1.0):
    """force[i] = -grad_i V (eq 2) summed over the pairs closer than `cutoff`, each pair once.

    A cell list: particle i goes into bucket (b_x, b_y) of a `head.shape[0]`-square hashed grid of
    cells of side `cutoff` (`head` holds each bucket's first particle, `following` the next one in
    the same bucket, -1 ending a chain). Pairs are taken within a bucket and with four of its eight
    neighbours (east, north-east, north, north-west), so each pair of neighbouring cells is visited
    once; with at least 3 buckets a side no two of those offsets wrap onto one bucket.
    """
    n = x.shape[0]
    buckets = head.shape[0]
    for i in range(n):
        force[i, 0] = 0.0
        force[i, 1] = 0.0
    for bx in range(buckets):
        for by in range(buckets):
            head[bx, by] = -1
    for i in range(n - 1, -1, -1):   # so that each chain runs in increasing particle order
        bx = _bucket(x[i, 0], cutoff, buckets)
        by = _bucket(x[i, 1], cutoff, buckets)
        following[i] = head[bx, by]
        head[bx, by] = i
    for bx in range(buckets):
        for by in range(buckets):
            i = head[bx, by]
            while i >= 0:
                j = following[i]
                while j >= 0:   # the rest of i's own bucket
                    _pair(x, i, j, k_a, l_a, k_r, l_r, cutoff, force, p)
                    j = following[j]
                for ox, oy in ((1, 0), (1, 1), (0, 1), (-1, 1)):
                    j = head[(bx + ox) % buckets, (by + oy) % buckets]
                    while j >= 0:
                        _pair(x, i, j, k_a, l_a, k_r, l_r, cutoff, force, p)
                        j = following[j]
                i = following[i]


@njit(cache=True, nogil=True)
def _record(x, v, xs, vs, frame):
    """xs[frame] = x, vs[frame] = v, as loops: numba compiles the slice assignment ten times slower."""
    for i in range(x.shape[0]):
        for k in range(2):
            xs[frame, i, k] = x[i, k]
            vs[frame, i, k] = v[i, k]


@njit(cache=True, nogil=True)
def integrate(x, v, steps, h, alpha, beta, mass, k_a, l_a, k_r, l_r, record_every, xs, vs, cutoff=0.0, p=1.0):
    """Semi-implicit Euler for eq 1, in place on x, v; frames into xs, vs. Returns -1, or the failing step.

    `cutoff` 0 sums every pair (`potential_forces`); a length > 0 only the pairs closer than it
    (`cutoff_forces`, on a grid of about N buckets, at least 3 a side).
    """
    n = x.shape[0]
    force = np.empty((n, 2))
    buckets = max(3, math.ceil(math.sqrt(n)))
    head = np.empty((buckets, buckets), dtype=np.int64)
    following = np.empty(n, dtype=np.int64)
    _record(x, v, xs, vs, 0)
    frame = 1
    for step in range(1, steps + 1):
        if cutoff > 0.0:
            cutoff_forces(x, k_a, l_a, k_r, l_r, cutoff, force, head, following, p)
        else:
            potential_forces(x, k_a, l_a, k_r, l_r, force, p)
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
