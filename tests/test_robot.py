"""Notebook 10's study, the robot as built (varp/studies/robot.py): machines, the floor, the verdicts."""

import math
from dataclasses import replace

import nbformat
import numpy as np
import pandas as pd
import pytest

from varp import claims as C
from varp.kelly import model
from varp.kelly.compiled import trajectory
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.paths import DATA, ROOT
from varp.potentials import planar_gradient, planar_terms
from varp.studies import robot as R
from varp.studies import support as S
from varp.studies import robot_report as RR

MACHINES = R.robot_machines()
TABLE = (DATA / "robot_experiments.csv").read_text()


def test_the_notebooks_first_cell_states_the_committed_results():
    nb = nbformat.read(ROOT / "notebooks" / "10_robot_as_built.ipynb", 4)
    assert nb.cells[0].source == RR.first_cell(pd.read_csv(R.ROBOT_SUPPORT))


def test_the_verdicts_at_our_values_are_the_recorded_ones():
    RR.check_at_our_values()      # data/kelly_claims.csv on the ideal machine, data/robot_claims.csv
    committed = pd.read_csv(R.ROBOT_SUPPORT)
    now = pd.concat([R.judge_machine(m) for m in MACHINES.values()], ignore_index=True)
    assert len(now) == len(committed)
    assert RR.compare_committed(now) == []
    # the check can fail: one flipped verdict is named
    flipped = now.copy()
    flipped.loc[0, "verdict"] = "fails" if flipped.loc[0, "verdict"] != "fails" else "holds"
    assert len(RR.compare_committed(flipped)) == 1


def test_the_claims_read_the_thrusts_the_fans_exert():
    run, setup, m = R.measured(MACHINES["clipped"], "fig02")
    F = run[["FR", "FL"]].to_numpy()
    assert F.min() >= 0.0 and F.max() <= 4.5 and m["thrust_outside_limits_share"] == 0.0
    raw = trajectory(setup)
    assert (raw[["FR", "FL"]].to_numpy() < 0).any()       # the law asked for pull; the fans gave none
    # every thrust metric is the applied thrusts', computed here from the run's applied columns by hand
    FR, FL = raw["FR_applied"].to_numpy(), raw["FL_applied"].to_numpy()
    assert m["min_thrust"] == min(FR.min(), FL.min()) == 0.0
    assert m["mean_thrust"] == float(np.mean(0.5 * (FR + FL)))
    assert m["thrust_spread"] == 0.5 * (float(np.std(FR)) + float(np.std(FL)))
    ideal = R.measured(MACHINES["ideal"], "fig02")[2]
    assert ideal["thrust_outside_limits_share"] > 0.01    # on ideal fans the law asks too much
    assert ideal["min_thrust"] < 0.0


def test_fan_limit_claims_hold_by_construction_only_on_fans_as_built():
    for name, machine in MACHINES.items():
        t = R.judge_machine(machine)
        fans = t[t["kind"] == "within_fan_limits"]
        figures = [e for e in machine.experiments if len(e) == len("fig02")]
        assert fans["experiment"].tolist() == figures      # one per paper figure the machine runs
        assert (fans["cls"] == "construction").all() == machine.fans_as_built
        if machine.fans_as_built:
            assert (fans["verdict"] == "holds").all()
        else:
            assert (fans["verdict"] == "fails").sum() >= 3  # the ideal law asks for pull: it can fail


def test_the_floor_keeps_the_gradient_at_corresponding_points():
    row = kelly_rows()["fig06"]
    s = R.floor_scale(row, 6.5, 7.0, 1.0)
    plain, floor = kelly_setup("fig06"), MACHINES["floor_ideal"].setup("fig06")
    for p in [(3.0, 4.0), (8.0, 8.0), (11.0, 12.5)]:
        q = (floor.start[0] + s * (p[0] - plain.start[0]), floor.start[1] + s * (p[1] - plain.start[1]))
        g0 = planar_gradient(planar_terms(plain.sources), *p)
        g1 = planar_gradient(planar_terms(floor.sources), *q)
        assert np.allclose(g0, g1, rtol=1e-12, atol=1e-15)
    # the scene sits inside the floor with the margin to spare
    xs = [floor.start[0], floor.target.position[0], *(o.position[0] for o in floor.obstacles)]
    ys = [floor.start[1], floor.target.position[1], *(o.position[1] for o in floor.obstacles)]
    assert min(xs) >= 1.0 - 1e-9 and max(xs) <= 5.5 + 1e-9 and min(ys) >= 1.0 - 1e-9 and max(ys) <= 6.0 + 1e-9
    assert math.isclose(max(max(xs) - min(xs) - 4.5, max(ys) - min(ys) - 5.0), 0.0, abs_tol=1e-9)


def test_a_run_that_meets_an_edge_stops_there_and_its_claims_fail():
    run, setup, m = R.measured(MACHINES["floor"], "fig08")
    assert m["floor_hits"] == 1.0
    x, y = run["x"].iloc[-1], run["y"].iloc[-1]
    assert min(x, 6.5 - x, y, 7.0 - y) < setup.robot.r_f                  # the last row is the hit
    assert len(run) < model.n_steps(setup.t_final, setup.h) + 1
    t = R.judge_machine(MACHINES["floor"])
    fig08 = t[t["experiment"] == "fig08"]
    assert fig08[fig08["kind"] == "on_floor"]["verdict"].tolist() == ["fails"]
    # "trapped: does not reach" would hold on the cut run; a crash reproduces no trap
    judged = fig08[fig08["cls"] != "construction"]
    assert (judged["verdict"] == "fails").all() and judged["rule"].str.contains("hit the floor edge").sum() >= 2
    # one that keeps off the edges runs to t_f, its claims judged as they are
    run, setup, m = R.measured(MACHINES["floor"], "fig03")
    assert m["floor_hits"] == 0.0 and len(run) == model.n_steps(setup.t_final, setup.h) + 1
    assert not t[t["experiment"] == "fig03"]["rule"].str.contains("floor edge").any()


def test_the_floor_leaves_out_the_clock_claims_and_runs_only_its_figures():
    claims = R.claims_on(MACHINES["floor"])
    assert {c["experiment"] for c in claims} <= set(MACHINES["floor"].experiments)
    assert not [c for c in claims if c["kind"].split()[-1] in R.CLOCK_KINDS]
    assert [c["experiment"] for c in claims if c["kind"] == "on_floor"] == ["fig03", "fig06", "fig07", "fig08", "fig10",
                                                                          "fig10_nowall"]
    assert not [c for c in R.claims_on(MACHINES["ideal"]) if c["kind"] == "on_floor"]


def test_a_draw_redraws_the_camera_on_whole_steps_and_the_scene_independently():
    shares = []
    for seed in range(20):
        m, over = R.draw_overrides(MACHINES["floor"], seed)
        period = 1.0 / (m.camera.rate_hz * 0.01)
        assert abs(period - round(period)) < 1e-9 and 10 <= m.camera.rate_hz <= 50 + 1e-9
        assert abs(m.camera.latency / 0.01 - round(m.camera.latency / 0.01)) < 1e-9
        assert 0.5 <= m.floor[2] <= 1.5 and set(over) == set(m.experiments)
        setup = m.setup("fig03", over["fig03"])              # a drawn set-up is one the model accepts
        ours = MACHINES["floor"].setup("fig03")
        assert setup.camera == m.camera
        assert (setup.theta0, setup.obstacles[0].position) != (ours.theta0, ours.obstacles[0].position)
        # the camera's values are not the scene's draws in other units
        kelly = S.read_priors("kelly", prior="narrow")
        values = S.draw_values(kelly, seed)
        unit = {p["name"]: (values[p["name"]] - p["low"]) / (p["high"] - p["low"]) for p in kelly}
        shares.append((unit["target_bearing_deg"], m.camera.sigma_xy / 0.02))
    a, b = np.array(shares).T
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.9
    x, y = R.draw_overrides(MACHINES["camera"], 1), R.draw_overrides(MACHINES["camera"], 1)
    assert x == y and x != R.draw_overrides(MACHINES["camera"], 2)


def test_support_shares_are_those_of_the_draws():
    table = R.support(["clipped"], draws=2, workers=1)
    by_hand = [R.judge_draw("clipped", i) for i in range(2)]
    shares = [np.mean([d[i] == "holds" for d in by_hand]) for i in range(len(table))]
    assert np.allclose(table["holds_fraction"], np.round(shares, 3))
    assert table["verdict"].tolist() == R.judge_machine(MACHINES["clipped"])["verdict"].tolist()
    assert by_hand[0] != by_hand[1]                        # the draws reach the runs


def test_the_fleets_on_fans_as_built():
    ideal = R.judge_fleets(MACHINES["ideal"])
    C.check(ideal)                                              # notebook 08's verdicts, unchanged
    built = R.judge_fleets(MACHINES["allocated"])
    fans = built[built["kind"] == "within_fan_limits"]
    assert (fans["cls"] == "construction").all() and (fans["verdict"] == "holds").all()
    assert not (built[built["kind"] != "within_fan_limits"]["cls"] == "construction").any()
    with pytest.raises(ValueError, match="machine 'floor' has a camera"):
        R.judge_fleets(MACHINES["floor"])


def test_the_map_of_fan_limits_and_alpha():
    m = R.fan_alpha_map([0.05, 4.5], [0.2], allocation="clip")
    assert m["reaches"].tolist() == ["fails", "holds"]     # 5 cN fans cannot carry the robot to the target
    with pytest.raises(ValueError, match="F_max must be > 0"):
        R.fan_alpha_map([4.5, 0.0], [0.2])                   # refused before the first run, not after it
    with pytest.raises(ValueError, match="alpha must be finite"):
        R.fan_alpha_map([4.5], [0.2, float("nan")])
    with pytest.raises(ValueError, match="a value each"):
        R.fan_alpha_map([], [0.2])
    with pytest.raises(ValueError, match="allocation"):
        R.fan_alpha_map([1.0], [0.2], allocation="nearest")


@pytest.mark.parametrize("old, new, message", [
    (",0,4.5,clip,", ",0,,clip,", "F_min and F_max are both blank"),
    (",0,4.5,clip,", ",4.5,0,clip,", "F_min <= F_max"),
    (",0,4.5,clip,", ",0,4.5,nearest,", "allocation"),
    (",20,0.05,0.01,0.02,1,,,,all,", ",20,0.05,,0.02,1,,,,all,", "camera columns"),
    (",20,0.05,0.01,0.02,1,,,,all,", ",20,-0.05,0.01,0.02,1,,,,all,", "Camera.latency"),
    (",6.5,7.0,1.0,fig03 fig06", ",6.5,,1.0,fig03 fig06", "floor columns"),
    (",6.5,7.0,1.0,fig03 fig06", ",6.5,7.0,1.0,fig33 fig06", "fig33"),
])
def test_a_bad_machine_is_refused_naming_its_column(tmp_path, old, new, message):
    assert old in TABLE
    path = tmp_path / "robot_experiments.csv"
    path.write_text(TABLE.replace(old, new, 1))
    with pytest.raises(ValueError, match=message):
        R.robot_machines(path)


def test_bad_parameters_are_refused_before_any_run():
    with pytest.raises(ValueError, match="map_points"):
        RR.check_parameters(draws=2, map_points=1, figures_dir=None, write_dir=None)
    with pytest.raises(ValueError, match="floor_margin"):
        R.floor_scale(kelly_rows()["fig03"], 6.5, 7.0, 3.5)
    with pytest.raises(ValueError, match="machine"):
        R.support(["idael"], draws=1)
    assert replace(MACHINES["ideal"], fan_limits=(0.0, 9.0)).fans_as_built is False
