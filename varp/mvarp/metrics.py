"""Numbers that summarise an M-VARP trajectory, for turning the claims of Figs 15-20 into tests.

Every function takes a `varp.mvarp.simulate` result (columns ``step t x1..xk v1..vk``) and, where
it measures distances, a manifold; `manifold=None` means the unit sphere of the run's ambient
dimension (S^2 for k = 3). Distances are geodesic (radians on the unit sphere).

    distance_to         d(x^k, q) for every row
    first_arrival       first step with d(x^k, q) <= radius
    capture_step        first step from which d(x^k, q) <= radius until the end ("bound to q")
    closest_approach    min_k d(x^k, q) and the step where it happens
    fraction_near       share of rows with d(x^k, q) <= radius
    winding             signed number of turns round q (2-dimensional manifolds)
    orbit_radius        median d(x^k, q) over rows from a given step on
    path_length         sum of d(x^k, x^{k+1})
    total_turning       sum of the angles between P^{x^k -> x^{k+1}}(v^k) and v^{k+1} (rad)
    signed_turning      those angles per step, signed (+ = left), on 2-dimensional manifolds
    visits              how many separate times the path enters a ball round q
    geodesic_offset     S^2: signed distance of x^k from the great circle through a, b
    barrier_crossings   S^2: how often the path crosses the great-circle arc from a to b
    coverage            S^2: share of equal-area cells of the sphere that the path visits

and `metrics(run, setup, settings)`, every metric of `data/sphere_claims.csv` from one run, as a flat
dict {name: number} (NaN where a metric does not apply, e.g. an orbit radius for a run that is never
captured), with the settings of the rows `sphere` of `data/metric_settings.csv`; with `names=[...]`
only the named ones, the same numbers bit for bit.

>>> import pandas as pd
>>> run = pd.DataFrame({"step": [0, 1], "t": [0.0, 0.01], "x1": [1.0, 0.0], "x2": [0.0, 1.0],
...                     "x3": [0.0, 0.0], "v1": [0.0, 0.0], "v2": [1.0, 0.0], "v3": [0.0, 0.0]})
>>> distance_to(run, [1.0, 0.0, 0.0]).round(4).tolist()
[0.0, 1.5708]
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..trajectory import crossing_points, wanted
from ..manifolds import Manifold, Sphere, latlon_to_point, quarter_turn


class _Arrays:
    """A run's columns as arrays, read once from its DataFrame: what `metrics` hands the measures
    below, which otherwise read the same columns from the table again for every measure."""

    __slots__ = ("X", "V", "steps")

    def __init__(self, run: pd.DataFrame):
        self.X = positions(run)
        self.V = velocities(run)
        self.steps = run["step"].to_numpy()

    def __len__(self) -> int:
        return len(self.steps)


def _steps(run) -> np.ndarray:
    return run.steps if isinstance(run, _Arrays) else run["step"].to_numpy()


def _k(run: pd.DataFrame) -> int:
    if isinstance(run, _Arrays):
        return run.X.shape[1]
    if not isinstance(run, pd.DataFrame):
        raise ValueError(f"run must be a pandas DataFrame from varp.mvarp.simulate, got {type(run).__name__}")
    k = 0
    while f"x{k + 1}" in run.columns:
        k += 1
    if k == 0 or any(f"v{i}" not in run.columns for i in range(1, k + 1)):
        raise ValueError(f"run must have columns x1..xk and v1..vk, got {list(run.columns)!r}")
    return k


def positions(run: pd.DataFrame) -> np.ndarray:
    """The states x^k as an array of shape (rows, k).

    >>> positions(pd.DataFrame({"x1": [0.6, 0.8], "x2": [0.8, 0.6], "v1": 0.0, "v2": 0.0})).tolist()
    [[0.6, 0.8], [0.8, 0.6]]
    """
    if isinstance(run, _Arrays):
        return run.X
    k = _k(run)
    return run[[f"x{i}" for i in range(1, k + 1)]].to_numpy(dtype=float)


def velocities(run: pd.DataFrame) -> np.ndarray:
    """The velocities v^k as an array of shape (rows, k).

    >>> velocities(pd.DataFrame({"x1": [0.6, 0.8], "x2": [0.8, 0.6], "v1": [0.8, 0.6], "v2": [-0.6, -0.8]})).tolist()
    [[0.8, -0.6], [0.6, -0.8]]
    """
    if isinstance(run, _Arrays):
        return run.V
    k = _k(run)
    return run[[f"v{i}" for i in range(1, k + 1)]].to_numpy(dtype=float)


def _manifold(run: pd.DataFrame, manifold) -> Manifold:
    if manifold is None:
        k = _k(run)
        if k < 2:
            raise ValueError("a 1-column run has no default sphere; pass manifold=")
        return Sphere(k - 1)
    if not isinstance(manifold, Manifold):
        raise ValueError(f"manifold must be a varp.manifolds.Manifold, got {manifold!r}")
    return manifold


def _point(manifold: Manifold, point, name: str = "point") -> np.ndarray:
    return manifold.check_point(name, point)


def _rows_from(run: pd.DataFrame, start) -> np.ndarray:
    """Boolean mask of the rows with step >= start (start None or 0: every row)."""
    steps = _steps(run)
    if start is None:
        return np.ones(len(steps), dtype=bool)
    return steps >= start


def distance_to(run: pd.DataFrame, point, manifold: Manifold | None = None) -> np.ndarray:
    """Geodesic distance d(x^k, point) for every row of the run.

    >>> distance_to(pd.DataFrame({"x1": [0.0, 1.0], "x2": [1.0, 0.0], "v1": 0.0, "v2": 0.0}), [1.0, 0.0]).round(4).tolist()
    [1.5708, 0.0]
    """
    M = _manifold(run, manifold)
    return M.dist(positions(run), _point(M, point))


def first_arrival(run: pd.DataFrame, point, radius: float, manifold: Manifold | None = None) -> int | None:
    """The first step at which d(x^k, point) <= radius, or None if it never comes that close.

    >>> run = pd.DataFrame({"step": range(5), "x1": [0.0, 0.6, 0.8, 1.0, 0.8], "x2": [1.0, 0.8, 0.6, 0.0, -0.6],
    ...                     "v1": 0.0, "v2": 0.0})     # on the unit circle S^1, the default for two columns
    >>> first_arrival(run, [1.0, 0.0], 0.7), first_arrival(run, [-1.0, 0.0], 0.1)
    (2, None)
    """
    d = distance_to(run, point, manifold)
    hit = np.flatnonzero(d <= radius)
    return int(_steps(run)[hit[0]]) if hit.size else None


def capture_step(run: pd.DataFrame, point, radius: float, manifold: Manifold | None = None) -> int | None:
    """The first step from which the path stays within `radius` of `point` to the end, or None.

    None when the last row is farther than `radius`: the run ends unbound to the point.

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> capture_step(run, [1.0, 0.0], 0.7), capture_step(run, [1.0, 0.0], 0.1)
    (2, None)
    """
    d = distance_to(run, point, manifold)
    outside = np.flatnonzero(d > radius)
    if outside.size == 0:
        return int(_steps(run)[0])
    if outside[-1] == len(d) - 1:
        return None
    return int(_steps(run)[outside[-1] + 1])


def closest_approach(run: pd.DataFrame, point, manifold: Manifold | None = None,
                     start: int | None = None) -> tuple[float, int]:
    """(min d(x^k, point), the step where it occurs), over the rows with step >= start.

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> closest_approach(run, [1.0, 0.0]), round(closest_approach(run, [1.0, 0.0], start=4)[0], 4)
    ((0.0, 3), 0.6435)
    """
    d = distance_to(run, point, manifold)
    mask = _rows_from(run, start)
    if not mask.any():
        raise ValueError(f"start = {start!r} is past the last step {int(_steps(run)[-1])}")
    i = np.flatnonzero(mask)[np.argmin(d[mask])]
    return float(d[i]), int(_steps(run)[i])


def fraction_near(run: pd.DataFrame, point, radius: float, manifold: Manifold | None = None,
                  start: int | None = None) -> float:
    """The share of rows (with step >= start) for which d(x^k, point) <= radius.

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> fraction_near(run, [1.0, 0.0], 0.7), fraction_near(run, [1.0, 0.0], 0.7, start=3)
    (0.6, 1.0)
    """
    d = distance_to(run, point, manifold)
    mask = _rows_from(run, start)
    return float(np.mean(d[mask] <= radius)) if mask.any() else float("nan")


def orbit_radius(run: pd.DataFrame, point, start: int | None = None,
                 manifold: Manifold | None = None) -> float:
    """Median distance to `point` over the rows with step >= start: the size of the loops round it.

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> round(orbit_radius(run, [1.0, 0.0], start=2), 4)     # of the distances 0.6435, 0, 0.6435
    0.6435
    """
    d = distance_to(run, point, manifold)
    mask = _rows_from(run, start)
    return float(np.median(d[mask])) if mask.any() else float("nan")


def _frame(M: Manifold, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """An orthonormal, positively oriented basis (e1, e2) of T_qM for a 2-dimensional manifold."""
    if M.dim != 2:
        raise ValueError(f"winding round a point needs a 2-dimensional manifold, got {M!r}")
    candidates = M.project(q, np.eye(M.ambient_dim))
    e1 = candidates[int(np.argmax(np.linalg.norm(candidates, axis=1)))]
    e1 = e1 / np.linalg.norm(e1)
    return e1, quarter_turn(M, q, e1)


def winding(run: pd.DataFrame, point, start: int | None = None, manifold: Manifold | None = None) -> float:
    """Signed number of turns the path makes round `point` from step `start` on (+ = counter-clockwise).

    The angle of the direction from `point` to x^k, measured in T_{point}M (seen from outside on
    S^2), unwrapped step by step; rows exactly at `point` or its antipode are skipped. A pass
    closer to `point` than one step length can add or lose a turn.

    >>> from varp.manifolds import Euclidean
    >>> th = np.linspace(0, 4 * np.pi, 200)
    >>> circle = pd.DataFrame({"step": np.arange(200), "t": th, "x1": np.cos(th), "x2": np.sin(th),
    ...                        "v1": 0.0, "v2": 0.0})
    >>> round(winding(circle, [0.0, 0.0], manifold=Euclidean(2)), 6)
    2.0
    """
    M = _manifold(run, manifold)
    q = _point(M, point)
    e1, e2 = _frame(M, q)
    X = positions(run)[_rows_from(run, start)]
    w = M.project(q, X - q)   # same direction as log_q(x), defined up to the antipode
    a, b = w @ e1, w @ e2
    keep = np.hypot(a, b) > 0.0
    if keep.sum() < 2:
        return 0.0
    ang = np.unwrap(np.arctan2(b[keep], a[keep]))
    return float((ang[-1] - ang[0]) / (2.0 * math.pi))


def path_length(run: pd.DataFrame, manifold: Manifold | None = None) -> float:
    """Length of the polygonal path: sum of d(x^k, x^{k+1}).

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> round(path_length(run), 4)      # pi/2 to (1, 0), then 0.6435 back
    2.2143
    """
    M = _manifold(run, manifold)
    X = positions(run)
    return float(np.sum(M.dist(X[:-1], X[1:]))) if len(X) > 1 else 0.0


def total_turning(run: pd.DataFrame, manifold: Manifold | None = None, start: int | None = None) -> float:
    """Sum over steps of the angle between P^{x^k -> x^{k+1}}(v^k) and v^{k+1}, in rad.

    The discrete integral of |geodesic curvature| ds: 0 for a geodesic, large for an agent that keeps
    changing direction (the "rapid oscillation" of Fig 20c). Steps with a zero velocity are skipped.

    >>> from varp.manifolds import Euclidean
    >>> run = pd.DataFrame({"step": range(4), "x1": [0, 1, 2, 3], "x2": 0, "v1": 1, "v2": [0, 1, 0, 0]})
    >>> round(total_turning(run, Euclidean(2)), 6), round(math.pi / 2, 6)      # 45 degrees twice
    (1.570796, 1.570796)
    """
    M = _manifold(run, manifold)
    mask = _rows_from(run, start)
    X = positions(run)[mask]
    V = velocities(run)[mask]
    if len(X) < 2:
        return 0.0
    Pv = M.transport(X[:-1], X[1:], V[:-1])
    a = M.norm(X[1:], Pv)
    b = M.norm(X[1:], V[1:])
    ok = (a > 0.0) & (b > 0.0)
    cos = M.inner(X[1:], Pv, V[1:])[ok] / (a[ok] * b[ok])
    return float(np.sum(np.arccos(np.clip(cos, -1.0, 1.0))))


def signed_turning(run: pd.DataFrame, manifold: Manifold | None = None) -> np.ndarray:
    """Per-step signed turning angle from P^{x^k -> x^{k+1}}(v^k) to v^{k+1} (rad; + = left turn).

    For 2-dimensional manifolds (left is the quarter turn of `varp.manifolds.quarter_turn`).
    Its absolute values sum to `total_turning`; `np.abs(np.diff(...)).sum()` measures how
    irregularly the path bends (0 for a geodesic or a circle, large for a zig-zag).

    >>> from varp.manifolds import Euclidean
    >>> run = pd.DataFrame({"x1": [0, 1, 2, 3], "x2": 0, "v1": 1, "v2": [0, 1, 0, 0]})
    >>> np.degrees(signed_turning(run, Euclidean(2))).round(6).tolist()
    [45.0, -45.0, 0.0]
    """
    M = _manifold(run, manifold)
    if M.dim != 2:
        raise ValueError(f"signed turning needs a 2-dimensional manifold, got {M!r}")
    X = positions(run)
    V = velocities(run)
    if len(X) < 2:
        return np.zeros(0)
    Pv = M.transport(X[:-1], X[1:], V[:-1])
    W = V[1:]
    left = M.inner(X[1:], quarter_turn(M, X[1:], Pv), W)
    return np.arctan2(left, M.inner(X[1:], Pv, W))


def visits(run: pd.DataFrame, point, radius: float, manifold: Manifold | None = None) -> int:
    """How many separate times the path enters the ball of `radius` round `point` (a start inside counts).

    >>> run = pd.DataFrame({"step": range(5), "x1": [0, 0.6, 0.8, 1, 0.8], "x2": [1, 0.8, 0.6, 0, -0.6], "v1": 0, "v2": 0})
    >>> visits(run, [1.0, 0.0], 0.7), visits(run, [0.0, 1.0], 0.7), visits(run, [-1.0, 0.0], 0.1)
    (1, 1, 0)
    """
    inside = distance_to(run, point, manifold) <= radius
    if inside.size == 0:
        return 0
    return int(inside[0]) + int(np.count_nonzero(inside[1:] & ~inside[:-1]))


def _s2(run: pd.DataFrame, what: str) -> np.ndarray:
    if _k(run) != 3:
        raise ValueError(f"{what} is defined for runs on S^2 (columns x1 x2 x3), got {_k(run)} coordinates")
    return positions(run)


def geodesic_offset(run: pd.DataFrame, a, b) -> np.ndarray:
    """S^2: signed distance (rad) of each x^k from the great circle through a and b (+ = left of a->b).

    >>> from varp.manifolds import latlon_to_point
    >>> x = latlon_to_point(10, 20)          # 10 degrees north of the equator
    >>> run = pd.DataFrame({"step": [0], "t": [0.0], "x1": [x[0]], "x2": [x[1]], "x3": [x[2]],
    ...                     "v1": [0.0], "v2": [0.0], "v3": [0.0]})
    >>> off = geodesic_offset(run, latlon_to_point(0, 0), latlon_to_point(0, 45))
    >>> round(float(np.degrees(off[0])), 6)
    10.0
    """
    X = _s2(run, "geodesic_offset")
    S2 = Sphere(2)
    n = np.cross(S2.check_point("a", a), S2.check_point("b", b))
    nn = float(np.linalg.norm(n))
    if nn < 1e-12:
        raise ValueError("a and b must be distinct and not antipodal: they fix no great circle")
    return np.arcsin(np.clip(X @ (n / nn), -1.0, 1.0))


def barrier_crossings(run: pd.DataFrame, a, b) -> int:
    """S^2: the number of steps x^k -> x^{k+1} that cross the shorter great-circle arc from a to b.

    A step crosses when it changes side of the great circle through a, b at a point lying between a
    and b on the arc. A path that goes round a barrier of obstacles strung from a to b gives 0.

    >>> X = latlon_to_point([-10.0, 10.0, 10.0], [20.0, 20.0, 60.0])    # north across the equator at 20 E
    >>> run = pd.DataFrame(np.hstack([X, 0 * X]), columns=["x1", "x2", "x3", "v1", "v2", "v3"])
    >>> [barrier_crossings(run, latlon_to_point(0, lon), latlon_to_point(0, lon + 45)) for lon in (0, 30)]
    [1, 0]
    """
    X = _s2(run, "barrier_crossings")
    S2 = Sphere(2)
    a = S2.check_point("a", a)
    b = S2.check_point("b", b)
    n = np.cross(a, b)
    if np.linalg.norm(n) < 1e-12:
        raise ValueError("a and b must be distinct and not antipodal: they fix no arc")
    p = crossing_points(X, X @ n)     # where it crosses the great circle, back on the sphere
    if len(p) == 0:
        return 0
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    arc = float(S2.dist(a, b))
    on_arc = np.abs(S2.dist(p, a) + S2.dist(p, b) - arc) < 1e-9 + 1e-6 * arc
    return int(np.count_nonzero(on_arc))


def coverage(run: pd.DataFrame, n_bands: int = 18, n_sectors: int = 36) -> float:
    """S^2: share of the n_bands x n_sectors equal-area cells that the path visits.

    Cells are bands of equal height in x3 (hence equal area, by Archimedes) cut into equal sectors
    of longitude; the defaults give 648 cells of about 7 x 7 degrees at the equator.

    >>> X = latlon_to_point([-10.0, 10.0, 10.0], [20.0, 20.0, 60.0])
    >>> run = pd.DataFrame(np.hstack([X, 0 * X]), columns=["x1", "x2", "x3", "v1", "v2", "v3"])
    >>> round(coverage(run) * 648, 6), coverage(run, n_bands=2, n_sectors=2)
    (3.0, 0.5)
    """
    X = _s2(run, "coverage")
    X = X / np.linalg.norm(X, axis=1, keepdims=True)
    band = np.clip(((X[:, 2] + 1.0) / 2.0 * n_bands).astype(int), 0, n_bands - 1)
    lon = np.arctan2(X[:, 1], X[:, 0])
    sector = np.clip(((lon + math.pi) / (2.0 * math.pi) * n_sectors).astype(int), 0, n_sectors - 1)
    return len(set(zip(band.tolist(), sector.tolist()))) / (n_bands * n_sectors)


NAN = float("nan")


def _flag(value) -> float:
    return 1.0 if value else 0.0


#: The metrics of `metrics`, by name (what `names` may ask for).
METRICS = (
    "min_target_distance", "arrival_step", "captured", "orbit_radius", "fraction_near",
    "median_distance_second_half", "coverage", "visits", "visit_rate", "max_offset_before_arrival_deg",
    "max_path_offset", "turns_after_arrival", "turn_rate_after_arrival", "winding_second_half",
    "turning_rate", "turning_roughness", "turning_per_length_common", "turning_per_length_approach",
    "closest_obstacle",
    "closest_obstacle_over_lr", "offset_until_near_obstacle_deg", "max_offset_before_arrival_over_lr",
    "barrier_crossings")


def metrics(run, setup, settings: dict, names=None) -> dict:
    """Every metric the sphere claims use, computed from one run (an `mvarp.simulate` DataFrame).

    With `names`, only those (and what they are computed from) are computed and returned: the same
    numbers, bit for bit, as the full dict's (the support study asks for the ones its claims read).
    """
    names, want = wanted(names, METRICS)
    last = int(run["step"].iloc[-1])
    run = _Arrays(run)   # the columns read once; every measure below computes as from the table
    q = np.asarray(setup.target.position)
    x0 = np.asarray(setup.x0)
    h = setup.h
    half = last // 2
    d = distance_to(run, q)

    out = {"min_target_distance": float(d.min())}
    arr = first_arrival(run, q, settings["arrival_radius"])
    cap = capture_step(run, q, settings["capture_radius"])
    out["arrival_step"] = float(arr) if arr is not None else NAN
    out["captured"] = _flag(cap is not None)
    if want("orbit_radius"):
        out["orbit_radius"] = orbit_radius(run, q, start=cap) if cap is not None else NAN
    if want("fraction_near"):
        out["fraction_near"] = fraction_near(run, q, settings["capture_radius"])
    out["median_distance_second_half"] = float(np.median(d[half:]))
    if want("coverage"):
        out["coverage"] = coverage(run)
    if want("visits", "visit_rate"):
        out["visits"] = float(visits(run, q, settings["visit_radius"]))
        out["visit_rate"] = out["visits"] / (max(last, 1) / 1000.0)   # entries per 1000 steps

    offset = np.degrees(np.abs(geodesic_offset(run, x0, q)))
    upto = arr + 1 if arr is not None else len(run)
    out["max_offset_before_arrival_deg"] = float(offset[:upto].max())
    out["max_path_offset"] = float(offset.max())
    if arr is not None:
        if want("turns_after_arrival", "turn_rate_after_arrival"):
            w = abs(winding(run, q, start=arr))
            out["turns_after_arrival"] = w
            out["turn_rate_after_arrival"] = w / max((last - arr) * h, h)
    else:
        out["turns_after_arrival"] = NAN
        out["turn_rate_after_arrival"] = NAN
    if want("winding_second_half"):
        out["winding_second_half"] = abs(winding(run, q, start=half))
    if want("turning_rate", "turning_roughness", "turning_per_length_common", "turning_per_length_approach"):
        turning = signed_turning(run)
        t_total = len(run) * h
        out["turning_rate"] = float(np.abs(turning).sum()) / t_total
        out["turning_roughness"] = float(np.abs(np.diff(turning)).sum()) / t_total
        # Turning per unit length over the first n steps: those every run of the table has (the first
        # common_steps), and the approach alone (up to the first arrival, every step without one).
        step_lengths = Sphere(2).dist(positions(run)[:-1], positions(run)[1:])

        def per_length(n):
            length = float(np.sum(step_lengths[:n]))
            return float(np.abs(turning[:n]).sum()) / length if length > 0 else NAN

        out["turning_per_length_common"] = per_length(min(int(settings["common_steps"]), len(run) - 1))
        out["turning_per_length_approach"] = per_length(len(run) - 1 if arr is None else min(arr, len(run) - 1))

    if setup.obstacles:
        lr = min(o.lr for o in setup.obstacles)
        closest = [closest_approach(run, o.position)[0] for o in setup.obstacles]
        out["closest_obstacle"] = float(min(closest))
        out["closest_obstacle_over_lr"] = float(min(c / o.lr for c, o in zip(closest, setup.obstacles)))
        first = np.asarray(setup.obstacles[0].position)
        near = distance_to(run, first) <= settings["obstacle_near_factor"] * lr
        k = int(np.argmax(near)) if near.any() else len(run) - 1
        out["offset_until_near_obstacle_deg"] = float(offset[:k + 1].max())
        out["max_offset_before_arrival_over_lr"] = math.radians(out["max_offset_before_arrival_deg"]) / lr
        if len(setup.obstacles) >= 3 and want("barrier_crossings"):
            # A barrier: the shorter great-circle arc through its southern- and northernmost obstacles.
            lats, lons = setup.row["obstacle_lat"], setup.row["obstacle_lon"]
            south = latlon_to_point(min(lats), lons[int(np.argmin(lats))])
            north = latlon_to_point(max(lats), lons[int(np.argmax(lats))])
            out["barrier_crossings"] = float(barrier_crossings(run, south, north))
        else:
            out["barrier_crossings"] = NAN
    else:
        for k in ("closest_obstacle", "closest_obstacle_over_lr", "offset_until_near_obstacle_deg",
                  "max_offset_before_arrival_over_lr", "barrier_crossings"):
            out[k] = NAN
    return out if names is None else {k: out[k] for k in METRICS if k in names}


__all__ = ["positions", "velocities", "distance_to", "first_arrival", "capture_step", "closest_approach",
           "fraction_near", "orbit_radius", "winding", "path_length", "total_turning", "signed_turning",
           "visits", "geodesic_offset",
           "barrier_crossings", "coverage", "metrics"]
