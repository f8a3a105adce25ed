"""Tests of varp.numerics: the references are right, the orders are what the schemes promise, and
the claims table across step sizes is the claims table of notebooks 03-04 in its first column."""

import math

import numpy as np
import pytest

from varp import claims as C
from varp.kelly.setups import kelly_setup
from varp.mvarp.setups import sphere_rows
from varp.paths import DATA
from varp.studies import integrators as N


def test_observed_order_is_the_log_log_slope():
    h = np.array([0.04, 0.02, 0.01, 0.005])
    assert N.observed_order(h, 3.0 * h) == pytest.approx(1.0)
    assert N.observed_order(h, 0.5 * h ** 2) == pytest.approx(2.0)
    assert N.observed_order(h, 7.0 * h ** 4) == pytest.approx(4.0)


@pytest.mark.parametrize("h, e, match", [
    ([0.01], [1e-3], "two or more"),
    ([0.01, 0.0], [1e-3, 1e-4], "must be finite and > 0"),
    ([0.01, 0.005], [1e-3, math.nan], "must be finite and > 0"),
])
def test_observed_order_bad_input(h, e, match):
    with pytest.raises(ValueError, match=match):
        N.observed_order(h, e)


def test_rk4_agrees_with_solve_ivp_and_euler_is_first_order():
    setup = kelly_setup("fig03", {"t_final": 60})
    ref = N.kelly_ivp(setup)
    loose = N.kelly_ivp(setup, rtol=1e-10, atol=1e-10)
    assert N.global_error("kelly", loose, ref) < 1e-8            # the reference has converged
    rk4 = N.kelly_final(kelly_setup("fig03", {"t_final": 60}, method="rk4"))
    assert N.global_error("kelly", rk4, ref) < 1e-10
    errors = [N.global_error("kelly", N.kelly_final(kelly_setup("fig03", {"t_final": 60, "h": h})), ref)
              for h in (0.02, 0.01)]
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.05)


def test_the_references_right_hand_side_is_the_models_bit_for_bit():
    """kelly_rates (the compiled RK4 stage) gives varp.kelly.model.derivatives' rates exactly, for
    every row of data/kelly_experiments.csv, at states round its start and far from it."""
    from varp.kelly import model as kelly_model
    from varp.kelly.setups import kelly_rows
    from varp.potentials import planar_terms
    rng = np.random.default_rng(5)
    for e in kelly_rows():
        setup = kelly_setup(e)
        rhs, terms = N.kelly_rates(setup), planar_terms(setup.sources)
        y0 = np.array([*setup.start, setup.u0, setup.v0, setup.theta0, setup.omega0])
        spread = np.array([1.0, 1.0, 0.1, 0.1, 3.0, 0.5]) * 10.0 ** rng.integers(-1, 2, size=(50, 1))
        for y in y0 + rng.normal(size=(50, 6)) * spread:
            model = kelly_model.derivatives(terms, setup.alpha, setup.robot, tuple(y))[0]
            assert rhs(0.0, y) == tuple(model), e


def test_kelly_convergence_orders():
    table, info = N.kelly_convergence("fig08", {"euler": [0.04, 0.02], "rk4": [0.08, 0.04]},
                                      rtol=1e-11, overrides={"t_final": 100})
    assert list(table.columns) == ["model", "experiment", "method", "h", "steps", "error"]
    assert info["reference_check"] < 1e-6
    orders = N.orders(table).set_index("method")["order"]
    assert orders["euler"] == pytest.approx(1.0, abs=0.15)
    assert orders["rk4"] > 3.0


def test_heun_is_second_order_on_the_sphere_and_euler_meets_its_limit():
    table, info = N.sphere_convergence("fig17", {"euler": [0.02, 0.01, 0.005], "heun": [0.02, 0.01, 0.005]},
                                       duration=1.0, h_ref=1e-4, check_h=(1e-3, 1e-4))
    orders = N.orders(table).set_index("method")["order"]
    assert orders["euler"] == pytest.approx(1.0, abs=0.2)
    assert orders["heun"] == pytest.approx(2.0, abs=0.2)
    e3, e4 = info["euler_check"][1e-3], info["euler_check"][1e-4]
    assert e3 / e4 == pytest.approx(10.0, rel=0.1)              # Euler tends to the Heun reference


def test_same_physical_time():
    rows = sphere_rows()
    assert N.sphere_steps(rows["fig15a"], 0.001) == 5000
    assert N.sphere_steps(rows["fig15d"], 0.005) == 10000
    s = N.sphere_at("fig20a", 0.002, "heun")
    assert (s.steps, s.h, s.method) == (15000, 0.002, "heun")
    k = N.kelly_at("fig08", 0.001, "rk4")
    assert (k.t_final, k.h, k.method) == (600.0, 0.001, "rk4")


def test_claims_across_first_column_is_the_recorded_verdicts():
    table = N.claims_across("kelly", [("euler", 0.01), ("rk4", 0.01)], workers=1, progress=False)
    recorded = [c["expected"] for c in C.read_claims(DATA / "kelly_claims.csv", "kelly")]
    assert table["euler h=0.01 verdict"].tolist() == recorded
    assert {"rk4 h=0.01", "rk4 h=0.01 verdict", "flips"} <= set(table.columns)
    assert table["flips"].tolist() == (table["euler h=0.01 verdict"] != table["rk4 h=0.01 verdict"]).tolist()
    summary = N.flip_summary(table)
    assert summary["claims"].sum() == len(table)


def test_sphere_claims_by_the_compiled_loop_are_those_of_mvarp():
    compiled = N.metrics_across("sphere", [("euler", 0.01)], compiled=True, workers=1, progress=False)
    plain = N.metrics_across("sphere", [("euler", 0.01)], compiled=False, workers=1, progress=False)
    a = N.claims_across("sphere", [("euler", 0.01)], compiled)
    b = N.claims_across("sphere", [("euler", 0.01)], plain)
    recorded = [c["expected"] for c in C.read_claims(DATA / "sphere_claims.csv", "sphere")]
    assert a["euler h=0.01 verdict"].tolist() == b["euler h=0.01 verdict"].tolist() == recorded
    assert a["euler h=0.01"].tolist() == b["euler h=0.01"].tolist()


@pytest.mark.parametrize("model, variants, match", [
    ("kelly", [("heun", 0.01)], r"method must be one of \('euler', 'rk4'\) for kelly"),
    ("sphere", [("rk4", 0.01)], r"method must be one of \('euler', 'heun'\) for sphere"),
    ("kelly", [("euler", 0.0)], r"h must be > 0, got 0\.0"),
    ("kelly", [], "at least one"),
    ("kelly", ["euler"], r"each variant must be a \(method, h\) pair"),
    ("swarm", [("euler", 0.01)], "model must be 'kelly' or 'sphere'"),
])
def test_claims_across_bad_input(model, variants, match):
    with pytest.raises(ValueError, match=match):
        N.claims_across(model, variants, workers=1, progress=False)


def test_metrics_across_unknown_experiment():
    with pytest.raises(ValueError, match=r"experiment 'fig99' is not a kelly experiment"):
        N.metrics_across("kelly", [("euler", 0.01)], ["fig99"], workers=1)


def test_global_error_units():
    assert N.global_error("kelly", [3.0, 4.0], [0.0, 0.0]) == 5.0
    assert N.global_error("sphere", [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]) == pytest.approx(math.pi / 2)
    with pytest.raises(ValueError, match="model must be"):
        N.global_error("plane", [0.0], [0.0])


def test_metrics_across_on_threads_gives_the_runs_one_at_a_time():
    """workers > 1 runs the (experiment, variant) tasks on threads; the metrics are those of the
    runs made one at a time, each in its place."""
    variants = [("euler", 0.02), ("rk4", 0.04)]
    threaded = N.metrics_across("kelly", variants, ["fig02", "fig03", "fig08"], workers=2)
    single = N.metrics_across("kelly", variants, ["fig02", "fig03", "fig08"], workers=1, progress=False)
    assert list(threaded) == list(single) and all(list(threaded[v]) == list(single[v]) for v in single)
    assert repr(threaded) == repr(single)
    sphere = N.metrics_across("sphere", [("heun", 0.02)], ["fig15a", "fig17"], workers=2)
    assert repr(sphere) == repr(N.metrics_across("sphere", [("heun", 0.02)], ["fig15a", "fig17"], workers=1))
