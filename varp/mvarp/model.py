"""M-VARP: VARP control of a second-order system on a Riemannian manifold (paper, sections 4.2-4.3).

The controlled system (eqs 36-37, 43) is

    dx/dt = v,    nabla_v v = -mu v + u,
    u = alpha v_hat - grad_x V,    V(x) = sum_j V_j(d(x, q_j)),                          (eqs 37, 40)

with V_j the exponential profile of `varp.potentials.profile` and v_hat = v/|v| (0 for v = 0).
Since grad_x d(x, q) = -log_x(q)/d(x, q), the control field is

    u = alpha v_hat + sum_j dV_j/dd(d_j) log_x(q_j) / d_j,   d_j = d(x, q_j)             (eq 42)

(eq 45 drops the 1/d_j; eqs 42 and 52 keep it: log_x(q_j)/d_j is the unit vector towards q_j).
`simulate` integrates it by the forward-Euler scheme on the manifold of eq 52:

    x^{k+1} = exp_{x^k}(h v^k),
    v^{k+1} = P^{x^k -> x^{k+1}}((1 - h mu) v^k + h u^k).                                 (eq 52)

Everything here is written against the verbs of `varp.manifolds.Manifold`; the same code runs on
`Sphere(2)` (the paper's figures 15-20) and in the plane `Euclidean(2)`. `varp.mvarp.compiled` runs
the same scheme on S^2 in compiled loops, for batches and long runs.

>>> from varp.manifolds import Sphere, latlon_to_point, aimed_velocity
>>> S2 = Sphere(2)
>>> x0, q = latlon_to_point(0, 0), latlon_to_point(0, 45)
>>> run = simulate(S2, [Source(q, Ca=3, la=0.2, Cr=0.5, lr=0.2)], x0,
...                aimed_velocity(S2, x0, q, 0.5, 10), alpha=1.0, mu=4.0, steps=100)
>>> list(run.columns)
['step', 't', 'x1', 'x2', 'x3', 'v1', 'v2', 'v3']
>>> len(run)            # 100 steps, initial state included
101
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..checks import (
    NonFiniteValue,
    check_memory,
    check_stable_step,
    finite_vector,
    non_finite_state,
    positive,
    positive_int,
)
from ..manifolds import Manifold, Sphere
from ..potentials import Source, check_sources, profile, shape_slope, slope_columns, slopes

__all__ = ["Source", "ControlField", "control_field", "potential", "simulate", "euler_step", "heun_step", "columns",
           "check_manifold", "check_start", "METHODS"]


def columns(k: int) -> list[str]:
    """The column names of a `simulate` result in ambient dimension k: step t x1..xk v1..vk."""
    return ["step", "t"] + [f"x{i}" for i in range(1, k + 1)] + [f"v{i}" for i in range(1, k + 1)]


def check_manifold(manifold) -> Manifold:
    """`manifold` itself if it is a `varp.manifolds.Manifold`, else a ValueError.

    >>> check_manifold("S2")
    Traceback (most recent call last):
    ...
    ValueError: manifold must be a varp.manifolds.Manifold (e.g. Sphere(2)), got 'S2'
    """
    if not isinstance(manifold, Manifold):
        raise ValueError(f"manifold must be a varp.manifolds.Manifold (e.g. Sphere(2)), got {manifold!r}")
    return manifold


def _check_source_points(manifold: Manifold, sources) -> tuple:
    sources = check_sources(sources, dim=manifold.ambient_dim)
    for i, s in enumerate(sources):
        manifold.check_point(f"sources[{i}].position", s.position)
    return sources


class ControlField:
    """u(x, v) of eq 42 for fixed sources on a manifold, precomputed for the step loop; x and v one
    state (k,) or a batch (N, k) (a fleet's agents), evaluated at once.

    The slope dV_j/dd of each source is `varp.potentials.slopes` with the source's coefficients
    (`slope_columns`: k_a = C_a/l_a, l_a, k_r = -C_r/l_r, l_r), one array each over the sources.

    >>> from varp.manifolds import Euclidean
    >>> field = ControlField(Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)], alpha=1.0)
    >>> field(np.array([[0.0, 0.0], [0.0, 1.0]]), np.array([[0.0, 0.0], [2.0, 0.0]])).round(4).tolist()
    [[0.3679, 0.0], [1.1719, -0.1719]]
    """

    def __init__(self, manifold: Manifold, sources, alpha: float, terms=()):
        self.manifold = check_manifold(manifold)
        self.sources = _check_source_points(manifold, sources)
        self.alpha = positive("alpha", alpha)
        self.terms = _check_terms(manifold, terms)
        k = manifold.ambient_dim
        self.Q = np.array([s.position for s in self.sources], dtype=float).reshape(-1, k)
        columns = np.array([slope_columns(s.Ca, s.la, s.Cr, s.lr) for s in self.sources], dtype=float).reshape(-1, 4)
        self.k_a, self.l_a, self.k_r, self.l_r = columns.T
        self.p = np.array([s.p for s in self.sources], dtype=float)
        self.exponential = bool(np.all(self.p == 1.0))   # the paper's profile: eq 42 as written

    def slopes(self, d) -> np.ndarray:
        """dV_j/dd at the distances d_j (shape (..., N) for N sources): positive where source j attracts.

        >>> from varp.manifolds import Euclidean
        >>> ControlField(Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)], 1.0).slopes(np.array([0.0, 1.0])[:, None]).round(4).tolist()
        [[1.0], [0.3679]]
        """
        if self.exponential:
            return slopes(d, self.k_a, self.l_a, self.k_r, self.l_r)
        # another exponent p (varp.potentials.shape_slope)
        return self.k_a * shape_slope(d / self.l_a, self.p) + self.k_r * shape_slope(d / self.l_r, self.p)

    def potential_force(self, x) -> np.ndarray:
        """-grad_x V = sum_j dV_j/dd(d_j) log_x(q_j) / d_j (the sum of eq 42) at x, (k,) or (N, k); a
        source at d = 0 adds 0. The sum runs over the sources in their order.

        >>> from varp.manifolds import Euclidean
        >>> ControlField(Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)], 1.0).potential_force([0.0, 0.0]).round(4).tolist()
        [0.3679, 0.0]
        """
        M = self.manifold
        x = np.asarray(x, dtype=float)
        if self.terms and x.ndim > 1:
            raise ValueError(f"ControlField with extra potential terms ({type(self.terms[0]).__name__}) takes one "
                             f"state x of shape ({M.ambient_dim},), got a batch of shape {x.shape}")
        if len(self.sources) == 0:
            force = np.zeros(x.shape)
        else:
            at = x[..., None, :]
            logs = M.log(at, self.Q)                      # (..., N, k): log_x(q_j)
            d = M.norm(at, logs)                          # d(x, q_j) = |log_x(q_j)|_x (eq 33)
            factor = np.where(d > 0.0, self.slopes(d) / np.where(d > 0.0, d, 1.0), 0.0)
            force = (factor[..., None] * logs).sum(axis=-2)
        for term in self.terms:                           # extra potentials, e.g. a boresight cone
            force = force + term.force(M, x)
        return force

    def __call__(self, x, v) -> np.ndarray:
        """u = alpha v_hat - grad_x V (eq 42), v_hat = v/|v| (0 for v = 0); x, v (k,) or (N, k)."""
        v = np.asarray(v, dtype=float)
        speed = np.asarray(self.manifold.norm(x, v))[..., None]
        v_hat = np.where(speed > 0.0, v / np.where(speed > 0.0, speed, 1.0), 0.0)
        return self.alpha * v_hat + self.potential_force(x)


def _check_terms(manifold: Manifold, terms) -> tuple:
    """Potential terms besides point sources (e.g. `varp.attitude.BoresightCone`): objects with
    `potential(manifold, points)` (V, vectorised over points) and `force(manifold, x)` (-grad V at x)."""
    terms = tuple(terms)
    for i, t in enumerate(terms):
        if not (callable(getattr(t, "potential", None)) and callable(getattr(t, "force", None))):
            raise ValueError(f"terms[{i}] = {t!r} is not a potential term: it needs potential(manifold, "
                             "points) and force(manifold, x) methods")
        check = getattr(t, "check", None)
        if callable(check):
            check(manifold, f"terms[{i}]")
    return terms


def control_field(manifold: Manifold, sources, x, v, alpha: float) -> np.ndarray:
    """The M-VARP control u = alpha v/|v| + sum_j dV_j/dd(d_j) log_x(q_j)/d_j at (x, v) (eq 42).

    Parameters
    ----------
    manifold : Manifold
        The state space, e.g. `Sphere(2)`.
    sources : sequence of Source
        Targets and obstacles, their positions points of `manifold`.
    x : array (k,)
        A point of the manifold.
    v : array (k,)
        A tangent vector at x; v = 0 gives v_hat = 0 (eq 37).
    alpha : float
        Self-propelling coefficient alpha > 0.

    >>> from varp.manifolds import Euclidean
    >>> control_field(Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)], [0.0, 0.0], [0.0, 0.0], 1.0).round(4).tolist()
    [0.3679, 0.0]
    """
    field = ControlField(manifold, sources, alpha)
    x = manifold.check_point("x", x)
    v = manifold.check_tangent("v", x, v)
    return field(x, v)


def potential(manifold: Manifold, sources, points, terms=()) -> np.ndarray:
    """V(x) = sum_j profile(d(x, q_j); C_j^a, l_j^a, C_j^r, l_j^r) at `points` (shape (..., k)) (eq 40),
    plus the potentials of any extra `terms` (see `ControlField`).

    Vectorised over any leading shape, e.g. a latitude-longitude grid for colouring a sphere:

    >>> from varp.manifolds import Sphere, latlon_to_point
    >>> lat, lon = np.meshgrid(np.linspace(-90, 90, 5), np.linspace(-180, 180, 9), indexing="ij")
    >>> V = potential(Sphere(2), [Source((1.0, 0.0, 0.0), Ca=3.0, la=0.2)], latlon_to_point(lat, lon))
    >>> V.shape, round(float(V.min()), 6)
    ((5, 9), -3.0)
    """
    manifold = check_manifold(manifold)
    sources = _check_source_points(manifold, sources)
    pts = np.asarray(points, dtype=float)
    if pts.shape[-1:] != (manifold.ambient_dim,):
        raise ValueError(f"points must have {manifold.ambient_dim} components on their last axis, "
                         f"got shape {pts.shape}")
    total = np.zeros(pts.shape[:-1])
    for t in _check_terms(manifold, terms):
        total = total + t.potential(manifold, pts)
    for s in sources:
        d = manifold.dist(pts, np.asarray(s.position))
        total = total + profile(d, s.Ca, s.la, s.Cr, s.lr)
    return total


def check_start(manifold: Manifold, sources, x0) -> None:
    """Refuse a start where some source's log is undefined (antipodal) or at an obstacle itself.

    >>> check_start(Sphere(2), [Source((1.0, 0.0, 0.0), Cr=1.0, lr=0.1)], np.array([1.0, 0.0, 0.0]))
    Traceback (most recent call last):
    ...
    ValueError: x0 = [1.0, 0.0, 0.0] sits on obstacle sources[0] (distance 0), where its repulsion has no direction
    """
    for i, s in enumerate(sources):
        q = np.asarray(s.position)
        try:
            manifold.log(x0, q)
        except ValueError as err:
            raise ValueError(f"sources[{i}].position = {list(s.position)!r} cannot be reached from "
                             f"x0 = {x0.tolist()!r}: {err}") from None
        if s.is_obstacle and float(manifold.dist(x0, q)) == 0.0:
            raise ValueError(f"x0 = {x0.tolist()!r} sits on obstacle sources[{i}] (distance 0), "
                             "where its repulsion has no direction")


METHODS = ("euler", "heun")


#: The longest step on a sphere the scheme is trusted with: a step of 2.5 rad keeps 1 + x.y >= 0.2 in
#: eq 53's transport, so its rounding is amplified at most fivefold; near pi the step's end approaches
#: the antipode, where transport is undefined.
MAX_SPHERE_STEP = 2.5


def check_resolution(manifold: Manifold, sources, alpha: float, mu: float, h: float, speed: float = 0.0) -> None:
    """Refuse a step that could span more than MAX_SPHERE_STEP rad on a sphere.

    The speed of eq 52 is bounded a priori: |u| <= F = alpha + sum_j C_j/l_j (eq 42, each exponential
    is at most 1), and v' = P((1 - h mu) v + h u) gives |v^k| <= V = max(|v^0|, h F / (1 - |1 - h mu|)).
    A step spans at most h V; on a sphere that must stay below MAX_SPHERE_STEP. The paper's panels
    stay below 0.2 rad at h = 0.01 (the largest bound is Fig 20's).
    """
    if not isinstance(manifold, Sphere):
        return
    pulls = [(abs(c) / length, j, c_name, c, l_name, length) for j, src in enumerate(sources)
             for c_name, l_name in (("Ca", "la"), ("Cr", "lr"))
             for c, length in [(getattr(src, c_name), getattr(src, l_name))] if c]
    F = alpha + sum(p[0] for p in pulls)
    contraction = min(h * mu, 2.0 - h * mu)      # 1 - |1 - h mu|, without its rounding to 0
    V = max(speed, h * F / contraction) if contraction > 0.0 else math.inf
    if h * V > MAX_SPHERE_STEP:
        steepest = ""
        if pulls:
            _, j, c_name, c, l_name, length = max(pulls)
            steepest = f"; the largest pull is sources[{j}] ({c_name} = {c!r}, {l_name} = {length!r})"
        raise ValueError(f"h = {h!r} is too coarse for these forces on {manifold!r}: the speed can reach "
                         f"max(|v0| = {speed:.3g}, h F/(1 - |1 - h mu|)) = {V:.3g}, with F = alpha + sum C/l = "
                         f"{F:.3g} (alpha = {alpha!r}{steepest}), so one step could span h V = {h * V:.3g} rad, "
                         f"more than {MAX_SPHERE_STEP} rad; use a smaller h, or a smaller alpha, C or speed")


def check_run(steps, h, mu, k: int) -> tuple[int, float, float]:
    """(steps, h, mu) checked: h mu < 2, where eq 52's factor (1 - h mu) and the Heun step stay
    stable (past it, friction alone makes |v| grow every step), and a table of steps + 1 rows of
    2 + 2k numbers that fits in memory (`varp.checks.check_memory`)."""
    mu = positive("mu", mu)
    h = positive("h", h)
    steps = positive_int("steps", steps)
    check_stable_step("h", h, 2.0 / mu, "eq 52 (and of the Heun step)", "2/mu")
    check_memory("steps", steps, (steps + 1) * (2 + 2 * k) * 8 * 2,
                 f"the run's table of {2 + 2 * k} columns per step")
    return steps, h, mu


def euler_step(manifold: Manifold, x, v, u, h: float, damp: float):
    """One step of eq 52 from (x, v) under the control u, one state (k,) or a batch (N, k):

        x^{k+1} = exp_{x^k}(h v^k),   v^{k+1} = P^{x^k -> x^{k+1}}(damp v^k + h u^k),   damp = 1 - h mu

    the scheme's one spelling in numpy, for `simulate` and for a fleet's agents all at once
    (`varp.mvarp.fleet.simulate`). Through the manifold's checked faces.

    >>> from varp.manifolds import Euclidean
    >>> [a.tolist() for a in euler_step(Euclidean(2), np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0]), 0.1, 0.9)]
    [[0.1, 0.0], [0.9, 0.1]]
    """
    x_next = manifold.exp(x, h * v)
    return x_next, manifold.transport(x, x_next, damp * v + h * u)


def heun_step(manifold: Manifold, field: "ControlField", mu: float, h: float, x, v):
    """One step of the geodesic Heun (explicit trapezoidal) scheme: second order, not in the paper.

    With sigma(x, v) = -mu v + u(x, v) the right-hand side of eq 44:

        a1 = sigma(x, v)                                   slope at the start
        x~ = exp_x(h v),   v~ = P^{x -> x~}(v + h a1)      the Euler predictor (eq 52)
        a2 = P^{x~ -> x}(sigma(x~, v~))                    slope at the predictor, carried back to T_xM
        x' = exp_x((h/2)(v + P^{x~ -> x}(v~))) = exp_x(h v + (h^2/2) a1)
        v' = P^{x -> x'}(v + (h/2)(a1 + a2))

    Both slopes are compared in the one tangent space T_xM (parallel transport is how a manifold
    compares vectors at different points, eq 46), so this is Heun's rule written in T_xM. Since
    transport along one geodesic is an isometry and is undone by transport back, P^{x~ -> x}(v~) =
    v + h a1, which gives the simpler form of x'. Only the protocol's exp and transport are used
    (log enters through u, eq 42); in the plane (`Euclidean`) it is the textbook Heun method.
    """
    a1 = field(x, v) - mu * v
    x_pred = manifold.exp(x, h * v)
    v_pred = manifold.transport(x, x_pred, v + h * a1)
    a2 = manifold.transport(x_pred, x, field(x_pred, v_pred) - mu * v_pred)
    x_next = manifold.exp(x, h * (v + (0.5 * h) * a1))
    v_next = manifold.transport(x, x_next, v + (0.5 * h) * (a1 + a2))
    return x_next, v_next


def simulate(manifold: Manifold, sources, x0, v0, alpha: float, mu: float, steps: int,
             h: float = 0.01, method: str = "euler", terms=()) -> pd.DataFrame:
    """Simulate M-VARP by the forward-Euler scheme on the manifold (eq 52).

    x^{k+1} = exp_{x^k}(h v^k),   v^{k+1} = P^{x^k -> x^{k+1}}((1 - h mu) v^k + h u^k),

    with u^k the control field of eq 42 at (x^k, v^k). Uses only the `Manifold` verbs.
    `method="heun"` replaces eq 52 by a second-order geodesic Heun step (`heun_step`), the
    reference against which notebook 05 measures the error of eq 52.

    Parameters
    ----------
    manifold : Manifold
        The state space: `Sphere(2)` for the paper's figures 15-20, `Euclidean(2)` for the plane.
    sources : sequence of Source
        Targets and obstacles; each position a point of the manifold.
    x0 : array (k,)
        Initial state x(0), a point of the manifold (on S^2: | |x0| - 1 | <= 1e-9).
    v0 : array (k,)
        Initial velocity v(0) in T_{x0}M. It must be non-zero for the self-propulsion to act.
    alpha : float
        Self-propelling coefficient alpha > 0 (eq 37).
    mu : float
        Viscous friction mu > 0 (eq 36).
    steps : int
        Number of Euler steps (the paper counts time in steps).
    h : float
        Step size (the paper's is 0.01).
    method : {"euler", "heun"}
        "euler" is eq 52, the paper's scheme; "heun" the second-order geodesic Heun step.
    terms : sequence
        Potential terms besides the point sources, added to V and to u (e.g. the boresight cone of
        `varp.attitude`); see `ControlField`.

    Returns
    -------
    pandas.DataFrame
        steps + 1 rows (initial state included), columns ``step t x1..xk v1..vk``.

    Raises
    ------
    ValueError
        On bad input, naming the parameter and value; if a source is antipodal to x0 or x0 sits on
        an obstacle; and via `non_finite_state` if the state stops being finite.
    """
    manifold = check_manifold(manifold)
    field = ControlField(manifold, sources, alpha, terms)
    steps, h, mu = check_run(steps, h, mu, manifold.ambient_dim)
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    x = manifold.check_point("x0", x0)
    v = manifold.check_tangent("v0", x, finite_vector("v0", v0, dim=manifold.ambient_dim))
    check_resolution(manifold, field.sources, field.alpha, mu, h, float(manifold.norm(x, v)))
    check_start(manifold, field.sources, x)

    k = manifold.ambient_dim
    out = np.empty((steps + 1, 2 + 2 * k))
    out[0, 2:2 + k] = x
    out[0, 2 + k:] = v
    damp = 1.0 - h * mu
    # overflow is not warned about: the finiteness check below turns it into a clear error
    with np.errstate(over="ignore", invalid="ignore"):
        for n in range(steps):
            try:
                if method == "euler":
                    x_next, v = euler_step(manifold, x, v, field(x, v), h, damp)
                else:
                    x_next, v = heun_step(manifold, field, mu, h, x, v)
            except NonFiniteValue:
                # an intermediate overflowed: report the last finite state and the step
                raise non_finite_state("mvarp.simulate", n + 1, {"x": x.tolist(), "v": v.tolist()}) from None
            except ValueError as err:
                raise ValueError(f"mvarp.simulate: step {n + 1}: {err}") from None
            x = x_next
            if not (np.isfinite(x).all() and np.isfinite(v).all()):
                raise non_finite_state("mvarp.simulate", n + 1, {"x": x.tolist(), "v": v.tolist()})
            out[n + 1, 2:2 + k] = x
            out[n + 1, 2 + k:] = v
    out[:, 0] = np.arange(steps + 1)
    out[:, 1] = out[:, 0] * h
    run = pd.DataFrame(out, columns=columns(k))
    run["step"] = run["step"].astype(int)
    return run
