"""The protocol every manifold of M-VARP answers (paper, section 4.1), geomstats-style.

    exp(x, v)           the point reached from x along the geodesic with initial velocity v
    log(x, y)           the tangent vector at x pointing to y, of length d(x, y)         (eq 33)
    dist(x, y)          the Riemannian distance d(x, y)
    transport(x, y, v)  parallel transport P^{x->y}(v) of v in T_xM to T_yM along the geodesic
    project(x, w)       orthogonal projection of an ambient vector w onto T_xM

plus `inner`, `norm` (the metric), `check_point`, `check_tangent` (input checks) and, on surfaces,
`quarter_turn`. Points and vectors are arrays in the ambient space R^k; every verb broadcasts over
leading axes (shapes `(..., k)`, as in geomstats), so `log(x, Q)` with Q of shape (N, k) gives the N
logarithms at once. `varp.mvarp` is written against these verbs alone.

Each of the four geodesic verbs has two doors:

    exp, log, dist, transport          the public face: checks its input (points on the manifold,
                                       vectors tangent, no antipodal pair), naming the bad one, then
                                       calls the kernel
    exp_kernel, log_kernel, ...        the kernel: the formula alone, unchecked, on whole batches

A caller that has checked a batch once (or builds it from checked values by the kernels themselves)
may call the kernels; everything else calls the faces. A manifold that has no separate kernel for a
verb inherits one that is its face.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from ..checks import NonFiniteValue, finite_array, finite_vector


def ambient_dot(a, b):
    """Inner products along the last axis, keeping it (shape (..., 1)) for broadcasting.

    >>> ambient_dot(np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([1.0, 1.0])).tolist()
    [[3.0], [7.0]]
    """
    return (a * b).sum(axis=-1, keepdims=True)


def finite_points(space, verb: str, name: str, a) -> np.ndarray:
    """`a` as a float array of ambient vectors (last axis = ambient dimension), all finite; else a
    ValueError naming the manifold, the verb and the argument.

    >>> from varp.manifolds import Euclidean
    >>> finite_points(Euclidean(2), "exp", "v", [1.0, 2.0, 3.0])
    Traceback (most recent call last):
    ...
    ValueError: Euclidean(2).exp: v must have 2 coordinates on its last axis, got shape (3,)
    """
    try:
        a = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{space!r}.{verb}: {name} must be an array of numbers, got {a!r}") from None
    if a.ndim == 0 or a.shape[-1] != space.ambient_dim:
        raise ValueError(f"{space!r}.{verb}: {name} must have {space.ambient_dim} coordinates on its "
                         f"last axis, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise NonFiniteValue(f"{space!r}.{verb}: {name} must be finite, got {a.tolist()!r}"
                             if a.size <= 12 else f"{space!r}.{verb}: {name} holds non-finite values")
    return a


def ambient_norm(a):
    """Euclidean lengths along the last axis, keeping it (shape (..., 1)).

    >>> ambient_norm(np.array([3.0, 4.0])).tolist()
    [5.0]
    """
    return np.sqrt((a * a).sum(axis=-1, keepdims=True))


class Manifold(ABC):
    """A Riemannian manifold embedded in R^ambient_dim with the induced (Euclidean) metric.

    Subclasses implement exp, log, dist, transport, project and check_point; `inner`, `norm` and
    `check_tangent` come from the embedding.
    """

    dim: int           # intrinsic dimension
    ambient_dim: int   # k, the length of a point's coordinate vector

    @abstractmethod
    def exp(self, x, v):
        """exp_x(v): follow the geodesic from x with initial velocity v for unit time."""

    @abstractmethod
    def log(self, x, y):
        """log_x(y): the tangent vector at x with exp_x(log_x(y)) = y and |log_x(y)|_x = d(x, y) (eq 33)."""

    @abstractmethod
    def dist(self, x, y):
        """Riemannian distance d(x, y) (eq 33)."""

    @abstractmethod
    def transport(self, x, y, v):
        """Parallel transport P^{x->y}(v) of v in T_xM to T_yM along the geodesic from x to y."""

    @abstractmethod
    def project(self, x, w):
        """Orthogonal projection of the ambient vector w onto T_xM."""

    @abstractmethod
    def check_point(self, name: str, x) -> np.ndarray:
        """`x` as a float array if it is a point of the manifold, else ValueError naming `name`."""

    def exp_kernel(self, x, v):
        """exp_x(v) unchecked, for batches: x (..., k) points, v (..., k) tangent at x, broadcast."""
        return self.exp(x, v)

    def log_kernel(self, x, y):
        """log_x(y) unchecked, for batches: x, y (..., k) points with a unique geodesic between them."""
        return self.log(x, y)

    def dist_kernel(self, x, y):
        """d(x, y) unchecked, for batches: x, y (..., k) points; the result has shape (...)."""
        return self.dist(x, y)

    def transport_kernel(self, x, y, v):
        """P^{x->y}(v) unchecked, for batches: x, y (..., k) points, v (..., k) tangent at x."""
        return self.transport(x, y, v)

    def inner(self, x, u, v):
        """<u, v>_x, the metric on T_xM (induced from R^k, so x does not enter)."""
        return (np.asarray(u, dtype=float) * np.asarray(v, dtype=float)).sum(axis=-1)

    def norm(self, x, v):
        """|v|_x = sqrt(<v, v>_x)."""
        return np.sqrt(self.inner(x, v, v))

    def quarter_turn(self, x, w):
        """w turned by +90 degrees inside T_xM; only 2-dimensional manifolds have one."""
        raise ValueError(f"a quarter turn in the tangent plane needs a 2-dimensional manifold, got {self!r}")

    def check_tangent(self, name: str, x, v, tol: float = 1e-9) -> np.ndarray:
        """`v` as a float array if it lies in T_xM (to `tol`, relative to max(1, |v|))."""
        v = finite_vector(name, v, dim=self.ambient_dim)
        off = float(np.linalg.norm(v - self.project(x, v)))
        if off > tol * max(1.0, float(np.linalg.norm(v))):
            raise ValueError(f"{name} = {v.tolist()!r} is not tangent to {self!r} at {np.asarray(x).tolist()!r} "
                             f"(its normal component is {off:.3g}, more than {tol:g})")
        return v


def quarter_turn(manifold: Manifold, x, w) -> np.ndarray:
    """w turned by +90 degrees inside T_xM, for 2-dimensional manifolds (`Manifold.quarter_turn`).

    On S^2 this is x cross w (counter-clockwise seen from outside the sphere); in R^2 it is
    (-w_2, w_1). Other manifolds have no single quarter turn and raise.
    """
    return manifold.quarter_turn(x, np.asarray(w, dtype=float))


def aimed_velocity(manifold: Manifold, x, target, speed, angle_deg) -> np.ndarray:
    """The tangent vector at x of length `speed` aimed `angle_deg` degrees off the geodesic to `target`.

    The angle turns counter-clockwise (on S^2, seen from outside) from the direction log_x(target).
    Vectorised: points of shape (N, k) and N speeds and angles give N velocities, one per start
    (a batch of runs aims its initial velocities with this same function).

    >>> from varp.manifolds import Sphere
    >>> v = aimed_velocity(Sphere(2), [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5, 90.0)
    >>> np.allclose(v, [0.0, 0.0, 0.5])
    True
    """
    x = np.asarray(x, dtype=float)
    if x.ndim == 1:
        x = manifold.check_point("x", x)
        target = manifold.check_point("target", target)
    speed = finite_array("speed", speed)
    angle = np.radians(finite_array("angle_deg", angle_deg))
    toward = manifold.log(x, target)
    n = np.asarray(manifold.norm(x, toward))
    if np.any(n == 0.0):
        i = int(np.flatnonzero(np.ravel(n) == 0.0)[0])
        xi = x if x.ndim == 1 else x[i]
        raise ValueError(f"target coincides with x = {xi.tolist()!r} (start {i}): no direction to aim at")
    e = toward / n[..., None]
    return (speed[..., None] * (np.cos(angle)[..., None] * e
                                + np.sin(angle)[..., None] * manifold.quarter_turn(x, e)))
