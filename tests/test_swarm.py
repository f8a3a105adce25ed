"""Tests of the Levine swarm (varp.swarm, eqs 1-2)."""

import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

from varp import swarm
from varp.potentials import Source, gradient, profile_slope
from varp.studies import swarm_scans
from varp.swarm import compiled, figures, metrics, model, report, setups

POT = dict(Ca=0.5, la=2.0, Cr=1.0, lr=0.5)  # Levine's potential: C = 2, l = 0.25
REPO = Path(__file__).resolve().parents[1]
LIMITS = setups.regime_limits()  # the regime limits of data/metric_settings.csv


def cloud(N=12, seed=3, box=4.0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, box, size=(N, 2)), rng.normal(size=(N, 2))


# --- the pair forces (eq 2) ------------------------------------------------------------------------

def test_newtons_third_law_total_potential_force_is_zero():
    x, _ = cloud(40)
    f = swarm.potential_forces(x, **POT)
    scale = np.abs(f).max()
    assert scale > 1e-3
    np.testing.assert_allclose(f.sum(axis=0), 0.0, atol=1e-13 * scale * len(x))


def test_force_is_minus_the_finite_difference_gradient_of_V():
    x, _ = cloud(10)
    f = swarm.potential_forces(x, **POT)
    eps = 1e-6
    fd = np.empty_like(x)
    for i in range(len(x)):
        for k in range(2):
            xp, xm = x.copy(), x.copy()
            xp[i, k] += eps
            xm[i, k] -= eps
            fd[i, k] = -(swarm.potential_energy(xp, **POT) - swarm.potential_energy(xm, **POT)) / (2 * eps)
    np.testing.assert_allclose(f, fd, rtol=1e-6, atol=1e-8)


def test_force_matches_potentials_gradient_with_the_others_as_sources():
    x, _ = cloud(8)
    f = swarm.potential_forces(x, **POT)
    for i in range(len(x)):
        others = [Source(tuple(x[j]), **POT) for j in range(len(x)) if j != i]
        np.testing.assert_allclose(f[i], -gradient(others, x[i]), rtol=1e-12, atol=1e-14)


def test_two_particles_by_hand():
    d = 1.3
    f = swarm.potential_forces([[0.0, 0.0], [d, 0.0]], **POT)
    slope = (0.5 / 2.0) * math.exp(-d / 2.0) - (1.0 / 0.5) * math.exp(-d / 0.5)  # dV/dd, eq 2
    assert slope < 0.0  # at d = 1.3 the short repulsion wins
    np.testing.assert_allclose(f, [[slope, 0.0], [-slope, 0.0]], rtol=1e-14)
    assert math.isclose(slope, float(profile_slope(d, **POT)), rel_tol=1e-14)
    V = swarm.potential_energy([[0.0, 0.0], [d, 0.0]], **POT)
    assert math.isclose(V, -0.5 * math.exp(-d / 2.0) + 1.0 * math.exp(-d / 0.5), rel_tol=1e-14)


def test_one_step_of_two_particles_by_hand():
    x0 = np.array([[0.0, 0.0], [1.0, 0.0]])
    v0 = np.array([[0.0, 1.0], [0.0, 0.0]])  # the second starts at rest: f = 0 there
    h, alpha, beta, m = 0.1, 1.0, 0.5, 2.0
    run = swarm.simulate(x0, v0, 1, h, alpha=alpha, beta=beta, mass=m, **POT)
    s = float(profile_slope(1.0, **POT))
    # particle 0: F = +s along x (toward particle 1 when s > 0); f = (0, 1)
    v_0 = np.array([0.0 + h * (0.0 - 0.0 + s) / m, 1.0 + h * (alpha - beta * 1.0) / m])
    v_1 = np.array([h * (-s) / m, 0.0])
    np.testing.assert_allclose(run.v[1], [v_0, v_1], rtol=1e-15, atol=1e-17)
    np.testing.assert_allclose(run.x[1], x0 + h * np.array([v_0, v_1]), rtol=1e-15, atol=1e-17)


def test_coincident_particles_feel_no_force_from_each_other():
    f = swarm.potential_forces([[1.0, 1.0], [1.0, 1.0], [3.0, 1.0]], **POT)
    assert np.all(np.isfinite(f))
    np.testing.assert_allclose(f[0], f[1])


def test_zero_magnitude_term_is_left_out_even_with_zero_length():
    x, _ = cloud(6)
    only_attraction = swarm.potential_forces(x, Ca=0.5, la=2.0, Cr=0.0, lr=0.0)
    np.testing.assert_allclose(only_attraction, swarm.potential_forces(x, Ca=0.5, la=2.0, Cr=0.0, lr=1.0))
    assert model.slope_terms(0.5, 2.0, 0.0, 0.0) == (0.25, 2.0, 0.0, 1.0)


# --- the integrator (eq 1) -------------------------------------------------------------------------

def test_total_momentum_changes_only_by_propulsion_and_friction():
    """Pair forces cancel (eq 2), so m d(sum v)/dt = sum (alpha f_i - beta v_i) exactly, step by step."""
    x0, v0 = cloud(15)
    h, m = 0.05, 1.5
    run = swarm.simulate(x0, v0, 5, h, alpha=1.0, beta=0.5, mass=m, **POT)
    for n in range(5):
        v = run.v[n]
        f = v / np.linalg.norm(v, axis=1, keepdims=True)
        expected = v.sum(axis=0) + h * (1.0 * f - 0.5 * v).sum(axis=0) / m
        np.testing.assert_allclose(run.v[n + 1].sum(axis=0), expected, rtol=1e-10, atol=1e-12)


def test_lone_pair_far_apart_cruises_at_alpha_over_beta():
    run = swarm.simulate([[0.0, 0.0], [1e4, 0.0]], [[0.1, 0.0], [0.0, -0.3]], 400, 0.05,
                         alpha=1.0, beta=0.5, record_every=400, **POT)
    np.testing.assert_allclose(np.linalg.norm(run.v[-1], axis=1), 2.0, rtol=1e-4)


def test_frames_times_and_inputs_untouched():
    x0, v0 = cloud(5)
    x_copy, v_copy = x0.copy(), v0.copy()
    run = swarm.simulate(x0, v0, 10, 0.05, record_every=3, alpha=1.0, beta=0.5, **POT)
    assert run.x.shape == run.v.shape == (4, 5, 2)
    np.testing.assert_allclose(run.t, [0.0, 0.15, 0.3, 0.45])
    np.testing.assert_array_equal(run.x[0], x_copy)
    np.testing.assert_array_equal(x0, x_copy)
    np.testing.assert_array_equal(v0, v_copy)
    assert run.N == 5 and run.params["record_every"] == 3


def test_numba_and_disable_jit_give_the_same_numbers(tmp_path):
    """NUMBA_DISABLE_JIT=1 runs the same loops in Python; fastmath is off, so the numbers agree."""
    script = textwrap.dedent("""
        import sys, numpy as np
        from varp import swarm
        from varp.swarm import compiled
        x0, v0 = swarm.random_initial_conditions(9, seed=4, box=3.0)
        run = swarm.simulate(x0, v0, 40, 0.05, alpha=1.0, beta=0.5, Ca=0.5, la=2.0, Cr=1.0, lr=0.5)
        np.savez(sys.argv[1], x=run.x, v=run.v, jit=compiled.integrate.__class__.__name__)
    """)
    out = tmp_path / "nojit.npz"
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    subprocess.run([sys.executable, "-c", script, str(out)], check=True, env=env, cwd=tmp_path, timeout=120)
    plain = np.load(out)
    assert str(plain["jit"]) == "function"  # really the Python function, not a compiled dispatcher
    x0, v0 = swarm.random_initial_conditions(9, seed=4, box=3.0)
    run = swarm.simulate(x0, v0, 40, 0.05, alpha=1.0, beta=0.5, **POT)
    assert compiled.integrate.__class__.__name__ != "function"
    np.testing.assert_allclose(run.x, plain["x"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(run.v, plain["v"], rtol=1e-12, atol=1e-12)


# --- order parameters ------------------------------------------------------------------------------

angles = st.floats(0.0, 2 * math.pi)
shifts = st.floats(-50.0, 50.0)


@settings(max_examples=40, deadline=None)
@given(theta=angles, dx=shifts, dy=shifts, seed=st.integers(0, 1000))
def test_P_and_M_invariant_under_rotation_and_translation(theta, dx, dy, seed):
    x, v = cloud(20, seed=seed)
    R = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    x2 = x @ R.T + [dx, dy]
    v2 = v @ R.T
    assert math.isclose(float(swarm.polarisation(v2)), float(swarm.polarisation(v)), abs_tol=1e-12)
    assert math.isclose(float(swarm.angular_momentum(x2, v2)), float(swarm.angular_momentum(x, v)),
                        abs_tol=1e-9)
    assert math.isclose(float(metrics.radius_of_gyration(x2)), float(metrics.radius_of_gyration(x)),
                        rel_tol=1e-9)


def test_order_parameters_of_a_flock_and_a_mill():
    n = 24
    phi = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    ring = np.stack([np.cos(phi), np.sin(phi)], axis=1) * 3.0 + [5.0, -2.0]
    tangent = np.stack([-np.sin(phi), np.cos(phi)], axis=1) * 2.0
    assert float(swarm.angular_momentum(ring, tangent)) == pytest.approx(1.0, abs=1e-12)
    assert float(swarm.polarisation(tangent)) == pytest.approx(0.0, abs=1e-12)
    flock = np.tile([1.0, 2.0], (n, 1))
    assert float(swarm.polarisation(flock)) == pytest.approx(1.0, abs=1e-12)
    assert float(swarm.angular_momentum(ring, flock)) == pytest.approx(0.0, abs=1e-12)
    # frames broadcast: shape (frames, N, 2) -> (frames,)
    assert swarm.polarisation(np.stack([flock, tangent])).shape == (2,)
    assert float(swarm.polarisation(np.zeros((3, 2)))) == 0.0


def test_nearest_neighbour_and_groups():
    x = [[0.0, 0.0], [1.0, 0.0], [10.0, 0.0], [10.0, 2.0]]
    assert metrics.nearest_neighbour_distance(x) == pytest.approx(1.5)
    assert metrics.largest_group_fraction(x, 1.5) == 0.5
    assert metrics.largest_group_fraction(x, 20.0) == 1.0


# --- regimes ---------------------------------------------------------------------------------------

def test_ratios_h_stability_and_classification():
    assert swarm.potential_from_ratios(2.0, 0.25, Ca=0.5, la=2.0) == dict(Ca=0.5, la=2.0, Cr=1.0, lr=0.5)
    assert not swarm.h_stable(2.0, 0.25) and swarm.h_stable(4.0, 0.6)
    with pytest.raises(ValueError, match="l = 1.5"):
        swarm.h_stable(1.0, 1.5)
    assert metrics.classify(0.95, 0.0, 0.5, 1.0, LIMITS) == "flock"
    assert metrics.classify(0.02, 0.8, 0.4, 1.0, LIMITS) == "mill"
    assert metrics.classify(0.02, 0.8, 0.05, 1.0, LIMITS) == "collapse"  # a spinning pile is a collapse
    assert metrics.classify(0.95, 0.0, 5.0, 0.1, LIMITS) == "dispersed"
    assert metrics.classify(0.02, 0.1, 0.3, 1.0, LIMITS) == "clump"


def test_experiment_table_loads_and_every_row_runs_briefly():
    exps = setups.load_experiments(REPO / "data" / "swarm_experiments.csv")
    assert {"mill", "regime_flock", "regime_collapse", "phase_diagram", "mill_scaling", *report.H_STABILITY} <= set(exps)
    mill = exps["mill"]
    levine = (mill["alpha"], mill["beta"], mill["Ca"], mill["la"], mill["C"], mill["l"])
    assert levine == (1, 0.5, 0.5, 2, 2, 0.25)
    assert mill["N"] >= 200
    run = swarm_scans.run_experiment(mill, N=20, steps=20)
    assert run.x.shape[1] == 20 and run.params["Cr"] == 1.0 and run.params["lr"] == 0.5
    table, _ = swarm_scans.phase_diagram(exps["phase_diagram"], LIMITS, cells=3, N=8, steps=10, seeds=[1], workers=1)
    assert list(table.columns[:5]) == ["C", "l", "C_l2", "h_stable", "regime"] and len(table) == 9
    assert set(table["regime"]) <= set(metrics.REGIMES)
    np.testing.assert_allclose(sorted(set(table["C"])), np.geomspace(0.1, 1000.0, 3))
    sizes = swarm_scans.size_scan(exps["hstab_C32"], LIMITS, N_values=[10, 20], seeds=[1, 2], steps=10, workers=1)
    assert list(sizes["N"]) == [10, 10, 20, 20] and list(sizes["seed"]) == [1, 2, 1, 2]
    with pytest.raises(ValueError, match="several"):
        swarm_scans.run_experiment(exps["phase_diagram"])


def test_malformed_table_names_file_row_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    text = (REPO / "data" / "swarm_experiments.csv").read_text().splitlines()
    header = text[0].split(",")
    row = text[1].split(",")
    row[header.index("h")] = "fast"
    path.write_text("\n".join([text[0], ",".join(row)]) + "\n")
    with pytest.raises(ValueError, match=r"bad.csv, row 2 \(experiment mill\), column 'h': 'fast' is not a number"):
        setups.load_experiments(path)


def test_plots_return_figures():
    x0, v0 = swarm.random_initial_conditions(15, seed=2, drift=(1.0, 0.0))
    run = swarm.simulate(x0, v0, 20, 0.05, record_every=5, alpha=1.0, beta=0.5, **POT)
    exps = setups.load_experiments(REPO / "data" / "swarm_experiments.csv")
    table, _ = swarm_scans.phase_diagram(exps["phase_diagram"], LIMITS, cells=3, N=8, steps=5, seeds=[1, 2, 3], workers=1)
    scans = []
    for name in ("hstab_collapse", "hstab_C32"):
        t = swarm_scans.size_scan(exps[name], LIMITS, N_values=[10, 20], seeds=[1, 2], steps=5, workers=1)
        t.insert(0, "cell", name)
        t["C"], t["l"] = exps[name]["C"], exps[name]["l"]
        t["C_l2"] = t["C"] * t["l"] ** 2
        scans.append(t)
    scan = pd.concat(scans, ignore_index=True)
    fits = pd.DataFrame({n: metrics.scaling_metrics(t) for n, t in scan.groupby("cell")}).T
    mill = swarm_scans.size_scan(exps["mill_scaling"], LIMITS, N_values=[10, 20], seeds=[1, 2], steps=5, workers=1)
    ring = swarm_scans.ring_theory(exps["mill_scaling"], [10, 200])
    figs = [figures.snapshots(run), figures.snapshots(run, times=[0.0, 1.0]),
            figures.order_parameters({"a": run, "b": run}), figures.phase_diagram(table),
            figures.h_stability(scan, fits), figures.mill_scaling(mill, ring)]
    assert all(isinstance(fig, Figure) for fig in figs)
    assert len(figs[1].axes) == 2
    assert figs[3].axes[0].get_xscale() == figs[3].axes[0].get_yscale() == "log"


# --- the cut-off pair loop, the start at a fixed density, the ring mill ------------------------------

def truncated_forces(x, cutoff, Ca, la, Cr, lr):
    """-grad_i V summed in numpy over the pairs closer than `cutoff`: what the cell list must give."""
    diff = x[:, None, :] - x[None, :, :]
    d = np.sqrt((diff ** 2).sum(axis=-1))
    near = (d < cutoff) & (d > 0.0)
    g = np.where(near, profile_slope(np.where(near, d, 1.0), Ca, la, Cr, lr) / np.where(near, d, 1.0), 0.0)
    return -(g[..., None] * diff).sum(axis=1)


@pytest.mark.parametrize("N, box, cutoff", [(60, 30.0, 4.0), (200, 80.0, 8.0), (7, 5.0, 1.0), (50, 3.0, 100.0)])
def test_cutoff_sum_is_the_all_pairs_sum_over_the_pairs_within_the_cutoff(N, box, cutoff):
    """The cell list visits every pair closer than r_c exactly once, whatever the bucket a particle
    wraps into: negative coordinates, a far straggler, fewer buckets than cells."""
    rng = np.random.default_rng(N)
    x = rng.uniform(-box / 2, box / 2, size=(N, 2))
    x[0] = [1e7, -3e6]                      # a straggler far beyond the grid: it wraps onto some bucket
    x[1] = x[2] + [0.3 * cutoff, 0.0]       # a pair well inside r_c
    f = swarm.potential_forces(x, **POT, cutoff=cutoff)
    expected = truncated_forces(x, cutoff, **POT)
    np.testing.assert_allclose(f, expected, rtol=1e-11, atol=1e-13 * np.abs(expected).max())
    if cutoff > 2 * box:    # every pair but the straggler's within reach: the all-pairs sum
        full = swarm.potential_forces(x, **POT)
        np.testing.assert_allclose(f[1:], full[1:], rtol=1e-11, atol=1e-13 * np.abs(full).max())


def test_cutoff_error_is_below_the_left_out_tail():
    """At r_c = k max(l_a, l_r) every left-out term is below e^-k of its contact value: for a small
    cloud the force error, relative to the largest force, is of that order and falls with k."""
    x, _ = swarm.random_initial_conditions(300, seed=5, box=60.0)
    full = swarm.potential_forces(x, **POT)
    errors = [np.abs(swarm.potential_forces(x, **POT, cutoff=k * 2.0) - full).max() / np.abs(full).max()
              for k in (2.0, 4.0, 8.0)]
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-3


def test_simulate_with_a_cutoff_beyond_the_swarm_follows_the_all_pairs_run():
    x0, v0 = swarm.random_initial_conditions(30, seed=6, box=4.0, drift=(1.0, 0.0))
    a = swarm.simulate(x0, v0, 60, 0.05, alpha=1.0, beta=0.5, **POT)
    b = swarm.simulate(x0, v0, 60, 0.05, alpha=1.0, beta=0.5, cutoff=1e3, **POT)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-9, atol=1e-10)
    assert b.params["cutoff"] == 1e3 and a.params["cutoff"] is None
    with pytest.raises(ValueError, match="cutoff"):
        swarm.simulate(x0, v0, 5, 0.05, alpha=1.0, beta=0.5, cutoff=-1.0, **POT)


def test_lattice_start_keeps_its_density_at_every_N():
    for N in (10, 50, 200):
        x0, v0 = swarm.lattice_initial_conditions(N, seed=1, spacing=1.5, jitter=0.0, speed=0.0, drift=(2.0, 0.0))
        assert metrics.nearest_neighbour_distance(x0) == pytest.approx(1.5, rel=1e-12)
        np.testing.assert_array_equal(v0, np.tile([2.0, 0.0], (N, 1)))
    a = swarm.lattice_initial_conditions(20, seed=3, spacing=1.0)
    b = swarm.lattice_initial_conditions(20, seed=3, spacing=1.0)
    np.testing.assert_array_equal(a[0], b[0])


def test_pair_minimum_is_where_the_pair_force_vanishes():
    for C, l in ((2.0, 0.25), (0.5, 0.4), (32.0, 0.2), (100.0, 0.12)):
        pot = swarm.potential_from_ratios(C, l, Ca=0.5, la=2.0)
        d = swarm.pair_minimum(**pot)
        assert abs(float(profile_slope(d, **pot))) < 1e-12
        assert float(profile_slope(0.9 * d, **pot)) < 0.0 < float(profile_slope(1.1 * d, **pot))
    with pytest.raises(ValueError, match="no well"):
        swarm.pair_minimum(0.5, 2.0, 0.1, 0.5)     # C_r/l_r < C_a/l_a: attraction wins at every distance


def test_a_ring_at_the_theory_radius_feels_exactly_the_centripetal_force():
    """`ring_mill_radii`: on a ring of that radius the inward component of -grad V on each particle is
    m v^2 / R with v = alpha/beta (the simulated kernel, not the theory's sum, is asked)."""
    N = 200
    radii = swarm.ring_mill_radii(N, **swarm.LEVINE)
    assert len(radii) == 2
    for R in radii:
        phi = 2 * math.pi * np.arange(N) / N
        x = R * np.stack([np.cos(phi), np.sin(phi)], axis=1)
        f = swarm.potential_forces(x, **POT)
        inward = -(f * x).sum(axis=1) / R
        np.testing.assert_allclose(inward, (1.0 / 0.5) ** 2 / R, rtol=1e-8)
    assert swarm.ring_mill_radii(50, **swarm.LEVINE) == []      # too few to hold a ring at speed 2


def test_power_law_and_majority():
    N = np.repeat([50, 100, 200, 400, 800], 3)
    y = 0.7 * N ** 0.5 * np.exp(np.tile([-0.01, 0.0, 0.01], 5))
    fit = metrics.power_law(N, y)
    assert fit["gamma"] == pytest.approx(0.5, abs=1e-12) and fit["gamma_low"] < 0.5 < fit["gamma_high"]
    assert fit["gamma_high"] - fit["gamma_low"] < 0.02
    with pytest.raises(ValueError, match="two N"):
        metrics.power_law([10, 10, 10], [1.0, 2.0, 3.0])
    assert metrics.majority(["mill", "mill", "flock"]) == ("mill", 0.6667)
    assert metrics.majority(["mill", "flock", "dispersed"]) == ("dispersed", 0.3333)


# --- the phase diagram's sizes: the regimes inside each region do not depend on them ------------------

#: Cells well inside the regions of the diagram (notebook 01), one per regime it shows there.
INTERIOR = {"collapse": (0.1, 0.5), "flock": (3.0, 0.3), "dispersed": (1000.0, 0.5), "clump": (0.3, 0.12)}


def test_the_diagrams_regimes_do_not_change_with_its_N_steps_and_seeds():
    """The diagram's N, steps and seeds (data/swarm_experiments.csv) are the least the build can
    afford; inside each region twice the N (at the same density), twice the steps and five other
    seeds give the same majority regime."""
    exp = setups.load_experiments()["phase_diagram"]
    bigger = dict(exp, N=2 * exp["N"], box=exp["box"] * math.sqrt(2), steps=2 * exp["steps"], seed=11, seeds=5)
    for regime, (C, l) in INTERIOR.items():
        for row in (exp, bigger):
            runs = [swarm.simulate(**setups.experiment_job(row, C=C, l=l, seed=s)) for s in setups.seeds_of(row)]
            labels = [metrics.summarise(r, LIMITS)["regime"] for r in runs]
            assert metrics.majority(labels)[0] == regime, (C, l, row["N"], labels)



# --- what the report does to save time: the same numbers ------------------------------------------

def test_summaries_share_one_distance_matrix_and_give_the_separate_functions_numbers():
    """summarise and scan_summary compute the last frame's pair distances once; their nn, group and
    the bound part's nn equal the public functions' on every regime, a partly dispersed swarm too."""
    exps = setups.load_experiments(REPO / "data" / "swarm_experiments.csv")
    for C, l in ((1000.0, 0.9), (3.0, 0.3), (0.1, 0.1), (2.0, 0.25)):
        run = model.simulate(**setups.experiment_job(exps["phase_diagram"], N=30, C=C, l=l, seed=2))
        x, cut = run.x[-1], 2.0 * run.params["la"]
        members = metrics.largest_group(x, cut)
        s, f = metrics.scan_summary(run, LIMITS), metrics.summarise(run, LIMITS)
        assert f["nn"] == metrics.nearest_neighbour_distance(x)
        assert f["group"] == s["group"] == metrics.largest_group_fraction(x, cut)
        expected = metrics.nearest_neighbour_distance(x[members]) if members.sum() > 1 else math.nan
        assert s["nn"] == expected or (math.isnan(s["nn"]) and math.isnan(expected))


def test_a_scan_reads_a_longer_run_of_the_same_start_bit_for_bit():
    """head_of cuts a run that started alike and ran longer (eq 1's first steps are the same); any
    other difference (start, potential, step, a shorter run) gives None and the scan runs afresh."""
    exp = dict(setups.load_experiments(REPO / "data" / "swarm_experiments.csv")["mill_scaling"], steps=40)
    long_job = setups.experiment_job(dict(exp, steps=100), N=20, seed=1)
    long_run = model.simulate(**long_job)
    job = setups.experiment_job(exp, N=20, seed=1)
    head = swarm_scans.head_of((long_job, long_run), job)
    fresh = model.simulate(**job)
    assert np.array_equal(head.x, fresh.x) and np.array_equal(head.v, fresh.v) and np.array_equal(head.t, fresh.t)
    assert swarm_scans.head_of((job, fresh), long_job) is None                       # shorter: not enough steps
    assert swarm_scans.head_of((long_job, long_run), dict(job, h=0.04)) is None
    assert swarm_scans.head_of((long_job, long_run), setups.experiment_job(exp, N=20, seed=2)) is None
    assert swarm_scans.head_of((long_job, long_run), dict(job, steps=30)) is None     # between two frames
    known = [(long_job, long_run)]
    with_known = swarm_scans.size_scan(exp, LIMITS, N_values=[20], seeds=[1, 2], known=known, workers=2)
    assert with_known.equals(swarm_scans.size_scan(exp, LIMITS, N_values=[20], seeds=[1, 2], workers=1))


def test_scans_on_threads_return_in_the_order_of_the_jobs():
    exp = dict(setups.load_experiments(REPO / "data" / "swarm_experiments.csv")["hstab_levine"], steps=10)
    jobs = [setups.experiment_job(exp, N=N, seed=s) for N in (10, 30, 20) for s in (1, 2)]
    assert swarm_scans.run_scans(jobs, LIMITS, workers=2) == swarm_scans.run_scans(jobs, LIMITS, workers=1)
    assert swarm_scans.run_scans(jobs, LIMITS, workers=2) == [swarm_scans.scanned(j, LIMITS) for j in jobs]


# --- the compiled loop against the numpy reference of eqs 1-2 (varp.swarm.model) ----------------------

def test_the_compiled_pair_loops_are_the_reference_forces_to_rounding():
    x0, _ = swarm.random_initial_conditions(25, seed=3, box=4.0)
    terms = model.slope_terms(0.5, 2.0, 1.0, 0.5)
    ref = model.reference_forces(x0, *terms)
    np.testing.assert_allclose(model.potential_forces(x0, **POT), ref, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(model.potential_forces(x0, **POT, cutoff=100.0), ref, rtol=1e-12, atol=1e-13)


def test_the_compiled_simulate_is_the_reference_simulate_to_rounding():
    x0, v0 = swarm.random_initial_conditions(12, seed=5, box=3.0)
    a = model.reference_simulate(x0, v0, 200, 0.05, **swarm.LEVINE)
    b = swarm.simulate(x0, v0, 200, 0.05, **swarm.LEVINE)
    np.testing.assert_allclose(b.x, a.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.v, a.v, rtol=0, atol=1e-9)
    assert list(b.table().columns) == ["step", "t", "agent", "x1", "x2", "v1", "v2"]
    np.testing.assert_array_equal(b.table()[["x1", "x2"]].to_numpy().reshape(b.x.shape), b.x)
