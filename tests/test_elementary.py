"""varp.elementary: exp, sin and cos in IEEE 754's basic operations, as accurate as the module says
against the C library's, the compiled functions the same bits as the same source run by Python, the
constants what their names say. (tests/browser/test_explorer.py pins the web edition's twin to them.)"""

import math
import os
import subprocess
import sys
import zlib
from decimal import Decimal, getcontext
from pathlib import Path

import numpy as np
import pytest

from varp import elementary as E

ROOT = Path(__file__).resolve().parents[1]


def ulps(ours, ref):
    """|ours - ref| in units of the last place of ref."""
    return np.abs(ours - ref) / np.spacing(np.abs(ref))


def on(f, xs):
    return np.array([f(float(x)) for x in xs])


def rng(*key):
    """A generator of the test's own (its draws do not depend on which tests run before it)."""
    return np.random.default_rng([20261225, *(zlib.crc32(str(k).encode()) for k in key)])


def signed(xs, g):
    return xs * g.choice([-1.0, 1.0], len(xs))


def test_exp_is_within_one_ulp_of_the_c_librarys():
    g = rng("exp")
    xs = np.concatenate([g.uniform(-50.0, 5.0, 40000), g.uniform(-708.0, 709.7, 20000),
                         signed(10.0 ** g.uniform(-12, 0, 10000), g)])
    assert ulps(on(E.exp, xs), on(math.exp, xs)).max() <= 1.0


@pytest.mark.parametrize("name", ["sin", "cos"])
@pytest.mark.parametrize("low, high", [(0.0, 0.8), (0.8, 10.0), (10.0, 1e4), (1e4, 2.0 ** 22)])
def test_sin_and_cos_are_within_two_ulp_of_the_c_librarys_below_2_to_the_22(name, low, high):
    g = rng(name, low)
    xs = signed(g.uniform(low, high, 20000), g)
    u = ulps(on(getattr(E, name), xs), on(getattr(math, name), xs))
    assert u.max() <= 2.0
    assert np.mean(u <= 1.0) >= 0.998       # measured on 3 million: 99.915 % in the worst range


#: Doubles next to a multiple of pi/2 found by search (a referee's, against mpmath): the result is tiny and
#: the reduction's own error (k pi/2 carried to 113 bits) is many of its ulps, 3 to 14,646, but under
#: 1e-27 in absolute terms, as the module says. (name, x)
NEAR_ZEROS = [("cos", 45.553093477052), ("sin", 642615.9188844458), ("cos", 1698673.2849629424)]


@pytest.mark.parametrize("name, x", NEAR_ZEROS)
def test_next_to_a_zero_the_error_is_under_1e_27(name, x):
    ours, ref = getattr(E, name)(x), getattr(math, name)(x)
    assert abs(ref) < 1e-15 and abs(ours - ref) < 1e-27


@pytest.mark.parametrize("name", ["sin", "cos"])
def test_a_huge_argument_is_off_by_under_half_its_own_last_bit(name):
    """From 2^22 (the fmod by the double nearest 2 pi) to 5e16, beyond which half an ulp of x is over 2
    and the bound says nothing."""
    g = rng("huge", name)
    xs = signed(10.0 ** g.uniform(np.log10(2.0 ** 22), np.log10(5e16), 5000), g)
    err = np.abs(on(getattr(E, name), xs) - on(getattr(math, name), xs))
    assert np.all(err <= 0.5 * np.spacing(np.abs(xs)))
    assert np.all(err <= np.abs(xs) * 4e-17)
    assert err.max() > 1e-12                  # the fmod's error is there, and is measured


def test_the_edges_of_the_domains():
    assert math.isnan(E.exp(math.nan)) and E.exp(math.inf) == math.inf and E.exp(-math.inf) == 0.0
    assert E.exp(E.EXP_OVER) == math.exp(E.EXP_OVER) and E.exp(math.nextafter(E.EXP_OVER, 1e3)) == math.inf
    assert E.exp(-745.0) == math.exp(-745.0) == 5e-324 and E.exp(math.nextafter(E.EXP_UNDER, -1e3)) == 0.0
    assert E.exp(-740.0) == math.exp(-740.0)                                        # a subnormal, rounded once
    for x in (math.inf, -math.inf, math.nan):
        assert math.isnan(E.sin(x)) and math.isnan(E.cos(x))
    assert math.copysign(1.0, E.sin(-0.0)) == -1.0 and E.cos(-0.0) == 1.0 and E.exp(-0.0) == 1.0
    assert E.sin(1e-300) == 1e-300 and E.cos(1e-300) == 1.0


def test_the_compiled_functions_are_the_same_source_run_by_python_bit_for_bit():
    """numba compiles this very source; with NUMBA_DISABLE_JIT, Python runs it as written."""
    g = rng("python")
    xs = np.concatenate([signed(10.0 ** g.uniform(-10, 8, 3000), g), g.uniform(-746.0, 710.0, 1000),
                         [0.0, -0.0, 2.0 ** 22, -(2.0 ** 22), 1e300, -745.1332191019412]])
    script = ("import sys, numpy as np; from varp import elementary as E\n"
              "xs = np.frombuffer(sys.stdin.buffer.read(), dtype='<f8')\n"
              "out = [[f(float(x)) for x in xs] for f in (E.exp, E.sin, E.cos)]\n"
              "out += [list(c) for c in zip(*[E.cos_sin(float(x)) for x in xs])]\n"
              "sys.stdout.buffer.write(np.array(out, dtype=float).tobytes())\n")
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", script], input=xs.astype("<f8").tobytes(), env=env, cwd=ROOT,
                         capture_output=True, check=True).stdout
    python = np.frombuffer(out, dtype="<f8").reshape(5, len(xs))
    compiled = np.array([on(f, xs) for f in (E.exp, E.sin, E.cos)] + list(np.array([E.cos_sin(float(x)) for x in xs]).T))
    assert np.array_equal(python.view(np.int64), compiled.view(np.int64))


def test_the_powers_of_two_are_exact():
    assert all(E.POW2[E.POW2_AT + j] == math.ldexp(1.0, j) for j in range(-E.POW2_AT, 1024))
    assert E.exp(-1030.0 * math.log(2)) == math.exp(-1030.0 * math.log(2))       # the two-halves branch


def bits(x: float) -> int:
    """How many significant bits x has (the binary digits from its first 1 to its last)."""
    m = abs(math.frexp(x)[0])
    n = 0
    while m != int(m):
        m *= 2.0
        n += 1
    return n


def test_the_constants_are_what_their_names_say():
    getcontext().prec = 80
    ln2 = Decimal(2).ln()
    pi = Decimal(0)            # Machin's formula, pi = 16 atan(1/5) - 4 atan(1/239)
    for n, w in ((5, 16), (239, -4)):
        x, term, k = Decimal(1) / n, Decimal(1) / n, 1
        while abs(term) > Decimal(10) ** -78:
            pi += w * term / k
            term *= -x * x
            k += 2
    # each leading part at most the value, each last part the double nearest what is left
    step = ln2 / E.EXP_N
    assert 0 <= step - Decimal(E.LN2_N_HI) < Decimal(2) ** -40 and E.LN2_N_LO == float(step - Decimal(E.LN2_N_HI))
    for j in range(E.EXP_N):              # 2^(j/32) by another road than the module's: exp(j ln(2) / 32)
        two = Decimal(2) ** (Decimal(j) / E.EXP_N)
        assert E.EXP_T_HI[j] == float(two) and E.EXP_T_LO[j] == float(two - Decimal(E.EXP_T_HI[j])), j
    assert 0 <= pi / 2 - Decimal(E.PIO2_1) < Decimal(2) ** -28
    assert 0 <= pi / 2 - Decimal(E.PIO2_1) - Decimal(E.PIO2_2) < Decimal(2) ** -58
    assert E.PIO2_3 == float(pi / 2 - Decimal(E.PIO2_1) - Decimal(E.PIO2_2))
    assert bits(E.LN2_N_HI) <= 37 and bits(E.PIO2_1) <= 30 and bits(E.PIO2_2) <= 30   # k times them is exact
    assert E.INV_LN2_N == float(E.EXP_N / ln2) and E.TWO_OVER_PI == float(2 / pi) and E.TWO_PI == float(2 * pi)
    assert E.EXP_OVER == math.log(sys.float_info.max) and E.EXP_UNDER == float(ln2 * -1075)
    assert E.EXP_TAYLOR == tuple(1.0 / math.factorial(n) for n in range(2, 7))
    assert [round(1.0 / c) for c in E.SIN_TAYLOR] == [(-1) ** j * math.factorial(2 * j + 1) for j in range(1, 10)]
    assert [round(1.0 / c) for c in E.COS_TAYLOR] == [(-1) ** j * math.factorial(2 * j) for j in range(1, 11)]
    # the first term each polynomial leaves out: under 5e-18 (4 % of an ulp of 1) for exp, 1e-20 for sin, cos
    assert (math.log(2) / 64 + 1e-5) ** 7 / math.factorial(7) < 5e-18
    assert (math.pi / 4 + 1e-3) ** 21 / math.factorial(21) < 1e-20
    assert (math.pi / 4 + 1e-3) ** 22 / math.factorial(22) < 1e-20


def test_the_kelly_loops_call_them():
    """The robot's heading and the potential's slope go through varp.elementary (a loop that went back
    to the C library's would agree with the browser's twin only up to the orbit, issue 27)."""
    import re
    libm = re.compile(r"\b(math|np|numpy)\.(exp|sin|cos)\(|from math import|from numpy import")
    for path in ("varp/kelly/model.py", "varp/kelly/compiled.py", "varp/kelly/sensing.py", "varp/kelly/fleet.py"):
        text = (ROOT / path).read_text()
        code = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith((">>>", "...")))
        assert not libm.search(code), (path, libm.search(code))
        assert "from ..elementary import " in text, path
    from varp import potentials
    assert dict(zip(potentials.slope.__code__.co_freevars, potentials.slope.__closure__))["exp"].cell_contents is E.exp
