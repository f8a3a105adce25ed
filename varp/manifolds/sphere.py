"""The unit sphere S^n with the operators of eq 53, and latitude-longitude coordinates on S^2.

Eq 53's formulas are rewritten where they lose accuracy:

    d(x, y)    = 2 atan2(|x - y|, |x + y|)        instead of arccos(x.y), which loses ~1e-8 near d = 0
    log_x(y)   = d(x, y) w / |w|,  w = (y - x) - (x.(y - x)) x     (= (I - x x^T) y, without cancellation)
    P^{x->y}(v) = v - (x + y) (y.v) / (1 + x.y)                   (eq 53 as printed)

>>> S2 = Sphere(2)
>>> x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
>>> round(float(S2.dist(x, y)), 12) == round(np.pi / 2, 12)
True
>>> np.allclose(S2.exp(x, S2.log(x, y)), y)
True
"""

from __future__ import annotations

import math

import numpy as np

from ..checks import finite_vector, positive
from .base import Manifold, ambient_dot, ambient_norm, finite_points


#: Up to this many coordinates (a point and a few sources), the point checks run in plain floats.
_FEW = 32


def _on_sphere(points: list, tol: float) -> bool:
    """Whether every point (a list of coordinate lists) passes `Sphere`'s check | |x| - 1 | <= tol.
    Plain floats: a step loop checks a point and its sources several times per step, and numpy's
    overhead on 3 numbers is most of the check's cost (a point that fails is looked at again by
    the array code, which names it)."""
    return all(abs(math.sqrt(sum(c * c for c in p)) - 1.0) <= tol for p in points)


def _is_tangent(x: list, v: list, tol: float) -> bool:
    """Whether v passes `Sphere`'s tangent check at x, |x.v| <= tol max(1, |v|), in plain floats."""
    return abs(sum(a * b for a, b in zip(x, v))) <= tol * max(1.0, math.sqrt(sum(b * b for b in v)))


class Sphere(Manifold):
    """The unit sphere S^n = {x in R^(n+1) : |x| = 1}; `Sphere(2)` is the paper's S^2 (eq 53).

    Parameters
    ----------
    n : int
        Intrinsic dimension (n >= 1); points have n + 1 coordinates.
    point_tol : float
        A point is on the sphere when | |x| - 1 | <= point_tol.
    antipodal_tol : float
        log and transport refuse a pair x, y with |x + y| < antipodal_tol: at the antipode the
        geodesic, hence log and P, is not unique, and near it their direction is ill-conditioned
        (relative error ~ 1e-16 / |x + y|).

    >>> S2 = Sphere(2)
    >>> x = np.array([0.0, 0.0, 1.0])
    >>> S2.transport(x, x, np.array([1.0, 0.0, 0.0])).tolist()
    [1.0, 0.0, 0.0]
    """

    def __init__(self, n: int = 2, point_tol: float = 1e-9, antipodal_tol: float = 1e-6):
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"Sphere dimension n must be a whole number >= 1, got {n!r}")
        self.dim = int(n)
        self.ambient_dim = int(n) + 1
        self.point_tol = positive("point_tol", point_tol)
        self.antipodal_tol = positive("antipodal_tol", antipodal_tol)

    def __repr__(self) -> str:
        return f"Sphere({self.dim})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Sphere) and other.dim == self.dim

    def __hash__(self) -> int:
        return hash(("Sphere", self.dim))

    def check_point(self, name: str, x) -> np.ndarray:
        x = finite_vector(name, x, dim=self.ambient_dim)
        r = float(np.linalg.norm(x))
        if abs(r - 1.0) > self.point_tol:
            raise ValueError(f"{name} = {x.tolist()!r} is not on {self!r}: its norm is {r!r}, "
                             f"not 1 to within {self.point_tol:g}")
        return x

    def _on(self, verb: str, name: str, x) -> np.ndarray:
        """`x` (one point or an array of points) as floats, if every point is on the sphere."""
        x = finite_points(self, verb, name, x)
        if x.size <= _FEW and _on_sphere(x.reshape(-1, x.shape[-1]).tolist(), self.point_tol):
            return x    # a few points (the step loops' case), checked in floats
        r = ambient_norm(x)
        off = np.abs(r - 1.0)
        if (off > self.point_tol).any():
            i = np.unravel_index(int(np.argmax(off)), off.shape)[:-1]
            raise ValueError(f"{self!r}.{verb}: {name} = {x[i].tolist()!r} is not on the sphere: its "
                             f"norm is {float(r[i][0])!r}, not 1 to within {self.point_tol:g}")
        return x

    def _tangent_at(self, verb: str, name: str, x, v) -> np.ndarray:
        """`v` as floats, if it is tangent at x (|x.v| within point_tol of 0, relative to |v| > 1)."""
        v = finite_points(self, verb, name, v)
        if x.shape == v.shape == (self.ambient_dim,) and _is_tangent(x.tolist(), v.tolist(), self.point_tol):
            return v    # one vector at one point, checked in floats
        normal = np.abs(ambient_dot(x, v))
        scale = np.maximum(1.0, ambient_norm(v))
        if (normal > self.point_tol * scale).any():
            ratio = normal / scale
            i = np.unravel_index(int(np.argmax(ratio)), ratio.shape)[:-1]
            vi = np.broadcast_to(v, ratio.shape[:-1] + v.shape[-1:])[i]
            raise ValueError(f"{self!r}.{verb}: {name} = {vi.tolist()!r} is not tangent at x: its "
                             f"component along x is {float(normal[i][0]):.3g}, more than "
                             f"{self.point_tol:g}")
        return v

    def _refuse_antipodal(self, verb: str, x, y, s):
        if (s < self.antipodal_tol).any():
            i = np.unravel_index(int(np.argmin(s)), s.shape)[:-1]
            shape = np.broadcast_shapes(np.shape(x), np.shape(y))
            xi = np.broadcast_to(x, shape)[i]
            yi = np.broadcast_to(y, shape)[i]
            raise ValueError(f"{self!r}.{verb} is undefined for antipodal points: x = {xi.tolist()!r} and "
                             f"y = {yi.tolist()!r} have |x + y| = {float(s[i][0]):.3g} < {self.antipodal_tol:g}, "
                             "so the geodesic joining them is not unique")

    def exp(self, x, v):
        """exp_x(v) = x cos|v| + (v / |v|) sin|v|, and x for v = 0 (eq 53); x on the sphere, v tangent."""
        x = self._on("exp", "x", x)
        return self.exp_kernel(x, self._tangent_at("exp", "v", x, v))

    def dist(self, x, y):
        """d(x, y) = 2 atan2(|x - y|, |x + y|): eq 53's arccos(x.y), accurate also near 0 and pi."""
        return self.dist_kernel(self._on("dist", "x", x), self._on("dist", "y", y))

    def log(self, x, y):
        """log_x(y) = d(x, y) / sin d(x, y) (I - x x^T) y (eq 53); x, y on the sphere, not antipodal."""
        x = self._on("log", "x", x)
        y = self._on("log", "y", y)
        s = ambient_norm(y + x)
        self._refuse_antipodal("log", x, y, s)
        return self._log(x, y, s)

    def transport(self, x, y, v):
        """P^{x->y}(v) = [I - (y + x) y^T / (1 + x^T y)] v (eq 53); x, y must not be antipodal."""
        x = self._on("transport", "x", x)
        y = self._on("transport", "y", y)
        v = self._tangent_at("transport", "v", x, v)
        self._refuse_antipodal("transport", x, y, ambient_norm(y + x))
        return self.transport_kernel(x, y, v)

    # The kernels: eq 53's formulas alone, unchecked, shapes (..., n + 1) broadcast.

    def exp_kernel(self, x, v):
        """exp_x(v) = x cos|v| + (v / |v|) sin|v| (eq 53), unchecked.

        Parameters
        ----------
        x : array (..., n + 1)
            Points of the sphere.
        v : array (..., n + 1)
            Tangent vectors at x.

        >>> Sphere(2).exp_kernel(np.array([[1.0, 0.0, 0.0]] * 2), np.array([[0.0, 0.0, 0.0], [0.0, np.pi / 2, 0.0]])).round(12).tolist()
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        """
        t = ambient_norm(v)
        safe = np.where(t > 0.0, t, 1.0)
        sinc = np.where(t > 0.0, np.sin(safe) / safe, 1.0)
        return x * np.cos(t) + v * sinc

    def dist_kernel(self, x, y):
        """d(x, y) = 2 atan2(|x - y|, |x + y|) (eq 53), unchecked: x, y (..., n + 1); shape (...).

        >>> round(float(Sphere(2).dist_kernel(np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))), 12)
        1.570796326795
        """
        return 2.0 * np.arctan2(ambient_norm(y - x), ambient_norm(y + x))[..., 0]

    def log_kernel(self, x, y):
        """log_x(y) = d w/|w| with w = (I - x x^T)(y - x) (eq 53 without cancellation), 0 where w = 0;
        unchecked: x, y (..., n + 1), no pair antipodal.

        >>> Sphere(2).log_kernel(np.array([1.0, 0.0, 0.0]), np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])).round(6).tolist()
        [[0.0, 1.570796, 0.0], [0.0, 0.0, 0.0]]
        """
        return self._log(x, y, ambient_norm(y + x))

    @staticmethod
    def _log(x, y, s):
        """`log_kernel` given s = |y + x| (which the face has computed for its antipodal check)."""
        diff = y - x
        w = diff - ambient_dot(x, diff) * x   # (I - x x^T) y = (I - x x^T)(y - x) for |x| = 1, no cancellation
        nw = ambient_norm(w)
        d = 2.0 * np.arctan2(ambient_norm(diff), s)
        return np.where(nw > 0.0, d / np.where(nw > 0.0, nw, 1.0), 0.0) * w

    def transport_kernel(self, x, y, v):
        """P^{x->y}(v) = v - (x + y)(y.v)/(1 + x.y) (eq 53), unchecked: x, y (..., n + 1) not
        antipodal, v (..., n + 1) tangent at x.

        >>> Sphere(2).transport_kernel(np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0])).tolist()
        [-1.0, 0.0, 0.0]
        """
        return v - (x + y) * (ambient_dot(y, v) / (1.0 + ambient_dot(x, y)))

    def project(self, x, w):
        """(I - x x^T) w, the tangent part of w at x."""
        x = self._on("project", "x", x)
        w = finite_points(self, "project", "w", w)
        return w - ambient_dot(x, w) * x

    def quarter_turn(self, x, w):
        """On S^2: x cross w, w turned counter-clockwise (seen from outside) by 90 degrees."""
        if self.dim != 2:
            return super().quarter_turn(x, w)
        return np.cross(np.asarray(x, dtype=float), np.asarray(w, dtype=float))


def latlon_to_point(lat_deg, lon_deg) -> np.ndarray:
    """The point of S^2 at latitude/longitude (degrees): (cos lat cos lon, cos lat sin lon, sin lat).

    Vectorised: arrays of latitudes and longitudes give an array of shape (..., 3).

    >>> latlon_to_point(0.0, 0.0).tolist()
    [1.0, 0.0, 0.0]
    """
    lat = np.radians(np.asarray(lat_deg, dtype=float))
    lon = np.radians(np.asarray(lon_deg, dtype=float))
    return np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)


def point_to_latlon(x) -> tuple[np.ndarray, np.ndarray]:
    """Latitude and longitude (degrees, longitude in (-180, 180]) of points x of S^2 (shape (..., 3))."""
    x = np.asarray(x, dtype=float)
    lat = np.degrees(np.arctan2(x[..., 2], np.hypot(x[..., 0], x[..., 1])))
    lon = np.degrees(np.arctan2(x[..., 1], x[..., 0]))
    return lat, lon
