"""Maps at the cost of their boundaries: a grid of runs computed coarse first, then refined only
where neighbouring cells disagree.

A map of outcomes over two parameters (or start coordinates) is mostly large uniform regions
separated by thin boundaries. `refine` computes the cells of a coarse lattice (every `coarse`-th
cell along each axis, and the last), then, level by level, splits every block of the lattice whose
labels disagree, and computes the new lattice points, down to single cells. A block whose corners,
and the lattice points round it out to `margin` blocks, all carry one label is filled with that
label without running it; its numeric columns are interpolated bilinearly from its corners. Cells
known in advance to be special (`seeds`) are run first, so that a block holding one is refined.

The result is the brute-force grid wherever a region is wider than the coarse lattice; what it can
miss is an island narrower than the lattice that touches none of the points round it.
`benchmarks/maps.py` measures agreement and work against brute force on the report's maps.

>>> import numpy as np
>>> truth = np.add.outer(np.arange(32), np.arange(32)) > 40          # a diagonal boundary
>>> def evaluate(idx):
...     return np.where(truth.ravel()[idx], "far", "near").astype(object), None
>>> grid = refine(32, evaluate, coarse=8)
>>> bool((grid.labels == np.where(truth, "far", "near")).all()), int(grid.computed.sum()) < 32 * 32
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._checks import positive_int


@dataclass
class RefinedGrid:
    """`labels[i, j]` for every cell of an n x n grid; `computed[i, j]` where the cell was run (the
    others were filled from a uniform block round them); `table` one row per cell (row-major), with
    the evaluated rows where computed and the `numeric` columns interpolated elsewhere."""

    labels: np.ndarray
    computed: np.ndarray
    table: pd.DataFrame | None
    levels: int


def lattice(n: int, stride: int) -> list:
    """Every `stride`-th index of 0..n-1, and n-1."""
    points = list(range(0, n, stride))
    return points if points[-1] == n - 1 else points + [n - 1]


def _refined(points: list) -> list:
    """The lattice with the midpoint of every gap of two or more cells added."""
    out = []
    for a, b in zip(points[:-1], points[1:]):
        out.append(a)
        if b - a >= 2:
            out.append((a + b) // 2)
    return out + [points[-1]]


def refine(n: int, evaluate, numeric=(), coarse: int = 8, margin: int = 1, seeds=()) -> RefinedGrid:
    """Label an n x n grid adaptively.

    Parameters
    ----------
    n : int
        Cells per side.
    evaluate : callable
        evaluate(flat_indices) -> (labels, table): the label of each cell (row-major index i * n + j)
        and, optionally, a DataFrame with one row per cell (None if there is no table).
    numeric : sequence of str
        Columns of the table to interpolate into the cells that are not run.
    coarse : int
        The coarse lattice's spacing, in cells (1: brute force).
    margin : int
        How many blocks round a block must agree with it before it is filled (0: its corners only).
    seeds : sequence of int
        Cells (row-major indices) to run with the coarse lattice because they are known in advance
        to be special (a start inside an obstacle, say): a block holding a run cell whose label
        differs from its corners' is refined, so such islands are not filled over.
    """
    n = positive_int("n", n)
    coarse = positive_int("coarse", coarse)
    if margin not in (0, 1, 2):
        raise ValueError(f"margin must be 0, 1 or 2, got {margin!r}")
    labels = np.empty((n, n), dtype=object)
    computed = np.zeros((n, n), dtype=bool)
    known = np.zeros((n, n), dtype=bool)
    values = {c: np.full((n, n), np.nan) for c in numeric}
    tables = []

    def run(cells) -> None:
        cells = sorted({c for c in cells if not computed[c]})
        if not cells:
            return
        flat = np.array([i * n + j for i, j in cells])
        got, table = evaluate(flat)
        for (i, j), label in zip(cells, got):
            labels[i, j] = label
        rows, cols = np.array(cells).T
        computed[rows, cols] = True
        known[rows, cols] = True
        if table is not None:
            table = table.set_axis(flat, axis=0)
            tables.append(table)
            for c in numeric:
                values[c][rows, cols] = table[c].to_numpy(dtype=float)

    ys = xs = lattice(n, coarse)
    run([(i, j) for i in ys for j in xs] + [divmod(int(k), n) for k in seeds])
    active = {(a, b) for a in range(len(ys) - 1) for b in range(len(xs) - 1)}
    levels = 0
    while active:
        levels += 1
        split = []
        for a, b in sorted(active):
            i0, i1, j0, j1 = ys[a], ys[a + 1], xs[b], xs[b + 1]
            near = {labels[ys[p], xs[q]]
                    for p in range(max(0, a - margin), min(len(ys), a + 2 + margin))
                    for q in range(max(0, b - margin), min(len(xs), b + 2 + margin))}
            inside = (slice(i0, i1 + 1), slice(j0, j1 + 1))
            near.update(labels[inside][computed[inside]])
            if len(near) == 1:
                _fill(labels, known, values, i0, i1, j0, j1)
            elif i1 - i0 >= 2 or j1 - j0 >= 2:
                split.append((i0, i1, j0, j1))
        new_ys, new_xs = _refined(ys), _refined(xs)
        pos_y = {v: k for k, v in enumerate(new_ys)}
        pos_x = {v: k for k, v in enumerate(new_xs)}
        active = set()
        cells = []
        for i0, i1, j0, j1 in split:
            rows = new_ys[pos_y[i0]:pos_y[i1] + 1]
            cols = new_xs[pos_x[j0]:pos_x[j1] + 1]
            cells += [(i, j) for i in rows for j in cols]
            active |= {(p, q) for p in range(pos_y[i0], pos_y[i1]) for q in range(pos_x[j0], pos_x[j1])}
        run(cells)
        # lattice points of the finer level that lie in filled blocks carry the fill's label already
        ys, xs = new_ys, new_xs
    if not known.all():   # every cell is a corner of some block or inside a filled one
        raise AssertionError("refine left cells unlabelled")
    table = None
    if tables:
        table = pd.concat(tables).sort_index().reindex(range(n * n))
        for c in numeric:
            table[c] = values[c].ravel()
        table["computed"] = computed.ravel()
    return RefinedGrid(labels=labels, computed=computed, table=table, levels=levels)


def _fill(labels, known, values, i0, i1, j0, j1) -> None:
    """Label the cells of block [i0, i1] x [j0, j1] that are not yet known with its corners' label;
    interpolate the numeric columns bilinearly from its corners."""
    block = (slice(i0, i1 + 1), slice(j0, j1 + 1))
    unknown = ~known[block]
    if not unknown.any():
        return
    labels[block][unknown] = labels[i0, j0]
    t = ((np.arange(i0, i1 + 1) - i0) / max(i1 - i0, 1))[:, None]
    u = ((np.arange(j0, j1 + 1) - j0) / max(j1 - j0, 1))[None, :]
    for v in values.values():
        guess = ((1 - t) * (1 - u) * v[i0, j0] + (1 - t) * u * v[i0, j1]
                 + t * (1 - u) * v[i1, j0] + t * u * v[i1, j1])
        v[block][unknown] = guess[unknown]
    known[block] = True
