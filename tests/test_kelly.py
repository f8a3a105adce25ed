"""The Kelly robot: the thrust law (eqs 20-23) and forward Euler (eqs 29-32)."""

import math

import numpy as np
import pytest

from varp.kelly import model as kelly
from varp.potentials import Source, gradient

SOURCES = [Source((12.0, 12.0), Ca=4.0, la=5.0), Source((10.0, 8.0), Cr=3.0, lr=0.5)]


@pytest.mark.parametrize("x, y, theta, alpha", [(0.0, 0.0, 0.8, 0.2), (9.0, 7.5, 2.0, 1.0),
                                                (11.9, 12.1, 5.5, 0.1), (3.0, -2.0, -1.0, 1.4)])
def test_sum_and_difference_of_thrusts(x, y, theta, alpha):
    FR, FL = kelly.fan_thrusts(SOURCES, x, y, theta, alpha)
    minus_grad = -gradient(SOURCES, [x, y])
    xi = np.array([math.cos(theta), math.sin(theta)])
    zeta = np.array([-math.sin(theta), math.cos(theta)])
    assert FR + FL == pytest.approx(alpha + minus_grad @ xi, rel=1e-12, abs=1e-14)
    assert FR - FL == pytest.approx(minus_grad @ zeta, rel=1e-12, abs=1e-14)


def test_target_to_the_left_makes_the_right_fan_push_harder():
    FR, FL = kelly.fan_thrusts([Source((0.0, 10.0), Ca=4.0, la=5.0)], 0.0, 0.0, 0.0, 0.2)
    assert FR > FL  # counter-clockwise torque, turning left towards the target


def test_one_euler_step_by_hand():
    robot = kelly.KELLY
    x0, y0, th0, alpha, h = 1.0, 2.0, 0.3, 0.2, 0.01
    u0, v0, om0 = 0.05, -0.02, 0.1
    run = kelly.simulate(SOURCES, (x0, y0), th0, alpha, t_final=h, h=h, u0=u0, v0=v0, omega0=om0)
    FR, FL = kelly.fan_thrusts(SOURCES, x0, y0, th0, alpha)
    m, mu, J, psi, rf = robot.m, robot.mu, robot.J, robot.psi, robot.r_f
    expected = {
        "x": x0 + h * u0,                                                    # eq 29
        "u": u0 + h * (-mu / m * u0 + (FR + FL) * math.cos(th0) / m),        # eq 30
        "y": y0 + h * v0,                                                    # eq 31
        "v": v0 + h * (-mu / m * v0 + (FR + FL) * math.sin(th0) / m),
        "theta": th0 + h * om0,                                              # eq 32
        "omega": om0 + h * (-psi / J * om0 + (FR - FL) * rf / J),
    }
    assert len(run) == 2
    first, second = run.iloc[0], run.iloc[1]
    assert (first.FR, first.FL) == pytest.approx((FR, FL), rel=1e-14)
    for col, value in expected.items():
        assert second[col] == pytest.approx(value, rel=1e-14, abs=1e-16), col
    assert second["t"] == pytest.approx(h)


def test_columns_rows_and_wrapped_heading():
    run = kelly.simulate(SOURCES[:1], (0.0, 0.0), math.radians(270), 0.2, t_final=60.0)
    assert list(run.columns) == ["t", "x", "y", "u", "v", "theta", "omega", "FR", "FL"]
    assert len(run) == 6001
    assert run["theta"].between(0.0, 2 * math.pi, inclusive="left").all()
    # starting at 3 pi/2 and turning counter-clockwise to the target, theta wraps from 2 pi to 0
    assert (np.diff(run["theta"]) < -math.pi).any()


def test_simulation_is_deterministic():
    a = kelly.simulate(SOURCES, (0.0, 0.0), 0.8, 0.2, t_final=20.0)
    b = kelly.simulate(SOURCES, (0.0, 0.0), 0.8, 0.2, t_final=20.0)
    assert a.equals(b)


def test_plant_psi_is_independent_of_the_law():
    no_psi = kelly.KELLY.with_(psi=0.0)
    a = kelly.simulate(SOURCES[:1], (0.0, 0.0), 0.0, 0.2, t_final=5.0)
    b = kelly.simulate(SOURCES[:1], (0.0, 0.0), 0.0, 0.2, t_final=5.0, robot=no_psi)
    assert a["FR"].iloc[0] == b["FR"].iloc[0]        # the same law at the same state
    assert a["omega"].iloc[-1] != b["omega"].iloc[-1]  # a different plant


def test_reaches_a_lone_target_and_orbits_it():
    run = kelly.simulate(SOURCES[:1], (0.0, 0.0), math.radians(46), 0.2, t_final=300.0)
    d = np.hypot(run.x - 12, run.y - 12)
    assert d.iloc[-5000:].max() < 0.5
    assert d.iloc[-5000:].median() > 0.05  # an orbit of about 0.1 m, not a point
    phi = np.unwrap(np.arctan2(run.y.iloc[-5000:] - 12, run.x.iloc[-5000:] - 12))
    assert abs(phi[-1] - phi[0]) > 2 * 2 * math.pi  # at least two turns in the last 50 s
