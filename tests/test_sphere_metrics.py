"""Tests of varp.sphere_metrics on paths whose answers are known in closed form."""

import numpy as np
import pandas as pd
import pytest

from varp.manifolds import Euclidean, Sphere, latlon_to_point
from varp.mvarp.metrics import (barrier_crossings, capture_step, closest_approach, coverage, distance_to,
                                 first_arrival, fraction_near, geodesic_offset, orbit_radius, path_length,
                                 positions, signed_turning, total_turning, velocities, visits, winding)

NORTH = np.array([0.0, 0.0, 1.0])


def as_run(X, V=None):
    X = np.asarray(X, dtype=float)
    V = np.zeros_like(X) if V is None else np.asarray(V, dtype=float)
    k = X.shape[1]
    cols = {"step": np.arange(len(X)), "t": 0.01 * np.arange(len(X))}
    cols.update({f"x{i + 1}": X[:, i] for i in range(k)})
    cols.update({f"v{i + 1}": V[:, i] for i in range(k)})
    return pd.DataFrame(cols)


def small_circle(r, turns=1.0, n=2000, clockwise=False):
    """The circle of geodesic radius r round the north pole, with its unit velocities."""
    phi = np.linspace(0.0, 2 * np.pi * turns, n) * (-1 if clockwise else 1)
    X = np.stack([np.sin(r) * np.cos(phi), np.sin(r) * np.sin(phi), np.full_like(phi, np.cos(r))], axis=1)
    V = np.stack([-np.sin(phi), np.cos(phi), np.zeros_like(phi)], axis=1) * (-1 if clockwise else 1)
    return as_run(X, V)


def equator(lon0, lon1, n=1000, lat=0.0):
    lon = np.linspace(lon0, lon1, n)
    X = latlon_to_point(np.full_like(lon, lat), lon)
    V = np.stack([-np.sin(np.radians(lon)), np.cos(np.radians(lon)), np.zeros_like(lon)], axis=1)
    return as_run(X, V)


def test_positions_velocities_and_distance():
    run = equator(0, 90, n=91)
    assert positions(run).shape == (91, 3) and velocities(run).shape == (91, 3)
    d = distance_to(run, latlon_to_point(0, 45))
    assert np.allclose(d, np.radians(np.abs(np.arange(91) - 45)), atol=1e-14)
    with pytest.raises(ValueError, match="not on Sphere"):
        distance_to(run, [2.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="columns x1..xk"):
        distance_to(pd.DataFrame({"step": [0]}), NORTH)


def test_arrival_capture_closest_and_fraction_near():
    run = equator(0, 90, n=91)                     # one degree per step, through lon 45 and on
    q = latlon_to_point(0, 45)
    r = np.radians(5.5)
    assert first_arrival(run, q, r) == 40
    assert capture_step(run, q, r) is None          # it leaves again: not bound to q
    assert capture_step(run, latlon_to_point(0, 90), r) == 85
    assert capture_step(run, q, 10.0) == 0
    dmin, at = closest_approach(run, q)
    assert dmin == pytest.approx(0.0, abs=1e-15) and at == 45
    dmin, at = closest_approach(run, q, start=60)
    assert dmin == pytest.approx(np.radians(15)) and at == 60
    assert fraction_near(run, q, r) == pytest.approx(11 / 91)
    assert first_arrival(run, NORTH, 0.1) is None


@pytest.mark.parametrize("turns, clockwise", [(1.0, False), (2.0, False), (3.0, True), (0.5, False)])
def test_winding_round_the_pole(turns, clockwise):
    run = small_circle(0.1, turns=turns, clockwise=clockwise)
    assert winding(run, NORTH) == pytest.approx(-turns if clockwise else turns, abs=1e-9)
    if turns == int(turns):   # a closed loop does not wind round a point outside it
        assert abs(winding(run, latlon_to_point(0, 0))) < 1e-9


def test_winding_from_a_start_step_and_in_the_plane():
    run = small_circle(0.1, turns=2.0, n=2001)
    assert winding(run, NORTH, start=1000) == pytest.approx(1.0, abs=1e-9)
    th = np.linspace(0, 6 * np.pi, 600)
    plane = as_run(np.stack([2 + np.cos(th), np.sin(th)], axis=1))
    assert winding(plane, [2.0, 0.0], manifold=Euclidean(2)) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="2-dimensional"):
        winding(as_run(np.eye(4)[:2]), [1.0, 0, 0, 0])


def test_orbit_radius_path_length_and_turning():
    r = 0.3
    run = small_circle(r, turns=1.0, n=4001)
    assert orbit_radius(run, NORTH) == pytest.approx(r)
    assert path_length(run) == pytest.approx(2 * np.pi * np.sin(r), rel=1e-6)
    # Gauss-Bonnet: a small circle of radius r turns by 2 pi cos r in total
    assert total_turning(run) == pytest.approx(2 * np.pi * np.cos(r), rel=1e-5)
    great = equator(0, 180)
    assert total_turning(great) == pytest.approx(0.0, abs=1e-6)
    assert path_length(great) == pytest.approx(np.pi)
    assert path_length(as_run(np.array([[0.0, 0.0], [3.0, 4.0]])), manifold=Euclidean(2)) == 5.0


def test_geodesic_offset_and_barrier_crossings():
    a, b = latlon_to_point(-10, 20), latlon_to_point(10, 20)     # a barrier along the meridian lon 20
    assert barrier_crossings(equator(0, 45), a, b) == 1
    assert barrier_crossings(equator(0, 45, lat=15.0), a, b) == 0   # passes north of it
    assert barrier_crossings(equator(0, 10), a, b) == 0
    back_and_forth = pd.concat([equator(0, 45), equator(45, 0)], ignore_index=True)
    assert barrier_crossings(back_and_forth, a, b) == 2
    off = geodesic_offset(equator(0, 45, lat=-7.0), latlon_to_point(0, 0), latlon_to_point(0, 45))
    assert np.allclose(off, np.radians(-7.0))


def test_coverage():
    assert coverage(as_run(np.tile(NORTH, (10, 1)))) == pytest.approx(1 / 648)
    rng = np.random.default_rng(0)
    cloud = rng.normal(size=(50000, 3))
    cloud /= np.linalg.norm(cloud, axis=1, keepdims=True)
    assert coverage(as_run(cloud)) == 1.0
    half = cloud[cloud[:, 2] > 0]
    assert coverage(as_run(half)) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="S\\^2"):
        coverage(as_run(np.zeros((3, 2))))


def test_metrics_default_to_the_sphere_of_the_run():
    run = equator(0, 90, n=91)
    assert np.allclose(distance_to(run, NORTH), np.pi / 2)
    assert np.allclose(distance_to(run, NORTH, manifold=Sphere(2)), np.pi / 2)


def test_signed_turning_and_visits():
    ccw = small_circle(0.3, turns=1.0, n=4001)
    st = signed_turning(ccw)
    assert np.all(st > 0) and st.sum() == pytest.approx(2 * np.pi * np.cos(0.3), rel=1e-5)
    assert np.abs(np.diff(st)).sum() < 1e-9                       # a circle bends evenly
    assert np.all(signed_turning(small_circle(0.3, clockwise=True)) < 0)
    there_and_back = pd.concat([equator(0, 90), equator(90, 0), equator(0, 90)], ignore_index=True)
    assert visits(there_and_back, latlon_to_point(0, 90), np.radians(5)) == 2
    assert visits(there_and_back, latlon_to_point(0, 0), np.radians(5)) == 2   # the start counts
    assert visits(there_and_back, NORTH, 0.1) == 0
