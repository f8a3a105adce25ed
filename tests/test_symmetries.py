"""Whole-trajectory symmetries: a moved or mirrored scene gives the moved or mirrored path.

The Kelly law (eqs 20-23) sees the scene only through grad V of a sum of radial profiles (eq 7), and
the plant (eq 5) has no preferred direction, so a scene (start, target, obstacles, initial heading and
velocities) turned by an angle a and shifted by b gives the path turned by a and shifted by b, with the
heading turned by a and the thrusts unchanged. Mirrored across a line, the left normal zeta of the
heading becomes minus the mirrored one: F_R + F_L = alpha + (-grad V).xi is unchanged while
F_R - F_L = (-grad V).zeta changes sign, so the fans swap, the turn rate changes sign and the path is
the mirror image.

On S^2, exp, log, transport and the distance of eq 53 commute with every orthogonal map Q, so eq 42 and
the step of eq 52 (and the Heun step) do too: the run from Q x^0, Q v^0 among the sources Q q_j is
Q x^k, Q v^k. A rotation keeps the orientation (a winding number keeps its sign); a reflection
reverses it.

Each run is short (3000 steps of the Kelly robot, 1000 on S^2) and the paths are compared to rounding.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from varp.kelly import compiled as kc
from varp.kelly import metrics as km
from varp.kelly import model as kelly
from varp.kelly.setups import kelly_setup
from varp.manifolds import Sphere
from varp.mvarp import compiled as mc
from varp.mvarp import metrics as sm
from varp.mvarp import model as mvarp
from varp.mvarp.setups import sphere_setup
from varp.potentials import Source
from varp.tables import read_settings
from varp.paths import SETTINGS

S2 = Sphere(2)
TWO_PI = 2.0 * math.pi


def angle_gap(a, b):
    """|a - b| modulo 2 pi, in [0, pi]."""
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % TWO_PI - math.pi)


# --- the Kelly robot in the plane ------------------------------------------------------------------

#: A scene where everything acts within 30 s: fig03's target and obstacle, the robot 3 m from the
#: obstacle, moving and turning at the start, alpha = 1 N.
SCENE = dict(sources=(Source((12.0, 12.0), Ca=4.0, la=5.0, Cr=0.5, lr=0.7), Source((10.0, 8.0), Cr=3.0, lr=0.5),
                      Source((11.0, 9.5), Cr=1.0, lr=0.8)),
             start=(7.5, 6.0), theta0=math.radians(20.0), u0=0.05, v0=-0.02, omega0=0.1)
RUN = dict(alpha=1.0, t_final=30.0, h=0.01)


def rotation(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def mirror(phi):
    """Reflection across a line at angle phi."""
    return np.array([[math.cos(2 * phi), math.sin(2 * phi)], [math.sin(2 * phi), -math.cos(2 * phi)]])


def moved_scene(scene, A, b, heading):
    """The scene under z -> A z + b (A orthogonal), its initial heading mapped by `heading`."""
    sources = tuple(replace(s, position=tuple(A @ s.position + b)) for s in scene["sources"])
    u0, v0 = A @ (scene["u0"], scene["v0"])
    det = round(float(np.linalg.det(A)))
    return dict(sources=sources, start=tuple(A @ scene["start"] + b), theta0=heading(scene["theta0"]),
                u0=float(u0), v0=float(v0), omega0=det * scene["omega0"])


def run_scene(scene, engine="model"):
    if engine == "model":
        return kelly.simulate(scene["sources"], scene["start"], scene["theta0"], u0=scene["u0"], v0=scene["v0"],
                              omega0=scene["omega0"], **RUN)
    return kc.trajectory(as_setup(scene))


def as_setup(scene, t_final=RUN["t_final"]):
    """The scene as a KellySetup (fig03's robot and table row), for the compiled loop and the metrics."""
    target, *obstacles = scene["sources"]
    return replace(kelly_setup("fig03"), target=target, obstacles=tuple(obstacles), start=scene["start"],
                   theta0=scene["theta0"], u0=scene["u0"], v0=scene["v0"], omega0=scene["omega0"],
                   alpha=RUN["alpha"], t_final=t_final, h=RUN["h"])


@pytest.fixture(scope="module")
def base_run():
    run = run_scene(SCENE)
    # the scene does act: the robot passes within 1.5 m of the obstacle and turns by more than a radian
    d = km.distance_to(run["x"], run["y"], SCENE["sources"][1].position)
    assert d.min() < 1.5
    assert km.value_range(km.unwrapped(run["theta"])) > 1.0
    return run


@pytest.mark.parametrize("a, b", [(0.7, (3.0, -2.0)), (2.3, (-40.0, 15.0)), (-1.9, (0.0, 0.0)),
                                  (math.pi, (1e3, -1e3))])
@pytest.mark.parametrize("engine", ["model", "compiled"])
def test_a_rotated_and_translated_scene_gives_the_rotated_and_translated_path(base_run, a, b, engine):
    R = rotation(a)
    moved = run_scene(moved_scene(SCENE, R, np.array(b), lambda th: th + a), engine)
    xy = base_run[["x", "y"]].to_numpy() @ R.T + b
    scale = 1.0 + np.max(np.abs(b))
    np.testing.assert_allclose(moved[["x", "y"]].to_numpy(), xy, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(moved[["u", "v"]].to_numpy(), base_run[["u", "v"]].to_numpy() @ R.T,
                               rtol=0, atol=1e-10)
    assert angle_gap(moved["theta"], base_run["theta"] + a).max() < 1e-9
    np.testing.assert_allclose(moved["omega"], base_run["omega"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(moved[["FR", "FL"]].to_numpy(), base_run[["FR", "FL"]].to_numpy(),
                               rtol=0, atol=1e-10)


@pytest.mark.parametrize("phi, p", [(0.0, (0.0, 0.0)), (math.pi / 4, (0.0, 0.0)), (1.1, (5.0, -3.0)),
                                    (-0.4, (12.0, 12.0))])
def test_a_mirrored_scene_swaps_the_fans_and_mirrors_the_path(base_run, phi, p):
    F = mirror(phi)
    p = np.array(p)
    b = p - F @ p                                     # the line passes through p
    moved = run_scene(moved_scene(SCENE, F, b, lambda th: 2 * phi - th))
    np.testing.assert_allclose(moved[["x", "y"]].to_numpy(), base_run[["x", "y"]].to_numpy() @ F.T + b,
                               rtol=0, atol=1e-9 * (1 + np.max(np.abs(b))))
    np.testing.assert_allclose(moved[["u", "v"]].to_numpy(), base_run[["u", "v"]].to_numpy() @ F.T,
                               rtol=0, atol=1e-10)
    assert angle_gap(moved["theta"], 2 * phi - base_run["theta"]).max() < 1e-9
    np.testing.assert_allclose(moved["omega"], -base_run["omega"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(moved["FR"], base_run["FL"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(moved["FL"], base_run["FR"], rtol=0, atol=1e-10)


def test_the_metrics_of_a_moved_and_of_a_mirrored_run():
    """Distances and times are the same for the moved scene; turns and the bend change sign in the
    mirror. 150 s: the robot arrives at about 72 s and orbits the target about five times."""
    settings = read_settings(SETTINGS, "kelly")
    base = as_setup(SCENE, t_final=150.0)
    m0 = km.metrics(kc.trajectory(base), base, settings)
    turned = as_setup(moved_scene(SCENE, rotation(2.3), np.array([-4.0, 9.0]), lambda th: th + 2.3), 150.0)
    m1 = km.metrics(kc.trajectory(turned), turned, settings)
    F = mirror(0.3)
    mirrored = as_setup(moved_scene(SCENE, F, np.zeros(2), lambda th: 0.6 - th), 150.0)
    m2 = km.metrics(kc.trajectory(mirrored), mirrored, settings)
    assert 0.0 < m0["arrival_time"] < 150.0
    for k in ("min_target_distance", "closest_obstacle", "path_length", "max_path_offset",
              "steering_effort_before_arrival", "peak_steering", "mean_thrust", "arrival_time",
              "turns_after_arrival", "orbit_radius"):
        assert m1[k] == pytest.approx(m0[k], rel=1e-8), k
        assert m2[k] == pytest.approx(m0[k], rel=1e-8), k
    for k in ("bend_onset_time", "initial_turn_direction", "bend_direction"):
        assert m1[k] == m0[k], k
    assert m2["bend_direction"] == -m0["bend_direction"] != 0.0
    assert m2["initial_turn_direction"] == -m0["initial_turn_direction"] != 0.0
    q = np.array(base.target.position)
    run0 = kc.trajectory(base)
    run2 = kc.trajectory(mirrored)
    turns0 = km.turns_about(run0["x"], run0["y"], q)
    assert abs(turns0) > 5.0
    assert km.turns_about(run2["x"], run2["y"], F @ q) == pytest.approx(-turns0, rel=1e-8)


# --- M-VARP on S^2 ------------------------------------------------------------------------------------

def orthogonal(seed, det):
    """A random orthogonal 3 x 3 matrix with the given determinant (+1 a rotation, -1 a reflection)."""
    Q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(r))
    if round(np.linalg.det(Q)) != det:
        Q[:, 0] = -Q[:, 0]
    return Q


def sphere_scene(panel):
    """fig20a's barrier of three obstacles (or another panel's scene) as explicit vectors, 1000 steps."""
    setup = sphere_setup(panel, {"steps": 1000})
    return setup, dict(sources=setup.sources, x0=np.array(setup.x0), v0=np.array(setup.v0))


def turned(scene, Q):
    sources = tuple(replace(s, position=tuple(Q @ np.array(s.position))) for s in scene["sources"])
    return dict(sources=sources, x0=Q @ scene["x0"], v0=Q @ scene["v0"])


def simulate_on_s2(setup, scene, method="euler"):
    return mvarp.simulate(S2, scene["sources"], scene["x0"], scene["v0"], setup.alpha, setup.mu, setup.steps,
                          setup.h, method=method)


XS, VS = ["x1", "x2", "x3"], ["v1", "v2", "v3"]


@pytest.mark.parametrize("panel, method", [("fig20a", "euler"), ("fig19", "euler"), ("fig15a", "heun")])
@pytest.mark.parametrize("seed, det", [(1, 1), (2, 1), (3, -1)])
def test_an_orthogonal_map_of_the_sphere_scene_maps_the_path(panel, method, seed, det):
    setup, scene = sphere_scene(panel)
    Q = orthogonal(seed, det)
    run = simulate_on_s2(setup, scene, method)
    moved = simulate_on_s2(setup, turned(scene, Q), method)
    np.testing.assert_allclose(moved[XS].to_numpy(), run[XS].to_numpy() @ Q.T, rtol=0, atol=1e-10)
    np.testing.assert_allclose(moved[VS].to_numpy(), run[VS].to_numpy() @ Q.T, rtol=0, atol=1e-10)
    # the metrics follow: distances are kept, the winding round the target keeps its sign under a
    # rotation and changes it under a reflection
    q = np.array(setup.target.position)
    assert sm.distance_to(moved, Q @ q) == pytest.approx(sm.distance_to(run, q), abs=1e-10)
    w = sm.winding(run, q, start=setup.steps // 2)
    assert abs(w) > 0.4                      # it does go round the target: the sign is a real test
    assert sm.winding(moved, Q @ q, start=setup.steps // 2) == pytest.approx(det * w, abs=1e-8)
    np.testing.assert_allclose(sm.signed_turning(moved), det * sm.signed_turning(run), rtol=0, atol=1e-7)
    assert sm.path_length(moved) == pytest.approx(sm.path_length(run), rel=1e-10)


def test_the_compiled_sphere_loop_is_rotation_equivariant_too():
    setup, scene = sphere_scene("fig20a")
    Q = orthogonal(5, 1)
    moved = turned(scene, Q)
    target, *obstacles = moved["sources"]
    moved_setup = replace(setup, target=target, obstacles=tuple(obstacles), x0=tuple(moved["x0"]),
                          v0=tuple(moved["v0"]))
    a = mc.trajectory(setup)
    b = mc.trajectory(moved_setup)
    np.testing.assert_allclose(b[XS + VS].to_numpy(), np.hstack([a[XS].to_numpy() @ Q.T, a[VS].to_numpy() @ Q.T]),
                               rtol=0, atol=1e-10)
    # the run does turn round the target, so the comparison is not of two resting states
    assert abs(sm.winding(a, np.array(setup.target.position))) > 0.5
