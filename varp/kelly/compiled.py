"""The Kelly robot's equations in compiled loops: batches of trajectories, and long single runs.

`varp.kelly.model` is the reference implementation, written like the equations. These loops are its
twins for work the reference cannot do in reasonable time (maps of 10,000 starts, runs of 600,000
steps): they compile the model's own thrust law (eqs 20-23) and plant (eq 5) with numba, and restate
only what numba cannot compile from the model, next to it here:

    _kelly_field    grad V of eq 7, as `varp.potentials.planar_gradient`, with the distances to the
                    target and the nearest obstacle computed on the way
    _kelly_step     forward Euler (eqs 29-32) and RK4, as the model's steps

`tests/test_compiled.py` pins `trajectory` to `varp.kelly.model.simulate`, bit for bit, on every row
of `data/kelly_experiments.csv`.

    batch(setup, vary, ...)   many trajectories, one summary row each (outcome, arrival time, ...)
    trajectory(setup)         one full run: the table of `varp.kelly.model.simulate`, 20-100 times faster

A batch keeps only running minima and counters per trajectory, and stops a trajectory as soon as its
outcome is certain (see `varp.batch`): reached, collided, or timed out at t_final.

>>> from varp.kelly.setups import kelly_setup
>>> setup = kelly_setup("fig02", {"t_final": 30})
>>> out = batch(setup, {"start_x": [0.0, 11.0], "start_y": [0.0, 11.0]}, arrival_radius=0.5,
...             collision_radius=0.25, workers=1, progress=False)
>>> out["outcome"].tolist(), out["arrival_time"].round(2).tolist()
(['timed_out', 'reached'], [nan, 6.03])
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numba import njit

from ..elementary import cos_sin
from .. import batch as B
from ..checks import non_finite_state, positive
from ..potentials import check_sources, exponential_only, slope, slope_columns
from . import model, sensing
from .setups import KellySetup

# The thrust law and the plant are written once, in varp.kelly.model, and the slope of the potential
# in varp.potentials; the loops compile them.
_slope = njit(cache=True, nogil=True)(slope)
_thrusts = njit(cache=True, nogil=True)(model.thrusts_from_gradient)
_applied = njit(cache=True, nogil=True)(model.applied_thrust)
_allocated = njit(cache=True, nogil=True)(model.allocated_thrusts)
_plant = njit(cache=True, nogil=True)(model.plant_rates)

METHODS = model.METHODS
#: The columns of data/kelly_experiments.csv that a batch can vary per trajectory.
VARY = ("start_x", "start_y", "theta0_deg", "u0", "v0", "omega0", "alpha",
        "target_x", "target_y", "Ca_T", "la_T", "Cr_T", "lr_T")
# Summary columns written by the batch loop (steps are row indices of the run, -1 = never).
_SUMMARY = ("arrival_step", "collision_step", "last_step", "min_target_distance",
            "min_obstacle_distance", "peak_thrust", "x", "y", "u", "v", "theta", "omega")
# Columns of a trajectory's source table; source 0 is the target. A term whose magnitude is 0 has
# coefficient 0 and length 1 (`potentials.slope_columns`), so it adds an exact 0.
#   (q_x, q_y, C_a/l_a, l_a, -C_r/l_r, l_r)            as varp.potentials.planar_terms


@njit(cache=True, nogil=True)
def _kelly_field(src, x, y):
    """grad V at (x, y) (eq 7), with the distances to the target (source 0) and the nearest obstacle.

    `src` is one trajectory's source table, shape (S, 6)."""
    gx = 0.0
    gy = 0.0
    d_target = math.inf
    d_obstacle = math.inf
    for j in range(src.shape[0]):
        dx = x - src[j, 0]
        dy = y - src[j, 1]
        d = math.sqrt(dx * dx + dy * dy)
        if j == 0:
            d_target = d
        elif d < d_obstacle:
            d_obstacle = d
        if d == 0.0:      # at a source: no direction, no force (as potentials.planar_gradient)
            continue
        f = _slope(d, src[j, 2], src[j, 3], src[j, 4], src[j, 5]) / d    # dV/dd / d, varp.potentials.slope
        gx += f * dx
        gy += f * dy
    return gx, gy, d_target, d_obstacle


@njit(cache=True, nogil=True)
def _fans(FR, FL, lo, hi, tf):
    """The thrusts the fans apply (`model.fan_outputs`): each clipped to [lo, hi], or allocated turn
    first if `tf` (the model's `applied_thrust` and `allocated_thrusts`, compiled)."""
    if tf:
        return _allocated(FR, FL, lo, hi)
    return _applied(FR, lo, hi), _applied(FL, lo, hi)


@njit(cache=True, nogil=True)
def _kelly_rates(gx, gy, alpha, m, mu, J, psi, r_f, lo, hi, tf, u, v, th, om):
    """d/dt (x, y, u, v, theta, Omega) of eq 5 under the law of eqs 20-23, the commanded F_R, F_L and
    the applied ones (`model.fan_outputs`: clipped to [lo, hi], or allocated turn first if `tf`)."""
    c, s = cos_sin(th)
    FR, FL = _thrusts(gx, gy, c, s, alpha)                   # eqs 20-23, varp.kelly.model's code
    aR, aL = _fans(FR, FL, lo, hi, tf)
    r = _plant(u, v, om, aR, aL, c, s, m, mu, J, psi, r_f)   # eq 5, varp.kelly.model's code
    return r[0], r[1], r[2], r[3], r[4], r[5], FR, FL, aR, aL


@njit(cache=True, nogil=True)
def kelly_stage(src, alpha, m, mu, J, psi, r_f, lo, hi, tf, x, y, u, v, th, om):
    """The rates of eq 5 at a state (an RK4 stage), the fans limited to [lo, hi]."""
    g = _kelly_field(src, x, y)
    return _kelly_rates(g[0], g[1], alpha, m, mu, J, psi, r_f, lo, hi, tf, u, v, th, om)


@njit(cache=True, nogil=True)
def _kelly_step(src, alpha, m, mu, J, psi, r_f, lo, hi, tf, h, rk4, x, y, u, v, th, om, r):
    """One step from the state, `r` its rates: forward Euler (eqs 29-32) or classical RK4."""
    if not rk4:
        return (x + h * r[0], y + h * r[1], u + h * r[2], v + h * r[3], th + h * r[4], om + h * r[5])
    b = kelly_stage(src, alpha, m, mu, J, psi, r_f, lo, hi, tf, x + 0.5 * h * r[0], y + 0.5 * h * r[1],
                     u + 0.5 * h * r[2], v + 0.5 * h * r[3], th + 0.5 * h * r[4], om + 0.5 * h * r[5])
    c = kelly_stage(src, alpha, m, mu, J, psi, r_f, lo, hi, tf, x + 0.5 * h * b[0], y + 0.5 * h * b[1],
                     u + 0.5 * h * b[2], v + 0.5 * h * b[3], th + 0.5 * h * b[4], om + 0.5 * h * b[5])
    d = kelly_stage(src, alpha, m, mu, J, psi, r_f, lo, hi, tf, x + h * c[0], y + h * c[1],
                     u + h * c[2], v + h * c[3], th + h * c[4], om + h * c[5])
    w = h / 6.0
    return (x + w * (r[0] + 2.0 * b[0] + 2.0 * c[0] + d[0]), y + w * (r[1] + 2.0 * b[1] + 2.0 * c[1] + d[1]),
            u + w * (r[2] + 2.0 * b[2] + 2.0 * c[2] + d[2]), v + w * (r[3] + 2.0 * b[3] + 2.0 * c[3] + d[3]),
            th + w * (r[4] + 2.0 * b[4] + 2.0 * c[4] + d[4]), om + w * (r[5] + 2.0 * b[5] + 2.0 * c[5] + d[5]))


@njit(cache=True, nogil=True)
def _kelly_batch(state0, alpha, src, robot, h, steps, rk4, arrival_radius, collision_radius,
                 stop_reached, stop_collided, out):
    """Run every trajectory i of the batch; out[i] gets its summary (columns _KELLY_SUMMARY)."""
    m, mu, J, psi, r_f, lo, hi, tf = (robot[0], robot[1], robot[2], robot[3], robot[4], robot[5], robot[6],
                                      robot[7] != 0.0)
    for i in range(state0.shape[0]):
        x, y, u, v, th, om = state0[i, 0], state0[i, 1], state0[i, 2], state0[i, 3], state0[i, 4], state0[i, 5]
        a = alpha[i]
        src_i = src[i]
        arrival = -1
        collision = -1
        min_t = math.inf
        min_o = math.inf
        peak = 0.0
        last = steps
        for n in range(steps + 1):
            gx, gy, d_t, d_o = _kelly_field(src_i, x, y)
            if d_t < min_t:
                min_t = d_t
            if d_o < min_o:
                min_o = d_o
            if collision < 0 and d_o <= collision_radius:
                collision = n
            if arrival < 0 and d_t <= arrival_radius:
                arrival = n
            r = _kelly_rates(gx, gy, a, m, mu, J, psi, r_f, lo, hi, tf, u, v, th, om)
            peak = max(peak, abs(r[6]), abs(r[7]))
            if (stop_collided and collision >= 0) or (stop_reached and arrival >= 0) or n == steps:
                last = n
                break
            x, y, u, v, th, om = _kelly_step(src_i, a, m, mu, J, psi, r_f, lo, hi, tf, h, rk4, x, y, u, v, th, om, r)
            if not math.isfinite(x + y + u + v + th + om):   # a NaN or an overflow anywhere
                last = n + 1
                arrival = -1
                collision = -1
                min_t = B.NON_FINITE
                break
        out[i, 0] = arrival
        out[i, 1] = collision
        out[i, 2] = last
        out[i, 3] = min_t
        out[i, 4] = min_o
        out[i, 5] = peak
        out[i, 6] = x
        out[i, 7] = y
        out[i, 8] = u
        out[i, 9] = v
        out[i, 10] = th
        out[i, 11] = om


@njit(cache=True, nogil=True)
def _kelly_record(state0, alpha, src, robot, h, steps, rk4, out):
    """One trajectory (batch row 0), every step: out[n] = (t, x, y, u, v, theta, Omega, F_R, F_L) and,
    where `out` has 11 columns, the applied F_R, F_L.

    Returns -1, or the step at which the state stopped being finite.
    """
    m, mu, J, psi, r_f, lo, hi, tf = (robot[0], robot[1], robot[2], robot[3], robot[4], robot[5], robot[6],
                                      robot[7] != 0.0)
    x, y, u, v, th, om = state0[0, 0], state0[0, 1], state0[0, 2], state0[0, 3], state0[0, 4], state0[0, 5]
    a = alpha[0]
    src0 = src[0]
    for n in range(steps + 1):
        r = kelly_stage(src0, a, m, mu, J, psi, r_f, lo, hi, tf, x, y, u, v, th, om)
        out[n, 0] = n * h
        out[n, 1] = x
        out[n, 2] = y
        out[n, 3] = u
        out[n, 4] = v
        out[n, 5] = th
        out[n, 6] = om
        out[n, 7] = r[6]
        out[n, 8] = r[7]
        if out.shape[1] > 9:                       # limited fans: the applied thrusts too
            out[n, 9] = r[8]
            out[n, 10] = r[9]
        if n == steps:
            break
        x, y, u, v, th, om = _kelly_step(src0, a, m, mu, J, psi, r_f, lo, hi, tf, h, rk4, x, y, u, v, th, om, r)
        if not math.isfinite(x + y + u + v + th + om):
            return n + 1
    return -1


@njit(cache=True, nogil=True)
def _kelly_record_camera(state0, alpha, src, robot, h, steps, period, delay, noise, out):
    """One trajectory seen through a camera (`varp.kelly.sensing`): the law at every `period`-th step
    from the state `delay` steps old plus that frame's `noise` row, its thrusts held; out[n] as
    `_kelly_record`'s with the applied thrusts. Returns -1, or the step where the state went non-finite."""
    m, mu, J, psi, r_f, lo, hi, tf = (robot[0], robot[1], robot[2], robot[3], robot[4], robot[5], robot[6],
                                      robot[7] != 0.0)
    x, y, u, v, th, om = state0[0, 0], state0[0, 1], state0[0, 2], state0[0, 3], state0[0, 4], state0[0, 5]
    a = alpha[0]
    src0 = src[0]
    seen = np.empty((delay + 1, 3))         # a ring of the last delay + 1 (x, y, theta); `head` the oldest
    for j in range(delay + 1):
        seen[j, 0], seen[j, 1], seen[j, 2] = x, y, th
    head = 0
    FR = FL = aR = aL = 0.0
    for n in range(steps + 1):
        if n % period == 0:
            k = n // period
            g = _kelly_field(src0, seen[head, 0] + noise[k, 0], seen[head, 1] + noise[k, 1])
            th_seen = seen[head, 2] + noise[k, 2]
            c_seen, s_seen = cos_sin(th_seen)
            FR, FL = _thrusts(g[0], g[1], c_seen, s_seen, a)
            aR, aL = _fans(FR, FL, lo, hi, tf)
        out[n, 0] = n * h
        out[n, 1], out[n, 2], out[n, 3], out[n, 4], out[n, 5], out[n, 6] = x, y, u, v, th, om
        out[n, 7], out[n, 8], out[n, 9], out[n, 10] = FR, FL, aR, aL
        if n == steps:
            break
        c, s = cos_sin(th)
        r = _plant(u, v, om, aR, aL, c, s, m, mu, J, psi, r_f)
        x, y, u, v, th, om = x + h * r[0], y + h * r[1], u + h * r[2], v + h * r[3], th + h * r[4], om + h * r[5]
        if not math.isfinite(x + y + u + v + th + om):
            return n + 1
        seen[head, 0], seen[head, 1], seen[head, 2] = x, y, th
        head = (head + 1) % (delay + 1)
    return -1


@njit(cache=True, nogil=True)
def fleet_record(state0, alpha, src, pair, robot, h, steps, out):
    """N robots, each steered in the sources' field plus the pair potential of every other robot at
    the same step (section 2.2's rule, `varp.kelly.fleet`), all advanced by forward Euler (eqs 29-32):
    out[n, i, 2:] = (x, y, u, v, theta, Omega, F_R, F_L) of robot i at step n.

    `state0` is (N, 6), `src` every robot's sources (N, S, 6), `pair` the pair's (k_a, l_a, k_r, l_r) of
    `potentials.slope_columns`. The arithmetic is `varp.kelly.fleet.simulate`'s, in its order, so the
    numbers are the same bit for bit. Returns -1, or the step at which a state stopped being finite.
    """
    m, mu, J, psi, r_f, lo, hi, tf = (robot[0], robot[1], robot[2], robot[3], robot[4], robot[5], robot[6],
                                      robot[7] != 0.0)
    n = state0.shape[0]
    S = state0.copy()
    R = np.empty((n, 6))
    active = n > 1 and (pair[0] != 0.0 or pair[2] != 0.0)
    for k in range(steps + 1):
        for i in range(n):
            x, y, u, v, th, om = S[i, 0], S[i, 1], S[i, 2], S[i, 3], S[i, 4], S[i, 5]
            g = _kelly_field(src[i], x, y)
            gx, gy = g[0], g[1]
            if active:
                px = 0.0
                py = 0.0
                for j in range(n):
                    if j == i:
                        continue
                    dx = x - S[j, 0]
                    dy = y - S[j, 1]
                    d = math.sqrt(dx * dx + dy * dy)
                    if d == 0.0:
                        continue
                    f = _slope(d, pair[0], pair[1], pair[2], pair[3]) / d
                    px += f * dx
                    py += f * dy
                gx += px
                gy += py
            r = _kelly_rates(gx, gy, alpha, m, mu, J, psi, r_f, lo, hi, tf, u, v, th, om)
            for c in range(6):
                R[i, c] = r[c]
                out[k, i, 2 + c] = S[i, c]
            out[k, i, 8] = r[6]
            out[k, i, 9] = r[7]
            if out.shape[2] > 10:                  # limited fans: the applied thrusts too
                out[k, i, 10] = r[8]
                out[k, i, 11] = r[9]
        if k == steps:
            break
        for i in range(n):
            total = 0.0
            for c in range(6):
                S[i, c] = S[i, c] + h * R[i, c]
                total += S[i, c]
            if not math.isfinite(total):
                return k + 1
    return -1


def robot_array(robot, fan_limits=model.IDEAL_FANS, allocation="clip") -> np.ndarray:
    """A Robot's constants, its fans' limits and their allocation (m, mu, J, psi, r_f, F_min, F_max,
    1 if torque_first else 0) as the compiled loops take them.

    >>> robot_array(model.KELLY, (0.0, 4.5), "torque_first").tolist()
    [5.15, 4.5, 0.5, 0.064, 0.124, 0.0, 4.5, 1.0]
    """
    return np.array([robot.m, robot.mu, robot.J, robot.psi, robot.r_f, *model.check_fan_limits(fan_limits),
                     float(model.check_allocation(allocation))])


def source_row(source) -> tuple:
    """A Source as a row of a compiled loop's source table: (q_x, q_y, k_a, l_a, k_r, l_r)."""
    exponential_only((source,), "kelly.compiled")
    return (source.position[0], source.position[1], *slope_columns(source.Ca, source.la, source.Cr, source.lr))


def _kelly_chunk(state0, alpha, src, robot, h, steps, rk4, arrival_radius, collision_radius,
                 stop_reached, stop_collided):
    out = np.empty((state0.shape[0], len(_SUMMARY)))
    _kelly_batch(state0, alpha, src, robot, h, steps, rk4, arrival_radius, collision_radius,
                 stop_reached, stop_collided, out)
    return out


def _kelly_arrays(setup, vary: dict, n: int):
    """Initial states (n, 6), alpha (n,) and source tables (n, S, 6) of a Kelly batch."""
    B.check_batch_memory(n, len(setup.sources), 6)
    check_sources(setup.sources, dim=2)
    exponential_only(setup.sources, f"kelly.compiled (experiment {setup.experiment})")
    where = f"kelly.compiled.batch (experiment {setup.experiment})"
    alpha = B.column(vary, "alpha", setup.alpha, n)
    if np.any(alpha <= 0.0):
        raise ValueError(f"{where}: alpha must be > 0, got {float(alpha[alpha <= 0.0][0])!r}")
    theta0 = np.radians(vary["theta0_deg"]) if "theta0_deg" in vary else np.full(n, setup.theta0)
    state0 = np.stack([B.column(vary, "start_x", setup.start[0], n), B.column(vary, "start_y", setup.start[1], n),
                       B.column(vary, "u0", setup.u0, n), B.column(vary, "v0", setup.v0, n), theta0,
                       B.column(vary, "omega0", setup.omega0, n)], axis=1)
    src = np.empty((n, len(setup.sources), 6))
    T = setup.target
    src[:, 0, 0] = B.column(vary, "target_x", T.position[0], n)
    src[:, 0, 1] = B.column(vary, "target_y", T.position[1], n)
    src[:, 0, 2], src[:, 0, 3], src[:, 0, 4], src[:, 0, 5] = B.target_terms(vary, T, n, where)
    for j, o in enumerate(setup.obstacles, start=1):
        src[:, j] = source_row(o)
    return np.ascontiguousarray(state0), np.ascontiguousarray(alpha), src, robot_array(setup.robot, setup.fan_limits, setup.allocation)


def batch(setup, vary: dict | None = None, *, arrival_radius: float, collision_radius: float,
          stop_on=B.STOPPABLE, client=None, workers: int = 2, chunk_size: int | None = None,
          progress: bool | None = None):
    """Run many Kelly-robot trajectories (eqs 5, 20-23; `setup.method`: forward Euler, eqs 29-32,
    or RK4) and return one summary row per trajectory.

    Parameters
    ----------
    setup : varp.kelly.setups.KellySetup
        The experiment every trajectory starts from (`kelly_setup("fig08")`): sources, robot,
        t_final, h, method, and the values of the columns that `vary` does not change.
    vary : dict
        {column: values}: columns of `data/kelly_experiments.csv` to change per trajectory, each an
        array with one value per trajectory (scalars broadcast). Known: start_x, start_y,
        theta0_deg, u0, v0, omega0, alpha, target_x, target_y, Ca_T, la_T, Cr_T, lr_T.
    arrival_radius : float
        "reached": within this distance of the target (m).
    collision_radius : float
        "collided": within this distance of an obstacle's centre (m).
    stop_on : sequence of {"reached", "collided"}
        The outcomes that end a trajectory early (both by default); others run to t_final.
    client : dask.distributed.Client, optional
        Run the chunks on this Dask cluster instead of local threads.
    workers : int
        Local worker threads (2 by default; the compiled loop releases the GIL); 1 runs in this thread.
    chunk_size : int, optional
        Trajectories per chunk (default: about 8 chunks per worker, at most 2000); the result does
        not depend on it.
    progress : bool, optional
        Show a progress bar (None: on a terminal or in Jupyter, unless VARP_BATCH is set).

    Returns
    -------
    pandas.DataFrame
        One row per trajectory, in input order: the varied columns, then ``outcome`` (reached,
        collided or timed_out: the first event, collisions winning ties), ``arrival_time``,
        ``collision_time`` (s, NaN if never), ``t_end`` (s, when the trajectory stopped),
        ``min_target_distance``, ``min_obstacle_distance`` (m, up to t_end), ``peak_thrust``
        (largest |F_R|, |F_L| commanded, N) and the final state ``x y u v theta omega`` (theta
        wrapped to [0, 2 pi)).
    """
    if not isinstance(setup, KellySetup):
        raise ValueError(f"setup must be a varp.kelly.setups.KellySetup (kelly_setup('fig08')), got {setup!r}")
    if setup.method not in METHODS:
        raise ValueError(f"setup.method must be one of {METHODS}, got {setup.method!r}")
    stop_on, workers, chunk_size, arrival_radius, collision_radius = B.check_run_options(
        stop_on, workers, chunk_size, client, progress, arrival_radius, collision_radius)
    vary, n = B.check_vary(vary, VARY, "Kelly")
    h = model.check_step(setup.h, setup.robot, setup.method)
    steps = model.n_steps(positive("t_final", setup.t_final), h)
    state0, alpha, src, robot = _kelly_arrays(setup, vary, n)
    rk4 = setup.method == "rk4"
    shared = (robot, h, steps, rk4, arrival_radius, collision_radius,
              "reached" in stop_on, "collided" in stop_on)
    warm = (state0[:1], alpha[:1], src[:1], robot, h, 1, rk4, arrival_radius, collision_radius,
            True, True)
    summary = B.run_chunks(_kelly_chunk, (state0, alpha, src), shared, warm, client=client,
                           workers=workers, chunk_size=chunk_size, progress=progress,
                           label=f"batch {setup.experiment}")
    B.raise_non_finite("kelly.compiled.batch", summary, vary, 3, 2)
    out = B.frame(vary, n)
    arrival, collision, last = summary[:, 0], summary[:, 1], summary[:, 2]
    out["outcome"] = B.first_event(arrival, collision)
    out["arrival_time"] = np.where(arrival >= 0, arrival * h, np.nan)
    out["collision_time"] = np.where(collision >= 0, collision * h, np.nan)
    out["t_end"] = last * h
    for k, name in enumerate(_SUMMARY[3:], start=3):
        out[name] = summary[:, k]
    out["theta"] = model.wrap_angle(out["theta"].to_numpy())
    return out


def trajectory(setup):
    """One Kelly run of `setup` by the compiled loop of `batch`: the table of `varp.kelly.model.simulate`.

    Same columns (t x y u v theta omega FR FL, theta wrapped) and the same numbers, bit for bit
    (tests/test_compiled.py), twenty to fifty times faster: what the step-size study of notebook 05
    uses for runs of 600,000 steps.
    """
    if not isinstance(setup, KellySetup):
        raise ValueError(f"setup must be a varp.kelly.setups.KellySetup, got {setup!r}")
    if setup.method not in METHODS:
        raise ValueError(f"setup.method must be one of {METHODS}, got {setup.method!r}")
    model.check_start(setup.sources, setup.start)
    steps = model.check_run(setup.t_final, setup.h, setup.robot, setup.method)
    state0, alpha, src, robot = _kelly_arrays(setup, {}, 1)
    if setup.camera is not None:                   # the law sees the robot through a camera
        sensing.check_method(setup.method)
        period, delay, noise = setup.camera.plan(steps, setup.h)
        out = np.empty((steps + 1, len(model.COLUMNS) + 2))
        failed = _kelly_record_camera(state0, alpha, src, robot, float(setup.h), steps, period, delay, noise, out)
        if failed >= 0:
            raise non_finite_state("kelly.compiled.trajectory", int(failed), {"step": int(failed)})
        out[:, 5] = model.wrap_angle(out[:, 5])
        return pd.DataFrame(out, columns=model.COLUMNS + model.APPLIED)
    columns = model.run_columns(setup.fan_limits, setup.allocation)
    out = np.empty((steps + 1, len(columns)))
    failed = _kelly_record(state0, alpha, src, robot, float(setup.h), steps, setup.method == "rk4", out)
    if failed >= 0:
        raise non_finite_state("kelly.compiled.trajectory", int(failed), {"step": int(failed)})
    out[:, 5] = model.wrap_angle(out[:, 5])
    return pd.DataFrame(out, columns=columns)
