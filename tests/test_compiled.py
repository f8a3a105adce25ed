"""The compiled twins are the models: every row of the experiment tables, run by both.

`varp.kelly.compiled` compiles the model's thrust law and plant and restates eq 7 and the steps, so a
compiled run must be `varp.kelly.model.simulate` bit for bit. `varp.mvarp.compiled` and
`varp.manifolds.compiled` restate eqs 42, 52, 53 in scalar form (the same operations in the same order,
with numba's elementary functions instead of numpy's), so they
must agree with `varp.mvarp.model` and `Sphere(2)` to rounding.
"""

import math
from functools import lru_cache

import numpy as np
import pandas as pd
import pytest

from varp.kelly import compiled as kc
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.manifolds import Sphere
from varp.manifolds import compiled as s2
from varp.mvarp import compiled as mc
from varp.mvarp.metrics import coverage
from varp.mvarp.model import ControlField, heun_step
from varp.mvarp.setups import sphere_rows, sphere_setup

KELLY_ROWS = list(kelly_rows())
SPHERE_ROWS = list(sphere_rows())
S2 = Sphere(2)


def short(t_final, most):
    return min(t_final, most)


@lru_cache(maxsize=None)
def states(panel):
    """The states x^k, v^k of a panel's run by the model (eq 52), every 25th step."""
    run = sphere_setup(panel).simulate()
    return run[["x1", "x2", "x3"]].to_numpy()[::25], run[["v1", "v2", "v3"]].to_numpy()[::25]


# --- the Kelly robot: bit for bit on every row ----------------------------------------------------------

@pytest.mark.parametrize("exp", KELLY_ROWS)
def test_kelly_trajectory_is_kelly_simulate_bit_for_bit(exp):
    setup = kelly_setup(exp)
    a = setup.simulate()
    b = kc.trajectory(setup)
    assert list(b.columns) == list(a.columns)
    assert np.array_equal(a.to_numpy(), b.to_numpy())


@pytest.mark.parametrize("exp", KELLY_ROWS)
def test_kelly_rk4_trajectory_is_kelly_simulate_bit_for_bit(exp):
    row = kelly_rows()[exp]
    setup = kelly_setup(exp, {"t_final": short(row["t_final"], 60.0)}, method="rk4")
    assert np.array_equal(setup.simulate().to_numpy(), kc.trajectory(setup).to_numpy())


# --- S^2: eq 53's scalar twins against Sphere(2) ----------------------------------------------------------

def random_pairs(n=400, seed=53):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, 3))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    # y at every scale of distance from x: 1e-9 rad to nearly pi
    d = 10.0 ** rng.uniform(-9, math.log10(3.1), n)
    w = S2.project(x, rng.normal(size=(n, 3)))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    y = S2.exp(x, d[:, None] * w)
    v = S2.project(x, rng.normal(size=(n, 3)))
    return x, y, v


def test_s2_operators_are_the_spheres_to_rounding():
    x, y, v = random_pairs()
    for i in range(len(x)):
        xi, yi, vi = x[i], y[i], v[i]
        assert s2.s2_dist(*xi, *yi) == pytest.approx(float(S2.dist(xi, yi)), rel=1e-14, abs=1e-16)
        np.testing.assert_allclose(s2.s2_exp(*xi, *vi), S2.exp(xi, vi), rtol=0, atol=1e-15)
        np.testing.assert_allclose(s2.s2_log(*xi, *yi), S2.log(xi, yi), rtol=1e-14, atol=1e-16)
        np.testing.assert_allclose(s2.s2_transport(*xi, *yi, *vi), S2.transport(xi, yi, vi),
                                   rtol=0, atol=1e-14)
    assert s2.s2_log(*x[0], *x[0]) == (0.0, 0.0, 0.0)


def test_s2_cells_are_the_cells_of_coverage():
    rng = np.random.default_rng(7)
    X = rng.normal(size=(3000, 3))
    X /= np.linalg.norm(X, axis=1, keepdims=True)
    X[:4] = [[0, 0, 1.0], [0, 0, -1.0], [-1.0, 0, 0], [-1.0, -0.0, 0]]   # poles and the date line
    for k in (5, 60, 3000):
        cells = {mc._s2_cell(*p) for p in X[:k]}
        run = pd.DataFrame({"step": np.arange(k), "t": 0.0, "x1": X[:k, 0], "x2": X[:k, 1],
                            "x3": X[:k, 2], "v1": 0.0, "v2": 0.0, "v3": 0.0})
        assert len(cells) / (18 * 36) == coverage(run)


# --- M-VARP: eq 42 and eq 52 (and Heun) on every row ------------------------------------------------------

@pytest.mark.parametrize("panel", SPHERE_ROWS)
def test_control_field_is_the_models_at_every_state_of_the_run(panel):
    setup = sphere_setup(panel)
    field = ControlField(setup.manifold, setup.sources, setup.alpha)
    _, _, _, src = mc._sphere_arrays(setup, {}, 1)
    worst = 0.0
    for x, v in zip(*states(panel)):
        u = field(x, v)
        worst = max(worst, float(np.max(np.abs(np.array(mc._s2_control(src, 0, setup.alpha, *x, *v)) - u))
                                 / max(1.0, float(np.max(np.abs(u))))))
    assert worst < 1e-13


@pytest.mark.parametrize("panel", SPHERE_ROWS)
@pytest.mark.parametrize("method", ["euler", "heun"])
def test_one_step_is_the_models_at_every_state_of_the_run(panel, method):
    setup = sphere_setup(panel, method=method)
    field = ControlField(setup.manifold, setup.sources, setup.alpha)
    _, _, _, src = mc._sphere_arrays(setup, {}, 1)
    h, mu = setup.h, setup.mu
    for x, v in zip(*states(panel)):
        if method == "euler":
            x1 = S2.exp(x, h * v)
            v1 = S2.transport(x, x1, (1.0 - h * mu) * v + h * field(x, v))
        else:
            x1, v1 = heun_step(S2, field, mu, h, x, v)
        got = np.array(mc._s2_step(src, 0, setup.alpha, mu, h, method == "heun", *x, *v))
        np.testing.assert_allclose(got, np.concatenate([x1, v1]), rtol=0, atol=1e-14)


@pytest.mark.parametrize("panel", SPHERE_ROWS)
def test_sphere_trajectory_is_mvarp_simulate_to_rounding(panel):
    setup = sphere_setup(panel, {"steps": min(sphere_rows()[panel]["steps"], 1000)})
    a = setup.simulate()
    b = mc.trajectory(setup)
    assert list(b.columns) == list(a.columns) and b["step"].tolist() == a["step"].tolist()
    np.testing.assert_allclose(b.to_numpy(), a.to_numpy(), rtol=0, atol=1e-9)
