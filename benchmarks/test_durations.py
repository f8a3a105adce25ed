"""Where the time of `make test` goes: pytest's `--durations=0`, summed by test module and notebook.

    .venv/bin/python benchmarks/test_durations.py                  # runs make test --durations=0, then sums
    .venv/bin/python benchmarks/test_durations.py --log FILE       # sums a saved run's output instead
    .venv/bin/python benchmarks/test_durations.py --target check   # ... of make check's suites

The seconds are each test's own (setup, call and teardown), summed over the two workers, so their
total is about twice the wall time on two cores; the wall time and the load average are printed too.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINE = re.compile(r"^\s*([\d.]+)s (setup|call|teardown)\s+(\S+?)(::\S.*)?$")


def sums(log: str) -> dict:
    by_file = defaultdict(float)
    for line in log.splitlines():
        m = LINE.match(line)
        if m:
            by_file[m.group(3)] += float(m.group(1))
    return dict(by_file)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--log", type=Path, help="a saved run's output (pytest --durations=0)")
    parser.add_argument("--target", default="test", help="the make target to run (test)")
    parser.add_argument("--top", type=int, default=12)
    args = parser.parse_args(argv)
    if args.log:
        log = args.log.read_text()
    else:
        print(f"make {args.target} PYTEST_ARGS=--durations=0; load average {os.getloadavg()[0]:.2f} before")
        t = time.perf_counter()
        out = subprocess.run(["make", "--no-print-directory", args.target, "PYTEST_ARGS=--durations=0"], cwd=ROOT,
                             capture_output=True, text=True)
        print(f"wall {time.perf_counter() - t:.1f} s (exit {out.returncode}); load average {os.getloadavg()[0]:.2f} after")
        log = out.stdout + out.stderr
    found = sums(log)
    total = sum(found.values()) or 1.0
    print(f"{'module or notebook':<48} {'seconds':>8} {'share':>6}")
    for name, seconds in sorted(found.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{name:<48} {seconds:8.1f} {100 * seconds / total:5.1f} %")
    rest = sorted(found.values(), reverse=True)[args.top:]
    print(f"{'the other ' + str(len(rest)):<48} {sum(rest):8.1f} {100 * sum(rest) / total:5.1f} %")
    print(f"{'total (both workers)':<48} {total:8.1f}")


if __name__ == "__main__":
    main()
