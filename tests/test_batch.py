"""Tests of the batch engine (varp.batch, varp.kelly.compiled.batch, varp.mvarp.compiled.batch) and
the maps built on it (varp.studies.maps): a batch gives the single-run simulators' numbers, stops early
only when the outcome is certain, gives the same result wherever it runs, and refuses bad input."""

import json
import math
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from varp import batch
from varp.kelly import compiled as kc
from varp.kelly.metrics import metrics as kelly_metrics
from varp.kelly.setups import kelly_setup
from varp.mvarp import compiled as mc
from varp.mvarp.metrics import metrics as sphere_metrics
from varp.mvarp.setups import sphere_setup
from varp.paths import DATA
from varp.studies import maps
from varp.tables import read_settings

KELLY_SETTINGS = read_settings(DATA / "metric_settings.csv", "kelly")
SPHERE_SETTINGS = read_settings(DATA / "metric_settings.csv", "sphere")
RADII = dict(arrival_radius=0.5, collision_radius=0.25)
LOCAL = dict(workers=1, progress=False)
STATE = ["x", "y", "u", "v", "theta", "omega"]


def grid(n, lo=-4.0, hi=16.0):
    g = lo + (np.arange(n) + 0.5) * (hi - lo) / n
    X, Y = np.meshgrid(g, g)
    return {"start_x": X.ravel(), "start_y": Y.ravel()}


# --- the Kelly batch against varp.kelly.model.simulate ------------------------------------------------

@pytest.mark.parametrize("exp", ["fig03", "fig06", "fig10"])
def test_batch_final_state_and_summaries_match_simulate_and_metrics(exp):
    setup = kelly_setup(exp)
    run = setup.simulate()
    m = kelly_metrics(run, setup, KELLY_SETTINGS)
    full = kc.batch(setup, stop_on=(), **RADII, **LOCAL).iloc[0]
    assert np.allclose(full[STATE].to_numpy(float), run.iloc[-1][STATE].to_numpy(float), rtol=0, atol=1e-9)
    assert full["t_end"] == pytest.approx(setup.t_final)
    assert full["min_target_distance"] == pytest.approx(m["min_target_distance"], abs=1e-12)
    assert full["min_obstacle_distance"] == pytest.approx(m["closest_obstacle"], abs=1e-12)
    assert full["peak_thrust"] == pytest.approx(m["peak_thrust"], abs=1e-12)
    early = kc.batch(setup, **RADII, **LOCAL).iloc[0]
    assert early["outcome"] == "reached"
    assert early["arrival_time"] == pytest.approx(m["arrival_time"]) == pytest.approx(early["t_end"])
    # stopped at arrival: the state then is the run's row at that time
    row = run.iloc[int(round(early["t_end"] / setup.h))]
    assert np.allclose(early[STATE].to_numpy(float), row[STATE].to_numpy(float), rtol=0, atol=1e-9)


def test_outcomes_and_early_stops():
    setup = kelly_setup("fig08", {"t_final": 100})
    starts = {"start_x": [11.0, 6.8, 0.0, 20.0], "start_y": [11.5, 9.4, 0.0, 20.0]}
    out = kc.batch(setup, starts, **RADII, **LOCAL)
    assert out["outcome"].tolist() == ["reached", "collided", "timed_out", "reached"]
    assert out.loc[0, "t_end"] == out.loc[0, "arrival_time"] < 100
    assert out.loc[1, "t_end"] == out.loc[1, "collision_time"] == 0.0      # 0.2 m from O1 at the start
    assert out.loc[2, "t_end"] == 100.0 and math.isnan(out.loc[2, "arrival_time"])
    assert out.loc[1, "min_obstacle_distance"] <= 0.25
    # without stopping, the collided start runs on and its first event stays the outcome
    on = kc.batch(setup, {k: v[1:2] for k, v in starts.items()}, stop_on=("reached",), **RADII, **LOCAL)
    assert on.loc[0, "outcome"] == "collided" and on.loc[0, "t_end"] > 0.0


def test_varied_columns_are_those_of_the_table():
    base = kelly_setup("fig03")
    vary = {"alpha": [0.2, 0.5], "theta0_deg": [46.0, 10.0], "Ca_T": [4.0, 6.0], "target_x": [12.0, 11.0]}
    out = kc.batch(base, vary, stop_on=(), **RADII, **LOCAL)
    for i in range(2):
        one = kelly_setup("fig03", {k: v[i] for k, v in vary.items()})
        last = one.simulate().iloc[-1]
        assert np.allclose(out.loc[i, STATE].to_numpy(float), last[STATE].to_numpy(float), atol=1e-9)
    assert list(out.columns[:4]) == list(vary)


# --- the S^2 batch against varp.mvarp.model.simulate and varp.mvarp.metrics -------------------------

@pytest.mark.parametrize("panel, method", [("fig15a", "euler"), ("fig15d", "euler"), ("fig17", "euler"),
                                           ("fig19", "heun"), ("fig15b", "heun")])
def test_sphere_summaries_match_mvarp_and_sphere_metrics(panel, method):
    setup = sphere_setup(panel, method=method)
    run = setup.simulate()
    m = sphere_metrics(run, setup, SPHERE_SETTINGS)
    o = mc.batch(setup, arrival_radius=SPHERE_SETTINGS["arrival_radius"],
                     capture_radius=SPHERE_SETTINGS["capture_radius"], **LOCAL).iloc[0]
    last = run.iloc[-1][["x1", "x2", "x3", "v1", "v2", "v3"]].to_numpy(float)
    assert np.allclose(o[["x1", "x2", "x3", "v1", "v2", "v3"]].to_numpy(float), last, rtol=0, atol=1e-9)
    assert o["last_step"] == setup.steps and o["outcome"] in ("reached", "timed_out")
    assert o["min_target_distance"] == pytest.approx(m["min_target_distance"], abs=1e-12)
    assert (o["arrival_step"] if not math.isnan(o["arrival_step"]) else -1) == \
        (m["arrival_step"] if not math.isnan(m["arrival_step"]) else -1)
    assert (not math.isnan(o["capture_step"])) == bool(m["captured"])
    assert o["fraction_near"] == pytest.approx(m["fraction_near"], abs=1e-12)
    assert o["median_distance_second_half"] == pytest.approx(m["median_distance_second_half"], abs=1e-12)
    assert o["coverage"] == pytest.approx(m["coverage"], abs=1e-12)
    if setup.obstacles:
        assert o["min_obstacle_distance"] == pytest.approx(m["closest_obstacle"], abs=1e-12)


def test_sphere_vary_reaims_the_start_velocity_like_sphere_setup():
    base = sphere_setup("fig15a")
    vary = {"alpha": [2.0, 3.0], "Ca_T": [3.0, 5.0], "aim0": [10.0, -20.0], "speed0": [0.5, 0.3]}
    out = mc.batch(base, vary, arrival_radius=0.1, capture_radius=0.2, **LOCAL)
    for i in range(2):
        one = sphere_setup("fig15a", {k: v[i] for k, v in vary.items()})
        last = one.simulate().iloc[-1][["x1", "x2", "x3"]].to_numpy(float)
        assert np.allclose(out.loc[i, ["x1", "x2", "x3"]].to_numpy(float), last, atol=1e-9)


def test_sphere_collision_stops_the_run():
    setup = sphere_setup("fig17")
    free = mc.batch(setup, arrival_radius=0.1, capture_radius=0.2, **LOCAL).iloc[0]
    hit = mc.batch(setup, arrival_radius=0.1, capture_radius=0.2,
                       collision_radius=free["min_obstacle_distance"] + 1e-6, **LOCAL).iloc[0]
    assert free["outcome"] == "reached" and free["last_step"] == setup.steps
    assert hit["outcome"] == "collided" and hit["last_step"] == hit["collision_step"] < setup.steps


# --- same result wherever it runs ----------------------------------------------------------------------

def test_same_result_in_process_in_the_pool_in_any_chunking_and_any_order():
    setup = kelly_setup("fig08", {"t_final": 60})
    vary = grid(6)
    a = kc.batch(setup, vary, **RADII, **LOCAL)
    b = kc.batch(setup, vary, **RADII, workers=2, chunk_size=5, progress=False)
    c = kc.batch(setup, vary, **RADII, workers=1, chunk_size=7, progress=False)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    pd.testing.assert_frame_equal(a, c, check_exact=True)
    perm = np.random.default_rng(0).permutation(len(a))
    d = kc.batch(setup, {k: v[perm] for k, v in vary.items()}, **RADII, **LOCAL)
    pd.testing.assert_frame_equal(a.iloc[perm].reset_index(drop=True), d, check_exact=True)


def test_chunks_on_threads_are_the_process_pools_chunks():
    """run_chunks runs the compiled chunks on threads of this process (they release the GIL): the
    same summaries, bit for bit, as the same chunks on the process pool."""
    setup = kelly_setup("fig08", {"t_final": 60})
    state0, alpha, src, robot = kc._kelly_arrays(setup, grid(4), 16)
    shared = (robot, setup.h, 6000, False, RADII["arrival_radius"], RADII["collision_radius"], True, True)
    tasks = [(state0[a:a + 4], alpha[a:a + 4], src[a:a + 4]) + shared for a in range(0, 16, 4)]
    on_threads = batch.map_tasks(kc._kelly_chunk, tasks, workers=2, progress=False, threads=True)
    on_processes = batch.map_tasks(kc._kelly_chunk, tasks, workers=2, progress=False)
    assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(on_threads, on_processes))


def test_a_dask_local_cluster_gives_the_local_result():
    distributed = pytest.importorskip("distributed")
    setup = kelly_setup("fig09", {"t_final": 40})
    vary = grid(5)
    local = kc.batch(setup, vary, **RADII, workers=2, progress=False)
    sp = sphere_setup("fig15a")
    svary = {"alpha": np.linspace(1.0, 5.0, 6), "Ca_T": np.linspace(2.0, 8.0, 6)}
    slocal = mc.batch(sp, svary, arrival_radius=0.1, capture_radius=0.2, steps=300, **LOCAL)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        remote = kc.batch(setup, vary, **RADII, client=client, chunk_size=4, progress=False)
        sremote = mc.batch(sp, svary, arrival_radius=0.1, capture_radius=0.2, steps=300,
                               client=client, progress=False)
    pd.testing.assert_frame_equal(local, remote, check_exact=True)
    pd.testing.assert_frame_equal(slocal, sremote, check_exact=True)


SCRIPT = """
import json, numpy as np
from varp.kelly import compiled as kc
from varp.kelly.setups import kelly_setup
from varp.mvarp import compiled as mc
from varp.mvarp.setups import sphere_setup
k = kc.batch(kelly_setup("fig06", {"t_final": 3}), {"start_x": [0.0, 5.0], "start_y": [0.0, 7.0]},
                arrival_radius=0.5, collision_radius=0.25, workers=1, progress=False)
s = mc.batch(sphere_setup("fig20a", method="heun"), {"alpha": [2.0, 4.0]}, arrival_radius=0.1,
                 capture_radius=0.2, steps=60, workers=1, progress=False)
t = kc.trajectory(kelly_setup("fig03", {"t_final": 2}, method="rk4"))
print(json.dumps([k.drop(columns="outcome").to_numpy().tolist(), s.drop(columns="outcome").fillna(-1).to_numpy().tolist(),
                  t.to_numpy().tolist()]))
"""


def test_numba_disable_jit_runs_the_same_loops_and_gives_the_same_numbers():
    outs = []
    for flag in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=flag)
        res = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                             timeout=120, check=True)
        outs.append(json.loads(res.stdout))
    for jit, plain in zip(*outs):
        assert np.array_equal(np.array(jit, dtype=float), np.array(plain, dtype=float), equal_nan=True)


# --- progress bar ---------------------------------------------------------------------------------------

def test_progress_bar_rules(monkeypatch):
    monkeypatch.setenv("VARP_BATCH", "1")
    assert batch.show_progress(None) is False
    assert batch.show_progress(True) is True
    monkeypatch.delenv("VARP_BATCH")
    assert batch.show_progress(False) is False
    with pytest.raises(ValueError, match="progress must be None, True or False, got 'yes'"):
        batch.show_progress("yes")


def test_progress_bar_goes_to_stderr_only(capsys):
    kc.batch(kelly_setup("fig02", {"t_final": 1}), {"start_x": [0.0, 1.0]}, **RADII, workers=1,
                progress=True)
    captured = capsys.readouterr()
    assert "batch fig02" in captured.err and "2/2" in captured.err and captured.out == ""


# --- maps ------------------------------------------------------------------------------------------------

def test_maps_table_and_a_tiny_basin():
    rows = maps.map_rows()
    assert {"basin_fig08", "basin_fig09", "sphere_alpha_Ca"} <= set(rows)
    assert all(r["grid_n"] >= 100 for k, r in rows.items() if k.startswith("basin"))
    assert rows["sphere_alpha_Ca"]["grid_n"] >= 50
    m = maps.outcome_map("basin_fig08", grid_n=3, **LOCAL)
    assert m.shape == (3, 3) and set(m.labels.ravel()) <= set(maps.KELLY_CATEGORIES)
    assert m.counts()["cells"].sum() == 9
    x, y = np.meshgrid(m.x, m.y)
    theta = m.table["theta0_deg"].to_numpy().reshape(3, 3)
    assert np.allclose(theta, np.degrees(np.arctan2(12.0 - y, 12.0 - x)) + 1.0)   # aimed like Fig 8
    assert m.label_at(12.0, 12.0) == "reached"


def test_sphere_regimes_classification():
    table = pd.DataFrame({"outcome": ["reached", "reached", "timed_out", "collided"],
                          "arrival_step": [10.0, 5.0, np.nan, np.nan],
                          "capture_step": [12.0, np.nan, np.nan, np.nan],
                          "median_distance_second_half": [0.05, 0.3, 1.5, 0.1]})
    assert maps.classify_sphere(table, 0.2, 0.5).tolist() == ["reaches", "orbits", "wanders", "collided"]


# --- bad input -------------------------------------------------------------------------------------------

FIG03 = kelly_setup("fig03")
FIG15 = sphere_setup("fig15a")


@pytest.mark.parametrize("kwargs, match", [
    (dict(vary={"speed": [1.0]}), r"vary: 'speed' is not a column a Kelly batch can vary; known: start_x"),
    (dict(vary={"alpha": [0.2, math.nan]}), r"vary\['alpha'\] must be finite, got nan"),
    (dict(vary={"alpha": [[0.2]]}), r"vary\['alpha'\] must be a 1-D array .* got shape \(1, 1\)"),
    (dict(vary={"alpha": ["a"]}), r"vary\['alpha'\] must be numbers"),
    (dict(vary={"start_x": [0.0, 1.0], "start_y": [0.0]}), r"vary: the arrays must have one length"),
    (dict(vary={"start_x": []}), r"vary: empty array"),
    (dict(vary=[1.0]), r"vary must be a dict"),
    (dict(vary={"alpha": [0.2, -1.0]}), r"alpha must be > 0, got -1\.0"),
    (dict(vary={"Ca_T": [-1.0]}), r"Ca_T must be >= 0, got -1\.0"),
    (dict(vary={"la_T": [0.0]}), r"la_T must be > 0 where Ca_T = 4\.0 is non-zero, got 0\.0"),
    (dict(stop_on=("arrived",)), r"stop_on: unknown outcome 'arrived'"),
    (dict(stop_on=("timed_out",)), r"stop_on: unknown outcome 'timed_out'"),
    (dict(workers=0), r"workers must be a whole number > 0, got 0"),
    (dict(workers=1.5), r"workers must be a whole number > 0, got 1\.5"),
    (dict(chunk_size=0), r"chunk_size must be a whole number > 0, got 0"),
    (dict(arrival_radius=-0.1), r"arrival_radius must be >= 0, got -0\.1"),
    (dict(collision_radius=math.inf), r"collision_radius must be finite, got inf"),
    (dict(client="localhost:8786"), r"client must be a dask.distributed.Client"),
    (dict(progress=1), r"progress must be None, True or False, got 1"),
    (dict(setup="fig03"), r"setup must be a varp.kelly.setups.KellySetup"),
    (dict(setup=replace(FIG03, h=0.0)), r"h must be > 0, got 0\.0"),
    (dict(setup=replace(FIG03, t_final=-1.0)), r"t_final must be > 0, got -1\.0"),
    (dict(setup=replace(FIG03, method="heun")), r"setup.method must be one of \('euler', 'rk4'\)"),
])
def test_kelly_batch_bad_input(kwargs, match):
    args = dict(setup=FIG03, vary=None, **RADII, workers=1, progress=False)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        kc.batch(args.pop("setup"), args.pop("vary"), **args)


@pytest.mark.parametrize("kwargs, match", [
    (dict(vary={"start_x": [0.0]}), r"vary: 'start_x' is not a column a sphere batch can vary"),
    (dict(vary={"alpha": [math.inf]}), r"vary\['alpha'\] must be finite, got inf"),
    (dict(vary={"x0_lon": [45.0]}), r"target coincides with x = .* \(start 0\): no direction to aim at"),
    (dict(vary={"target_lon": [180.0]}), r"antipodal"),
    (dict(steps=0), r"steps must be a whole number > 0, got 0"),
    (dict(capture_radius=-1.0), r"capture_radius must be >= 0, got -1\.0"),
    (dict(setup=replace(FIG15, h=-0.01)), r"h must be > 0, got -0\.01"),
    (dict(setup=replace(FIG15, method="rk4")), r"setup.method must be one of \('euler', 'heun'\)"),
    (dict(setup=FIG03), r"setup must be a varp.mvarp.setups.MvarpSetup"),
])
def test_sphere_batch_bad_input(kwargs, match):
    args = dict(setup=FIG15, vary=None, arrival_radius=0.1, capture_radius=0.2, workers=1, progress=False)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        mc.batch(args.pop("setup"), args.pop("vary"), **args)


def test_bad_map_requests():
    with pytest.raises(ValueError, match=r"map 'basin_fig99' is not in data/maps.csv; known: basin_fig08"):
        maps.outcome_map("basin_fig99")
    with pytest.raises(ValueError, match=r"grid_n must be a whole number > 0, got 0"):
        maps.outcome_map("basin_fig08", grid_n=0)


def test_bad_maps_table(tmp_path):
    text = (DATA / "maps.csv").read_text().replace("basin_fig08,kelly,fig08,start_x", "basin_fig08,kelly,fig08,speed", 1)
    (tmp_path / "maps.csv").write_text(text)
    with pytest.raises(ValueError, match=r"map basin_fig08\), column 'x_param': 'speed' is not a column"):
        maps.map_rows(tmp_path / "maps.csv")


def test_an_unstable_step_is_refused_before_the_batch_runs():
    unstable = replace(kelly_setup("fig03"), h=5.0)
    with pytest.raises(ValueError, match=r"h = 5\.0 is at or beyond the stability limit .* h < 2 m/mu .*: 2\.289"):
        kc.batch(unstable, {"start_x": [0.0]}, **RADII, **LOCAL)
    with pytest.raises(ValueError, match=r"h < 2\.78529 m/mu .*: 3\.188"):
        kc.trajectory(replace(kelly_setup("fig03", {"t_final": 50}), h=3.5, method="rk4"))


def test_a_diverging_trajectory_is_reported_not_returned_as_nan(monkeypatch):
    # With the stability check out of the way, the loop's own guard still reports the divergence.
    monkeypatch.setattr(kc.model, "check_step", lambda h, robot, method: h)
    setup = replace(kelly_setup("fig03"), h=5.0, t_final=5000.0)
    with pytest.raises(ValueError, match=r"kelly.compiled.batch: trajectory 0 .* became non-finite at step \d+"):
        kc.batch(setup, {"start_x": [0.0]}, **RADII, **LOCAL)


def test_a_batch_too_big_for_memory_is_refused(monkeypatch):
    monkeypatch.setenv("VARP_MEMORY_LIMIT", "100K")
    with pytest.raises(ValueError, match=r"trajectories = 1000 would need 1\.16 MiB for their source tables.* limit of 100 KiB"):
        kc.batch(FIG03, {"start_x": np.zeros(1000)}, **RADII, **LOCAL)
    with pytest.raises(ValueError, match=r"trajectories = 1000 would need"):
        mc.batch(FIG15, {"alpha": np.ones(1000)}, arrival_radius=0.1, capture_radius=0.2, **LOCAL)
    with pytest.raises(ValueError, match=r"grid_n = 100 would need .* for the 100 x 100 cells"):
        maps.outcome_map("basin_fig08", grid_n=100)
