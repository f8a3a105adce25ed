"""Adaptive maps against brute force: cells run, trajectory-steps, seconds and agreement.

    .venv/bin/python benchmarks/maps.py                     # every map of data/maps.csv at full size
    .venv/bin/python benchmarks/maps.py --map basin_fig09   # one map (repeat --map for more)
    .venv/bin/python benchmarks/maps.py --grid 48           # at another size
    .venv/bin/python benchmarks/maps.py --coarse 4          # from another coarse lattice
    .venv/bin/python benchmarks/maps.py --cache             # reuse brute force from build/benchmarks/

Each map is run twice on the same grid: brute force (every cell) and adaptive (a coarse lattice,
refined where outcomes differ; `varp.studies.adaptive`). A trajectory-step is one step of one
trajectory. The machine's load average is printed beside the times: on a shared machine, a load
above the number of cores makes every time longer.

With --cache, the brute-force map is read from build/benchmarks/maps/ when it was stored there
before under the same key (the map, the grid, its row of data/maps.csv but for the adaptive settings,
and a hash of the other tables of data/ and of every module of varp/ but the two that choose the
cells to run, varp/studies/adaptive.py and maps.py), and stored after it is run otherwise; its
time is then the stored run's. Run without --cache for the numbers to quote.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import pickle
import platform
import time
from pathlib import Path

from varp.studies.maps import agreement, map_rows, outcome_map

ROOT = Path(__file__).resolve().parents[1]
CACHE = ROOT / "build" / "benchmarks" / "maps"
SKIP = ("data/maps.csv", "varp/studies/adaptive.py")   # maps.py decides the outcomes: part of the key


ADAPTIVE_ONLY = ("coarse_cells", "margin", "stated", "chosen", "why")


def cache_key(name: str, n: int) -> str:
    """The brute-force map's key: name, grid and a hash of what its runs depend on."""
    row = {k: v for k, v in map_rows()[name].items() if k not in ADAPTIVE_ONLY}
    digest = hashlib.sha256(repr(sorted(row.items())).encode())
    sources = sorted((ROOT / "data").glob("*.csv")) + sorted((ROOT / "varp").rglob("*.py"))
    for path in sources:
        if path.relative_to(ROOT).as_posix() not in SKIP:
            digest.update(path.relative_to(ROOT).as_posix().encode() + path.read_bytes())
    return f"{name}_{n}_{digest.hexdigest()[:16]}"


def brute_force(name: str, options: dict, cache: bool):
    """(the brute-force map, its seconds), read from the cache or run (and stored) when `cache`."""
    n = options["grid_n"] or map_rows()[name]["grid_n"]
    path = CACHE / f"{cache_key(name, n)}.pkl"
    if cache and path.exists():
        with path.open("rb") as f:
            return pickle.load(f)
    t = time.perf_counter()
    brute = outcome_map(name, adaptive=False, **options)
    got = (brute, time.perf_counter() - t)
    if cache:
        CACHE.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        with tmp.open("wb") as f:
            pickle.dump(got, f)
        tmp.replace(path)
    return got


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--map", action="append", default=None, help="a map of data/maps.csv (default: all)")
    parser.add_argument("--grid", type=int, default=None, help="cells per side (default: each map's grid_n)")
    parser.add_argument("--coarse", type=int, default=None, help="coarse lattice spacing (default: the row's)")
    parser.add_argument("--margin", type=int, default=None,
                        help="blocks that must agree round a block (default: the row's)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cache", action="store_true", help="reuse brute-force maps from build/benchmarks/")
    args = parser.parse_args(argv)
    names = list(map_rows()) if args.map is None else args.map
    unknown = [m for m in names if m not in map_rows()]
    if unknown:
        parser.error(f"--map: {', '.join(unknown)} not in data/maps.csv; known: {', '.join(map_rows())}")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load average {load:.2f} (1 min); Python {platform.python_version()}")
    options = dict(grid_n=args.grid, full_size=True, workers=args.workers, progress=False)
    outcome_map("basin_fig08", grid_n=4, workers=1, progress=False)   # compile or load the numba cache
    outcome_map("sphere_alpha_Ca", grid_n=4, workers=1, progress=False)
    for name in names:
        brute, t_brute = brute_force(name, options, args.cache)
        t = time.perf_counter()
        m = outcome_map(name, coarse=args.coarse, margin=args.margin, **options)
        t_adaptive = time.perf_counter() - t
        row = agreement(m, brute)
        print(f"{name} ({m.shape[0]} x {m.shape[1]}): brute force {brute.labels.size} cells, "
              f"{brute.work:.3g} trajectory-steps, {t_brute:.1f} s; adaptive {row['cells run']} cells "
              f"({100 * row['share of cells run']:.1f} %), {m.work:.3g} trajectory-steps "
              f"({100 * row['share of brute-force steps']:.1f} %), {t_adaptive:.1f} s; "
              f"{100 * row['cells agreeing with brute force']:.2f} % of cells agree", flush=True)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at the end {load:.2f}")


if __name__ == "__main__":
    main()
