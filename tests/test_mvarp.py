"""Tests of varp.mvarp: the control field (eq 42), the Euler scheme on a manifold (eq 52), bad input."""


import numpy as np
import pytest

from varp import potentials
from varp.manifolds import Euclidean, Sphere, aimed_velocity, latlon_to_point
from varp.mvarp.model import ControlField, control_field, potential, simulate
from varp.potentials import Source

S2 = Sphere(2)
R2 = Euclidean(2)
X0 = latlon_to_point(0, 0)
Q = latlon_to_point(0, 45)
TARGET = Source(tuple(Q), Ca=3.0, la=0.2, Cr=0.5, lr=0.2)          # Fig 15
V0 = aimed_velocity(S2, X0, Q, 0.5, 10.0)
SOURCES = (Source(tuple(Q), Ca=5.0, la=0.2, Cr=0.3, lr=0.2),
           Source(tuple(latlon_to_point(1, 22)), Cr=2.0, lr=0.2),
           Source(tuple(latlon_to_point(-5, 30)), Cr=1.0, lr=0.1))


# --- output ------------------------------------------------------------------------------------------

def test_output_columns_rows_and_initial_state():
    run = simulate(S2, [TARGET], X0, V0, alpha=1.0, mu=4.0, steps=50)
    assert list(run.columns) == ["step", "t", "x1", "x2", "x3", "v1", "v2", "v3"]
    assert len(run) == 51
    assert run["step"].tolist() == list(range(51))
    assert np.allclose(run["t"], run["step"] * 0.01)
    assert np.array_equal(run.loc[0, ["x1", "x2", "x3"]].to_numpy(float), X0)
    assert np.array_equal(run.loc[0, ["v1", "v2", "v3"]].to_numpy(float), V0)
    plane = simulate(R2, [Source((1.0, 1.0), Ca=1.0)], [0.0, 0.0], [0.1, 0.0], alpha=0.2, mu=1.0, steps=3)
    assert list(plane.columns) == ["step", "t", "x1", "x2", "v1", "v2"]


def test_first_step_is_eq_52_by_hand():
    h, mu, alpha = 0.01, 4.0, 2.5
    run = simulate(S2, [TARGET], X0, V0, alpha=alpha, mu=mu, steps=1, h=h)
    u = control_field(S2, [TARGET], X0, V0, alpha)
    x1 = S2.exp(X0, h * V0)
    v1 = S2.transport(X0, x1, (1 - h * mu) * V0 + h * u)
    assert np.allclose(run.loc[1, ["x1", "x2", "x3"]].to_numpy(float), x1, atol=1e-16)
    assert np.allclose(run.loc[1, ["v1", "v2", "v3"]].to_numpy(float), v1, atol=1e-16)


def test_5000_steps_stay_on_sphere_and_tangent():
    run = simulate(S2, [TARGET], X0, V0, alpha=4.0, mu=4.0, steps=5000)   # Fig 15d: wanders widely
    X = run[["x1", "x2", "x3"]].to_numpy()
    V = run[["v1", "v2", "v3"]].to_numpy()
    assert np.max(np.abs(np.linalg.norm(X, axis=1) - 1.0)) < 1e-12
    assert np.max(np.abs(np.sum(X * V, axis=1))) < 1e-12


def test_free_motion_follows_a_great_circle_at_speed_alpha_over_mu():
    run = simulate(S2, [], X0, V0, alpha=2.0, mu=4.0, steps=3000)
    X = run[["x1", "x2", "x3"]].to_numpy()
    V = run[["v1", "v2", "v3"]].to_numpy()
    normal = np.cross(X0, V0) / np.linalg.norm(np.cross(X0, V0))
    assert np.max(np.abs(X @ normal)) < 1e-12          # never leaves the plane of x0, v0
    assert np.linalg.norm(V[-1]) == pytest.approx(2.0 / 4.0, rel=1e-9)


# --- the control field -------------------------------------------------------------------------------

def tangent_basis(x):
    e1 = S2.project(x, np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0]))
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(x, e1)


@pytest.mark.parametrize("seed", range(5))
def test_control_field_is_minus_riemannian_gradient_plus_propulsion(seed):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=3)
    x /= np.linalg.norm(x)
    v = S2.project(x, rng.normal(size=3))
    alpha = 1.7
    u = control_field(S2, SOURCES, x, v, alpha)
    assert abs(float(u @ x)) < 1e-14
    force = u - alpha * v / np.linalg.norm(v)
    eps = 1e-6
    for e in tangent_basis(x):
        # directional derivative of V along the geodesic through x with velocity e
        dV = (potential(S2, SOURCES, S2.exp(x, eps * e)) - potential(S2, SOURCES, S2.exp(x, -eps * e))) / (2 * eps)
        assert float(force @ e) == pytest.approx(-float(dV), abs=1e-7)


def test_control_field_in_the_plane_matches_the_euclidean_gradient():
    planar = (Source((3.0, 4.0), Ca=4.0, la=5.0), Source((1.0, 2.5), Cr=3.0, lr=0.5))
    pts = np.array([[0.0, 0.0], [2.0, 1.0], [-1.0, 3.0]])
    for p in pts:
        u = control_field(R2, planar, p, [0.0, 0.0], alpha=1.0)   # v = 0: v_hat = 0 (eq 37)
        assert np.allclose(u, -potentials.gradient(planar, p), atol=1e-14)


def test_a_target_at_the_agent_adds_nothing_and_slopes_use_the_profile():
    field = ControlField(S2, [TARGET], 1.0)
    assert np.array_equal(field.potential_force(Q), np.zeros(3))
    d = np.array([0.05])
    assert field.slopes(d)[0] == pytest.approx(float(potentials.profile_slope(0.05, 3.0, 0.2, 0.5, 0.2)))


def test_potential_on_a_grid():
    lat, lon = np.meshgrid(np.linspace(-90, 90, 7), np.linspace(-180, 180, 13), indexing="ij")
    V = potential(S2, SOURCES, latlon_to_point(lat, lon))
    assert V.shape == (7, 13)
    assert float(potential(S2, [TARGET], Q)) == pytest.approx(-3.0 + 0.5)
    with pytest.raises(ValueError, match="3 components"):
        potential(S2, [TARGET], np.zeros((4, 2)))


# --- the same code in the plane ------------------------------------------------------------------------

def test_euclidean_run_is_plain_forward_euler_and_reaches_the_target():
    planar = [Source((3.0, 4.0), Ca=4.0, la=5.0, Cr=0.5, lr=0.5)]
    alpha, mu, h, steps = 0.5, 2.0, 0.01, 2000
    run = simulate(R2, planar, [0.0, 0.0], [0.2, 0.0], alpha=alpha, mu=mu, steps=steps, h=h)
    x, v = np.array([0.0, 0.0]), np.array([0.2, 0.0])
    for _ in range(steps):
        u = alpha * v / np.linalg.norm(v) - potentials.gradient(planar, x)
        x, v = x + h * v, (1 - h * mu) * v + h * u
    assert np.allclose(run.iloc[-1][["x1", "x2"]].to_numpy(float), x, atol=1e-12)
    assert np.allclose(run.iloc[-1][["v1", "v2"]].to_numpy(float), v, atol=1e-12)
    d = np.hypot(run["x1"] - 3.0, run["x2"] - 4.0)
    assert d.iloc[0] == 5.0 and d.iloc[-500:].max() < 1.0


# --- the geodesic Heun step (method="heun", not in the paper) ----------------------------------------

def test_method_euler_is_the_default_bit_for_bit():
    a = simulate(S2, SOURCES, X0, V0, alpha=2.0, mu=4.0, steps=300)
    b = simulate(S2, SOURCES, X0, V0, alpha=2.0, mu=4.0, steps=300, method="euler")
    assert a.equals(b)


def test_heun_in_the_plane_is_the_textbook_heun_method():
    planar = [Source((3.0, 4.0), Ca=4.0, la=5.0, Cr=0.5, lr=0.5), Source((1.5, 2.5), Cr=1.0, lr=0.3)]
    alpha, mu, h, steps = 0.5, 2.0, 0.01, 500
    run = simulate(R2, planar, [0.0, 0.0], [0.2, 0.0], alpha=alpha, mu=mu, steps=steps, h=h, method="heun")

    def rhs(x, v):
        return v, alpha * v / np.linalg.norm(v) - potentials.gradient(planar, x) - mu * v

    x, v = np.array([0.0, 0.0]), np.array([0.2, 0.0])
    for _ in range(steps):
        dx1, dv1 = rhs(x, v)
        dx2, dv2 = rhs(x + h * dx1, v + h * dv1)
        x, v = x + 0.5 * h * (dx1 + dx2), v + 0.5 * h * (dv1 + dv2)
    assert np.allclose(run.iloc[-1][["x1", "x2"]].to_numpy(float), x, atol=1e-12)
    assert np.allclose(run.iloc[-1][["v1", "v2"]].to_numpy(float), v, atol=1e-12)


def test_heun_is_second_order_and_euler_first_order_on_the_sphere():
    T = 1.5

    def final(method, h):
        run = simulate(S2, SOURCES, X0, V0, alpha=2.0, mu=4.0, steps=int(round(T / h)), h=h, method=method)
        return run.iloc[-1][["x1", "x2", "x3"]].to_numpy(float)

    ref = final("heun", 0.00025)
    for method, order in (("euler", 1.0), ("heun", 2.0)):
        e = [float(S2.dist(final(method, h), ref)) for h in (0.02, 0.01, 0.005)]
        measured = np.log2(np.array(e[:-1]) / np.array(e[1:]))
        assert np.all(np.abs(measured - order) < 0.25), (method, measured)


def test_heun_stays_on_the_sphere_and_tangent():
    run = simulate(S2, [TARGET], X0, V0, alpha=4.0, mu=4.0, steps=5000, method="heun")
    X = run[["x1", "x2", "x3"]].to_numpy()
    V = run[["v1", "v2", "v3"]].to_numpy()
    assert np.max(np.abs(np.linalg.norm(X, axis=1) - 1.0)) < 1e-12
    assert np.max(np.abs(np.sum(X * V, axis=1))) < 1e-12


def test_heun_free_motion_is_the_exact_geodesic():
    # no sources and |v| = alpha/mu: sigma = 0, so both slopes vanish and the step is exp + transport
    v0 = V0 / np.linalg.norm(V0) * 0.5
    run = simulate(S2, [], X0, v0, alpha=2.0, mu=4.0, steps=200, h=0.01, method="heun")
    x = run.iloc[-1][["x1", "x2", "x3"]].to_numpy(float)
    assert np.allclose(x, S2.exp(X0, 2.0 * v0), atol=1e-12)


@pytest.mark.parametrize("method", ["rk4", "Euler", None, 2])
def test_unknown_method_is_refused(method):
    with pytest.raises(ValueError, match=r"method must be one of \('euler', 'heun'\)"):
        simulate(S2, [TARGET], X0, V0, alpha=1.0, mu=4.0, steps=10, method=method)
