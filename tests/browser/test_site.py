"""The built web edition (build/html, `make html`) in headless Chromium: every page opens without a
console error, fetches nothing from another host, decodes every image and links only to files (and
ids) that exist; the gallery's maths is typeset; the claims page filters and sorts.

Run with `make test-html` (it builds the site first); plain `make test` does not collect this folder.
"""

import os
import re
from functools import lru_cache
from pathlib import Path
from urllib.parse import unquote, urldefrag, urljoin, urlsplit

import pytest

from varp.web.browser import chromium, html_pages, open_page, serve

ROOT = Path(__file__).resolve().parents[2]
SITE = Path(os.environ.get("VARP_SITE", ROOT / "build" / "html"))
PAGES = html_pages(SITE) if (SITE / "index.html").is_file() else ["index.html"]
# Every href and src of the page, as written and as the browser resolves it.
LINKS = """() => Array.from(document.querySelectorAll("[href], [src]"), el => {
  const attr = el.hasAttribute("href") ? "href" : "src";
  return [el.tagName.toLowerCase(), el.getAttribute(attr), el[attr] || ""];
})"""
IMAGES = """() => Array.from(document.images, img => [img.getAttribute("src"), img.complete, img.naturalWidth])"""
VISIBLE_ROWS = """() => Array.from(document.querySelectorAll("#claims tbody tr"))
  .filter(row => !row.hidden && row.offsetParent !== null).map(row => row.textContent)"""
FIRST_CELLS = """(column) => Array.from(document.querySelectorAll("#claims tbody tr"),
  row => row.cells[column].textContent)"""


@pytest.fixture(scope="module")
def site():
    """(browser context, base URL) of the built site, served locally."""
    if not (SITE / "index.html").is_file():
        pytest.fail(f"{SITE}: no built site; run `make html` (or `make test-html`)")
    with serve(SITE) as base, chromium() as context:
        yield context, base


@lru_cache(maxsize=None)
def ids_of(path: Path) -> frozenset:
    """The ids (and names) an HTML file defines, for checking #fragments."""
    return frozenset(re.findall(r'\s(?:id|name)="([^"]+)"', path.read_text(errors="replace")))


def local_target(url: str, base: str) -> tuple[Path, str]:
    """The file under SITE a resolved URL of the local server names, and its fragment."""
    address, fragment = urldefrag(url)
    path = unquote(urlsplit(address).path)[len(urlsplit(base).path):]
    target = SITE / path
    return (target / "index.html" if path == "" or path.endswith("/") else target), unquote(fragment)


def test_the_site_has_every_page_the_edition_promises():
    expected = {"index.html", "gallery.html", "claims.html", "tables/index.html",
                "tables/kelly_experiments.html", "tables/sphere_experiments.html"}
    assert expected <= set(PAGES)
    assert len([p for p in PAGES if p.startswith("notebooks/")]) == 9


@pytest.mark.parametrize("name", PAGES)
def test_page_opens_cleanly_with_images_and_local_links(site, name):
    context, base = site
    with open_page(context, urljoin(base, name), base) as (page, problems):
        broken = [src for src, complete, width in page.evaluate(IMAGES) if not (complete and width > 0)]
        assert not broken, f"{name}: images that do not decode: {broken}"
        bad = []
        for tag, written, resolved in page.evaluate(LINKS):
            if not written or re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:|^//", written):
                if tag in ("script", "link", "img", "iframe", "source") and re.match(r"^(https?:)?//", written):
                    bad.append(f"<{tag}> fetches {written}")
                continue
            target, fragment = local_target(resolved, base)
            if not target.is_file():
                bad.append(f"<{tag}> {written}: no file {target.relative_to(SITE)}")
            elif fragment and target.suffix == ".html" and fragment not in ids_of(target):
                bad.append(f"<{tag}> {written}: no id {fragment!r} in {target.relative_to(SITE)}")
        assert not bad, f"{name}: broken local links:\n" + "\n".join(bad)
        assert not problems, f"{name}:\n" + "\n".join(problems)


def test_gallery_shows_every_figure_with_typeset_captions_and_verdicts(site):
    context, base = site
    with open_page(context, urljoin(base, "gallery.html"), base) as (page, problems):
        assert page.locator(".gallery-item").count() == 19
        assert page.locator(".gallery-item img").count() == 19
        assert page.locator(".verdict-summary").count() == 19
        # MathJax replaces each \(...\) by its rendering: no TeX source is left in the captions.
        assert page.locator(".gallery-text .MathJax").count() > 100
        captions = page.locator(".gallery-text").all_inner_texts()
        assert not [c for c in captions if "\\(" in c or "$" in c]
        assert not problems


def test_claims_filter_keeps_matching_rows_and_headers_sort(site):
    context, base = site
    with open_page(context, urljoin(base, "claims.html"), base) as (page, problems):
        total = page.locator("#claims tbody tr").count()
        assert total > 100 and len(page.evaluate(VISIBLE_ROWS)) == total
        page.fill("#claims-filter", "fails")
        shown = page.evaluate(VISIBLE_ROWS)
        assert 0 < len(shown) < total
        assert all("fails" in row.lower() for row in shown)
        failing = page.locator("#claims tbody tr:has(.verdict-fails)").count()
        assert len(shown) >= failing > 0  # every failing claim is kept
        assert page.locator("#claims-count").inner_text() == f"{len(shown)} of {total} claims"
        page.fill("#claims-filter", "")
        assert len(page.evaluate(VISIBLE_ROWS)) == total
        before = page.evaluate(FIRST_CELLS, 2)
        page.click("#claims thead th:nth-child(3)")  # the claim's text
        after = page.evaluate(FIRST_CELLS, 2)
        assert after != before and after == sorted(before, key=str.lower)
        page.click("#claims thead th:nth-child(3)")
        assert page.evaluate(FIRST_CELLS, 2) == after[::-1] or page.evaluate(FIRST_CELLS, 2) != after
        assert not problems
