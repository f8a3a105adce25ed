"""The Kelly robot seen through the lab's overhead cameras (section 3.1; issue 26, sensing).

The law of eqs 20-23 assumes it knows the robot's position and heading at every instant. On the MVWT a
lab positioning system of overhead cameras measures them. Here the law sees the state only at the
camera's frames, `rate_hz` a second, each frame taken `latency` seconds before the law gets it, with
Gaussian noise on x, y (`sigma_xy`, m) and on the heading (`sigma_theta`, rad). The thrusts it computes
from a frame are held until the next one (zero-order hold); the plant (eq 5) moves with the true heading:

    at a frame t_k = k P h:  z~ = z(t_k - L h) + noise,   (F_R, F_L) = law(z~)  (eqs 20-23), held
    every step:               forward Euler of eq 5 (eqs 29-32) under the fans' thrusts (`fan_outputs`)

with P = 1/(rate_hz h) steps between frames and L = latency/h steps of delay (before t = L h the first
state is seen). `Camera.plan` draws every frame's noise from its seed, so a run is the same every
time, and `varp.kelly.compiled.trajectory` runs the same loop compiled, on the same noise, bit for bit.

>>> camera = Camera(rate_hz=50.0, latency=0.04, sigma_xy=0.005, sigma_theta=0.01, seed=1)
>>> period, delay, noise = camera.plan(steps=100, h=0.01)
>>> period, delay, noise.shape
(2, 4, (51, 3))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..elementary import cos_sin
from ..checks import finite_real, nonnegative, non_finite_state, positive, whole_number
from ..potentials import check_sources, planar_gradient, planar_terms
from . import model


@dataclass(frozen=True)
class Camera:
    """The lab positioning system the law sees the robot through: frames at `rate_hz`, each
    `latency` s old, with Gaussian noise of standard deviations `sigma_xy` (m, on x and y) and
    `sigma_theta` (rad, on the heading), drawn from `seed`.

    >>> Camera(rate_hz=60.0)
    Camera(rate_hz=60.0, latency=0.0, sigma_xy=0.0, sigma_theta=0.0, seed=0)
    >>> Camera(rate_hz=float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: Camera.rate_hz must be finite, got nan
    """

    rate_hz: float
    latency: float = 0.0
    sigma_xy: float = 0.0
    sigma_theta: float = 0.0
    seed: int = 0

    def __post_init__(self):
        object.__setattr__(self, "rate_hz", positive("Camera.rate_hz", self.rate_hz))
        for name in ("latency", "sigma_xy", "sigma_theta"):
            object.__setattr__(self, name, nonnegative(f"Camera.{name}", getattr(self, name)))
        object.__setattr__(self, "seed", whole_number("Camera.seed", self.seed))

    def plan(self, steps: int, h: float):
        """(P, L, noise): the steps between frames, the steps of latency, and every frame's noise
        (frames, 3) on (x, y, theta), for a run of `steps` steps of size h. The frame period and the
        latency must be whole numbers of steps (a camera cannot be faster than the step rate 1/h).

        >>> Camera(rate_hz=150.0).plan(10, 0.01)
        Traceback (most recent call last):
        ...
        ValueError: Camera.rate_hz = 150.0 is faster than the step rate 1/h = 100 Hz: a frame must last a whole number of steps
        """
        h = positive("h", h)
        period = 1.0 / (self.rate_hz * h)
        P = round(period)
        if P < 1 or abs(period - P) > 1e-9 * period:
            reach = "is faster than the step rate" if period < 1 else "does not divide the step rate"
            raise ValueError(f"Camera.rate_hz = {self.rate_hz!r} {reach} 1/h = {1.0 / h:g} Hz: a frame must last "
                             "a whole number of steps")
        delay = self.latency / h
        L = round(delay)
        if abs(delay - L) > 1e-9 * max(1.0, delay):
            raise ValueError(f"Camera.latency = {self.latency!r} s is not a whole number of steps h = {h!r} s")
        frames = steps // P + 1
        rng = np.random.default_rng(self.seed)
        noise = rng.normal(size=(frames, 3)) * np.array([self.sigma_xy, self.sigma_xy, self.sigma_theta])
        return P, L, noise


def check_method(method) -> None:
    """Refuse a scheme other than forward Euler for a run seen through a camera (its loop holds the
    thrusts between frames, which a Runge-Kutta stage would not).

    >>> check_method("rk4")
    Traceback (most recent call last):
    ...
    ValueError: a run seen through a camera is stepped by forward Euler only, got method 'rk4'
    """
    if method != "euler":
        raise ValueError(f"a run seen through a camera is stepped by forward Euler only, got method {method!r}")


def simulate(sources, start, theta0: float, alpha: float, t_final: float, h: float = 0.01, *, camera: Camera,
             u0: float = 0.0, v0: float = 0.0, omega0: float = 0.0, robot=model.KELLY,
             fan_limits=model.IDEAL_FANS, allocation: str = "clip") -> pd.DataFrame:
    """The Kelly robot under the VARP law seen through `camera` (the module's loop), by forward Euler.

    The arguments are `varp.kelly.model.simulate`'s (forward Euler only), and the table too, with the
    applied thrusts: t x y u v theta omega FR FL FR_applied FL_applied (FR, FL: the commanded thrusts
    held since the last frame).

    >>> from varp.potentials import Source
    >>> run = simulate([Source((10.0, 0.0), Ca=4.0, la=5.0)], (0.0, 0.0), 0.0, 0.2, 1.0, camera=Camera(rate_hz=20.0))
    >>> run.shape, bool((run["FR"].iloc[1:5] == run["FR"].iloc[0]).all())    # held for 5 steps
    ((101, 11), True)
    """
    if not isinstance(camera, Camera):
        raise ValueError(f"camera must be a varp.kelly.sensing.Camera, got {camera!r}")
    sources = check_sources(sources, dim=2)
    fan_limits = model.check_fan_limits(fan_limits)
    torque_first = model.check_allocation(allocation)
    alpha = positive("alpha", alpha)
    steps = model.check_run(positive("t_final", t_final), h, robot)
    P, L, noise = camera.plan(steps, h)
    state = (*model.check_start(sources, start), finite_real("u0", u0), finite_real("v0", v0),
             finite_real("theta0", theta0), finite_real("omega0", omega0))
    terms = planar_terms(sources)
    lo, hi = fan_limits
    seen = [state] * (L + 1)                    # the last L + 1 states: the frame sees seen[0]
    out = np.empty((steps + 1, len(model.COLUMNS) + 2))
    for n in range(steps + 1):
        if n % P == 0:                          # a frame: the law sees the state of L steps ago
            x_, y_, _, _, th_, _ = seen[0]
            e = noise[n // P]
            gx, gy = planar_gradient(terms, x_ + e[0], y_ + e[1])
            FR, FL = model.thrusts_from_gradient(gx, gy, *cos_sin(th_ + e[2]), alpha)
            aR, aL = model.fan_outputs(FR, FL, lo, hi, torque_first)
        x, y, u, v, th, om = state
        out[n, 1:] = (x, y, u, v, th, om, FR, FL, aR, aL)
        if n == steps:
            break
        rate = model.plant_rates(u, v, om, aR, aL, *cos_sin(th), robot.m, robot.mu, robot.J,
                                 robot.psi, robot.r_f)                                    # eq 5
        state = tuple(s + h * r for s, r in zip(state, rate))                            # eqs 29-32
        if not math.isfinite(sum(state)):
            raise non_finite_state("kelly.sensing.simulate", n + 1, dict(zip(model.COLUMNS[1:7], state)))
        seen = seen[1:] + [state]
    out[:, 0] = np.arange(steps + 1) * h
    out[:, 5] = model.wrap_angle(out[:, 5])
    return pd.DataFrame(out, columns=model.COLUMNS + model.APPLIED)
