"""Property-based tests (hypothesis) over random points, vectors and sources: the manifold identities,
the thrust law's identities, and eq 53's operators against an independent formulation (rotations).

`pytest tests/test_properties.py --hypothesis-show-statistics` reports how many cases ran.
"""

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from varp.kelly import model as kelly
from varp.manifolds import Sphere
from varp.potentials import Source, gradient

S2 = Sphere(2)
CASES = settings(max_examples=300, deadline=None, derandomize=True)

coord = st.floats(-1.0, 1.0, allow_nan=False)
vec3 = st.tuples(coord, coord, coord).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)
points = vec3.map(lambda v: v / np.linalg.norm(v))


def tangent(x, w, scale=1.0):
    t = w - (w @ x) * x
    return scale * t


def not_antipodal(x, y, margin=1e-3):
    return np.linalg.norm(x + y) > margin


# ---- manifold identities ---------------------------------------------------------------------
@CASES
@given(points, vec3, st.floats(0.0, 3.0))
def test_log_inverts_exp(x, w, length):
    v = tangent(x, w)
    n = np.linalg.norm(v)
    assume(n > 1e-6)
    v = v / n * length  # |v| < pi: exp is invertible there
    y = S2.exp(x, v)
    assert abs(np.linalg.norm(y) - 1.0) < 1e-12
    np.testing.assert_allclose(S2.log(x, y), v, atol=1e-9)


@CASES
@given(points, points)
def test_dist_is_symmetric_and_the_norm_of_log(x, y):
    assume(not_antipodal(x, y))
    d = float(S2.dist(x, y))
    assert math.isclose(d, float(S2.dist(y, x)), rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(d, float(np.linalg.norm(S2.log(x, y))), rel_tol=1e-10, abs_tol=1e-12)
    np.testing.assert_allclose(S2.exp(x, S2.log(x, y)), y, atol=1e-10)


@CASES
@given(points, points, vec3, vec3)
def test_transport_is_an_isometry_onto_the_tangent_space(x, y, a, b):
    assume(not_antipodal(x, y, 1e-2))
    u, v = tangent(x, a), tangent(x, b)
    Pu, Pv = S2.transport(x, y, u), S2.transport(x, y, v)
    assert abs(Pu @ y) < 1e-11 and abs(Pv @ y) < 1e-11
    assert math.isclose(Pu @ Pv, u @ v, rel_tol=1e-9, abs_tol=1e-11)
    np.testing.assert_allclose(S2.transport(x, y, S2.log(x, y)), -S2.log(y, x), atol=1e-10)


# ---- eq 53 against rotations -----------------------------------------------------------------
def rotation(axis, angle):
    """Rodrigues' rotation matrix about a unit axis."""
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@CASES
@given(points, points, vec3)
def test_eq53_agrees_with_the_rotation_carrying_x_to_y(x, y, w):
    """Along the geodesic from x to y, points and tangent vectors are carried by the rotation about
    x cross y by the angle d(x, y): exp, log, dist and parallel transport must all agree with it."""
    c = np.cross(x, y)
    s = np.linalg.norm(c)
    assume(s > 1e-3 and not_antipodal(x, y, 1e-2))
    axis = c / s
    d = math.atan2(s, float(x @ y))  # the angle between x and y, computed independently of varp
    R = rotation(axis, d)
    np.testing.assert_allclose(R @ x, y, atol=1e-12)
    assert math.isclose(float(S2.dist(x, y)), d, rel_tol=1e-10)
    np.testing.assert_allclose(S2.log(x, y), d * np.cross(axis, x), atol=1e-10)
    np.testing.assert_allclose(S2.exp(x, d * np.cross(axis, x)), y, atol=1e-10)
    v = tangent(x, w)
    np.testing.assert_allclose(S2.transport(x, y, v), R @ v, atol=1e-10)


# ---- the thrust law's identities ---------------------------------------------------------------
pos = st.floats(-20.0, 20.0, allow_nan=False)
source = st.builds(lambda x, y, ca, la, cr, lr: Source((x, y), Ca=ca, la=la, Cr=cr, lr=lr),
                   pos, pos, st.floats(0.0, 30.0), st.floats(0.1, 30.0), st.floats(0.0, 10.0),
                   st.floats(0.05, 5.0))


@CASES
@given(st.lists(source, min_size=1, max_size=5), pos, pos, st.floats(-10.0, 10.0),
       st.floats(0.01, 2.0))
def test_thrusts_push_along_the_heading_and_turn_with_the_left_normal(sources, x, y, theta, alpha):
    FR, FL = kelly.fan_thrusts(sources, x, y, theta, alpha)
    minus_grad = -gradient(sources, [x, y])
    xi = np.array([math.cos(theta), math.sin(theta)])
    zeta = np.array([-math.sin(theta), math.cos(theta)])
    scale = 1.0 + float(np.abs(minus_grad).sum())
    assert abs((FR + FL) - (alpha + minus_grad @ xi)) <= 1e-12 * scale
    assert abs((FR - FL) - minus_grad @ zeta) <= 1e-12 * scale
