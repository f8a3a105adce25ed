"""Fleets of Kelly robots (varp.kelly.fleet, section 2.2's multi-vehicle rule): the exact reductions
to one robot and to independent robots, the compiled twin, a mirror symmetry, and bad input."""

import math

import numpy as np
import pytest

from varp.fleets.report import FleetReport
from varp.fleets.setups import fleet_rows, fleet_setup, formation_overrides
from varp.kelly import fleet, simulate
from varp.potentials import Source

T = Source((12.0, 12.0), Ca=4.0, la=5.0)
O = Source((10.0, 8.0), Cr=3.0, lr=0.5)


def test_one_robot_is_kelly_simulate_bit_for_bit():
    one = simulate([T, O], (0.0, 0.0), math.radians(46), 0.2, 40.0)
    for compiled_loop in (False, True):
        run = fleet.simulate([T, O], [(0.0, 0.0)], [math.radians(46)], 0.2, 40.0, Cr_pair=1.0, lr_pair=0.5,
                             compiled_loop=compiled_loop)
        np.testing.assert_array_equal(fleet.agent(run, 0).to_numpy(), one.to_numpy())


def test_without_a_pair_potential_the_robots_are_independent_runs():
    starts, th = [(0.0, 0.0), (1.0, -1.0), (-1.0, 1.0)], [0.8, 0.7, 0.9]
    run = fleet.simulate([T, O], starts, th, 0.2, 40.0, Cr_pair=0.0, lr_pair=0.5)
    for i in range(3):
        alone = simulate([T, O], starts[i], th[i], 0.2, 40.0)
        np.testing.assert_array_equal(fleet.agent(run, i).to_numpy(), alone.to_numpy())


def test_the_compiled_twin_gives_the_reference_bit_for_bit():
    starts, th = [(0.0, 0.0), (0.6, -0.6), (-0.6, 0.6)], [0.8, 0.7, 0.9]
    kwargs = dict(Ca_pair=0.2, la_pair=2.0, Cr_pair=1.0, lr_pair=0.5)
    a = fleet.simulate([T, O], starts, th, 0.2, 40.0, **kwargs)
    b = fleet.simulate([T, O], starts, th, 0.2, 40.0, **kwargs, compiled_loop=True)
    np.testing.assert_array_equal(a.to_numpy(), b.to_numpy())
    assert fleet.pair_distance(a).min() < 0.85   # they do interact: the pair term is on


def test_the_pair_term_pushes_robots_apart():
    starts = [(0.0, 0.3), (0.0, -0.3)]
    on = fleet.simulate([T], starts, [0.0, 0.0], 0.2, 20.0, Cr_pair=1.0, lr_pair=0.5)
    off = fleet.simulate([T], starts, [0.0, 0.0], 0.2, 20.0, Cr_pair=0.0, lr_pair=0.5)
    assert fleet.pair_distance(on)[-1] > fleet.pair_distance(off)[-1] + 0.1


def test_robots_placed_symmetrically_about_the_target_line_stay_mirror_images():
    """Mirror about y = x (the line through the start's centre and the target): (x, y) -> (y, x),
    theta -> pi/2 - theta, F_R <-> F_L; the pair of robots stays symmetric to rounding before arrival."""
    starts = [(1.0, -1.0), (-1.0, 1.0)]
    th = [math.radians(30.0), math.radians(60.0)]
    run = fleet.simulate([T], starts, th, 0.2, 150.0, Cr_pair=1.0, lr_pair=0.5)
    a, b = fleet.agent(run, 0), fleet.agent(run, 1)
    np.testing.assert_allclose(a["x"], b["y"], atol=1e-9)
    np.testing.assert_allclose(a["y"], b["x"], atol=1e-9)
    np.testing.assert_allclose(a["FR"], b["FL"], atol=1e-9)
    assert np.hypot(a["x"] - 12, a["y"] - 12).min() > 0.5     # all before arrival


@pytest.mark.parametrize("kwargs, match", [
    (dict(starts=[]), r"starts must hold at least one \(x, y\) point \(N >= 1\)"),
    (dict(theta0=[0.0]), r"theta0 must hold one heading per robot: 2 starts"),
    (dict(starts=[(1.0, 1.0), (1.0, 1.0)]), r"starts\[0\] and starts\[1\] are the same point"),
    (dict(lr_pair=0.0), r"lr must be > 0"),
    (dict(alpha=-1.0), r"alpha must be > 0, got -1.0"),
    (dict(u0=[0.0, 0.0, 0.0]), r"u0 must be a number or one number per robot \(2\)"),
    (dict(starts=[(12.0, 12.0), (0.0, 0.0)], sources=[Source((12.0, 12.0), Cr=1.0, lr=1.0)]), r"inside obstacle"),
])
def test_bad_input_is_named(kwargs, match):
    args = dict(sources=[T], starts=[(0.0, 0.0), (1.0, 0.0)], theta0=[0.0, 0.0], alpha=0.2, t_final=10.0,
                Cr_pair=1.0, lr_pair=0.5)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        fleet.simulate(**args)


def test_every_fleet_row_builds_and_the_formation_draw_keeps_its_centre():
    rows = fleet_rows()
    for e in rows:
        s = fleet_setup(e)
        assert s.n == len(rows[e]["starts_x"]) and len(s.targets) == s.n
    row = rows["fleet_orbit"]
    over = formation_overrides(row, {"start_scale": 1.2, "formation_turn_deg": 10.0, "heading_offset_deg": 5.0})
    xs = [float(v) for v in over["starts_x"].split()]
    ys = [float(v) for v in over["starts_y"].split()]
    assert np.mean(xs) == pytest.approx(np.mean(row["starts_x"])) and np.mean(ys) == pytest.approx(np.mean(row["starts_y"]))
    assert math.hypot(xs[0] - xs[-1], ys[0] - ys[-1]) == pytest.approx(1.2 * math.hypot(3.0, 3.0))
    assert [float(v) for v in over["theta0_deg"].split()] == [51.0] * 4


def test_the_arena_is_ringed_by_walls_and_the_swap_has_a_target_each():
    arena = fleet_setup("fleet_arena")
    W = np.array([w.position for w in arena.walls])
    assert W[:, 0].min() == 0.0 and W[:, 0].max() == 6.5 and W[:, 1].max() == 7.0
    swap = fleet_setup("fleet_swap")
    assert [t.position for t in swap.targets] == [(4.0, 4.0), (-4.0, 4.0), (-4.0, -4.0), (4.0, -4.0)]


def test_fleet_report_refuses_an_unknown_row():
    with pytest.raises(ValueError, match="experiment must be 'all' or rows of fleet_experiments.csv"):
        FleetReport("fleet_nope")
