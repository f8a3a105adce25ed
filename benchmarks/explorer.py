"""Redraw time of the explorers of notebooks 03 and 04 (varp.explorers): seconds per slider change.

    .venv/bin/python benchmarks/explorer.py               # Fig 3 (Kelly) and Fig 17 (S^2), 5 values a slider
    .venv/bin/python benchmarks/explorer.py --values 9    # more values of each slider

Each explorer is built headless (matplotlib's Agg canvas) and drawn once (which loads the numba
cache); then each slider is set to several values across its range, one change at a time from the
row's values, and each redraw is timed as the widget does it: the run of varp's compiled loop, the
update of the figure's artists, the Agg draw and the PNG the panel shows. `run` is the share of the
simulation alone, `cpu` the slowest redraw's CPU time (what it costs this process, less sensitive to
other processes than the wall time). A slider meets the brief when its slowest wall time is under
0.3 s. The machine's load average is printed: on a shared machine, a load above the number of cores
makes every time longer (at a load of 5.6 on two cores the Kelly redraws took 0.3-0.5 s).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from varp.explorers import KellyExplorer, SphereExplorer
from varp.explorers.panel import png

LIMIT = 0.3   # seconds from a slider's release to the new figure (issue 11)


def slider_values(slider, n: int) -> list:
    """n values spread over the slider's range, on its steps, the ends' inner steps included."""
    grid = np.linspace(slider.low + slider.step, slider.high - slider.step, n)
    return [float(round(v / slider.step) * slider.step) for v in grid]


def time_redraws(explorer, n: int) -> list:
    """(slider, median s, max s, run median s, max CPU s, values refused) for every slider of `explorer`."""
    png(explorer.draw())                                   # warm-up: numba cache, fonts
    rows = []
    for s in explorer.sliders:
        total, run, cpu, refused = [], [], [], 0
        for value in slider_values(s, n):
            start = time.perf_counter()
            try:
                explorer.run(**{s.name: value})
            except ValueError:                             # e.g. a start on an obstacle
                refused += 1
                continue
            mid, cpu_start = time.perf_counter(), time.process_time()
            png(explorer.draw(**{s.name: value}))
            end = time.perf_counter()
            cpu.append(time.process_time() - cpu_start)
            run.append(mid - start)
            total.append(end - mid)                        # draw() runs the simulation again
        rows.append((s.name, statistics.median(total), max(total), statistics.median(run), max(cpu), refused))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--values", type=int, default=5, help="values of each slider")
    args = parser.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load average {load:.2f} (1 min); Python {platform.python_version()}")
    print(f"seconds per redraw (run + artists + Agg draw + PNG), {args.values} values a slider; "
          f"limit {LIMIT} s")
    worst = 0.0
    for name, explorer in (("Kelly, fig03 (30,000 steps)", KellyExplorer("fig03")),
                           ("S^2, fig17 (1,000 steps)", SphereExplorer("fig17")),
                           ("S^2, fig20a (3,000 steps, 4 sources)", SphereExplorer("fig20a"))):
        print(f"  {name}")
        print(f"    {'slider':<10} {'median':>7} {'max':>7} {'run':>7} {'cpu':>7}  meets {LIMIT} s")
        for slider, median, most, run, cpu, refused in time_redraws(explorer, args.values):
            note = f"  ({refused} refused by varp)" if refused else ""
            print(f"    {slider:<10} {median:7.3f} {most:7.3f} {run:7.3f} {cpu:7.3f}  "
                  f"{'yes' if most < LIMIT else 'NO'}{note}")
            worst = max(worst, most)
    print(f"slowest redraw {worst:.3f} s: {'meets' if worst < LIMIT else 'DOES NOT meet'} the {LIMIT} s limit")


if __name__ == "__main__":
    main()
