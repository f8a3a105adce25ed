"""The generated pages of the web edition, as MyST markdown, from `data/`, `figures/` and `notebooks/`.

Nothing here needs Sphinx: every function returns text (or the records a page is made of), so the
pages can be checked without a build (tests/test_web.py). `varp.web.site` writes them out.

    gallery_entries()   Figures 2-20: our PNG, the paper's caption, our verdicts and their support,
                        the notebook section and the data rows behind each
    claims_records()    every claim of every data/*_claims.csv, with its source, measured value, rule,
                        verdict, support and finding
    index_page(), gallery_page(), claims_page(), table_page(), tables_index_page()

Links between generated pages are plain relative HTML links (``tables/kelly_experiments.html#row-fig02``),
checked by the browser test; headings of the notebooks are addressed by the ids docutils gives them.
"""

from __future__ import annotations

import html
import json
import re
from collections import Counter
from pathlib import Path

from docutils.nodes import make_id

from ..claims import CLAIM_TABLES, outward, read_claims, read_kinds
from ..manifest import paper_figures
from ..paths import DATA, FIGURES, ROOT
from ..tables import read_rows

NOTEBOOKS = ROOT / "notebooks"
REFERENCE = ("L. Bigelli, F. Polenta, S. Fiori, *Virtual Attractive-Repulsive Potentials Control Theory: "
             "A Review and an Extension to Riemannian Manifolds*, Symmetry **14**(2), 257 (2022)")
DOI = "10.3390/sym14020257"
PAPER_FIGURES = tuple(f"fig{n:02d}" for n in range(2, 21))
VERDICT_ORDER = ("holds", "fails", "inconclusive", "holds by construction", "fails by construction")


def comments(path) -> str:
    """The '#' comment lines at the top of a data/ table, joined (a table's own description)."""
    lines = []
    for line in Path(path).read_text().splitlines():
        if not line.lstrip().startswith("#"):
            break
        lines.append(line.lstrip()[1:].strip())
    return " ".join(lines)


def captions(data=DATA) -> dict:
    """{figure id: the paper's caption} from data/captions.csv, which must hold exactly Figures 2-20."""
    rows = read_rows(Path(data) / "captions.csv")
    found = {r["figure"]: r["caption"] for r in rows}
    missing = [f for f in PAPER_FIGURES if not found.get(f)]
    if missing or len(found) != len(rows):
        raise ValueError(f"{Path(data) / 'captions.csv'}: captions missing for {missing}, or a figure twice")
    return found


def support_of(data=DATA) -> dict:
    """{(experiment, claim): 'narrow share [ci_low, ci_high], typical; broad ...'} from
    data/claim_support.csv (one row per claim and prior)."""
    out = {}
    for r in read_rows(Path(data) / "claim_support.csv"):
        text = (f"{r['prior']} {float(r['holds_fraction']):.2f} {outward(float(r['ci_low']), float(r['ci_high']))}"
                + (f", {r['typical']}" if r["typical"] not in ("", "-") else ""))
        key = (r["experiment"], r["claim"])
        out[key] = f"{out[key]}; {text}" if key in out else text
    return out


def claims_records(data=DATA) -> list[dict]:
    """Every claim of every data/*_claims.csv: table, row number, experiment, claim, kind, verdict
    (with 'by construction' for a kind of that class), support (or ''), why, the notebook that judges it.

    >>> records = claims_records()
    >>> sorted({r["verdict"] for r in records})[:2], records[0]["table"]
    (['fails', 'holds'], 'attitude')
    """
    data = Path(data)
    kinds, support, out = read_kinds(data / "claim_kinds.csv"), support_of(data), []
    values = {(r["experiment"], r["claim"]): r for r in read_rows(data / "claim_values.csv")}
    tables = sorted(data.glob("*_claims.csv"))
    if not tables:
        raise ValueError(f"{data}: no *_claims.csv tables")
    for path in tables:
        table = path.name.removesuffix("_claims.csv")
        if table not in CLAIM_TABLES:
            raise ValueError(f"{path}: no notebook is known for this claims table (add it to "
                             "varp.claims.CLAIM_TABLES)")
        model, notebook = CLAIM_TABLES[table]
        for n, c in enumerate(read_claims(path, model, kinds), start=1):
            verdict = c["expected"] + (" by construction" if c["cls"] == "construction" else "")
            v = values.get((c["experiment"], c["claim"]))
            out.append(dict(table=table, row=n, id=f"claim-{table}-{n}", experiment=c["experiment"],
                            claim=c["claim"], kind=c["kind"], source=c["source"], verdict=verdict,
                            value=v["value"] if v else "", rule=v["rule"] if v else "",
                            support=support.get((c["experiment"], c["claim"]), ""), why=c["why"],
                            finding=finding(c, verdict, v, notebook[:2]), notebook=notebook))
    return out


def finding(claim: dict, verdict: str, value: dict | None, notebook: str) -> str:
    """A claim's finding in one sentence: what was measured against what, the verdict, and whether the
    kind's other readings agree (from data/claim_values.csv; the notebook that judges it otherwise).

    >>> finding(dict(metric="arrival_time"), "holds", dict(value="433", rule="not ratio to fig03 (220.0) < 1.0",
    ...         metric="arrival_time", agreement="robust", readings="clearly: holds (1.97)"), "03")
    'arrival_time = 433, read as not ratio to fig03 (220.0) < 1.0: holds; its other readings agree (clearly: holds (1.97)).'
    """
    if not value:
        return f"{verdict}, as notebook {notebook} measures it (its printed claims table gives the value)."
    text = f"{value['metric']} = {value['value']}, read as {value['rule']}: {verdict}"
    if value["readings"] in ("", "-"):
        return text + "; the kind has no other reading."
    if value["agreement"] == "robust":
        return text + f"; its other readings agree ({value['readings']})."
    return text + f"; under other readings it differs ({value['readings']})."


def verdict_summary(records: list[dict]) -> str:
    """'3 hold, 1 fails' for a list of claims (verdicts in a fixed order).

    >>> verdict_summary([{"verdict": "fails"}, {"verdict": "holds"}, {"verdict": "holds"}])
    '2 hold, 1 fails'
    >>> verdict_summary([{"verdict": "fails"}, {"verdict": "fails"}])
    '2 fail'
    """
    counts = Counter(r["verdict"] for r in records)
    words = {"holds": "hold", "fails": "fail", "holds by construction": "hold by construction",
             "fails by construction": "fail by construction"}
    parts = [f"{counts[v]} {words.get(v, v) if counts[v] > 1 else v}" for v in VERDICT_ORDER if counts[v]]
    return ", ".join(parts + [f"{n} {v}" for v, n in sorted(counts.items()) if v not in VERDICT_ORDER])


def notebook_sections(notebook) -> list[tuple[str, str]]:
    """(heading text, its HTML id) of every markdown heading of a notebook, in order."""
    cells = json.loads(Path(notebook).read_text())["cells"]
    out = []
    for cell in cells:
        if cell["cell_type"] == "markdown":
            for line in "".join(cell["source"]).splitlines():
                m = re.match(r"#{1,6}\s+(.*\S)", line)
                if m:
                    out.append((m.group(1), make_id(m.group(1))))
    return out


def figure_section(notebook, number: int) -> tuple[str, str]:
    """The heading of `notebook` that covers Figure `number` ('Figure 15 — ...' or 'Figures 11–14 — ...')."""
    for text, anchor in notebook_sections(notebook):
        m = re.match(r"Figures?\s+(\d+)(?:\s*[–-]\s*(\d+))?\b", text)
        if m and int(m.group(1)) <= number <= int(m.group(2) or m.group(1)):
            return text, anchor
    raise ValueError(f"{notebook}: no heading covers Figure {number}")


def own_experiment(figure: str, experiment: str) -> bool:
    """True for a figure's own row or panel ('fig15' and 'fig15a' of 'fig15'), not for a variant of ours.

    >>> [own_experiment("fig15", e) for e in ("fig15", "fig15c", "fig15_core", "fig150")]
    [True, True, False, False]
    """
    return re.fullmatch(re.escape(figure) + r"[a-z]?", experiment) is not None


def gallery_entries(data=DATA, figures=FIGURES, notebooks=NOTEBOOKS) -> list[dict]:
    """One record per figure of Figures 2-20: id, number, png path, caption, the table and notebook that
    make it, its data rows, the notebook section, its claims (and our variants' claims), verdict summary.

    >>> entries = gallery_entries()
    >>> [e["id"] for e in entries] == list(PAPER_FIGURES), entries[0]["notebook"], entries[-1]["rows"]
    (True, '03_kelly_experiments', ['fig20a', 'fig20b', 'fig20c', 'fig20d'])
    """
    data, figures, notebooks = Path(data), Path(figures), Path(notebooks)
    caption, records = captions(data), claims_records(data)
    declared = paper_figures(data / "figures.csv")        # the manifest: notebook, table and rows
    if tuple(declared) != PAPER_FIGURES:
        raise ValueError(f"{data / 'figures.csv'}: the paper's figures must be {PAPER_FIGURES}, got {tuple(declared)}")
    out = []
    for fig, row in declared.items():
        png = figures / f"{fig}.png"
        if not png.is_file():
            raise ValueError(f"{png}: the figure is missing (make figures makes it)")
        table, rows = row["experiment_tables"][0].removesuffix(".csv"), list(row["rows"])
        notebook = row["notebook"].removesuffix(".ipynb")
        section, anchor = figure_section(notebooks / f"{notebook}.ipynb", int(fig[3:]))
        claims = [r for r in records if r["table"] == table.removesuffix("_experiments")]
        own = [r for r in claims if own_experiment(fig, r["experiment"])]
        variants = [r for r in claims if r["experiment"].startswith(fig + "_")]
        pdf = png.with_suffix(".pdf")
        out.append(dict(id=fig, number=int(fig[3:]), png=png, pdf=pdf if pdf.is_file() else None,
                        caption=caption[fig], table=table,
                        rows=rows, notebook=notebook, section=section, anchor=anchor, claims=own,
                        variants=variants, summary=verdict_summary(own) or "no claims"))
    return out


# ---------------------------------------------------------------- markdown and HTML helpers

def md_escape(text: str) -> str:
    """Plain text made safe for MyST markdown: every markup character backslash-escaped.

    >>> md_escape("C_a * 2 | $x$")
    'C\\\\_a \\\\* 2 \\\\| \\\\$x\\\\$'
    """
    return re.sub(r"([\\`*_{}\[\]<>()#+!|$~:])", r"\\\1", text)


def link(href: str, text: str) -> str:
    """An inline HTML link (raw in MyST, so the href stays exactly as written)."""
    return f'<a href="{html.escape(href)}">{html.escape(text)}</a>'


def html_id(value: str) -> str:
    """A string made into an HTML id: letters, digits, '-' and '_' kept, anything else '-'.

    >>> html_id("fig15a"), html_id("a b/c")
    ('fig15a', 'a-b-c')
    """
    return re.sub(r"[^A-Za-z0-9_-]", "-", value) or "-"


def raw_html(body: str) -> str:
    """A MyST raw-HTML block, its fence longer than any run of backticks in `body`.

    >>> raw_html("<b>x</b>")
    '```{raw} html\\n<b>x</b>\\n```\\n'
    """
    fence = "`" * max([3] + [len(run) + 1 for run in re.findall(r"`+", body)])
    return f"{fence}{{raw}} html\n{body}\n{fence}\n"


def html_table(columns: list, rows: list[list], row_ids: list | None = None, table_id: str = "",
               css: str = "", row_data: list | None = None) -> str:
    """A plain HTML table; cells are escaped text, or HTML when given as ('html', markup). `row_data`
    gives each row `data-*` attributes ({"source": "stated"} -> data-source="stated").

    >>> print(html_table(["a", "b"], [["x<y", ("html", "<i>z</i>")]], ["row-1"]))
    <table>
    <thead><tr><th>a</th><th>b</th></tr></thead>
    <tbody>
    <tr id="row-1"><td>x&lt;y</td><td><i>z</i></td></tr>
    </tbody>
    </table>
    """
    def cell(value):
        return value[1] if isinstance(value, tuple) else html.escape(str(value))
    def open_row(i):
        attrs = f' id="{row_ids[i]}"' if row_ids else ""
        attrs += "".join(f' data-{k}="{html.escape(str(v))}"' for k, v in (row_data[i] if row_data else {}).items())
        return f"<tr{attrs}>"
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "\n".join(open_row(i) + "".join(f"<td>{cell(v)}</td>" for v in row) + "</tr>"
                     for i, row in enumerate(rows))
    attrs = (f' id="{table_id}"' if table_id else "") + (f' class="{css}"' if css else "")
    return f"<table{attrs}>\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}\n</tbody>\n</table>"


# ---------------------------------------------------------------- pages

def figure_link(experiment: str) -> str:
    """The gallery anchor of the paper's figure an experiment belongs to ('fig03_alpha01' -> 'gallery.html#fig03'),
    or the claims page for one that belongs to none.

    >>> figure_link("fig03_alpha01"), figure_link("swarm_regimes")
    ('gallery.html#fig03', 'claims.html')
    """
    m = re.match(r"fig(\d\d)", experiment)
    return f"gallery.html#fig{m.group(1)}" if m and f"fig{m.group(1)}" in PAPER_FIGURES else "claims.html"


def headline(records: list[dict]) -> list[str]:
    """The index's headline: the paper's stated claims counted, and the table of those that do not hold."""
    stated = [r for r in records if r["source"] == "stated"]
    failing = [r for r in stated if r["verdict"] in ("fails", "inconclusive")]
    rows = [[("html", link(figure_link(r["experiment"]), r["experiment"])),
             ("html", link(f"claims.html#{r['id']}", r["claim"])), ("html", verdict_badge(r["verdict"])),
             r["value"] or "–", r["rule"] or "–", r["support"] or "–"] for r in failing]
    return [f"**The verdict on the paper.** Of its {len(stated)} stated claims, {verdict_summary(stated)} "
            f"(the {len(records) - len(stated)} others are implied by a figure or ours: "
            f"{link('claims.html', 'the claims page')} has them all). The stated claims that do not hold:", "",
            raw_html(f'<div class="table-scroll">{html_table(["figure", "claim", "verdict", "value", "rule", "support [95 % CI]"], rows, css="claims-table headline")}</div>'),
            ""]


def index_page(notebooks=NOTEBOOKS, data=DATA) -> str:
    """The index: the paper's reference, the headline verdict, what the site holds, and the chapters."""
    chapters = sorted(Path(notebooks).glob("*.ipynb"))
    if not chapters:
        raise ValueError(f"{notebooks}: no notebooks")
    titles = [notebook_sections(nb)[0][0] for nb in chapters]
    lines = ["# varp-report: the web edition", "",
             f"A reproducible report of {REFERENCE}, doi:{link('https://doi.org/' + DOI, DOI)}.", "",
             "Every figure of the paper is re-made from the caption's parameters, and every claim the paper makes "
             "about a figure is checked. The chapters below are the project's notebooks, shown as committed "
             "(with the outputs the tests check; nothing is re-run to build this site).", "",
             *headline(claims_records(data)),
             f"- {link('gallery.html', 'The gallery')}: Figures 2–20 beside the paper's captions and our verdicts",
             f"- {link('claims.html', 'The claims')}: every claim with its verdict and support, to filter and sort",
             f"- {link('tables/index.html', 'The data tables')}: every table of `data/`, each row with an anchor",
             f"- Explorers, for teachers and students: {link('explorer_kelly.html', 'the Kelly robot of Fig 3')} and "
             f"{link('explorer_sphere.html', 'M-VARP on the sphere, Fig 17')}, re-run in the browser as a slider moves",
             f"- {link('docs/developers.html', 'For developers')}: the layout of the code, the tests, the build, "
             "the speed, the dependencies, and what we found beyond the paper",
             "", "## Chapters", ""]
    lines += [f"{n}. {link('notebooks/' + nb.stem + '.html', md_title(t))}"
              for n, (nb, t) in enumerate(zip(chapters, titles), start=1)]
    lines += ["", "```{toctree}", ":hidden:", ":caption: Chapters", ""]
    lines += [f"notebooks/{nb.stem}" for nb in chapters]
    lines += ["```", "", "```{toctree}", ":hidden:", ":caption: The results", "", "gallery", "claims",
              "tables/index", "explorer_kelly", "explorer_sphere", "```", "", "```{toctree}", ":hidden:", ":caption: For developers", "",
              "docs/developers", "```", ""]
    return "\n".join(lines)


def md_title(text: str) -> str:
    """A notebook heading as link text: markdown code marks dropped."""
    return text.replace("`", "")


def gallery_page(entries: list[dict]) -> str:
    """The gallery: each figure beside the paper's caption, our verdicts (with support) and its sources."""
    lines = ["---", "hide-toc: true", "---", "", "# Gallery: Figures 2–20", "",
             "Each of the paper's Figures 2–20 as we re-make it, beside the paper's caption (quoted word for word, "
             "`data/captions.csv`), our verdicts on the paper's claims about it, each with its support: the share of "
             "200 draws of the values the paper leaves unstated in which the claim holds, with a 95 % interval "
             f"({link('tables/claim_support.html', 'claim_support.csv')}). "
             f"Every claim, with the reason for its reading, is on {link('claims.html', 'the claims page')}.", "",
             raw_html('<nav class="gallery-jump">' + " ".join(
                 f'<a href="#{e["id"]}">Figure {e["number"]} '
                 f'<span class="badge badge-{"fails" if any(c["verdict"] in ("fails", "inconclusive") for c in e["claims"]) else "holds"}">'
                 f'{html.escape(e["summary"])}</span></a>' for e in entries) + "</nav>"), ""]
    for e in entries:
        rows = ", ".join(link(f"tables/{e['table']}.html#row-{html_id(r)}", r) for r in e["rows"])
        lines += [f"({e['id']})=", f"## Figure {e['number']}", "", "::::{container} gallery-item", "",
                  ":::{container} gallery-figure",
                  f"```{{image}} figures/{e['png'].name}", f":alt: Figure {e['number']}, as we re-make it",
                  "```", "", f"Full size: {{download}}`PNG <figures/{e['png'].name}>`"
                  + (f", {{download}}`PDF <figures/{e['png'].stem}.pdf>`" if e["pdf"] else "") + ".",
                  ":::", "", ":::{container} gallery-text",
                  f"**The paper's caption.** {e['caption']}", "",
                  f"**Our verdicts:** <span class=\"verdict-summary\">{html.escape(e['summary'])}</span>", ""]
        if e["claims"]:
            lines += [raw_html(claims_mini_table(e["claims"])), ""]
        if e["variants"]:
            lines += ["Our variants of it: " + "; ".join(
                f"{html.escape(v)} ({verdict_summary([r for r in e['variants'] if r['experiment'] == v])})"
                for v in dict.fromkeys(r["experiment"] for r in e["variants"])) + ".", ""]
        lines += ["**Where it is made:** "
                  + link(f"notebooks/{e['notebook']}.html#{e['anchor']}",
                         f"notebook {e['notebook'][:2]}, § {md_title(e['section'])}")
                  + f"; data row{'s' if len(e['rows']) > 1 else ''} {rows} of `data/{e['table']}.csv`.",
                  ":::", "", "::::", ""]
    return "\n".join(lines)


def claims_mini_table(claims: list[dict]) -> str:
    """A figure's claims in the gallery: claim (linked to the claims page), verdict, support."""
    rows = [[("html", link(f"claims.html#{c['id']}", c["claim"])),
             ("html", f'<span class="verdict verdict-{html_id(c["verdict"])}">{html.escape(c["verdict"])}</span>'),
             c["support"] or "–"] for c in claims]
    return html_table(["claim", "verdict", "support [95 % CI]"], rows, css="gallery-claims")


CLAIM_COLUMNS = ("table", "experiment", "claim", "source", "kind", "value", "rule", "verdict",
                 "support [95 % CI]", "finding")
#: The sources of a claim, as the claims page's filter names them.
SOURCE_WORDS = {"stated": "a sentence of the paper", "implied": "a figure shows it, the text does not say it",
                "ours": "a variant, a control, a study beyond the paper"}


def verdict_badge(verdict: str) -> str:
    return f'<span class="verdict verdict-{html_id(verdict)}">{html.escape(verdict)}</span>'


def folded(text: str, width: int = 90) -> tuple:
    """Long text folded into a <details> whose summary is its first words (short text as it is)."""
    if len(text) <= width:
        return ("html", html.escape(text))
    cut = text.rfind(" ", 0, width)
    head = text[:cut if cut > 0 else width]
    return ("html", f"<details><summary>{html.escape(head)} …</summary>{html.escape(text)}</details>")


def source_counts(records: list[dict]) -> str:
    """'stated: 66 hold, 15 fail ...; implied: ...; ours: ...' of a list of claims."""
    return "; ".join(f"{s}: {verdict_summary([r for r in records if r['source'] == s]) or 'none'}"
                     for s in SOURCE_WORDS)


def claims_page(records: list[dict]) -> str:
    """The claims page: one table of every claim (its source, kind, measured value, rule, verdict,
    support and finding), a "stated claims only" filter on by default, a text filter and sortable
    columns (static/claims.js)."""
    rows = [[("html", link(f"notebooks/{r['notebook']}.html", r["table"])),
             ("html", link(f"tables/{r['table']}_claims.html#row-{r['row']}", r["experiment"])),
             ("html", f"<details><summary>{html.escape(r['claim'])}</summary>{html.escape(r['why'])}</details>"),
             r["source"], r["kind"], r["value"] or "–", r["rule"] or "–", ("html", verdict_badge(r["verdict"])),
             r["support"] or "–", folded(r["finding"])] for r in records]
    controls = ('<p class="claims-controls"><label><input id="claims-stated" type="checkbox" checked> '
                'stated claims only</label> <label for="claims-filter">Filter: </label>'
                '<input id="claims-filter" type="search" placeholder="a word: fails, fig08, reaches ..." '
                'autocomplete="off"> <span id="claims-count"></span></p>')
    ids = [r["id"] for r in records]
    # each row says its source, for the "stated claims only" box
    table = html_table(list(CLAIM_COLUMNS), rows, ids, table_id="claims", css="claims-table sortable",
                       row_data=[{"source": r["source"]} for r in records])
    return "\n".join([
        "---", "hide-toc: true", "---", "", "# The claims", "",
        f"Every claim of the report, by source: {source_counts(records)}. *Stated*: "
        f"{SOURCE_WORDS['stated']} (quoted when you open the claim); *implied*: {SOURCE_WORDS['implied']}; "
        f"*ours*: {SOURCE_WORDS['ours']}. Only the stated ones are verdicts on the paper, so the table opens "
        "on them; untick the box for all. A verdict is our run's; `value` and `rule` are what was measured "
        "and what the claim's kind asks of it; the support, where notebook 07 measured it, is the share of "
        "draws of the unstated values in which the claim holds, under the narrow and the broad prior. "
        "Type into the box to keep the rows that contain the text; click a column's header to sort by it.", "",
        raw_html(controls + "\n" + f'<div class="table-scroll">{table}</div>'), ""])


def table_page(path) -> str:
    """One data table as a page: its description (its '#' lines) and its rows, each with an anchor:
    ``row-<id>`` when the first column's values are distinct, else (and always for a claims table, which
    the claims page links to by row) ``row-<n>`` (n counts from 1)."""
    path = Path(path)
    rows = read_rows(path)
    if not rows:
        raise ValueError(f"{path}: the table has no rows")
    columns = list(rows[0])
    firsts = [r[columns[0]] for r in rows]
    keyed = len(set(firsts)) == len(firsts) and all(firsts) and not path.name.endswith("_claims.csv")
    ids = [f"row-{html_id(v)}" for v in firsts] if keyed else [f"row-{n}" for n in range(1, len(rows) + 1)]
    about = comments(path)
    table = html_table(columns, [[folded(r[c]) for c in columns] for r in rows], ids, css="data-table")
    return "\n".join([f"# {path.name}", "", md_escape(about) if about else f"The table `data/{path.name}`.", "",
                      f"{len(rows)} rows; each row has an anchor (`#{ids[0]}`, ...); long text folds (click it).", "",
                      raw_html(f'<div class="table-scroll">{table}</div>'), ""])


def tables_index_page(paths: list) -> str:
    """The list of the data tables, each linked to its page."""
    names = [Path(p).stem for p in paths]
    return "\n".join(["# The data tables", "", "Every table of `data/`, as committed:", ""]
                     + [f"- {link(n + '.html', n + '.csv')}" for n in names]
                     + ["", "```{toctree}", ":hidden:", ""] + names + ["```", ""])
