"""The built web edition (build/html, `make html`) in headless Chromium: every page opens without a
console error, fetches nothing from another host, decodes every image and links only to files (and
ids) that exist; the gallery's maths is typeset; the claims page filters and sorts.

Run with `make test-html` (it builds the site first); plain `make test` does not collect this folder.
"""

import re
from functools import lru_cache
from pathlib import Path
from urllib.parse import unquote, urldefrag, urljoin, urlsplit

import pytest

from varp.web.browser import SITE, html_pages, open_page

ROOT = Path(__file__).resolve().parents[2]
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
    assert len([p for p in PAGES if p.startswith("notebooks/")]) == len(list((ROOT / "notebooks").glob("*.ipynb")))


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
        page.uncheck("#claims-stated")   # all the claims, ours too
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


STATED_ROWS = """() => Array.from(document.querySelectorAll("#claims tbody tr"))
  .filter(row => !row.hidden && row.offsetParent !== null).map(row => row.dataset.source)"""


def test_the_claims_page_opens_on_the_papers_stated_claims(site):
    context, base = site
    with open_page(context, urljoin(base, "claims.html"), base) as (page, problems):
        assert page.is_checked("#claims-stated")
        shown = page.evaluate(STATED_ROWS)
        total = page.locator("#claims tbody tr").count()
        stated = page.locator('#claims tbody tr[data-source="stated"]').count()
        assert shown == ["stated"] * stated and 0 < stated < total
        assert page.locator("#claims-count").inner_text() == f"{stated} of {total} claims (the paper's stated claims)"
        # every row gives its measured value, rule and finding; a stated Kelly claim has its value
        header = page.locator("#claims thead th").all_inner_texts()
        assert header[3:8] == ["source", "kind", "value", "rule", "verdict"] and header[-1] == "finding"
        row = page.locator('#claims tbody tr[data-source="stated"]:has-text("fig03")').first
        assert row.locator("td").nth(5).inner_text() != "–"
        page.uncheck("#claims-stated")
        assert len(page.evaluate(STATED_ROWS)) == total
        assert not problems


def test_the_index_opens_with_the_verdict_on_the_paper(site):
    context, base = site
    with open_page(context, urljoin(base, "index.html"), base) as (page, problems):
        text = page.locator("article").inner_text()
        assert "The verdict on the paper." in text and "stated claims" in text
        rows = page.locator("table.headline tbody tr")
        assert rows.count() > 5
        hrefs = [rows.nth(i).locator("td a").first.get_attribute("href") for i in range(rows.count())]
        assert all(re.fullmatch(r"gallery\.html#fig\d\d|claims\.html", h) for h in hrefs), hrefs
        assert not problems


WIDTHS = """() => ({page: document.documentElement.scrollWidth, window: window.innerWidth,
  boxes: Array.from(document.querySelectorAll(".table-scroll"), b => b.getBoundingClientRect().right)})"""


@pytest.mark.parametrize("width", [1400, 900])
@pytest.mark.parametrize("name", ["index.html", "claims.html", "gallery.html", "tables/kelly_claims.html",
                                  "tables/unstated_priors.html"])
def test_no_page_is_wider_than_the_window(site, name, width):
    """Wide tables scroll inside their own box; the page itself never scrolls sideways."""
    context, base = site
    with open_page(context, urljoin(base, name), base) as (page, problems):
        page.set_viewport_size({"width": width, "height": 900})
        page.wait_for_timeout(200)
        w = page.evaluate(WIDTHS)
        assert w["page"] <= w["window"] + 1, f"{name} at {width} px: the page is {w['page']} px wide"
        assert all(right <= w["window"] + 1 for right in w["boxes"]), w
        assert not problems


def test_gallery_figures_are_full_width_with_a_jump_list_and_downloads(site):
    context, base = site
    with open_page(context, urljoin(base, "gallery.html"), base) as (page, problems):
        jumps = page.locator(".gallery-jump a")
        assert jumps.count() == 19 and page.locator(".gallery-jump .badge").count() == 19
        article = page.locator("article").bounding_box()["width"]
        widths = [page.locator(".gallery-figure img").nth(i).bounding_box()["width"] for i in range(19)]
        assert min(widths) >= 0.9 * article, (min(widths), article)
        hrefs = page.eval_on_selector_all(".gallery-figure a", "els => els.map(a => a.getAttribute('href'))")
        assert len([h for h in hrefs if h.endswith(".png")]) == 19 and len([h for h in hrefs if h.endswith(".pdf")]) == 19
        assert not problems


VERDICT_IN_VIEW = """() => {
  const pre = Array.from(document.querySelectorAll("pre")).find(p => /^\\s*experiment\\s+verdict/.test(p.textContent));
  if (!pre) { return null; }
  const node = pre.firstChild && pre.firstChild.nodeType === 3 ? pre.firstChild : pre.querySelector("span") || pre;
  const text = pre.textContent, at = text.indexOf("verdict");
  const range = document.createRange();
  const walker = document.createTreeWalker(pre, NodeFilter.SHOW_TEXT);
  let seen = 0, n;
  while ((n = walker.nextNode())) {
    if (seen + n.length > at) { range.setStart(n, at - seen); range.setEnd(n, at - seen + 7); break; }
    seen += n.length;
  }
  const box = pre.getBoundingClientRect(), word = range.getBoundingClientRect();
  return {word: word.right, box: box.right};
}"""


def test_a_notebook_page_shows_the_claims_verdict_without_scrolling(site):
    context, base = site
    with open_page(context, urljoin(base, "notebooks/03_kelly_experiments.html"), base) as (page, problems):
        seen = page.evaluate(VERDICT_IN_VIEW)
        assert seen is not None and seen["word"] <= seen["box"], seen
        assert not problems
