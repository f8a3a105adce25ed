"""The built site in a real browser: a local HTTP server of build/html and headless Chromium.

One code path for the browser test (tests/browser/test_site.py) and the screenshot
(benchmarks/site_screenshot.py):

    serve(root)          a context: a ThreadingHTTPServer of `root` on a free port of 127.0.0.1, in a
                         thread; yields the base URL ('http://127.0.0.1:PORT/')
    chromium()           a context: Debian's Chromium (/usr/bin/chromium, or $VARP_CHROMIUM) driven
                         headless by Playwright (no browser download: `playwright install` is never run)
    open_page(b, url)    a new page at `url`, once loaded, its maths typeset by MathJax and its images decoded;
                         returns (page, problems): console errors, page errors and requests that left
                         the local server, as they happen
    html_pages(root)     every HTML page of the site, as paths relative to `root`
"""

from __future__ import annotations

import functools
import os
import threading
from contextlib import contextmanager
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from playwright.sync_api import sync_playwright

CHROMIUM = Path(os.environ.get("VARP_CHROMIUM", "/usr/bin/chromium"))
#: The built web edition the browser tests open (`make html`'s build/html, or $VARP_SITE).
SITE = Path(os.environ.get("VARP_SITE", Path(__file__).resolve().parents[2] / "build" / "html"))
# Resolves once MathJax 3 (loaded deferred) has typeset the page (its start-up promise, which
# includes the first typesetting); at once on a page without maths. Rejects after 30 s.
WAIT_FOR_MATHS = """() => new Promise((resolve, reject) => {
  if (!document.querySelector('script[src*="mathjax/tex-mml-chtml.js"]')) { resolve("no maths"); return; }
  const timer = setTimeout(() => reject(new Error("MathJax did not typeset the page within 30 s")), 30000);
  const poll = () => (window.MathJax && MathJax.startup && MathJax.startup.promise)
    ? MathJax.startup.promise.then(() => { clearTimeout(timer); resolve("typeset"); }, reject)
    : setTimeout(poll, 50);
  poll();
})"""
# Every image loaded (lazy ones too) and decoded, whether or not decoding succeeds.
DECODE_IMAGES = """() => Promise.all(Array.from(document.images, img => {
  img.loading = "eager";
  return img.decode().catch(() => null);
}))"""


class _QuietHandler(SimpleHTTPRequestHandler):
    """A static file handler that does not log every request to stderr."""

    def log_message(self, format, *args):  # noqa: A002 (the base class's name)
        pass


@contextmanager
def serve(root):
    """Serve `root` over HTTP on a free port of 127.0.0.1 in a thread; yields the base URL.

    >>> with serve("no/such/site") as url:
    ...     pass
    Traceback (most recent call last):
    ...
    ValueError: no/such/site: no built site here (no index.html); run `make html` first
    """
    root = Path(root)
    if not (root / "index.html").is_file():
        raise ValueError(f"{root}: no built site here (no index.html); run `make html` first")
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_QuietHandler, directory=str(root)))
    thread = threading.Thread(target=server.serve_forever, name="site-server", daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


@contextmanager
def chromium(executable=CHROMIUM, width: int = 1400, height: int = 900):
    """Debian's Chromium, headless, under Playwright; yields a browser context of the given viewport.

    >>> with chromium("/no/such/chromium") as context:
    ...     pass
    Traceback (most recent call last):
    ...
    ValueError: /no/such/chromium: no Chromium there; install Debian's package: apt-get install -y chromium
    """
    executable = Path(executable)
    if not executable.is_file():
        raise ValueError(f"{executable}: no Chromium there; install Debian's package: apt-get install -y chromium")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(executable), headless=True)
        try:
            context = browser.new_context(viewport={"width": width, "height": height})
            yield context
            context.close()
        finally:
            browser.close()


@contextmanager
def open_page(context, url: str, base: str | None = None):
    """Open `url` in a new page of `context`; wait for load, maths and images; close it on leaving.

    Yields (page, problems): a list, filled as the page runs, of console errors, uncaught page
    errors and requests to anywhere but `base` (the local server; data: and blob: URLs are local).
    """
    page = context.new_page()
    problems: list[str] = []
    page.on("console", lambda msg: problems.append(f"console {msg.type}: {msg.text}")
            if msg.type == "error" else None)
    page.on("pageerror", lambda err: problems.append(f"page error: {err}"))
    if base:
        page.on("request", lambda req: None if req.url.startswith((base, "data:", "blob:"))
                else problems.append(f"remote request: {req.url}"))
    page.on("requestfailed", lambda req: problems.append(f"failed request: {req.url}"))
    page.on("response", lambda res: problems.append(f"HTTP {res.status}: {res.url}") if res.status >= 400 else None)
    try:
        page.goto(url, wait_until="load")
        page.evaluate(WAIT_FOR_MATHS)
        page.evaluate(DECODE_IMAGES)
        yield page, problems
    finally:
        page.close()


def html_pages(root) -> list[str]:
    """Every .html file under `root`, relative to it, sorted ('index.html', 'notebooks/01_...html', ...).

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     Path(tmp, "notebooks", "_static").mkdir(parents=True)
    ...     for name in ("index.html", "notebooks/01_swarm.html", "notebooks/_static/x.html", "notebooks/a.txt"):
    ...         _ = Path(tmp, name).write_text("<p>VARP</p>")
    ...     html_pages(tmp)
    ['index.html', 'notebooks/01_swarm.html']
    """
    root = Path(root)
    return sorted(str(p.relative_to(root)) for p in root.rglob("*.html") if "_static" not in p.parts)
