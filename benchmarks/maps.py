"""Adaptive maps against brute force: cells run, trajectory-steps, seconds and agreement.

    .venv/bin/python benchmarks/maps.py              # the three maps of data/maps.csv at full size
    .venv/bin/python benchmarks/maps.py --grid 48    # at another size
    .venv/bin/python benchmarks/maps.py --coarse 4   # from another coarse lattice

Each map is run twice on the same grid: brute force (every cell) and adaptive (a coarse lattice,
refined where outcomes differ; `varp.studies.adaptive`). A trajectory-step is one step of one
trajectory. The machine's load average is printed beside the times: on a shared machine, a load
above the number of cores makes every time longer.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

from varp.studies.maps import agreement, map_rows, outcome_map


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--grid", type=int, default=None, help="cells per side (default: each map's grid_n)")
    parser.add_argument("--coarse", type=int, default=None, help="coarse lattice spacing (default: the row's)")
    parser.add_argument("--margin", type=int, default=None,
                        help="blocks that must agree round a block (default: the row's)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load average {load:.2f} (1 min); Python {platform.python_version()}")
    options = dict(grid_n=args.grid, full_size=True, workers=args.workers, progress=False)
    outcome_map("basin_fig08", grid_n=4, workers=1, progress=False)   # compile or load the numba cache
    outcome_map("sphere_alpha_Ca", grid_n=4, workers=1, progress=False)
    for name in map_rows():
        t = time.perf_counter()
        brute = outcome_map(name, adaptive=False, **options)
        t_brute = time.perf_counter() - t
        t = time.perf_counter()
        m = outcome_map(name, coarse=args.coarse, margin=args.margin, **options)
        t_adaptive = time.perf_counter() - t
        row = agreement(m, brute)
        print(f"{name} ({m.shape[0]} x {m.shape[1]}): brute force {brute.labels.size} cells, "
              f"{brute.work:.3g} trajectory-steps, {t_brute:.1f} s; adaptive {row['cells run']} cells "
              f"({100 * row['share of cells run']:.1f} %), {m.work:.3g} trajectory-steps "
              f"({100 * row['share of brute-force steps']:.1f} %), {t_adaptive:.1f} s; "
              f"{100 * row['cells agreeing with brute force']:.2f} % of cells agree")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at the end {load:.2f}")


if __name__ == "__main__":
    main()
