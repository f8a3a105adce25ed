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
from varp.studies import robot_report as RR

MACHINES = R.robot_machines()
TABLE = (DATA / "robot_experiments.csv").read_text()


def test_the_notebooks_first_cell_states_the_committed_results():
    nb = nbformat.read(ROOT / "notebooks" / "10_robot_as_built.ipynb", 4)
    assert nb.cells[0].source == RR.first_cell(pd.read_csv(R.ROBOT_SUPPORT))


def test_the_ideal_machine_is_the_papers_run_bit_for_bit():
    for e in ("fig03", "fig08", "fig11"):
        a = trajectory(MACHINES["ideal"].setup(e))
        b = trajectory(kelly_setup(e))
        assert list(a.columns) == model.COLUMNS and np.array_equal(a.to_numpy(), b.to_numpy())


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
    ideal = R.measured(MACHINES["ideal"], "fig02")[2]
    assert ideal["thrust_outside_limits_share"] > 0.01    # on ideal fans the law asks too much


def test_fan_limit_claims_hold_by_construction_only_on_fans_as_built():
    for name, machine in MACHINES.items():
        t = R.judge_machine(machine)
        fans = t[t["kind"] == "within_fan_limits"]
        figures = [e for e in machine.experiments if len(e) == len("fig02")]
        assert fans["experiment"].tolist() == figures      # one per paper figure the machine runs
        assert fans["construction"].all() == machine.fans_as_built
        assert not t[t["kind"] != "within_fan_limits"]["construction"].any()
        if machine.fans_as_built:
            assert (fans["verdict"] == "holds").all()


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


def test_a_run_that_meets_an_edge_stops_there_and_its_floor_claim_fails():
    run, setup, m = R.measured(MACHINES["floor"], "fig08")
    assert m["floor_hits"] == 1.0
    x, y = run["x"].iloc[-1], run["y"].iloc[-1]
    assert min(x, 6.5 - x, y, 7.0 - y) < setup.robot.r_f                  # the last row is the hit
    assert len(run) < model.n_steps(setup.t_final, setup.h) + 1
    t = R.judge_machine(MACHINES["floor"])
    assert t[(t["experiment"] == "fig08") & (t["kind"] == "on_floor")]["verdict"].tolist() == ["fails"]
    # one that keeps off the edges runs to t_f
    run, setup, m = R.measured(MACHINES["floor"], "fig03")
    assert m["floor_hits"] == 0.0 and len(run) == model.n_steps(setup.t_final, setup.h) + 1


def test_the_floor_leaves_out_the_clock_claims_and_runs_only_its_figures():
    claims = R.claims_on(MACHINES["floor"])
    assert {c["experiment"] for c in claims} <= set(MACHINES["floor"].experiments)
    assert not [c for c in claims if c["kind"].split()[-1] in R.CLOCK_KINDS]
    assert [c["experiment"] for c in claims if c["kind"] == "on_floor"] == ["fig03", "fig06", "fig08", "fig10"]
    assert not [c for c in R.claims_on(MACHINES["ideal"]) if c["kind"] == "on_floor"]


def test_a_draw_redraws_the_camera_on_whole_steps_and_the_scene():
    for seed in range(5):
        m, over = R.draw_overrides(MACHINES["floor"], seed)
        period = 1.0 / (m.camera.rate_hz * 0.01)
        assert abs(period - round(period)) < 1e-9 and 10 <= m.camera.rate_hz <= 50 + 1e-9
        assert abs(m.camera.latency / 0.01 - round(m.camera.latency / 0.01)) < 1e-9
        assert 0.5 <= m.floor[2] <= 1.5 and set(over) == set(m.experiments)
        m.setup("fig03", over["fig03"])                     # a drawn set-up is one the model accepts
    a, b = R.draw_overrides(MACHINES["camera"], 1), R.draw_overrides(MACHINES["camera"], 1)
    assert a == b and a != R.draw_overrides(MACHINES["camera"], 2)


def test_support_shares_are_those_of_the_draws():
    table = R.support(["clipped"], draws=2, workers=1)
    by_hand = [R.judge_draw("clipped", i) for i in range(2)]
    shares = [np.mean([d[i] == "holds" for d in by_hand]) for i in range(len(table))]
    assert np.allclose(table["holds_fraction"], np.round(shares, 3))
    assert (table["verdict"].tolist() == R.judge_machine(MACHINES["clipped"])["verdict"].tolist())


def test_the_fleets_on_fans_as_built():
    ideal = R.judge_fleets(MACHINES["ideal"])
    C.check(ideal)                                              # notebook 08's verdicts, unchanged
    built = R.judge_fleets(MACHINES["allocated"])
    fans = built[built["kind"] == "within_fan_limits"]
    assert fans["construction"].all() and (fans["verdict"] == "holds").all()
    assert not built[built["kind"] != "within_fan_limits"]["construction"].any()
    with pytest.raises(ValueError, match="machine 'floor' has a camera"):
        R.judge_fleets(MACHINES["floor"])


def test_the_allocation_table_lists_every_claim_it_changes():
    table = pd.concat([R.judge_machine(MACHINES[n]) for n in ("clipped", "allocated")], ignore_index=True)
    table["holds_fraction"] = 0.0
    rec = RR.recovered(table)
    wide = R.survival(table, ["clipped", "allocated"])
    assert len(rec) == int((wide["clipped"] != wide["allocated"]).sum()) > 0


def test_the_map_of_fan_limits_and_alpha():
    m = R.fan_alpha_map([0.05, 4.5], [0.2], allocation="clip")
    assert m["reaches"].tolist() == ["fails", "holds"]     # 5 cN fans cannot carry the robot to the target
    with pytest.raises(ValueError, match="F_max must be > 0"):
        R.fan_alpha_map([0.0], [0.2])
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
