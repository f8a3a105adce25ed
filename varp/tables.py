"""Reading the experiment tables of `data/`: one row per experiment, every parameter in a column, and
three provenance columns that say where each value comes from.

- ``stated``: the columns whose values the paper states (caption, text or section 3.1);
- ``chosen``: the columns whose values the paper leaves out and we chose;
- ``why``: why the chosen values are what they are.

Every parameter column is named in exactly one of ``stated`` and ``chosen``, so no value can slip in
without its provenance. A missing or malformed cell raises a `ValueError` naming the file, the row
and the column.

Column kinds: ``str``, ``float``, ``int``, and ``floats`` (space-separated numbers, for lists such
as several obstacles' positions; an empty cell is an empty list).

`split_rows` writes one JSON file per row, which `make figures` uses to rerun only the rows that
changed (`python -m varp split TABLE OUT_DIR`).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from .checks import MAX_MAGNITUDE
from .io import write_text

PROVENANCE = ("stated", "chosen", "why")


def parse_cell(kind: str, text, where: str):
    """Convert one cell (or an override value) to its kind; `where` names it in error messages."""
    if kind == "str":
        if text is None or str(text).strip() == "":
            raise ValueError(f"{where}: missing value")
        return str(text).strip()
    if kind == "floats":
        if isinstance(text, (list, tuple)):
            items = list(text)
        elif isinstance(text, (int, float)) and not isinstance(text, bool):
            items = [text]
        else:
            items = str(text if text is not None else "").split()
        return tuple(_number(item, where, f" (in {text!r})") for item in items)
    if text is None or (isinstance(text, str) and text.strip() == ""):
        raise ValueError(f"{where}: missing value")
    if isinstance(text, bool):
        raise ValueError(f"{where}: {text!r} is not a number")
    value = _number(text, where)
    if kind == "float":
        return value
    if kind == "int":
        if not value.is_integer():
            raise ValueError(f"{where}: {text!r} is not a whole number")
        return int(value)
    raise ValueError(f"unknown column kind {kind!r}")


def _number(text, where: str, context: str = "") -> float:
    """A finite float no larger than MAX_MAGNITUDE, or a ValueError naming the cell."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: {text!r} is not a number{context}") from None
    if not math.isfinite(value):
        raise ValueError(f"{where}: {text!r} is not finite")
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"{where}: {text!r} is beyond {MAX_MAGNITUDE:g} in size")
    return value


def read_rows(path, columns=()) -> list[dict]:
    """The rows of a CSV table of data/ (lines starting with '#' are comments), as dicts of stripped
    text; the table must have the columns `columns`.

    >>> from varp.paths import DATA
    >>> read_rows(DATA / "captions.csv", ["figure", "caption"])[0]["figure"]
    'fig02'
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such table")
    with path.open(newline="") as fh:
        reader = csv.DictReader(row for row in fh if not row.lstrip().startswith("#"))
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        return [{k: (v or "").strip() for k, v in raw.items()} for raw in reader]


def read_table(path, schema: dict, id_column: str = "experiment", descriptive: tuple = ()) -> dict:
    """Read a data table into {experiment id: {column: value}}, checking every cell and its provenance.

    `schema` maps each column to its kind. The table must hold exactly the schema's columns plus
    `id_column` and the provenance columns. `descriptive` columns (a figure's name, a label) are
    text for the reader, not parameters, and need no provenance.
    """
    path = Path(path)
    if not path.exists():
        raise ValueError(f"{path}: no such data table")
    with path.open(newline="") as fh:
        reader = csv.DictReader(row for row in fh if not row.lstrip().startswith("#"))
        header = reader.fieldnames or []
        expected = [id_column, *schema, *PROVENANCE]
        missing = [c for c in expected if c not in header]
        extra = [c for c in header if c not in expected]
        if missing or extra:
            raise ValueError(f"{path}: columns do not match the schema "
                             f"(missing: {missing or 'none'}; unknown: {extra or 'none'})")
        rows = {}
        for line_no, raw in enumerate(reader, start=2):
            if None in raw or any(v is None for v in raw.values()):
                raise ValueError(f"{path}, row {line_no}: wrong number of cells")
            exp_id = raw[id_column].strip()
            where = f"{path}, row {line_no} ({id_column} {exp_id or '?'})"
            if not exp_id:
                raise ValueError(f"{where}, column {id_column!r}: missing value")
            if exp_id in rows:
                raise ValueError(f"{where}: duplicate {id_column} {exp_id!r}")
            row = {col: parse_cell(kind, raw[col], f"{where}, column {col!r}")
                   for col, kind in schema.items()}
            stated = raw["stated"].split()
            chosen = raw["chosen"].split()
            for col in stated + chosen:
                if col not in schema or col in descriptive:
                    raise ValueError(f"{where}, provenance: {col!r} is not a parameter column")
            both = sorted(set(stated) & set(chosen))
            unlisted = [c for c in schema
                        if c not in stated and c not in chosen and c not in descriptive]
            if both:
                raise ValueError(f"{where}, provenance: {both} are both stated and chosen")
            if unlisted:
                raise ValueError(f"{where}, provenance: {unlisted} are neither stated nor chosen")
            if chosen and not raw["why"].strip():
                raise ValueError(f"{where}, column 'why': chosen values need a reason")
            row.update(stated=tuple(stated), chosen=tuple(chosen), why=raw["why"].strip())
            rows[exp_id] = row
    return rows


def pick(rows: dict, experiment, path="table") -> dict:
    """The row of `experiment`, or a ValueError listing the known ids."""
    if experiment not in rows:
        raise ValueError(f"experiment {experiment!r} is not in {path}; known: {', '.join(rows)}")
    return dict(rows[experiment])


def with_overrides(row: dict, schema: dict, overrides: dict, experiment: str) -> tuple[dict, dict]:
    """Apply the non-None `overrides` to a row; returns (new row, the overrides actually applied). The
    new row names its overridden columns in `overridden` (figures mark them *).

    >>> row, applied = with_overrides({"alpha": 0.2, "h": 0.01, "chosen": ("h",)}, {"alpha": "float", "h": "float"},
    ...                               {"alpha": 0.5, "h": None}, "fig03")
    >>> row["alpha"], row["overridden"], row["chosen"], applied
    (0.5, ('alpha',), ('h',), {'alpha': 0.5})
    """
    applied = {}
    row = dict(row)
    for name, value in (overrides or {}).items():
        if value is None:
            continue
        if name not in schema:
            raise ValueError(f"override {name!r} is not a parameter of the table; "
                             f"parameters: {', '.join(schema)}")
        row[name] = parse_cell(schema[name], value, f"parameter {name} (experiment {experiment})")
        applied[name] = row[name]
    if applied:
        # what a figure or table of this run shows: the run's values, the overridden ones marked, and
        # no longer marked as ours (a value the user set is neither the paper's nor our choice)
        row["overridden"] = tuple(applied)
        row["chosen"] = tuple(c for c in row.get("chosen", ()) if c not in applied)
    return row, applied


def read_settings(path, model: str) -> dict:
    """Analysis settings of one model from a `name, value, unit, why` table (rows `model` = ...).

    These are the values our metrics need that the paper does not give (what counts as 'arrived', a
    collision radius, ...); like every choice, each has its reason beside it.
    """
    path = Path(path)
    out = {}
    with path.open(newline="") as fh:
        reader = csv.DictReader(row for row in fh if not row.lstrip().startswith("#"))
        for line_no, raw in enumerate(reader, start=2):
            if (raw.get("model") or "").strip() != model:
                continue
            where = f"{path}, row {line_no}"
            name = (raw.get("name") or "").strip()
            if not name:
                raise ValueError(f"{where}, column 'name': missing value")
            if not (raw.get("why") or "").strip():
                raise ValueError(f"{where}, column 'why': a setting needs its reason")
            out[name] = parse_cell("float", raw.get("value"), f"{where}, column 'value'")
    if not out:
        raise ValueError(f"{path}: no settings for model {model!r}")
    return out


def spread(values: tuple, n: int, name: str, where: str) -> tuple:
    """One value per obstacle: `values` as given, or its single value repeated n times."""
    if len(values) == n:
        return values
    if len(values) == 1:
        return values * n
    raise ValueError(f"{where}: {name} has {len(values)} values for {n} obstacles "
                     "(give one value for all, or one each)")


def split_rows(table: Path, out_dir: Path, schema: dict, descriptive: tuple = (),
               id_column: str = "experiment") -> list[Path]:
    """Write one JSON file per row into `out_dir`, rewriting a file only when its row changed.

    `make figures` makes each figure depend on its row's file, so editing one row of a table reruns
    only that figure.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for exp_id, row in read_table(table, schema, id_column, descriptive).items():
        path = out_dir / f"{exp_id}.json"
        text = json.dumps(row, sort_keys=True, indent=1) + "\n"
        if not path.exists() or path.read_text() != text:
            write_text(path, text)
            written.append(path)
    return written
