"""The Levine-Rappel-Cohen swarm of self-propelled particles (paper, section 2.1, eqs 1-2).

N particles in the plane, all alike (mass m), each pushed along its own velocity, braked by friction
and pulled or pushed by every other particle through the exponential profile of eq 2:

    m dv_i/dt = alpha f_i - beta v_i - grad_i V,     dx_i/dt = v_i,                      (eq 1)
    V = sum over pairs i < j of  -C_a exp(-|x_i - x_j| / l_a) + C_r exp(-|x_i - x_j| / l_r),   (eq 2)

with f_i = v_i / |v_i| the unit self-propelling direction (0 when v_i = 0). A lone particle cruises at
|v| = alpha / beta. The profile and its slope are `varp.potentials` (`Source.terms`, `profile`,
`profile_slope`); this module only sums them over pairs, once per pair (equal and opposite forces).

Levine et al. (Phys. Rev. E 63, 017101, 2000) show that from random initial conditions the swarm can
organise into a mill (vortex). D'Orsogna et al. (Phys. Rev. Lett. 96, 104302, 2006) classify the
potential by C = C_r/C_a and l = l_r/l_a: for l < 1 it is H-stable in 2D when C l^2 > 1 (the swarm
grows with N at bounded density) and catastrophic when C l^2 < 1 (it shrinks as N grows).

Order parameters: the polarisation P = |sum v_i| / sum |v_i| (1 for a flock moving as one) and the
normalised angular momentum M = |sum r_i x v_i| / sum |r_i| |v_i| about the centre of mass
(1 for a perfect mill).

The pairwise kernel is `varp.swarm.compiled`, a plain double loop compiled by numba (fastmath off, so
that `NUMBA_DISABLE_JIT=1` runs the same loop in Python and gives the same numbers).

>>> x0, v0 = random_initial_conditions(20, seed=1)
>>> run = simulate(x0, v0, steps=100, h=0.05, **LEVINE)
>>> run.x.shape, float(run.t[-1])
((101, 20, 2), 5.0)
>>> bool(0.0 <= run.polarisation()[-1] <= 1.0)
True
"""


from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import optimize

from ..checks import (
    check_memory,
    check_stable_step,
    finite_array,
    finite_real,
    finite_vector,
    non_finite_state,
    nonnegative,
    positive,
    positive_int,
)
from ..potentials import check_magnitudes, profile, profile_slope, slope_columns, slopes
from . import compiled

#: The parameters of Levine et al. (2000) for the mill (C = 2, l = 0.25).
LEVINE = dict(alpha=1.0, beta=0.5, Ca=0.5, la=2.0, Cr=1.0, lr=0.5)

MODEL = "swarm.simulate"


def check_potential(Ca, la, Cr, lr) -> tuple[float, float, float, float]:
    """Ca, la, Cr, lr as floats: magnitudes >= 0, lengths finite and > 0 where their magnitude is not 0."""
    return check_magnitudes(Ca, la, Cr, lr)


def slope_terms(Ca, la, Cr, lr) -> tuple[float, float, float, float]:
    """The two exponentials of dV/dd as (k_a, l_a, k_r, l_r): dV/dd(d) = k_a e^{-d/l_a} + k_r e^{-d/l_r}.

    They are `varp.potentials.slope_columns` (k_a = C_a/l_a, k_r = -C_r/l_r), padded to exactly two so
    the compiled loop has a fixed shape: a term whose magnitude is 0 becomes (0.0, 1.0), which adds an
    exact 0 and never divides by its (possibly zero) length.

    >>> slope_terms(0.5, 2.0, 1.0, 0.5)
    (0.25, 2.0, -2.0, 0.5)
    >>> slope_terms(0.0, 0.0, 1.0, 0.5)
    (0.0, 1.0, -2.0, 0.5)
    """
    return tuple(float(c) for c in slope_columns(*check_potential(Ca, la, Cr, lr)))


def check_positions(name: str, value, shape=None) -> np.ndarray:
    """An (N, 2) array of finite floats with N >= 2 (or exactly `shape`), as a fresh C-ordered copy."""
    arr = finite_array(name, value)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must have shape (N, 2), got shape {arr.shape}")
    if shape is not None and arr.shape != shape:
        raise ValueError(f"{name} must have the shape of x0, {shape}, got shape {arr.shape}")
    if arr.shape[0] < 2:
        raise ValueError(f"{name} must hold N >= 2 particles, got N = {arr.shape[0]}")
    return np.array(arr, dtype=np.float64, order="C")


@dataclass(frozen=True)
class SwarmRun:
    """A simulated swarm: frames of positions `x` and velocities `v`, shape (frames, N, 2), at times `t`.

    `params` holds the model's parameters (alpha, beta, Ca, la, Cr, lr, mass, h, record_every).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    params: dict = field(default_factory=dict)

    @property
    def N(self) -> int:
        return self.x.shape[1]

    def polarisation(self) -> np.ndarray:
        """P(t) for every frame (see `polarisation`)."""
        return polarisation(self.v)

    def angular_momentum(self) -> np.ndarray:
        """M(t) for every frame (see `angular_momentum`)."""
        return angular_momentum(self.x, self.v)

    def table(self) -> pd.DataFrame:
        """The run in varp's one run format: a row per frame and particle, columns ``step t agent x1 x2
        v1 v2`` (as `varp.mvarp.fleet.simulate` in the plane). The arrays `x`, `v` stay the swarm's own
        form, (frames, N, 2), which its order parameters and pair sums read at once.

        >>> x0, v0 = random_initial_conditions(3, seed=0)
        >>> t = simulate(x0, v0, steps=2, h=0.05, **LEVINE).table()
        >>> list(t.columns), len(t)
        (['step', 't', 'agent', 'x1', 'x2', 'v1', 'v2'], 9)
        """
        frames, n, _ = self.x.shape
        every = int(self.params.get("record_every", 1))
        out = pd.DataFrame({"step": np.repeat(np.arange(frames) * every, n), "t": np.repeat(self.t, n),
                            "agent": np.tile(np.arange(n), frames)})
        for c in range(2):
            out[f"x{c + 1}"] = self.x[:, :, c].ravel()
        for c in range(2):
            out[f"v{c + 1}"] = self.v[:, :, c].ravel()
        return out


def reference_forces(x, k_a, l_a, k_r, l_r) -> np.ndarray:
    """-grad_i V (eq 2) on every particle, in numpy like the equation: sum over j != i of
    dV/dd(d_ij) (x_j - x_i)/d_ij, with the slope `varp.potentials.slopes`. The reference that the
    compiled pair loops (`varp.swarm.compiled`) are pinned to (tests/test_swarm.py).

    >>> reference_forces(np.array([[0.0, 0.0], [1.0, 0.0]]), *slope_terms(0.5, 2.0, 1.0, 0.5)).round(6).tolist()
    [[-0.119038, 0.0], [0.119038, 0.0]]
    """
    diff = x[None, :, :] - x[:, None, :]                      # x_j - x_i
    d = np.sqrt((diff * diff).sum(axis=-1))
    safe = np.where(d > 0.0, d, 1.0)
    g = np.where(d > 0.0, slopes(safe, k_a, l_a, k_r, l_r) / safe, 0.0)
    return (g[..., None] * diff).sum(axis=1)


def reference_simulate(x0, v0, steps, h, *, alpha, beta, Ca, la, Cr, lr, mass=1.0) -> SwarmRun:
    """Eq 1 by the semi-implicit Euler step of `simulate`, in numpy: the reference implementation
    that `simulate`'s compiled loop is pinned to (to rounding: the loop sums each pair once).

        v_{n+1} = v_n + (h/m) [alpha f(v_n) - beta v_n - grad V(x_n)],    x_{n+1} = x_n + h v_{n+1}

    >>> x0, v0 = random_initial_conditions(4, seed=2)
    >>> a = reference_simulate(x0, v0, 20, 0.05, **LEVINE)
    >>> b = simulate(x0, v0, 20, 0.05, **LEVINE)
    >>> bool(np.allclose(a.x, b.x, rtol=0, atol=1e-12))
    True
    """
    x = check_positions("x0", x0).copy()
    v = check_positions("v0", v0, shape=x.shape).copy()
    steps, h = positive_int("steps", steps), positive("h", h)
    alpha, beta, mass = positive("alpha", alpha), positive("beta", beta), positive("mass", mass)
    terms = slope_terms(Ca, la, Cr, lr)
    xs, vs = [x.copy()], [v.copy()]
    for _ in range(steps):
        speed = np.sqrt((v * v).sum(axis=-1, keepdims=True))
        f = np.where(speed > 0.0, v / np.where(speed > 0.0, speed, 1.0), 0.0)
        v = v + h * (alpha * f - beta * v + reference_forces(x, *terms)) / mass
        x = x + h * v
        xs.append(x.copy())
        vs.append(v.copy())
    return SwarmRun(t=np.arange(steps + 1) * h, x=np.array(xs), v=np.array(vs),
                    params=dict(alpha=alpha, beta=beta, Ca=Ca, la=la, Cr=Cr, lr=lr, mass=mass, h=h, record_every=1))


def simulate(x0, v0, steps, h, *, alpha, beta, Ca, la, Cr, lr, mass=1.0, record_every=1,
             cutoff=None, p=1.0) -> SwarmRun:
    """Simulate the Levine swarm (eqs 1-2) for `steps` steps of size h.

    Scheme: semi-implicit (symplectic) Euler, with every force taken at step n,

        v_{n+1} = v_n + (h/m) [alpha f(v_n) - beta v_n - grad V(x_n)],    x_{n+1} = x_n + h v_{n+1}.

    It is forward Euler (the paper's fEul, eq 27) with the position updated from the new velocity.
    Both are first order and cost one force evaluation per step; the difference is stability. A pair
    at the bottom of its potential well is an oscillator of frequency w, and in a dense cluster w^2 adds
    up over neighbours. Forward Euler needs h < beta/(m w^2) there (friction must beat its growth
    h^2 w^2), while semi-implicit Euler only needs h w < 2, and keeps a particle on its circle in a mill
    instead of spiralling it outwards.

    Parameters
    ----------
    x0, v0 : array (N, 2)
        Initial positions and velocities, N >= 2.
    steps : int
        Number of steps, > 0.
    h : float
        Step size, > 0 (time in the model's units).
    alpha : float
        Self-propelling magnitude alpha > 0 (eq 1).
    beta : float
        Friction coefficient beta > 0 (eq 1); a lone particle cruises at alpha / beta.
    Ca, la, Cr, lr : float
        Attraction magnitude and length, repulsion magnitude and length (eq 2): C >= 0, and l > 0
        where its C is non-zero.
    mass : float
        The particles' mass m > 0 (the same for all, as in Levine's model).
    record_every : int
        Keep every `record_every`-th step (and the initial state).
    cutoff : float or None
        None sums eq 2 over every pair; a distance r_c > 0 only over the pairs closer than r_c, found
        with a cell list (`varp.swarm.compiled.cutoff_forces`). At r_c = k max(l_a, l_r) each left-out
        term is below e^-k of its value at contact: k = 8 leaves out less than 3.4e-4 of it.
    p : float
        The profile's exponent (`varp.potentials`): 1 the paper's exponential of eq 2, 2 a Gaussian of
        the same ranges (section 2.1's claim that the form does not matter).

    Returns
    -------
    SwarmRun
        `x`, `v` of shape (frames, N, 2) with frames = steps // record_every + 1, and `t`.

    Raises
    ------
    ValueError
        For bad input (naming the parameter and value), and via `varp.checks.non_finite_state` if the state
        stops being finite (h too large).
    """
    x = check_positions("x0", x0)
    v = check_positions("v0", v0, shape=x.shape)
    steps = positive_int("steps", steps)
    h = positive("h", h)
    alpha = positive("alpha", alpha)
    beta = positive("beta", beta)
    mass = positive("mass", mass)
    record_every = positive_int("record_every", record_every)
    cutoff = 0.0 if cutoff is None else positive("cutoff", cutoff)
    p = positive("p", p)
    Ca, la, Cr, lr = check_potential(Ca, la, Cr, lr)
    k_a, l_a, k_r, l_r = slope_terms(Ca, la, Cr, lr)
    # friction alone: v_{n+1} = (1 - h beta/m) v_n, which grows unless h < 2 m/beta
    check_stable_step("h", h, 2.0 * mass / beta, "the semi-implicit Euler step of eq 1", "2 m/beta")
    frames = steps // record_every + 1
    check_memory("steps / record_every", frames, 2 * frames * x.size * 8,
                 f"the recorded frames of {x.shape[0]} positions and velocities")
    xs = np.empty((frames,) + x.shape)
    vs = np.empty((frames,) + x.shape)
    failed = compiled.integrate(x, v, steps, h, alpha, beta, mass, k_a, l_a, k_r, l_r, record_every, xs, vs, cutoff, p)
    if failed >= 0:
        bad = int(np.flatnonzero(~np.all(np.isfinite(np.hstack([x, v])), axis=1))[0])
        raise non_finite_state(MODEL, int(failed), {"particle": bad, "x": tuple(x[bad]), "v": tuple(v[bad])})
    t = np.arange(frames) * (record_every * h)
    params = dict(alpha=alpha, beta=beta, Ca=Ca, la=la, Cr=Cr, lr=lr, mass=mass, h=h,
                  record_every=record_every, cutoff=cutoff or None, p=p)
    return SwarmRun(t=t, x=xs, v=vs, params=params)


def potential_forces(x, *, Ca, la, Cr, lr, cutoff=None) -> np.ndarray:
    """-grad_i V (eq 2) on every particle, shape (N, 2): the compiled kernel that `simulate` uses
    (every pair, or with `cutoff` a distance r_c only the pairs closer than r_c, see `simulate`).

    >>> f = potential_forces([[0.0, 0.0], [1.0, 0.0]], **{k: LEVINE[k] for k in ("Ca", "la", "Cr", "lr")})
    >>> bool(f[0, 0] < 0.0)   # at distance 1 the repulsion (l_r = 0.5) wins: pushed apart
    True
    """
    x = check_positions("x", x)
    force = np.empty_like(x)
    if cutoff is None:
        compiled.potential_forces(x, *slope_terms(Ca, la, Cr, lr), force)
    else:
        buckets = max(3, math.ceil(math.sqrt(len(x))))
        compiled.cutoff_forces(x, *slope_terms(Ca, la, Cr, lr), positive("cutoff", cutoff), force,
                       np.empty((buckets, buckets), dtype=np.int64), np.empty(len(x), dtype=np.int64))
    return force


def potential_energy(x, *, Ca, la, Cr, lr) -> float:
    """The swarm's potential: the profile of eq 2 (`varp.potentials.profile`) summed once over each pair.

    Its gradient with respect to x_i is the grad_i V of eq 1 (eq 2's sum over j != i).
    """
    x = check_positions("x", x)
    Ca, la, Cr, lr = check_potential(Ca, la, Cr, lr)
    i, j = np.triu_indices(len(x), k=1)
    d = np.linalg.norm(x[i] - x[j], axis=-1)
    return float(np.sum(profile(d, Ca, la, Cr, lr)))


def polarisation(v) -> np.ndarray:
    """P = |sum_i v_i| / sum_i |v_i|, for v of shape (..., N, 2); 0 when every particle is at rest.

    >>> float(polarisation([[1.0, 0.0], [2.0, 0.0]])), float(polarisation([[1.0, 0.0], [-1.0, 0.0]]))
    (1.0, 0.0)
    """
    v = np.asarray(v, dtype=float)
    total = np.linalg.norm(v.sum(axis=-2), axis=-1)
    norm = np.linalg.norm(v, axis=-1).sum(axis=-1)
    return np.divide(total, norm, out=np.zeros_like(total), where=norm > 0.0)


def angular_momentum(x, v) -> np.ndarray:
    """M = |sum_i r_i x v_i| / sum_i |r_i| |v_i|, r_i = x_i - centre of mass; x, v of shape (..., N, 2).

    >>> x = [[1.0, 0.0], [-1.0, 0.0]]
    >>> float(angular_momentum(x, [[0.0, 1.0], [0.0, -1.0]]))   # two particles circling their centre
    1.0
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    r = x - x.mean(axis=-2, keepdims=True)
    cross = r[..., 0] * v[..., 1] - r[..., 1] * v[..., 0]
    total = np.abs(cross.sum(axis=-1))
    norm = (np.linalg.norm(r, axis=-1) * np.linalg.norm(v, axis=-1)).sum(axis=-1)
    return np.divide(total, norm, out=np.zeros_like(total), where=norm > 0.0)


def seed_value(seed) -> int:
    """A seed for `numpy.random.default_rng`: a whole number >= 0."""
    if seed == 0 and not isinstance(seed, bool):
        return 0
    return positive_int("seed", seed)


def _start_checks(N, seed, drift) -> tuple:
    """What every seeded start checks first: N >= 2 particles whose state fits in memory, the seed,
    the common drift velocity; returns (N, the seeded generator, drift)."""
    N = positive_int("N", N)
    if N < 2:
        raise ValueError(f"N must be >= 2, got {N!r}")
    check_memory("N", N, 8 * N * 2 * 8, "the initial positions and velocities")
    seed = seed_value(seed)
    drift = finite_vector("drift", drift, dim=2)
    return N, np.random.default_rng(seed), drift


def random_initial_conditions(N, seed, *, box=10.0, speed=1.0, drift=(0.0, 0.0)):
    """Seeded random start: positions uniform in the square [0, box)^2; velocities `drift` plus a
    random part with uniform direction and magnitude uniform in [0, speed).

    A non-zero `drift` (a common mean velocity) is the only bias; with drift = 0 the start is isotropic.

    >>> x0, v0 = random_initial_conditions(3, seed=0)
    >>> x0.shape, v0.shape
    ((3, 2), (3, 2))
    """
    N, rng, drift = _start_checks(N, seed, drift)
    box = positive("box", box)
    speed = nonnegative("speed", speed)
    x0 = rng.uniform(0.0, box, size=(N, 2))
    angle = rng.uniform(0.0, 2.0 * math.pi, size=N)
    magnitude = rng.uniform(0.0, speed, size=N)
    v0 = np.stack([magnitude * np.cos(angle), magnitude * np.sin(angle)], axis=-1) + drift
    return x0, v0


def lattice_initial_conditions(N, seed, *, spacing, jitter=0.05, speed=0.02, drift=(0.0, 0.0)):
    """Seeded start at a fixed density: the first N sites of a square lattice of side ceil(sqrt(N))
    and `spacing`, each moved by a normal step of standard deviation `jitter` x spacing; velocities
    `drift` plus a normal part of standard deviation `speed` in each component.

    With `drift` at the cruising speed alpha/beta the swarm starts as a flock near rest in its own
    frame, so the size it settles to reflects its potential (eq 2), not a burst of kinetic energy
    from a crowded start. Its density does not grow with N, unlike a start in a fixed box.

    >>> x0, v0 = lattice_initial_conditions(5, seed=0, spacing=2.0, jitter=0.0, speed=0.0, drift=(2.0, 0.0))
    >>> x0.tolist(), v0[0].tolist()
    ([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [0.0, 2.0], [2.0, 2.0]], [2.0, 0.0])
    """
    N, rng, drift = _start_checks(N, seed, drift)
    spacing = positive("spacing", spacing)
    jitter = nonnegative("jitter", jitter)
    speed = nonnegative("speed", speed)
    side = math.ceil(math.sqrt(N))
    site = np.arange(N)
    x0 = spacing * (np.stack([site % side, site // side], axis=-1) + rng.normal(0.0, jitter, size=(N, 2)))
    v0 = drift + rng.normal(0.0, speed, size=(N, 2))
    return x0, v0


def potential_from_ratios(C, l, *, Ca, la) -> dict:
    """Ca, la, Cr, lr from the ratios C = Cr/Ca >= 0 and l = lr/la (> 0 where C is non-zero).

    >>> potential_from_ratios(2.0, 0.25, Ca=0.5, la=2.0)
    {'Ca': 0.5, 'la': 2.0, 'Cr': 1.0, 'lr': 0.5}
    """
    C = nonnegative("C", C)
    l = finite_real("l", l)
    if C != 0.0 and l <= 0.0:
        raise ValueError(f"l must be > 0 where C = {C!r} is non-zero, got {l!r}")
    Ca, la, _, _ = check_potential(Ca, la, 0.0, 1.0)
    return dict(Ca=Ca, la=la, Cr=C * Ca, lr=l * la)


def pair_minimum(Ca, la, Cr, lr) -> float:
    """The distance d* where the pair force of eq 2 vanishes, dV/dd = 0: the bottom of the pair well.

    With dV/dd = (C_a/l_a) e^{-d/l_a} - (C_r/l_r) e^{-d/l_r} and l_r < l_a, C_r/l_r > C_a/l_a, it is
    d* = ln((C_r/l_r) / (C_a/l_a)) / (1/l_r - 1/l_a); a profile without such a well has none.

    >>> round(pair_minimum(0.5, 2.0, 1.0, 0.5), 4)        # Levine's: ln 8 / 1.5
    1.3863
    """
    Ca, la, Cr, lr = check_potential(Ca, la, Cr, lr)
    if not (Ca > 0.0 and Cr > 0.0 and lr < la and Cr / lr > Ca / la):
        raise ValueError(f"pair_minimum: the profile Ca = {Ca!r}, la = {la!r}, Cr = {Cr!r}, lr = {lr!r} has "
                         "no well at d > 0 (it needs lr < la and Cr/lr > Ca/la)")
    return math.log((Cr / lr) / (Ca / la)) / (1.0 / lr - 1.0 / la)


def ring_mill_radii(N, *, alpha, beta, Ca, la, Cr, lr, mass=1.0) -> list:
    """The radii R of a rigid ring mill of eqs 1-2: N particles evenly spaced on a circle, all moving
    along it at the cruising speed v = alpha/beta (propulsion balances friction along the circle),
    held on it by the pull of the other N - 1. Particle k away (angle 2 pi k/N) is at the chord
    d_k = 2 R sin(pi k/N), and its pull has the inward component slope(d_k) sin(pi k/N), so

        m v^2 / R = sum_{k=1}^{N-1} slope(2 R sin(pi k/N)) sin(pi k/N),   slope = dV/dd (eq 2).

    Returns every root between 1e-3 and 1e3 l_a, smallest first (found by bisection between the
    sign changes on a log grid); an empty list when no ring can turn at that speed. Whether a ring
    is stable, or the mill a thin ring at all, is another question: the notebook compares these radii
    with the annulus a simulated mill forms.
    """
    N = positive_int("N", N)
    Ca, la, Cr, lr = check_potential(Ca, la, Cr, lr)
    v = positive("alpha", alpha) / positive("beta", beta)
    mass = positive("mass", mass)
    s = np.sin(np.pi * np.arange(1, N) / N)

    def excess(R):   # inward pull minus the centripetal force it must supply
        return float(np.sum(profile_slope(2.0 * R * s, Ca, la, Cr, lr) * s)) - mass * v * v / R

    grid = la * np.logspace(-3.0, 3.0, 600)
    values = [excess(R) for R in grid]
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if fa == 0.0:
            roots.append(float(a))
        elif fa * fb < 0.0:
            roots.append(float(optimize.brentq(excess, a, b, xtol=1e-12 * la)))
    return roots


def h_stable(C, l) -> bool:
    """True when the 2D potential is H-stable, C l^2 > 1; False when catastrophic (C l^2 < 1).

    Where the exponent 2 comes from (D'Orsogna et al., PRL 96, 104302, 2006, after Ruelle): in d
    dimensions int e^{-r/l} d^d x = Omega_d Gamma(d) l^d, so the integral of the pair profile of eq 2
    is proportional to C_r l_r^d - C_a l_a^d = C_a l_a^d (C l^d - 1), and in the plane (d = 2) its
    Fourier transform is 2 pi [C_r l_r^2 (1 + k^2 l_r^2)^{-3/2} - C_a l_a^2 (1 + k^2 l_a^2)^{-3/2}].
    If C l^2 < 1 the integral is negative: N particles squeezed into an area A have an energy of order
    -N^2 / A, unbounded below by any -B N, and the swarm is catastrophic. If C l^2 > 1 and l < 1 the
    transform is positive at every k (the ratio of the two terms only grows with k), so V is
    positive definite and sum_{i<j} V >= -N V(0) / 2: H-stable. In 3-D the same argument gives
    C l^3 = 1. Outside 0 < l < 1 this function refuses to answer.

    >>> h_stable(2.0, 0.25), h_stable(8.0, 0.4)
    (False, True)
    """
    C = nonnegative("C", C)
    l = finite_real("l", l)
    if not 0.0 < l < 1.0:
        raise ValueError(f"h_stable: the criterion C l^2 > 1 holds for 0 < l < 1, got l = {l!r}")
    return bool(C * l * l > 1.0)
