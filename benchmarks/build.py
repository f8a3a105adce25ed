"""How long `make figures` takes: every figure remade, then nothing changed, with each batch's cost.

    .venv/bin/python benchmarks/build.py             # make clean, touch every source, make -j2 figures, again
    .venv/bin/python benchmarks/build.py --jobs 1    # on one core
    .venv/bin/python benchmarks/build.py --no-clean  # keep build/ (numba's cache, the split rows)

The issue's measurement: `make clean` (build/ and numba's caches go), every file under varp/,
notebooks/ and data/ touched, so that every figure is remade; then `make -jN figures`, timed; then
`make figures` again with nothing changed. Each batch of figures prints its own seconds (`<==` lines
of the Makefile); they are listed here longest first, beside their share of their sum, the build's work
in core-seconds (each batch runs on one core's slot). How well make packs them onto the cores is the
ratio of the wall time to that sum divided by the cores: 1.00 is a perfect packing, and the target is
at most 1.10 (at most 372 core-s of work for today's chapters). The committed figures must
come out byte-identical: `git status --short figures data` is printed at the end. The machine's load
average is printed before and after: on a shared machine, a load above the number of cores makes
every time longer.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORK = 372.0      # core-seconds: the batches' sum on 2026-12-18, which new work must not exceed unannounced
PACKING = 1.10    # at most this times the sum over the cores
LINE = re.compile(r"^<== (\S+): (\d+) (?:figures|files) in ([\d.]+) s")


def run_make(args) -> tuple[float, str]:
    t = time.perf_counter()
    out = subprocess.run(["make", "--no-print-directory", *args], cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - t
    if out.returncode:
        sys.stdout.write(out.stdout[-3000:] + out.stderr[-3000:])
        raise SystemExit(f"make {' '.join(args)} failed ({out.returncode})")
    return elapsed, out.stdout + out.stderr


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-clean", action="store_true", help="keep build/ (and numba's caches)")
    args = parser.parse_args(argv)
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} (1 min) before")
    if not args.no_clean:
        run_make(["clean"])
    now = time.time()
    for folder in ("varp", "notebooks", "data"):
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts:
                os.utime(path, (now, now))
    from fresh_clone import cpu_times, steal_share
    cpu = cpu_times()
    wall, log = run_make([f"-j{args.jobs}", "figures"])
    stolen = steal_share(cpu, cpu_times())
    saved = ROOT / "build" / "benchmarks" / "build.log"
    saved.parent.mkdir(parents=True, exist_ok=True)
    saved.write_text(log)
    batches = sorted(((float(s), name, int(n)) for name, n, s in
                      (m.groups() for m in map(LINE.match, log.splitlines()) if m)), reverse=True)
    print(f"make -j{args.jobs} figures, every figure remade: {wall:.1f} s; load average now "
          f"{os.getloadavg()[0]:.2f}; CPU stolen by the host during it: {100 * stolen:.0f} %")
    print(f"{'batch':<12} {'made':>5} {'seconds':>8} {'share of the sum':>17}")
    total = sum(b[0] for b in batches)
    for seconds, name, n in batches:
        print(f"{name:<12} {n:>5} {seconds:8.1f} {100 * seconds / total:16.0f} %")
    print(f"{'sum':<12} {'':>5} {total:8.1f}   (the notebook runs' seconds, the build's work in core-s; "
          f"at most {WORK:.0f}: {'yes' if total <= WORK else 'no'}; make's output in {saved.relative_to(ROOT)})")
    ratio = wall / (total / args.jobs)
    print(f"packing: wall / (sum / {args.jobs} cores) = {wall:.1f} / {total / args.jobs:.1f} = {ratio:.3f} "
          f"(target at most {PACKING:.2f}: {'met' if ratio <= PACKING else 'not met'})")
    noop, _ = run_make(["figures"])
    print(f"make figures again, nothing changed: {noop:.2f} s")
    status = subprocess.run(["git", "status", "--short", "figures", "data"], cwd=ROOT, capture_output=True,
                            text=True).stdout
    print("figures/ and data/ byte-identical to the commit" if not status.strip() else
          f"changed by the build:\n{status}")


if __name__ == "__main__":
    main()
