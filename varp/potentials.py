"""The exponential attraction-repulsion potential shared by all three models of the paper.

One profile serves the Levine swarm (eq 2), the Kelly robot (eq 4) and M-VARP on a manifold (eq 40):
a source at distance d contributes

    V(d) = -C_a exp(-d / l_a) + C_r exp(-d / l_r),                                   (eqs 2, 4)

an attractive pit of depth C_a and width l_a plus a repulsive spike of height C_r and width l_r.
Its slope, the magnitude that every gradient of the paper multiplies by a unit direction, is

    dV/dd = (C_a / l_a) exp(-d / l_a) - (C_r / l_r) exp(-d / l_r),                   (eqs 7, 42)

positive where the source attracts. In the plane, grad V = sum_j dV/dd(d_j) (z - q_j) / d_j (eq 7).

A `Source` is a target (C_a > 0), an obstacle (C_r > 0) or both, at a point of the model's space.

Section 2.1 says that the qualitative results "are independent of the explicit expression of the
interaction potential". To test it, a source may take another profile of the same ranges: with the
exponent `p`,

    V(d) = -C_a exp(-(d / l_a)^p) + C_r exp(-(d / l_r)^p),
    dV/dd = (C_a / l_a) p (d / l_a)^(p-1) exp(-(d / l_a)^p) - (C_r / l_r) p (d / l_r)^(p-1) exp(-(d / l_r)^p),

p = 1 the paper's exponential (the default, computed as above to the bit), p = 2 a Gaussian whose pit
and spike fall to 1/e at the same l_a and l_r. The compiled loops run p = 1 only and refuse others
(`exponential_only`); the models' own `simulate` run any p.

>>> target = Source((12.0, 12.0), Ca=4.0, la=5.0)
>>> round(float(potential([target], [12.0, 12.0])), 6)
-4.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .elementary import exp
from .checks import MAX_MAGNITUDE, finite_array, finite_real, finite_vector, nonnegative, positive


#: The experiment tables' columns of a target's and of the obstacles' magnitudes and lengths, the
#: names `Source.named` refuses a bad value under.
TARGET_COLUMNS = ("Ca_T", "la_T", "Cr_T", "lr_T")
OBSTACLE_COLUMNS = ("Ca_O", "la_O", "Cr_O", "lr_O")


@dataclass(frozen=True)
class Source:
    """A virtual source of potential at `position` (eq 4): attraction (Ca, la) and repulsion (Cr, lr).

    Parameters
    ----------
    position : sequence of float
        The source's point q_j: (x, y) in the plane, a unit 3-vector on S^2.
    Ca, la : float
        Attractive magnitude C_j^a >= 0 and characteristic length l_j^a > 0 (eq 4).
    Cr, lr : float
        Repulsive magnitude C_j^r >= 0 and characteristic length l_j^r > 0 (eq 4).
        A length only has to be > 0 where its magnitude is non-zero.

    >>> Source((5.0, 6.0), Cr=3.0, lr=0.5).is_obstacle
    True
    """

    position: tuple
    Ca: float = 0.0
    la: float = 1.0
    Cr: float = 0.0
    lr: float = 1.0
    p: float = 1.0

    def __post_init__(self):
        pos = tuple(float(c) for c in finite_vector("Source.position", self.position))
        object.__setattr__(self, "position", pos)
        object.__setattr__(self, "p", positive("Source.p", self.p))
        checked = check_magnitudes(self.Ca, self.la, self.Cr, self.lr,
                                   names=("Source.Ca", "Source.la", "Source.Cr", "Source.lr"))
        for name, value in zip(("Ca", "la", "Cr", "lr"), checked):
            object.__setattr__(self, name, value)

    @classmethod
    def named(cls, position, Ca=0.0, la=1.0, Cr=0.0, lr=1.0, *, names, where: str = "", p=1.0) -> "Source":
        """A Source whose bad magnitude or length is refused under the caller's names (a table's
        columns, `lr_O`, after the prefix `where`) instead of the field's (`Source.lr`).

        >>> Source.named((0.0, 0.0), Cr=3.0, lr=-1.0, names=("Ca_O", "la_O", "Cr_O", "lr_O"), where="fig03: ")
        Traceback (most recent call last):
        ...
        ValueError: fig03: lr_O must be > 0 where Cr_O = 3.0 is non-zero, got -1.0
        """
        check_magnitudes(Ca, la, Cr, lr, names, where)
        return cls(position, Ca=Ca, la=la, Cr=Cr, lr=lr, p=p)

    @property
    def is_target(self) -> bool:
        return self.Ca > 0.0

    @property
    def is_obstacle(self) -> bool:
        return self.Cr > 0.0

    def terms(self) -> tuple[tuple[float, float], ...]:
        """The non-zero exponentials of the slope dV/dd as (signed C/l, l) pairs.

        dV/dd(d) = sum over the pairs of (C/l) exp(-d / l): +C_a/l_a for attraction, -C_r/l_r for
        repulsion. A term whose magnitude is zero is left out, so its length is never divided by.
        """
        out = []
        if self.Ca != 0.0:
            out.append((self.Ca / self.la, self.la))
        if self.Cr != 0.0:
            out.append((-self.Cr / self.lr, self.lr))
        return tuple(out)


def check_magnitudes(Ca, la, Cr, lr, names=("Ca", "la", "Cr", "lr"), where: str = ""):
    """Check the constants of the profile (eqs 2, 4, 40): C_a, C_r >= 0, and l_a, l_r > 0 wherever
    their magnitude is non-zero (a term that is switched off may have any length; it is never used).

    Takes numbers, or arrays of one value per run (a batch); returns them as floats, or float arrays.
    `names` and the prefix `where` name the values in the error message.

    >>> check_magnitudes(4.0, 5.0, 0.0, 0.0)
    (4.0, 5.0, 0.0, 0.0)
    """
    if all(np.ndim(a) == 0 for a in (Ca, la, Cr, lr)):
        Ca = nonnegative(where + names[0], Ca)
        la = finite_real(where + names[1], la)
        Cr = nonnegative(where + names[2], Cr)
        lr = finite_real(where + names[3], lr)
    else:
        Ca, la, Cr, lr = (finite_array(where + n, a) for n, a in zip(names, (Ca, la, Cr, lr)))
        for name, c in ((names[0], Ca), (names[2], Cr)):
            if np.any(c < 0.0):
                raise ValueError(f"{where}{name} must be >= 0, got {float(c[c < 0.0].ravel()[0])!r}")
    for c_name, c, l_name, length in ((names[0], Ca, names[1], la), (names[2], Cr, names[3], lr)):
        on = np.asarray(c) != 0.0
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            steep = on & (np.asarray(length) > 0.0) & ~(np.abs(np.asarray(c) / np.where(on, length, 1.0))
                                                       <= MAX_MAGNITUDE)
        if np.any(steep):
            c_bad = float(np.broadcast_to(c, steep.shape)[steep].ravel()[0])
            l_bad = float(np.broadcast_to(length, steep.shape)[steep].ravel()[0])
            raise ValueError(f"{where}{c_name} / {l_name} = {c_bad!r} / {l_bad!r} is beyond {MAX_MAGNITUDE:g}: "
                             "the slope of the potential would overflow")
        bad = (np.asarray(c) != 0.0) & (np.asarray(length) <= 0.0)
        if np.any(bad):
            c_bad = float(np.broadcast_to(c, bad.shape)[bad].ravel()[0])
            l_bad = float(np.broadcast_to(length, bad.shape)[bad].ravel()[0])
            raise ValueError(f"{where}{l_name} must be > 0 where {c_name} = {c_bad!r} is non-zero, "
                             f"got {l_bad!r}")
    return Ca, la, Cr, lr


def _slope_in(exp):
    """The slope of eq 4's profile written once, for the `exp` of floats or of arrays (below)."""
    def slope(d, k_a, l_a, k_r, l_r):
        return k_a * exp(-d / l_a) + k_r * exp(-d / l_r)
    return slope


slope = _slope_in(exp)
slope.__doc__ = """dV/dd = k_a e^{-d/l_a} + k_r e^{-d/l_r} at one distance d, in floats (eqs 2, 7, 20-21, 42),
    with the coefficients (k_a, l_a, k_r, l_r) of `slope_columns`. This is the slope's one spelling: every
    compiled loop of varp (the Kelly robot's, the swarm's, M-VARP's on S^2) compiles this function with
    numba, and the step loops in plain Python call it. Its exp is `varp.elementary.exp`, the same bits on
    every CPU and in the browser's twin.

    >>> round(slope(1.0, 0.8, 5.0, -6.0, 0.5), 6)      # Fig 3's target and obstacle at d = 1
    -0.157027
    """

slopes = _slope_in(np.exp)
slopes.__doc__ = """`slope` on arrays, numpy's exp element by element (eqs 2, 7, 42): the numpy paths of the
    models call it.

    >>> slopes(np.array([0.0, 1.0]), 0.8, 5.0, -6.0, 0.5).round(6).tolist()
    [-5.2, -0.157027]
    """


def slope_columns(Ca, la, Cr, lr):
    """The two exponentials of the slope dV/dd as (k_a, l_a, k_r, l_r), numbers or arrays:

        dV/dd(d) = k_a e^{-d/l_a} + k_r e^{-d/l_r},   k_a = C_a/l_a,  k_r = -C_r/l_r      (eqs 7, 42)

    padded to exactly two (every model and loop takes this layout, a fixed shape for the compiled ones):
    a term whose magnitude is 0 becomes (0, 1), which adds an exact 0 and never divides by its length.
    They are the arguments of `slope` after d. The values must have passed `check_magnitudes`.

    >>> [float(v) for v in slope_columns(0.5, 2.0, 1.0, 0.5)]
    [0.25, 2.0, -2.0, 0.5]
    >>> [float(v) for v in slope_columns(0.0, 0.0, 1.0, 0.5)]
    [0.0, 1.0, -2.0, 0.5]
    """
    Ca, la, Cr, lr = (np.asarray(a, dtype=float) for a in (Ca, la, Cr, lr))
    on_a = Ca != 0.0
    on_r = Cr != 0.0
    la_safe = np.where(on_a, la, 1.0)
    lr_safe = np.where(on_r, lr, 1.0)
    k_a = np.where(on_a, Ca / la_safe, 0.0)
    k_r = np.where(on_r, -Cr / lr_safe, 0.0)
    return k_a, la_safe, k_r, lr_safe


def check_sources(sources: Iterable[Source], dim: int | None = None, name: str = "sources") -> tuple:
    """Validate a collection of sources (all `Source`, positions of dimension `dim`)."""
    if isinstance(sources, Source):
        sources = (sources,)
    try:
        sources = tuple(sources)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of varp.potentials.Source, got {sources!r}") from None
    for i, s in enumerate(sources):
        if not isinstance(s, Source):
            raise ValueError(f"{name}[{i}] must be a varp.potentials.Source, got {s!r}")
        if dim is not None and len(s.position) != dim:
            raise ValueError(f"{name}[{i}].position must have {dim} components, got {s.position!r}")
    return sources


def decay(d, length: float, p: float = 1.0):
    """exp(-(d / l)^p): the profile's shape, exp(-d / l) for the paper's p = 1 (computed so, to the bit)."""
    return np.exp(-d / length) if p == 1.0 else np.exp(-(d / length) ** p)


def shape_slope(r, p):
    """p r^(p-1) exp(-r^p) at r = d / l: the profile's slope shape for an exponent p other than 1
    (arrays of r and p alike; `varp.swarm.compiled._slope` is its twin inside numba)."""
    return p * r ** (p - 1.0) * np.exp(-r ** p)


def decay_slope(d, length: float, p: float = 1.0):
    """-l d/dd exp(-(d / l)^p) = p (d / l)^(p-1) exp(-(d / l)^p): exp(-d / l) for p = 1."""
    return np.exp(-d / length) if p == 1.0 else shape_slope(d / length, p)


def profile(d, Ca: float, la: float, Cr: float = 0.0, lr: float = 1.0, p: float = 1.0):
    """One source's potential at distance d: V(d) = -C_a e^{-d/l_a} + C_r e^{-d/l_r} (eqs 2, 4, 40);
    with another exponent p, -C_a e^{-(d/l_a)^p} + C_r e^{-(d/l_r)^p}.

    >>> float(profile(1.0, 1.0, 1.0, p=2.0)) == -math.exp(-1.0) == float(profile(1.0, 1.0, 1.0))
    True
    """
    d = np.asarray(d, dtype=float)
    v = np.zeros_like(d)
    if Ca != 0.0:
        v = v - Ca * decay(d, la, p)
    if Cr != 0.0:
        v = v + Cr * decay(d, lr, p)
    return v


def profile_slope(d, Ca: float, la: float, Cr: float = 0.0, lr: float = 1.0, p: float = 1.0):
    """dV/dd = (C_a/l_a) e^{-d/l_a} - (C_r/l_r) e^{-d/l_r}, the bracket of eqs 7, 20-21 and 42 (with
    another exponent p, each exponential times p (d/l)^(p-1) with (d/l)^p in it)."""
    d = np.asarray(d, dtype=float)
    if p == 1.0:
        return slopes(d, *slope_columns(Ca, la, Cr, lr))
    s = np.zeros_like(d)
    if Ca != 0.0:
        s = s + (Ca / la) * decay_slope(d, la, p)
    if Cr != 0.0:
        s = s - (Cr / lr) * decay_slope(d, lr, p)
    return s


def exponential_only(sources, where: str) -> None:
    """Refuse a source of another profile than the paper's exponential (p != 1): the compiled loops
    of varp run eq 4's exponentials only."""
    for s in sources:
        if s.p != 1.0:
            raise ValueError(f"{where}: a source with profile exponent p = {s.p!r} (the paper's is 1); the "
                             "compiled loops run the exponential profile only: use the model's simulate")


def _points(points, sources) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    dim = len(sources[0].position) if sources else pts.shape[-1]
    if pts.shape[-1] != dim:
        raise ValueError(f"points must have {dim} components on their last axis, got shape {pts.shape}")
    return pts


def potential(sources: Sequence[Source], points) -> np.ndarray:
    """Total potential V at `points` (shape (..., k)) in Euclidean space: the sum of eq 4 over sources.

    Vectorised over any leading shape, for surface plots:

    >>> X, Y = np.meshgrid(np.linspace(0, 1, 3), np.linspace(0, 1, 3))
    >>> potential([Source((0.0, 0.0), Ca=1.0)], np.stack([X, Y], axis=-1)).shape
    (3, 3)
    """
    sources = check_sources(sources)
    pts = _points(points, sources)
    total = np.zeros(pts.shape[:-1])
    for s in sources:
        total = total + profile(_distance(pts, s.position), s.Ca, s.la, s.Cr, s.lr, s.p)
    return total


def _distance(pts: np.ndarray, q) -> np.ndarray:
    """|z - q| for every point z of `pts` (shape (..., k)): `np.linalg.norm(pts - q, axis=-1)`, in
    the plane as sqrt(dx dx + dy dy), the same sum of the same squares without the (..., 2) array
    of squares and its reduction (so the same numbers, bit for bit;
    tests/test_lazy_metrics.py::test_planar_distance_is_numpys_norm_bit_for_bit)."""
    if pts.shape[-1] != 2:
        return np.linalg.norm(pts - np.asarray(q), axis=-1)
    dx = pts[..., 0] - q[0]
    dy = pts[..., 1] - q[1]
    return np.sqrt(dx * dx + dy * dy)


def gradient(sources: Sequence[Source], points) -> np.ndarray:
    """Euclidean gradient of V (eq 7): sum_j dV/dd(d_j) (z - q_j) / d_j, shape like `points`.

    V has a cusp at each source, where the direction (z - q_j)/d_j is undefined; by symmetry a source
    at distance exactly 0 contributes nothing (the mean of its one-sided gradients).
    """
    sources = check_sources(sources)
    pts = _points(points, sources)
    grad = np.zeros(pts.shape)
    for s in sources:
        diff = pts - np.asarray(s.position)
        d = np.linalg.norm(diff, axis=-1)
        slope = profile_slope(d, s.Ca, s.la, s.Cr, s.lr, s.p)
        with np.errstate(invalid="ignore", divide="ignore"):
            factor = np.where(d > 0.0, slope / np.where(d > 0.0, d, 1.0), 0.0)
        grad = grad + factor[..., None] * diff
    return grad


def planar_terms(sources: Sequence[Source]) -> tuple:
    """Sources flattened for the scalar fast path: ((q_x, q_y, (k_a, l_a, k_r, l_r)), ...), the
    coefficients of `slope_columns` as floats; a source of another profile (p != 1) carries its
    exponent last: (q_x, q_y, coefficients, p).

    >>> planar_terms([Source((5.0, 6.0), Cr=3.0, lr=0.5)])
    ((5.0, 6.0, (0.0, 1.0, -6.0, 0.5)),)
    """
    sources = check_sources(sources, dim=2)
    return tuple((s.position[0], s.position[1], tuple(float(c) for c in slope_columns(s.Ca, s.la, s.Cr, s.lr)))
                 + ((s.p,) if s.p != 1.0 else ()) for s in sources)


def planar_gradient(terms: tuple, x: float, y: float) -> tuple[float, float]:
    """grad V at (x, y) in the plane (eq 7), scalar `math` version of `gradient` for the step loops.

    `terms` comes from `planar_terms`. A plain loop over a handful of sources is ten times faster in
    `math` than numpy on tiny arrays; `tests/test_potentials.py` checks it against `gradient`.
    """
    gx = 0.0
    gy = 0.0
    for term in terms:
        qx, qy, (k_a, l_a, k_r, l_r) = term[:3]
        dx = x - qx
        dy = y - qy
        d = math.sqrt(dx * dx + dy * dy)
        if d == 0.0:
            continue
        if len(term) == 3:                      # the paper's exponential
            s = slope(d, k_a, l_a, k_r, l_r)
        else:                                   # another exponent p (section 2.1's other forms)
            s = k_a * float(shape_slope(d / l_a, term[3])) + k_r * float(shape_slope(d / l_r, term[3]))
        f = s / d
        gx += f * dx
        gy += f * dy
    return gx, gy
