"""Flat R^n as a manifold of the protocol, so the same M-VARP code runs in the plane."""

from __future__ import annotations

import numpy as np

from ..checks import finite_vector
from .base import Manifold, ambient_norm, finite_points


class Euclidean(Manifold):
    """Flat R^n: exp_x(v) = x + v, log_x(y) = y - x, d = |y - x|, P = identity, project = identity.

    >>> R2 = Euclidean(2)
    >>> R2.log([1.0, 1.0], [4.0, 5.0]).tolist(), float(R2.dist([1.0, 1.0], [4.0, 5.0]))
    ([3.0, 4.0], 5.0)
    """

    def __init__(self, n: int = 2):
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"Euclidean dimension n must be a whole number >= 1, got {n!r}")
        self.dim = int(n)
        self.ambient_dim = int(n)

    def __repr__(self) -> str:
        return f"Euclidean({self.dim})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Euclidean) and other.dim == self.dim

    def __hash__(self) -> int:
        return hash(("Euclidean", self.dim))

    def check_point(self, name: str, x) -> np.ndarray:
        return finite_vector(name, x, dim=self.ambient_dim)

    def _ok(self, verb, **arrays):
        return [finite_points(self, verb, name, a) for name, a in arrays.items()]

    def exp(self, x, v):
        """x + v, checked finite."""
        return self.exp_kernel(*self._ok("exp", x=x, v=v))

    def log(self, x, y):
        """y - x, checked finite."""
        return self.log_kernel(*self._ok("log", x=x, y=y))

    def dist(self, x, y):
        """|y - x|, checked finite."""
        return self.dist_kernel(*self._ok("dist", x=x, y=y))

    def transport(self, x, y, v):
        """v itself (the plane is flat), checked finite."""
        return self.transport_kernel(*self._ok("transport", x=x, y=y, v=v))

    def exp_kernel(self, x, v):
        """exp_x(v) = x + v, unchecked: x, v (..., n) broadcast."""
        return x + v

    def log_kernel(self, x, y):
        """log_x(y) = y - x, unchecked: x, y (..., n) broadcast."""
        return y - x

    def dist_kernel(self, x, y):
        """d(x, y) = |y - x|, unchecked: x, y (..., n) broadcast; shape (...)."""
        return ambient_norm(y - x)[..., 0]

    def transport_kernel(self, x, y, v):
        """P^{x->y}(v) = v, unchecked: a copy of v broadcast against x and y, shape (..., n)."""
        x, y, v = np.broadcast_arrays(x, y, v)
        return v.copy()

    def project(self, x, w):
        x, w = np.broadcast_arrays(*self._ok("project", x=x, w=w))
        return w.copy()

    def quarter_turn(self, x, w):
        """In R^2: (-w_2, w_1), w turned counter-clockwise by 90 degrees."""
        if self.dim != 2:
            return super().quarter_turn(x, w)
        w = np.asarray(w, dtype=float)
        return np.stack([-w[..., 1], w[..., 0]], axis=-1)
