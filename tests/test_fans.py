"""The Kelly robot's fans as built (issue 26, actuators): each commanded thrust is clipped to
fan_limits = (F_min, F_max) before the plant (eq 5) sees it; the default, ideal fans, is the paper's
run. Pinned to a plain-Python reference written here from the equations, not from varp's functions."""

import math
from dataclasses import replace

import numpy as np
import pytest

from varp.kelly import compiled, model
from varp.kelly.setups import kelly_setup


def reference_run(setup, fan_limits=(-math.inf, math.inf)):
    """Eqs 7, 20-23, 5 and 29-32 written out: the gradient of eq 4's exponentials, the thrust law, each
    thrust clipped to [F_min, F_max], the plant, forward Euler. Rows: x y u v theta omega FR FL aR aL."""
    lo, hi = fan_limits
    rb = setup.robot
    terms = []
    for s in setup.sources:
        terms.append((s.position, (s.Ca / s.la if s.Ca else 0.0, s.la if s.Ca else 1.0,
                                   -s.Cr / s.lr if s.Cr else 0.0, s.lr if s.Cr else 1.0)))
    x, y = setup.start
    u, v, th, om = setup.u0, setup.v0, setup.theta0, setup.omega0
    rows = []
    steps = round(setup.t_final / setup.h)
    for n in range(steps + 1):
        gx = gy = 0.0
        for (qx, qy), (ka, la, kr, lr) in terms:
            dx, dy = x - qx, y - qy
            d = math.sqrt(dx * dx + dy * dy)
            if d == 0.0:
                continue
            f = (ka * math.exp(-d / la) + kr * math.exp(-d / lr)) / d        # dV/dd / d (eq 7)
            gx += f * dx
            gy += f * dy
        c, s = math.cos(th), math.sin(th)
        F1, F2 = -0.5 * gx, -0.5 * gy                                         # eqs 20-21
        FR = 0.5 * setup.alpha + (c - s) * F1 + (s + c) * F2                  # eq 22
        FL = 0.5 * setup.alpha + (c + s) * F1 + (s - c) * F2                  # eq 23
        aR, aL = min(max(FR, lo), hi), min(max(FL, lo), hi)                   # the fans' limits
        rows.append((x, y, u, v, th, om, FR, FL, aR, aL))
        push = aR + aL                                                        # eq 5
        du = (-rb.mu * u + push * c) / rb.m
        dv = (-rb.mu * v + push * s) / rb.m
        dom = (-rb.psi * om + (aR - aL) * rb.r_f) / rb.J
        x, y, u, v, th, om = x + setup.h * u, y + setup.h * v, u + setup.h * du, v + setup.h * dv, \
            th + setup.h * om, om + setup.h * dom                             # eqs 29-32
    return np.array(rows)


def state(run):
    return np.column_stack([run[c].to_numpy() for c in ("x", "y", "u", "v")])


@pytest.mark.parametrize("experiment", ["fig02", "fig03", "fig06", "fig11"])
def test_the_ideal_default_is_the_equations_and_the_paper_s_table(experiment):
    setup = kelly_setup(experiment, {"t_final": 60.0})
    run = setup.simulate()
    assert list(run.columns) == model.COLUMNS                                   # no applied columns
    ref = reference_run(setup)
    np.testing.assert_allclose(state(run), ref[:, :4], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(run.to_numpy(), compiled.trajectory(setup).to_numpy())
    np.testing.assert_array_equal(run.to_numpy(), replace(setup, fan_limits=(-math.inf, math.inf)).simulate().to_numpy())


@pytest.mark.parametrize("experiment, limits", [("fig02", (0.0, 4.5)), ("fig03", (0.0, 4.5)), ("fig06", (0.0, 0.3)),
                                                ("fig11", (-0.05, 0.2))])
def test_clipped_fans_are_the_equations_with_each_thrust_clipped(experiment, limits):
    setup = replace(kelly_setup(experiment, {"t_final": 60.0}), fan_limits=limits)
    run = setup.simulate()
    ref = reference_run(setup, limits)
    assert list(run.columns) == model.COLUMNS + model.APPLIED
    np.testing.assert_allclose(state(run), ref[:, :4], rtol=0, atol=1e-9)
    np.testing.assert_allclose(run[["FR", "FL", "FR_applied", "FL_applied"]].to_numpy(), ref[:, 6:], rtol=0, atol=1e-9)
    assert run["FR_applied"].min() >= limits[0] and run["FL_applied"].max() <= limits[1]
    np.testing.assert_array_equal(run.to_numpy(), compiled.trajectory(setup).to_numpy())   # the twin, bit for bit
    np.testing.assert_array_equal(run.to_numpy(), replace(setup, method="euler").simulate().to_numpy())


def test_the_limits_change_a_run_where_the_law_asks_for_what_the_fans_cannot_give():
    setup = kelly_setup("fig03", {"t_final": 300.0})
    ideal = setup.simulate()
    pulled = ((ideal["FR"] < 0) | (ideal["FL"] < 0)).mean()
    assert pulled > 0.01                          # the law asks the fans to pull in some steps ...
    clipped = replace(setup, fan_limits=(0.0, 4.5)).simulate()
    assert not np.array_equal(state(clipped), state(ideal))     # ... so fans that only push change the run
    assert clipped["FR_applied"].min() == 0.0


def test_rk4_and_batches_take_the_limits_too():
    setup = replace(kelly_setup("fig03", {"t_final": 20.0}), fan_limits=(0.0, 0.2), method="rk4")
    run = setup.simulate()
    np.testing.assert_array_equal(run.to_numpy(), compiled.trajectory(setup).to_numpy())
    out = compiled.batch(replace(setup, method="euler"), {"alpha": [0.2, 0.4]}, arrival_radius=0.5, stop_on=(),
                         collision_radius=0.25, workers=1, progress=False)
    one = replace(setup, method="euler").simulate()
    np.testing.assert_allclose(out["x"].iloc[0], one["x"].iloc[-1], rtol=0, atol=0)


@pytest.mark.parametrize("limits, match", [((4.5, 0.0), "F_min <= F_max"), ((float("nan"), 4.5), "not nan"),
                                           ((0.0,), "two numbers"), ("fast", "two numbers"),
                                           ((math.inf, math.inf), "some thrust")])
def test_bad_fan_limits_are_refused_by_name_before_any_step(limits, match):
    with pytest.raises(ValueError, match=f"fan_limits.*{match}"):
        model.simulate(kelly_setup("fig02").sources, (0.0, 0.0), 0.0, 0.2, 1.0, fan_limits=limits)
    with pytest.raises(ValueError, match=f"fan_limits.*{match}"):
        compiled.trajectory(replace(kelly_setup("fig02", {"t_final": 1.0}), fan_limits=limits))
