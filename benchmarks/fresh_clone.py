"""What a new user waits for: the README's commands on a fresh clone, each timed, with the load beside it.

    .venv/bin/python benchmarks/fresh_clone.py                 # clone HEAD into a temporary folder; setup, figures, test
    .venv/bin/python benchmarks/fresh_clone.py --only setup    # just `make setup` (the venv, by uv)
    .venv/bin/python benchmarks/fresh_clone.py --keep          # leave the clone (its path is printed)

`make figures` builds the venv first when it is missing, as on a new machine; its time is given with
the set-up and without it (`make setup` is run, and timed, on its own first). uv's and pip's download
caches are left as they are (say `--cold-uv-cache` for an empty uv cache). The targets (issue 22):
`make setup` under 60 s, `make test` at most 150 s, the README's two commands at most 6 minutes
together, set-up included, on a quiet two-core machine: the load average is printed before each step, and the share of CPU
time the hypervisor gave to other machines during it (steal; above a few per cent the host is busy
and the times are long).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def cpu_times() -> list:
    """The machine's CPU times (/proc/stat's first line: user, nice, system, idle, iowait, irq,
    softirq, steal)."""
    with open("/proc/stat") as f:
        return [int(x) for x in f.readline().split()[1:9]]


def steal_share(before, after) -> float:
    """The share of CPU time the hypervisor gave to other machines between two readings: on a shared
    host, a step timed while it is high ran on part of the machine."""
    d = [b - a for a, b in zip(before, after)]
    return d[7] / sum(d) if sum(d) else 0.0


def timed(args, cwd, env) -> float:
    """Run `args` in the clone, print its seconds (and the batches' `<==` lines of make figures), and
    keep its output in the clone's build/benchmarks/."""
    print(f"$ {' '.join(args)}   (load {load()})", flush=True)
    t, cpu = time.perf_counter(), cpu_times()
    out = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True)
    elapsed = time.perf_counter() - t
    stolen = steal_share(cpu, cpu_times())
    logs = Path(cwd) / "build" / "benchmarks"
    logs.mkdir(parents=True, exist_ok=True)
    (logs / f"fresh_{'_'.join(args[1:])}.log").write_text(out.stdout + out.stderr)
    for line in out.stdout.splitlines():
        if line.startswith("<== ") or "built by uv" in line:
            print(f"  {line.strip()}")
    if out.returncode:
        sys.stdout.write(out.stdout[-4000:] + out.stderr[-4000:])
        raise SystemExit(f"{' '.join(args)} failed ({out.returncode}) after {elapsed:.1f} s")
    print(f"  {elapsed:.1f} s (CPU stolen by the host: {100 * stolen:.0f} %)", flush=True)
    return elapsed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", choices=["setup"], help="time only `make setup`")
    parser.add_argument("--keep", action="store_true", help="keep the clone")
    parser.add_argument("--cold-uv-cache", action="store_true", help="give uv an empty cache")
    args = parser.parse_args(argv)
    where = Path(tempfile.mkdtemp(prefix="varp-fresh-"))
    clone = where / "varp-report"
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    if args.cold_uv_cache:
        env["UV_CACHE_DIR"] = str(where / "uv-cache")
    print(f"{os.cpu_count()} cores; a fresh clone of {ROOT} in {clone}")
    subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
    try:
        setup = timed(["make", "setup"], clone, env)
        if args.only == "setup":
            return
        figures = timed(["make", "figures"], clone, env)
        test = timed(["make", "test"], clone, env)
        print(f"make setup {setup:.1f} s; make figures {figures:.1f} s ({setup + figures:.1f} s with the set-up, "
              f"as a new machine runs it); make test {test:.1f} s")
        total = setup + figures + test
        print(f"the README's two commands: {total:.1f} s = {total / 60:.1f} min (target at most 6 min: "
              f"{'met' if total <= 360 else 'not met'}); load average now {load()}")
    finally:
        if args.keep:
            print(f"kept {clone}")
        else:
            shutil.rmtree(where, ignore_errors=True)


if __name__ == "__main__":
    main()
