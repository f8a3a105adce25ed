"""One run format for every part: a pandas DataFrame with `t`, `agent` where there are several, and
the part's state columns (the swarm's (frames, N, 2) arrays have the same table as a view)."""

import numpy as np
import pandas as pd

from varp import swarm
from varp.attitude import attitude_setup
from varp.fleets.setups import fleet_setup, sphere_fleet_setup
from varp.kelly.setups import kelly_setup
from varp.mvarp.setups import sphere_setup


def check(run, state, several):
    assert isinstance(run, pd.DataFrame)
    assert "t" in run.columns and run["t"].is_monotonic_increasing
    assert ("agent" in run.columns) == several
    assert set(state) <= set(run.columns)
    if several:
        assert list(run.columns).index("agent") == list(run.columns).index("t") + 1


def test_every_part_runs_into_the_one_format():
    check(kelly_setup("fig02", {"t_final": 1.0}).simulate(), ["x", "y", "u", "v", "theta", "omega", "FR", "FL"], False)
    check(sphere_setup("fig16", {"steps": 5}).simulate(), ["x1", "x2", "x3", "v1", "v2", "v3"], False)
    check(attitude_setup("slew", {"steps": 5}).simulate(), [f"x{i}" for i in range(1, 10)], False)
    check(fleet_setup("fleet_orbit", {"t_final": 1.0}).simulate(), ["x", "y", "theta", "FR", "FL"], True)
    check(sphere_fleet_setup("sphere_fleet", {"steps": 5}).simulate(), ["x1", "x2", "x3", "v1", "v2", "v3"], True)
    x0, v0 = swarm.random_initial_conditions(4, seed=0)
    run = swarm.simulate(x0, v0, 3, 0.05, **swarm.LEVINE)
    table = run.table()
    check(table, ["x1", "x2", "v1", "v2"], True)
    np.testing.assert_array_equal(table[["v1", "v2"]].to_numpy().reshape(run.v.shape), run.v)
