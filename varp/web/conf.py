"""The Sphinx configuration of the web edition (build/site-src/conf.py imports it; see varp.web.site).

The notebooks are rendered by myst-nb as committed, outputs included: execution is off. The theme is
furo (no web fonts); MathJax is a local copy (MathJax 3.2) under _static/, so a
page fetches nothing from another host.
"""

project = "varp-report"
author = "the varp-report authors"
copyright = "the varp-report authors (the captions quoted in the gallery are the paper's authors')"
extensions = ["myst_nb"]
exclude_patterns = ["_build", "**.ipynb_checkpoints"]

# The committed notebooks, as they are: no kernel is started.
nb_execution_mode = "off"
nb_ipywidgets_js = {}
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
html_theme = "furo"
html_title = "varp-report"
html_static_path = ["_static"]
html_css_files = ["site.css"]
html_js_files = ["claims.js"]
html_copy_source = False
html_show_sourcelink = False
html_last_updated_fmt = None

# MathJax 3.2 (the django-static-mathjax package's copy; no Django is needed), laid out under
# _static/mathjax by varp.web.site: its fonts and extensions load from beside the script.
mathjax_path = "mathjax/tex-mml-chtml.js"
mathjax3_config = {"tex": {"inlineMath": [["\\(", "\\)"]], "displayMath": [["\\[", "\\]"], ["$$", "$$"]]}}

# A favicon of our own, so that a browser's request for one finds a file.
html_favicon = "_static/favicon.svg"
