"""The manifest of the report's figures, `data/figures.csv`: the one place a figure is declared.

A row names a figure (its file in figures/), the notebook and the `make figures` batch that make it,
the data/ tables behind it (experiment tables, the rows it draws, claims tables), the files it is made
as, and the paper's figure it reproduces. The Makefile's figure lists and batches, the web edition's
gallery, `python -m varp split` and the tests all read it (showyourwork! declares each figure once in
the same spirit), so adding a figure is one row here and its row in the experiment table.

    read_manifest(path)       every row, checked: unique figures, known batches and formats, notebooks
                              and tables that exist
    figures_of(batch)         the figures of one batch, in the manifest's order
    paper_figures()           {paper figure id: row} for the paper's Figures 2-20
    split_tables()            the experiment tables whose rows make one figure each (split by make)

>>> rows = read_manifest()
>>> rows["fig15"]["rows"], rows["fig15"]["formats"], rows["fig15"]["paper_figure"]
(('fig15a', 'fig15b', 'fig15c', 'fig15d'), ('png', 'pdf'), 'Figure 15')
"""

from __future__ import annotations

from pathlib import Path

from .paths import DATA, ROOT
from .tables import read_rows

MANIFEST = DATA / "figures.csv"
COLUMNS = ("figure", "notebook", "batch", "experiment_tables", "rows", "claims_tables", "formats",
           "paper_figure")
#: The batches of `make figures` (the Makefile runs each one's notebook; kelly and sphere split in two).
BATCHES = ("kelly", "sphere", "swarm", "numerics", "support", "fleets", "lie", "maps", "robot")
FORMATS = ("png", "pdf")
#: The batches whose figures are one experiment-table row each (or a figure's panels), split by make.
PER_ROW = ("kelly", "sphere")


def read_manifest(path=MANIFEST) -> dict:
    """{figure: row} of the manifest, every row checked; a list column (experiment_tables, rows,
    claims_tables, formats) is a tuple of its space-separated words.

    Raises a ValueError naming the file, the figure and the column for a figure twice, an unknown
    batch or format, or a notebook or table that does not exist.

    >>> list(read_manifest())[:3]
    ['fig02', 'fig03', 'fig03_alpha01']
    """
    path = Path(path)
    out = {}
    for r in read_rows(path):
        if tuple(r) != COLUMNS:
            raise ValueError(f"{path}: the columns must be {', '.join(COLUMNS)}, got {', '.join(r)}")
        fig = r["figure"]
        if not fig or fig in out:
            raise ValueError(f"{path}: figure {fig!r} is empty or declared twice")
        row = {c: tuple(r[c].split()) if c in ("experiment_tables", "rows", "claims_tables", "formats") else r[c]
               for c in COLUMNS}
        if row["batch"] not in BATCHES:
            raise ValueError(f"{path}: {fig}: batch {row['batch']!r} is not one of {BATCHES}")
        if not row["formats"] or set(row["formats"]) - set(FORMATS) or "png" not in row["formats"]:
            raise ValueError(f"{path}: {fig}: formats {r['formats']!r} must be png, or png pdf")
        if not (ROOT / "notebooks" / row["notebook"]).is_file():
            raise ValueError(f"{path}: {fig}: notebook {row['notebook']!r} is not in notebooks/")
        for column in ("experiment_tables", "claims_tables"):
            for table in row[column]:
                if not (path.parent / table).is_file():
                    raise ValueError(f"{path}: {fig}: {column} names {table!r}, which is not in {path.parent}")
        out[fig] = row
    return out


def figures_of(batch: str, path=MANIFEST) -> list[str]:
    """The figures of one `make figures` batch, in the manifest's order.

    >>> figures_of("lie")
    ['attitude_slews']
    >>> figures_of("kelly ")
    Traceback (most recent call last):
    ...
    ValueError: batch 'kelly ' is not one of ('kelly', 'sphere', 'swarm', 'numerics', 'support', 'fleets', 'lie', 'maps', 'robot')
    """
    if batch not in BATCHES:
        raise ValueError(f"batch {batch!r} is not one of {BATCHES}")
    return [f for f, r in read_manifest(path).items() if r["batch"] == batch]


def paper_figures(path=MANIFEST) -> dict:
    """{figure: row} of the figures that reproduce one of the paper's (Figures 2-20), in order.

    >>> figs = paper_figures()
    >>> len(figs), list(figs)[0], list(figs)[-1]
    (19, 'fig02', 'fig20')
    """
    return {f: r for f, r in read_manifest(path).items() if r["paper_figure"]}


def split_tables(path=MANIFEST) -> list[str]:
    """The experiment tables whose rows are figures (or a figure's panels): make splits them row by
    row so that editing one row reruns only its figure.

    >>> split_tables()
    ['kelly_experiments.csv', 'sphere_experiments.csv']
    """
    tables = []
    for r in read_manifest(path).values():
        if r["batch"] in PER_ROW:
            tables += [t for t in r["experiment_tables"] if t not in tables]
    return tables
