"""Redraw time of the web edition's explorers (varp/web/static/explorer.js) in headless Chromium, and
the size they add to the site.

    make html && .venv/bin/python benchmarks/explorer_web.py             # 5 values a slider
    .venv/bin/python benchmarks/explorer_web.py --values 9

Each page (Fig 3's Kelly scene, 30,000 steps; Fig 17's S^2 scene, 1,000 steps) is opened from the
built site; each slider is then set to several values across its range, one change at a time, as a
student's drag does it (an `input` event), and the page's own clock gives each redraw: the run of the
JavaScript twin, the canvas drawn and the summary line written (`data-redraw-ms`, performance.now()).
The issue's target is 100 ms a redraw. The machine's load average is printed: on two busy cores every
time is longer.
"""

from __future__ import annotations

import argparse
import os
import statistics
from pathlib import Path

from varp.web.browser import chromium, open_page, serve

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "build" / "html"
LIMIT_MS = 100.0
MOVE = """([name, value]) => { const s = document.querySelector(`input[name="${name}"]`);
  s.value = value; s.dispatchEvent(new Event('input'));
  return Number(document.querySelector('.varp-explorer').getAttribute('data-redraw-ms')); }"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", type=int, default=5, help="values per slider (default 5)")
    args = parser.parse_args()
    if not (SITE / "explorer_kelly.html").is_file():
        raise SystemExit(f"{SITE}: no built explorers; run `make html` first")
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    sizes = {p.name: p.stat().st_size for p in [SITE / "explorer_kelly.html", SITE / "explorer_sphere.html",
                                                 SITE / "_static" / "explorer.js"]}
    for name, size in sizes.items():
        print(f"{name:22s} {size / 1024:7.1f} KiB")
    print(f"{'the explorers add':22s} {sum(sizes.values()) / 1024:7.1f} KiB to the site")
    with serve(SITE) as base, chromium() as context:
        for model in ("kelly", "sphere"):
            with open_page(context, base + f"explorer_{model}.html", base) as (page, problems):
                sliders = page.evaluate("() => Array.from(document.querySelectorAll('.explorer-sliders input'),"
                                        " s => [s.name, Number(s.min), Number(s.max)])")
                times = []
                for name, low, high in sliders:
                    for k in range(args.values):
                        value = low + (high - low) * (k + 0.5) / args.values
                        times.append((name, page.evaluate(MOVE, [name, value])))
                    page.click(".explorer-reset")
                ms = [t for _, t in times]
                worst = max(times, key=lambda t: t[1])
                print(f"{model:6s}: {len(ms)} redraws, median {statistics.median(ms):.1f} ms, max {worst[1]:.1f} ms "
                      f"({worst[0]}), {sum(t <= LIMIT_MS for t in ms)} of {len(ms)} within {LIMIT_MS:g} ms"
                      + (f"; page problems: {problems}" if problems else ""))


if __name__ == "__main__":
    main()
