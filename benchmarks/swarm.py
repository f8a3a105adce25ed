"""Speed of the Levine swarm (varp.swarm): steps/s and pair interactions/s at N = 200 and N = 1000.

    .venv/bin/python benchmarks/swarm.py            # numba kernel, plus numpy and pure-Python kernels
    .venv/bin/python benchmarks/swarm.py --quick    # the numba kernel only

Each figure is the median of several timed repeats after a warm-up run (which also compiles or loads
the numba cache). "simulate" times whole steps of `swarm.simulate` (pair forces + eq 1 update);
the comparison kernels time the pair forces alone, which are all but the whole cost of a step.
A pair interaction is one evaluation of the pair force; a step has N (N - 1) / 2 of them.
The machine's load average is printed: on a shared machine, figures measured at a load above the
number of cores are slower than the machine can do.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from varp import swarm
from varp.potentials import profile_slope
from varp.swarm import compiled, model

POTENTIAL = {k: swarm.LEVINE[k] for k in ("Ca", "la", "Cr", "lr")}
SIZES = (200, 1000)


def numpy_forces(x, Ca, la, Cr, lr):
    """-grad_i V with N x N arrays: the vectorised numpy way (every pair computed twice)."""
    diff = x[:, None, :] - x[None, :, :]
    d = np.sqrt((diff ** 2).sum(axis=-1))
    np.fill_diagonal(d, np.inf)
    g = profile_slope(d, Ca, la, Cr, lr) / d
    return -(g[..., None] * diff).sum(axis=1)


def median_time(fn, repeats: int) -> float:
    fn()  # warm-up: compiles (or loads the cache), touches memory
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def start(N: int):
    return swarm.random_initial_conditions(N, seed=1, box=10.0, speed=1.0)


def bench_simulate(N: int, repeats: int):
    x0, v0 = start(N)
    steps = max(10, int(round(2e7 / (N * N))))  # about 0.2-0.5 s a repeat
    run = lambda: swarm.simulate(x0, v0, steps, 0.05, record_every=steps, **swarm.LEVINE)  # noqa: E731
    return steps / median_time(run, repeats)


def bench_forces(kernel, N: int, repeats: int, calls: int):
    x0, _ = start(N)
    if kernel == "numpy":
        run = lambda: [numpy_forces(x0, **POTENTIAL) for _ in range(calls)]  # noqa: E731
    else:  # the numba kernel's own Python source, as NUMBA_DISABLE_JIT=1 would run it
        py_forces = compiled.potential_forces.py_func
        terms = model.slope_terms(**POTENTIAL)
        force = np.empty_like(x0)
        run = lambda: [py_forces(x0, *terms, force) for _ in range(calls)]  # noqa: E731
    return calls / median_time(run, repeats)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="numba kernel only")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats per figure (median)")
    args = parser.parse_args(argv)

    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.2f} at start")
    print(f"{'kernel':<26}{'N':>6}{'steps/s':>12}{'pairs/s':>12}{'vs numba':>10}")
    numba_rate = {}
    for N in SIZES:
        pairs = N * (N - 1) / 2
        rate = bench_simulate(N, args.repeats)
        numba_rate[N] = rate
        print(f"{'numba simulate':<26}{N:>6}{rate:>12.1f}{rate * pairs:>12.3g}{1.0:>10.2f}")
    if not args.quick:
        others = (("numpy", "numpy N x N forces", {200: 50, 1000: 3}, args.repeats),
                  ("python", "pure Python forces", {200: 2, 1000: 1}, 3))
        for kernel, label, calls, repeats in others:
            for N in SIZES:
                pairs = N * (N - 1) / 2
                rate = bench_forces(kernel, N, repeats, calls[N])
                print(f"{label:<26}{N:>6}{rate:>12.1f}{rate * pairs:>12.3g}{rate / numba_rate[N]:>10.3f}")
    print(f"# load average {os.getloadavg()[0]:.2f} at end")


if __name__ == "__main__":
    main()
