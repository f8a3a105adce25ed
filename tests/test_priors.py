"""The priors of the support study: narrow inside broad, no narrow range that makes a claim of its own
figure fail by itself, every value that is ours drawn, and the draws on a Dask cluster the same as here."""

import shutil
import socket
import subprocess
import sys
import time

import pytest

from varp.kelly.setups import kelly_rows
from varp.mvarp.setups import sphere_rows
from varp.studies import support as S

#: What each prior name redraws, as the table's columns (`chosen`) it stands for.
COVERS = {
    "kelly": {"route_scale": {"target_x", "target_y", "obstacles_x", "obstacles_y"},
              "target_bearing_deg": {"target_x", "target_y"}, "heading_offset_deg": {"theta0_deg"},
              "wall_heading_offset_deg": {"theta0_deg"}, "initial_speed": {"u0", "v0"}},
    "sphere": {"mu": {"mu"}, "target_distance_deg": {"target_lat", "target_lon"}, "aim0_deg": {"aim0"},
               "speed0": {"speed0"}, "alpha_scale": {"alpha"}, "steps_scale": {"steps"}, "la_T_scale": {"la_T"},
               "lr_T_scale": {"lr_T"}, "Cr_T_scale": {"Cr_T"}, "lr_O_scale": {"lr_O"},
               "obstacle_along_shift_deg": {"obstacle_lat", "obstacle_lon"},
               "obstacle_lateral_shift_deg": {"obstacle_lat", "obstacle_lon"}},
}
#: Values that are ours and are not drawn, and why (notebook 07 prints the priors; these are the rest).
NOT_DRAWN = {
    "kelly": {
        "start_x": "moving the whole scene is a symmetry (tests/test_symmetries.py)",
        "start_y": "as start_x", "omega0": "the robot starts without spin: the text's 'traverses ... directly'",
        "alpha": "the variants' alpha (0.1, 0.5 and Fig 5's at 0.2) is their point",
        "Ca_T": "fig09_swapped's swap is its point", "la_T": "as Ca_T", "psi": "fig02_psi0's psi = 0 is its point",
        "Cr_O": "fig10_nowall's C_r^O = 0 is its point", "beta": "fig03_beta9's doubled friction is its point",
        "t_final": "fig03_beta9's 600 s lets the slower robot arrive, as Figs 4 and 8's do"},
    "sphere": {"x0_lat": "every rotation of the sphere is a symmetry: the start is fixed, the target's distance drawn",
               "x0_lon": "as x0_lat", "Ca_O": "0: the obstacles only repel, as the paper's figures show"},
}


def test_every_value_that_is_ours_is_drawn_or_says_why():
    for model, rows in (("kelly", kelly_rows()), ("sphere", sphere_rows())):
        names = {p["name"] for p in S.read_priors(model)}
        covered = set().union(*(COVERS[model].get(n, set()) for n in names))
        if model == "kelly":
            covered |= {"obstacles_x", "obstacles_y"}   # obstacle_/barrier_/wall_ priors move them
        for exp, row in rows.items():
            left = set(row["chosen"]) - covered - set(NOT_DRAWN[model])
            assert not left, f"{model} {exp}: ours but neither drawn nor said why: {sorted(left)}"


def test_the_narrow_prior_lies_inside_the_broad_one():
    for model in S.PRIOR_MODELS:
        for n, b in zip(S.read_priors(model, prior="narrow"), S.read_priors(model, prior="broad")):
            assert b["low"] <= n["low"] <= n["high"] <= b["high"], n["name"]
            assert n["low"] <= n["chosen"] <= n["high"], f"{model} {n['name']}: ours outside the narrow range"


def test_no_narrow_range_makes_a_claim_of_its_own_figure_fail_by_itself():
    pairs = S.prior_pairs("narrow")
    assert len(pairs) == 5 and pairs["ok"].all(), pairs.to_string()
    # the check can fail: the broad prior breaks pairs
    assert not S.prior_pairs("broad")["ok"].all()


def test_a_draw_is_judged_under_every_reading():
    claims = S._table("sphere")[1]
    verdicts = S.judge_draw("sphere", "unstated", 0, prior="narrow")
    assert [len(v) for v in verdicts] == [1 + len(c["readings"]) for c in claims]
    assert S.judge_draw("sphere", "unstated", 0, prior="narrow") == verdicts


def test_main_driver_finds_the_value_that_decides_and_where():
    values = [dict(a=float(i), b=float((7 * i) % 10)) for i in range(30)]
    flags = [v["a"] < 19.5 for v in values]
    d = S.main_driver(flags, values, ["b", "a"])
    assert (d["driver"], d["cut"], d["below"], d["above"]) == ("a", 19.5, 1.0, 0.0)
    assert S.main_driver([True] * 30, values, ["a", "b"])["driver"] == "-"
    fixed = [dict(a=1.0, b=v["b"]) for v in values]   # a one-point range drives nothing, however the draws fall
    assert S.main_driver(flags, fixed, ["a"])["driver"] == "-"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_the_draws_on_a_dask_cluster_are_the_draws_here(tmp_path):
    """A scheduler and a worker started on this machine, as notebook 07's `-p scheduler` would use."""
    pytest.importorskip("distributed")
    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bindir = shutil.os.path.dirname(sys.executable)
    procs = [subprocess.Popen([f"{bindir}/dask", "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        time.sleep(3)
        procs.append(subprocess.Popen([f"{bindir}/dask", "worker", address, "--nworkers", "1", "--nthreads", "1",
                                       "--no-dashboard"], cwd=tmp_path, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=120)
            there = S.support("sphere", 3, prior="narrow", client=client, progress=False)
        here = S.support("sphere", 3, prior="narrow", workers=1, progress=False)
        assert there.equals(here)
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)
