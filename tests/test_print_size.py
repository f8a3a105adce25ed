"""Every committed figure is laid out for the report's page, and every paper figure carries its verdicts.

`varp.saving.save_figure` refuses a figure wider than 7.2 in, taller than 9 in or with text under 7 pt
(`varp.figures.print_check`, which these tests also try on figures that break each rule), and writes the
smallest font and the verdicts it drew into the file's metadata. Here every file of figures/ is read
back: its size from the file itself (the PNG's pixels and dpi, the PDF's page box), its smallest font
from the metadata, and, for each of the paper's figures, the verdict of every claim about it (as its
claims table records it) from the PDF's text.
"""

import re

import matplotlib.figure
import pytest
from PIL import Image

from varp.claims import CLAIM_TABLES, read_claims
from varp.figures import PAGE_HEIGHT, PAGE_WIDTH, SMALLEST_FONT, print_check
from varp.manifest import read_manifest
from varp.paths import DATA, FIGURES

PNGS = sorted(FIGURES.glob("*.png"))
PDFS = sorted(FIGURES.glob("*.pdf"))
MANIFEST = read_manifest()
FONT = re.compile(r"smallest font ([0-9.]+) pt")


ESCAPES = {b"n": b"\n", b"r": b"\r", b"t": b"\t", b"b": b"\b", b"f": b"\f"}


def _unescape(raw: bytes) -> str:
    """A PDF literal string's text: its backslash escapes (\\n, \\(, \\ddd, ...) undone."""
    def one(m):
        c = m.group(1)
        return bytes([int(c, 8)]) if c[:1].isdigit() else ESCAPES.get(c, c)
    return re.sub(rb"\\([0-7]{1,3}|.)", one, raw, flags=re.S).decode("latin-1")


def pdf_info(path) -> dict:
    """The literal strings of a PDF's information dictionary (matplotlib writes it uncompressed)."""
    raw = path.read_bytes()
    out = {}
    for key in (b"Subject", b"Keywords"):
        m = re.search(rb"/" + key + rb" \(((?:\\.|[^\\)])*)\)", raw, re.S)
        if m:
            out[key.decode()] = _unescape(m.group(1))
    box = re.search(rb"/MediaBox \[\s*0 0 ([0-9.]+) ([0-9.]+)\s*\]", raw)
    out["size"] = (float(box.group(1)) / 72.0, float(box.group(2)) / 72.0)
    return out


def test_there_are_figures_to_check():
    assert len(PNGS) >= 50 and len(PDFS) >= 25


@pytest.mark.parametrize("path", PNGS, ids=lambda p: p.name)
def test_every_png_fits_the_page_with_no_text_under_7_pt(path):
    with Image.open(path) as im:
        dpi = im.info["dpi"][0]
        width, height = im.size[0] / dpi, im.size[1] / dpi
        comment = im.text.get("Comment", "")
    assert width <= PAGE_WIDTH + 0.01 and height <= PAGE_HEIGHT + 0.01, (width, height)
    font = FONT.search(comment)
    assert font, f"{path.name} was not saved by varp.saving.save_figure (no font record)"
    assert float(font.group(1)) >= SMALLEST_FONT


@pytest.mark.parametrize("path", PDFS, ids=lambda p: p.name)
def test_every_pdf_has_the_pngs_layout_and_no_text_under_7_pt(path):
    info = pdf_info(path)
    with Image.open(path.with_suffix(".png")) as im:
        png = (im.size[0] / im.info["dpi"][0], im.size[1] / im.info["dpi"][0])
        description = im.text.get("Description", "")
    assert info["size"] == pytest.approx(png, abs=0.01)          # one layout: the same page
    assert float(FONT.search(info["Keywords"]).group(1)) >= SMALLEST_FONT
    assert info.get("Subject", "") == description                # the same verdicts drawn


def _verdicts_of(figure: str) -> list:
    """'experiment: verdict: claim' for every claim about `figure` (its rows, the panels on S^2) in the
    claims tables the manifest (data/figures.csv) gives it, with the verdict each table records (and
    its notebook holds the run to): the Kelly robot's corridor claims too; not notebook 05's claims on
    the scheme or notebook 07's on the profile, which name a figure but judge other runs."""
    row = MANIFEST[figure]
    mine = set(row["rows"]) | {figure}
    out = []
    for table in row["claims_tables"]:
        model = CLAIM_TABLES[table.removesuffix("_claims.csv")][0]
        out += [f"{c['experiment']}: {c['expected']}: {c['claim']}"
                for c in read_claims(DATA / table, model) if c["experiment"] in mine]
    return out


@pytest.mark.parametrize("path", [FIGURES / f"{f}.pdf" for f, r in MANIFEST.items() if "pdf" in r["formats"]],
                         ids=lambda p: p.name)
def test_every_paper_figure_carries_its_claims_verdicts(path):
    lines = pdf_info(path).get("Subject", "").splitlines()
    assert sorted(lines) == sorted(_verdicts_of(path.stem))


def test_print_check_refuses_what_does_not_fit_the_page():
    fig = matplotlib.figure.Figure(figsize=(PAGE_WIDTH, 3))
    fig.text(0.1, 0.5, "seven points", fontsize=7)
    assert print_check(fig) == 7
    with pytest.raises(ValueError, match="under 7 pt"):
        small = matplotlib.figure.Figure(figsize=(PAGE_WIDTH, 3))
        small.subplots().set_xlabel("a label at 6.5 pt", fontsize=6.5)
        print_check(small)
    with pytest.raises(ValueError, match="at most 7.2 x 9 in"):
        print_check(matplotlib.figure.Figure(figsize=(7.3, 3)))
    with pytest.raises(ValueError, match="at most 7.2 x 9 in"):
        print_check(matplotlib.figure.Figure(figsize=(7.2, 9.1)))
    with pytest.raises(ValueError, match="cut at the figure's edge"):
        wide = matplotlib.figure.Figure(figsize=(PAGE_WIDTH, 3))
        wide.suptitle("a title far too long for the page " * 5, fontsize=9)
        print_check(wide)
