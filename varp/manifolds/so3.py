"""The rotation group SO(3) with its bi-invariant metric, as a manifold of the protocol (paper, section 4.1).

A point is a rotation matrix R stored flattened row-major as a 9-vector (so `Source(tuple(R.ravel()))`
and the trajectory table x1..x9, v1..v9 work unchanged); a tangent vector at R is R w^ (w^ the skew
matrix of w in R^3), flattened too. With the metric <U, V>_R = 1/2 tr(U^T V), |R w^|_R = |w|, and

    exp_R(V)    = R expm(R^T V),   expm(w^) = I + sinc(t) w^ + (1/2) sinc^2(t/2) w^ w^,  t = |w|  (Rodrigues)
    log_R(Q)    = R log(R^T Q),    log(M) = t u^, t = atan2(|vee(skew M)|, (tr M - 1)/2), u its axis
    d(R, Q)     = t, the rotation angle of R^T Q = |log_R(Q)|_R                              (eq 33)
    P^{R->Q}(V) = R E (R^T V) E,   E = expm(A/2),  A = log(R^T Q)
    project(R, Z) = R skew(R^T Z),  skew(M) = (M - M^T)/2.

Near t = pi the axis u is read from the symmetric part of M (where the skew part vanishes); at t = pi
(the cut locus) log and P are not unique and are refused.

>>> G = SO3()
>>> I = np.eye(3).ravel()
>>> Q = G.exp(I, hat([0.0, 0.0, np.pi / 2]).ravel())           # a quarter turn about z
>>> np.allclose(Q.reshape(3, 3), [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
True
>>> round(float(G.dist(I, Q)), 12) == round(np.pi / 2, 12)
True
>>> np.allclose(vee(G.log(I, Q).reshape(3, 3)), [0.0, 0.0, np.pi / 2])
True
"""

from __future__ import annotations

import math

import numpy as np

from ..checks import finite_array, positive
from .base import Manifold, finite_points

_I3 = np.eye(3)
_EPS = float(np.finfo(float).eps)


def hat(w) -> np.ndarray:
    """The skew matrix w^ of w in R^3 (shape (..., 3) -> (..., 3, 3)), with w^ a = w x a.

    >>> hat([1.0, 2.0, 3.0]).tolist()
    [[0.0, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.0, 0.0]]
    >>> (hat([1.0, 2.0, 3.0]) @ [0.0, 0.0, 1.0]).tolist()      # (1, 2, 3) x (0, 0, 1)
    [2.0, -1.0, 0.0]
    >>> hat(np.zeros((4, 3))).shape
    (4, 3, 3)
    """
    w = np.asarray(w, dtype=float)
    if w.size == 3 and w.shape[-1:] == (3,):   # one vector (the step loops): the same entries, without nine array writes
        w1, w2, w3 = w.ravel().tolist()
        return np.array([[0.0, -w3, w2], [w3, 0.0, -w1], [-w2, w1, 0.0]]).reshape(w.shape[:-1] + (3, 3))
    K = np.zeros(w.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return K


def vee(A) -> np.ndarray:
    """The vector w of the skew part (A - A^T)/2 of A (shape (..., 3, 3) -> (..., 3)); vee(hat(w)) = w.

    >>> vee(hat([1.0, 2.0, 3.0])).tolist()
    [1.0, 2.0, 3.0]
    >>> vee([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]).tolist()    # of the skew part alone
    [1.0, -2.0, 1.0]
    """
    A = np.asarray(A, dtype=float)
    if A.size == 9 and A.shape[-2:] == (3, 3):   # one matrix: the same differences, in floats
        (a11, a12, a13), (a21, a22, a23), (a31, a32, a33) = A.reshape(3, 3).tolist()
        return np.array([0.5 * (a32 - a23), 0.5 * (a13 - a31), 0.5 * (a21 - a12)]).reshape(A.shape[:-2] + (3,))
    w = np.empty(A.shape[:-2] + (3,))
    w[..., 0] = 0.5 * (A[..., 2, 1] - A[..., 1, 2])
    w[..., 1] = 0.5 * (A[..., 0, 2] - A[..., 2, 0])
    w[..., 2] = 0.5 * (A[..., 1, 0] - A[..., 0, 1])
    return w


def _mat(x):
    return x.reshape(x.shape[:-1] + (3, 3))


def _flat(M):
    return M.reshape(M.shape[:-2] + (9,))


def _T(M):
    return np.swapaxes(M, -1, -2)


def expm_so3(w) -> np.ndarray:
    """Rodrigues' formula expm(w^) = I + sinc(t) w^ + (1/2) sinc^2(t/2) w^ w^, t = |w|, exact at t = 0.

    >>> np.round(expm_so3([np.pi / 3, 0.0, 0.0]), 6).tolist()      # a sixth of a turn about x
    [[1.0, 0.0, 0.0], [0.0, 0.5, -0.866025], [0.0, 0.866025, 0.5]]
    >>> expm_so3(np.zeros((2, 3))).shape, expm_so3([0.0, 0.0, 0.0]).tolist() == np.eye(3).tolist()
    ((2, 3, 3), True)
    """
    w = np.asarray(w, dtype=float)
    if w.size == 3 and w.shape[-1:] == (3,):   # one vector: t and the two sincs as floats, the same operations
        w1, w2, w3 = w.ravel().tolist()
        t = math.sqrt(w1 * w1 + w2 * w2 + w3 * w3)
        K = hat(w)
        return _I3 + _sinc(t / np.pi) * K + (0.5 * _sinc(t / (2.0 * np.pi)) ** 2) * (K @ K)
    t = np.sqrt((w * w).sum(axis=-1))[..., None, None]
    K = hat(w)
    return _I3 + np.sinc(t / np.pi) * K + (0.5 * np.sinc(t / (2.0 * np.pi)) ** 2) * (K @ K)


def _sinc(x: float):
    """numpy.sinc of one float, without its array set-up: sin(pi x)/(pi x), with pi x = 0 replaced
    by the machine epsilon as numpy does (so sin(y)/y = 1)."""
    y = np.pi * x
    if y == 0.0:
        y = _EPS
    return np.sin(y) / y


def angle_axis(M):
    """(t, w) of the rotation M: its angle t = atan2(sin, cos) in [0, pi] and w = log(M) as a vector.

    sin t = |vee(M)|, cos t = (tr M - 1)/2. For cos t >= 0, w = (t / sin t) vee(M) (-> vee(M) as t -> 0);
    for cos t < 0 the axis u comes from the symmetric part, u u^T = (sym M - cos t I)/(1 - cos t), its
    sign from vee(M) = sin t u, so no division by the vanishing sin t near pi.

    >>> t, w = angle_axis(np.stack([expm_so3([0.0, 3.0, 0.0]), expm_so3([0.1, 0.0, 0.0])]))
    >>> np.round(t, 12).tolist(), np.round(w, 12).tolist()      # 3 rad: its axis from the symmetric part
    ([3.0, 0.1], [[0.0, 3.0, 0.0], [0.1, 0.0, 0.0]])
    """
    shape = np.shape(M)
    if shape == (3, 3):     # one rotation (the step loops' case): in floats, the same operations
        return _angle_axis_one(np.asarray(M, dtype=float).tolist())
    if shape[-2:] == (3, 3) and math.prod(shape[:-2]) == 1:
        t, w = _angle_axis_one(np.asarray(M, dtype=float).reshape(3, 3).tolist())
        return np.full(shape[:-2], t), w.reshape(shape[:-2] + (3,))
    a = vee(M)
    s = np.sqrt((a * a).sum(axis=-1))
    c = 0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0)
    t = np.arctan2(s, c)
    w_near0 = np.where(s > 0.0, t / np.where(s > 0.0, s, 1.0), 1.0)[..., None] * a
    far = c < 0.0
    if not far.any():   # no rotation past a quarter turn: the symmetric part is not needed
        return t, w_near0
    B = (0.5 * (M + _T(M)) - c[..., None, None] * _I3) / np.maximum(1.0 - c, 1.0)[..., None, None]
    diag = np.diagonal(B, axis1=-2, axis2=-1)
    i = np.argmax(diag, axis=-1)[..., None]
    col = np.take_along_axis(B, i[..., None, :], axis=-1)[..., 0]          # B[..., :, i] = u_i u
    u = col / np.sqrt(np.maximum(np.take_along_axis(diag, i, axis=-1), 1e-300))
    sign = np.where((u * a).sum(axis=-1) < 0.0, -1.0, 1.0)
    w_nearpi = (sign * t)[..., None] * u
    return t, np.where(far[..., None], w_nearpi, w_near0)


def _angle_axis_one(m: list):
    """`angle_axis` of one rotation given as rows of floats: each number is computed by the same
    operations, in the same order, as the array code computes it, so the result is the same to the
    last bit (tests/test_so3.py), without the array set-up that dominates the cost of a 3x3."""
    (m11, m12, m13), (m21, m22, m23), (m31, m32, m33) = m
    a = (0.5 * (m32 - m23), 0.5 * (m13 - m31), 0.5 * (m21 - m12))
    s = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    c = 0.5 * (m11 + m22 + m33 - 1.0)
    t = np.arctan2(s, c)
    if not c < 0.0:
        f = t / s if s > 0.0 else 1.0
        return t, np.array([f * a[0], f * a[1], f * a[2]])
    den = max(1.0 - c, 1.0)
    B = [[(0.5 * (m[i][j] + m[j][i]) - c * (1.0 if i == j else 0.0)) / den for j in range(3)] for i in range(3)]
    k = 0                   # the first largest diagonal entry, as numpy's argmax
    for j in (1, 2):
        if B[j][j] > B[k][k]:
            k = j
    r = math.sqrt(max(B[k][k], 1e-300))
    u = (B[0][k] / r, B[1][k] / r, B[2][k] / r)
    st = (-1.0 if u[0] * a[0] + u[1] * a[1] + u[2] * a[2] < 0.0 else 1.0) * t
    return t, np.array([st * u[0], st * u[1], st * u[2]])


def _transported(R, w, v):
    """P^{R->Q}(V) = R E (R^T V) E, E = expm(w/2), with w = log(R^T Q) as a rotation vector."""
    E = expm_so3(0.5 * w)
    W = hat(vee(_T(R) @ _mat(v)))       # R^T V, its rounding off the skew matrices dropped
    return _flat(R @ E @ W @ E)


def _is_rotation(r: list, tol: float) -> bool:
    """Whether the 9 floats r (R row-major) pass `SO3`'s point check: max |R^T R - I| <= tol and
    |det R - 1| <= tol. Plain float arithmetic: a step loop checks one point many times per step,
    and numpy's overhead on a 3x3 is most of the check's cost (a point that fails is looked at
    again by the array code, which names what is wrong)."""
    for i in range(3):
        for j in range(i, 3):
            g = r[i] * r[j] + r[3 + i] * r[3 + j] + r[6 + i] * r[6 + j]   # (R^T R)_ij
            if not abs(g - (1.0 if i == j else 0.0)) <= tol:
                return False
    det = (r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6])
           + r[2] * (r[3] * r[7] - r[4] * r[6]))
    return abs(det - 1.0) <= tol


def _is_tangent(r: list, v: list, tol: float) -> bool:
    """Whether V (9 floats) passes `SO3`'s tangent check at R (9 floats): the symmetric part of
    R^T V at most tol max(1, |V|), in plain floats (as `_is_rotation`)."""
    W = [r[i] * v[j] + r[3 + i] * v[3 + j] + r[6 + i] * v[6 + j] for i in range(3) for j in range(3)]
    off = max(abs(W[3 * i + j] + W[3 * j + i]) for i in range(3) for j in range(i, 3)) * 0.5
    return off / max(1.0, (0.5 * sum(a * a for a in v)) ** 0.5) <= tol


class SO3(Manifold):
    """SO(3) = {R in R^{3x3} : R^T R = I, det R = +1}, points flattened to 9-vectors (section 4.1).

    Parameters
    ----------
    point_tol : float
        A point is a rotation when max |R^T R - I| <= point_tol and |det R - 1| <= point_tol; a vector
        V is tangent at R when the symmetric part of R^T V is below point_tol (relative to |V| > 1).
    cut_tol : float
        log and transport refuse a pair R, Q whose relative rotation R^T Q turns by more than
        pi - cut_tol: at pi (the cut locus) the geodesic, hence log and P, is not unique.

    >>> G = SO3()
    >>> I = np.eye(3).ravel()
    >>> V = hat([0.1, 0.2, 0.3]).ravel()
    >>> np.allclose(G.transport(I, I, V), V), round(float(G.norm(I, V) ** 2), 12)
    (True, 0.14)
    """

    dim = 3
    ambient_dim = 9

    def __init__(self, point_tol: float = 1e-9, cut_tol: float = 1e-9):
        self.point_tol = positive("point_tol", point_tol)
        self.cut_tol = positive("cut_tol", cut_tol)

    def __repr__(self) -> str:
        return "SO3()"

    def __eq__(self, other) -> bool:
        return isinstance(other, SO3)

    def __hash__(self) -> int:
        return hash("SO3")

    # ---- checks --------------------------------------------------------------------------------
    def _not_rotation(self, where: str, x) -> str | None:
        """Why the flattened points x (..., 9) are not all rotations, or None."""
        if x.size == 9 and _is_rotation(x.ravel().tolist(), self.point_tol):
            return None     # one point (the step loops' case), checked in floats
        M = _mat(x)
        orth = np.abs(_T(M) @ M - _I3).max(axis=(-2, -1))
        det = np.linalg.det(M)
        bad = (orth > self.point_tol) | (np.abs(det - 1.0) > self.point_tol)
        if not bad.any():
            return None
        i = np.unravel_index(int(np.argmax(bad)), bad.shape) if bad.ndim else ()
        xi = x[i].reshape(3, 3).tolist()
        if orth[i] > self.point_tol:
            return (f"{where} = {xi!r} is not a rotation: max |R^T R - I| = {float(orth[i]):.3g}, "
                    f"more than {self.point_tol:g}")
        return (f"{where} = {xi!r} is not a rotation: its determinant is {float(det[i]):.12g}, not +1 "
                f"to within {self.point_tol:g}" + (" (a reflection)" if det[i] < 0.0 else ""))

    def check_point(self, name: str, x) -> np.ndarray:
        """`x` flattened to (..., 9) if it is a rotation (9-vectors or 3x3 matrices), else ValueError.

        >>> SO3().check_point("R", np.stack([np.eye(3), np.eye(3)])).shape
        (2, 9)
        >>> SO3().check_point("R", np.diag([1.0, 1.0, -1.0]))
        Traceback (most recent call last):
        ...
        ValueError: R = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] is not a rotation: its determinant is -1, not +1 to within 1e-09 (a reflection)
        """
        x = finite_array(name, x)
        if x.ndim >= 2 and x.shape[-2:] == (3, 3):
            x = _flat(x)
        if x.ndim == 0 or x.shape[-1] != 9:
            raise ValueError(f"{name} must be a rotation matrix, 3x3 or flattened to 9 numbers, "
                             f"got shape {x.shape}")
        why = self._not_rotation(name, x)
        if why:
            raise ValueError(why)
        return x

    def _on(self, verb: str, name: str, x) -> np.ndarray:
        x = finite_points(self, verb, name, x)
        why = self._not_rotation(f"{self!r}.{verb}: {name}", x)
        if why:
            raise ValueError(why)
        return x

    def _tangent_at(self, verb: str, name: str, x, v) -> np.ndarray:
        """`v` as floats, if R^T V is skew at every point (its symmetric part <= point_tol max(1, |V|))."""
        v = finite_points(self, verb, name, v)
        if x.shape == v.shape == (9,) and _is_tangent(x.tolist(), v.tolist(), self.point_tol):
            return v        # one vector at one point, checked in floats
        W = _T(_mat(x)) @ _mat(v)
        off = np.abs(W + _T(W)).max(axis=(-2, -1)) * 0.5
        ratio = off / np.maximum(1.0, np.sqrt(0.5 * (v * v).sum(axis=-1)))
        if (ratio > self.point_tol).any():
            i = np.unravel_index(int(np.argmax(ratio)), ratio.shape) if ratio.ndim else ()
            vi = np.broadcast_to(v, ratio.shape + (9,))[i]
            raise ValueError(f"{self!r}.{verb}: {name} = {vi.tolist()!r} is not tangent at x: R^T V has a "
                             f"symmetric part of {float(off[i]):.3g}, more than {self.point_tol:g}")
        return v

    def _refuse_cut_locus(self, verb: str, x, y):
        """(t, w) of R^T Q (`angle_axis`), refusing a pair at the cut locus, t > pi - cut_tol, naming
        the points; the face then hands w to its kernel's formula."""
        t, w = angle_axis(_T(_mat(x)) @ _mat(y))
        near = np.pi - t
        if (near < self.cut_tol).any():
            i = np.unravel_index(int(np.argmin(near)), near.shape) if near.ndim else ()
            shape = np.broadcast_shapes(np.shape(x), np.shape(y))
            xi, yi = np.broadcast_to(x, shape)[i], np.broadcast_to(y, shape)[i]
            raise ValueError(f"{self!r}.{verb} is undefined at the cut locus: x = {xi.tolist()!r} and "
                             f"y = {yi.tolist()!r} differ by a rotation of {float(t[i])!r} rad, within "
                             f"{self.cut_tol:g} of pi, so the geodesic joining them is not unique")
        return t, w

    # ---- the metric ------------------------------------------------------------------------------
    def inner(self, x, u, v):
        """<U, V>_R = 1/2 tr(U^T V), half the dot product of the flattened vectors (bi-invariant).

        >>> I = np.eye(3).ravel()
        >>> float(SO3().inner(I, hat([1.0, 0.0, 0.0]).ravel(), hat([1.0, 2.0, 2.0]).ravel()))    # = w_U . w_V
        1.0
        """
        return 0.5 * (np.asarray(u, dtype=float) * np.asarray(v, dtype=float)).sum(axis=-1)

    def norm(self, x, v):
        """|V|_R = sqrt(1/2 tr(V^T V)) = |w| for V = R w^.

        >>> float(SO3().norm(np.eye(3).ravel(), hat([1.0, 2.0, 2.0]).ravel()))
        3.0
        """
        return np.sqrt(self.inner(x, v, v))

    # ---- the verbs of section 4.1 ---------------------------------------------------------------
    def exp(self, x, v):
        """exp_R(V) = R expm(R^T V), by Rodrigues' formula with sinc forms (exact at V = 0).

        >>> G, I = SO3(), np.eye(3).ravel()
        >>> X = G.exp(I, hat([0.3, 0.4, 0.0]).ravel())
        >>> round(float(G.dist(I, X)), 12), G.exp(X, np.zeros(9)).tolist() == X.tolist()
        (0.5, True)
        >>> G.exp(I, I)
        Traceback (most recent call last):
        ...
        ValueError: SO3().exp: v = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] is not tangent at x: R^T V has a symmetric part of 1, more than 1e-09
        """
        x = self._on("exp", "x", x)
        return self.exp_kernel(x, self._tangent_at("exp", "v", x, v))

    def log(self, x, y):
        """log_R(Q) = R log(R^T Q), |log_R(Q)|_R = d(R, Q) (eq 33); refused at the cut locus (angle pi).

        >>> G, I = SO3(), np.eye(3).ravel()
        >>> np.round(vee(G.log(I, G.exp(I, hat([0.3, 0.4, 0.0]).ravel())).reshape(3, 3)), 12).tolist()
        [0.3, 0.4, 0.0]
        >>> G.log(I, np.diag([1.0, -1.0, -1.0]).ravel())        # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: SO3().log is undefined at the cut locus: ... differ by a rotation of 3.141592653589793 rad, ...
        """
        x = self._on("log", "x", x)
        y = self._on("log", "y", y)
        _, w = self._refuse_cut_locus("log", x, y)
        return _flat(_mat(x) @ hat(w))

    def dist(self, x, y):
        """d(R, Q) = angle of R^T Q = atan2(|vee(R^T Q)|, (tr(R^T Q) - 1)/2) in [0, pi] (eq 33).

        >>> G, I = SO3(), np.eye(3).ravel()
        >>> Q = np.stack([I, np.diag([1.0, -1.0, -1.0]).ravel(), G.exp(I, hat([0.3, 0.4, 0.0]).ravel())])
        >>> np.round(G.dist(I, Q), 12).tolist()                    # the half turn is at distance pi
        [0.0, 3.14159265359, 0.5]
        """
        return self.dist_kernel(self._on("dist", "x", x), self._on("dist", "y", y))

    def transport(self, x, y, v):
        """P^{R->Q}(V) = R E (R^T V) E, E = expm(A/2), A = log(R^T Q): the Levi-Civita transport of the
        bi-invariant metric along the geodesic R expm(s A), s in [0, 1]; refused at the cut locus.

        >>> G, I = SO3(), np.eye(3).ravel()
        >>> A = hat([0.0, 0.0, np.pi / 2]).ravel()                 # the geodesic's velocity at I
        >>> Q = G.exp(I, A)
        >>> np.allclose(G.transport(I, Q, A), -G.log(Q, I))       # is still its velocity at Q
        True
        >>> P = G.transport(I, Q, hat([1.0, 0.0, 0.0]).ravel())
        >>> np.round(P.reshape(3, 3), 6).tolist(), round(float(G.norm(Q, P)), 12)
        ([[0.0, 0.0, 0.707107], [0.0, 0.0, -0.707107], [0.707107, 0.707107, 0.0]], 1.0)
        """
        x = self._on("transport", "x", x)
        y = self._on("transport", "y", y)
        v = self._tangent_at("transport", "v", x, v)
        _, w = self._refuse_cut_locus("transport", x, y)
        return _transported(_mat(x), w, v)

    # ---- the kernels: the same formulas unchecked, points and vectors (..., 9) broadcast -----------
    def exp_kernel(self, x, v):
        """exp_R(V) = R expm(R^T V) (Rodrigues), unchecked: x (..., 9) rotations, v (..., 9) tangent.

        >>> np.round(SO3().exp_kernel(np.eye(3).ravel(), hat([0.0, 0.0, np.pi / 2]).ravel()), 12).reshape(3, 3)[0].tolist()
        [0.0, -1.0, 0.0]
        """
        R = _mat(x)
        return _flat(R @ expm_so3(vee(_T(R) @ _mat(v))))

    def log_kernel(self, x, y):
        """log_R(Q) = R log(R^T Q), unchecked: x, y (..., 9) rotations off each other's cut locus.

        >>> np.round(vee(SO3().log_kernel(np.eye(3).ravel(), expm_so3([0.0, 0.3, 0.4]).ravel()).reshape(3, 3)), 12).tolist()
        [0.0, 0.3, 0.4]
        """
        _, w = angle_axis(_T(_mat(x)) @ _mat(y))
        return _flat(_mat(x) @ hat(w))          # the face: the same, w from its cut-locus check

    def dist_kernel(self, x, y):
        """d(R, Q) = the angle of R^T Q in [0, pi] (eq 33), unchecked: x, y (..., 9); shape (...).

        >>> round(float(SO3().dist_kernel(np.eye(3).ravel(), np.diag([1.0, -1.0, -1.0]).ravel())), 12)
        3.14159265359
        """
        return angle_axis(_T(_mat(x)) @ _mat(y))[0]

    def transport_kernel(self, x, y, v):
        """P^{R->Q}(V) = R E (R^T V) E, E = expm(log(R^T Q)/2), unchecked: x, y (..., 9) off each
        other's cut locus, v (..., 9) tangent at x.

        >>> I = np.eye(3).ravel()
        >>> SO3().transport_kernel(I, I, hat([1.0, 0.0, 0.0]).ravel()).tolist() == hat([1.0, 0.0, 0.0]).ravel().tolist()
        True
        """
        R = _mat(x)
        _, w = angle_axis(_T(R) @ _mat(y))
        return _transported(R, w, v)

    def project(self, x, w):
        """R skew(R^T Z), skew(M) = (M - M^T)/2: the orthogonal projection of Z onto T_R SO(3).

        >>> G, I = SO3(), np.eye(3).ravel()
        >>> vee(G.project(I, np.arange(9.0)).reshape(3, 3)).tolist()
        [1.0, -2.0, 1.0]
        >>> V = hat([0.1, 0.2, 0.3]).ravel()
        >>> G.project(I, V).tolist() == V.tolist()                  # a tangent vector is kept
        True
        """
        x = self._on("project", "x", x)
        w = finite_points(self, "project", "w", w)
        R = _mat(x)
        W = _T(R) @ _mat(w)
        return _flat(R @ (0.5 * (W - _T(W))))
