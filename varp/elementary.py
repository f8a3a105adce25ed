"""exp, sin and cos written in IEEE 754's basic operations only, so that a run is the same bits on every
CPU and in the browser.

The Kelly robot's orbit after arrival (Figs 2, 11, the doorway) amplifies a difference in the last bit
of one exp, sin or cos into a different orbit within a few hundred seconds. The C library's functions
are not the same everywhere: glibc picks its exp, sin and cos at run time by the CPU (with fused
multiply-adds or without), and a browser has others (on this machine Chromium's differ from glibc's
on 9.6 % of exp's arguments and 3.3 % of sin's and cos's). So varp's loops of eqs 5, 7, 22-23 and 42
call these three instead (and `cos_sin`, both of one argument reduced once). Each is written in +, -,
*, /, floor, fmod and exact scalings by powers of two, which IEEE 754 defines to the bit; numba compiles
this very source (no fast-math, so nothing is fused or reordered), Python runs the same source with
NUMBA_DISABLE_JIT=1 (tests/test_elementary.py compares the two), and `varp/web/static/explorer.js`
restates it line for line (pinned bit for bit in Chromium by tests/browser/test_explorer.py).

    exp(x) = 2^m 2^(j/32) e^r,   k = 32 m + j = floor(32 x / ln 2 + 1/2),   r = x - k ln(2)/32,
             |r| <= ln(2)/64 + ..., 2^(j/32) from a table of 32 (each in two doubles), e^r - 1 by
             its Taylor polynomial to r^6 (the next term is under 4e-18 of it)
    sin, cos: x = k pi/2 + r, |r| <= pi/4 + ..., then sin r or cos r by their Taylor polynomials to
             r^19 and r^20 (the next terms are under 2e-22), signs and roles by k mod 4

The reductions subtract k ln(2)/32 and k pi/2 in parts (Cody and Waite): the leading parts have 37 and
30 significant bits, so k times them is exact for every k the arguments give (|k| < 2^16 for exp, below
2^22 for sin and cos), and so is the first subtraction (Sterbenz).
A sin or cos argument of 2^22 or more in magnitude (some 670,000 turns) is first reduced by C's fmod
with the double nearest 2 pi, which is exact but adds the double's own error: under |x| 4e-17 rad,
below half the argument's last bit. Accuracy against the C library (tests/test_elementary.py): exp
within 1 ulp; sin and cos within 2 ulp for |x| < 2^22 (1 ulp on 99.9 % of the arguments), but for x
next to a multiple of pi/2, where the result is tiny and pi/2's 113 bits leave an error under 1e-27
(thousands of the result's ulps, searched for by a referee; the C library is exact there).

>>> exp(0.0), cos(0.0), sin(-0.0)
(1.0, 1.0, -0.0)
>>> exp(1.0) == math.e, (sin(1e5) - math.sin(1e5)) / math.ulp(math.sin(1e5))
(True, -1.0)
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext

import numpy as np
from numba import njit

#: e^x = 2^(k/EXP_N) e^r: EXP_N / ln 2, and ln(2) / EXP_N in two parts, the first with 37 significant
#: bits (k LN2_N_HI is exact for |k| < 2^16, and exp's k stays under 34,400), the second the next 53.
EXP_N = 32
INV_LN2_N = float.fromhex("0x1.71547652b82fep+5")
LN2_N_HI = float.fromhex("0x1.62e42fefa0000p-6")
LN2_N_LO = float.fromhex("0x1.cf79abc9e3b3ap-45")


def _powers_of_two_over_n():
    """2^(j/EXP_N), j = 0 .. EXP_N - 1, each as the double nearest it and the double nearest what is
    left (decimal arithmetic to 60 digits, the same on every machine)."""
    with localcontext() as ctx:
        ctx.prec = 60
        ln2 = Decimal(2).ln()
        values = [(ln2 * j / EXP_N).exp() for j in range(EXP_N)]
        return tuple(float(v) for v in values), tuple(float(v - Decimal(float(v))) for v in values)


EXP_T_HI, EXP_T_LO = _powers_of_two_over_n()
#: Above EXP_OVER, e^x is beyond the largest double; below EXP_UNDER it rounds to 0.
EXP_OVER = 709.782712893384
EXP_UNDER = -745.1332191019412
#: pi/2 in three parts of 30, 30 and 53 significant bits (113 in all); 2/pi; the double nearest 2 pi.
PIO2_1 = float.fromhex("0x1.921fb54000000p+0")
PIO2_2 = float.fromhex("0x1.10b4611800000p-30")
PIO2_3 = float.fromhex("0x1.313198a2e0370p-61")
TWO_OVER_PI = float.fromhex("0x1.45f306dc9c883p-1")
TWO_PI = float.fromhex("0x1.921fb54442d18p+2")
#: From this magnitude on, a sin or cos argument is first reduced by fmod(x, TWO_PI).
REDUCE_BY_FMOD = 2.0 ** 22
#: Taylor's coefficients 1/n!, each the double nearest (an exact factorial divided into 1.0): e^r - 1's
#: from n = 2 to 6, sin's odd ones from 3 to 19 and cos's even ones from 2 to 20, signed.
EXP_TAYLOR = tuple(1.0 / math.factorial(n) for n in range(2, 7))
SIN_TAYLOR = tuple((-1.0) ** j / math.factorial(2 * j + 1) for j in range(1, 10))
COS_TAYLOR = tuple((-1.0) ** j / math.factorial(2 * j) for j in range(1, 11))
#: 2^j for -1074 <= j <= 1023, exactly: POW2[POW2_AT + j] (a table, not math.ldexp: a third as long an exp).
POW2_AT = 1074
POW2 = np.array([math.ldexp(1.0, j) for j in range(-POW2_AT, 1024)])


@njit(cache=True, nogil=True)
def exp(x):
    """e^x in basic operations (see the module): within 1 ulp of the C library's and the same bits
    everywhere. NaN for NaN, inf above EXP_OVER, 0 below EXP_UNDER."""
    if x != x:
        return x
    if x > EXP_OVER:
        return math.inf
    if x < EXP_UNDER:
        return 0.0
    k = math.floor(x * INV_LN2_N + 0.5)
    r = (x - k * LN2_N_HI) - k * LN2_N_LO
    q = r + r * r * _horner(EXP_TAYLOR, r)      # e^r - 1 = r + r^2 (1/2! + r (1/3! + ...)), |r| <= ln(2)/64 + ...
    j = k & (EXP_N - 1)
    m = (k - j) // EXP_N               # k = 32 m + j
    p = EXP_T_HI[j] + (EXP_T_LO[j] + EXP_T_HI[j] * q)      # 2^(j/32) e^r, in [0.98, 2.03]
    if -1022 <= m <= 1023:             # 2^m a normal double: p 2^m rounds once at most (only below 2^-1022)
        return p * POW2[POW2_AT + m]
    half = m // 2                      # else 2^m in two normal halves: the second product rounds once
    return p * POW2[POW2_AT + half] * POW2[POW2_AT + m - half]


@njit(cache=True, nogil=True)
def _quadrant(x):
    """x = k pi/2 + r: (k mod 4, r), for a finite x."""
    if abs(x) >= REDUCE_BY_FMOD:
        x = np.fmod(x, TWO_PI)          # C's fmod: exact (numba has no math.fmod)
    k = math.floor(x * TWO_OVER_PI + 0.5)
    r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3
    return k & 3, r


@njit(cache=True, nogil=True)
def _horner(c, z):
    """c[0] + z (c[1] + z (c[2] + ...)), innermost first: the one polynomial loop of exp, sin and cos."""
    p = c[len(c) - 1]
    for j in range(len(c) - 2, -1, -1):
        p = p * z + c[j]
    return p


@njit(cache=True, nogil=True)
def _sin_r(r):
    """sin r for |r| <= pi/4 (a little more after rounding): r + r^3 (-1/3! + r^2 (1/5! - ...))."""
    r2 = r * r
    return r + r * r2 * _horner(SIN_TAYLOR, r2)


@njit(cache=True, nogil=True)
def _cos_r(r):
    """cos r for |r| <= pi/4 (a little more after rounding): 1 + r^2 (-1/2! + r^2 (1/4! - ...))."""
    r2 = r * r
    return 1.0 + r2 * _horner(COS_TAYLOR, r2)


@njit(cache=True, nogil=True)
def cos_sin(x):
    """(cos x, sin x), the argument reduced once (the robot's heading in every step of eqs 5, 20-23);
    `sin` and `cos` are its halves."""
    if not abs(x) < math.inf:
        return x - x, x - x
    if x == 0.0:                       # sin(+-0) = +-0, its sign kept
        return 1.0, x
    q, r = _quadrant(x)
    c = _cos_r(r)
    s = _sin_r(r)
    if q == 0:
        return c, s
    if q == 1:
        return -s, c
    if q == 2:
        return -c, -s
    return s, -c


@njit(cache=True, nogil=True)
def sin(x):
    """sin x in basic operations (see the module): within 2 ulp of the C library's for |x| < 2^22 (or
    1e-27 next to a zero) and the same bits everywhere; -0 for -0, NaN for an infinite or NaN x."""
    return cos_sin(x)[1]


@njit(cache=True, nogil=True)
def cos(x):
    """cos x in basic operations (see the module): within 2 ulp of the C library's for |x| < 2^22 (or
    1e-27 next to a zero) and the same bits everywhere. NaN for an infinite or NaN x."""
    return cos_sin(x)[0]
