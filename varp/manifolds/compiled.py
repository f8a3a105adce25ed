"""Eq 53's operators on S^2 as scalar functions compiled by numba, for the batch loops of `varp.mvarp.compiled`.

The validated, vectorised `Sphere` of `varp.manifolds.sphere` checks its inputs and broadcasts over
arrays, which numba cannot compile; these are its twins, in the same accurate forms, one point at a
time (a point is its three coordinates). `tests/test_compiled.py` pins each to `Sphere(2)`.

    s2_dist(x, y)          d(x, y) = 2 atan2(|y - x|, |y + x|)
    s2_exp(x, v)           exp_x(v) = x cos|v| + (v/|v|) sin|v|
    s2_log(x, y)           log_x(y) = d(x, y) w/|w|,  w = (I - x x^T)(y - x)   (0 when w = 0)
    s2_transport(x, y, v)  P^{x->y}(v) = v - (x + y)(y.v)/(1 + x.y)

As everywhere in `varp`, fastmath is off, so `NUMBA_DISABLE_JIT=1` runs the same code in Python and
gives the same numbers.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def s2_dist(x0, x1, x2, y0, y1, y2):
    """d(x, y) = 2 atan2(|y - x|, |y + x|) (eq 53's arccos(x.y), accurate near 0 and pi)."""
    a0, a1, a2 = y0 - x0, y1 - x1, y2 - x2
    b0, b1, b2 = y0 + x0, y1 + x1, y2 + x2
    return 2.0 * math.atan2(math.sqrt(a0 * a0 + a1 * a1 + a2 * a2), math.sqrt(b0 * b0 + b1 * b1 + b2 * b2))


@njit(cache=True, nogil=True)
def s2_exp(x0, x1, x2, v0, v1, v2):
    """exp_x(v) = x cos|v| + (v/|v|) sin|v|, and x for v = 0 (eq 53)."""
    t = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    c = math.cos(t)
    sinc = math.sin(t) / t if t > 0.0 else 1.0
    return x0 * c + v0 * sinc, x1 * c + v1 * sinc, x2 * c + v2 * sinc


@njit(cache=True, nogil=True)
def s2_log(x0, x1, x2, y0, y1, y2):
    """log_x(y) = d(x, y) w/|w| with w = (I - x x^T)(y - x) (eq 53 without cancellation); 0 if w = 0."""
    a0, a1, a2 = y0 - x0, y1 - x1, y2 - x2                                 # y - x
    s = math.sqrt((y0 + x0) ** 2 + (y1 + x1) ** 2 + (y2 + x2) ** 2)        # |y + x|
    p = x0 * a0 + x1 * a1 + x2 * a2
    w0, w1, w2 = a0 - p * x0, a1 - p * x1, a2 - p * x2
    nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    if nw == 0.0:
        return 0.0, 0.0, 0.0
    g = 2.0 * math.atan2(math.sqrt(a0 * a0 + a1 * a1 + a2 * a2), s) / nw
    return g * w0, g * w1, g * w2


@njit(cache=True, nogil=True)
def s2_transport(x0, x1, x2, y0, y1, y2, v0, v1, v2):
    """P^{x->y}(v) = v - (x + y) (y.v) / (1 + x.y) (eq 53)."""
    f = (y0 * v0 + y1 * v1 + y2 * v2) / (1.0 + (x0 * y0 + x1 * y1 + x2 * y2))
    return v0 - (x0 + y0) * f, v1 - (x1 + y1) * f, v2 - (x2 + y2) * f
