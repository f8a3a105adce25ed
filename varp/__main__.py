"""Command line of the build: `python -m varp split TABLE OUT_DIR` and `python -m varp ids TABLE`.

`split` writes one JSON file per row of an experiment table into OUT_DIR, rewriting only the rows
that changed, so `make figures` reruns only their figures; `ids` prints the table's row ids. The tables
split are those of the manifest (`data/figures.csv`) whose rows are figures (`varp.manifest.split_tables`);
each one's schema is its part's (`TABLES`). (The numba
warm-up is `python -m varp.warm`, apart, so that a split does not import numba.)
"""

from __future__ import annotations

import sys
from pathlib import Path

from .kelly.setups import KELLY_DESCRIPTIVE, KELLY_SCHEMA
from .manifest import split_tables
from .mvarp.setups import SPHERE_SCHEMA
from .tables import read_table, split_rows

TABLES = {"kelly_experiments.csv": (KELLY_SCHEMA, KELLY_DESCRIPTIVE, "experiment"),
          "sphere_experiments.csv": (SPHERE_SCHEMA, (), "panel")}


def main(argv) -> None:
    if len(argv) >= 2 and argv[0] in ("split", "ids"):
        table = Path(argv[1])
        if table.name not in split_tables():
            raise SystemExit(f"{table.name} is not a table of data/figures.csv whose rows are figures "
                             f"(those are {', '.join(split_tables())})")
        if table.name not in TABLES:
            raise SystemExit(f"no schema for {table}")
        schema, descriptive, id_column = TABLES[table.name]
        if argv[0] == "ids":
            print(" ".join(read_table(table, schema, id_column, descriptive)))
            return
        if len(argv) < 3:
            raise SystemExit(__doc__)
        for p in split_rows(table, Path(argv[2]), schema, descriptive, id_column):
            print(f"updated {p}")
        return
    raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
