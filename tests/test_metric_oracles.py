"""The metrics the claims read, against brute-force versions written from their definitions, on random
inputs that the committed runs never give: unequal speeds, asymmetric fleets, a target that repels.

A mutation probe (a changed sign, norm, index range or radius in the analysis layer) escaped the suite
twice, because every order-parameter fixture had equal speeds and the one closest-pair test used a
symmetric fleet. Here each metric meets an independent oracle, loops over particles and pairs, on
inputs drawn by hypothesis, and the bounds that hold by definition (0 <= P, M <= 1, distances >= 0)
are asserted on every draw and on the committed runs.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from varp.fleets.metrics import closest_pair
from varp.kelly import compiled as kc
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.swarm.metrics import nearest_neighbour_distance, radius_of_gyration
from varp.swarm.model import angular_momentum, polarisation

ORACLE = settings(max_examples=60, deadline=None)
# positions (m) and velocities (m/s) at physical scales: 0, or at least a micrometre (squares of 1e-150
# underflow in both the metric and its oracle, differently)
coordinate = st.floats(-50.0, 50.0, allow_nan=False, width=64).filter(lambda f: f == 0.0 or abs(f) >= 1e-6)


def frames(n_min=2, n_max=12):
    """(x, v) of one frame, N particles of independent, unequal speeds."""
    return st.integers(n_min, n_max).flatmap(
        lambda n: st.tuples(arrays(float, (n, 2), elements=coordinate), arrays(float, (n, 2), elements=coordinate)))


def brute_polarisation(v) -> float:
    sx = sum(vi[0] for vi in v)
    sy = sum(vi[1] for vi in v)
    speeds = sum(math.hypot(*vi) for vi in v)
    return math.hypot(sx, sy) / speeds if speeds > 0 else 0.0


def brute_angular_momentum(x, v) -> float:
    n = len(x)
    cx = sum(xi[0] for xi in x) / n
    cy = sum(xi[1] for xi in x) / n
    total, norm = 0.0, 0.0
    for (px, py), (vx, vy) in zip(x, v):
        rx, ry = px - cx, py - cy
        total += rx * vy - ry * vx
        norm += math.hypot(rx, ry) * math.hypot(vx, vy)
    return abs(total) / norm if norm > 0 else 0.0


@ORACLE
@given(frames())
def test_order_parameters_are_their_definitions_at_unequal_speeds(frame):
    x, v = frame
    P, M = float(polarisation(v)), float(angular_momentum(x, v))
    assert P == pytest.approx(brute_polarisation(v), rel=1e-9, abs=1e-12)
    assert M == pytest.approx(brute_angular_momentum(x, v), rel=1e-9, abs=1e-12)
    assert 0.0 <= P <= 1.0 + 1e-12 and 0.0 <= M <= 1.0 + 1e-12


def test_order_parameters_weigh_each_particle_by_its_speed():
    """One fast particle against two slow ones: P and M are speed-weighted, not per-particle means."""
    v = np.array([[3.0, 0.0], [-1.0, 0.0], [-1.0, 0.0]])
    assert float(polarisation(v)) == pytest.approx(1.0 / 5.0)          # |3 - 2| / (3 + 1 + 1)
    x = np.array([[0.0, 1.0], [0.0, -1.0], [2.0, 0.0]])                 # centre (2/3, 0)
    vm = np.array([[4.0, 0.0], [-1.0, 0.0], [0.0, 0.5]])
    assert float(angular_momentum(x, vm)) == pytest.approx(brute_angular_momentum(x, vm), rel=1e-12)
    assert float(angular_momentum(x, vm)) != pytest.approx(float(angular_momentum(x, vm / np.linalg.norm(
        vm, axis=1, keepdims=True))))                                   # unit speeds give another number


@ORACLE
@given(frames())
def test_size_and_spacing_are_their_definitions(frame):
    x, _ = frame
    n = len(x)
    centre = x.mean(axis=0)
    rg = math.sqrt(sum(float(((xi - centre) ** 2).sum()) for xi in x) / n)
    assert float(radius_of_gyration(x)) == pytest.approx(rg, rel=1e-9, abs=1e-12)
    nearest = [min(math.dist(x[i], x[j]) for j in range(n) if j != i) for i in range(n)]
    assert nearest_neighbour_distance(x) == pytest.approx(sum(nearest) / n, rel=1e-9, abs=1e-12)
    assert nearest_neighbour_distance(x) >= 0.0


fleets = st.tuples(st.integers(1, 6), st.integers(1, 7)).flatmap(
    lambda shape: arrays(float, (shape[0], shape[1], 2), elements=coordinate))   # (steps, robots, 2)


@ORACLE
@given(fleets)
def test_closest_pair_is_the_smallest_distance_over_every_pair_and_step(Z):
    n = Z.shape[1]
    pairs = [math.dist(Z[k, i], Z[k, j]) for k in range(Z.shape[0]) for i, j in itertools.combinations(range(n), 2)]
    expected = min(pairs) if pairs else math.inf
    got = closest_pair(Z)
    assert got == expected or got == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert got >= 0.0


def test_closest_pair_finds_a_pair_that_is_not_the_first_robots():
    """An asymmetric fleet whose closest pair is the last two robots, at the last step only."""
    Z = np.array([[[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [30.0, 0.0]],
                  [[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [20.5, 0.1]]])
    assert closest_pair(Z) == pytest.approx(math.hypot(0.5, 0.1), rel=1e-12)
    assert closest_pair(Z[:1]) == pytest.approx(10.0)
    assert closest_pair(Z[:, :1]) == math.inf


# --- the compiled Kelly loop with the target's repulsion on (every table row has C_r^T = 0) -------------

@pytest.mark.parametrize("exp, Cr_T, lr_T", [("fig03", 2.0, 1.0), ("fig06", 0.5, 3.0), ("fig11", 4.0, 0.5)])
def test_compiled_kelly_is_the_model_bit_for_bit_with_a_repulsive_target(exp, Cr_T, lr_T):
    t_final = min(kelly_rows()[exp]["t_final"], 120.0)
    setup = kelly_setup(exp, {"Cr_T": Cr_T, "lr_T": lr_T, "t_final": t_final})
    plain = kelly_setup(exp, {"t_final": t_final})
    a, b = setup.simulate(), kc.trajectory(setup)
    assert np.array_equal(a.to_numpy(), b.to_numpy())
    assert not np.array_equal(a[["x", "y"]].to_numpy(), plain.simulate()[["x", "y"]].to_numpy())  # it acts


# --- bounds that hold on every committed run -------------------------------------------------------------

NONNEGATIVE = ("distance", "length", "radius", "closest", "spread", "area", "coverage", "share", "fraction",
               "visits", "path_offset", "crossings", "peak_thrust")
AT_MOST_ONE = ("share", "fraction", "coverage")


def _check_bounds(model, exp, metrics):
    for name, value in metrics.items():
        if not isinstance(value, (int, float)) or isinstance(value, bool) or math.isnan(value):
            continue
        if any(word in name for word in NONNEGATIVE):
            assert value >= 0.0, (model, exp, name, value)
        if any(word in name for word in AT_MOST_ONE):
            assert value <= 1.0, (model, exp, name, value)


def test_metrics_of_every_committed_run_keep_their_bounds():
    from varp.kelly.report import KellyReport
    from varp.mvarp.report import SphereReport
    for report in (KellyReport("all", {}, None), SphereReport("all", {}, None)):
        for exp in report.selected:
            _check_bounds(type(report).__name__, exp, report.metrics(exp))


@pytest.mark.parametrize("table", ["claim_support.csv", "claim_robustness.csv"])
def test_committed_supports_are_shares_inside_their_intervals(table):
    import pandas as pd
    from varp.paths import DATA
    t = pd.read_csv(DATA / table)
    assert len(t) > 50
    assert ((0.0 <= t.ci_low) & (t.ci_low <= t.holds_fraction) & (t.holds_fraction <= t.ci_high)
            & (t.ci_high <= 1.0)).all()
    assert (t.draws > 0).all()
