"""Input checks shared by every public entry of `varp`.

Each check raises a `ValueError` whose message names the parameter and shows the bad value, so that a
wrong input is caught before a simulation runs instead of surfacing as a NaN figure or a traceback
from deep inside numpy.
"""

from __future__ import annotations

import math
import os
from numbers import Integral, Real

import numpy as np

#: The largest size a number given to `varp` may have. Far beyond any physical value of these models,
#: and small enough that the few products a step forms (a velocity squared, a magnitude over a length)
#: stay finite in double precision (which overflows at 1.8e308).
MAX_MAGNITUDE = 1e100


class NonFiniteValue(ValueError):
    """A NaN or an infinity where a finite number is needed (a ValueError like every input error).

    Simulations catch it inside their step loop to report the step and the state that overflowed.

    >>> try:
    ...     raise NonFiniteValue("x = nan")
    ... except ValueError as error:
    ...     print(type(error).__name__, error)
    NonFiniteValue x = nan
    """


def finite_real(name: str, value) -> float:
    """Return `value` as a float, or raise if it is not a finite real number.

    >>> finite_real("h", 3)
    3.0
    >>> finite_real("h", float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: h must be finite, got nan
    """
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"{name} = {value!r} is beyond {MAX_MAGNITUDE:g} in size, where the arithmetic "
                         "of a step would overflow")
    return value


def positive(name: str, value) -> float:
    """A finite real number > 0.

    >>> positive("h", 0)
    Traceback (most recent call last):
    ...
    ValueError: h must be > 0, got 0.0
    """
    value = finite_real(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return value


def nonnegative(name: str, value) -> float:
    """A finite real number >= 0.

    >>> nonnegative("r", 0)
    0.0
    """
    value = finite_real(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def positive_int(name: str, value) -> int:
    """A whole number > 0 (a step count, a particle count).

    >>> positive_int("steps", 10.0)
    10
    >>> positive_int("steps", 2.5)
    Traceback (most recent call last):
    ...
    ValueError: steps must be a whole number > 0, got 2.5
    """
    if isinstance(value, bool) or not isinstance(value, (Integral, np.integer)):
        if isinstance(value, (Real, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be a whole number > 0, got {value!r}")
    if value <= 0:
        raise ValueError(f"{name} must be a whole number > 0, got {value!r}")
    if value > MAX_MAGNITUDE:
        raise ValueError(f"{name} = {value!r} is beyond {MAX_MAGNITUDE:g}")
    return int(value)


def finite_vector(name: str, value, dim: int | None = None) -> np.ndarray:
    """A 1-D array of finite floats, of length `dim` when given.

    >>> finite_vector("x0", [1, 2], dim=2)
    array([1., 2.])
    >>> finite_vector("x0", [1, 2], dim=3)
    Traceback (most recent call last):
    ...
    ValueError: x0 must have 3 components, got 2: [1, 2]
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a vector of finite numbers, got {value!r}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a 1-D vector, got {value!r}")
    if dim is not None and arr.size != dim:
        raise ValueError(f"{name} must have {dim} components, got {arr.size}: {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    _bounded(name, arr)
    return arr


def finite_array(name: str, value) -> np.ndarray:
    """An array (any shape) of finite floats.

    >>> finite_array("grid", [[1, 2], [3, 4]]).shape
    (2, 2)
    >>> finite_array("grid", [[1, float("inf")]])
    Traceback (most recent call last):
    ...
    ValueError: grid must be finite, got an array holding inf
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of finite numbers, got {value!r}") from None
    if not np.all(np.isfinite(arr)):
        bad = float(arr[~np.isfinite(arr)].ravel()[0])
        raise ValueError(f"{name} must be finite, got an array holding {bad!r}")
    _bounded(name, arr)
    return arr


def _bounded(name: str, arr: np.ndarray) -> None:
    big = np.abs(arr) > MAX_MAGNITUDE
    if np.any(big):
        raise ValueError(f"{name} holds {float(arr[big].ravel()[0])!r}, beyond {MAX_MAGNITUDE:g} in size, "
                         "where the arithmetic of a step would overflow")


def step_count(duration: float, h: float, name: str) -> int:
    """round(duration / h), the steps of size h covering `duration`; refused past MAX_MAGNITUDE
    (a step too small for its run), `name` naming the ratio in the message.

    >>> step_count(1.0, 0.01, "steps")
    100
    >>> step_count(1.0, 1e-200, "steps")
    Traceback (most recent call last):
    ...
    ValueError: steps = 1.0 / 1e-200 = 1e+200 steps is beyond 1e+100
    """
    ratio = duration / h
    if not ratio <= MAX_MAGNITUDE:
        raise ValueError(f"{name} = {duration!r} / {h!r} = {ratio!r} steps is beyond {MAX_MAGNITUDE:g}")
    return int(round(ratio))


def non_finite_state(model: str, step: int, state: dict) -> ValueError:
    """The error a simulation raises when its state stops being finite (it does not draw NaNs).

    >>> print(non_finite_state("kelly", 3, {"x": float("nan")}))
    kelly: the state became non-finite at step 3 (x=nan); the step size h is probably too large for these parameters
    """
    shown = ", ".join(f"{k}={v!r}" for k, v in state.items())
    return ValueError(f"{model}: the state became non-finite at step {step} ({shown}); "
                      "the step size h is probably too large for these parameters")


# --------------------------------------------------------------------------------------------------
# sizes the machine cannot hold, refused before anything is allocated
# --------------------------------------------------------------------------------------------------

#: The share of this machine's memory one array (or one run's arrays together) may take.
MEMORY_FRACTION = 0.5


def _parse_bytes(text: str) -> int:
    """'2G' -> 2 * 1024**3; plain numbers are bytes."""
    units = {"": 1, "K": 1024, "M": 1024 ** 2, "G": 1024 ** 3, "T": 1024 ** 4}
    t = text.strip().upper().removesuffix("B").removesuffix("I")
    unit = t[-1] if t and t[-1] in units else ""
    try:
        value = float(t[:-1] if unit else t)
    except ValueError:
        raise ValueError(f"VARP_MEMORY_LIMIT must be a size such as 8G or 500M, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"VARP_MEMORY_LIMIT must be > 0, got {text!r}")
    return int(value * units[unit])


def physical_memory() -> int:
    """This machine's memory in bytes (0 where the system does not say).

    >>> physical_memory() > 64 * 1024 ** 2      # more than 64 MiB on any machine that runs the notebooks
    True
    """
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return 0


def memory_limit() -> int:
    """The most memory one run may ask for: the environment variable VARP_MEMORY_LIMIT (8G, 500M, ...)
    if set, else MEMORY_FRACTION of this machine's memory (4 GiB where the system does not say).

    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"VARP_MEMORY_LIMIT": "500M"}):
    ...     memory_limit()
    524288000
    """
    text = os.environ.get("VARP_MEMORY_LIMIT")
    if text:
        return _parse_bytes(text)
    total = physical_memory()
    return int(MEMORY_FRACTION * total) if total else 4 * 1024 ** 3


def human_bytes(n: float) -> str:
    """1536 -> '1.5 KiB'.

    >>> human_bytes(1536), human_bytes(100), human_bytes(3 * 1024 ** 3)
    ('1.5 KiB', '100 B', '3 GiB')
    """
    n = float(min(n, 1e300))
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.3g} PiB"


def check_memory(name: str, value, nbytes: float, what: str) -> None:
    """Refuse a size before allocating it: `name` = `value` would need `nbytes` bytes for `what`.

    >>> check_memory("steps", 10, 800, "the trajectory")      # small: nothing happens
    """
    limit = memory_limit()
    if nbytes > limit:
        source = "VARP_MEMORY_LIMIT" if os.environ.get("VARP_MEMORY_LIMIT") else \
            f"{MEMORY_FRACTION:g} of this machine's memory; set VARP_MEMORY_LIMIT to change it"
        raise ValueError(f"{name} = {value!r} would need {human_bytes(nbytes)} for {what}, more than "
                         f"the limit of {human_bytes(limit)} ({source})")


def check_stable_step(name: str, h: float, limit: float, scheme: str, rule: str) -> None:
    """Refuse a step h at or beyond an explicit scheme's stability limit for the friction term alone:
    beyond it the velocity grows every step whatever the potential does.

    >>> check_stable_step("h", 0.5, 0.4, "forward Euler", "2 / gamma")
    Traceback (most recent call last):
    ...
    ValueError: h = 0.5 is at or beyond the stability limit of forward Euler: the friction term alone makes the velocity grow unless h < 2 / gamma: 0.4
    """
    if h >= limit:
        raise ValueError(f"{name} = {h!r} is at or beyond the stability limit of {scheme}: the friction "
                         f"term alone makes the velocity grow unless {name} < {rule}: {limit:.4g}")


# --------------------------------------------------------------------------------------------------
# notebook parameters (papermill passes numbers, strings, booleans, lists, dicts and None)
# --------------------------------------------------------------------------------------------------

def flag(name: str, value) -> bool:
    """True or False, nothing else (papermill passes booleans as booleans).

    >>> flag("progress", "yes")
    Traceback (most recent call last):
    ...
    ValueError: progress must be True or False, got 'yes'
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def whole_number(name: str, value, minimum: int = 0) -> int:
    """A whole number >= minimum.

    >>> whole_number("seed", 3.0)
    3
    >>> whole_number("n", 0, minimum=1)
    Traceback (most recent call last):
    ...
    ValueError: n must be a whole number >= 1 (and at most 1e+100), got 0
    """
    if isinstance(value, bool) or not isinstance(value, (Integral, np.integer, Real, np.floating)):
        raise ValueError(f"{name} must be a whole number >= {minimum}, got {value!r}")
    if isinstance(value, (Real, np.floating)) and not (math.isfinite(value) and float(value).is_integer()):
        raise ValueError(f"{name} must be a whole number >= {minimum}, got {value!r}")
    if int(value) < minimum or abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"{name} must be a whole number >= {minimum} (and at most {MAX_MAGNITUDE:g}), got {value!r}")
    return int(value)


def choice(name: str, value, choices: tuple):
    """One of `choices`.

    >>> choice("method", "heun", ("euler", "rk4"))
    Traceback (most recent call last):
    ...
    ValueError: method must be one of ('euler', 'rk4'), got 'heun'
    """
    if isinstance(value, (list, dict)) or value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}")
    return value


def positive_list(name: str, value) -> list:
    """A non-empty list of finite numbers > 0 (step sizes, say).

    >>> positive_list("hs", [0.1, 1])
    [0.1, 1.0]
    """
    if not isinstance(value, (list, tuple)) or not value:
        raise ValueError(f"{name} must be a non-empty list of numbers > 0, got {value!r}")
    return [positive(f"{name}[{k}]", v) for k, v in enumerate(value)]


def names_in(name: str, value, known) -> list:
    """A non-empty list of names, each one of `known`.

    >>> names_in("parts", ["moon"], ("kelly", "sphere"))
    Traceback (most recent call last):
    ...
    ValueError: parts[0] = 'moon' is not one of kelly, sphere
    """
    if not isinstance(value, (list, tuple)) or not value:
        raise ValueError(f"{name} must be a non-empty list of names, got {value!r}")
    for k, v in enumerate(value):
        if not isinstance(v, str) or v not in known:
            raise ValueError(f"{name}[{k}] = {v!r} is not one of {', '.join(known)}")
    return list(value)


def folder(name: str, value):
    """None, or a folder path given as text.

    >>> folder("out", None), folder("out", "build/out")
    (None, 'build/out')
    """
    if value is None:
        return None
    if not isinstance(value, (str, os.PathLike)) or not str(value).strip():
        raise ValueError(f"{name} must be a folder path (text) or None, got {value!r}")
    return value
