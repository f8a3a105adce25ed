"""The claims' readings: one definition per kind (data/claim_kinds.csv), used unchanged by every row;
three verdicts (holds / fails / inconclusive within a kind's margin); the Wilson interval of the
support study; and the unstated priors, whose `chosen` values are our figures' geometry."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from varp import claims as C
from varp.kelly.setups import kelly_rows, kelly_setup, scene_overrides as kelly_scene
from varp.mvarp.setups import scene_overrides as sphere_scene, sphere_rows
from varp.paths import DATA
from varp.studies import support as S

ROOT = Path(__file__).resolve().parents[1]
TABLES = {"kelly": DATA / "kelly_claims.csv", "sphere": DATA / "sphere_claims.csv",
          "swarm": DATA / "swarm_claims.csv", "fleet": DATA / "fleet_claims.csv",
          "sphere_fleet": DATA / "sphere_fleet_claims.csv", "so3": DATA / "attitude_claims.csv",
          "energy": DATA / "energy_claims.csv"}
#: Tables whose model is also another table's (read with that model's kinds).
MORE_TABLES = [("kelly", DATA / "corridor_claims.csv"), ("numerics", DATA / "numerics_claims.csv"),
               ("profile", DATA / "profile_claims.csv"), ("kelly", DATA / "robot_claims.csv")]
ALL_TABLES = [*TABLES.items(), *MORE_TABLES]


def test_every_row_uses_its_kind_unchanged():
    kinds = C.read_kinds()
    for model, path in ALL_TABLES:
        header = path.read_text().splitlines()
        header = next(line for line in header if not line.startswith("#")).split(",")
        assert not {"metric", "op", "threshold"} & set(header), f"{path.name} carries its own thresholds"
        for c in C.read_claims(path, model):
            name = c["kind"].split()[-1]
            k = C.kind_of(kinds, name, model)
            assert (c["metric"], c["op"], c["threshold"], c["margin"], c["cls"]) == \
                   (k["metric"], k["op"], k["threshold"], k["margin"], k["cls"]), c["claim"]
            assert c["negated"] == c["kind"].startswith("not ")


def test_kinds_are_few_and_every_kind_is_used():
    kinds = C.read_kinds()
    rows = [c for m, p in ALL_TABLES for c in C.read_claims(p, m)]
    names = {k for k, _ in kinds}
    assert len(names) < 0.4 * len(rows)
    assert names == {c["kind"].split()[-1] for c in rows}


def test_comparative_kinds_need_a_reference_and_absolute_ones_refuse_it(tmp_path):
    bad = tmp_path / "claims.csv"
    bad.write_text("experiment,claim,kind,reference,source,expected,why\nfig04,x,quicker_than,,stated,holds,y\n")
    with pytest.raises(ValueError, match="needs a reference"):
        C.read_claims(bad, "kelly")
    bad.write_text("experiment,claim,kind,reference,source,expected,why\nfig02,x,reaches,fig03,stated,holds,y\n")
    with pytest.raises(ValueError, match="takes no reference"):
        C.read_claims(bad, "kelly")
    bad.write_text("experiment,claim,kind,reference,source,expected,why\nfig02,x,arrives,,stated,holds,y\n")
    with pytest.raises(ValueError, match="kind 'arrives' is not defined for model 'kelly'"):
        C.read_claims(bad, "kelly")
    bad.write_text("experiment,claim,kind,reference,source,expected,why\nfig02,x,reaches,,stated,maybe,y\n")
    with pytest.raises(ValueError, match="'maybe' is not one of"):
        C.read_claims(bad, "kelly")
    bad.write_text("experiment,claim,kind,reference,source,expected,why\nfig02,x,reaches,,heard,holds,y\n")
    with pytest.raises(ValueError, match="column 'source': 'heard' is not one of"):
        C.read_claims(bad, "kelly")


def test_a_kind_is_defined_once_per_model(tmp_path):
    path = tmp_path / "kinds.csv"
    row = "reaches,kelly,absolute,min_target_distance,<=,0.5,0.1,why\n"
    path.write_text(",".join(C.KIND_COLUMNS) + "\n" + row + row)
    with pytest.raises(ValueError, match="defined twice"):
        C.read_kinds(path)
    path.write_text(",".join(C.KIND_COLUMNS) + "\n" + row.replace("0.1,why", "0.1 0.2,why"))
    with pytest.raises(ValueError, match="must be numbers"):
        C.read_kinds(path)
    path.write_text(",".join(C.KIND_COLUMNS) + "\n" + "x,all,absolute,m,==,1,0.1,why\n")
    with pytest.raises(ValueError, match="0 for '==' and 'in'"):
        C.read_kinds(path)


@pytest.mark.parametrize("value, op, threshold, margin, negated, verdict", [
    (0.3, "<=", 0.5, 0.1, False, "holds"),
    (0.451, "<=", 0.5, 0.1, False, "inconclusive"),  # the grey zone is [0.45, 0.55]
    (0.549, "<=", 0.5, 0.1, False, "inconclusive"),
    (0.56, "<=", 0.5, 0.1, False, "fails"),
    (0.56, "<=", 0.5, 0.1, True, "holds"),
    (0.5, "<=", 0.5, 0.1, True, "inconclusive"),     # negation keeps the grey zone
    (1.0, ">=", 1.0, 0.0, False, "holds"),           # margin 0: no grey zone
    (1.0, ">", 1.0, 0.0, False, "fails"),
    (-1.0, "==", -1.0, 0.0, False, "holds"),
    (0.0, "==", -1.0, 0.0, True, "holds"),
    (200.0, "in", (175.0, 225.0), 0.0, False, "holds"),
    (226.0, "in", (175.0, 225.0), 0.0, False, "fails"),
    (math.nan, "<=", 0.5, 0.1, False, "fails"),
    (math.nan, "<=", 0.5, 0.1, True, "fails"),       # undefined supports neither reading
])
def test_verdict(value, op, threshold, margin, negated, verdict):
    assert C.verdict(value, op, threshold, margin, negated) == verdict


def test_comparisons_are_judged_on_the_ratio_with_the_margin():
    kinds = C.read_kinds()
    k = kinds[("wider_path", "all")]
    claims = [dict(experiment="a", claim=f"c{i}", kind="wider_path", negated=False, cls=k["cls"],
                   metric=k["metric"], op=k["op"], threshold=k["threshold"], margin=k["margin"],
                   reference="b", expected="holds", why="") for i in range(3)]
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": 3.35}, "b": {"max_path_offset": 3.08}})
    assert table["verdict"].tolist() == ["inconclusive"] and table["flips_at"].iloc[0] == pytest.approx(1.09, abs=0.005)
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": 3.5}, "b": {"max_path_offset": 3.08}})
    assert table["verdict"].tolist() == ["holds"]
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": 2.0}, "b": {"max_path_offset": 3.08}})
    assert table["verdict"].tolist() == ["fails"]
    # an undefined reference leaves the comparison undecided; an undefined value of its own fails
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": 2.0}, "b": {"max_path_offset": math.nan}})
    assert table["verdict"].tolist() == ["inconclusive"]
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": math.nan}, "b": {"max_path_offset": 3.08}})
    assert table["verdict"].tolist() == ["fails"]
    table = C.evaluate(claims[:1], {"a": {"max_path_offset": math.nan}, "b": {"max_path_offset": math.nan}})
    assert table["verdict"].tolist() == ["fails"]


def test_counts_leave_by_construction_rows_out():
    table = pd.DataFrame({"verdict": ["holds", "holds", "fails", "inconclusive"],
                          "cls": ["absolute", "construction", "comparative", "absolute"]})
    assert C.counts(table) == {"holds": 1, "fails": 1, "inconclusive": 1, "by construction": 1}


def test_check_names_a_flipped_verdict():
    table = pd.DataFrame([dict(experiment="fig02", claim="reaches", metric="m", value=1.0, rule="<= 0.5",
                               verdict="fails", expected="holds")])
    with pytest.raises(AssertionError, match="fig02: 'reaches'.*now fails, recorded holds"):
        C.check(table)


# ---- the Wilson interval --------------------------------------------------------------------------

@pytest.mark.parametrize("k, n, low, high", [
    (0, 10, 0.0, 0.2775), (10, 10, 0.7225, 1.0), (50, 100, 0.4038, 0.5962), (1, 200, 0.0009, 0.0278),
    (81, 263, 0.2553, 0.3662),   # Wilson (1927) score interval, z = 1.96, by hand
])
def test_wilson_interval(k, n, low, high):
    lo, hi = C.wilson(k, n)
    assert (round(lo, 4), round(hi, 4)) == (low, high)


def test_wilson_interval_contains_the_share_and_narrows_with_n():
    for n in (5, 50, 500):
        for k in range(0, n + 1, max(1, n // 5)):
            lo, hi = C.wilson(k, n)
            assert 0.0 <= lo <= k / n <= hi <= 1.0
    assert np.diff([C.wilson(n // 2, n)[1] - C.wilson(n // 2, n)[0] for n in (10, 100, 1000)]).max() < 0
    with pytest.raises(ValueError, match="0 <= k <= n"):
        C.wilson(3, 2)


# ---- the priors -----------------------------------------------------------------------------------

def _route(row):
    sx, sy = row["start_x"], row["start_y"]
    D = math.hypot(row["target_x"] - sx, row["target_y"] - sy)
    ea = ((row["target_x"] - sx) / D, (row["target_y"] - sy) / D)
    along = [((x - sx) * ea[0] + (y - sy) * ea[1]) for x, y in zip(row["obstacles_x"], row["obstacles_y"])]
    lateral = [(-(x - sx) * ea[1] + (y - sy) * ea[0]) for x, y in zip(row["obstacles_x"], row["obstacles_y"])]
    return D, math.degrees(math.atan2(ea[1], ea[0])), along, lateral


def test_the_chosen_values_of_the_priors_are_our_geometry():
    rows = kelly_rows()
    for p in S.read_priors("kelly"):
        for exp in (p["applies"] or rows):
            D, bearing, along, lateral = _route(rows[exp])
            got = {"route_scale": 1.0, "target_bearing_deg": bearing,
                   "heading_offset_deg": rows[exp]["theta0_deg"] - bearing,
                   "wall_heading_offset_deg": rows[exp]["theta0_deg"] - bearing,
                   "initial_speed": math.hypot(rows[exp]["u0"], rows[exp]["v0"]),
                   "obstacle_along": along[0] / D if along else None,
                   "obstacle_lateral": lateral[0] if lateral else None,
                   "barrier_along": np.mean(along) / D if along else None,
                   "barrier_lateral": np.mean(lateral) if lateral else None,
                   "barrier_spacing": 1.0, "wall_lateral": np.mean(lateral) if lateral else None}[p["name"]]
            assert got == pytest.approx(p["chosen"], abs=0.006), (p["name"], exp)


def test_a_draw_of_the_chosen_values_rebuilds_our_scene():
    rows = kelly_rows()
    for exp, values in [("fig03", dict(route_scale=1.0, target_bearing_deg=45.0, heading_offset_deg=1.0,
                                       obstacle_along=0.75, obstacle_lateral=-math.sqrt(2))),
                        ("fig06", dict(route_scale=1.0, barrier_along=_route(rows["fig06"])[2][0] * 0 +
                                       np.mean(_route(rows["fig06"])[2]) / _route(rows["fig06"])[0],
                                       barrier_lateral=np.mean(_route(rows["fig06"])[3]), barrier_spacing=1.0))]:
        setup, moved = kelly_setup(exp), kelly_setup(exp, kelly_scene(rows[exp], values, exp))
        np.testing.assert_allclose([o.position for o in moved.obstacles], [o.position for o in setup.obstacles], atol=1e-12)
        np.testing.assert_allclose(moved.target.position, setup.target.position, atol=1e-12)
        assert moved.theta0 == pytest.approx(setup.theta0, abs=1e-12)
    row = sphere_rows()["fig20a"]
    assert sphere_scene(row, {"target_distance_deg": 45.0, "barrier_spacing": 1.0}) == \
        {"target_lon": 45.0, "obstacle_lat": "-5.0 0.0 5.0", "obstacle_lon": "40.0 40.0 40.0"}


def test_a_barrier_drawn_wider_and_off_the_route_moves_as_asked():
    row = kelly_rows()["fig06"]
    D, _, along, lateral = _route(row)
    over = kelly_scene(row, dict(route_scale=1.2, target_bearing_deg=90.0, barrier_along=0.5,
                                 barrier_lateral=1.0, barrier_spacing=1.25), "fig06")
    xs = [float(v) for v in over["obstacles_x"].split()]
    ys = [float(v) for v in over["obstacles_y"].split()]
    # bearing 90 degrees: along the route is +y, its left (+ lateral) is -x
    assert np.mean(ys) == pytest.approx(0.5 * 1.2 * D) and np.mean(xs) == pytest.approx(-1.0)
    spread = np.hypot(xs[-1] - xs[0], ys[-1] - ys[0])
    assert spread == pytest.approx(1.25 * math.hypot(along[-1] - along[0], lateral[-1] - lateral[0]))


def test_priors_refuse_a_chosen_value_outside_the_range(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text(",".join(S.PRIOR_COLUMNS) + "\nsphere,mu,2,6,,all,none,7,why\n")
    with pytest.raises(ValueError, match="chosen 7.0 is outside"):
        S.read_priors("sphere", path)


def test_the_support_study_is_deterministic_and_counts_draws():
    a = S.support("sphere", 2, seed=3, workers=1, progress=False)
    b = S.support("sphere", 2, seed=3, workers=1, progress=False)
    pd.testing.assert_frame_equal(a, b)
    assert (a["draws"] == 2).all() and set(a["holds_fraction"]) <= {0.0, 0.5, 1.0}
    assert a["verdict"].tolist() == [c["expected"] for c in C.read_claims(TABLES["sphere"], "sphere")]
    with pytest.raises(ValueError, match="draws must be a whole number >= 1"):
        S.support("sphere", 0)


def test_typical_or_lucky():
    assert [S.typical("holds", 0.5), S.typical("holds", 0.49), S.typical("fails", 0.2),
            S.typical("fails", 0.8), S.typical("inconclusive", 0.9)] == ["typical", "lucky", "typical", "lucky", "-"]


@pytest.mark.slow   # make figures' path through notebook 07 (a kernel, two draws of every model): `make check`
def test_notebook_07_runs_a_few_draws_through_papermill(tmp_path):
    """CI's small study: papermill parameters give 2 draws, written to a temporary folder."""
    out = tmp_path / "07.ipynb"
    res = subprocess.run([sys.executable, "-m", "papermill", "--cwd", str(ROOT / "notebooks"), "--no-progress-bar",
                          str(ROOT / "notebooks" / "07_unstated_parameters.ipynb"), str(out),
                          "-p", "draws", "2", "-p", "robustness_draws", "1", "-p", "write_dir", str(tmp_path),
                          "-p", "figures_dir", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    for name, n in (("claim_support.csv", 2), ("claim_robustness.csv", 1)):
        table = pd.read_csv(tmp_path / name)
        assert set(table["model"]) == {"kelly", "sphere"} and (table["draws"] == n).all()
    assert all((tmp_path / f"support_unstated_{m}.png").stat().st_size > 10_000 for m in ("kelly", "sphere"))
