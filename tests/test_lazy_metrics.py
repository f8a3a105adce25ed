"""The metrics asked for by name (what the support study computes: only the metrics its claims read)
are the full dict's numbers, bit for bit, for every metric of the Kelly, S^2 and fleet tables; and the
shortcuts they rest on (`potentials._distance`, `fleets.metrics.closest_pair`) are the longer
computations' numbers."""

import math

import numpy as np
import pytest

from varp import claims as C
from varp import potentials as P
from varp.fleets import metrics as fm
from varp.fleets import setups as fs
from varp.kelly import compiled as kc
from varp.kelly import fleet as kelly_fleet
from varp.kelly import metrics as km
from varp.kelly import setups as ks
from varp.mvarp import compiled as sc
from varp.mvarp import metrics as sm
from varp.mvarp import setups as ss
from varp.paths import SETTINGS
from varp.studies import support as S
from varp.tables import read_settings


def same(a, b) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


def assert_lazy_is_eager(measure, known):
    full = measure(None)
    assert set(full) == set(known)
    for name in known:
        one = measure([name])
        assert list(one) == [name]
        assert same(one[name], full[name]), (name, one[name], full[name])
    some = sorted(known)[::3]
    assert set(measure(some)) == set(some)


@pytest.mark.parametrize("experiment", ["fig03", "fig06", "fig10", "fig14"])
def test_kelly_metrics_by_name_are_the_full_dicts(experiment):
    setup = ks.kelly_setup(experiment, {"t_final": 60.0})
    run = kc.trajectory(setup)
    settings = read_settings(SETTINGS, "kelly")
    assert_lazy_is_eager(lambda names: km.metrics(run, setup, settings, names), km.METRICS)


@pytest.mark.parametrize("experiment", ["fig15a", "fig17", "fig20c"])
def test_sphere_metrics_by_name_are_the_full_dicts(experiment):
    setup = ss.sphere_setup(experiment, {"steps": 600})
    run = sc.trajectory(setup)
    settings = read_settings(SETTINGS, "sphere")
    assert_lazy_is_eager(lambda names: sm.metrics(run, setup, settings, names), sm.METRICS)


@pytest.mark.parametrize("experiment", ["fleet_orbit", "fleet_barrier", "fleet_lone"])
def test_fleet_metrics_by_name_are_the_full_dicts(experiment):
    setup = fs.fleet_setup(experiment, {"t_final": 40.0})
    run = setup.simulate()
    settings = read_settings(SETTINGS, "kelly")
    assert_lazy_is_eager(lambda names: fm.metrics(run, setup, settings, names), fm.METRICS)


def test_sphere_fleet_metrics_by_name_are_the_full_dicts():
    setup = fs.sphere_fleet_setup("sphere_fleet", {"steps": 200})
    run = setup.simulate()
    assert_lazy_is_eager(lambda names: fm.sphere_metrics(run, setup, names), fm.SPHERE_METRICS)


def test_an_unknown_metric_name_is_refused():
    setup = ks.kelly_setup("fig02", {"t_final": 5.0})
    with pytest.raises(ValueError, match="unknown metrics"):
        km.metrics(kc.trajectory(setup), setup, read_settings(SETTINGS, "kelly"), ["arrival"])


def test_sphere_measures_read_the_same_from_arrays_as_from_the_table():
    setup = ss.sphere_setup("fig17", {"steps": 400})
    run = sc.trajectory(setup)
    arrays = sm._Arrays(run)
    q = setup.target.position
    assert np.array_equal(sm.distance_to(arrays, q), sm.distance_to(run, q))
    assert sm.first_arrival(arrays, q, 0.3) == sm.first_arrival(run, q, 0.3)
    assert sm.capture_step(arrays, q, 0.3) == sm.capture_step(run, q, 0.3)
    assert sm.closest_approach(arrays, q, start=50) == sm.closest_approach(run, q, start=50)
    assert sm.winding(arrays, q, start=100) == sm.winding(run, q, start=100)
    assert np.array_equal(sm.signed_turning(arrays), sm.signed_turning(run))
    assert sm.coverage(arrays) == sm.coverage(run)


def test_closest_pair_is_the_minimum_of_pair_distance():
    setup = fs.fleet_setup("fleet_swap", {"t_final": 30.0})
    run = setup.simulate()
    Z = run[["x", "y"]].to_numpy().reshape(-1, setup.n, 2)
    assert fm.closest_pair(Z) == float(kelly_fleet.pair_distance(run).min())
    assert fm.closest_pair(Z[:, :1]) == math.inf


def test_planar_distance_is_numpys_norm_bit_for_bit():
    rng = np.random.default_rng(3)
    for scale in (1e-3, 1.0, 1e3):
        pts = rng.uniform(-20.0, 20.0, (61, 47, 2)) * scale
        q = tuple(rng.uniform(-20.0, 20.0, 2))
        assert np.array_equal(P._distance(pts, q), np.linalg.norm(pts - np.asarray(q), axis=-1))
    pts3 = rng.uniform(-1.0, 1.0, (10, 3))
    assert np.array_equal(P._distance(pts3, (0.1, 0.2, 0.3)), np.linalg.norm(pts3 - [0.1, 0.2, 0.3], axis=-1))


def test_metrics_read_lists_each_experiments_metrics_with_references():
    claims = C.read_claims(C.DATA / "kelly_claims.csv", "kelly")
    needed = S._table("kelly")[2]
    for c in claims:
        assert c["metric"] in needed[c["experiment"]]
        if c["reference"]:
            assert c["metric"] in needed[c["reference"]]
    assert all(needed.values())


@pytest.mark.parametrize("model", ["kelly", "sphere"])
def test_a_draw_judged_on_the_metrics_read_is_judged_as_on_all(model):
    rows, claims, needed, build, scene, run, measure = S._table(model)
    priors = S.read_priors(model)
    values = S.draw_values(priors, 3)
    lazy, eager = {}, {}
    for e, names in needed.items():
        setup = build(e, scene(rows[e], S.applying(priors, values, e), e), rows=rows)
        r = run(setup)
        lazy[e] = measure(r, setup, names)
        eager[e] = measure(r, setup, None)
    table = C.evaluate(claims, eager)
    assert [v[0] for v in S.judge_draw(model, "unstated", 3)] == table["verdict"].tolist()
    assert [C.agreement(dict(zip(["primary", *(r["reading"] for r in c["readings"])], v)))
            for c, v in zip(claims, S.judge_draw(model, "unstated", 3))] == table["agreement"].tolist()
    assert C.evaluate(claims, lazy).equals(C.evaluate(claims, eager))
