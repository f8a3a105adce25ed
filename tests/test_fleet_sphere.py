"""Tests of varp.mvarp.fleet: N agents under M-VARP, each an obstacle for the others (eqs 42, 52).

Exact reductions to `varp.mvarp.model.simulate` (one agent; no pair potential), a mirror symmetry on
S^2, the pair repulsion keeping agents apart, and every bad input refused by name before any step.
"""

import numpy as np
import pytest

from varp.fleets.setups import spacing_overrides, sphere_fleet_rows, sphere_fleet_setup
from varp.manifolds import Euclidean, Sphere, aimed_velocity, latlon_to_point
from varp.mvarp import fleet, model
from varp.mvarp.model import control_field
from varp.potentials import Source
from varp.studies.support import draw_values, read_priors

S2 = Sphere(2)
R2 = Euclidean(2)
Q = latlon_to_point(0, 45)
SOURCES = (Source(tuple(Q), Ca=5.0, la=0.2, Cr=0.3, lr=0.2),                  # target
           Source(tuple(latlon_to_point(1, 22)), Cr=2.0, lr=0.2))              # obstacle
PLANE_SOURCES = (Source((3.0, 2.0), Ca=4.0, la=1.5, Cr=0.5, lr=0.3), Source((1.5, 1.2), Cr=1.0, lr=0.4))
STARTS = latlon_to_point([0.0, 8.0, -6.0], [0.0, -3.0, 5.0])
VELS = np.array([aimed_velocity(S2, x, Q, s, a) for x, s, a in zip(STARTS, (0.5, 0.3, 0.7), (10.0, -25.0, 40.0))])
KW = dict(alpha=1.0, mu=4.0, steps=300)


def state_columns(k):
    return [f"x{i}" for i in range(1, k + 1)] + [f"v{i}" for i in range(1, k + 1)]


def assert_same_run(one, single):
    """A fleet agent's rows and a model run: the same columns and the same numbers, bit for bit."""
    assert list(one.columns) == list(single.columns)
    np.testing.assert_array_equal(one["step"].to_numpy(), single["step"].to_numpy())
    np.testing.assert_array_equal(one["t"].to_numpy(), single["t"].to_numpy())
    k = (len(single.columns) - 2) // 2
    np.testing.assert_array_equal(one[state_columns(k)].to_numpy(), single[state_columns(k)].to_numpy())


# --- output and exact reductions ------------------------------------------------------------------------

def test_columns_and_row_order():
    run = fleet.simulate(S2, SOURCES, STARTS, VELS, alpha=1.0, mu=4.0, steps=5, Cr_pair=1.0, lr_pair=0.1)
    assert list(run.columns) == ["step", "t", "agent", "x1", "x2", "x3", "v1", "v2", "v3"]
    assert len(run) == 6 * 3
    assert run["step"].tolist() == [s for s in range(6) for _ in range(3)]
    assert run["agent"].tolist() == [0, 1, 2] * 6
    np.testing.assert_array_equal(run.loc[run.step == 0, ["x1", "x2", "x3"]].to_numpy(), STARTS)
    np.testing.assert_array_equal(run.loc[run.step == 0, ["v1", "v2", "v3"]].to_numpy(), VELS)


def test_one_agent_is_the_model_bit_for_bit_on_the_sphere():
    single = model.simulate(S2, SOURCES, STARTS[0], VELS[0], **KW)
    run = fleet.simulate(S2, SOURCES, STARTS[:1], VELS[:1], **KW, Ca_pair=1.0, la_pair=0.3, Cr_pair=2.0,
                         lr_pair=0.1)
    assert_same_run(fleet.agent(run, 0), single)


def test_without_pair_potential_agents_are_independent_model_runs_on_the_sphere():
    run = fleet.simulate(S2, SOURCES, STARTS, VELS, **KW, Ca_pair=0.0, la_pair=0.3, Cr_pair=0.0, lr_pair=0.1)
    for i in range(3):
        assert_same_run(fleet.agent(run, i), model.simulate(S2, SOURCES, STARTS[i], VELS[i], **KW))


def test_reductions_in_the_plane():
    x0 = np.array([[0.0, 0.0], [0.5, -0.2]])
    v0 = np.array([[0.3, 0.1], [0.0, 0.4]])
    kw = dict(alpha=0.5, mu=2.0, steps=300)
    lone = fleet.simulate(R2, PLANE_SOURCES, x0[:1], v0[:1], **kw, Cr_pair=3.0, lr_pair=0.2)
    assert_same_run(fleet.agent(lone, 0), model.simulate(R2, PLANE_SOURCES, x0[0], v0[0], **kw))
    free = fleet.simulate(R2, PLANE_SOURCES, x0, v0, **kw, Cr_pair=0.0, lr_pair=0.2)
    for i in range(2):
        assert_same_run(fleet.agent(free, i), model.simulate(R2, PLANE_SOURCES, x0[i], v0[i], **kw))
    coupled = fleet.simulate(R2, PLANE_SOURCES, x0, v0, **kw, Cr_pair=3.0, lr_pair=0.2)
    assert not np.array_equal(coupled[state_columns(2)].to_numpy(), free[state_columns(2)].to_numpy())


def test_first_coupled_step_is_eq_52_with_the_others_as_sources_by_hand():
    h, mu, alpha, C, ell = 0.01, 4.0, 1.0, 2.0, 0.1
    run = fleet.simulate(S2, SOURCES, STARTS, VELS, alpha=alpha, mu=mu, steps=1, h=h, Cr_pair=C, lr_pair=ell)
    for i in range(3):
        others = [Source(tuple(STARTS[j]), Cr=C, lr=ell) for j in range(3) if j != i]
        u = control_field(S2, list(SOURCES) + others, STARTS[i], VELS[i], alpha)      # eq 42
        x1 = S2.exp(STARTS[i], h * VELS[i])                                            # eq 52
        v1 = S2.transport(STARTS[i], x1, (1 - h * mu) * VELS[i] + h * u)
        row = run[(run.step == 1) & (run.agent == i)]
        np.testing.assert_allclose(row[["x1", "x2", "x3"]].to_numpy()[0], x1, rtol=0, atol=1e-15)
        np.testing.assert_allclose(row[["v1", "v2", "v3"]].to_numpy()[0], v1, rtol=0, atol=1e-14)


# --- dynamics -------------------------------------------------------------------------------------------

def test_mirror_images_about_the_equator_stay_mirror_images():
    mirror = np.array([1.0, 1.0, -1.0])                  # reflection in the equator's plane, an isometry of S^2
    sources = (Source(tuple(Q), Ca=4.0, la=0.3), Source(tuple(latlon_to_point(0, 20)), Cr=1.0, lr=0.15))
    x_up = latlon_to_point(12.0, 0.0)
    v_up = aimed_velocity(S2, x_up, Q, 0.6, 15.0)
    x0 = np.array([x_up, x_up * mirror])
    v0 = np.array([v_up, v_up * mirror])
    run = fleet.simulate(S2, sources, x0, v0, alpha=1.0, mu=3.0, steps=400, Ca_pair=0.5, la_pair=0.5,
                         Cr_pair=1.5, lr_pair=0.1)
    A = fleet.agent(run, 0)[state_columns(3)].to_numpy()
    B = fleet.agent(run, 1)[state_columns(3)].to_numpy()
    np.testing.assert_allclose(B, A * np.tile(mirror, 2), rtol=0, atol=1e-12)
    assert np.ptp(A[:, 2]) > 0.05                         # they do move off their start latitudes


def head_on(Cr_pair):
    x0 = latlon_to_point([0.0, 0.0], [-20.0, 20.0])
    v0 = np.array([aimed_velocity(S2, x0[0], x0[1], 0.5, 0.0), aimed_velocity(S2, x0[1], x0[0], 0.5, 0.0)])
    return fleet.simulate(S2, [], x0, v0, alpha=1.0, mu=2.0, steps=400, Cr_pair=Cr_pair, lr_pair=0.05)


def test_pair_repulsion_keeps_head_on_agents_apart():
    free, repelled = head_on(0.0), head_on(5.0)
    d_free = fleet.pair_distance(S2, free).min()
    d_repelled = fleet.pair_distance(S2, repelled).min()
    assert d_free < 0.01                                  # without repulsion they pass through each other
    assert d_repelled > 0.1                               # two repulsion lengths: they turn back
    assert d_repelled > 20 * d_free
    X = repelled[["x1", "x2", "x3"]].to_numpy()
    V = repelled[["v1", "v2", "v3"]].to_numpy()
    assert np.max(np.abs(np.linalg.norm(X, axis=1) - 1.0)) < 1e-12
    assert np.max(np.abs(np.sum(X * V, axis=1))) < 1e-12
    assert fleet.pair_distance(S2, repelled)[-1] > 1.0    # and end far apart, on the equator they met on
    assert np.max(np.abs(X[:, 2])) < 1e-15


def test_coincident_agents_are_allowed_without_pair_potential():
    x0 = np.array([STARTS[0], STARTS[0]])
    run = fleet.simulate(S2, SOURCES, x0, [VELS[0], -VELS[0]], alpha=1.0, mu=4.0, steps=3, Cr_pair=0.0, lr_pair=0.1)
    assert len(run) == 8


# --- bad input ------------------------------------------------------------------------------------------

def call(**change):
    args = dict(manifold=S2, sources=SOURCES, x0=STARTS[:2], v0=VELS[:2], alpha=1.0, mu=4.0, steps=10,
                h=0.01, Ca_pair=0.0, la_pair=1.0, Cr_pair=1.0, lr_pair=0.1, method="euler")
    args.update(change)
    return fleet.simulate(**args)


ANTIPODES = np.array([STARTS[0], -STARTS[0]])
BAD = [
    ("manifold", dict(manifold="S2"), r"manifold"),
    ("sources", dict(sources=[1.0]), r"sources\[0\]"),
    ("empty x0", dict(x0=np.empty((0, 3)), v0=np.empty((0, 3))), r"x0 .*N >= 1.*\(0, 3\)"),
    ("x0 one point", dict(x0=STARTS[0], v0=VELS[0]), r"x0 .*shape \(3,\)"),
    ("x0 wrong width", dict(x0=[[1.0, 0.0]], v0=[[0.0, 1.0]]), r"x0 .*\(1, 2\)"),
    ("x0 non-finite", dict(x0=[[np.nan, 0.0, 1.0], [1.0, 0.0, 0.0]]), r"x0 must be finite"),
    ("v0 shape", dict(v0=VELS[:1]), r"v0 must have the shape of x0 \(2, 3\).*\(1, 3\)"),
    ("v0 three rows", dict(v0=VELS), r"v0 .*\(3, 3\)"),
    ("x0 off the sphere", dict(x0=[STARTS[0], 1.1 * STARTS[1]]), r"x0\[1\] = .* is not on Sphere\(2\)"),
    ("v0 not tangent", dict(v0=[VELS[0], VELS[1] + 0.1 * STARTS[1]]), r"v0\[1\] = .* is not tangent"),
    ("x0 on an obstacle", dict(x0=[STARTS[0], latlon_to_point(1, 22)], v0=[VELS[0], np.zeros(3)]),
     r"x0\[1\]: .*sits on obstacle sources\[1\]"),
    ("x0 antipodal to a source", dict(x0=[STARTS[0], -Q], v0=[VELS[0], [0.0, 0.0, 0.1]]),
     r"x0\[1\]: sources\[0\]\.position"),
    ("same point", dict(x0=[STARTS[0], STARTS[0]], v0=[VELS[0], VELS[0]]), r"x0\[0\] and x0\[1\] are the same point"),
    ("same point, attraction only", dict(x0=[STARTS[0], STARTS[0]], v0=[VELS[0], VELS[0]], Ca_pair=1.0,
                                          Cr_pair=0.0),
     r"x0\[0\] and x0\[1\] are the same point"),
    ("antipodal agents", dict(x0=ANTIPODES, v0=[VELS[0], -VELS[0]]), r"x0\[0\] = .* and x0\[1\] = .*antipodal"),
    ("Ca_pair < 0", dict(Ca_pair=-1.0), r"Ca_pair must be >= 0, got -1\.0"),
    ("Cr_pair < 0", dict(Cr_pair=-2.0), r"Cr_pair must be >= 0, got -2\.0"),
    ("Cr_pair nan", dict(Cr_pair=float("nan")), r"Cr_pair must be finite, got nan"),
    ("Cr_pair text", dict(Cr_pair="1"), r"Cr_pair must be a finite real number, got '1'"),
    ("lr_pair 0", dict(lr_pair=0.0), r"lr_pair must be > 0 where Cr_pair = 1\.0 is non-zero, got 0\.0"),
    ("la_pair < 0", dict(Ca_pair=1.0, la_pair=-0.5), r"la_pair must be > 0 where Ca_pair = 1\.0 .*-0\.5"),
    ("Cr_pair / lr_pair overflows", dict(Cr_pair=1e99, lr_pair=1e-10), r"Cr_pair / lr_pair"),
    ("pair too steep for h", dict(Cr_pair=50.0, lr_pair=0.01), r"h = 0\.01 is too coarse.*Cr_pair/lr_pair = 50\.0/0\.01"),
    ("steps 0", dict(steps=0), r"steps must be a whole number > 0, got 0"),
    ("steps fraction", dict(steps=2.5), r"steps must be a whole number > 0, got 2\.5"),
    ("h < 0", dict(h=-0.01), r"h must be > 0, got -0\.01"),
    ("h mu >= 2", dict(h=0.5), r"h = 0\.5 is at or beyond the stability limit"),
    ("mu 0", dict(mu=0.0), r"mu must be > 0, got 0\.0"),
    ("alpha 0", dict(alpha=0.0), r"alpha must be > 0, got 0\.0"),
    ("alpha nan", dict(alpha=float("nan")), r"alpha must be finite, got nan"),
    ("method heun", dict(method="heun"), r"method must be one of \('euler',\) for a fleet, got 'heun'"),
    ("method other", dict(method=None), r"method must be one of .* got None"),
]


@pytest.mark.parametrize("change, match", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_is_refused_by_name_before_any_step(change, match):
    with pytest.raises(ValueError, match=match) as err:
        call(**change)
    assert "step 1" not in str(err.value)                 # refused by the checks, not by a step


def test_memory_check_counts_every_agent(monkeypatch):
    monkeypatch.setenv("VARP_MEMORY_LIMIT", "1M")
    x0 = latlon_to_point(np.linspace(-60, 60, 50), np.zeros(50))
    v0 = np.tile([0.0, 0.1, 0.0], (50, 1))
    model.simulate(S2, [], x0[0], v0[0], alpha=1.0, mu=4.0, steps=1000)      # one agent's table fits
    with pytest.raises(ValueError, match=r"steps = 1000 would need .* 50 agents .*VARP_MEMORY_LIMIT"):
        fleet.simulate(S2, [], x0, v0, alpha=1.0, mu=4.0, steps=1000, Cr_pair=0.0, lr_pair=1.0)


def test_pair_magnitude_and_length_are_required():
    with pytest.raises(TypeError, match="Cr_pair"):
        fleet.simulate(S2, SOURCES, STARTS, VELS, alpha=1.0, mu=4.0, steps=1, lr_pair=0.1)


# --- all agents at once: the batch is the one-state arithmetic, element by element ---------------------

def assert_same_table(a, b):
    assert list(a.columns) == list(b.columns) and list(a.dtypes) == list(b.dtypes)
    np.testing.assert_array_equal(a.to_numpy(), b.to_numpy())


def agent_by_agent(M, sources, x0, v0, alpha, mu, steps, h, pair):
    """The fleet written out agent by agent through the one-state faces, from the equations: each
    agent's u is the model's ControlField at its own state plus, for every other agent j, the pair
    profile's slope (eq 40) times log_{x_i}(x_j)/d_ij (eq 42), all from the states of step k; then
    eq 52 (euler_step)."""
    from varp.potentials import profile_slope
    field = model.ControlField(M, sources, alpha)
    X, V = [np.array(x) for x in x0], [np.array(v) for v in v0]
    rows = [[X[i], V[i]] for i in range(len(X))]
    for _ in range(steps):
        new = []
        for i in range(len(X)):
            u = field(X[i], V[i])
            for j in range(len(X)):
                if j != i:
                    log = M.log(X[i], X[j])
                    d = float(M.norm(X[i], log))
                    u = u + float(profile_slope(d, *pair)) * log / d
            new.append(model.euler_step(M, X[i], V[i], u, h, 1.0 - h * mu))
        X, V = [a for a, _ in new], [b for _, b in new]
        rows += [[X[i], V[i]] for i in range(len(X))]
    return np.array([np.concatenate(r) for r in rows])


@pytest.mark.parametrize("pair", [(0.0, 1.0, 1.0, 0.1), (0.5, 0.3, 2.0, 0.1)])
def test_the_fleet_is_its_agents_one_by_one(pair):
    run = fleet.simulate(S2, SOURCES, STARTS, VELS, alpha=1.0, mu=4.0, steps=120, h=0.01,
                         Ca_pair=pair[0], la_pair=pair[1], Cr_pair=pair[2], lr_pair=pair[3])
    by_hand = agent_by_agent(S2, SOURCES, STARTS, VELS, 1.0, 4.0, 120, 0.01, pair)
    np.testing.assert_allclose(run[state_columns(3)].to_numpy(), by_hand, rtol=0, atol=1e-12)


def test_the_table_fleet_and_drawn_formations_are_their_agents_one_by_one():
    row = sphere_fleet_rows()["sphere_fleet"]
    priors = read_priors("sphere_fleet")
    for seed in (None, 0, 7):
        over = {"steps": 60} if seed is None else {**spacing_overrides(row, draw_values(priors, seed)), "steps": 60}
        setup = sphere_fleet_setup("sphere_fleet", over)
        r = setup.row
        by_hand = agent_by_agent(S2, [setup.target], setup.x0, setup.v0, r["alpha"], r["mu"], 60, r["h"],
                                 (r["Ca_pair"], r["la_pair"], r["Cr_pair"], r["lr_pair"]))
        np.testing.assert_allclose(setup.simulate()[state_columns(3)].to_numpy(), by_hand, rtol=0, atol=1e-12)


def test_a_fleet_refuses_a_start_antipodal_to_a_source_before_any_step():
    x0 = latlon_to_point([0.0, 10.0], [0.0, 0.0])
    far = Source(tuple(-x0[0]), Ca=1.0, la=0.5)       # the first agent starts at its antipode
    kw = dict(alpha=1.0, mu=4.0, steps=5, h=0.01, Cr_pair=1.0, lr_pair=0.1)
    with pytest.raises(ValueError, match=r"x0\[0\].*antipodal"):
        fleet.simulate(S2, [far], x0, np.zeros((2, 3)), **kw)


def test_a_step_that_fails_names_the_agent():
    q = latlon_to_point(0, 45)
    w = S2.project(-q, np.array([0.0, 0.0, 0.01]))
    x1 = S2.exp(-q, w)                                  # 0.01 rad from the target's antipode
    x0 = np.array([latlon_to_point(0, 0), x1])
    v0 = np.array([[0.0, 0.3, 0.0], S2.transport(-q, x1, -w) / 0.01])   # one step lands on the antipode
    with pytest.raises(ValueError, match=r"step 2: agent 1: Sphere\(2\)\.log is undefined for antipodal points"):
        fleet.simulate(S2, [Source(tuple(q), Ca=1.0, la=0.5)], x0, v0, alpha=0.1, mu=1.0, steps=5, h=0.01,
                       Cr_pair=0.0, lr_pair=0.1)


def test_a_control_field_with_extra_terms_refuses_a_batch_by_name():
    from varp.attitude import attitude_setup
    setup = attitude_setup("cone")
    field = model.ControlField(setup.manifold, setup.sources, setup.alpha, setup.terms)
    X = np.array([setup.x0, setup.x0])
    with pytest.raises(ValueError, match=r"ControlField with extra potential terms \(BoresightCone\) takes one state"):
        field(X, np.array([setup.v0, setup.v0]))
