"""nbval settings for the notebooks: compare text outputs only, and write no figure files.

HTML renderings and stderr are not compared: HTML duplicates the text/plain output with markup that
varies between library versions, and stderr carries only warnings and log lines (a notebook's
results are printed to stdout). Images are never compared by nbval.

nbval runs each notebook as committed, with one change, made the way papermill injects parameters:
the `parameters` cell ends with `figures_dir = None` (NBVAL_PARAMETERS), so that no figure is saved
as a PNG and a PDF that no test reads (the saving, not the simulations, was most of nbval's time).
Every figure is still built and every claim judged and printed; `make figures` saves them.
"""

import re

NBVAL_PARAMETERS = {"figures_dir": None}


def pytest_collectstart(collector):
    path = getattr(collector, "path", None)
    if path is not None and path.suffix == ".ipynb":
        collector.skip_compare += ("text/html", "stderr", "application/javascript")


def with_parameters(source: str, parameters: dict = NBVAL_PARAMETERS) -> str:
    """A parameters cell's source with each of `parameters` that it defines set anew at its end.

    >>> with_parameters('figures_dir = "../build/figures"  # where\\nworkers = 2')
    'figures_dir = "../build/figures"  # where\\nworkers = 2\\n# nbval (notebooks/conftest.py), as papermill would inject:\\nfigures_dir = None'
    >>> with_parameters("seed = 2022")
    'seed = 2022'
    >>> with_parameters('figures_dir: str = "x"').endswith("figures_dir = None")     # annotated, for --help-notebook
    True
    """
    lines = [f"{name} = {value!r}" for name, value in parameters.items()
             if re.search(rf"^{re.escape(name)}\s*(:[^=\n]*)?=", source, flags=re.MULTILINE)]
    if not lines:
        return source
    return "\n".join([source, "# nbval (notebooks/conftest.py), as papermill would inject:", *lines])


def pytest_itemcollected(item):
    cell = getattr(item, "cell", None)
    if cell is not None and "parameters" in cell.get("metadata", {}).get("tags", []):
        cell.source = with_parameters(cell.source)
