"""The metrics of the three models on synthetic runs whose answers are known in closed form.

The analysis layer turns a claim such as "reaches the target, then keeps revolving round it" into
numbers (`varp.kelly.metrics`, `varp.mvarp.metrics`, `varp.swarm.metrics`); here each number is held
to the value it must take on a path drawn by hand: a circle of N turns gives N turns, a great circle
turns by 0, a perfect mill has M = 1. A factor such as 4 pi for 2 pi in a turn count, or C l for
C l^2 in the H-stability test, changes these numbers and fails here.
"""

import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from varp.kelly import metrics as km
from varp.kelly.model import COLUMNS, wrap_angle
from varp.kelly.setups import kelly_setup
from varp.manifolds import Euclidean, Sphere, latlon_to_point
from varp.mvarp import metrics as sm
from varp.mvarp.setups import sphere_setup
from varp.paths import SETTINGS
from varp.potentials import Source
from varp.swarm import metrics as wm
from varp.studies import swarm_scans
from varp.swarm.model import SwarmRun, angular_momentum, h_stable, polarisation
from varp.swarm.setups import load_experiments, regime_limits
from varp.tables import read_settings

TWO_PI = 2.0 * math.pi
S2 = Sphere(2)

#: The Kelly settings that the expected values below depend on, stated here (each test changes the
#: ones it is about); any other setting `metrics` reads comes from data/metric_settings.csv.
KELLY_STATED = dict(arrival_radius=0.5, settle_time=20.0, orbit_window=50.0, final_window=50.0,
                    bend_fraction=0.1, turn_detect_deg=10.0, bulge_level=0.1)
KELLY_SETTINGS = {**read_settings(SETTINGS, "kelly"), **KELLY_STATED}
SWARM_LIMITS = dict(dispersed_group=0.5, collapse_nn_over_lr=0.1, flock_P=0.9, mill_M=0.5)


def test_the_stated_settings_are_settings_of_the_table():
    assert set(KELLY_STATED) <= set(read_settings(SETTINGS, "kelly"))
    assert set(SWARM_LIMITS) == set(regime_limits()) == set(wm.LIMITS)


# =====================================================================================================
# varp.kelly.metrics: plane measures
# =====================================================================================================

def circle(turns, r=0.3, centre=(2.0, -1.0), n=4001, clockwise=False, phase=0.4):
    phi = phase + (-1.0 if clockwise else 1.0) * TWO_PI * turns * np.linspace(0.0, 1.0, n)
    return centre[0] + r * np.cos(phi), centre[1] + r * np.sin(phi)


@pytest.mark.parametrize("turns", [1.0, 3.0, 0.25, 7.5])
@pytest.mark.parametrize("clockwise", [False, True])
def test_turns_about_the_centre_of_a_circle(turns, clockwise):
    x, y = circle(turns, clockwise=clockwise)
    assert km.turns_about(x, y, (2.0, -1.0)) == pytest.approx(-turns if clockwise else turns, abs=1e-12)
    if turns == int(turns):   # a closed loop does not go round a point outside it
        assert km.turns_about(x, y, (5.0, 5.0)) == pytest.approx(0.0, abs=1e-12)


def test_turns_about_a_straight_line():
    s = np.linspace(0.0, 1.0, 501)
    # radially away from the point: the bearing never changes
    assert km.turns_about(1.0 + 5.0 * s, 2.0 + 5.0 * s, (0.0, 1.0)) == pytest.approx(0.0, abs=1e-15)
    # a line passing at distance d from the point, from -L to +L, sweeps pi - 2 atan(d/L), clockwise
    L, d = 40.0, 3.0
    x, y = -L + 2 * L * s, np.full_like(s, d)
    assert km.turns_about(x, y, (0.0, 0.0)) == pytest.approx(-(math.pi - 2 * math.atan(d / L)) / TWO_PI,
                                                             rel=1e-12)
    assert km.turns_about([], [], (0.0, 0.0)) == 0.0


def test_distance_first_and_arrival_index():
    assert km.distance_to([3.0, 0.0], [4.0, 0.0], (0.0, 0.0)).tolist() == [5.0, 0.0]
    d = [5.0, 4.0, 3.0, 2.0, 1.0, 2.0]
    assert km.arrival_index(d, 2.0) == 3          # within: d <= radius, the boundary included
    assert km.arrival_index(d, 1.5) == 4
    assert km.arrival_index(d, 0.5) is None
    assert km.arrival_index(d, 9.0) == 0
    assert km.first_index([False, False, True, True]) == 2
    assert km.first_index([True]) == 0
    assert km.first_index([False, False]) is None
    assert km.first_index([]) is None


def test_coefficient_of_variation():
    x, y = circle(2.0, r=0.7)
    assert km.coefficient_of_variation(km.distance_to(x, y, (2.0, -1.0))) == pytest.approx(0.0, abs=1e-14)
    # two values a, b in equal numbers: std |a - b| / 2, mean (a + b) / 2
    assert km.coefficient_of_variation([1.0, 3.0] * 50) == pytest.approx(0.5, rel=1e-14)
    assert km.coefficient_of_variation([0.2, 0.3, 0.3, 0.2]) == pytest.approx(0.2, rel=1e-14)
    assert km.coefficient_of_variation([0.0, 0.0]) == math.inf


def test_lateral_deviation_sign_and_value():
    dev = km.lateral_deviation([1.0, 1.0, 7.0, -3.0], [3.0, -2.0, 0.0, 0.5], (0.0, 0.0), (2.0, 0.0))
    np.testing.assert_allclose(dev, [3.0, -2.0, 0.0, 0.5], rtol=0, atol=1e-15)
    # a -> b = (3, 4): its left unit normal is (-4, 3)/5; 2 along it, anywhere along the line
    a, b = (1.0, 1.0), (4.0, 5.0)
    pts = np.array(a) + 2.0 * np.array([-0.8, 0.6]) + np.outer([-1.0, 0.0, 0.4, 3.0], [3.0, 4.0])
    np.testing.assert_allclose(km.lateral_deviation(pts[:, 0], pts[:, 1], a, b), 2.0, rtol=1e-13)
    np.testing.assert_allclose(km.lateral_deviation(pts[:, 0], pts[:, 1], b, a), -2.0, rtol=1e-13)


def test_path_length_total_turning_and_value_range():
    assert km.path_length([0.0, 3.0, 3.0, 0.0], [0.0, 4.0, 0.0, 0.0]) == pytest.approx(12.0, rel=1e-15)
    assert km.path_length([1.0], [2.0]) == 0.0
    assert km.total_turning([0.0, 0.1, -0.2, 0.3]) == pytest.approx(0.9, rel=1e-14)
    assert km.total_turning(np.linspace(0.0, -TWO_PI * 3, 601)) == pytest.approx(TWO_PI * 3, rel=1e-13)
    assert km.value_range([3.0, -1.0, 2.0]) == 4.0
    assert km.value_range([]) == 0.0


@pytest.mark.parametrize("turns", [1, 2, 3])
def test_wraps_and_unwrapped_heading(turns):
    theta = 0.5 + np.linspace(0.0, TWO_PI * turns, 200 * turns + 1)      # counter-clockwise
    wrapped = wrap_angle(theta)
    assert km.wrap_drops(wrapped) == turns and km.wrap_rises(wrapped) == 0
    np.testing.assert_allclose(km.unwrapped(wrapped), theta, rtol=0, atol=1e-12)
    back = wrap_angle(0.5 - np.linspace(0.0, TWO_PI * turns, 200 * turns + 1))   # clockwise: 0 -> 2 pi
    assert km.wrap_rises(back) == turns and km.wrap_drops(back) == 0
    assert km.wrap_drops([]) == 0 and km.wrap_rises([0.3]) == 0


def test_reversal_share():
    assert km.reversal_share([0.0, 1.0, 0.0, 1.0, 0.0]) == 1.0       # 3 reversals in 3 chances
    assert km.reversal_share([0.0, 1.0, 0.0]) == 1.0
    assert km.reversal_share([0.0, 1.0, 2.0, 3.0]) == 0.0
    assert km.reversal_share([3.0, 1.0]) == 0.0 and km.reversal_share([]) == 0.0
    # a flat stretch between a rise and a fall is one reversal, counted over d.size - 1 = 4 chances
    assert km.reversal_share([0.0, 1.0, 1.0, 1.0, 0.0, -1.0]) == pytest.approx(1 / 4)
    assert km.reversal_share([0.0, 1.0, 1.0, 2.0, 3.0]) == 0.0        # flat, then on up: none
    # a sampled oscillation of period P = 40 steps, 5 periods: 2 reversals a period
    s = np.sin(TWO_PI * (np.arange(201) + 0.5) / 40.0)
    assert km.reversal_share(s) == pytest.approx(10 / 199)


def test_segment_crossings():
    a, b = (1.0, 2.0), (5.0, 4.0)                     # a tilted wall, length sqrt(20)
    ab = np.array(b) - np.array(a)
    normal = np.array([-ab[1], ab[0]]) / np.hypot(*ab)

    def across(s, before=0.7, after=0.3):
        """Two points on either side of the wall's line, the crossing at a + s (b - a)."""
        p = np.array(a) + s * ab
        return [p - before * normal, p + after * normal]

    steps = across(0.25) + across(0.75, 0.2, 0.9)[::-1] + across(0.5)
    x, y = np.array(steps).T
    assert km.segment_crossings(x, y, a, b) == 3      # each pair crosses; the hops between pairs do not
    assert km.segment_crossings(x, y, b, a) == 3
    for s, expected in ((1.3, 0), (1.1, 0), (-0.2, 0), (0.999, 1), (0.001, 1)):
        x, y = np.array(across(s)).T
        assert km.segment_crossings(x, y, a, b) == expected, s
    # slanted steps, 0.7 of the way from 1.4 before the line to 0.6 past it, crossing at a + s (b - a):
    # the crossing point is interpolated along the step (a row first, far on the start side)
    for s, expected in ((0.9, 1), (0.1, 1), (1.05, 0), (-0.05, 0)):
        p0 = np.array(a) + (s - 0.35) * ab - 1.4 * normal
        p1 = np.array(a) + (s + 0.15) * ab + 0.6 * normal
        x, y = np.array([p0 - 5.0 * normal + 3.0 * ab, p0, p1]).T
        assert km.segment_crossings(x, y, a, b) == expected, s
    # crossings exactly at either end of the segment count
    assert km.segment_crossings([0.0, 0.0], [-1.0, 1.0], (0.0, 0.0), (2.0, 0.0)) == 1
    assert km.segment_crossings([2.0, 2.0], [1.0, -1.0], (0.0, 0.0), (2.0, 0.0)) == 1
    # a step along the line's side only, and a path ending on the line, cross nothing
    x, y = np.array(across(0.5)[:1] * 2 + [list(np.array(a) + 0.5 * ab)]).T
    assert km.segment_crossings(x, y, a, b) == 0


def test_a_crossing_through_a_sample_on_the_wall_counts_once():
    """A sample exactly on the wall's line (side 0) is skipped: through it is one crossing, onto it and
    back is none (a step that merely ends on the line used to hide the crossing)."""
    wall = (1.0, -1.0), (1.0, 1.0)
    assert km.segment_crossings([0.0, 1.0, 2.0], [0.0, 0.0, 0.0], *wall) == 1
    # the crossing is at the sample on the line, (1, 0.8), 0.9 of the way along the wall: the next
    # sample (2, 5) is beyond the wall's end, so the crossing must be read at the sample itself
    assert km.segment_crossings([0.0, 1.0, 2.0], [0.0, 0.8, 5.0], *wall) == 1
    assert km.segment_crossings([0.0, 1.0, 1.0, 2.0], [0.0, 0.0, 0.5, 0.5], *wall) == 1
    assert km.segment_crossings([0.0, 1.0, 0.0], [0.0, 0.0, 0.0], *wall) == 0
    assert km.segment_crossings([0.0, 1.0, 2.0], [5.0, 5.0, 5.0], *wall) == 0    # beyond the wall's end
    assert km.segment_crossings([1.0, 1.0], [0.0, 0.5], *wall) == 0              # along it

def test_bulge_height_shown():
    assert km.bulge_height_shown(np.array([0.0, 2.0]), np.array([-6.0, 2.0])) == 0.25
    # read at the highest point of V, not at the bulge's own peak
    assert km.bulge_height_shown(np.array([3.0, 1.0, 0.0]), np.array([0.0, 2.0, -2.0])) == 0.25
    assert km.bulge_height_shown(np.array([0.0, 0.5]), np.array([-0.2, 0.5])) == pytest.approx(0.5 / 0.7)
    assert math.isnan(km.bulge_height_shown(np.zeros(3), np.ones(3)))
    assert math.isnan(km.bulge_height_shown(np.ones(2), np.full(2, 2.0)))


# =====================================================================================================
# varp.kelly.metrics.metrics: a run straight to the target, then N turns round it
# =====================================================================================================

H = 0.01          # the set-up's step (fig02)
N_APPROACH = 2000  # 20 s straight to the orbit
PER_TURN = 400    # rows per orbit turn (0.9 degrees a row)
TURNS = 3
R_ORBIT = 0.2
BUMP = dict(A=0.05, t0=8.0, sigma=0.4)     # F_R - F_L: a right lead (turning left) at t = 8 s
DIP = dict(A=-0.03, t0=14.0, sigma=0.4)    # and a left lead at t = 14 s, 15 sigma later
M_APPROACH, M_ORBIT, WOBBLE, STEER_ORBIT = 0.15, 0.1, 0.02, 0.01
SWING_DEG = 20.0   # the heading on the way: 45 deg + 20 deg sin(2 pi t / 20 s)


def gauss(t, A, t0, sigma):
    return A * np.exp(-0.5 * ((t - t0) / sigma) ** 2)


def orbit_run(setup, *, radii=(R_ORBIT, R_ORBIT), swing_deg=SWING_DEG):
    """A Kelly run drawn by hand (columns of `varp.kelly.simulate`): straight from the start to the
    point at R_ORBIT short of the target, then TURNS counter-clockwise turns round it, at radius
    radii[0] for the first half of the orbit and radii[1] after, with the thrusts given above."""
    q = np.array(setup.target.position)
    s0 = np.array(setup.start, dtype=float)
    e = (q - s0) / np.linalg.norm(q - s0)
    n_orbit = PER_TURN * TURNS
    rows = N_APPROACH + n_orbit + 1
    t = np.arange(rows) * H
    frac = np.arange(N_APPROACH) / N_APPROACH
    end = q - R_ORBIT * e
    approach = s0 + frac[:, None] * (end - s0)
    k = np.arange(n_orbit + 1)
    phi0 = math.atan2(-e[1], -e[0])
    phi = phi0 + TWO_PI * k / PER_TURN
    rad = np.where(k <= n_orbit // 2, radii[0], radii[1])
    orbit = q + rad[:, None] * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    xy = np.vstack([approach, orbit])
    ta = t[:N_APPROACH]
    heading = np.concatenate([math.atan2(e[1], e[0]) + math.radians(swing_deg) * np.sin(TWO_PI * ta / 20.0),
                              phi + math.pi / 2])
    steer = np.concatenate([gauss(ta, **BUMP) + gauss(ta, **DIP), np.full(n_orbit + 1, STEER_ORBIT)])
    mean = np.concatenate([np.full(N_APPROACH, M_APPROACH), M_ORBIT + WOBBLE * np.sin(TWO_PI * k / 100)])
    FR, FL = mean + 0.5 * steer, mean - 0.5 * steer
    u, v = np.gradient(xy[:, 0], H), np.gradient(xy[:, 1], H)
    data = dict(t=t, x=xy[:, 0], y=xy[:, 1], u=u, v=v, theta=wrap_angle(heading),
                omega=np.gradient(np.unwrap(heading), H), FR=FR, FL=FL)
    return pd.DataFrame({c: data[c] for c in COLUMNS})


@pytest.fixture(scope="module")
def fig02():
    return kelly_setup("fig02")


def expected_arrival_index(setup, radius):
    D = math.dist(setup.start, setup.target.position)
    # d(n) = R_ORBIT + (D - R_ORBIT)(1 - n / N_APPROACH) on the way in
    return math.ceil(N_APPROACH * (1.0 - (radius - R_ORBIT) / (D - R_ORBIT)))


def test_synthetic_run_has_the_columns_of_simulate(fig02):
    assert list(orbit_run(fig02).columns) == list(kelly_setup("fig02", {"t_final": 0.02}).simulate().columns)


def test_arrival_turns_and_orbit_of_the_synthetic_run(fig02):
    run = orbit_run(fig02)
    settings = dict(KELLY_SETTINGS, settle_time=0.0, orbit_window=PER_TURN * TURNS * H)
    m = km.metrics(run, fig02, settings)
    ia = expected_arrival_index(fig02, settings["arrival_radius"])
    assert 0 < ia < N_APPROACH
    assert m["arrival_time"] == pytest.approx(ia * H, abs=1e-12)
    assert m["min_target_distance"] == pytest.approx(R_ORBIT, abs=1e-12)
    # the bearing from the target does not change on the straight way in: only the orbit turns
    assert m["turns_after_arrival"] == pytest.approx(TURNS, abs=1e-9)
    D = math.dist(fig02.start, fig02.target.position)
    assert m["max_distance_after_arrival"] == pytest.approx(R_ORBIT + (D - R_ORBIT) * (1 - ia / N_APPROACH),
                                                            rel=1e-12)
    assert m["orbit_radius"] == pytest.approx(R_ORBIT, rel=1e-12)
    assert m["orbit_radius_cv"] == pytest.approx(0.0, abs=1e-12)
    chord = 2 * R_ORBIT * math.sin(math.pi / PER_TURN)
    assert m["path_length"] == pytest.approx(D - R_ORBIT + PER_TURN * TURNS * chord, rel=1e-12)
    # the orbit passes the line start -> target at right angles to it, R_ORBIT off on either side
    assert m["max_path_offset"] == pytest.approx(R_ORBIT, rel=1e-12)


def test_settle_time_skips_the_start_of_the_orbit(fig02):
    run = orbit_run(fig02)
    ia = expected_arrival_index(fig02, KELLY_SETTINGS["arrival_radius"])
    quarter = N_APPROACH + PER_TURN // 4 - ia        # settle to a quarter turn into the orbit
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=quarter * H))
    assert m["turns_after_arrival"] == pytest.approx(TURNS - 0.25, abs=1e-9)
    assert m["max_distance_after_arrival"] == pytest.approx(R_ORBIT, rel=1e-12)
    # a settling time past the end of the run leaves the last row only: no turn
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=1e4))
    assert m["turns_after_arrival"] == 0.0


def test_orbit_radius_and_its_variation_over_the_window(fig02):
    r1, r2 = 0.2, 0.3
    run = orbit_run(fig02, radii=(r1, r2))
    half = PER_TURN * TURNS // 2
    # the window holds the last `half` rows: the outer half of the orbit only
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=0.0, orbit_window=half * H))
    assert m["orbit_radius"] == pytest.approx(r2, rel=1e-12)
    assert m["orbit_radius_cv"] == pytest.approx(0.0, abs=1e-12)
    # the window holds both halves equally: mean (r1 + r2)/2, cv |r1 - r2| / (r1 + r2)
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=0.0, orbit_window=2 * half * H))
    assert m["orbit_radius"] == pytest.approx(0.5 * (r1 + r2), rel=1e-12)
    assert m["orbit_radius_cv"] == pytest.approx((r2 - r1) / (r1 + r2), rel=1e-12)
    # a settling time later than the window's start shortens the tail to the settled part
    ia = expected_arrival_index(fig02, KELLY_SETTINGS["arrival_radius"])
    settle = N_APPROACH + half + 1 - ia
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=settle * H, orbit_window=1e4))
    assert m["orbit_radius"] == pytest.approx(r2, rel=1e-12)


def test_thrust_and_steering_metrics(fig02):
    run = orbit_run(fig02)
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, final_window=PER_TURN * H))
    A, sigma = BUMP["A"], BUMP["sigma"]
    root = math.sqrt(2 * math.pi) * sigma
    # integral of |F_R - F_L| dt on the way: the two Gaussians' areas
    assert m["steering_effort_before_arrival"] == pytest.approx((A + abs(DIP["A"])) * root, rel=1e-9)
    assert m["time_of_peak_right_lead"] == pytest.approx(BUMP["t0"], abs=1e-12)
    assert m["fan_mismatch_before_arrival"] == pytest.approx(A, rel=1e-14)
    assert m["peak_thrust_before_arrival"] == pytest.approx(M_APPROACH + A / 2, rel=1e-14)
    assert m["thrust_peak_ratio_before_after"] == pytest.approx((M_APPROACH + A / 2) / M_APPROACH, rel=1e-9)
    rows = len(run)
    n_orbit = rows - N_APPROACH
    assert m["mean_thrust"] == pytest.approx((N_APPROACH * M_APPROACH + n_orbit * M_ORBIT) / rows, rel=1e-12)
    assert m["peak_thrust"] == pytest.approx(M_APPROACH + A / 2, rel=1e-14)
    assert m["min_thrust"] == pytest.approx(M_ORBIT - WOBBLE - STEER_ORBIT / 2, rel=1e-12)
    assert m["peak_steering"] == pytest.approx(A, rel=1e-14)
    # over the final window (4 periods of the wobble) each fan swings by 2 WOBBLE
    assert m["thrust_spread_final"] == pytest.approx(2 * WOBBLE, rel=1e-12)
    # total variation: each fan rises and falls by A/2 and |DIP|/2 on the way, jumps onto the orbit,
    # and swings 4 WOBBLE per period of the wobble (12 periods)
    jump_R = M_APPROACH - (M_ORBIT + STEER_ORBIT / 2)
    jump_L = M_APPROACH - (M_ORBIT - STEER_ORBIT / 2)
    variation = 2 * (A + abs(DIP["A"])) + jump_R + jump_L + 2 * 4 * WOBBLE * (n_orbit - 1) / 100
    assert m["thrust_variation_rate"] == pytest.approx(variation / (2 * (rows - 1) * H), rel=1e-9)


def test_bend_and_heading_metrics(fig02):
    run = orbit_run(fig02)
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    A, t0, sigma = BUMP["A"], BUMP["t0"], BUMP["sigma"]
    threshold = KELLY_SETTINGS["bend_fraction"] * fig02.alpha
    onset = math.ceil((t0 - sigma * math.sqrt(2 * math.log(A / threshold))) / H)
    assert m["bend_onset_time"] == pytest.approx(onset * H, abs=1e-12)
    assert m["bend_direction"] == 1.0                # F_R > F_L first
    # the heading swings +-20 deg on the way in (a full period before arrival, half of one before the bend)
    assert m["heading_range_before_arrival_deg"] == pytest.approx(2 * SWING_DEG, rel=1e-12)
    assert m["heading_range_on_approach_deg"] == pytest.approx(SWING_DEG, rel=1e-12)   # the bend comes first
    assert m["initial_turn_direction"] == 1.0
    assert km.metrics(orbit_run(fig02, swing_deg=-SWING_DEG), fig02, KELLY_SETTINGS)["initial_turn_direction"] == -1.0
    # a swing below the 10 degrees of turn_detect_deg: the first turn is the corner onto the orbit,
    # a right angle clockwise
    assert km.metrics(orbit_run(fig02, swing_deg=5.0), fig02, KELLY_SETTINGS)["initial_turn_direction"] == -1.0
    # total turning: the swing (4 x 20 deg, less the last row's eps short of the period), the corner
    # onto the orbit (a right angle, less eps) and 3 turns
    eps = math.radians(SWING_DEG) * math.sin(TWO_PI * H / 20.0)
    turning = 4 * math.radians(SWING_DEG) - eps + (math.pi / 2 - eps) + TWO_PI * TURNS
    assert m["turning_per_metre"] == pytest.approx(turning / m["path_length"], rel=1e-12)
    assert m["wrap_drops_before_arrival"] == 0.0 and m["wrap_rises_before_arrival"] == 0.0
    assert math.isnan(m["closest_obstacle"]) and math.isnan(m["ends_on_start_side"])


def heading_run(theta0, turns, rows=3001, r=3.0):
    """A robot that spins on the spot `turns` times (sign: direction) at 3 m from fig02's target."""
    t = np.arange(rows) * H
    theta = theta0 + TWO_PI * turns * np.arange(rows) / (rows - 1)
    z = np.zeros(rows)
    data = dict(t=t, x=12.0 + r + z, y=12.0 + z, u=z, v=z, theta=wrap_angle(theta), omega=z,
                FR=0.1 + z, FL=0.1 + z)
    return pd.DataFrame({c: data[c] for c in COLUMNS})


@pytest.mark.parametrize("turns, drops, rises, direction", [(2.5, 2, 0, 1.0), (-2.5, 0, 3, -1.0),
                                                            (1.2, 1, 0, 1.0), (-0.01, 0, 0, 0.0)])
def test_first_turn_and_wraps_of_a_spinning_robot(fig02, turns, drops, rises, direction):
    # theta(0) = 0.3 rad: counter-clockwise it wraps at 2 pi, 4 pi ...; clockwise at 0, -2 pi, -4 pi ...
    m = km.metrics(heading_run(0.3, turns), fig02, KELLY_SETTINGS)
    assert math.isnan(m["arrival_time"]) and math.isnan(m["turns_after_arrival"])
    assert m["wrap_drops_before_arrival"] == drops and m["wrap_rises_before_arrival"] == rises
    assert m["initial_turn_direction"] == direction
    assert m["heading_range_before_arrival_deg"] == pytest.approx(abs(turns) * 360.0, rel=1e-12)
    assert m["path_length"] == 0.0 and math.isnan(m["turning_per_metre"])
    assert math.isnan(m["bend_onset_time"]) and math.isnan(m["bend_direction"])
    assert m["steering_effort_before_arrival"] == 0.0
    for k in ("max_distance_after_arrival", "orbit_radius", "orbit_radius_cv", "thrust_peak_ratio_before_after"):
        assert math.isnan(m[k])


def test_wraps_count_only_before_arrival(fig02):
    run = heading_run(0.3, 2.5, r=0.4)              # inside the arrival radius from the start
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["arrival_time"] == 0.0
    # an arrival at row 0 leaves nothing before it: the whole run is taken instead
    assert m["wrap_drops_before_arrival"] == 2.0
    run.loc[:, "x"] = np.where(np.arange(len(run)) < 1500, 15.0, 12.4)   # arrives half-way
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["arrival_time"] == pytest.approx(1500 * H)
    assert m["wrap_drops_before_arrival"] == 1.0     # theta = 0.3 + 2.5 turns x t/30 passes 2 pi at 11.6 s


def test_a_bend_at_the_first_row_does_not_end_the_approach(fig02):
    """Fans that disagree from row 0 turn the robot at once: the approach runs on to the arrival."""
    run = heading_run(0.3, 1.0)
    run.loc[:, "FR"] = 0.2                          # |F_R - F_L| = 0.1 > 0.1 alpha from row 0
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["bend_onset_time"] == 0.0
    assert m["heading_range_on_approach_deg"] == pytest.approx(m["heading_range_before_arrival_deg"], rel=1e-12)
    run.loc[run.index[:10], "FR"] = run["FL"].iloc[0]   # now the fans agree for 10 rows first
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["bend_onset_time"] == pytest.approx(10 * H)
    assert m["heading_range_on_approach_deg"] == pytest.approx(
        math.degrees(km.value_range(km.unwrapped(run["theta"].to_numpy()[:10]))), rel=1e-12)


def test_obstacle_metrics_of_a_row_and_of_one_obstacle(fig02):
    run = orbit_run(fig02)
    row = (Source((6.0, 0.0), Cr=3.0, lr=0.5), Source((0.0, 6.0), Cr=3.0, lr=0.5))
    setup = replace(fig02, obstacles=row)
    m = km.metrics(run, setup, KELLY_SETTINGS)
    # the way in along y = x passes (3, 3), 3 sqrt 2 from either obstacle
    assert m["closest_obstacle"] == pytest.approx(3 * math.sqrt(2), rel=1e-6)
    assert m["ends_on_start_side"] == 0.0           # from below the line x + y = 6 to round (12, 12)
    back = run.copy()
    back.loc[back.index[-1], ["x", "y"]] = (1.0, 2.0)
    assert km.metrics(back, setup, KELLY_SETTINGS)["ends_on_start_side"] == 1.0
    # the grid passes through both obstacles: the bulge peaks at C_r (plus the other's e^{-6 sqrt 2/l_r})
    assert m["bulge_height"] == pytest.approx(3.0 * (1 + math.exp(-6 * math.sqrt(2) / 0.5)), rel=1e-9)
    # each bulge is the disc where 3 e^{-d/0.5} > 0.1: radius 0.5 ln 30
    disc = math.pi * (0.5 * math.log(30.0)) ** 2
    assert m["bulge_area"] == pytest.approx(2 * disc, rel=0.02)
    one = km.metrics(run, replace(fig02, obstacles=row[:1]), dict(KELLY_SETTINGS, bulge_level=1.0))
    assert math.isnan(one["ends_on_start_side"]) and math.isnan(one["barrier_crossings"])
    assert one["bulge_area"] == pytest.approx(math.pi * (0.5 * math.log(3.0)) ** 2, rel=0.05)


def test_plot_extent_holds_the_sources_and_the_run(fig02):
    setup = replace(fig02, start=(1.0, -2.0), target=Source((16.0, 5.0), Ca=4.0, la=5.0),
                    obstacles=(Source((14.0, -3.0), Cr=1.0, lr=0.5),))
    assert km.plot_extent(setup) == (-1.0, 18.0, -5.0, 7.0)
    run = pd.DataFrame({"x": [3.0, 20.0], "y": [0.0, 30.0]})     # x within the sources' range at one end
    assert km.plot_extent(setup, run, margin=1.0) == (0.0, 21.0, -4.0, 31.0)


def test_bulge_height_shown_of_a_target_and_an_obstacle(fig02):
    """V (eq 4) peaks at the obstacle, C_r - C_a e^{-d/l_a}, and bottoms at the target, -C_a + C_r e^{-d/l_r};
    both are grid points. The graph shows the obstacle's C_r over that span."""
    setup = replace(fig02, obstacles=(Source((6.0, 0.0), Cr=3.0, lr=0.5),))
    m = km.metrics(orbit_run(fig02), setup, KELLY_SETTINGS)
    d = math.dist((6.0, 0.0), (12.0, 12.0))
    top, bottom = 3.0 - 4.0 * math.exp(-d / 5.0), -4.0 + 3.0 * math.exp(-d / 0.5)
    assert m["bulge_height_shown"] == pytest.approx(3.0 / (top - bottom), rel=1e-9)
    assert math.isnan(km.metrics(orbit_run(fig02), fig02, KELLY_SETTINGS)["bulge_height_shown"])


def test_ratios_to_alpha_path_offset_and_turning_over_the_common_window(fig02):
    run = orbit_run(fig02)
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, final_window=PER_TURN * H, common_window=10.0))
    assert m["fan_mismatch_over_alpha"] == pytest.approx(BUMP["A"] / fig02.alpha, rel=1e-14)
    assert m["thrust_spread_final_over_alpha"] == pytest.approx(2 * WOBBLE / fig02.alpha, rel=1e-12)
    assert m["max_path_offset"] == pytest.approx(R_ORBIT, rel=1e-12)
    # the first 10 s (rows 0..1000): half the way in, and the heading's swing up to +20 deg and back
    D = math.dist(fig02.start, fig02.target.position)
    assert m["turning_per_length_common"] == pytest.approx(2 * math.radians(SWING_DEG) / ((D - R_ORBIT) / 2),
                                                           rel=1e-9)
    assert math.isnan(km.metrics(heading_run(0.3, 1.0), fig02, KELLY_SETTINGS)["turning_per_length_common"])


def test_arrival_at_the_second_row_leaves_one_row_before_it(fig02):
    run = heading_run(0.3, 2.5, r=0.4)
    run.loc[0, "x"] = 15.0                           # only row 0 is outside the arrival radius
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["arrival_time"] == pytest.approx(H)
    assert m["heading_range_before_arrival_deg"] == 0.0
    assert m["heading_range_on_approach_deg"] == 0.0   # an arrival at row 1 ends the approach there
    assert m["wrap_drops_before_arrival"] == 0.0


def test_short_windows_keep_two_rows(fig02):
    run = orbit_run(fig02)
    q = np.array(fig02.target.position)
    run.loc[run.index[-1], ["x", "y"]] = q + (0.5, 0.0)          # the last row 0.5 m out
    run.loc[run.index[-3:], "FL"] = [0.5, 0.0, 0.3]              # the left fan jumps at the last rows
    m = km.metrics(run, fig02, dict(KELLY_SETTINGS, settle_time=0.0, orbit_window=H, final_window=H))
    assert m["orbit_radius"] == pytest.approx(0.5 * (R_ORBIT + 0.5), rel=1e-12)     # the last 2 rows
    assert m["thrust_spread_final"] == pytest.approx(0.3, rel=1e-12)               # F_L's, not F_R's


def test_thrust_variation_and_reversals_of_a_run_not_starting_at_zero(fig02):
    run = heading_run(0.3, 0.5, rows=101)
    run["t"] += 7.0                                  # a window cut out of a longer run
    run["FL"] = 0.1 + 0.01 * (-1.0) ** np.arange(101)   # chatter: every step reverses
    run["FR"] = np.linspace(0.1, 0.2, 101)              # a ramp: none does
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["thrust_variation_rate"] == pytest.approx((100 * 0.02 + 0.1) / (2 * 100 * H), rel=1e-12)
    assert m["thrust_reversal_share"] == pytest.approx(0.5, rel=1e-14)


def test_turning_per_metre_of_a_short_path(fig02):
    run = heading_run(0.3, 1.0)
    run["x"] = 15.0 + np.linspace(0.0, 0.5, len(run))   # half a metre while turning once
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["path_length"] == pytest.approx(0.5, rel=1e-12)
    assert m["turning_per_metre"] == pytest.approx(TWO_PI / 0.5, rel=1e-12)
    assert m["turning_per_length_common"] == pytest.approx(TWO_PI / 0.5, rel=1e-12)   # 300 s: all of it


def test_first_turn_is_read_against_the_first_row(fig02):
    run = heading_run(0.3, 0.0)
    run.loc[1:, "theta"] = 0.3 + math.radians(15.0)      # a 15 degree turn in the first step
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["initial_turn_direction"] == 1.0


def test_the_bend_needs_more_than_the_bend_fraction(fig02):
    run = heading_run(0.3, 0.0)
    threshold = KELLY_SETTINGS["bend_fraction"] * fig02.alpha
    run["FR"], run["FL"] = threshold, 0.0                # exactly at the limit: not yet a bend
    assert math.isnan(km.metrics(run, fig02, KELLY_SETTINGS)["bend_onset_time"])
    run.loc[run.index[100:], "FL"] = -1e-9
    m = km.metrics(run, fig02, KELLY_SETTINGS)
    assert m["bend_onset_time"] == pytest.approx(100 * H) and m["bend_direction"] == 1.0
    run.loc[run.index[50], ["FR", "FL"]] = (0.0, threshold * 1.001)
    assert km.metrics(run, fig02, KELLY_SETTINGS)["bend_direction"] == -1.0


def test_which_side_of_a_wall_the_run_ends_on_and_how_often_it_crosses():
    """A wall along x = 6 from (6, 0) to (6, 6); the start (1, 8) is left of it. The path runs down to
    y = 3, right across the wall, back, up to y = 4.5 and right across again, sampled every 0.5 m
    a quarter off x = 6."""
    setup = replace(kelly_setup("fig02"), start=(1.0, 8.0),
                    obstacles=(Source((6.0, 0.0), Cr=3.0, lr=0.4), Source((6.0, 6.0), Cr=3.0, lr=0.3)))
    legs = [(np.linspace(1.0, 2.25, 7), np.linspace(8.0, 3.0, 7)), (np.arange(2.25, 7.3, 0.5), 3.0),
            (np.arange(7.25, 5.2, -0.5), 3.0), (5.25, np.linspace(3.0, 4.5, 4)), (np.arange(5.25, 8.3, 0.5), 4.5)]
    xs = np.concatenate([np.broadcast_arrays(a, b)[0] for a, b in legs])
    ys = np.concatenate([np.broadcast_arrays(a, b)[1] for a, b in legs])
    rows = len(xs)
    z = np.zeros(rows)
    data = dict(t=np.arange(rows) * H, x=xs, y=ys, u=z, v=z, theta=z, omega=z, FR=z + 0.1, FL=z + 0.1)
    run = pd.DataFrame({c: data[c] for c in COLUMNS})
    m = km.metrics(run, setup, KELLY_SETTINGS)
    assert m["ends_on_start_side"] == 0.0            # it ends at x = 8.25, right of the wall
    assert m["barrier_crossings"] == 3.0
    clear = [math.hypot(0.25, 3.0), math.hypot(0.25, 1.5)]   # from (6 -+ 0.25, 3) and (6 -+ 0.25, 4.5)
    assert m["closest_obstacle"] == pytest.approx(min(clear), rel=1e-12)
    assert m["closest_obstacle_over_lr"] == pytest.approx(min(clear[0] / 0.4, clear[1] / 0.3), rel=1e-12)
    run.loc[run.index[-1], "x"] = 4.0
    assert km.metrics(run, setup, KELLY_SETTINGS)["ends_on_start_side"] == 1.0
    # the same path against a wall along y = 5: the start is above it, the end (x = 4, y = 4.5) below
    across = replace(setup, obstacles=(Source((0.0, 5.0), Cr=3.0, lr=0.4), Source((9.0, 5.0), Cr=3.0, lr=0.3)))
    m = km.metrics(run, across, KELLY_SETTINGS)
    assert m["ends_on_start_side"] == 0.0 and m["barrier_crossings"] == 1.0


# =====================================================================================================
# varp.mvarp.metrics on S^2
# =====================================================================================================

def as_run(X, V=None, first_step=0):
    X = np.asarray(X, dtype=float)
    V = np.zeros_like(X) if V is None else np.asarray(V, dtype=float)
    cols = {"step": first_step + np.arange(len(X)), "t": 0.01 * np.arange(len(X))}
    cols.update({f"x{i + 1}": X[:, i] for i in range(X.shape[1])})
    cols.update({f"v{i + 1}": V[:, i] for i in range(X.shape[1])})
    return pd.DataFrame(cols)


def frame_at(p):
    """A positively oriented orthonormal frame (e1, e2) of T_p S^2: e1 x e2 = p (outward)."""
    p = np.asarray(p, dtype=float)
    a = np.array([1.0, 0.0, 0.0]) if abs(p[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = a - (a @ p) * p
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(p, e1)


CENTRE = latlon_to_point(35.0, -70.0)


def small_circle_round(p, rho, turns, n=3001, clockwise=False):
    """The circle of geodesic radius rho round p, counter-clockwise seen from outside unless
    `clockwise`, with unit velocities."""
    e1, e2 = frame_at(p)
    sgn = -1.0 if clockwise else 1.0
    phi = sgn * TWO_PI * turns * np.linspace(0.0, 1.0, n)
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    X = math.cos(rho) * p + math.sin(rho) * (c * e1 + s * e2)
    V = sgn * (-s * e1 + c * e2)
    return as_run(X, V)


def great_circle_arc(a, b, n=1001):
    """The shorter great-circle arc from a to b in n rows, with unit velocities along it, and its length."""
    a = np.asarray(a, dtype=float)
    w = S2.log(a, b)
    L = float(np.linalg.norm(w))
    e = w / L
    s = np.linspace(0.0, L, n)[:, None]
    X = np.cos(s) * a + np.sin(s) * e
    V = -np.sin(s) * a + np.cos(s) * e
    return as_run(X, V), L


def test_distance_to_on_the_sphere_and_in_the_plane():
    run, L = great_circle_arc(latlon_to_point(10, 10), latlon_to_point(-20, 50), n=11)
    d = sm.distance_to(run, latlon_to_point(10, 10))
    np.testing.assert_allclose(d, np.linspace(0.0, L, 11), rtol=0, atol=1e-14)
    plane = as_run([[0.0, 0.0], [3.0, 4.0]])
    assert sm.distance_to(plane, [0.0, 0.0], Euclidean(2)).tolist() == [0.0, 5.0]


def test_arrival_capture_and_closest_are_step_numbers_not_row_numbers():
    run = great_circle_arc(latlon_to_point(0, 0), latlon_to_point(0, 90), n=91)[0]
    run["step"] += 100                               # rows 0..90 are steps 100..190
    q = latlon_to_point(0, 45)
    r = math.radians(5.5)
    assert sm.first_arrival(run, q, r) == 140
    assert sm.capture_step(run, latlon_to_point(0, 90), r) == 185
    assert sm.capture_step(run, q, 4.0) == 100
    assert sm.capture_step(run, q, r) is None
    assert sm.closest_approach(run, q) == (pytest.approx(0.0, abs=1e-15), 145)
    d, at = sm.closest_approach(run, q, start=170)
    assert d == pytest.approx(math.radians(25)) and at == 170
    with pytest.raises(ValueError, match="past the last step"):
        sm.closest_approach(run, q, start=191)
    assert sm.fraction_near(run, q, r, start=140) == pytest.approx(11 / 51)
    assert math.isnan(sm.fraction_near(run, q, r, start=500))
    assert sm.orbit_radius(run, q, start=180) == pytest.approx(math.radians(40))
    assert math.isnan(sm.orbit_radius(run, q, start=500))


@pytest.mark.parametrize("turns", [1, 2, 5])
@pytest.mark.parametrize("clockwise", [False, True])
def test_winding_round_any_point_has_the_orientation_seen_from_outside(turns, clockwise):
    run = small_circle_round(CENTRE, 0.2, turns, clockwise=clockwise)
    assert sm.winding(run, CENTRE) == pytest.approx(-turns if clockwise else turns, abs=1e-9)
    # a point outside the loop gets no turn
    assert sm.winding(run, latlon_to_point(0.0, 0.0)) == pytest.approx(0.0, abs=1e-9)
    half = len(run) // 2
    assert sm.winding(run, CENTRE, start=half) == pytest.approx((-1 if clockwise else 1) * turns / 2, abs=1e-9)


def test_path_length_of_a_great_circle_arc_and_a_small_circle():
    run, L = great_circle_arc(latlon_to_point(-30, 15), latlon_to_point(40, 100))
    assert L == pytest.approx(float(S2.dist(latlon_to_point(-30, 15), latlon_to_point(40, 100))), rel=1e-15)
    assert sm.path_length(run) == pytest.approx(L, rel=1e-13)
    rho = 0.35
    loop = small_circle_round(CENTRE, rho, 2, n=8001)
    chord = 2 * math.asin(math.sin(rho) * math.sin(math.pi * 2 / 8000))   # geodesic chord of one step
    assert sm.path_length(loop) == pytest.approx(8000 * chord, rel=1e-12)
    assert sm.path_length(loop.iloc[:1]) == 0.0


@pytest.mark.parametrize("rho", [0.1, 0.5, 1.2])
@pytest.mark.parametrize("clockwise", [False, True])
def test_turning_of_a_small_circle_is_geodesic_curvature_times_length(rho, clockwise):
    turns = 2
    run = small_circle_round(CENTRE, rho, turns, n=6001, clockwise=clockwise)
    kappa, length = 1.0 / math.tan(rho), TWO_PI * turns * math.sin(rho)
    signed = sm.signed_turning(run)
    assert signed.shape == (6000,)
    # the centre is on the left of a counter-clockwise loop: a left (+) turn of kappa ds every step
    assert signed.sum() == pytest.approx((-1 if clockwise else 1) * kappa * length, rel=1e-6)
    np.testing.assert_allclose(signed, signed[0], rtol=1e-9)
    assert sm.total_turning(run) == pytest.approx(kappa * length, rel=1e-6)
    assert sm.total_turning(run, start=3000) == pytest.approx(kappa * length / 2, rel=1e-6)


def test_a_great_circle_does_not_turn():
    run, L = great_circle_arc(latlon_to_point(-30, 15), latlon_to_point(40, 100))
    assert sm.total_turning(run) == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(sm.signed_turning(run), 0.0, atol=1e-7)
    # a zero velocity is skipped, not counted as a turn
    still = run.copy()
    still.loc[5:10, ["v1", "v2", "v3"]] = 0.0
    assert sm.total_turning(still) == pytest.approx(0.0, abs=1e-6)
    assert sm.total_turning(run.iloc[:1]) == 0.0 and sm.signed_turning(run.iloc[:1]).size == 0


def test_visits_count_separate_entries():
    out = great_circle_arc(latlon_to_point(0, 0), latlon_to_point(0, 90), n=91)[0]
    back = out.iloc[::-1]
    there_and_back = pd.concat([out, back, out], ignore_index=True)
    q, r = latlon_to_point(0, 45), math.radians(5)
    assert sm.visits(there_and_back, q, r) == 3
    assert sm.visits(out, q, r) == 1
    assert sm.visits(out, latlon_to_point(0, 0), r) == 1            # a start inside counts once
    assert sm.visits(out, latlon_to_point(0, 0), math.radians(0.5)) == 1   # ... also when it leaves at once
    assert sm.visits(pd.concat([back, out], ignore_index=True), latlon_to_point(0, 0), r) == 1
    assert sm.visits(pd.concat([out, back], ignore_index=True), latlon_to_point(0, 0), r) == 2
    assert sm.visits(out, latlon_to_point(60, 45), r) == 0
    assert sm.visits(out.iloc[:0], q, r) == 0


def test_geodesic_offset_sign_and_value_on_a_tilted_great_circle():
    a, b = latlon_to_point(10, -40), latlon_to_point(-25, 30)
    n = np.cross(a, b)
    n /= np.linalg.norm(n)
    # points at offset delta from the great circle: left of a -> b is the side of a x b
    mid = S2.exp(a, 0.3 * S2.log(a, b))
    deltas = np.array([-0.4, -0.1, 0.0, 0.2, 0.7])
    X = np.cos(deltas)[:, None] * mid + np.sin(deltas)[:, None] * n
    np.testing.assert_allclose(sm.geodesic_offset(as_run(X), a, b), deltas, rtol=0, atol=1e-14)
    np.testing.assert_allclose(sm.geodesic_offset(as_run(X), b, a), -deltas, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="antipodal"):
        sm.geodesic_offset(as_run(X), a, -a)


def test_barrier_crossings_of_a_zig_zag():
    a, b = latlon_to_point(-10, 20), latlon_to_point(10, 20)   # an arc on the meridian lon 20
    lon = np.concatenate([np.linspace(0, 40, 41), np.linspace(40, 0, 41)[1:], np.linspace(0, 40, 41)[1:]])
    for lat, expected in ((0.0, 3), (9.0, 3), (-9.5, 3), (11.0, 0), (-30.0, 0)):
        X = latlon_to_point(np.full_like(lon, lat), lon)
        assert sm.barrier_crossings(as_run(X), a, b) == expected, lat
    # crossing the great circle on the far side of the sphere is not crossing the arc
    far = latlon_to_point(np.zeros(41), np.linspace(180, 220, 41))
    assert sm.barrier_crossings(as_run(far), a, b) == 0
    assert sm.barrier_crossings(as_run(latlon_to_point([0, 0], [0, 15])), a, b) == 0


def test_a_barrier_crossing_through_a_sample_on_the_arc_counts_once():
    """The arc on the prime meridian, the path sampled at whole degrees of longitude: the sample at
    lon 0 lies exactly on the great circle (x2 = 0), so through it is one crossing, onto it and back none."""
    a, b = latlon_to_point(-5, 0), latlon_to_point(5, 0)

    def lat0(lon):
        return as_run(latlon_to_point(np.zeros(len(lon)), np.array(lon, dtype=float)))

    assert sm.barrier_crossings(lat0([-2, -1, 0, 1, 2]), a, b) == 1
    assert sm.barrier_crossings(lat0([-2, -1, 0, 0, 1]), a, b) == 1
    assert sm.barrier_crossings(lat0([-2, -1, 0, -1]), a, b) == 0
    north = as_run(latlon_to_point(np.full(3, 20.0), np.array([-1.0, 0.0, 1.0])))   # past the arc's end
    assert sm.barrier_crossings(north, a, b) == 0

def test_coverage_counts_cells():
    one = as_run(np.tile(latlon_to_point(30, 30), (50, 1)))
    assert sm.coverage(one) == pytest.approx(1 / 648)
    lon = np.linspace(-179.9, 179.9, 3600)
    equator = as_run(latlon_to_point(np.full_like(lon, 1.0), lon))   # one band, every sector
    assert sm.coverage(equator) == pytest.approx(36 / 648)
    assert sm.coverage(equator, n_bands=2, n_sectors=4) == pytest.approx(4 / 8)
    meridian = as_run(latlon_to_point(np.linspace(-89.9, 89.9, 3000), np.full(3000, 5.0)))
    assert sm.coverage(meridian) == pytest.approx(18 / 648)       # every band, one sector
    # cells are equal in area: bands of equal height in x3 (Archimedes)
    assert sm.coverage(as_run(latlon_to_point([math.degrees(math.asin(0.95))], [0.0])), n_bands=2,
                       n_sectors=1) == 0.5


def test_radius_boundaries_are_inclusive():
    """Within means d <= radius: a radius equal to a row's distance takes that row."""
    run = great_circle_arc(latlon_to_point(0, 0), latlon_to_point(0, 90), n=91)[0]
    q = latlon_to_point(0, 45)
    d = sm.distance_to(run, q)
    r = float(d[40])                                   # 5 degrees, to the last bit
    assert sm.first_arrival(run, q, r) == 40
    assert sm.capture_step(run, latlon_to_point(0, 90), float(sm.distance_to(run, latlon_to_point(0, 90))[80])) == 80
    assert sm.fraction_near(run, q, r) == pytest.approx(np.count_nonzero(d <= r) / 91)
    assert sm.visits(run.iloc[:41], q, r) == 1         # the last row sits on the ball's edge


def test_distances_in_the_plane_use_the_manifold_given():
    """Every distance-based measure takes the manifold: here R^2, where the default (the circle S^1
    of a 2-column run) would refuse these points."""
    E2 = Euclidean(2)
    x = np.linspace(0.0, 10.0, 11)
    run = as_run(np.stack([x, np.zeros_like(x)], axis=1), np.tile([1.0, 0.0], (11, 1)))
    q = [4.0, 3.0]
    assert sm.distance_to(run, q, E2)[4] == 3.0 and sm.distance_to(run, q, E2)[0] == 5.0
    assert sm.first_arrival(run, q, 3.5, manifold=E2) == 3          # (3, 0) is sqrt 10 < 3.5 away
    assert sm.capture_step(run, [10.0, 0.0], 2.0, manifold=E2) == 8
    assert sm.closest_approach(run, q, manifold=E2) == (3.0, 4)
    assert sm.fraction_near(run, q, 3.5, manifold=E2) == pytest.approx(3 / 11)
    assert sm.orbit_radius(run, q, start=4, manifold=E2) == pytest.approx(math.hypot(3.0, 3.0))
    assert sm.visits(run, q, 3.5, manifold=E2) == 1
    assert sm.path_length(run, manifold=E2) == 10.0
    assert sm.total_turning(run, manifold=E2) == 0.0
    np.testing.assert_array_equal(sm.signed_turning(run, manifold=E2), np.zeros(10))
    with pytest.raises(ValueError, match="not on"):
        sm.distance_to(run, q)


def test_a_two_column_run_defaults_to_the_circle():
    phi = np.linspace(0.0, math.pi, 7)
    run = as_run(np.stack([np.cos(phi), np.sin(phi)], axis=1))
    np.testing.assert_allclose(sm.distance_to(run, [1.0, 0.0]), phi, rtol=0, atol=1e-15)
    assert sm.path_length(run) == pytest.approx(math.pi, rel=1e-14)
    with pytest.raises(ValueError, match="no default sphere"):
        sm.distance_to(as_run(np.ones((3, 1))), [1.0])
    with pytest.raises(ValueError, match="manifold must be"):
        sm.distance_to(run, [1.0, 0.0], manifold="S1")


def test_run_columns_are_checked():
    run = small_circle_round(CENTRE, 0.1, 1, n=5)
    for dropped in ("x1", "v1", "v3"):
        with pytest.raises(ValueError, match="columns x1..xk"):
            sm.positions(run.drop(columns=dropped))
    with pytest.raises(ValueError, match="pandas DataFrame"):
        sm.positions(run.to_numpy())
    assert sm.positions(run).shape == sm.velocities(run).shape == (5, 3)
    np.testing.assert_array_equal(sm.velocities(run), run[["v1", "v2", "v3"]].to_numpy())


def test_winding_round_a_coordinate_axis_and_of_short_runs():
    """Round the point (1, 0, 0) itself the first candidate of the frame, e_1 projected, vanishes."""
    p = latlon_to_point(0.0, 0.0)
    run = small_circle_round(p, 0.3, 3)
    assert sm.winding(run, p) == pytest.approx(3.0, abs=1e-9)
    assert sm.winding(run.iloc[:1], p) == 0.0
    quarter = small_circle_round(p, 0.3, 0.25, n=2)  # two rows a quarter turn apart
    assert sm.winding(quarter, p) == pytest.approx(0.25, abs=1e-12)
    # a row exactly at the point has no direction and is skipped: from 0.6 pi to 1.4 pi round p is
    # +0.4 turn, while an angle 0 counted for it would make the second step unwrap the other way
    e1, e2 = frame_at(p)
    ends = [math.cos(0.3) * p + math.sin(0.3) * (math.cos(a) * e1 + math.sin(a) * e2)
            for a in (0.6 * math.pi, 1.4 * math.pi)]
    assert sm.winding(as_run(np.stack(ends)), p) == pytest.approx(0.4, abs=1e-12)
    assert sm.winding(as_run(np.stack([ends[0], p, ends[1]])), p) == pytest.approx(0.4, abs=1e-12)


def test_turning_of_a_single_step():
    run = small_circle_round(CENTRE, 0.5, 1, n=401)
    two = run.iloc[:2]
    assert sm.total_turning(two) == pytest.approx(sm.total_turning(run) / 400, rel=1e-9)
    assert sm.signed_turning(two).shape == (1,)
    assert sm.signed_turning(two)[0] == pytest.approx(sm.total_turning(run) / 400, rel=1e-9)
    with pytest.raises(ValueError, match="2-dimensional"):
        sm.signed_turning(as_run(np.eye(4)[:2]), manifold=Sphere(3))


def test_barrier_crossings_where_the_steps_straddle_the_arc_unevenly():
    """Steps from lon 19.3 to 20.3 deg: the crossing point is found by interpolation, 70 % along."""
    a, b = latlon_to_point(-10, 20), latlon_to_point(10, 20)
    lon = np.arange(0.3, 40.0, 1.0)
    for lat, expected in ((9.9, 1), (10.1, 0), (-9.9, 1), (0.0, 1)):
        assert sm.barrier_crossings(as_run(latlon_to_point(np.full_like(lon, lat), lon)), a, b) == expected, lat
    with pytest.raises(ValueError, match="fix no arc"):
        sm.barrier_crossings(as_run(latlon_to_point(np.zeros(3), lon[:3])), a, a)


def test_coverage_cells_at_the_pole_and_the_date_line():
    """x3 = 1 and lon = 180 degrees are the top band's and the last sector's far edges: same cells."""
    date_line = as_run(np.stack([[-1.0, 0.0, 0.0], latlon_to_point(0.5, 179.5)]))
    assert sm.coverage(date_line) == pytest.approx(1 / 648)
    top = as_run(np.stack([[0.0, 0.0, 1.0], latlon_to_point(89.0, 0.5)]))      # the pole's longitude is 0
    assert sm.coverage(top) == pytest.approx(1 / 648)


# --- varp.mvarp.metrics.metrics: along the equator to the target, then N turns round it --------------

SPHERE_STATED = dict(arrival_radius=0.1, capture_radius=0.2, visit_radius=0.5, common_steps=500,
                     obstacle_near_factor=2.0)
SPHERE_SETTINGS = {**read_settings(SETTINGS, "sphere"), **SPHERE_STATED}
RHO, N_IN, S2_PER_TURN, S2_TURNS = 0.05, 450, 400, 2


def sphere_orbit_run():
    """fig15a's start (0, 0) and target (0, 45): N_IN rows east along the equator to RHO short of the
    target, then S2_TURNS counter-clockwise turns round it at radius RHO (from its west point, so
    first south), with unit velocities."""
    lon = (45.0 - math.degrees(RHO)) * np.arange(N_IN) / N_IN
    X_in = latlon_to_point(np.zeros(N_IN), lon)
    V_in = np.stack([-np.sin(np.radians(lon)), np.cos(np.radians(lon)), np.zeros(N_IN)], axis=1)
    q = latlon_to_point(0.0, 45.0)
    east, north = np.array([-math.sin(math.pi / 4), math.cos(math.pi / 4), 0.0]), np.array([0.0, 0.0, 1.0])
    phi = math.pi + TWO_PI * np.arange(S2_PER_TURN * S2_TURNS + 1) / S2_PER_TURN
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    X = math.cos(RHO) * q + math.sin(RHO) * (c * east + s * north)
    V = -s * east + c * north
    return as_run(np.vstack([X_in, X]), np.vstack([V_in, V]))


def test_sphere_metrics_of_an_approach_and_an_orbit():
    setup = sphere_setup("fig15a")
    run = sphere_orbit_run()
    m = sm.metrics(run, setup, SPHERE_SETTINGS)
    rows = len(run)
    last = rows - 1
    step_deg = (45.0 - math.degrees(RHO)) / N_IN
    # on the way in d(n) = 45 deg - n step_deg
    arrival = math.ceil((45.0 - math.degrees(0.1)) / step_deg)
    capture = math.ceil((45.0 - math.degrees(0.2)) / step_deg)
    assert m["min_target_distance"] == pytest.approx(RHO, rel=1e-12)
    assert m["arrival_step"] == arrival and m["captured"] == 1.0
    assert m["orbit_radius"] == pytest.approx(RHO, rel=1e-12)            # most rows from capture are on the orbit
    assert m["fraction_near"] == pytest.approx((N_IN - capture + rows - N_IN) / rows)
    assert m["median_distance_second_half"] == pytest.approx(RHO, rel=1e-12)
    assert m["visits"] == 1.0 and m["visit_rate"] == pytest.approx(1000 / last)
    # cells: the equator band (x3 = 0 is band 9) in the sectors of lon 0-10 ... 40-50, and the orbit's
    # southern half in band 8, sector 40-50
    assert m["coverage"] == pytest.approx(6 / 648)
    assert m["max_offset_before_arrival_deg"] == pytest.approx(0.0, abs=1e-12)
    assert m["max_path_offset"] == pytest.approx(math.degrees(RHO), rel=1e-12)
    assert m["turns_after_arrival"] == pytest.approx(S2_TURNS, abs=1e-9)
    assert m["turn_rate_after_arrival"] == pytest.approx(S2_TURNS / ((last - arrival) * setup.h), rel=1e-9)
    half = last // 2
    assert m["winding_second_half"] == pytest.approx(S2_TURNS * (last - half) / (S2_PER_TURN * S2_TURNS), abs=1e-9)
    # turning: a right angle onto the orbit (east to south), then kappa ds a step, 2 pi N cos(RHO) in all
    orbit = TWO_PI * S2_TURNS * math.cos(RHO)
    per_step = orbit / (S2_PER_TURN * S2_TURNS)
    t_total = rows * setup.h
    assert m["turning_rate"] == pytest.approx((math.pi / 2 + orbit) / t_total, rel=1e-6)
    assert m["turning_roughness"] == pytest.approx((math.pi / 2 + math.pi / 2 + per_step) / t_total, rel=1e-6)
    # the first 500 steps: the way in (pi/4 - RHO), the corner and 50 steps of the orbit
    chord = 2 * math.asin(math.sin(RHO) * math.sin(math.pi / S2_PER_TURN))
    assert m["turning_per_length_common"] == pytest.approx((math.pi / 2 + 50 * per_step)
                                                           / (math.pi / 4 - RHO + 50 * chord), rel=1e-6)
    for k in ("closest_obstacle", "closest_obstacle_over_lr", "offset_until_near_obstacle_deg",
              "max_offset_before_arrival_over_lr", "barrier_crossings"):
        assert math.isnan(m[k])


def test_sphere_metrics_that_never_arrive():
    setup = sphere_setup("fig15a")
    lon = np.linspace(0.0, 10.0, 601)                  # stops 35 degrees short, farther than visit_radius
    east = np.stack([-np.sin(np.radians(lon)), np.cos(np.radians(lon)), np.zeros_like(lon)], axis=1)
    run = as_run(latlon_to_point(np.zeros_like(lon), lon), east)
    m = sm.metrics(run, setup, SPHERE_SETTINGS)
    assert math.isnan(m["arrival_step"]) and m["captured"] == 0.0 and math.isnan(m["orbit_radius"])
    assert math.isnan(m["turns_after_arrival"]) and math.isnan(m["turn_rate_after_arrival"])
    assert math.isnan(m["turns_after_arrival"])
    assert m["visits"] == 0.0 and m["fraction_near"] == 0.0
    assert m["max_offset_before_arrival_deg"] == pytest.approx(0.0, abs=1e-12)


def five_rows():
    """(lat, lon) = (0, 0), (1, 10), (2, 20), (3, 44), (6, 45): arrives (within 0.1 rad of (0, 45)) at
    row 3, and the geodesic offset from the equator (the great circle start -> target) is the latitude."""
    return as_run(latlon_to_point([0.0, 1.0, 2.0, 3.0, 6.0], [0.0, 10.0, 20.0, 44.0, 45.0]))


def test_sphere_metrics_of_five_rows():
    base = sphere_setup("fig20a")
    settings = dict(SPHERE_SETTINGS, common_steps=4)
    run = five_rows()
    q = latlon_to_point(0.0, 45.0)
    d = sm.distance_to(run, q)
    # near the first obstacle (within 2 x the smallest l_r, 0.2 rad) from row 1 on
    obstacles = (Source(tuple(latlon_to_point(2.0, 21.0)), Cr=4.0, lr=0.1),
                 Source(tuple(latlon_to_point(-30.0, 90.0)), Cr=4.0, lr=0.12))
    setup = replace(base, obstacles=obstacles)
    m = sm.metrics(run, setup, settings)
    assert m["arrival_step"] == 3 and m["captured"] == 1.0
    assert m["orbit_radius"] == pytest.approx(0.5 * (d[3] + d[4]), rel=1e-12)     # the median from row 3
    assert m["max_offset_before_arrival_deg"] == pytest.approx(3.0, rel=1e-12)
    assert m["max_path_offset"] == pytest.approx(6.0, rel=1e-12)
    assert m["max_offset_before_arrival_over_lr"] == pytest.approx(math.radians(3.0) / 0.1, rel=1e-12)
    assert m["offset_until_near_obstacle_deg"] == pytest.approx(1.0, rel=1e-12)
    # the winding after arrival is the turn from the direction q -> row 3 to q -> row 4 only
    assert m["turns_after_arrival"] == pytest.approx(abs(sm.winding(run.iloc[3:], q)), abs=1e-15)
    assert m["turns_after_arrival"] != pytest.approx(abs(sm.winding(run, q)), abs=1e-3)
    assert math.isnan(m["barrier_crossings"])            # two obstacles are no barrier
    # never near the first obstacle: the offset over the whole run
    far = replace(base, obstacles=obstacles[::-1])
    assert sm.metrics(run, far, settings)["offset_until_near_obstacle_deg"] == pytest.approx(6.0, rel=1e-12)
    # visits per 1000 steps, for a run of a single step
    two = as_run(np.stack([q, latlon_to_point(1.0, 45.0)]))
    assert sm.metrics(two, setup, dict(settings, common_steps=1))["visit_rate"] == pytest.approx(1000.0)


def test_sphere_metrics_of_an_agent_at_rest():
    run = as_run(np.tile(latlon_to_point(0.0, 20.0), (601, 1)))
    m = sm.metrics(run, sphere_setup("fig15a"), SPHERE_SETTINGS)
    assert math.isnan(m["turning_per_length_common"])   # no length to turn along
    assert m["turning_rate"] == 0.0 and m["coverage"] == pytest.approx(1 / 648)


def test_the_barrier_arc_joins_the_southern_and_the_northern_obstacle():
    """Obstacles at (0, 20), (-5, 50), (5, 60): the arc from (-5, 50) to (5, 60) is never crossed; an arc
    taking the first obstacle's longitude for either end would cross the equator at lon 35 or 40."""
    base = sphere_setup("fig20a")
    lats, lons = [0.0, -5.0, 5.0], [20.0, 50.0, 60.0]
    obstacles = tuple(Source(tuple(latlon_to_point(a, b)), Cr=4.0, lr=0.1) for a, b in zip(lats, lons))
    setup = replace(base, obstacles=obstacles, row={**base.row, "obstacle_lat": lats, "obstacle_lon": lons})
    assert sm.metrics(sphere_orbit_run(), setup, SPHERE_SETTINGS)["barrier_crossings"] == 0.0


def test_sphere_metrics_of_a_run_shorter_than_the_common_window():
    """A panel shortened by a steps override (300 rows < common_steps + 1): the window is the run (it
    used to take positions[:500] against positions[1:501], arrays of 300 and 299 rows)."""
    m = sm.metrics(sphere_orbit_run().iloc[:300], sphere_setup("fig15a"), SPHERE_SETTINGS)
    assert math.isnan(m["arrival_step"])               # no arrival in 300 rows, but no error either
    assert m["turning_per_length_common"] == pytest.approx(0.0, abs=1e-9)   # the way in is a great circle
    # rows 400-700: the last 50 steps of the way in, the corner and 250 steps of the orbit, all counted
    late = sphere_orbit_run().iloc[400:701].reset_index(drop=True)
    late["step"] = np.arange(len(late))                # a run of its own, from step 0 as simulate's
    m = sm.metrics(late, sphere_setup("fig15a"), SPHERE_SETTINGS)
    step = math.radians((45.0 - math.degrees(RHO)) / N_IN)
    per_step = TWO_PI * math.cos(RHO) / S2_PER_TURN
    chord = 2 * math.asin(math.sin(RHO) * math.sin(math.pi / S2_PER_TURN))
    assert m["turning_per_length_common"] == pytest.approx((math.pi / 2 + 250 * per_step) / (50 * step + 250 * chord),
                                                           rel=1e-6)


@pytest.mark.parametrize("lats, crossings", [((-5.0, 0.0, 5.0), 1), ((3.0, 9.0, 6.0), 0)])
def test_sphere_obstacle_metrics_of_a_barrier(lats, crossings):
    """A barrier of three obstacles on the meridian lon 30: across the equator (crossed once on the way
    in), or north of it from lat 3 (passed 3 degrees south of its first, lowest obstacle). The way in
    stays on the equator, the great circle from the start to the target, until it is near the first."""
    base = sphere_setup("fig20a")
    obstacles = tuple(Source(tuple(latlon_to_point(lat, 30.0)), Cr=4.0, lr=lr)
                      for lat, lr in zip(lats, (0.1, 0.07, 0.12)))
    setup = replace(base, obstacles=obstacles, row={**base.row, "obstacle_lat": list(lats),
                                                    "obstacle_lon": [30.0] * 3})
    run = sphere_orbit_run()
    m = sm.metrics(run, setup, SPHERE_SETTINGS)
    assert m["barrier_crossings"] == crossings
    closest = [sm.closest_approach(run, o.position)[0] for o in obstacles]
    # the sample of the way in nearest lon 30 is within a step of it: the equator is |lat| away
    for lat, c in zip(lats, closest):
        assert c == pytest.approx(math.radians(abs(lat)), abs=math.radians(0.1))
    assert m["closest_obstacle"] == pytest.approx(min(closest), rel=1e-12)
    assert m["closest_obstacle_over_lr"] == pytest.approx(min(c / o.lr for c, o in zip(closest, obstacles)),
                                                          rel=1e-12)
    assert m["offset_until_near_obstacle_deg"] == pytest.approx(0.0, abs=1e-12)
    assert m["max_offset_before_arrival_over_lr"] == pytest.approx(0.0, abs=1e-12)


# =====================================================================================================
# varp.swarm.metrics (eqs 1-2 of the paper give the model; P and M are its order parameters)
# =====================================================================================================

def ring(n=24, R=3.0, centre=(5.0, -2.0), speed=2.0, sense=1.0):
    phi = np.linspace(0.0, TWO_PI, n, endpoint=False)
    x = np.stack([np.cos(phi), np.sin(phi)], axis=1) * R + centre
    v = sense * speed * np.stack([-np.sin(phi), np.cos(phi)], axis=1)
    return x, v


def test_order_parameters_of_a_mill_a_flock_and_two_counter_rotating_rings():
    x, v = ring()
    assert float(angular_momentum(x, v)) == pytest.approx(1.0, abs=1e-12)
    assert float(angular_momentum(x, -v)) == pytest.approx(1.0, abs=1e-12)    # |L|: either sense
    assert float(polarisation(v)) == pytest.approx(0.0, abs=1e-12)
    flock = np.tile([0.6, -0.8], (len(x), 1)) * np.linspace(0.5, 2.0, len(x))[:, None]
    assert float(polarisation(flock)) == pytest.approx(1.0, abs=1e-12)
    # one velocity for all: sum r_i x v = (sum r_i) x v = 0 about the centre of mass
    assert float(angular_momentum(x, np.tile([0.6, -0.8], (len(x), 1)))) == pytest.approx(0.0, abs=1e-12)
    # two rings about one centre, same |r||v|, opposite senses: no net rotation
    xi, vi = ring(R=1.0, speed=6.0)
    xo, vo = ring(R=3.0, speed=2.0, sense=-1.0)
    assert float(angular_momentum(np.vstack([xi, xo]), np.vstack([vi, vo]))) == pytest.approx(0.0, abs=1e-12)
    # half the particles stopped: P of the rest, the stopped ones not counted in either sum
    half = flock.copy()
    half[::2] = 0.0
    assert float(polarisation(half)) == pytest.approx(1.0, abs=1e-12)


def test_radius_of_gyration_of_known_points():
    square = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [2.0, 2.0]]) + [7.0, -3.0]
    assert float(wm.radius_of_gyration(square)) == pytest.approx(math.sqrt(2.0), rel=1e-15)
    x, _ = ring(R=3.0)
    assert float(wm.radius_of_gyration(x)) == pytest.approx(3.0, rel=1e-14)
    frames = np.stack([square, 3.0 * square, ring(n=4, R=5.0)[0]])
    np.testing.assert_allclose(wm.radius_of_gyration(frames), [math.sqrt(2), 3 * math.sqrt(2), 5.0], rtol=1e-14)
    line = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [9.0, 0.0]])   # mean 3, deviations -3 -2 -1 6
    assert float(wm.radius_of_gyration(line)) == pytest.approx(math.sqrt(50 / 4), rel=1e-15)


def test_nearest_neighbour_distance_of_lattices():
    a = 0.7
    g = np.arange(5) * a
    square = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    assert wm.nearest_neighbour_distance(square) == pytest.approx(a, rel=1e-14)
    rows = [(i * a + (j % 2) * a / 2, j * a * math.sqrt(3) / 2) for i in range(6) for j in range(6)]
    assert wm.nearest_neighbour_distance(rows) == pytest.approx(a, rel=1e-12)
    # two pairs at 1 and 3 apart, far from each other: the mean of 1, 1, 3, 3
    pairs = [[0.0, 0.0], [1.0, 0.0], [50.0, 0.0], [50.0, 3.0]]
    assert wm.nearest_neighbour_distance(pairs) == pytest.approx(2.0)
    x, _ = ring(n=12, R=2.0)
    assert wm.nearest_neighbour_distance(x) == pytest.approx(2 * 2.0 * math.sin(math.pi / 12), rel=1e-13)


def test_largest_group_fraction():
    chain = [[float(i), 0.0] for i in range(10)] + [[100.0, 0.0], [101.0, 0.0]]
    assert wm.largest_group_fraction(chain, 1.01) == pytest.approx(10 / 12)
    assert wm.largest_group_fraction(chain, 0.99) == pytest.approx(1 / 12)
    assert wm.largest_group_fraction(chain, 1.0) == pytest.approx(1 / 12)    # linked when closer
    assert wm.largest_group_fraction(chain, 99.5) == 1.0


@pytest.mark.parametrize("P, M, nn, group, regime", [
    (0.0, 0.0, 1.0, 0.49, "dispersed"), (1.0, 1.0, 0.0, 0.3, "dispersed"),
    (0.0, 0.0, 1.0, 0.5, "clump"),          # half the swarm together is bound
    (1.0, 1.0, 0.099, 1.0, "collapse"), (1.0, 1.0, 0.1, 1.0, "flock"),
    (0.9, 0.0, 1.0, 1.0, "flock"), (0.89, 0.5, 1.0, 1.0, "mill"), (0.89, 0.49, 1.0, 1.0, "clump"),
    (0.95, 0.99, 0.3, 0.8, "flock"),        # flock is tested before mill
])
def test_classify_applies_the_limits_in_order(P, M, nn, group, regime):
    assert wm.classify(P, M, nn, group, SWARM_LIMITS) == regime


def test_classify_needs_every_limit():
    with pytest.raises(ValueError, match="missing mill_M"):
        wm.classify(0.0, 0.0, 1.0, 1.0, {k: v for k, v in SWARM_LIMITS.items() if k != "mill_M"})
    with pytest.raises(ValueError, match="dispersed_group"):
        wm.classify(0.0, 0.0, 1.0, 1.0, None)


def spinning_ring_run(frames=20, n=16, R=3.0, flock_frames=0, **params):
    """A rigid ring turning about its centre (a perfect mill), its first `flock_frames` frames
    moving as one instead."""
    xs, vs = [], []
    for k in range(frames):
        x, v = ring(n=n, R=R, centre=(1.0, 1.0))
        c, s = math.cos(0.1 * k), math.sin(0.1 * k)
        rot = np.array([[c, -s], [s, c]])
        xs.append((x - 1.0) @ rot.T + 1.0)
        vs.append(v @ rot.T if k >= flock_frames else np.tile([1.0, 0.0], (n, 1)))
    p = dict(alpha=1.0, beta=0.5, Ca=0.5, la=2.0, Cr=1.0, lr=0.5, mass=1.0, h=0.1, record_every=1)
    p.update(params)
    return SwarmRun(t=np.arange(frames) * 0.1, x=np.array(xs), v=np.array(vs), params=p)


def test_summarise_a_perfect_mill():
    R, n = 3.0, 16
    out = wm.summarise(spinning_ring_run(n=n, R=R), SWARM_LIMITS)
    nn = 2 * R * math.sin(math.pi / n)
    assert out["P"] == pytest.approx(0.0, abs=1e-12) and out["M"] == pytest.approx(1.0, abs=1e-12)
    assert out["Rg"] == pytest.approx(R, rel=1e-13) and out["nn"] == pytest.approx(nn, rel=1e-12)
    assert out["nn_over_lr"] == pytest.approx(nn / 0.5, rel=1e-12)
    assert out["group"] == 1.0 and out["regime"] == "mill"
    # linked within 2 l_a: with l_a below half the spacing every particle is alone
    lone = wm.summarise(spinning_ring_run(n=n, R=R, la=0.45 * nn), SWARM_LIMITS)
    assert lone["group"] == pytest.approx(1 / n) and lone["regime"] == "dispersed"
    # no repulsion: l_r counts as infinite, no attraction: one group
    free = wm.summarise(spinning_ring_run(n=n, R=R, Cr=0.0, Ca=0.0, la=1e-3), SWARM_LIMITS)
    assert free["nn_over_lr"] == 0.0 and free["group"] == 1.0 and free["regime"] == "collapse"


def test_summarise_averages_P_and_M_over_the_tail():
    run = spinning_ring_run(frames=20, flock_frames=17)   # the last 3 frames mill
    out = wm.summarise(run, SWARM_LIMITS)                 # tail 0.1: the last 2 frames
    assert out["P"] == pytest.approx(0.0, abs=1e-12) and out["regime"] == "mill"
    out = wm.summarise(run, SWARM_LIMITS, tail=0.25)      # the last 5: 2 flocking, 3 milling
    assert out["P"] == pytest.approx(2 / 5, abs=1e-12)
    assert out["M"] == pytest.approx(3 / 5, abs=1e-12)
    # a tail shorter than a frame still takes one: the last, a mill (the one before it flocks)
    assert wm.summarise(spinning_ring_run(frames=20, flock_frames=19), SWARM_LIMITS, tail=1e-9)["P"] == \
        pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="tail"):
        wm.summarise(run, SWARM_LIMITS, tail=0.0)


def test_diagram_and_scaling_metrics():
    table = pd.DataFrame({"regime": ["dispersed", "mill", "flock", "clump", "dispersed", "mill"],
                          "h_stable": [False, False, False, True, True, True]})
    g = wm.diagram_metrics(table)
    assert g["named_regimes_seen"] == 2.0     # mill and flock; clump and dispersed are not counted
    assert g["catastrophic_bound_fraction"] == pytest.approx(2 / 3)
    assert g["h_stable_bound_fraction"] == pytest.approx(2 / 3)
    assert g["collapse_agreement"] == pytest.approx(3 / 6)     # no collapse: right only where H-stable
    assert g["bound_agreement"] == pytest.approx(3 / 6)        # bound where catastrophic: rows 1, 2, and row 4
    table["regime"] = ["collapse", "collapse", "mill", "dispersed", "dispersed", "dispersed"]
    g = wm.diagram_metrics(table)
    assert g["named_regimes_seen"] == 2.0 and g["collapse_agreement"] == pytest.approx(5 / 6)
    assert g["bound_agreement"] == 1.0
    table["h_stable"] = True
    assert math.isnan(wm.diagram_metrics(table)["catastrophic_bound_fraction"])
    scan = pd.DataFrame({"N": [100, 100, 400, 400], "Rg": [2.0, 2.2, 4.0, 4.4], "nn": [0.5, 0.5, 0.4, 0.4],
                         "group": [1.0, 0.9, 1.0, 1.0]})
    m = wm.scaling_metrics(scan)
    assert m["gamma"] == pytest.approx(0.5, abs=1e-12) and m["Rg_ratio"] == pytest.approx(2.0)
    assert m["nn_ratio"] == pytest.approx(0.8) and m["fixed_density_Rg_ratio"] == 2.0 and m["group"] == 0.9


def test_phase_diagram_marks_h_stability_by_the_model_criterion():
    """Every cell of the diagram is marked by `h_stable` (C l^2 > 1): C = 4, l = 0.4 has C l = 1.6 > 1
    but C l^2 = 0.64 < 1, catastrophic (D'Orsogna et al.)."""
    exp = dict(load_experiments()["phase_diagram"], C=(0.5, 8.0), l=(0.25, 0.4))
    table, _ = swarm_scans.phase_diagram(exp, regime_limits(), cells=2, N=8, steps=4, seeds=[1], workers=1)
    assert table[["C", "l"]].values.tolist() == [[0.5, 0.25], [8.0, 0.25], [0.5, 0.4], [8.0, 0.4]]
    assert table["h_stable"].tolist() == [h_stable(C, l) for C, l in zip(table["C"], table["l"])]
    assert table["h_stable"].tolist() == [False, False, False, True]
    np.testing.assert_allclose(table["C_l2"], [0.03125, 0.5, 0.08, 1.28], rtol=1e-14)
