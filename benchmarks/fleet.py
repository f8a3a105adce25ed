"""Speed of the fleet kernels: N Kelly robots under section 2.2's rule, every robot an obstacle for
the others (varp.kelly.fleet), and agents on S^2 (varp.mvarp.fleet).

    .venv/bin/python benchmarks/fleet.py

    compiled, N = 20, 60,000 steps   varp.kelly.fleet.simulate(compiled_loop=True): the numba twin
                                     (the issue's target: about 2 s), the run's table included
    reference, N = 20, 600 steps     the same run by the model's own functions, robot by robot
    S^2, N = 6, 1,000 steps          varp.mvarp.fleet.simulate (notebook 08's fleet (e))

Robot-steps per second = N x steps / seconds. Medians of several repeats after a warm-up; the load
average is printed beside them.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from varp.fleets.setups import sphere_fleet_setup
from varp.kelly import fleet
from varp.potentials import Source


def timed(fn, repeats: int) -> float:
    fn()
    return statistics.median(_once(fn) for _ in range(repeats))


def _once(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> None:
    rng = np.random.default_rng(0)
    starts = rng.uniform(-5.0, 5.0, (20, 2))
    theta0 = rng.uniform(0.0, 2 * np.pi, 20)
    target = [Source((0.0, 0.0), Ca=4.0, la=5.0)]
    kw = dict(Cr_pair=1.0, lr_pair=0.5)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    t = timed(lambda: fleet.simulate(target, starts, theta0, 0.2, 600.0, **kw, compiled_loop=True), 3)
    print(f"compiled,  N = 20, 60,000 steps: {t:6.2f} s  ({20 * 60000 / t:.3g} robot-steps/s)")
    t = timed(lambda: fleet.simulate(target, starts, theta0, 0.2, 6.0, **kw), 3)
    print(f"reference, N = 20,    600 steps: {t:6.2f} s  ({20 * 600 / t:.3g} robot-steps/s)")
    setup = sphere_fleet_setup("sphere_fleet")
    t = timed(setup.simulate, 3)
    print(f"S^2,       N = 6,   1,000 steps: {t:6.2f} s  ({6 * 1000 / t:.3g} agent-steps/s)")


if __name__ == "__main__":
    main()
