"""M-VARP on S^2 in compiled loops: batches of trajectories, and long single runs.

`varp.mvarp.model` is the reference implementation, written against the manifold protocol. These
loops are its twins on S^2 alone, for maps and for runs of 10^5-10^6 steps, built on eq 53's compiled
operators (`varp.manifolds.compiled`), next to what they mirror:

    _s2_control     u of eq 42, as `varp.mvarp.model.ControlField`
    _s2_step        eq 52, and the geodesic Heun step of `varp.mvarp.model.heun_step`
    _s2_cell        the equal-area cells of `varp.mvarp.metrics.coverage`

The numbers agree with the model to rounding (the same operations in the same order, but numpy's and
numba's elementary functions may round differently: about 1e-14 apart after 1,000 steps);
`tests/test_compiled.py` pins `trajectory` to `varp.mvarp.model.simulate` on every row of
`data/sphere_experiments.csv`, and `_s2_cell` to `coverage`.

    batch(setup, vary, ...)   many trajectories, one summary row each (outcome, capture, coverage ...)
    trajectory(setup)         one full run: the table of `varp.mvarp.model.simulate`, 50-200 times faster

A batch stops a trajectory only on a collision by default: on S^2 "reaches the target" (Figs 15-16)
means being held near it to the end, which no single step makes certain.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numba import njit

from .. import batch as B
from ..checks import check_stable_step, non_finite_state, nonnegative, positive, positive_int
from ..manifolds import Sphere, aimed_velocity, latlon_to_point
from ..manifolds.compiled import s2_dist, s2_exp, s2_log, s2_transport
from ..potentials import exponential_only, slope, slope_columns
from .model import METHODS, check_run, columns
from .setups import MvarpSetup

#: The columns of data/sphere_experiments.csv that a batch can vary per trajectory.
VARY = ("alpha", "x0_lat", "x0_lon", "speed0", "aim0", "target_lat", "target_lon",
        "Ca_T", "la_T", "Cr_T", "lr_T")
# Summary columns written by the batch loop (steps are row indices of the run, -1 = never).
_SUMMARY = ("arrival_step", "collision_step", "last_step", "capture_step",
            "min_target_distance", "min_obstacle_distance", "fraction_near",
            "median_distance_second_half", "coverage", "x1", "x2", "x3", "v1", "v2", "v3")
_BANDS, _SECTORS = 18, 36   # the equal-area cells of varp.mvarp.metrics.coverage
# Columns of a trajectory's source table; source 0 is the target. A term whose magnitude is 0 has
# coefficient 0 and length 1 (`potentials.slope_columns`), so it adds an exact 0.
#   (q_1, q_2, q_3, C_a/l_a, l_a, -C_r/l_r, l_r)       as varp.mvarp.model.ControlField
_slope = njit(cache=True, nogil=True)(slope)            # dV/dd, varp.potentials.slope


@njit(cache=True, nogil=True)
def _s2_control(src, i, alpha, x0, x1, x2, v0, v1, v2):
    """u = alpha v/|v| + sum_j dV_j/dd(d_j) log_x(q_j)/d_j (eq 42), with log_x(q) = d w/|w|."""
    f0 = 0.0
    f1 = 0.0
    f2 = 0.0
    for j in range(src.shape[1]):
        l0, l1, l2 = s2_log(x0, x1, x2, src[i, j, 0], src[i, j, 1], src[i, j, 2])   # log_x(q_j)
        d = math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)                           # d(x, q_j), eq 33
        if d == 0.0:
            continue
        k = _slope(d, src[i, j, 3], src[i, j, 4], src[i, j, 5], src[i, j, 6]) / d   # varp.potentials.slope
        f0 += k * l0
        f1 += k * l1
        f2 += k * l2
    speed = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    if speed > 0.0:
        return alpha * (v0 / speed) + f0, alpha * (v1 / speed) + f1, alpha * (v2 / speed) + f2
    return f0, f1, f2


@njit(cache=True, nogil=True)
def _s2_step(src, i, alpha, mu, h, heun, x0, x1, x2, v0, v1, v2):
    """One step: eq 52, or the geodesic Heun step of `varp.mvarp.model.heun_step`."""
    u0, u1, u2 = _s2_control(src, i, alpha, x0, x1, x2, v0, v1, v2)
    if not heun:
        y0, y1, y2 = s2_exp(x0, x1, x2, h * v0, h * v1, h * v2)            # x^{k+1}
        damp = 1.0 - h * mu
        w0, w1, w2 = s2_transport(x0, x1, x2, y0, y1, y2, damp * v0 + h * u0, damp * v1 + h * u1,
                                   damp * v2 + h * u2)                        # v^{k+1}
        return y0, y1, y2, w0, w1, w2
    a0, a1, a2 = u0 - mu * v0, u1 - mu * v1, u2 - mu * v2                    # sigma(x, v)
    p0, p1, p2 = s2_exp(x0, x1, x2, h * v0, h * v1, h * v2)                 # predictor
    q0, q1, q2 = s2_transport(x0, x1, x2, p0, p1, p2, v0 + h * a0, v1 + h * a1, v2 + h * a2)
    c0, c1, c2 = _s2_control(src, i, alpha, p0, p1, p2, q0, q1, q2)
    b0, b1, b2 = s2_transport(p0, p1, p2, x0, x1, x2, c0 - mu * q0, c1 - mu * q1, c2 - mu * q2)
    hh = 0.5 * h
    y0, y1, y2 = s2_exp(x0, x1, x2, h * (v0 + hh * a0), h * (v1 + hh * a1), h * (v2 + hh * a2))
    w0, w1, w2 = s2_transport(x0, x1, x2, y0, y1, y2, v0 + hh * (a0 + b0), v1 + hh * (a1 + b1),
                               v2 + hh * (a2 + b2))
    return y0, y1, y2, w0, w1, w2


@njit(cache=True, nogil=True)
def _s2_cell(x0, x1, x2):
    """The equal-area cell of varp.mvarp.metrics.coverage holding x (band * sectors + sector)."""
    r = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    band = int((x2 / r + 1.0) / 2.0 * _BANDS)
    band = min(max(band, 0), _BANDS - 1)
    lon = math.atan2(x1 / r, x0 / r)
    sector = int((lon + math.pi) / (2.0 * math.pi) * _SECTORS)
    sector = min(max(sector, 0), _SECTORS - 1)
    return band * _SECTORS + sector


@njit(cache=True, nogil=True)
def _sphere_batch(x_init, v_init, alpha, src, mu, h, steps, heun, arrival_radius, capture_radius,
                  collision_radius, stop_reached, stop_collided, out):
    """Run every trajectory i of the batch; out[i] gets its summary (columns _SPHERE_SUMMARY)."""
    n_src = src.shape[1]
    half = steps // 2
    tail = np.empty(steps - half + 1)
    cells = np.zeros(_BANDS * _SECTORS, dtype=np.bool_)
    for i in range(x_init.shape[0]):
        x0, x1, x2 = x_init[i, 0], x_init[i, 1], x_init[i, 2]
        v0, v1, v2 = v_init[i, 0], v_init[i, 1], v_init[i, 2]
        cells[:] = False
        visited = 0
        arrival = -1
        collision = -1
        last_outside = -1
        near = 0
        n_tail = 0
        min_t = math.inf
        min_o = math.inf
        last = steps
        for n in range(steps + 1):
            d_t = s2_dist(x0, x1, x2, src[i, 0, 0], src[i, 0, 1], src[i, 0, 2])
            if d_t < min_t:
                min_t = d_t
            if d_t > capture_radius:
                last_outside = n
            else:
                near += 1
            if n >= half:
                tail[n_tail] = d_t
                n_tail += 1
            c = _s2_cell(x0, x1, x2)
            if not cells[c]:
                cells[c] = True
                visited += 1
            for j in range(1, n_src):
                d_o = s2_dist(x0, x1, x2, src[i, j, 0], src[i, j, 1], src[i, j, 2])
                if d_o < min_o:
                    min_o = d_o
                if collision < 0 and d_o <= collision_radius:
                    collision = n
            if arrival < 0 and d_t <= arrival_radius:
                arrival = n
            if (stop_collided and collision >= 0) or (stop_reached and arrival >= 0) or n == steps:
                last = n
                break
            x0, x1, x2, v0, v1, v2 = _s2_step(src, i, alpha[i], mu, h, heun, x0, x1, x2, v0, v1, v2)
            if not (math.isfinite(x0) and math.isfinite(x1) and math.isfinite(x2) and math.isfinite(v0)
                    and math.isfinite(v1) and math.isfinite(v2)):
                last = n + 1
                min_t = B.NON_FINITE
                break
        out[i, 0] = arrival
        out[i, 1] = collision
        out[i, 2] = last
        out[i, 3] = last_outside + 1 if last_outside < last else -1
        out[i, 4] = min_t
        out[i, 5] = min_o
        out[i, 6] = near / (last + 1)
        out[i, 7] = np.median(tail[:n_tail]) if n_tail > 0 else math.nan
        out[i, 8] = visited / (_BANDS * _SECTORS)
        out[i, 9] = x0
        out[i, 10] = x1
        out[i, 11] = x2
        out[i, 12] = v0
        out[i, 13] = v1
        out[i, 14] = v2


@njit(cache=True, nogil=True)
def _sphere_record(x_init, v_init, alpha, src, mu, h, steps, heun, out):
    """One trajectory (batch row 0), every step: out[n] = (x1, x2, x3, v1, v2, v3) at step n.

    Returns -1, or the step at which the state stopped being finite.
    """
    x0, x1, x2 = x_init[0, 0], x_init[0, 1], x_init[0, 2]
    v0, v1, v2 = v_init[0, 0], v_init[0, 1], v_init[0, 2]
    for n in range(steps + 1):
        out[n, 0] = x0
        out[n, 1] = x1
        out[n, 2] = x2
        out[n, 3] = v0
        out[n, 4] = v1
        out[n, 5] = v2
        if n == steps:
            break
        x0, x1, x2, v0, v1, v2 = _s2_step(src, 0, alpha[0], mu, h, heun, x0, x1, x2, v0, v1, v2)
        if not math.isfinite(x0 + x1 + x2 + v0 + v1 + v2):
            return n + 1
    return -1


def _sphere_chunk(x_init, v_init, alpha, src, mu, h, steps, heun, arrival_radius, capture_radius,
                  collision_radius, stop_reached, stop_collided):
    out = np.empty((x_init.shape[0], len(_SUMMARY)))
    _sphere_batch(x_init, v_init, alpha, src, mu, h, steps, heun, arrival_radius, capture_radius,
                  collision_radius, stop_reached, stop_collided, out)
    return out


def _sphere_arrays(setup, vary: dict, n: int):
    """Initial points and velocities (n, 3), alpha (n,) and source tables (n, S, 7) of an S^2 batch."""
    B.check_batch_memory(n, len(setup.sources), 7)
    where = f"mvarp.compiled.batch (panel {setup.panel})"
    exponential_only(setup.sources, where)
    S2 = setup.manifold
    if not (isinstance(S2, Sphere) and S2.dim == 2):
        raise ValueError(f"{where}: the compiled batch runs on Sphere(2), got {S2!r}")
    row = setup.row
    alpha = B.column(vary, "alpha", setup.alpha, n)
    if np.any(alpha <= 0.0):
        raise ValueError(f"{where}: alpha must be > 0, got {float(alpha[alpha <= 0.0][0])!r}")
    T = setup.target
    if "target_lat" in vary or "target_lon" in vary:
        q = latlon_to_point(B.column(vary, "target_lat", row["target_lat"], n),
                            B.column(vary, "target_lon", row["target_lon"], n))
    else:
        q = np.broadcast_to(np.asarray(T.position), (n, 3))
    if any(k in vary for k in ("x0_lat", "x0_lon")):
        x0 = latlon_to_point(B.column(vary, "x0_lat", row["x0_lat"], n), B.column(vary, "x0_lon", row["x0_lon"], n))
    else:
        x0 = np.broadcast_to(np.asarray(setup.x0), (n, 3))
    if any(k in vary for k in ("x0_lat", "x0_lon", "speed0", "aim0", "target_lat", "target_lon")):
        # v^0 re-aimed for every trajectory at once, by the function that aims a set-up's v^0
        try:
            v0 = aimed_velocity(S2, x0, q, B.column(vary, "speed0", row["speed0"], n),
                                B.column(vary, "aim0", row["aim0"], n))
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None
    else:
        v0 = np.broadcast_to(np.asarray(setup.v0), (n, 3))
    src = np.empty((n, len(setup.sources), 7))
    src[:, 0, :3] = q
    src[:, 0, 3], src[:, 0, 4], src[:, 0, 5], src[:, 0, 6] = B.target_terms(vary, T, n, where)
    for j, o in enumerate(setup.obstacles, start=1):
        src[:, j] = (*o.position, *slope_columns(o.Ca, o.la, o.Cr, o.lr))
    return np.ascontiguousarray(x0, dtype=float), np.ascontiguousarray(v0, dtype=float), \
        np.ascontiguousarray(alpha), src


def _check_sphere_setup(setup) -> None:
    """Refuse what the S^2 loops cannot run: not an `MvarpSetup`, another manifold, extra terms."""
    if not isinstance(setup, MvarpSetup):
        raise ValueError(f"setup must be a varp.mvarp.setups.MvarpSetup (sphere_setup('fig15a')), got {setup!r}")
    if setup.manifold != Sphere(2) or setup.terms:
        raise ValueError(f"the compiled loops run M-VARP on Sphere(2) with point sources only; {setup.name!r} is on "
                         f"{setup.manifold!r}" + (f" with {len(setup.terms)} extra potential terms" if setup.terms else "")
                         + ": use its simulate()")


def batch(setup, vary: dict | None = None, *, arrival_radius: float, capture_radius: float,
          collision_radius: float = 0.0, stop_on=("collided",), steps: int | None = None,
          client=None, workers: int = 2, chunk_size: int | None = None, progress: bool | None = None):
    """Run many M-VARP trajectories on S^2 (eq 42; `setup.method`: eq 52 or the geodesic Heun
    step) and return one summary row per trajectory.

    Parameters
    ----------
    setup : varp.mvarp.setups.MvarpSetup
        The panel every trajectory starts from (`sphere_setup("fig15a")`).
    vary : dict
        {column: values} of `data/sphere_experiments.csv`, one value per trajectory. Known: alpha,
        x0_lat, x0_lon, speed0, aim0, target_lat, target_lon, Ca_T, la_T, Cr_T, lr_T (v^0 is
        re-aimed when the start, the target, speed0 or aim0 change).
    arrival_radius : float
        "reached": within this geodesic distance of the target (rad).
    capture_radius : float
        ``capture_step``: the first step from which the state stays within this distance of the
        target to the end (NaN if it ends outside); ``fraction_near`` counts the steps that close.
    collision_radius : float
        "collided": within this distance of an obstacle (rad); 0 counts only an exact hit.
    stop_on : sequence of {"reached", "collided"}
        The outcomes that end a trajectory early. Only "collided" by default: on S^2 "reaches the
        target" (Figs 15-16) means being held near it to the end, which no single step makes certain.
    steps : int, optional
        Steps per trajectory (default: the panel's).

    Returns
    -------
    pandas.DataFrame
        One row per trajectory, in input order: the varied columns, then ``outcome`` (first event),
        ``arrival_step``, ``collision_step``, ``capture_step`` (NaN if never), ``last_step``,
        ``min_target_distance``, ``min_obstacle_distance`` (rad), ``fraction_near``,
        ``median_distance_second_half`` (rad), ``coverage`` (share of the 648 cells of
        `varp.mvarp.metrics.coverage` visited), and the final state ``x1 x2 x3 v1 v2 v3``. These are the
        numbers `varp.mvarp.metrics.metrics` computes from a full run, computed on the fly.
    """
    _check_sphere_setup(setup)
    if setup.method not in METHODS:
        raise ValueError(f"setup.method must be one of {METHODS}, got {setup.method!r}")
    stop_on, workers, chunk_size, arrival_radius, collision_radius = B.check_run_options(
        stop_on, workers, chunk_size, client, progress, arrival_radius, collision_radius)
    capture_radius = nonnegative("capture_radius", capture_radius)
    steps = positive_int("steps", setup.steps if steps is None else steps)
    check_stable_step("h", positive("h", setup.h), 2.0 / positive("mu", setup.mu), "eq 52 (and of the Heun step)",
                      "2/mu")
    vary, n = B.check_vary(vary, VARY, "sphere")
    h = positive("h", setup.h)
    mu = positive("mu", setup.mu)
    x0, v0, alpha, src = _sphere_arrays(setup, vary, n)
    heun = setup.method == "heun"
    shared = (mu, h, steps, heun, arrival_radius, capture_radius, collision_radius,
              "reached" in stop_on, "collided" in stop_on)
    warm = (x0[:1], v0[:1], alpha[:1], src[:1], mu, h, 1, heun, arrival_radius, capture_radius,
            collision_radius, True, True)
    summary = B.run_chunks(_sphere_chunk, (x0, v0, alpha, src), shared, warm, client=client,
                           workers=workers, chunk_size=chunk_size, progress=progress,
                           label=f"batch {setup.panel}")
    B.raise_non_finite("mvarp.compiled.batch", summary, vary, 4, 2)
    out = B.frame(vary, n)
    arrival, collision = summary[:, 0], summary[:, 1]
    out["outcome"] = B.first_event(arrival, collision)
    for k, name in enumerate(_SUMMARY):
        col = summary[:, k]
        out[name] = np.where(col >= 0, col, np.nan) if name.endswith("_step") else col
    return out


def trajectory(setup):
    """One S^2 run of `setup` by the compiled loop of `batch`: the table of `varp.mvarp.simulate`.

    Same columns (step t x1 x2 x3 v1 v2 v3) and the same scheme (eq 52, or the geodesic Heun step
    of `varp.mvarp.model.heun_step` for `setup.method == "heun"`); the numbers agree to rounding (see the module's
    docstring), 50-200 times faster (tests/test_compiled.py).
    """
    _check_sphere_setup(setup)
    if setup.method not in METHODS:
        raise ValueError(f"setup.method must be one of {METHODS}, got {setup.method!r}")
    steps, h, _ = check_run(setup.steps, setup.h, setup.mu, 3)
    x0, v0, alpha, src = _sphere_arrays(setup, {}, 1)
    out = np.empty((steps + 1, 8))
    failed = _sphere_record(x0, v0, alpha, src, positive("mu", setup.mu), h, steps,
                            setup.method == "heun", out[:, 2:])
    if failed >= 0:
        raise non_finite_state("mvarp.compiled.trajectory", int(failed), {"step": int(failed)})
    out[:, 0] = np.arange(steps + 1)
    out[:, 1] = out[:, 0] * h
    run = pd.DataFrame(out, columns=columns(3))
    run["step"] = run["step"].astype(int)
    return run
