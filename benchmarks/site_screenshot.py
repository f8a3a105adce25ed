"""A full-page screenshot of the web edition's gallery, to look at what a reader sees.

    .venv/bin/python benchmarks/site_screenshot.py [SITE] [OUT]

serves SITE (default build/html; `make html` builds it) on a local port and writes OUT (default
build/gallery.png), a full-page PNG of gallery.html in headless Chromium, and OUT's first screen
(build/gallery_top.png). It uses the browser test's own server and browser (varp.web.browser).
"""

import sys
import time
from pathlib import Path

from varp.web.browser import chromium, open_page, serve

ROOT = Path(__file__).resolve().parents[1]


def main(site=ROOT / "build" / "html", out=ROOT / "build" / "gallery.png") -> None:
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    with serve(site) as base, chromium() as context:
        with open_page(context, base + "gallery.html", base) as (page, problems):
            page.screenshot(path=str(out), full_page=True)
            page.screenshot(path=str(out.with_name(out.stem + "_top.png")), full_page=False)
            size = page.evaluate("() => [document.documentElement.scrollWidth, document.documentElement.scrollHeight]")
    print(f"{out}: {size[0]} x {size[1]} px page, in {time.perf_counter() - start:.1f} s"
          + (f"; problems: {problems}" if problems else ""))


if __name__ == "__main__":
    main(*sys.argv[1:3])
