"""Bad input gets a clear ValueError naming the parameter and the bad value, before anything runs.

Each case is one test; `pytest tests/test_bad_input.py -q` counts them.
"""


import pytest

from varp.kelly import model as kelly
from varp.kelly.setups import kelly_setup
from varp.potentials import Source
from varp.kelly.report import KellyReport

T = Source((12.0, 12.0), Ca=4.0, la=5.0)
O = Source((10.0, 8.0), Cr=3.0, lr=0.5)
NAN, INF = float("nan"), float("inf")


# ---- Source --------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, match", [
    (dict(Ca=4.0, la=0.0), r"Source\.la must be > 0 where Source\.Ca = 4\.0 is non-zero, got 0\.0"),
    (dict(Ca=4.0, la=-1.0), r"Source\.la must be > 0 .* got -1\.0"),
    (dict(Cr=3.0, lr=0.0), r"Source\.lr must be > 0 where Source\.Cr = 3\.0 is non-zero, got 0\.0"),
    (dict(Ca=-1.0), r"Source\.Ca must be >= 0, got -1\.0"),
    (dict(Cr=-0.5), r"Source\.Cr must be >= 0, got -0\.5"),
    (dict(Ca=NAN), r"Source\.Ca must be finite, got nan"),
    (dict(Cr=INF, lr=1.0), r"Source\.Cr must be finite, got inf"),
    (dict(Ca=1.0, la=INF), r"Source\.la must be finite, got inf"),
])
def test_source_rejects_bad_magnitudes_and_lengths(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Source((0.0, 0.0), **kwargs)


@pytest.mark.parametrize("position, match", [
    ((0.0, NAN), r"Source\.position must be finite"),
    ((), r"Source\.position must be a 1-D vector"),
    ("ab", r"Source\.position must be a vector of finite numbers"),
])
def test_source_rejects_bad_positions(position, match):
    with pytest.raises(ValueError, match=match):
        Source(position, Ca=1.0)


def test_a_zero_length_is_fine_where_its_magnitude_is_zero():
    assert Source((0.0, 0.0), Ca=1.0, la=1.0, Cr=0.0, lr=0.0).Cr == 0.0


# ---- kelly.simulate and kelly.fan_thrusts -------------------------------------------------------
@pytest.mark.parametrize("kwargs, match", [
    (dict(h=0.0), r"h must be > 0, got 0\.0"),
    (dict(h=-0.01), r"h must be > 0, got -0\.01"),
    (dict(h=NAN), r"h must be finite, got nan"),
    (dict(t_final=0.0), r"t_final must be > 0, got 0\.0"),
    (dict(t_final=-5.0), r"t_final must be > 0, got -5\.0"),
    (dict(t_final=0.001), r"t_final = 0\.001 is shorter than one step h = 0\.01"),
    (dict(alpha=0.0), r"alpha must be > 0, got 0\.0"),
    (dict(alpha=INF), r"alpha must be finite, got inf"),
    (dict(theta0=NAN), r"theta0 must be finite, got nan"),
    (dict(start=(0.0, INF)), r"start must be finite"),
    (dict(start=(0.0, 0.0, 0.0)), r"start must have 2 components, got 3"),
    (dict(u0=NAN), r"u0 must be finite, got nan"),
    (dict(omega0=INF), r"omega0 must be finite, got inf"),
    (dict(start=(10.0, 8.0)), r"start \(10\.0, 8\.0\) is inside obstacle sources\[1\] \(distance 0\)"),
    (dict(sources=[T, "obstacle"]), r"sources\[1\] must be a varp\.potentials\.Source, got 'obstacle'"),
    (dict(sources=[Source((1.0, 2.0, 3.0), Ca=1.0)]), r"sources\[0\]\.position must have 2 components"),
    (dict(robot="kelly"), r"robot must be a varp\.kelly\.Robot, got 'kelly'"),
])
def test_kelly_simulate_rejects_bad_input(kwargs, match):
    args = dict(sources=[T, O], start=(0.0, 0.0), theta0=0.8, alpha=0.2, t_final=10.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        kelly.simulate(**args)


@pytest.mark.parametrize("args, match", [
    ((0.0, NAN, 0.0, 0.2), r"y must be finite, got nan"),
    ((0.0, 0.0, INF, 0.2), r"theta must be finite, got inf"),
    ((0.0, 0.0, 0.0, -0.2), r"alpha must be > 0, got -0\.2"),
])
def test_fan_thrusts_rejects_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        kelly.fan_thrusts([T, O], *args)


@pytest.mark.parametrize("kwargs, match", [
    (dict(m=0.0), r"Robot\.m must be > 0, got 0\.0"),
    (dict(psi=-0.1), r"Robot\.psi must be >= 0, got -0\.1"),
    (dict(mu=NAN), r"Robot\.mu must be finite, got nan"),
])
def test_robot_constants_are_checked(kwargs, match):
    with pytest.raises(ValueError, match=match):
        kelly.KELLY.with_(**kwargs)


def test_a_step_beyond_forward_eulers_stability_limit_is_refused_before_the_run():
    # eq 29: u_{n+1} = (1 - h mu/m) u_n + ..., which grows unless h < 2 m/mu = 2.289 s
    for h in (2.3, 5.0):
        with pytest.raises(ValueError, match=r"h = .* is at or beyond the stability limit of forward Euler "
                                             r"\(eqs 29-32\) on the Kelly plant: .* unless h < 2 m/mu .*: 2\.289"):
            kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=5000.0, h=h)
    with pytest.raises(ValueError, match=r"stability limit of RK4 on the Kelly plant: .* h < 2\.78529 m/mu .*: 3\.188"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=5000.0, h=3.2, method="rk4")
    kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=50.0, h=3.0, method="rk4")  # RK4 is stable there
    with pytest.raises(ValueError, match=r"unless h < 2 m/mu .*: 2\.289"):
        kelly_setup("fig03", {"h": 2.5})
    with pytest.raises(ValueError, match=r"unless h < 2 J/psi .*: 15\.62"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=5000.0, h=16.0, robot=kelly.KELLY.with_(mu=0.0))


def test_a_run_too_long_for_memory_is_refused_before_anything_is_allocated(monkeypatch):
    with pytest.raises(ValueError, match=r"t_final / h = 1000000000000000 would need 128 PiB for the run's "
                                         r"table .* more than the limit of"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=1e13, h=0.01)
    with pytest.raises(ValueError, match=r"t_final / h = 5000000000 would need"):
        kelly_setup("fig03", {"t_final": 5e7})
    monkeypatch.setenv("VARP_MEMORY_LIMIT", "1M")
    with pytest.raises(ValueError, match=r"t_final / h = 10000 would need 1.37 MiB .* limit of 1 MiB "
                                         r"\(VARP_MEMORY_LIMIT\)"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=100.0)
    monkeypatch.setenv("VARP_MEMORY_LIMIT", "lots")
    with pytest.raises(ValueError, match=r"VARP_MEMORY_LIMIT must be a size such as 8G or 500M, got 'lots'"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=100.0)


def test_a_run_that_blows_up_names_the_step_and_the_state(monkeypatch):
    # With the stability check out of the way, the guard behind it still names the step and the state.
    monkeypatch.setattr(kelly, "check_run", lambda t_final, h, robot, method: kelly.n_steps(t_final, h))
    with pytest.raises(ValueError, match=r"kelly\.simulate: the state became non-finite at step \d+ "
                                         r"\(x=.*u=.*\)"):
        kelly.simulate([T], (0.0, 0.0), 0.8, 0.2, t_final=50000.0, h=5.0)


# ---- the data tables and the notebook's entry point -------------------------------------------
def test_unknown_experiment_id():
    with pytest.raises(ValueError, match=r"experiment 'fig99' is not in .*kelly_experiments\.csv; "
                                         r"known: fig02, fig03"):
        kelly_setup("fig99")


@pytest.mark.parametrize("overrides, match", [
    (dict(alpha="fast"), r"parameter alpha \(experiment fig03\): 'fast' is not a number"),
    (dict(h=-0.01), r"h must be > 0, got -0\.01"),
    (dict(lr_O="0"), r"\(experiment fig03\): lr_O must be > 0 where Cr_O = 3\.0 is non-zero, got 0\.0"),
    (dict(obstacles_x="10 11"), r"obstacles_x has 2 values but obstacles_y has 1"),
    (dict(start_x=10.0, start_y=8.0), r"inside obstacle"),
    (dict(wind=3.0), r"override 'wind' is not a parameter of the table"),
    (dict(t_final=float("nan")), r"parameter t_final \(experiment fig03\): nan is not finite"),
])
def test_overrides_are_checked_before_anything_runs(overrides, match):
    with pytest.raises(ValueError, match=match):
        KellyReport("fig03", overrides, figures_dir=None)


def test_overrides_need_one_experiment():
    with pytest.raises(ValueError, match=r"overrides \['alpha'\] need a single experiment"):
        KellyReport("all", {"alpha": 0.5}, figures_dir=None)


def test_overridden_runs_cannot_write_the_committed_figures():
    from varp.paths import FIGURES
    with pytest.raises(ValueError, match=r"must not write into the committed figures/ folder"):
        KellyReport("fig03", {"alpha": 0.5}, figures_dir=FIGURES)


def _table_with(tmp_path, old, new):
    from varp.kelly.setups import KELLY_TABLE
    text = KELLY_TABLE.read_text()
    assert old in text
    path = tmp_path / "kelly_experiments.csv"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, match", [
    ("fig03,Fig 3,single obstacle and target,0.2,", "fig03,Fig 3,single obstacle and target,,",
     r"kelly_experiments\.csv, row 3 \(experiment fig03\), column 'alpha': missing value"),
    ("fig03,Fig 3,single obstacle and target,0.2,", "fig03,Fig 3,single obstacle and target,0.2x,",
     r"row 3 \(experiment fig03\), column 'alpha': '0\.2x' is not a number"),
    (",10,8,3,0.5,", ",10,8,3,zero,", r"row 3 \(experiment fig03\), column 'lr_O': 'zero' is not a number"),
    (",10,8,3,0.5,", ",10,8,3,0.5,extra,", r"row 3: wrong number of cells"),
])
def test_malformed_table_rows_name_file_row_and_column(tmp_path, old, new, match):
    path = _table_with(tmp_path, old, new)
    with pytest.raises(ValueError, match=match):
        kelly_setup("fig03", path=path)


def test_a_value_without_provenance_is_refused(tmp_path):
    path = _table_with(tmp_path, ",start_x start_y theta0_deg u0 v0 omega0 target_x target_y obstacles_x obstacles_y,",
                       ",start_x start_y theta0_deg u0 v0 omega0 target_x target_y obstacles_x,")
    with pytest.raises(ValueError, match=r"provenance: \['obstacles_y'\] are neither stated nor chosen"):
        kelly_setup("fig03", path=path)


# ---- the sphere's table and its set-ups (Figures 15-20) -------------------------------------------
from varp.mvarp.report import SphereReport  # noqa: E402
from varp.mvarp.setups import sphere_setup  # noqa: E402


@pytest.mark.parametrize("overrides, match", [
    (dict(target_lon=180.0), r"the target \(target_lat, target_lon\) = \(0\.0, 180\.0\) is antipodal to the start"),
    (dict(obstacle_lat="0", obstacle_lon="0"), r"sits on obstacle sources\[1\] \(distance 0\)"),
    (dict(h=0.0), r"h must be > 0, got 0\.0"),
    (dict(steps=0), r"steps must be a whole number > 0, got 0"),
    (dict(steps=2.5), r"parameter steps \(experiment fig17\): 2\.5 is not a whole number"),
    (dict(mu=float("inf")), r"parameter mu \(experiment fig17\): inf is not finite"),
    (dict(alpha=-1.0), r"alpha must be > 0, got -1\.0"),
    (dict(lr_O="0"), r"\(panel fig17\): lr_O must be > 0 where Cr_O = 2\.0 is non-zero, got 0\.0"),
    (dict(Cr_T=-0.3), r"\(panel fig17\): Cr_T must be >= 0, got -0\.3"),
    (dict(obstacle_lat="0 1"), r"obstacle_lat has 2 values but obstacle_lon has 1"),
])
def test_sphere_setups_are_checked_before_anything_runs(overrides, match):
    with pytest.raises(ValueError, match=match):
        sphere_setup("fig17", overrides)


def test_unknown_sphere_experiment():
    with pytest.raises(ValueError, match=r"experiment 'fig21' is neither a figure nor a panel"):
        SphereReport("fig21", figures_dir=None)


# ---- swarm.simulate and its initial conditions ------------------------------------------------------
import numpy as np  # noqa: E402

from varp import swarm  # noqa: E402

POT = dict(Ca=0.5, la=2.0, Cr=1.0, lr=0.5)  # Levine's potential: C = 2, l = 0.25


def cloud(N=12, seed=3, box=4.0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, box, size=(N, 2)), rng.normal(size=(N, 2))



GOOD = dict(steps=5, h=0.05, alpha=1.0, beta=0.5, **POT)
X0, V0 = cloud(4)


@pytest.mark.parametrize("change, message", [
    (dict(h=0.0), r"h must be > 0, got 0.0"),
    (dict(h=-0.1), r"h must be > 0, got -0.1"),
    (dict(h=NAN), r"h must be finite, got nan"),
    (dict(steps=0), r"steps must be a whole number > 0, got 0"),
    (dict(steps=2.5), r"steps must be a whole number > 0, got 2.5"),
    (dict(steps="10"), r"steps must be a whole number > 0, got '10'"),
    (dict(alpha=INF), r"alpha must be finite, got inf"),
    (dict(beta=-1.0), r"beta must be > 0, got -1.0"),
    (dict(mass=0.0), r"mass must be > 0, got 0.0"),
    (dict(Ca=-0.5), r"Ca must be >= 0, got -0.5"),
    (dict(Cr=-1.0), r"Cr must be >= 0, got -1.0"),
    (dict(la=0.0), r"la must be > 0 where Ca = 0.5 is non-zero, got 0.0"),
    (dict(lr=-0.5), r"lr must be > 0 where Cr = 1.0 is non-zero, got -0.5"),
    (dict(lr=NAN), r"lr must be finite, got nan"),
    (dict(record_every=0), r"record_every must be a whole number > 0, got 0"),
])
def test_swarm_simulate_rejects_bad_parameters(change, message):
    with pytest.raises(ValueError, match=message):
        swarm.simulate(X0, V0, **{**GOOD, **change})


@pytest.mark.parametrize("x0, v0, message", [
    (np.zeros((4, 3)), np.zeros((4, 3)), r"x0 must have shape \(N, 2\), got shape \(4, 3\)"),
    (np.zeros(8), np.zeros(8), r"x0 must have shape \(N, 2\), got shape \(8,\)"),
    (np.zeros((1, 2)), np.zeros((1, 2)), r"x0 must hold N >= 2 particles, got N = 1"),
    (X0, V0[:3], r"v0 must have the shape of x0, \(4, 2\), got shape \(3, 2\)"),
    (np.where(X0 > 2.0, np.nan, X0), V0, r"x0 must be finite, got an array holding .*nan"),
    (X0, np.full_like(V0, np.inf), r"v0 must be finite, got an array holding .*inf"),
    ("abc", V0, r"x0 must be an array of finite numbers"),
])
def test_swarm_simulate_rejects_bad_arrays(x0, v0, message):
    with pytest.raises(ValueError, match=message):
        swarm.simulate(x0, v0, **GOOD)


def test_swarm_zero_magnitude_allows_any_length():
    run = swarm.simulate(X0, V0, **{**GOOD, "Cr": 0.0, "lr": 0.0})
    assert np.all(np.isfinite(run.x))


def test_swarm_step_beyond_the_stability_limit_is_refused():
    # v_{n+1} = (1 - h beta/m) v_n + ...: it grows unless h < 2 m/beta
    with pytest.raises(ValueError, match=r"h = 100\.0 is at or beyond the stability limit of the semi-implicit "
                                         r"Euler step of eq 1: .* unless h < 2 m/beta: 4$"):
        swarm.simulate(X0, V0, **{**GOOD, "h": 100.0, "steps": 1000})
    with pytest.raises(ValueError, match=r"unless h < 2 m/beta: 8$"):
        swarm.simulate(X0, V0, **{**GOOD, "h": 8.0, "mass": 2.0})


def test_swarm_sizes_beyond_memory_are_refused_up_front():
    with pytest.raises(ValueError, match=r"steps / record_every = 1000000000001 would need .* TiB"):
        swarm.simulate(X0, V0, **{**GOOD, "steps": 10 ** 12})
    swarm.simulate(X0, V0, **{**GOOD, "steps": 10 ** 4, "record_every": 10 ** 4})   # two frames: fine
    with pytest.raises(ValueError, match=r"N = 100000000000 would need .* for the initial positions"):
        swarm.random_initial_conditions(10 ** 11, seed=1)
    from varp.swarm.setups import experiment_job, load_experiments
    with pytest.raises(ValueError, match=r"N = 10000000 would need 2.84 PiB for the N x N pair distances"):
        experiment_job(load_experiments()["mill"], N=10 ** 7)


def test_swarm_blow_up_names_the_step_and_the_state(monkeypatch):
    # With the stability check out of the way, the guard behind it still names the step and the state:
    # h beta = 50 > 2, the friction step overshoots and the speed grows 49-fold a step until overflow.
    monkeypatch.setattr(swarm.model, "check_stable_step", lambda *args: None)
    with pytest.raises(ValueError, match=r"swarm.simulate: the state became non-finite at step \d+"):
        swarm.simulate(X0, V0, **{**GOOD, "h": 100.0, "steps": 1000})


def test_swarm_initial_conditions_reject_bad_arguments():
    with pytest.raises(ValueError, match="N must be >= 2, got 1"):
        swarm.random_initial_conditions(1, seed=0)
    with pytest.raises(ValueError, match="seed must be a whole number > 0, got -3"):
        swarm.random_initial_conditions(5, seed=-3)
    with pytest.raises(ValueError, match="drift must have 2 components"):
        swarm.random_initial_conditions(5, seed=0, drift=(1.0, 0.0, 0.0))
    a = swarm.random_initial_conditions(5, seed=7, drift=(1.0, 0.0))
    b = swarm.random_initial_conditions(5, seed=7, drift=(1.0, 0.0))
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])




# ---- the manifolds' verbs ---------------------------------------------------------------------------
from varp.manifolds import Euclidean, Sphere  # noqa: E402

S2 = Sphere(2)
X = (1.0, 0.0, 0.0)
Y = (0.0, 1.0, 0.0)


@pytest.mark.parametrize("verb, args, match", [
    ("exp", ((1.0, 0.0, 0.1), Y), r"Sphere\(2\)\.exp: x = \[1\.0, 0\.0, 0\.1\] is not on the sphere: its norm is 1\.00498"),
    ("exp", (X, (0.5, 1.0, 0.0)), r"Sphere\(2\)\.exp: v = \[0\.5, 1\.0, 0\.0\] is not tangent at x"),
    ("exp", (X, (0.0, NAN, 0.0)), r"Sphere\(2\)\.exp: v must be finite"),
    ("log", (X, (0.0, 2.0, 0.0)), r"Sphere\(2\)\.log: y = \[0\.0, 2\.0, 0\.0\] is not on the sphere"),
    ("log", (X, (-1.0, 0.0, 0.0)), r"Sphere\(2\)\.log is undefined for antipodal points"),
    ("log", (X, (-1.0, 1e-9, 0.0)), r"antipodal points: .* \|x \+ y\| = 1e-09 < 1e-06"),
    ("dist", (X, (0.0, INF, 0.0)), r"Sphere\(2\)\.dist: y must be finite"),
    ("dist", ((1.0, 0.0), Y), r"Sphere\(2\)\.dist: x must have 3 coordinates on its last axis, got shape \(2,\)"),
    ("transport", (X, (-1.0, 0.0, 0.0), Y), r"Sphere\(2\)\.transport is undefined for antipodal points"),
    ("transport", (X, Y, (1.0, 0.0, 0.0)), r"Sphere\(2\)\.transport: v = \[1\.0, 0\.0, 0\.0\] is not tangent at x"),
    ("project", ((2.0, 0.0, 0.0), Y), r"Sphere\(2\)\.project: x = \[2\.0, 0\.0, 0\.0\] is not on the sphere"),
])
def test_sphere_verbs_reject_bad_points_and_vectors(verb, args, match):
    with pytest.raises(ValueError, match=match):
        getattr(S2, verb)(*args)


@pytest.mark.parametrize("verb, args, match", [
    ("exp", ((0.0, NAN), (1.0, 0.0)), r"Euclidean\(2\)\.exp: x must be finite"),
    ("log", ((0.0, 0.0), (1.0, 0.0, 0.0)), r"Euclidean\(2\)\.log: y must have 2 coordinates"),
    ("transport", ((0.0, 0.0), (1.0, 1.0), (INF, 0.0)), r"Euclidean\(2\)\.transport: v must be finite"),
])
def test_euclidean_verbs_reject_bad_input(verb, args, match):
    with pytest.raises(ValueError, match=match):
        getattr(Euclidean(2), verb)(*args)


@pytest.mark.parametrize("n", [0, -1, 1.5, True])
def test_spaces_refuse_bad_dimensions(n):
    with pytest.raises(ValueError, match=r"dimension n must be a whole number >= 1"):
        Sphere(n)


# ---- mvarp.simulate -----------------------------------------------------------------------------------
from varp.manifolds import aimed_velocity, latlon_to_point  # noqa: E402
from varp.mvarp.model import simulate as mvarp_simulate  # noqa: E402

R2 = Euclidean(2)
X0_S2 = latlon_to_point(0, 0)
Q = latlon_to_point(0, 45)
TARGET = Source(tuple(Q), Ca=3.0, la=0.2, Cr=0.5, lr=0.2)  # Fig 15
V0_S2 = aimed_velocity(S2, X0_S2, Q, 0.5, 10.0)


def good(**changes):
    kw = dict(manifold=S2, sources=[TARGET], x0=X0_S2, v0=V0_S2, alpha=1.0, mu=4.0, steps=10, h=0.01)
    kw.update(changes)
    return kw


@pytest.mark.parametrize("changes, message", [
    (dict(x0=[1.0 + 1e-6, 0.0, 0.0]), r"x0 = \[1.000001, 0.0, 0.0\] is not on Sphere\(2\)"),
    (dict(x0=[1.0, 0.0, NAN]), "x0 must be finite"),
    (dict(v0=[0.1, 0.5, 0.0]), r"v0 = \[0.1, 0.5, 0.0\] is not tangent"),
    (dict(v0=[0.0, INF, 0.0]), "v0 must be finite"),
    (dict(sources=[Source((-1.0, 0.0, 0.0), Ca=3.0, la=0.2)]), r"sources\[0\].position = \[-1.0, 0.0, 0.0\] .*antipodal"),
    (dict(sources=[Source((0.0, 1.1, 0.0), Ca=3.0, la=0.2)]), r"sources\[0\].position = .* is not on Sphere\(2\)"),
    (dict(sources=[Source((1.0, 0.0), Ca=3.0, la=0.2)]), r"sources\[0\].position must have 3 components"),
    (dict(sources=[Source(tuple(X0_S2), Cr=1.0, lr=0.1)]), "sits on obstacle sources"),
    (dict(sources=["target"]), r"sources\[0\] must be a varp.potentials.Source"),
    (dict(h=0.0), "h must be > 0, got 0.0"),
    (dict(h=-0.01), "h must be > 0, got -0.01"),
    (dict(h=NAN), "h must be finite"),
    (dict(steps=0), "steps must be a whole number > 0, got 0"),
    (dict(steps=2.5), "steps must be a whole number > 0, got 2.5"),
    (dict(steps="10"), "steps must be a whole number > 0, got '10'"),
    (dict(alpha=INF), "alpha must be finite"),
    (dict(alpha=0.0), "alpha must be > 0"),
    (dict(mu=-1.0), "mu must be > 0, got -1.0"),
    (dict(manifold="S2"), "manifold must be a varp.manifolds.Manifold"),
])
def test_mvarp_simulate_rejects_bad_input(changes, message):
    with pytest.raises(ValueError, match=message):
        mvarp_simulate(**good(**changes))


def test_source_checks_its_magnitudes_and_lengths():
    with pytest.raises(ValueError, match="Source.Ca must be >= 0, got -1.0"):
        Source(tuple(Q), Ca=-1.0)
    with pytest.raises(ValueError, match="Source.lr must be > 0 where Source.Cr = 2.0 is non-zero, got 0.0"):
        Source(tuple(Q), Cr=2.0, lr=0.0)
    Source(tuple(Q), Cr=0.0, lr=0.0)  # a zero magnitude needs no length


def test_whole_float_steps_and_nearly_antipodal_source_far_enough():
    assert len(mvarp_simulate(**good(steps=10.0))) == 11
    q = latlon_to_point(0, 179)  # 1 degree from the antipode: allowed
    mvarp_simulate(**good(sources=[Source(tuple(q), Ca=3.0, la=0.2)]))


def test_mvarp_step_beyond_the_stability_limit_is_refused():
    # eq 52: v^{k+1} = P((1 - h mu) v^k + h u^k), which grows unless h mu < 2; the Heun step likewise
    for method in ("euler", "heun"):
        with pytest.raises(ValueError, match=r"h = 0\.01 is at or beyond the stability limit of eq 52 \(and "
                                             r"of the Heun step\): .* unless h < 2/mu: 0\.006667"):
            mvarp_simulate(**good(mu=300.0, method=method))
    with pytest.raises(ValueError, match=r"unless h < 2/mu: 0\.5"):
        sphere_setup("fig15a", {"mu": 4.0, "h": 0.6})
    from dataclasses import replace

    from varp.mvarp import compiled
    unstable = replace(sphere_setup("fig15a"), h=0.5)
    with pytest.raises(ValueError, match=r"unless h < 2/mu: 0\.5"):
        compiled.batch(unstable, arrival_radius=0.1, capture_radius=0.2, workers=1, progress=False)
    with pytest.raises(ValueError, match=r"unless h < 2/mu: 0\.5"):
        compiled.trajectory(unstable)


def test_mvarp_run_too_long_for_memory_is_refused():
    with pytest.raises(ValueError, match=r"steps = 10000000000000 would need .* for the run's table of 8 columns"):
        mvarp_simulate(**good(steps=10 ** 13))
    with pytest.raises(ValueError, match=r"steps = 10000000000000 would need"):
        sphere_setup("fig15a", {"steps": 10 ** 13})


def test_mvarp_blow_up_names_the_step_and_the_state(monkeypatch):
    # With the stability check out of the way, the guard behind it still names the step and the state:
    # h mu = 30, the factor (1 - h mu) of eq 52 makes |v| grow 29-fold per step until it overflows.
    from varp.mvarp import model
    monkeypatch.setattr(model, "check_run", lambda steps, h, mu, k: (steps, h, mu))
    with pytest.raises(ValueError, match="mvarp.simulate: the state became non-finite at step"):
        mvarp_simulate(R2, [Source((1.0, 1.0), Ca=1.0)], [0.0, 0.0], [0.1, 0.0], alpha=1.0, mu=3000.0, steps=500)


