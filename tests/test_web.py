"""The web edition's page generator (varp.web.pages, varp.web.site.layout), without Sphinx or a
browser: every paper figure gets a gallery entry with its caption, verdicts and sources; every claim
is on the claims page; the links between generated pages name anchors that exist. The built site
itself is tested in a browser by tests/browser (`make test-html`)."""

import re
import shutil
from pathlib import Path

import pytest

from varp.paths import DATA, FIGURES, ROOT
from varp.web import pages, site

PAPER = [p for p in (ROOT.parent / "shared" / "paper" / "varp-review.md",
                     Path("/work/shared/paper/varp-review.md")) if p.is_file()]


@pytest.fixture(scope="module")
def entries():
    return pages.gallery_entries()


def test_every_paper_figure_has_a_gallery_entry_with_its_caption(entries):
    captions = {r["figure"]: r["caption"] for r in pages.read_rows(DATA / "captions.csv")}
    assert [e["id"] for e in entries] == [f"fig{n:02d}" for n in range(2, 21)]
    gallery = pages.gallery_page(entries)
    for e in entries:
        assert e["caption"] == captions[e["id"]] and e["caption"] in gallery
        assert e["png"] == FIGURES / f"{e['id']}.png" and f"figures/{e['id']}.png" in gallery
        assert e["claims"] and e["summary"] != "no claims"
        assert e["notebook"] == ("03_kelly_experiments" if e["number"] <= 14 else "04_sphere_mvarp")
        assert f"## Figure {e['number']}\n" in gallery


def test_verdict_counts_are_the_claims_tables(entries):
    records = pages.claims_records()
    by_figure = sum(len(e["claims"]) for e in entries)
    paper = [r for r in records if r["table"] in ("kelly", "sphere") and re.fullmatch(r"fig\d\d[a-z]?", r["experiment"])]
    assert by_figure == len(paper)
    fig05 = next(e for e in entries if e["id"] == "fig05")
    assert fig05["summary"] == pages.verdict_summary(fig05["claims"])
    assert {c["verdict"] for c in fig05["claims"]} <= {"holds", "fails", "inconclusive"}
    assert any(r["verdict"] == "holds by construction" for r in records)  # Figs 7-8's bulge


def test_claims_page_lists_every_claim_with_its_support():
    records = pages.claims_records()
    tables = sorted(p.name.removesuffix("_claims.csv") for p in DATA.glob("*_claims.csv"))
    assert sorted({r["table"] for r in records}) == tables
    page = pages.claims_page(records)
    assert page.count("<tr id=\"claim-") == len(records) == len({r["id"] for r in records})
    support = pages.read_rows(DATA / "claim_support.csv")
    assert sum(1 for r in records if r["support"]) == len({(r["experiment"], r["claim"]) for r in support})
    assert all(r["support"].startswith("narrow ") and "; broad " in r["support"] for r in records if r["support"])
    assert 'id="claims-filter"' in page and 'class="claims-table sortable"' in page
    assert '<input id="claims-stated" type="checkbox" checked>' in page
    assert page.count('data-source="stated"') == sum(r["source"] == "stated" for r in records)


def test_the_claims_records_give_each_stated_kelly_claim_its_value_rule_and_finding():
    records = [r for r in pages.claims_records() if r["table"] in ("kelly", "sphere", "numerics", "profile")]
    assert records and all(r["value"] != "" and r["rule"] and r["verdict"].split()[0] in r["finding"] for r in records)
    other = [r for r in pages.claims_records() if r["table"] == "swarm"]
    assert all(r["value"] == "" and "notebook 01" in r["finding"] for r in other)


def test_the_index_opens_with_the_stated_claims_and_those_that_do_not_hold():
    records = pages.claims_records()
    index = pages.index_page()
    stated = [r for r in records if r["source"] == "stated"]
    assert f"Of its {len(stated)} stated claims" in index
    failing = [r for r in stated if r["verdict"] in ("fails", "inconclusive")]
    assert index.count('href="claims.html#claim-') == len(failing)


def test_links_between_generated_pages_name_existing_rows(entries):
    gallery = pages.gallery_page(entries)
    anchors = re.findall(r'href="tables/(\w+)\.html#([\w-]+)"', gallery)
    assert len(anchors) >= 19
    for table, anchor in set(anchors):
        assert f'id="{anchor}"' in pages.table_page(DATA / f"{table}.csv")
    claims = pages.claims_page(pages.claims_records())
    for anchor in set(re.findall(r'href="claims\.html#([\w-]+)"', gallery)):
        assert f'id="{anchor}"' in claims
    for name, anchor in set(re.findall(r'href="notebooks/(\w+)\.html#([\w-]+)"', gallery)):
        assert anchor in {a for _, a in pages.notebook_sections(ROOT / "notebooks" / f"{name}.ipynb")}


@pytest.mark.skipif(not PAPER, reason="the paper's text is not beside this clone")
def test_captions_are_the_papers_word_for_word():
    text = PAPER[0].read_text()
    quoted = {f"fig{int(n):02d}": " ".join(c.split())
              for n, c in re.findall(r"^\*\*Figure (\d+)\.\*\* (.*)$", text, flags=re.M)}
    for row in pages.read_rows(DATA / "captions.csv"):
        assert row["caption"] == quoted[row["figure"]], row["figure"]


def test_a_missing_figure_is_named(tmp_path):
    figures = tmp_path / "figures"
    figures.mkdir()
    for f in FIGURES.glob("fig*.png"):
        if f.name != "fig11.png":
            shutil.copy(f, figures / f.name)
    with pytest.raises(ValueError, match=r"fig11\.png: the figure is missing"):
        pages.gallery_entries(figures=figures)


def test_layout_writes_the_sources_only_where_told(tmp_path):
    src = tmp_path / "site-src"
    files = site.layout(src)
    assert all(src in f.parents for f in files)
    names = {str(f.relative_to(src)) for f in files}
    assert {"conf.py", "index.md", "gallery.md", "claims.md", "tables/index.md", "_static/claims.js",
            "_static/mathjax/tex-mml-chtml.js", "notebooks/03_kelly_experiments.ipynb"} <= names
    assert {f"figures/fig{n:02d}.png" for n in range(2, 21)} <= names
    stale = src / "tables" / "gone.md"
    stale.write_text("left over")
    assert site.layout(src) == files and not stale.exists()
    with pytest.raises(ValueError, match="must not be laid out inside"):
        site.layout(DATA / "site-src")
    assert not (DATA / "site-src").exists()
