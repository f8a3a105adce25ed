"""Attitudes as points of SO(3), and a potential on the camera's axis pulled back from S^2.

A rigid body's attitude is a rotation R (`varp.manifolds.SO3`, flattened to 9 numbers). Its camera
looks along the body axis e_z, so the boresight is b(R) = R e_z, a point of S^2. A keep-out cone of
half-angle theta_min round the Sun direction s is guarded by a repulsive source at s on S^2,

    V_cone(R) = C_r exp(-d_S2(b(R), s) / l_r),

pulled back to SO(3) through b. Its Riemannian gradient (for the metric <U, V> = 1/2 tr(U^T V)) is

    grad V_cone(R) = project_R(2 g e_z^T),    g = grad_S2 V(b) = -dV/dd log_b(s) / d,

since dV(R)[R w^] = g . (R w^ e_z) = 1/2 tr((2 g e_z^T)^T R w^): the Euclidean gradient of V in
R^{3x3} is g e_z^T (only b's column moves V), twice that for the half-trace metric, projected onto
T_R SO(3). g's normal part (along b) drops out in the projection: R^T b e_z^T = e_z e_z^T is
symmetric. `tests/test_attitude.py` checks it against finite differences.

>>> import numpy as np
>>> R = rotation([0.0, 0.0, 0.0])
>>> cone = BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.5, cone_deg=20.0)
>>> round(float(cone.potential(None, R)), 6) == round(float(np.exp(-np.pi / 2 / 0.5)), 6)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import finite_vector, nonnegative, positive
from ..manifolds import SO3, Sphere
from ..manifolds.so3 import expm_so3
from ..potentials import profile, profile_slope

_S2 = Sphere(2)
E_Z = (0.0, 0.0, 1.0)


def rotation(rotvec) -> np.ndarray:
    """The rotation of a rotation vector (axis times angle, rad), flattened to 9 numbers (Rodrigues).

    >>> np.round(rotation([0.0, 0.0, math.pi / 2]), 6).tolist()     # a quarter turn about z
    [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    """
    w = finite_vector("rotvec", rotvec, dim=3)
    return expm_so3(w).ravel()


def boresight(points, axis=E_Z) -> np.ndarray:
    """b = R axis for flattened rotations of shape (..., 9): the direction the body axis points at.

    >>> np.round(boresight(rotation([math.pi / 2, 0.0, 0.0])), 6).tolist()
    [0.0, -1.0, 0.0]
    """
    R = np.asarray(points, dtype=float)
    return R.reshape(R.shape[:-1] + (3, 3)) @ np.asarray(axis, dtype=float)


def unit(name: str, v) -> np.ndarray:
    """v / |v|, refusing a zero vector (a direction is needed).

    >>> unit("sun", [3.0, 0.0, 4.0]).tolist()
    [0.6, 0.0, 0.8]
    >>> unit("sun", [0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: sun = [0.0, 0.0, 0.0] has no direction (its length is 0)
    """
    v = finite_vector(name, v, dim=3)
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        raise ValueError(f"{name} = {v.tolist()!r} has no direction (its length is {n:.3g})")
    return v / n


@dataclass(frozen=True)
class BoresightCone:
    """The Sun's repulsive source on S^2, felt by the boresight b = R e_z (module docstring).

    sun      : the Sun direction s (normalised here)
    Cr, lr   : the repulsion's magnitude and range (rad), as a `Source` on S^2 has them
    cone_deg : the keep-out half-angle theta_min the claims judge (it does not enter V)

    >>> [float(v) for v in BoresightCone(sun=(0.0, 2.0, 0.0), Cr=1.0, lr=0.5, cone_deg=20.0).sun]
    [0.0, 1.0, 0.0]
    >>> BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.5, cone_deg=90.0)
    Traceback (most recent call last):
    ...
    ValueError: cone_deg must be below 90 degrees (a cone, not a half-sphere), got 90.0
    """

    sun: tuple
    Cr: float
    lr: float
    cone_deg: float

    def __post_init__(self):
        object.__setattr__(self, "sun", tuple(unit("sun", self.sun)))
        nonnegative("Cr", self.Cr)
        positive("lr", self.lr)
        c = positive("cone_deg", self.cone_deg)
        if c >= 90.0:
            raise ValueError(f"cone_deg must be below 90 degrees (a cone, not a half-sphere), got {c!r}")

    def check(self, manifold, name: str) -> None:
        """Refuse any manifold but SO3(), naming the term `name`.

        >>> BoresightCone((1.0, 0.0, 0.0), 1.0, 0.5, 20.0).check(SO3(), "cone")
        >>> BoresightCone((1.0, 0.0, 0.0), 1.0, 0.5, 20.0).check(_S2, "cone")
        Traceback (most recent call last):
        ...
        ValueError: cone: a boresight cone acts on attitudes, SO3(), not on Sphere(2)
        """
        if not isinstance(manifold, SO3):
            raise ValueError(f"{name}: a boresight cone acts on attitudes, SO3(), not on {manifold!r}")

    def sun_angle(self, points) -> np.ndarray:
        """The angle between the boresight and the Sun, d_S2(b(R), s), in rad.

        >>> cone = BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.5, cone_deg=20.0)
        >>> round(float(cone.sun_angle(rotation([0.0, 0.0, 0.0]))), 6)      # e_z is 90 degrees off
        1.570796
        """
        return _S2.dist(boresight(points), np.asarray(self.sun))

    def potential(self, manifold, points) -> np.ndarray:
        """V_cone(R) = C_r exp(-d_S2(b(R), s)/l_r).

        >>> cone = BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.5, cone_deg=20.0)
        >>> round(float(cone.potential(None, rotation([0.0, 0.0, 0.0]))), 6)      # exp(-pi)
        0.043214
        """
        return profile(self.sun_angle(points), 0.0, 1.0, self.Cr, self.lr)

    def force(self, manifold, x) -> np.ndarray:
        """-grad V_cone at R (flattened): project_R(2 f e_z^T), f = dV/dd log_b(s)/d = -grad_S2 V.

        >>> cone = BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.5, cone_deg=20.0)
        >>> np.round(cone.force(None, rotation([0.0, 0.0, 0.0])), 6).tolist()   # b to -x: away from s
        [0.0, 0.0, -0.086428, 0.0, 0.0, 0.0, 0.086428, 0.0, 0.0]
        """
        b = boresight(x)
        d = float(_S2.dist(b, np.asarray(self.sun)))
        if d == 0.0 or d > math.pi - 1e-6 or self.Cr == 0.0:
            return np.zeros(9)      # at s (no direction) or at its antipode (V is flat there to e^{-pi/l_r})
        f = float(profile_slope(d, 0.0, 1.0, self.Cr, self.lr)) * _S2.log(b, np.asarray(self.sun)) / d
        return SO3().project(x, 2.0 * np.outer(f, E_Z).ravel())
