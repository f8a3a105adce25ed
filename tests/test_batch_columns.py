"""Every column a batch can vary, varied alone, gives the numbers of single runs with that value.

`varp.kelly.compiled.batch` and `varp.mvarp.compiled.batch` build each trajectory's start, alpha and
target (eqs 4, 40: C_a, l_a, C_r, l_r) from the columns of `vary` and the set-up's values for the rest
(`varp.batch.column`, `varp.batch.target_terms`). A slip there (l_a read where l_r is varied, a start
column read for another) gives a batch row that is not the run of its own parameters. So each column of
`VARY` is varied alone over two or three values, and each batch row is held to a single run of the
set-up built with that one value overridden: its final state, its closest approaches and its event
steps, the same numbers `varp.kelly.metrics` / `varp.mvarp.metrics` read from the full run.

The base set-ups are chosen so that every column matters within a short run (a Kelly target that also
repels, C_r^T > 0, so that l_r^T acts; an S^2 panel with an obstacle), and the test first checks that
the single runs of a column do differ, so that a batch ignoring the column cannot pass.
"""

import numpy as np
import pytest

from varp.kelly import compiled as kc
from varp.kelly import metrics as km
from varp.kelly.setups import kelly_setup
from varp.mvarp import compiled as mc
from varp.mvarp import metrics as sm
from varp.mvarp.setups import sphere_setup

LOCAL = dict(workers=1, progress=False)

# --- the Kelly robot (eqs 5, 20-23, 29-32) ---------------------------------------------------------

#: fig03 (one obstacle at (10, 8)) shortened to 30 s, started 4 m from the target, whose potential
#: also has a repulsive term (C_r^T = 1, l_r^T = 0.8 m) so that Cr_T and lr_T act.
KELLY_BASE = ("fig03", {"t_final": 30.0, "start_x": 9.0, "start_y": 9.5, "Cr_T": 1.0, "lr_T": 0.8})
KELLY_RADII = dict(arrival_radius=1.0, collision_radius=0.25)
KELLY_VALUES = {
    "start_x": [8.0, 9.5, 10.5],
    "start_y": [9.0, 10.0, 11.0],
    "theta0_deg": [0.0, 46.0, 200.0],
    "u0": [-0.1, 0.05, 0.2],
    "v0": [-0.1, 0.2],
    "omega0": [-0.3, 0.5],
    "alpha": [0.1, 0.5, 1.0],
    "target_x": [11.0, 12.5, 13.0],
    "target_y": [11.5, 12.5],
    "Ca_T": [2.0, 6.0, 8.0],
    "la_T": [2.0, 3.0, 10.0],
    "Cr_T": [0.0, 0.5, 3.0],
    "lr_T": [0.3, 1.5, 2.5],
}
STATE = ["x", "y", "u", "v", "theta", "omega"]


def test_every_kelly_column_is_tested():
    assert set(KELLY_VALUES) == set(kc.VARY)


def kelly_single(column, value):
    """The set-up with one value overridden, run by the reference model (`varp.kelly.model.simulate`,
    which builds its potential from the `Source`s, not through the batch's source tables)."""
    name, base = KELLY_BASE
    setup = kelly_setup(name, {**base, column: value})
    return setup, setup.simulate()


def all_differ(finals, tol=1e-6):
    """Every two of the final states differ by more than tol somewhere."""
    return all(np.max(np.abs(a - b)) > tol for i, a in enumerate(finals) for b in finals[i + 1:])


def nan_or(x, default=-1.0):
    return default if np.isnan(x) else float(x)


@pytest.mark.parametrize("column", kc.VARY)
def test_a_kelly_batch_row_is_the_run_of_its_own_values(column):
    name, base = KELLY_BASE
    values = KELLY_VALUES[column]
    out = kc.batch(kelly_setup(name, base), {column: values}, stop_on=(), **KELLY_RADII, **LOCAL)
    assert out[column].tolist() == values
    finals = []
    for i, value in enumerate(values):
        setup, run = kelly_single(column, value)
        row = out.iloc[i]
        last = run.iloc[-1][STATE].to_numpy(float)
        finals.append(last)
        np.testing.assert_allclose(row[STATE].to_numpy(float), last, rtol=0, atol=1e-12, err_msg=f"{column}={value}")
        x, y = run["x"].to_numpy(), run["y"].to_numpy()
        d_target = km.distance_to(x, y, setup.target.position)
        d_obstacle = np.min([km.distance_to(x, y, o.position) for o in setup.obstacles], axis=0)
        assert row["min_target_distance"] == pytest.approx(d_target.min(), rel=1e-13, abs=1e-15)
        assert row["min_obstacle_distance"] == pytest.approx(d_obstacle.min(), rel=1e-13)
        assert row["peak_thrust"] == pytest.approx(np.max(np.abs(run[["FR", "FL"]].to_numpy())), rel=1e-14)
        ia = km.arrival_index(d_target, KELLY_RADII["arrival_radius"])
        ic = km.arrival_index(d_obstacle, KELLY_RADII["collision_radius"])
        assert nan_or(row["arrival_time"]) == pytest.approx(-1.0 if ia is None else ia * setup.h)
        assert nan_or(row["collision_time"]) == pytest.approx(-1.0 if ic is None else ic * setup.h)
        assert row["t_end"] == pytest.approx(setup.t_final)
    # the column matters: its runs end in different states (a batch that ignored it would fail above)
    assert all_differ(finals)


def test_the_kelly_target_lengths_are_not_interchangeable():
    """Varying l_r^T must change the repulsion only: a batch reading l_a^T there would run every row
    with l = 5 m. Here the rows differ from each other and from the set-up's own run."""
    name, base = KELLY_BASE
    setup = kelly_setup(name, base)
    values = KELLY_VALUES["lr_T"]
    out = kc.batch(setup, {"lr_T": values}, stop_on=(), **KELLY_RADII, **LOCAL)
    swapped = kelly_single("lr_T", setup.target.la)[1].iloc[-1][STATE].to_numpy(float)   # l_r^T = l_a^T
    for i in range(len(values)):
        assert np.max(np.abs(out.loc[i, STATE].to_numpy(float) - swapped)) > 1e-3
    assert out["min_target_distance"].nunique() == len(values)


# --- M-VARP on S^2 (eqs 42, 52) ------------------------------------------------------------------------

#: fig17 (one obstacle half-way, at lon 22.5) run for 600 steps: long enough to reach the target.
SPHERE_BASE = ("fig17", {"steps": 600})
SPHERE_RADII = dict(arrival_radius=0.1, capture_radius=0.2, collision_radius=0.0)
SPHERE_VALUES = {
    "alpha": [1.0, 3.0, 4.0],
    "x0_lat": [-5.0, 3.0, 8.0],
    "x0_lon": [-10.0, 5.0, 10.0],
    "speed0": [0.2, 0.8, 1.0],
    "aim0": [-30.0, 0.5, 45.0],
    "target_lat": [-5.0, 2.0, 6.0],
    "target_lon": [40.0, 50.0, 55.0],
    "Ca_T": [3.0, 7.0, 8.0],
    "la_T": [0.1, 0.3, 0.4],
    "Cr_T": [0.0, 1.0, 2.0],
    "lr_T": [0.1, 0.3, 0.5],
}
XV = ["x1", "x2", "x3", "v1", "v2", "v3"]


def test_every_sphere_column_is_tested():
    assert set(SPHERE_VALUES) == set(mc.VARY)


def sphere_single(column, value):
    """The set-up with one value overridden, run by the reference model (`varp.mvarp.model.simulate`)."""
    name, base = SPHERE_BASE
    setup = sphere_setup(name, {**base, column: value})
    return setup, setup.simulate()


def step_or(value):
    return -1 if value is None else value


@pytest.mark.parametrize("column", mc.VARY)
def test_a_sphere_batch_row_is_the_run_of_its_own_values(column):
    name, base = SPHERE_BASE
    values = SPHERE_VALUES[column]
    out = mc.batch(sphere_setup(name, base), {column: values}, **SPHERE_RADII, **LOCAL)
    assert out[column].tolist() == values
    finals = []
    for i, value in enumerate(values):
        setup, run = sphere_single(column, value)
        row = out.iloc[i]
        q = setup.target.position
        last = run.iloc[-1][XV].to_numpy(float)
        finals.append(last)
        # the compiled loop is the model to rounding (tests/test_compiled.py)
        np.testing.assert_allclose(row[XV].to_numpy(float), last, rtol=0, atol=1e-10, err_msg=f"{column}={value}")
        d = sm.distance_to(run, q)
        assert row["last_step"] == setup.steps and row["outcome"] in ("reached", "timed_out")
        assert row["min_target_distance"] == pytest.approx(d.min(), rel=1e-12, abs=1e-15)
        assert row["min_obstacle_distance"] == pytest.approx(sm.closest_approach(run, setup.obstacles[0].position)[0],
                                                             rel=1e-12)
        assert nan_or(row["arrival_step"]) == step_or(sm.first_arrival(run, q, SPHERE_RADII["arrival_radius"]))
        assert nan_or(row["capture_step"]) == step_or(sm.capture_step(run, q, SPHERE_RADII["capture_radius"]))
        assert row["fraction_near"] == pytest.approx(sm.fraction_near(run, q, SPHERE_RADII["capture_radius"]),
                                                     abs=1e-15)
        assert row["median_distance_second_half"] == pytest.approx(np.median(d[setup.steps // 2:]), rel=1e-12)
        assert row["coverage"] == pytest.approx(sm.coverage(run), abs=1e-15)
    assert all_differ(finals)


def test_the_sphere_target_lengths_are_not_interchangeable():
    """fig17 has l_a^T = l_r^T = 0.2: varied l_r^T values away from 0.2 must change the runs, and a
    batch reading l_a^T instead would give every row the set-up's own run."""
    name, base = SPHERE_BASE
    setup = sphere_setup(name, base)
    assert setup.target.la == setup.target.lr == 0.2
    own = setup.simulate().iloc[-1][XV].to_numpy(float)
    out = mc.batch(setup, {"lr_T": [0.1, 0.5], "la_T": [0.2, 0.2]}, **SPHERE_RADII, **LOCAL)
    for i in range(2):
        assert np.max(np.abs(out.loc[i, XV].to_numpy(float) - own)) > 1e-3
    assert out["min_target_distance"].nunique() == 2
