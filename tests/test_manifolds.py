"""Tests of varp.manifolds: the verbs of Sphere (eq 53, in robust form) and Euclidean."""

import numpy as np
import pytest

from varp.manifolds import (Euclidean, Sphere, aimed_velocity, latlon_to_point, point_to_latlon,
                            quarter_turn)

S2 = Sphere(2)
RNG = np.random.default_rng(20220207)


def random_points(n, k=3, rng=RNG):
    p = rng.normal(size=(n, k))
    return p / np.linalg.norm(p, axis=1, keepdims=True)


def random_tangents(x, scale, rng=RNG):
    w = rng.normal(size=x.shape)
    return scale * S2.project(x, w)


# --- Sphere: the verbs are consistent with each other ---------------------------------------------

def test_exp_and_log_are_inverse():
    x = random_points(200)
    y = random_points(200)
    assert np.allclose(S2.exp(x, S2.log(x, y)), y, atol=1e-13)
    v = random_tangents(x, 1.0)
    v *= (np.pi - 0.1) * RNG.random((200, 1)) / np.linalg.norm(v, axis=1, keepdims=True)
    assert np.allclose(S2.log(x, S2.exp(x, v)), v, atol=1e-12)


def test_exp_stays_on_sphere_and_exp_of_zero_is_identity():
    x = random_points(50)
    v = random_tangents(x, 3.0)
    assert np.allclose(np.linalg.norm(S2.exp(x, v), axis=1), 1.0, atol=1e-15)
    assert np.array_equal(S2.exp(x, np.zeros_like(x)), x)


def test_dist_is_symmetric_equals_norm_of_log_and_arccos_where_well_conditioned():
    x = random_points(300)
    y = random_points(300)
    d = S2.dist(x, y)
    assert np.allclose(d, S2.dist(y, x), atol=1e-15)
    assert np.allclose(d, np.linalg.norm(S2.log(x, y), axis=1), atol=1e-14)
    assert np.allclose(np.linalg.norm(S2.log(y, x), axis=1), d, atol=1e-14)
    assert np.all((d >= 0) & (d <= np.pi))
    mid = (d > 0.1) & (d < np.pi - 0.1)
    assert np.allclose(d[mid], np.arccos(np.sum(x * y, axis=1))[mid], atol=1e-14)
    assert np.all(S2.dist(x, x) == 0.0) and np.all(np.linalg.norm(S2.log(x, x), axis=1) == 0.0)


@pytest.mark.parametrize("t", [1e-12, 1e-9, 1e-6, 1e-3])
def test_dist_and_log_accurate_near_zero(t):
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([np.cos(t), np.sin(t), 0.0])
    assert abs(float(S2.dist(x, y)) - t) <= 1e-15 * max(1.0, t) + 1e-22
    assert np.allclose(S2.log(x, y), [0.0, t, 0.0], rtol=1e-14, atol=1e-22)


def test_printed_arccos_form_is_what_the_robust_form_avoids():
    t = 1e-9
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([np.cos(t), np.sin(t), 0.0])
    assert np.arccos(x @ y) == 0.0          # cos(1e-9) rounds to 1: eq 53's d loses the whole distance
    assert float(S2.dist(x, y)) == pytest.approx(t, rel=1e-15)


def test_log_is_tangent_and_points_along_the_geodesic():
    x = random_points(100)
    y = random_points(100)
    L = S2.log(x, y)
    assert np.allclose(np.sum(L * x, axis=1), 0.0, atol=1e-14)
    # eq 53 as printed, where it is well conditioned
    d = S2.dist(x, y)[:, None]
    printed = d / np.sin(d) * (y - np.sum(x * y, axis=1, keepdims=True) * x)
    ok = (d[:, 0] > 0.1) & (d[:, 0] < np.pi - 0.1)
    assert np.allclose(L[ok], printed[ok], atol=1e-13)


def test_transport_preserves_inner_products_and_tangency():
    x = random_points(100)
    y = random_points(100)
    far = np.linalg.norm(x + y, axis=1) > 1e-3
    x, y = x[far], y[far]
    u = random_tangents(x, 1.0)
    w = random_tangents(x, 1.0)
    Pu, Pw = S2.transport(x, y, u), S2.transport(x, y, w)
    assert np.allclose(np.sum(Pu * y, axis=1), 0.0, atol=1e-12)
    assert np.allclose(np.sum(Pu * Pw, axis=1), np.sum(u * w, axis=1), atol=1e-12)
    assert np.allclose(S2.transport(y, x, Pu), u, atol=1e-11)


def test_transport_maps_log_xy_to_minus_log_yx():
    x = random_points(100)
    y = random_points(100)
    keep = np.linalg.norm(x + y, axis=1) > 1e-2
    x, y = x[keep], y[keep]
    assert np.allclose(S2.transport(x, y, S2.log(x, y)), -S2.log(y, x), atol=1e-12)


def test_transport_to_same_point_is_identity_and_refuses_non_tangent_input():
    x = random_points(20)
    v = random_tangents(x, 1.0)
    assert np.allclose(S2.transport(x, x, v), v, atol=1e-15)
    y = random_points(20)
    w = RNG.normal(size=(20, 3))  # an ambient vector, not in T_xM: P is defined on T_xM only
    with pytest.raises(ValueError, match=r"Sphere\(2\)\.transport: v = .* is not tangent at x"):
        S2.transport(x, y, w)


def test_project_is_idempotent_and_tangent():
    x = random_points(20)
    w = RNG.normal(size=(20, 3))
    p = S2.project(x, w)
    assert np.allclose(np.sum(p * x, axis=1), 0.0, atol=1e-14)
    assert np.allclose(S2.project(x, p), p, atol=1e-15)


def test_broadcasting_matches_row_by_row():
    x = random_points(1)[0]
    Q = random_points(7)
    L = S2.log(x, Q)
    assert L.shape == (7, 3)
    for j in range(7):
        assert np.allclose(L[j], S2.log(x, Q[j]), atol=0)
    assert S2.dist(x, Q).shape == (7,)


def test_higher_dimensional_sphere():
    S3 = Sphere(3)
    x = random_points(30, k=4)
    y = random_points(30, k=4)
    assert np.allclose(S3.exp(x, S3.log(x, y)), y, atol=1e-13)
    assert S3.ambient_dim == 4 and S3.dim == 3


# --- Sphere: antipodes and bad input ----------------------------------------------------------------

def test_log_and_transport_refuse_antipodal_points():
    x = np.array([0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="antipodal"):
        S2.log(x, -x)
    with pytest.raises(ValueError, match="antipodal"):
        S2.transport(x, -x, np.array([1.0, 0.0, 0.0]))
    near = -x + np.array([1e-9, 0.0, 0.0])
    near /= np.linalg.norm(near)
    with pytest.raises(ValueError, match="antipodal"):
        S2.log(x, near)
    assert float(S2.dist(x, -x)) == pytest.approx(np.pi, abs=1e-15)  # dist itself is defined there
    far_enough = latlon_to_point(-89.9, 0.0)  # 0.1 degree from the antipode of the north pole
    assert np.isfinite(S2.log(x, far_enough)).all()


def test_check_point_and_check_tangent():
    assert np.array_equal(S2.check_point("x0", [0.0, 1.0, 0.0]), [0.0, 1.0, 0.0])
    S2.check_point("x0", [1.0 + 1e-12, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"x0 = \[1.1, 0.0, 0.0\] is not on Sphere\(2\)"):
        S2.check_point("x0", [1.1, 0.0, 0.0])
    with pytest.raises(ValueError, match="x0 must have 3 components"):
        S2.check_point("x0", [1.0, 0.0])
    with pytest.raises(ValueError, match="x0 must be finite"):
        S2.check_point("x0", [np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="v0 .* is not tangent"):
        S2.check_tangent("v0", np.array([1.0, 0.0, 0.0]), [0.1, 0.5, 0.0])
    S2.check_tangent("v0", np.array([1.0, 0.0, 0.0]), [1e-12, 0.5, 0.0])
    with pytest.raises(ValueError, match="dimension n"):
        Sphere(0)


# --- Euclidean ---------------------------------------------------------------------------------------

def test_euclidean_verbs():
    R2 = Euclidean(2)
    x, y, v = np.array([1.0, 2.0]), np.array([4.0, 6.0]), np.array([0.3, -0.2])
    assert np.array_equal(R2.exp(x, v), x + v)
    assert np.array_equal(R2.log(x, y), y - x)
    assert float(R2.dist(x, y)) == 5.0 == float(R2.dist(y, x))
    assert np.array_equal(R2.transport(x, y, v), v)
    assert np.array_equal(R2.project(x, v), v)
    assert np.allclose(R2.exp(x, R2.log(x, y)), y)
    assert np.array_equal(R2.transport(x, y, R2.log(x, y)), -R2.log(y, x))
    with pytest.raises(ValueError, match="x must have 2 components"):
        R2.check_point("x", [1.0, 2.0, 3.0])


# --- coordinates -------------------------------------------------------------------------------------

def test_latlon_round_trip_and_aimed_velocity():
    lat, lon = np.meshgrid(np.linspace(-80, 80, 9), np.linspace(-170, 170, 11))
    P = latlon_to_point(lat, lon)
    assert np.allclose(np.linalg.norm(P, axis=-1), 1.0)
    la, lo = point_to_latlon(P)
    assert np.allclose(la, lat) and np.allclose(lo, lon)
    x0, q = latlon_to_point(0, 0), latlon_to_point(0, 45)
    v = aimed_velocity(S2, x0, q, 0.5, 10.0)
    assert abs(float(v @ x0)) < 1e-16 and np.linalg.norm(v) == pytest.approx(0.5)
    e = S2.log(x0, q) / np.linalg.norm(S2.log(x0, q))
    assert np.degrees(np.arccos(v @ e / 0.5)) == pytest.approx(10.0)
    assert v[2] > 0  # counter-clockwise from due east, seen from outside: towards the north
    assert np.allclose(quarter_turn(Euclidean(2), [0.0, 0.0], [1.0, 0.0]), [0.0, 1.0])
    with pytest.raises(ValueError, match="2-dimensional"):
        quarter_turn(Sphere(3), [1.0, 0, 0, 0], [0, 1.0, 0, 0])


def test_the_float_checks_of_a_few_points_accept_and_refuse_as_the_array_checks():
    """Sphere's checks of a few points (the step loops' case) run in floats; they must accept and
    refuse exactly what the array checks do, just inside and just outside the tolerance."""
    from varp.manifolds.sphere import _is_tangent, _on_sphere
    S = Sphere(2)
    tol = S.point_tol
    rng = np.random.default_rng(7)
    for x in latlon_to_point(rng.uniform(-90, 90, 40), rng.uniform(-180, 180, 40)):
        for r in (1.0, 1.0 + 0.5 * tol, 1.0 - 0.5 * tol, 1.0 + 3.0 * tol, 1.0 - 3.0 * tol):
            assert _on_sphere([(r * x).tolist()], tol) == (abs(np.linalg.norm(r * x) - 1.0) <= tol)
        v = S.project(x, rng.normal(size=3))
        for lean in (0.0, 0.5 * tol, 3.0 * tol):
            w = v + lean * max(1.0, float(np.linalg.norm(v))) * x
            assert _is_tangent(x.tolist(), w.tolist(), tol) == (abs(x @ w) <= tol * max(1.0, np.linalg.norm(w)))
    with pytest.raises(ValueError, match="exp: x .*not on the sphere"):
        S.exp(np.array([1.0, 0.0, 1e-3]), np.zeros(3))
    with pytest.raises(ValueError, match="log: y .*not on the sphere"):
        S.log(np.array([1.0, 0.0, 0.0]), np.array([[0.0, 1.0, 0.0], [0.0, 1.001, 0.0]]))
    with pytest.raises(ValueError, match="exp: v .*not tangent"):
        S.exp(np.array([1.0, 0.0, 0.0]), np.array([1e-3, 1.0, 0.0]))


# --- the checked faces and the batch kernels -------------------------------------------------------------

def _batches(M, rng):
    """A batch of points, tangents at them and nearby points on M (shapes (40, k))."""
    from varp.manifolds import SO3
    if isinstance(M, SO3):
        from varp.manifolds.so3 import hat
        I = np.eye(3).ravel()
        x = np.array([M.exp(I, hat(w).ravel()) for w in rng.normal(size=(40, 3))])
        v = np.array([M.project(xi, rng.normal(size=9)) for xi in x])
        return x, v, M.exp_kernel(x, 0.3 * v)
    if isinstance(M, Sphere):
        x = random_points(40)
        v = random_tangents(x, 0.5)
        return x, v, M.exp(x, 0.7 * v)
    x = rng.normal(size=(40, M.ambient_dim))
    return x, rng.normal(size=x.shape), rng.normal(size=x.shape)


@pytest.mark.parametrize("name", ["Sphere(2)", "Euclidean(2)", "SO3()"])
def test_a_kernel_on_a_batch_is_the_checked_face_point_by_point(name):
    """The kernels broadcast over a batch (40, k) and give, row by row, what the checked face gives
    for that one point: the batch path (a fleet's agents) and the one-state path (a model run) agree."""
    from varp.manifolds import SO3
    M = {"Sphere(2)": S2, "Euclidean(2)": Euclidean(2), "SO3()": SO3()}[name]
    x, v, y = _batches(M, np.random.default_rng(11))
    batch = dict(exp=M.exp_kernel(x, v), log=M.log_kernel(x, y), dist=M.dist_kernel(x, y),
                 transport=M.transport_kernel(x, y, v))
    for i in range(len(x)):
        np.testing.assert_allclose(batch["exp"][i], M.exp(x[i], v[i]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(batch["log"][i], M.log(x[i], y[i]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(batch["dist"][i], M.dist(x[i], y[i]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(batch["transport"][i], M.transport(x[i], y[i], v[i]), rtol=0, atol=1e-15)
    # with a point broadcast against a batch, as ControlField does (x[..., None, :] against its sources)
    np.testing.assert_allclose(M.log_kernel(x[:1], y), np.array([M.log(x[0], yi) for yi in y]), rtol=0, atol=1e-15)


def test_the_kernels_do_not_check_and_the_faces_do():
    x = np.array([1.0, 0.0, 0.0])
    off = np.array([0.0, 2.0, 0.0])                     # not on the sphere
    assert np.isfinite(S2.log_kernel(x, off)).all()
    with pytest.raises(ValueError, match="not on the sphere"):
        S2.log(x, off)
    with pytest.raises(ValueError, match="antipodal"):
        S2.transport(x, -x, np.array([0.0, 1.0, 0.0]))
