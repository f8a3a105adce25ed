"""The Kelly robot of Caltech's MVWT under VARP control (paper, section 3).

The plant (eq 5) is a hovercraft-like body of mass m pushed by two ducted fans a distance 2 r_f apart:

    m du/dt     = -mu u + (F_R + F_L) cos(theta)
    m dv/dt     = -mu v + (F_R + F_L) sin(theta)                                          (eq 5)
    J dOmega/dt = -psi Omega + (F_R - F_L) r_f

The VARP law (eqs 20-23) matches eq 5 with the VARP dynamics of eq 3 taking beta = mu and psi = 0:

    F_1 = -1/2 dV/dx,   F_2 = -1/2 dV/dy                                                 (eqs 20-21)
    F_R = alpha/2 + (cos th - sin th) F_1 + (sin th + cos th) F_2                         (eq 22)
    F_L = alpha/2 + (cos th + sin th) F_1 + (sin th - cos th) F_2                         (eq 23)

so that F_R + F_L = alpha + (-grad V).xi and F_R - F_L = (-grad V).zeta, with xi = (cos th, sin th)
the heading and zeta = (-sin th, cos th) its left normal. The law assumes psi = 0; the simulated
plant keeps the real psi = 0.064 kg m^2/s, as the paper's simulations must (without it the robot
cannot settle into its orbit round the target).

`simulate` integrates eq 5 by forward Euler (eqs 29-32), as the paper does, with h = 0.01 s.
`varp.kelly.compiled` runs the same equations in compiled loops, for batches and long runs.

>>> target = Source((12.0, 12.0), Ca=4.0, la=5.0)
>>> run = simulate([target], start=(0.0, 0.0), theta0=0.0, alpha=0.2, t_final=1.0)
>>> list(run.columns)
['t', 'x', 'y', 'u', 'v', 'theta', 'omega', 'FR', 'FL']
>>> len(run)          # 100 steps of h = 0.01 s, initial state included
101
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from ..elementary import cos_sin
from ..checks import (
    check_memory,
    check_stable_step,
    finite_real,
    finite_vector,
    non_finite_state,
    nonnegative,
    positive,
    step_count,
)
from ..potentials import Source, check_sources, planar_gradient, planar_terms  # noqa: F401 (Source: the doctests)

TWO_PI = 2.0 * math.pi
COLUMNS = ["t", "x", "y", "u", "v", "theta", "omega", "FR", "FL"]
#: The thrusts the fans apply, added to a run's table when the fans are limited (FR, FL: commanded).
APPLIED = ["FR_applied", "FL_applied"]
#: Fans that give any thrust asked for, the law's assumption and every paper figure's: no limit.
IDEAL_FANS = (-math.inf, math.inf)
#: How commanded thrusts become feasible ones: each fan clipped alone, or the turn kept first
#: (`allocated_thrusts`).
ALLOCATIONS = ("clip", "torque_first")


@dataclass(frozen=True)
class Robot:
    """Physical constants of the Kelly robot (section 3.1).

    m    : mass, 5.15 kg
    mu   : linear friction coefficient, 4.5 kg/s (the VARP friction beta is matched to it)
    J    : moment of inertia, 0.5 kg m^2
    psi  : angular friction coefficient, 0.064 kg m^2/s (kept in the plant, neglected by the law)
    r_f  : half the distance between the fans, 0.124 m
    F_max: the most one fan can push, 4.5 N (the law does not clip to it: notebook 03 shows the
           thrusts it commands, negative ones and beyond F_max included)

    >>> Robot()
    Robot(m=5.15, mu=4.5, J=0.5, psi=0.064, r_f=0.124, F_max=4.5)
    >>> Robot(m=0.0)
    Traceback (most recent call last):
    ...
    ValueError: Robot.m must be > 0, got 0.0
    """

    m: float = 5.15
    mu: float = 4.5
    J: float = 0.5
    psi: float = 0.064
    r_f: float = 0.124
    F_max: float = 4.5

    def __post_init__(self):
        for name in ("m", "J", "r_f", "F_max"):
            positive(f"Robot.{name}", getattr(self, name))
        for name in ("mu", "psi"):
            nonnegative(f"Robot.{name}", getattr(self, name))

    def with_(self, **changes) -> "Robot":
        """A copy with some constants changed, e.g. ``KELLY.with_(psi=0.0)``.

        >>> KELLY.with_(psi=0.0)
        Robot(m=5.15, mu=4.5, J=0.5, psi=0.0, r_f=0.124, F_max=4.5)
        >>> KELLY.with_(mu=-1.0)
        Traceback (most recent call last):
        ...
        ValueError: Robot.mu must be >= 0, got -1.0
        """
        return replace(self, **changes)


KELLY = Robot()


def wrap_angle(theta):
    """theta wrapped to [0, 2 pi), as the paper's orientation plots show it.

    >>> np.round(wrap_angle([-np.pi / 2, 3 * np.pi]), 6).tolist()
    [4.712389, 3.141593]
    >>> float(wrap_angle(-1e-20))          # mod gives 2 pi here; wrapped to 0
    0.0
    """
    w = np.mod(theta, TWO_PI)
    return np.where(w >= TWO_PI, 0.0, w)  # mod of a tiny negative number rounds up to 2 pi


def thrusts_from_gradient(gx, gy, cos_theta, sin_theta, alpha):
    """Fan thrusts F_R, F_L (eqs 20-23) from grad V = (gx, gy) at the robot and its heading
    (cos theta, sin theta).

    Plain arithmetic, so the same function serves the step loop (floats), numpy arrays of many
    robots, and the compiled batch loops of `varp.kelly.compiled`, which compile it with numba.

    >>> FR, FL = thrusts_from_gradient(-0.4, 0.0, 1.0, 0.0, alpha=0.2)   # pulled straight ahead
    >>> round(FR, 12), round(FL, 12)                                  # alpha/2 + 0.1 each: in sync
    (0.3, 0.3)
    """
    F1 = -0.5 * gx  # eq 20
    F2 = -0.5 * gy  # eq 21
    FR = 0.5 * alpha + (cos_theta - sin_theta) * F1 + (sin_theta + cos_theta) * F2  # eq 22
    FL = 0.5 * alpha + (cos_theta + sin_theta) * F1 + (sin_theta - cos_theta) * F2  # eq 23
    return FR, FL


def applied_thrust(F, F_min, F_max):
    """The thrust a fan applies when commanded F: F clipped to [F_min, F_max]. The Kelly robot's
    ducted fans only push and stop at 4.5 N (section 3.1): (F_min, F_max) = (0, 4.5); `IDEAL_FANS`
    (-inf, inf) gives F itself, bit for bit.

    Plain arithmetic, like `thrusts_from_gradient`: the compiled loops compile this function.

    >>> applied_thrust(-0.3, 0.0, 4.5), applied_thrust(5.2, 0.0, 4.5), applied_thrust(1.25, *IDEAL_FANS)
    (0.0, 4.5, 1.25)
    """
    if F < F_min:
        return F_min
    if F > F_max:
        return F_max
    return F


def allocated_thrusts(FR, FL, F_min, F_max):
    """The feasible pair nearest to the commanded (F_R, F_L) that keeps the turn first.

    The law asks for a push along the heading, F_R + F_L = alpha + (-grad V).xi, and a turn,
    F_R - F_L = (-grad V).zeta (eqs 22-23). With fans in [F_min, F_max] not every request can be met.
    Clipping each fan alone changes both, and can reverse the turn's share when one fan saturates.
    Here the difference D = F_R - F_L is kept (clipped to the largest turn the fans can make,
    |D| <= F_max - F_min) and the sum T is then the nearest one that D leaves feasible,
    2 F_min + |D| <= T <= 2 F_max - |D|: the nearest feasible pair in a norm that weighs the turn
    infinitely more than the push. Why the turn first: the heading is what points the push at the
    potential's descent, and a robot that cannot turn cannot steer round an obstacle; a smaller push
    only makes it slower.

    Plain arithmetic, compiled by the twin. With ideal fans it gives the commanded pair to rounding
    only, so simulate uses it only when asked (allocation="torque_first").

    >>> allocated_thrusts(0.5, -0.3, 0.0, 4.5)        # a turn of 0.8 N kept, the push raised to feasible
    (0.8, 0.0)
    >>> allocated_thrusts(0.5, -0.3, 0.0, 4.5) != (0.5, 0.0)   # clipping alone would turn by 0.5 N only
    True
    """
    T = FR + FL
    D = FR - FL
    span = F_max - F_min
    if D > span:
        D = span
    elif D < -span:
        D = -span
    a = D if D >= 0.0 else -D
    T_low = 2.0 * F_min + a
    T_high = 2.0 * F_max - a
    if T < T_low:
        T = T_low
    elif T > T_high:
        T = T_high
    return 0.5 * (T + D), 0.5 * (T - D)


def check_fan_limits(fan_limits) -> tuple[float, float]:
    """(F_min, F_max) as floats: two numbers, not nan, F_min <= F_max, and a thrust between them
    (F_min < inf, F_max > -inf); `IDEAL_FANS` is no limit.

    >>> check_fan_limits((0, 4.5)), check_fan_limits(IDEAL_FANS)
    ((0.0, 4.5), (-inf, inf))
    >>> check_fan_limits((4.5, 0.0))
    Traceback (most recent call last):
    ...
    ValueError: fan_limits must be (F_min, F_max) with F_min <= F_max, got (4.5, 0.0)
    """
    try:
        lo, hi = (float(f) for f in fan_limits)
    except (TypeError, ValueError):
        raise ValueError(f"fan_limits must be two numbers (F_min, F_max) in N, got {fan_limits!r}") from None
    if math.isnan(lo) or math.isnan(hi):
        raise ValueError(f"fan_limits must be numbers, not nan, got {tuple(fan_limits)!r}")
    if lo > hi:
        raise ValueError(f"fan_limits must be (F_min, F_max) with F_min <= F_max, got {tuple(fan_limits)!r}")
    if lo == math.inf or hi == -math.inf:
        raise ValueError(f"fan_limits must leave the fans some thrust, got {tuple(fan_limits)!r}")
    return lo, hi


def run_columns(fan_limits, allocation) -> list:
    """A run's table columns: COLUMNS, and APPLIED where the fans change the run (limits other than
    IDEAL_FANS, or the turn-first allocation).

    >>> run_columns(IDEAL_FANS, "clip") == COLUMNS, run_columns((0.0, 4.5), "clip")[-2:]
    (True, ['FR_applied', 'FL_applied'])
    """
    limited = check_fan_limits(fan_limits) != IDEAL_FANS or check_allocation(allocation)
    return COLUMNS + APPLIED if limited else list(COLUMNS)


def check_allocation(allocation) -> bool:
    """Whether `allocation` (one of ALLOCATIONS) keeps the turn first; else a ValueError.

    >>> check_allocation("clip"), check_allocation("torque_first")
    (False, True)
    """
    if not isinstance(allocation, str) or allocation not in ALLOCATIONS:
        raise ValueError(f"allocation must be one of {ALLOCATIONS}, got {allocation!r}")
    return allocation == "torque_first"


def plant_rates(u, v, omega, FR, FL, cos_theta, sin_theta, m, mu, J, psi, r_f):
    """d/dt (x, y, u, v, theta, Omega) of the Kelly robot pushed by its fans (eq 5).

    Plain arithmetic, like `thrusts_from_gradient`: the step loops, numpy and the compiled batch
    loops all use this one function.

    >>> plant_rates(0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, m=1.0, mu=0.0, J=1.0, psi=0.0, r_f=0.5)
    (0.0, 0.0, 1.0, 0.0, 0.0, 0.5)
    """
    push = FR + FL
    return (u, v, (-mu * u + push * cos_theta) / m, (-mu * v + push * sin_theta) / m, omega,
            (-psi * omega + (FR - FL) * r_f) / J)


def fan_thrusts(sources, x: float, y: float, theta: float, alpha: float) -> tuple[float, float]:
    """Fan thrusts F_R, F_L (eqs 20-23) commanded at position (x, y) and heading theta.

    Parameters
    ----------
    sources : sequence of Source
        Targets and obstacles in the plane.
    x, y : float
        The robot's position z = (z_x, z_y), in m.
    theta : float
        Its heading, in rad.
    alpha : float
        Self-propelling magnitude alpha > 0 (eq 3), in N.

    >>> FR, FL = fan_thrusts([Source((10.0, 0.0), Ca=4.0, la=5.0)], 0.0, 0.0, 0.0, alpha=0.2)
    >>> round(FR, 6) == round(FL, 6)     # target straight ahead: fans in sync
    True
    """
    sources = check_sources(sources, dim=2)
    x = finite_real("x", x)
    y = finite_real("y", y)
    theta = finite_real("theta", theta)
    alpha = positive("alpha", alpha)
    gx, gy = planar_gradient(planar_terms(sources), x, y)
    return thrusts_from_gradient(gx, gy, *cos_sin(theta), alpha)


def fan_outputs(FR, FL, F_min, F_max, torque_first):
    """What the fans apply when commanded (F_R, F_L): each clipped to [F_min, F_max]
    (`applied_thrust`), or, with `torque_first`, the allocation that keeps the turn (`allocated_thrusts`).

    >>> fan_outputs(0.5, -0.3, 0.0, 4.5, False), fan_outputs(0.5, -0.3, 0.0, 4.5, True)
    ((0.5, 0.0), (0.8, 0.0))
    """
    if torque_first:
        return allocated_thrusts(FR, FL, F_min, F_max)
    return applied_thrust(FR, F_min, F_max), applied_thrust(FL, F_min, F_max)


def derivatives(terms, alpha: float, robot: Robot, state, fan_limits=IDEAL_FANS, torque_first=False):
    """Right-hand side of eq 5 under the VARP law: d/dt (x, y, u, v, theta, Omega), the commanded
    F_R, F_L, and the thrusts the fans apply, which the plant sees (`fan_outputs`: clipped to
    `fan_limits`, or allocated turn first).

    >>> terms = planar_terms([Source((10.0, 0.0), Ca=4.0, la=5.0)])
    >>> rate, FR, FL, _, _ = derivatives(terms, 0.2, KELLY, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    >>> [round(r, 6) for r in rate], round(FR, 6), round(FL, 6)     # at rest, pushed straight ahead
    ([0.0, 0.0, 0.059858, 0.0, 0.0, 0.0], 0.154134, 0.154134)
    >>> rate, FR, FL, aR, aL = derivatives(terms, 0.2, KELLY, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 0.1))
    >>> round(rate[2], 6), round(FR, 6), aR              # commanded 0.154 N, applied 0.1 N per fan
    (0.038835, 0.154134, 0.1)
    """
    x, y, u, v, th, om = state
    gx, gy = planar_gradient(terms, x, y)
    c, s = cos_sin(th)
    FR, FL = thrusts_from_gradient(gx, gy, c, s, alpha)
    aR, aL = fan_outputs(FR, FL, fan_limits[0], fan_limits[1], torque_first)
    return plant_rates(u, v, om, aR, aL, c, s, robot.m, robot.mu, robot.J, robot.psi, robot.r_f), FR, FL, aR, aL


def check_start(sources, start) -> tuple[float, float]:
    """The start point as floats; raise if it sits exactly on an obstacle (distance 0).

    >>> obstacle = Source((1.0, 1.0), Cr=1.0, lr=0.5)
    >>> check_start([obstacle], (0, 2))
    (0.0, 2.0)
    >>> check_start([obstacle], (1.0, 1.0))
    Traceback (most recent call last):
    ...
    ValueError: start (1.0, 1.0) is inside obstacle sources[0] (distance 0), where its repulsion has no direction
    """
    x0, y0 = finite_vector("start", start, dim=2)
    for i, s in enumerate(sources):
        if s.is_obstacle and s.position == (x0, y0):
            raise ValueError(f"start {tuple(start)!r} is inside obstacle sources[{i}] (distance 0), "
                             "where its repulsion has no direction")
    return float(x0), float(y0)


def n_steps(t_final: float, h: float) -> int:
    """Number of steps of size h covering [0, t_final] (t_final/h rounded to a whole number).

    >>> n_steps(1.0, 0.01), n_steps(0.999999, 0.01)
    (100, 100)
    >>> n_steps(0.004, 0.01)
    Traceback (most recent call last):
    ...
    ValueError: t_final = 0.004 is shorter than one step h = 0.01
    """
    n = step_count(t_final, h, "t_final / h")
    if n < 1:
        raise ValueError(f"t_final = {t_final!r} is shorter than one step h = {h!r}")
    return n


METHODS = ("euler", "rk4")
#: Where each scheme stops being stable on the real axis, as h times the decay rate of the plant's
#: friction (mu/m for the velocities, psi/J for the turn rate): forward Euler needs h mu/m < 2,
#: classical RK4 h mu/m < 2.785. Past it, friction alone makes the velocity grow every step.
STABILITY = {"euler": 2.0, "rk4": 2.785293563405282}


def check_step(h: float, robot: Robot, method: str = "euler") -> float:
    """`h` if the scheme is stable for the plant's friction (eq 5), else a ValueError naming the limit.

    >>> check_step(0.01, KELLY)
    0.01
    """
    h = positive("h", h)
    c = STABILITY[method]
    scheme = ("forward Euler (eqs 29-32)" if method == "euler" else "RK4") + " on the Kelly plant"
    if robot.mu > 0.0:   # the VARP friction beta is matched to mu (eq 3 against eq 5)
        check_stable_step("h", h, c * robot.m / robot.mu, scheme,
                          f"{c:g} m/mu (m = {robot.m:g} kg, mu = beta = {robot.mu:g} kg/s)")
    if robot.psi > 0.0:
        check_stable_step("h", h, c * robot.J / robot.psi, scheme,
                          f"{c:g} J/psi (J = {robot.J:g} kg m^2, psi = {robot.psi:g} kg m^2/s)")
    return h


def check_run(t_final: float, h: float, robot: Robot, method: str = "euler") -> int:
    """The number of steps of a run of t_final at step h, once the step is stable (`check_step`) and
    the run's table fits in memory (`varp.checks.check_memory`).

    >>> check_run(1.0, 0.01, KELLY), check_run(60.0, 0.01, KELLY, "rk4")
    (100, 6000)
    """
    steps = n_steps(positive("t_final", t_final), check_step(h, robot, method))
    check_memory("t_final / h", steps, (steps + 1) * len(COLUMNS) * 8 * 2,
                 f"the run's table of {len(COLUMNS)} columns per step")
    return steps


def _euler_step(terms, alpha, robot, state, h, rate, fan_limits=IDEAL_FANS, torque_first=False):
    """Forward Euler (eqs 29-32): state + h * rate, with `rate` evaluated at `state`."""
    return tuple(s + h * r for s, r in zip(state, rate))


def _rk4_step(terms, alpha, robot, state, h, rate, fan_limits=IDEAL_FANS, torque_first=False):
    """Classical fourth-order Runge-Kutta, the thrust law evaluated at every stage (not in the paper:
    the reference against which notebook 05 measures forward Euler's error)."""
    k1 = rate
    k2 = derivatives(terms, alpha, robot, tuple(s + 0.5 * h * k for s, k in zip(state, k1)), fan_limits, torque_first)[0]
    k3 = derivatives(terms, alpha, robot, tuple(s + 0.5 * h * k for s, k in zip(state, k2)), fan_limits, torque_first)[0]
    k4 = derivatives(terms, alpha, robot, tuple(s + h * k for s, k in zip(state, k3)), fan_limits, torque_first)[0]
    return tuple(s + h / 6.0 * (a + 2.0 * b + 2.0 * c + d)
                 for s, a, b, c, d in zip(state, k1, k2, k3, k4))


def simulate(sources, start, theta0: float, alpha: float, t_final: float, h: float = 0.01, *,
             u0: float = 0.0, v0: float = 0.0, omega0: float = 0.0,
             robot: Robot = KELLY, method: str = "euler", fan_limits=IDEAL_FANS,
             allocation: str = "clip") -> pd.DataFrame:
    """Simulate the VARP-controlled Kelly robot by forward Euler (eqs 29-32).

    x_{n+1} = x_n + h u_n,  u_{n+1} = u_n + h [-(mu/m) u_n + (F_R + F_L) cos(theta_n) / m]    (29-30)
    y_{n+1} = y_n + h v_n,  v_{n+1} = v_n + h [-(mu/m) v_n + (F_R + F_L) sin(theta_n) / m]    (31)
    theta_{n+1} = theta_n + h Omega_n,
    Omega_{n+1} = Omega_n + h [-(psi/J) Omega_n + (F_R - F_L) r_f / J]                         (32)

    with F_R, F_L of eqs 22-23 evaluated at step n.

    Parameters
    ----------
    sources : sequence of Source
        Targets and obstacles (positions in m).
    start : (float, float)
        Initial position z(0), in m.
    theta0 : float
        Initial heading theta(0), in rad.
    alpha : float
        Self-propelling magnitude (N), > 0.
    t_final : float
        Simulated time t_f, in s.
    h : float
        Step size, in s (the paper's is 0.01).
    u0, v0, omega0 : float
        Initial velocities (m/s, m/s, rad/s); the paper does not state them, the robot starts at rest.
    robot : Robot
        Physical constants; `KELLY` is section 3.1's robot.
    method : {"euler", "rk4"}
        "euler" is the paper's forward Euler; "rk4" the classical Runge-Kutta reference.
    fan_limits : (float, float)
        (F_min, F_max) in N: each commanded thrust is clipped to it before the plant (eq 5) sees it
        (`applied_thrust`). The default `IDEAL_FANS` is no limit, the paper's (and the same run bit
        for bit); the Kelly robot's fans only push and stop at 4.5 N: (0, 4.5).
    allocation : {"clip", "torque_first"}
        How a request the fans cannot meet becomes one they can: "clip" each fan alone, or
        "torque_first", the turn kept and the push made feasible (`allocated_thrusts`).

    Returns
    -------
    pandas.DataFrame
        One row per step, initial state included: t x y u v theta omega FR FL, with theta wrapped
        to [0, 2 pi) and FR, FL the thrusts commanded at that row's state; with limited fans also
        FR_applied, FL_applied, the thrusts the plant got.

    >>> target = [Source((10.0, 0.0), Ca=4.0, la=5.0)]          # straight ahead: no turn
    >>> run = simulate(target, (0.0, 0.0), 0.0, alpha=0.2, t_final=1.0)
    >>> run.shape, round(float(run["x"].iloc[-1]), 6), float(run["y"].abs().max())
    ((101, 9), 0.022708, 0.0)
    >>> run = simulate(target, (0.0, 0.0), 0.0, alpha=0.2, t_final=1.0, method="rk4")
    >>> round(float(run["x"].iloc[-1]), 6)
    0.022834
    >>> simulate(target, (0.0, 0.0), 0.0, alpha=0.2, t_final=1.0, method="rk2")
    Traceback (most recent call last):
    ...
    ValueError: method must be one of ('euler', 'rk4'), got 'rk2'
    """
    sources = check_sources(sources, dim=2)
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a varp.kelly.Robot, got {robot!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    step = _euler_step if method == "euler" else _rk4_step
    fan_limits = check_fan_limits(fan_limits)
    torque_first = check_allocation(allocation)
    columns = run_columns(fan_limits, allocation)
    alpha = positive("alpha", alpha)
    t_final = positive("t_final", t_final)
    h = positive("h", h)
    steps = check_run(t_final, h, robot, method)
    theta0 = finite_real("theta0", theta0)
    state = (*check_start(sources, start), finite_real("u0", u0), finite_real("v0", v0),
             theta0, finite_real("omega0", omega0))
    terms = planar_terms(sources)

    out = np.empty((steps + 1, len(columns)))
    for n in range(steps + 1):
        rate, FR, FL, aR, aL = derivatives(terms, alpha, robot, state, fan_limits, torque_first)
        out[n, 1:7] = state
        out[n, 7] = FR
        out[n, 8] = FL
        if len(columns) > len(COLUMNS):
            out[n, 9:11] = (aR, aL)
        if n == steps:
            break
        state = step(terms, alpha, robot, state, h, rate, fan_limits, torque_first)
        if not math.isfinite(sum(state)):
            raise non_finite_state("kelly.simulate", n + 1, dict(zip(COLUMNS[1:7], state)))
    out[:, 0] = np.arange(steps + 1) * h
    out[:, 5] = wrap_angle(out[:, 5])
    return pd.DataFrame(out, columns=columns)
