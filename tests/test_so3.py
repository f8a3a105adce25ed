"""Tests of varp.manifolds.so3: SO(3) with the bi-invariant metric 1/2 tr(U^T V) (paper, section 4.1).

exp, log and dist against scipy's rotations, the identities of the protocol (as tests/test_properties.py
checks them on S^2), the input checks, and M-VARP (eqs 42, 52) running unchanged on SO(3).
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from varp.manifolds.so3 import SO3, expm_so3, hat, vee
from varp.mvarp.model import potential, simulate
from varp.potentials import Source, profile

G = SO3()
I9 = np.eye(3).ravel()
RNG = np.random.default_rng(20240303)
N = 500


def rotvecs(n, angle=None, seed=0):
    """n rotation vectors: scipy-uniform rotations, or uniform axes with the given angle."""
    v = Rotation.random(n, random_state=seed).as_rotvec()
    if angle is not None:
        v = angle * v / np.linalg.norm(v, axis=1, keepdims=True)
    return v


def matrices(v):
    return Rotation.from_rotvec(v).as_matrix()


def flat(M):
    return np.asarray(M).reshape(np.shape(M)[:-2] + (9,))


def random_rotations(n, seed):
    return flat(Rotation.random(n, random_state=seed).as_matrix())


def tangents(R, scale=1.0, rng=RNG):
    return scale * G.project(R, rng.normal(size=np.shape(R)))


def is_rotation(X, tol):
    M = X.reshape(-1, 3, 3)
    orth = np.abs(np.swapaxes(M, 1, 2) @ M - np.eye(3)).max()
    return orth <= tol and np.abs(np.linalg.det(M) - 1.0).max() <= tol


ANGLES = [None, 1e-9, 1e-5, 0.5, math.pi / 2, 2.5, math.pi - 1e-3, math.pi - 1e-6]


# ---- exp, log, dist against scipy ----------------------------------------------------------------
@pytest.mark.parametrize("angle", ANGLES)
def test_exp_log_dist_agree_with_scipy_at_the_identity(angle):
    v = rotvecs(N, angle, seed=1)
    M = flat(matrices(v))
    I = np.broadcast_to(I9, M.shape)
    assert np.abs(G.exp(I, flat(hat(v))) - M).max() <= 1e-12
    assert np.abs(vee(G.log(I, M).reshape(-1, 3, 3)) - v).max() <= 1e-12
    assert np.abs(G.dist(I, M) - Rotation.from_rotvec(v).magnitude()).max() <= 1e-12


@pytest.mark.parametrize("angle", ANGLES)
def test_exp_log_dist_agree_with_scipy_at_any_base_point(angle):
    """exp_R(R w^) = R expm(w^), log_R(R M) = R log(M), d(R, R M) = angle of M, for random R."""
    R = Rotation.random(N, random_state=2)
    v = rotvecs(N, angle, seed=3)
    Rm, Q = flat(R.as_matrix()), flat((R * Rotation.from_rotvec(v)).as_matrix())
    V = flat(R.as_matrix() @ hat(v))
    assert np.abs(G.exp(Rm, V) - Q).max() <= 1e-12
    assert np.abs(G.log(Rm, Q) - V).max() <= 1e-12
    assert np.abs(G.dist(Rm, Q) - Rotation.from_rotvec(v).magnitude()).max() <= 1e-12
    assert np.abs(G.norm(Rm, V) - np.linalg.norm(v, axis=1)).max() <= 1e-12


def test_log_agrees_with_scipy_as_rotvec():
    M = Rotation.random(N, random_state=4)
    logs = vee(G.log(I9, flat(M.as_matrix())).reshape(-1, 3, 3))
    assert np.abs(logs - M.as_rotvec()).max() <= 1e-12


def test_the_metric_is_half_the_trace():
    R = random_rotations(50, 5)
    U, V = tangents(R), tangents(R)
    Um, Vm = U.reshape(-1, 3, 3), V.reshape(-1, 3, 3)
    np.testing.assert_allclose(G.inner(R, U, V), 0.5 * np.trace(np.swapaxes(Um, 1, 2) @ Vm, axis1=1, axis2=2),
                               rtol=1e-12, atol=1e-14)
    w = vee(np.swapaxes(R.reshape(-1, 3, 3), 1, 2) @ Um)
    np.testing.assert_allclose(G.norm(R, U), np.linalg.norm(w, axis=1), rtol=1e-12)


# ---- the verbs are consistent with each other ----------------------------------------------------
def test_log_inverts_exp_below_pi():
    R = random_rotations(N, 6)
    V = tangents(R)
    V *= ((math.pi - 1e-3) * RNG.random(N) / G.norm(R, V))[:, None]
    np.testing.assert_allclose(G.log(R, G.exp(R, V)), V, atol=1e-12)


def test_exp_inverts_log_and_dist_is_symmetric_and_the_norm_of_log():
    R, Q = random_rotations(N, 7), random_rotations(N, 8)
    np.testing.assert_allclose(G.exp(R, G.log(R, Q)), Q, atol=1e-13)
    d = G.dist(R, Q)
    np.testing.assert_allclose(d, G.dist(Q, R), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(d, G.norm(R, G.log(R, Q)), rtol=1e-12, atol=1e-15)
    assert ((d >= 0.0) & (d <= math.pi)).all()
    assert (G.dist(R, R) == 0.0).all() and (G.log(R, R) == 0.0).all()


def test_transport_is_an_isometry_onto_the_tangent_space_and_carries_log():
    R, Q = random_rotations(N, 9), random_rotations(N, 10)
    U, V = tangents(R), tangents(R)
    PU, PV = G.transport(R, Q, U), G.transport(R, Q, V)
    np.testing.assert_allclose(G.project(Q, PU), PU, atol=1e-13)
    np.testing.assert_allclose(G.inner(Q, PU, PV), G.inner(R, U, V), rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(G.transport(R, Q, G.log(R, Q)), -G.log(Q, R), atol=1e-12)
    np.testing.assert_allclose(G.transport(Q, R, PU), U, atol=1e-12)       # back again
    np.testing.assert_allclose(G.transport(R, R, U), U, atol=1e-14)


def test_transport_in_two_halves_is_transport_in_one():
    R, Q = random_rotations(200, 11), random_rotations(200, 12)
    mid = G.exp(R, 0.5 * G.log(R, Q))
    U = tangents(R)
    np.testing.assert_allclose(G.transport(mid, Q, G.transport(R, mid, U)), G.transport(R, Q, U), atol=1e-12)


def test_project_is_idempotent_and_its_image_tangent():
    R = random_rotations(N, 13)
    Z = RNG.normal(size=R.shape)
    P = G.project(R, Z)
    np.testing.assert_allclose(G.project(R, P), P, atol=1e-14)
    W = np.swapaxes(R.reshape(-1, 3, 3), 1, 2) @ P.reshape(-1, 3, 3)
    assert np.abs(W + np.swapaxes(W, 1, 2)).max() <= 1e-14
    np.testing.assert_allclose(G.inner(R, Z - P, P), 0.0, atol=1e-13)     # orthogonal for 1/2 tr


def test_verbs_broadcast_over_leading_axes():
    R, Q = random_rotations(1, 14)[0], random_rotations(12, 15).reshape(3, 4, 9)
    assert G.log(R, Q).shape == (3, 4, 9) and G.dist(R, Q).shape == (3, 4)
    one = [float(G.dist(R, q)) for q in Q.reshape(-1, 9)]
    np.testing.assert_allclose(G.dist(R, Q).ravel(), one, rtol=1e-15)
    assert G.exp(R, G.log(R, Q)).shape == (3, 4, 9)
    assert G.transport(R, Q, tangents(R)).shape == (3, 4, 9)


def test_the_bi_invariant_metric_is_left_and_right_invariant():
    R, Q, A = random_rotations(100, 16), random_rotations(100, 17), random_rotations(100, 18)
    Am = A.reshape(-1, 3, 3)

    def left(X):
        return flat(Am @ X.reshape(-1, 3, 3))

    def right(X):
        return flat(X.reshape(-1, 3, 3) @ Am)

    U = tangents(R)
    for g in (left, right):
        np.testing.assert_allclose(G.dist(g(R), g(Q)), G.dist(R, Q), atol=1e-12)
        np.testing.assert_allclose(G.log(g(R), g(Q)), g(G.log(R, Q)), atol=1e-12)
        np.testing.assert_allclose(G.transport(g(R), g(Q), g(U)), g(G.transport(R, Q, U)), atol=1e-12)


# ---- input checks and the cut locus --------------------------------------------------------------
def test_check_point_accepts_matrices_and_flat_vectors():
    M = matrices(rotvecs(4, seed=19))
    assert G.check_point("R", M[0]).shape == (9,)
    np.testing.assert_array_equal(G.check_point("R", M), flat(M))
    np.testing.assert_array_equal(G.check_point("R", tuple(M[0].ravel())), M[0].ravel())


@pytest.mark.parametrize("bad, why", [
    (np.diag([1.0, 1.0, 1.0 + 1e-6]), "not a rotation: max |R\\^T R - I|"),
    (np.array([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "R\\^T R"),
    (np.diag([1.0, 1.0, -1.0]), "determinant is -1.*reflection"),
    (-np.eye(3), "determinant is -1"),
])
def test_check_point_rejects_non_rotations_naming_the_argument(bad, why):
    with pytest.raises(ValueError, match="attitude.*" + why):
        G.check_point("attitude", bad)
    with pytest.raises(ValueError, match="attitude"):
        G.check_point("attitude", bad.ravel())
    with pytest.raises(ValueError, match="SO3\\(\\).log: y"):
        G.log(I9, bad.ravel())


def test_check_point_rejects_wrong_shapes_and_non_finite_values():
    with pytest.raises(ValueError, match="q"):
        G.check_point("q", np.ones(4))
    with pytest.raises(ValueError, match="q.*finite"):
        G.check_point("q", np.full(9, np.nan))


def test_verbs_reject_non_tangent_vectors():
    with pytest.raises(ValueError, match="exp: v .*not tangent"):
        G.exp(I9, np.eye(3).ravel())
    with pytest.raises(ValueError, match="transport: v .*not tangent"):
        G.transport(I9, I9, np.eye(3).ravel())


def test_log_and_transport_refuse_the_cut_locus_naming_the_points():
    Q = flat(matrices([0.0, 0.0, math.pi]))                    # a half turn: two geodesics to it
    near = flat(matrices([0.0, math.pi - 1e-11, 0.0]))
    for q in (Q, near):
        with pytest.raises(ValueError, match="log is undefined at the cut locus: x = .* and y = .*pi"):
            G.log(I9, q)
        with pytest.raises(ValueError, match="transport is undefined at the cut locus"):
            G.transport(I9, q, flat(hat([1.0, 0.0, 0.0])))
        assert math.isclose(float(G.dist(I9, q)), math.pi, abs_tol=1e-10)   # the distance is defined
    many = np.stack([random_rotations(1, 20)[0], Q])
    with pytest.raises(ValueError, match="cut locus"):
        G.log(I9, many)
    assert np.isfinite(G.log(I9, flat(matrices([0.0, math.pi - 1e-6, 0.0])))).all()


# ---- properties (hypothesis), as tests/test_properties.py checks them on S^2 --------------------
CASES = settings(max_examples=200, deadline=None, derandomize=True, database=None)

coord = st.floats(-1.0, 1.0, allow_nan=False)
vec3 = st.tuples(coord, coord, coord).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)
rotations = st.builds(lambda v, t: flat(matrices(t * v / np.linalg.norm(v))), vec3, st.floats(0.0, 3.14))


def tangent(R, w, scale=1.0):
    return scale * flat(R.reshape(3, 3) @ hat(w))


def not_cut(R, Q, margin=1e-3):
    return float(G.dist(R, Q)) < math.pi - margin


@CASES
@given(rotations, vec3, st.floats(0.0, 3.1))
def test_property_log_inverts_exp(R, w, length):
    V = tangent(R, w / np.linalg.norm(w), length)           # |V| < pi: exp is invertible there
    Q = G.exp(R, V)
    assert is_rotation(Q, 1e-14)
    np.testing.assert_allclose(G.log(R, Q), V, atol=1e-11)


@CASES
@given(rotations, rotations)
def test_property_dist_is_symmetric_and_the_norm_of_log(R, Q):
    assume(not_cut(R, Q))
    d = float(G.dist(R, Q))
    assert math.isclose(d, float(G.dist(Q, R)), rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(d, float(G.norm(R, G.log(R, Q))), rel_tol=1e-10, abs_tol=1e-12)
    np.testing.assert_allclose(G.exp(R, G.log(R, Q)), Q, atol=1e-10)


@CASES
@given(rotations, rotations, vec3, vec3)
def test_property_transport_is_an_isometry_onto_the_tangent_space(R, Q, a, b):
    assume(not_cut(R, Q, 1e-2))
    U, V = tangent(R, a), tangent(R, b)
    PU, PV = G.transport(R, Q, U), G.transport(R, Q, V)
    np.testing.assert_allclose(G.project(Q, PU), PU, atol=1e-12)
    assert math.isclose(float(G.inner(Q, PU, PV)), float(G.inner(R, U, V)), rel_tol=1e-9, abs_tol=1e-11)
    np.testing.assert_allclose(G.transport(R, Q, G.log(R, Q)), -G.log(Q, R), atol=1e-10)


@CASES
@given(rotations, rotations, vec3)
def test_property_verbs_agree_with_scipy_relative_rotation(R, Q, w):
    """log_R(Q) = R rotvec(R^T Q)^, d = |rotvec(R^T Q)|, exp_R(R w^) = R rotation(w), by scipy."""
    assume(not_cut(R, Q, 1e-2))
    rel = Rotation.from_matrix(R.reshape(3, 3).T @ Q.reshape(3, 3))
    np.testing.assert_allclose(G.log(R, Q), tangent(R, rel.as_rotvec()), atol=1e-10)
    assert math.isclose(float(G.dist(R, Q)), rel.magnitude(), rel_tol=1e-10, abs_tol=1e-12)
    np.testing.assert_allclose(G.exp(R, tangent(R, w)), flat(R.reshape(3, 3) @ matrices(w)), atol=1e-12)


# ---- M-VARP on SO(3), unchanged (eqs 42, 52) ---------------------------------------------------
TARGET = np.array([0.9, -1.2, 0.6])                             # a slew of 1.62 rad
Q_T = flat(matrices(TARGET))


def states(run, letter):
    return run[[f"{letter}{i}" for i in range(1, 10)]].to_numpy()


def test_mvarp_slews_from_the_identity_to_the_target_attitude():
    v0 = flat(hat([0.0, 0.3, 0.0]))                              # not aimed at the target
    src = Source(tuple(Q_T), Ca=4.0, la=1.0)
    run = simulate(G, [src], I9, v0, alpha=0.3, mu=3.0, steps=2000, h=0.01)
    assert list(run.columns[2:5]) == ["x1", "x2", "x3"] and list(run.columns[-1:]) == ["v9"]
    X, V = states(run, "x"), states(run, "v")
    assert is_rotation(X, 1e-10)
    W = np.swapaxes(X.reshape(-1, 3, 3), 1, 2) @ V.reshape(-1, 3, 3)
    assert np.abs(W + np.swapaxes(W, 1, 2)).max() <= 1e-10       # every velocity tangent
    d = G.dist(X, Q_T)
    assert d[0] == pytest.approx(np.linalg.norm(TARGET), abs=1e-12)
    assert d[1000:].max() < 0.05 and d[-1] < 0.03 * d[0]        # settles within 3 degrees, circling it
    np.testing.assert_allclose(potential(G, [src], X), profile(d, 4.0, 1.0), atol=1e-14)


def test_mvarp_with_an_obstacle_and_the_heun_step_stays_on_the_group():
    obstacle = Source(tuple(flat(matrices(0.5 * TARGET + [0.0, 0.0, 0.2]))), Cr=1.0, lr=0.2)
    run = simulate(G, [Source(tuple(Q_T), Ca=4.0, la=1.0), obstacle], I9, flat(hat([0.0, 0.3, 0.0])),
                   alpha=0.3, mu=3.0, steps=600, h=0.01, method="heun")
    X = states(run, "x")
    assert is_rotation(X, 1e-10)
    assert G.dist(X, Q_T)[-1] < 0.1
    assert G.dist(X, np.array(obstacle.position)).min() > 0.05


def test_mvarp_aimed_at_the_target_stays_on_its_one_parameter_subgroup():
    """Started at I with v0 along log_I(Q) and no obstacle, every state is expm(t u^), u the target's axis.

    The window ends soon after the first pass through the target: from there the agent oscillates
    about the cusp of V at d = 0, a motion unstable off the axis (rounding grows ~10x per 100 steps,
    as it does on S^2 about a great circle), so the symmetry holds to 1e-12 only over the approach.
    """
    u = TARGET / np.linalg.norm(TARGET)
    L = G.log(I9, Q_T)
    run = simulate(G, [Source(tuple(Q_T), Ca=4.0, la=1.0)], I9, 0.2 * L / G.norm(I9, L),
                   alpha=0.3, mu=3.0, steps=350, h=0.01)
    X, V = states(run, "x"), states(run, "v")
    w = vee(G.log(I9, X).reshape(-1, 3, 3))
    t = w @ u
    assert np.abs(w - t[:, None] * u).max() <= 1e-12                       # the axis stays u
    assert np.abs(X - flat(expm_so3(t[:, None] * u))).max() <= 1e-12        # X = expm(t u^)
    body = vee(np.swapaxes(X.reshape(-1, 3, 3), 1, 2) @ V.reshape(-1, 3, 3))
    assert np.abs(np.cross(body, u)).max() <= 1e-12                         # V = X (s u)^
    assert t.max() > np.linalg.norm(TARGET)                                 # it passed the target
    assert np.all(np.diff(t[:300]) > 0.0)                                   # moving along u towards it


# ---- one point at a time: the step loops' fast paths give the array code's numbers, bit for bit ----
def test_one_point_verbs_equal_the_stacked_verbs_bit_for_bit():
    """hat, vee, expm_so3, angle_axis and every verb take a float path for a single point (the step
    loops' case); they must give exactly what the array path gives for the same point in a stack,
    past a quarter turn too (where angle_axis reads the axis from the symmetric part)."""
    from varp.manifolds.so3 import angle_axis
    w = np.vstack([rotvecs(200, seed=40), rotvecs(50, angle=3.0, seed=41), rotvecs(20, angle=1e-9, seed=42),
                   np.zeros((1, 3))])
    M = matrices(w)
    stacked_t, stacked_w = angle_axis(M)
    K, E = hat(w), expm_so3(w)
    for i in range(len(w)):
        t, wi = angle_axis(M[i])
        assert t == stacked_t[i] and np.array_equal(wi, stacked_w[i])
        t1, w1 = angle_axis(M[i:i + 1])                               # a stack of one takes the float path too
        assert t1.shape == (1,) and t1[0] == stacked_t[i] and np.array_equal(w1[0], stacked_w[i])
        assert np.array_equal(hat(w[i]), K[i]) and np.array_equal(hat(w[i:i + 1])[0], K[i])
        assert np.array_equal(vee(M[i]), vee(M)[i]) and np.array_equal(expm_so3(w[i]), E[i])
        assert np.array_equal(expm_so3(w[i:i + 1])[0], E[i])
    R, Q = random_rotations(60, 43), random_rotations(60, 44)
    U = tangents(R)
    exp, log, dist, transport = G.exp(R, U), G.log(R, Q), G.dist(R, Q), G.transport(R, Q, U)
    for i in range(len(R)):
        assert np.array_equal(G.exp(R[i], U[i]), exp[i]) and np.array_equal(G.log(R[i], Q[i]), log[i])
        assert np.array_equal(G.log(R[i], Q[i:i + 1])[0], log[i])
        assert G.dist(R[i], Q[i]) == dist[i] and np.array_equal(G.transport(R[i], Q[i], U[i]), transport[i])


def test_one_point_checks_accept_and_refuse_as_the_array_checks():
    """The float checks of one point (`_is_rotation`, `_is_tangent`) agree with the array checks on
    rotations, on matrices just inside and just outside the tolerance, and on reflections."""
    from varp.manifolds.so3 import _is_rotation, _is_tangent
    tol = G.point_tol
    R = random_rotations(30, 45)
    for r in R:
        for scale in (0.0, 0.4 * tol, 3.0 * tol):
            x = (r.reshape(3, 3) @ np.diag([1.0, 1.0, 1.0 + scale])).ravel()
            M = x.reshape(1, 3, 3)
            orth = np.abs(np.swapaxes(M, 1, 2) @ M - np.eye(3)).max()
            ok = orth <= tol and abs(np.linalg.det(M)[0] - 1.0) <= tol
            assert _is_rotation(x.tolist(), tol) == ok
        assert not _is_rotation((-r).tolist(), tol)
        v = tangents(r[None])[0]
        assert _is_tangent(r.tolist(), v.tolist(), tol)
        assert not _is_tangent(r.tolist(), (v + 1e-6 * r).tolist(), tol)
    with pytest.raises(ValueError, match="determinant is -1"):
        G.exp(np.diag([1.0, 1.0, -1.0]).ravel(), np.zeros(9))
