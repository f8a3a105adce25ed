"""The web edition: a static site of the report, for readers who never run `make` (`make html`).

The notebooks are shown as committed, with the outputs nbval checks (nothing is re-executed); the
pages around them are generated from `data/` and `figures/`, so they cannot drift from the tables:

    pages.py     the generated pages as MyST markdown: the index (the paper's reference, the
                 chapters), the gallery (Figures 2-20 beside the paper's captions, our verdicts, the
                 section and the data row that make each), the claims page, one page per table
    site.py      lays out build/site-src (pages, notebooks, figures, MathJax, and a conf.py that
                 imports conf.py below), then runs sphinx-build into a clean build/html
    conf.py      the Sphinx configuration (myst-nb with execution off, furo, MathJax 3 served locally)
    browser.py   a local server of the built site and headless Chromium, for the browser test
                 (tests/browser) and the screenshot (benchmarks/site_screenshot.py)
    static/      the claims table's filter and sort (claims.js) and the site's style sheet

`python -m varp.web [OUT]` builds the site (default build/html). Nothing here writes into `data/`,
`figures/` or `notebooks/`: they are read and copied.
"""
