"""The Kelly robot as built (issue 26): fans clipped to fan_limits = (F_min, F_max) before the plant
(eq 5) sees them, or allocated turn first; the law seen through a camera (frames, latency, noise, held
thrusts). The defaults, ideal fans and no camera, are the paper's run. Each is pinned to a plain-Python
reference written here from the equations, not from varp's functions, and the compiled twin to the
model bit for bit."""

import math
from dataclasses import replace

import numpy as np
import pytest

from varp.kelly import compiled, model
from varp.kelly.sensing import Camera
from varp.kelly.setups import kelly_setup


def reference_law(setup, x, y, th, fan_limits):
    """Eqs 7 and 20-23 written out at (x, y, theta): the gradient of eq 4's exponentials, the thrust
    law, and each thrust clipped to [F_min, F_max]: (FR, FL, aR, aL)."""
    lo, hi = fan_limits
    gx = gy = 0.0
    for src in setup.sources:
        ka, la = (src.Ca / src.la, src.la) if src.Ca else (0.0, 1.0)
        kr, lr = (-src.Cr / src.lr, src.lr) if src.Cr else (0.0, 1.0)
        dx, dy = x - src.position[0], y - src.position[1]
        d = math.sqrt(dx * dx + dy * dy)
        if d == 0.0:
            continue
        f = (ka * math.exp(-d / la) + kr * math.exp(-d / lr)) / d            # dV/dd / d (eq 7)
        gx += f * dx
        gy += f * dy
    c, s = math.cos(th), math.sin(th)
    F1, F2 = -0.5 * gx, -0.5 * gy                                             # eqs 20-21
    FR = 0.5 * setup.alpha + (c - s) * F1 + (s + c) * F2                      # eq 22
    FL = 0.5 * setup.alpha + (c + s) * F1 + (s - c) * F2                      # eq 23
    return FR, FL, min(max(FR, lo), hi), min(max(FL, lo), hi)                 # the fans' limits


def reference_step(setup, x, y, u, v, th, om, aR, aL):
    """Eq 5 under the applied thrusts, one forward Euler step (eqs 29-32)."""
    rb, h = setup.robot, setup.h
    push = aR + aL
    du = (-rb.mu * u + push * math.cos(th)) / rb.m
    dv = (-rb.mu * v + push * math.sin(th)) / rb.m
    dom = (-rb.psi * om + (aR - aL) * rb.r_f) / rb.J
    return x + h * u, y + h * v, u + h * du, v + h * dv, th + h * om, om + h * dom


def reference_run(setup, fan_limits=(-math.inf, math.inf)):
    """The law at every step, the plant moved by it: rows x y u v theta omega FR FL aR aL."""
    z = (*setup.start, setup.u0, setup.v0, setup.theta0, setup.omega0)
    rows = []
    for _ in range(round(setup.t_final / setup.h) + 1):
        thrusts = reference_law(setup, z[0], z[1], z[4], fan_limits)
        rows.append(z + thrusts)
        z = reference_step(setup, *z, *thrusts[2:])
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


def reference_allocation(FR, FL, lo, hi):
    """The turn kept first, from its definition: the feasible (aR, aL) nearest to (FR, FL) among those
    whose difference is the commanded one clipped to the largest turn the fans can make, found by a
    fine search over the sum (not by the closed form of varp.kelly.model.allocated_thrusts)."""
    D = min(max(FR - FL, lo - hi), hi - lo)
    sums = np.linspace(2 * lo, 2 * hi, 200001)
    aR, aL = (sums + D) / 2, (sums - D) / 2
    ok = (aR >= lo - 1e-12) & (aR <= hi + 1e-12) & (aL >= lo - 1e-12) & (aL <= hi + 1e-12)
    k = np.argmin(np.where(ok, np.abs(sums - (FR + FL)), np.inf))
    return aR[k], aL[k]


@pytest.mark.parametrize("FR, FL", [(0.5, -0.3), (-0.2, -0.1), (5.0, 4.0), (6.0, -2.0), (1.0, 2.0), (0.3, 0.2)])
def test_the_torque_first_allocation_is_the_nearest_feasible_pair_that_keeps_the_turn(FR, FL):
    aR, aL = model.allocated_thrusts(FR, FL, 0.0, 4.5)
    rR, rL = reference_allocation(FR, FL, 0.0, 4.5)
    assert 0.0 <= aR <= 4.5 and 0.0 <= aL <= 4.5
    assert aR == pytest.approx(rR, abs=1e-4) and aL == pytest.approx(rL, abs=1e-4)
    if 0.0 <= FR <= 4.5 and 0.0 <= FL <= 4.5:                        # a feasible request is met
        assert (aR, aL) == pytest.approx((FR, FL), abs=1e-15)


def test_a_torque_first_run_is_the_equations_with_the_allocation_and_the_twin_bit_for_bit():
    setup = replace(kelly_setup("fig03", {"t_final": 60.0}), fan_limits=(0.0, 4.5), allocation="torque_first")
    run = setup.simulate()
    np.testing.assert_array_equal(run.to_numpy(), compiled.trajectory(setup).to_numpy())
    aR, aL = np.array([model.allocated_thrusts(r, l, 0.0, 4.5) for r, l in zip(run["FR"], run["FL"])]).T
    np.testing.assert_array_equal(run["FR_applied"].to_numpy(), aR)
    np.testing.assert_array_equal(run["FL_applied"].to_numpy(), aL)
    assert (run["FR_applied"] - run["FL_applied"]).abs().max() > 0.0
    with pytest.raises(ValueError, match="allocation must be one of"):
        replace(setup, allocation="torque").simulate()


# --- the law seen through the lab's cameras (varp.kelly.sensing) -----------------------------------------


def reference_camera_run(setup, camera):
    """The sampled loop from its definition: at every frame k (every P steps) the law sees the state of
    L steps before plus frame k's noise, its thrusts are held (and clipped) until the next frame, and
    eq 5 moves the true state by forward Euler."""
    steps = round(setup.t_final / setup.h)
    P, L, noise = camera.plan(steps, setup.h)
    z = (*setup.start, setup.u0, setup.v0, setup.theta0, setup.omega0)
    history = [z]
    rows = []
    for n in range(steps + 1):
        if n % P == 0:
            seen, e = history[max(0, n - L)], noise[n // P]
            thrusts = reference_law(setup, seen[0] + e[0], seen[1] + e[1], seen[4] + e[2], setup.fan_limits)
        rows.append(z + thrusts)
        z = reference_step(setup, *z, *thrusts[2:])
        history.append(z)
    return np.array(rows)


@pytest.mark.parametrize("camera, limits", [(Camera(rate_hz=50.0, latency=0.05, sigma_xy=0.01, sigma_theta=0.02, seed=3), (0.0, 4.5)),
                                            (Camera(rate_hz=25.0, latency=0.2), (-math.inf, math.inf)),
                                            (Camera(rate_hz=100.0, sigma_xy=0.05, seed=9), (0.0, 4.5))])
def test_a_camera_run_is_the_sampled_loop_of_its_definition_and_the_twin_bit_for_bit(camera, limits):
    setup = replace(kelly_setup("fig03", {"t_final": 30.0}), fan_limits=limits, camera=camera)
    run = setup.simulate()
    ref = reference_camera_run(setup, camera)
    np.testing.assert_allclose(state(run), ref[:, :4], rtol=0, atol=1e-9)
    np.testing.assert_allclose(run[["FR", "FL", "FR_applied", "FL_applied"]].to_numpy(), ref[:, 6:], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(run.to_numpy(), compiled.trajectory(setup).to_numpy())
    np.testing.assert_array_equal(run.to_numpy(), setup.simulate().to_numpy())           # the same noise each run


def test_a_camera_at_the_step_rate_with_no_latency_or_noise_is_the_ideal_run_bit_for_bit():
    setup = kelly_setup("fig03", {"t_final": 30.0})
    seen = replace(setup, camera=Camera(rate_hz=1.0 / setup.h)).simulate()
    np.testing.assert_array_equal(seen[model.COLUMNS].to_numpy(), setup.simulate().to_numpy())


@pytest.mark.parametrize("camera, match", [(dict(rate_hz=150.0), "faster than the step rate"),
                                           (dict(rate_hz=30.0), "does not divide the step rate"),
                                           (dict(rate_hz=50.0, latency=-0.01), "Camera.latency must be >= 0"),
                                           (dict(rate_hz=50.0, latency=0.015), "not a whole number of steps"),
                                           (dict(rate_hz=50.0, sigma_xy=float("nan")), "Camera.sigma_xy must be finite")])
def test_bad_cameras_are_refused_by_name_before_any_step(camera, match):
    with pytest.raises(ValueError, match=match):
        replace(kelly_setup("fig03", {"t_final": 1.0}), camera=Camera(**camera)).simulate()


def test_a_fleet_takes_the_fans_limits_on_both_paths_and_one_robot_is_the_single_run():
    from varp.kelly import fleet
    setup = kelly_setup("fig03", {"t_final": 30.0})
    kw = dict(Cr_pair=1.0, lr_pair=0.5, fan_limits=(0.0, 4.5), allocation="torque_first")
    starts, theta0 = [(0.0, 0.0), (1.0, -1.0)], [setup.theta0, 0.3]
    a = fleet.simulate(setup.sources, starts, theta0, setup.alpha, 30.0, **kw)
    b = fleet.simulate(setup.sources, starts, theta0, setup.alpha, 30.0, compiled_loop=True, **kw)
    assert list(a.columns)[-2:] == model.APPLIED and a["FR_applied"].min() >= 0.0
    np.testing.assert_array_equal(a.to_numpy(), b.to_numpy())
    one = fleet.simulate(setup.sources, starts[:1], theta0[:1], setup.alpha, 30.0, **kw)
    single = replace(setup, fan_limits=(0.0, 4.5), allocation="torque_first").simulate()
    np.testing.assert_array_equal(fleet.agent(one, 0).to_numpy(), single.to_numpy())
