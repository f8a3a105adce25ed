"""Speed of the batch engine (varp.kelly.compiled, varp.mvarp.compiled): trajectory-steps per second.

    .venv/bin/python benchmarks/batch.py            # every engine below
    .venv/bin/python benchmarks/batch.py --quick    # the compiled kernels only
    .venv/bin/python benchmarks/batch.py --dask     # also a Dask LocalCluster of 2 worker processes

A trajectory-step is one step of one trajectory (one evaluation of the thrust law and one update of
eqs 29-32, or of eq 52 on S^2). The Kelly figures use Fig 8's set-up, five sources (the target and
the four obstacles of the barrier), as a plain C -O2 loop measured on this machine (about 6e6
steps/s per core); no trajectory stops early, so every run does exactly its steps.

    numba, 1 core          varp.kelly.compiled.batch(workers=1): the compiled loop in this process
    numba, 2 threads       varp.kelly.compiled.batch(workers=2): the same loop on two threads (it releases the GIL)
    numpy, batched         the model's functions (eqs 7, 20-23, 5) on arrays of 10,000 trajectories
    python, one run        varp.kelly.model.simulate, the reference implementation
    S^2 numba, 1 core      varp.mvarp.compiled.batch(workers=1) on Fig 15a (1 source) and Fig 20a (4)

Each figure is the median of several repeats after a warm-up run (which also compiles or loads the
numba cache, and starts the pool). The machine's load average is printed: on a shared machine,
figures measured at a load above the number of cores are slower than the machine can do.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from varp.kelly.compiled import batch as kelly_batch
from varp.kelly.model import plant_rates, thrusts_from_gradient
from varp.kelly.setups import kelly_setup
from varp.mvarp.compiled import batch as sphere_batch
from varp.mvarp.setups import sphere_setup
from varp.potentials import gradient

NO_STOP = dict(arrival_radius=0.0, collision_radius=0.0, stop_on=(), progress=False)


def median_rate(fn, work: float, repeats: int) -> float:
    """work / median seconds of fn(), after one warm-up call."""
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return work / statistics.median(times)


def starts(n: int, seed: int = 1) -> dict:
    """n start points spread over Fig 8's map (seeded), each aimed 1 degree left of the target."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-4.0, 16.0, n)
    y = rng.uniform(-4.0, 16.0, n)
    return {"start_x": x, "start_y": y,
            "theta0_deg": np.degrees(np.arctan2(12.0 - y, 12.0 - x)) + 1.0}


def numpy_kelly(setup, vary: dict, steps: int) -> np.ndarray:
    """Forward Euler (eqs 29-32) with the law of eqs 20-23, vectorised over the trajectories with
    numpy: the model's own functions (eq 7's `gradient`, the thrust law, the plant) on arrays."""
    x, y = vary["start_x"].copy(), vary["start_y"].copy()
    th = np.radians(vary["theta0_deg"])
    u, v, om = np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)
    r, h, a = setup.robot, setup.h, setup.alpha
    for _ in range(steps):
        g = gradient(setup.sources, np.stack([x, y], axis=-1))                   # eq 7
        c, s = np.cos(th), np.sin(th)
        FR, FL = thrusts_from_gradient(g[:, 0], g[:, 1], c, s, a)                # eqs 20-23
        rate = plant_rates(u, v, om, FR, FL, c, s, r.m, r.mu, r.J, r.psi, r.r_f)  # eq 5
        x, y, u, v, th, om = (q + h * dq for q, dq in zip((x, y, u, v, th, om), rate))   # eqs 29-32
    return x


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="the compiled kernels only")
    parser.add_argument("--dask", action="store_true", help="also time a Dask LocalCluster")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load average {load:.2f} (1 min); Python {platform.python_version()}")
    print("trajectory-steps per second (Kelly robot: Fig 8, 5 sources; C -O2 reference ~6e6 per core)")

    fig08 = kelly_setup("fig08", {"t_final": 30.0})       # 3000 steps a trajectory
    steps = 3000
    starts_2000 = starts(2000)
    work = 2000 * steps
    rows = []
    rows.append(("Kelly  numba, 1 core", median_rate(
        lambda: kelly_batch(fig08, starts_2000, workers=1, **NO_STOP), work, args.repeats)))
    rows.append(("Kelly  numba, 2 threads", median_rate(
        lambda: kelly_batch(fig08, starts_2000, workers=2, **NO_STOP), work, args.repeats)))
    if not args.quick:
        big = starts(10_000)
        rows.append(("Kelly  numpy, batched over 10,000", median_rate(
            lambda: numpy_kelly(fig08, big, 100), 10_000 * 100, args.repeats)))
        one = kelly_setup("fig08", {"t_final": 20.0})
        rows.append(("Kelly  python, varp.kelly.model.simulate", median_rate(
            lambda: one.simulate(), 2000, args.repeats)))
    if args.dask:
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            rows.append(("Kelly  numba, Dask LocalCluster (2 x 1)", median_rate(
                lambda: kelly_batch(fig08, starts_2000, client=client, **NO_STOP), work, args.repeats)))
    for panel in ("fig15a", "fig20a"):
        setup = sphere_setup(panel)
        n_src = len(setup.sources)
        alphas = {"alpha": np.linspace(1.0, 4.0, 400)}
        rows.append((f"S^2    numba, 1 core ({panel}, {n_src} source{'s' if n_src > 1 else ''})", median_rate(
            lambda: sphere_batch(setup, alphas, arrival_radius=0.0, capture_radius=0.0, stop_on=(),
                                steps=3000, workers=1, progress=False), 400 * 3000, args.repeats)))
    width = max(len(name) for name, _ in rows)
    for name, rate in rows:
        print(f"  {name:<{width}}  {rate:10.3g}")


if __name__ == "__main__":
    main()
