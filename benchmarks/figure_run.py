"""Where a per-figure run's time goes: kernel start-up, imports, set-up checks, simulation, claims,
drawing (the 3D surface apart), the layout and saving, for one Kelly figure of notebook 03.

    .venv/bin/python benchmarks/figure_run.py              # Fig 8 (fig08)
    .venv/bin/python benchmarks/figure_run.py fig02 --repeat 3

Each phase is timed as `make figures`' runs go through it (`varp.kelly.report.KellyReport.show`):
the compiled run, the layout settled in two passes and frozen (`varp.saving.settle_layout`), a PNG and a
PDF. Beside them, for comparison, what the runs no longer do: the Python model's run of the same
set-up (bit for bit the compiled one), a third layout pass, and the inline preview (dpi 60,
bbox_inches="tight") that make figures' kernels no longer draw (their IPYTHONDIR=build/ipython has
no figure formats). The kernel's start-up and the imports are timed in fresh processes; the rest in
this one: the first figure of a run (tables read, numba's cache loaded) and each later one. The
machine's load average is printed: on a shared machine, a load above the number of cores makes
every time longer.
"""

from __future__ import annotations

import argparse
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMPORTS = ("import matplotlib; matplotlib.use('agg'); import matplotlib.pyplot, numpy, pandas; "
           "from varp.kelly.report import KellyReport")


def kernel_start() -> float:
    """Seconds from asking for a python3 kernel to its first reply (what papermill waits for)."""
    from jupyter_client.manager import start_new_kernel

    t = time.perf_counter()
    km, kc = start_new_kernel(kernel_name="python3")
    elapsed = time.perf_counter() - t
    kc.stop_channels()
    km.shutdown_kernel(now=True)
    return elapsed


def fresh_imports() -> float:
    code = f"import time; t = time.perf_counter(); {IMPORTS}; print(time.perf_counter() - t)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    return float(out.stdout.split()[-1])


def phases(exp: str, folder: Path) -> dict:
    """One figure's phases, in seconds."""
    import matplotlib

    matplotlib.use("agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from varp.saving import save_figure, settle_layout
    from varp.kelly.figures import _surface_grid, kelly_figure, surface_view
    from varp.kelly.metrics import plot_extent
    from varp.kelly.report import KellyReport, caption_parameters

    out, t = {}, time.perf_counter()

    def lap(name):
        nonlocal t
        now = time.perf_counter()
        out[name] = now - t
        t = now

    report = KellyReport(exp, None, folder)
    lap("set-up checks (tables, KellyReport)")
    setup = report.setup(exp)
    run = report.run(exp)
    lap("simulation (compiled loop)")
    setup.simulate()
    lap("  [not run] the same by the Python model")
    m = report.metrics(exp)
    report.claims_table(exp)
    lap("metrics and claims")
    row = report.rows[exp]
    fig = kelly_figure(run, setup, exp, plot_extent(setup, run), m["arrival_time"], caption_parameters(row))
    lap("building the figure (artists)")
    alone = Figure(figsize=(5.5, 5))
    surface_view(alone.add_subplot(projection="3d", computed_zorder=False), run, setup,
                 _surface_grid(setup, plot_extent(setup, run)))
    lap("  of which the 3D surface (built)")
    FigureCanvasAgg(alone).draw()
    lap("  the 3D surface drawn alone (part of each draw below)")
    engine = fig.get_layout_engine()
    settle_layout(fig)                      # what save_paper_figure does before saving
    lap("layout: two constrained passes")
    save_figure(fig, folder / f"{exp}.png")
    lap("saving the PNG")
    save_figure(fig, folder / f"{exp}.pdf")
    lap("saving the PDF")
    engine.execute(fig)
    lap("  [not run] a third layout pass")
    fig.savefig(io.BytesIO(), format="png", dpi=60, bbox_inches="tight")
    lap("  [not run] the inline preview (dpi 60, tight)")
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("experiment", nargs="?", default="fig08", help="a row of data/kelly_experiments.csv")
    parser.add_argument("--repeat", type=int, default=3, help="rounds in this process (at least 2)")
    args = parser.parse_args(argv)
    os.environ.setdefault("VARP_BATCH", "1")
    load = os.getloadavg()[0]
    print(f"{os.cpu_count()} cores, load average {load:.2f} (1 min); Python {sys.version.split()[0]}")
    once = {"kernel start-up (python3, to its first reply)": kernel_start(),
            "imports (matplotlib, numpy, pandas, varp.kelly.report; fresh process)": fresh_imports()}
    with tempfile.TemporaryDirectory() as folder:
        rounds = [phases(args.experiment, Path(folder)) for _ in range(max(2, args.repeat))]
    first, later = rounds[0], {k: min(r[k] for r in rounds[1:]) for k in rounds[0]}
    width = max(map(len, [*once, *first]))
    print(f"{'phase':<{width}}  first figure  each later one (fastest of {len(rounds) - 1})")
    for name, seconds in once.items():
        print(f"{name:<{width}}  {seconds:10.2f} s  {'-':>10}")
    for name in first:
        print(f"{name:<{width}}  {first[name]:10.2f} s  {later[name]:10.2f} s")
    made = [k for k in first if not k.startswith("  ")]
    print(f"{'as make figures runs it (the unindented rows)':<{width}}  "
          f"{sum(once.values()) + sum(first[k] for k in made):10.2f} s  {sum(later[k] for k in made):10.2f} s")
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
