"""Riemannian manifolds for M-VARP (paper, section 4.1): one class per space, one protocol for all.

    base.py       the protocol (`Manifold`: exp, log, dist, transport, project, inner, norm, checks),
                  and what is written against it alone (`aimed_velocity`, `quarter_turn`)
    sphere.py     `Sphere(n)`, S^n with eq 53 in accurate forms; latitude-longitude on S^2
    euclidean.py  `Euclidean(n)`, flat R^n, so the same M-VARP code runs in the plane
    so3.py        `SO3()`, the rotations (points flattened to 9-vectors, metric 1/2 tr(U^T V)), the
                  attitude manifold of section 4, so that M-VARP runs on a Lie group unchanged
    compiled.py   eq 53 on S^2 as scalar numba functions, the batch loops' twins of `Sphere(2)`

>>> S2 = Sphere(2)
>>> round(float(S2.dist(latlon_to_point(0, 0), latlon_to_point(0, 90))), 6)
1.570796
"""

from .base import Manifold, aimed_velocity, quarter_turn
from .euclidean import Euclidean
from .so3 import SO3
from .sphere import Sphere, latlon_to_point, point_to_latlon

__all__ = ["Manifold", "Sphere", "Euclidean", "SO3", "aimed_velocity", "quarter_turn", "latlon_to_point",
           "point_to_latlon"]
