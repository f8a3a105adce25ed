"""Measures of a run that every part uses: plain arrays in, a number or an index out.

A claim such as "reaches the target, then keeps revolving round it" becomes `arrival_index` and
`turns_about`; the Kelly robot's metrics (`varp.kelly.metrics`), the sphere's (`varp.mvarp.metrics`),
the fleets' and the explorers' are built on these.

    distance_to, first_index, arrival_index, turns_about      where a path is, and when it arrives
    unwrapped, value_range, wrap_drops, wrap_rises            a heading in [0, 2 pi) and its jumps
    lateral_deviation, segment_crossings, segment_distance,   a path against a line or a segment
    crossing_points
    path_length, total_turning, turning_per_length,           how long and how winding a path is
    reversal_share, coefficient_of_variation                  how regular a signal is
    wanted(names, known)                                      a metric function's `names=` checked

>>> t = np.linspace(0.0, 1.0, 101)
>>> round(turns_about(np.cos(2 * np.pi * 3 * t), np.sin(2 * np.pi * 3 * t), (0.0, 0.0)), 3)
3.0
"""

from __future__ import annotations

import math

import numpy as np

NAN = float("nan")


def distance_to(x, y, point) -> np.ndarray:
    """Euclidean distance from each (x, y) to `point`."""
    return np.hypot(np.asarray(x) - point[0], np.asarray(y) - point[1])


def first_index(mask) -> int | None:
    """Index of the first True in `mask`, or None when there is none."""
    mask = np.asarray(mask, dtype=bool)
    return int(np.argmax(mask)) if mask.any() else None


def arrival_index(d, radius: float) -> int | None:
    """First step at which the distance `d` to the target is within `radius` (None: never)."""
    return first_index(np.asarray(d) <= radius)


def turns_about(x, y, point) -> float:
    """Signed number of revolutions the path (x, y) makes round `point` (+ counter-clockwise)."""
    phi = np.unwrap(np.arctan2(np.asarray(y) - point[1], np.asarray(x) - point[0]))
    return float((phi[-1] - phi[0]) / (2.0 * math.pi)) if phi.size else 0.0


def unwrapped(theta) -> np.ndarray:
    """A heading wrapped to [0, 2 pi) made continuous again (steps are far below pi)."""
    return np.unwrap(np.asarray(theta, dtype=float))


def value_range(a) -> float:
    """max - min of an array (0 for an empty one)."""
    a = np.asarray(a, dtype=float)
    return float(a.max() - a.min()) if a.size else 0.0


def wrap_drops(theta_wrapped) -> int:
    """How many times a heading plotted in [0, 2 pi) jumps from near 2 pi down to near 0."""
    d = np.diff(np.asarray(theta_wrapped, dtype=float))
    return int(np.count_nonzero(d < -math.pi))


def wrap_rises(theta_wrapped) -> int:
    """How many times it jumps from near 0 up to near 2 pi (a clockwise turn through 0)."""
    d = np.diff(np.asarray(theta_wrapped, dtype=float))
    return int(np.count_nonzero(d > math.pi))


def lateral_deviation(x, y, a, b) -> np.ndarray:
    """Signed distance of each (x, y) from the line through a and b (+ on the left of a -> b)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    ab = b - a
    n = np.hypot(*ab)
    return (ab[0] * (np.asarray(y) - a[1]) - ab[1] * (np.asarray(x) - a[0])) / n


def path_length(x, y) -> float:
    """Length of the polyline (x, y)."""
    return float(np.sum(np.hypot(np.diff(x), np.diff(y))))


def total_turning(theta_unwrapped) -> float:
    """Total absolute turning of a heading, in rad (sum of |d theta|)."""
    return float(np.sum(np.abs(np.diff(theta_unwrapped))))


def reversal_share(a) -> float:
    """Share of the steps at which a signal turns from rising to falling or back (0 for a monotone one).

    Increments of exactly 0 are skipped, so a signal held flat between a rise and a fall counts one
    reversal. A smooth oscillation of period P steps gives about 2/P; step-scale chatter gives ~1.

    >>> reversal_share([0, 1, 0, 1, 0]), reversal_share([0, 1, 2, 3])
    (1.0, 0.0)
    """
    d = np.diff(np.asarray(a, dtype=float))
    if d.size < 2:
        return 0.0
    s = np.sign(d[d != 0.0])
    return float(np.count_nonzero(s[1:] != s[:-1]) / (d.size - 1))


def crossing_points(points, side) -> np.ndarray:
    """Where a sampled path crosses a line (or a great circle, a plane through the origin), given
    each sample's signed side of it: shape (crossings, k).

    Two consecutive samples off it on opposite sides cross at the linear interpolation between them.
    Samples exactly on it are skipped, so a path through one crosses once, at that sample; a path
    that only touches it, or ends on it, does not cross. `varp.mvarp.metrics.barrier_crossings`
    uses it on S^2 too.

    >>> crossing_points([[0.0, -1.0], [0.0, 3.0], [1.0, 0.0], [2.0, -1.0]], [-1.0, 3.0, 0.0, -1.0]).tolist()
    [[0.0, 0.0], [1.0, 0.0]]
    """
    points = np.asarray(points, dtype=float)
    side = np.asarray(side, dtype=float)
    off = np.flatnonzero(side != 0.0)
    flip = side[off[:-1]] * side[off[1:]] < 0.0
    i, j = off[:-1][flip], off[1:][flip]
    adjacent = (j == i + 1)[:, None]
    f = (side[i] / (side[i] - side[j]))[:, None]
    return np.where(adjacent, points[i] + f * (points[j] - points[i]), points[i + 1])


def segment_crossings(x, y, a, b) -> int:
    """How many steps of the path (x, y) cross the segment from a to b (a wall or a barrier's line).

    >>> segment_crossings([0.0, 0.0, 0.0], [-1.0, 1.0, -1.0], (-1.0, 0.0), (1.0, 0.0))
    2
    >>> segment_crossings([5.0, 5.0], [-1.0, 1.0], (-1.0, 0.0), (1.0, 0.0))
    0
    """
    P = crossing_points(np.column_stack([x, y]), lateral_deviation(x, y, a, b))
    ab = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    along = ((P[:, 0] - a[0]) * ab[0] + (P[:, 1] - a[1]) * ab[1]) / float(ab @ ab)
    return int(np.count_nonzero((along >= 0.0) & (along <= 1.0)))


def segment_distance(x, y, a, b) -> np.ndarray:
    """Distance of each (x, y) from the segment from a to b (a wall through its end obstacles).

    >>> segment_distance([0.0, 3.0, -2.0], [2.0, 0.0, 0.0], (-1.0, 0.0), (1.0, 0.0)).tolist()
    [2.0, 2.0, 1.0]
    """
    a = np.asarray(a, dtype=float)
    ab = np.asarray(b, dtype=float) - a
    px, py = np.asarray(x, dtype=float) - a[0], np.asarray(y, dtype=float) - a[1]
    s = np.clip((px * ab[0] + py * ab[1]) / float(ab @ ab), 0.0, 1.0)
    return np.hypot(px - s * ab[0], py - s * ab[1])


def turning_per_length(theta_unwrapped, x, y) -> float:
    """Total turning of the heading per unit path length (rad/m): 0 for a straight path, 1/R on a
    circle of radius R; undefined (NaN) for a path of no length."""
    length = path_length(x, y)
    return total_turning(theta_unwrapped) / length if length > 0 else NAN


def coefficient_of_variation(a) -> float:
    """std / mean of a positive quantity (an orbit radius): 0 for a perfect circle."""
    a = np.asarray(a, dtype=float)
    m = a.mean()
    return float(a.std() / m) if m > 0 else math.inf


def outside_share(F, low: float, high: float) -> float:
    """The share of steps (of robot-steps, for a fleet's (steps, robots, 2)) in which a fan's thrust
    (the last axis) lies outside [low, high]: how often fans limited to it could not give it.

    >>> outside_share([[0.1, 0.2], [-0.2, 0.2], [1.0, 5.0], [0.3, 0.1]], 0.0, 4.5)
    0.5
    """
    F = np.asarray(F, dtype=float)
    return float(((F < low) | (F > high)).any(axis=-1).mean())


def wanted(names, known: tuple):
    """`names` checked against the `known` metrics, as a set (None: all of them), and a test
    want(*some) -> whether any of `some` is asked for."""
    if names is None:
        return None, lambda *some: True
    names = set(names)
    unknown = sorted(names.difference(known))
    if unknown:
        raise ValueError(f"names: unknown metrics {unknown}; known: {', '.join(known)}")
    return names, lambda *some: not names.isdisjoint(some)
