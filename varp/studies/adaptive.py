"""Maps at the cost of their boundaries: a grid of runs computed coarse first, then refined only
where neighbouring cells disagree, then every boundary traced cell by cell.

A map of outcomes over two parameters (or start coordinates) is mostly large uniform regions
separated by thin boundaries. `refine` works in three steps.

1. Lattice. The cells of a coarse lattice (every `coarse`-th cell along each axis, and the last)
   are run, with the cells known in advance to be special (`seeds`).
2. Refinement. Level by level, every block of the lattice whose labels disagree is split and the
   new lattice points in it are run, down to single cells; a block whose corners (and the lattice
   points round it out to `margin` blocks) all carry one label is filled with that label without
   running it, its numeric columns interpolated bilinearly from its corners. A new point on a side
   of a split block whose two ends were run and agree takes their label the same way (that side is
   a one-dimensional block whose corners agree).
3. Trace. Every cell not run that touches a cell of another label, by a side or a corner, is run;
   again, until none is left. Every boundary between two labels then runs between run cells, so a
   boundary the lattice placed a cell off is moved to where it is, and a thread of one label one
   cell wide, which the lattice crosses without seeing, is followed from where it touches a
   boundary to its end. A run cell whose label differs from all eight of its neighbours' (an
   island of one cell, not a seed) shows that islands narrower than the lattice exist round it,
   where the lattice cannot see them: every cell within `coarse` cells of it is run, and the trace
   goes on.

What the result can still miss is an island narrower than the lattice that touches no lattice
point, no boundary and no island of one cell within a lattice spacing of it.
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

from ..checks import flag, positive_int

#: The offsets of a cell's eight neighbours: the four sharing a side, then the four sharing a corner.
NEIGHBOURS = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1))


@dataclass
class RefinedGrid:
    """`labels[i, j]` for every cell of an n x n grid; `computed[i, j]` where the cell was run (the
    others were filled from a uniform block or side round them); `table` one row per cell
    (row-major), with the evaluated rows where computed and the `numeric` columns interpolated
    elsewhere; `levels` the rounds of runs after the lattice (refinement levels, then trace rounds).

    >>> grid = refine(5, lambda idx: (np.full(len(idx), "a", dtype=object), None), coarse=4)
    >>> grid.computed.astype(int).tolist(), grid.table, grid.levels      # one label: its 4 corners run
    ([[1, 0, 0, 0, 1], [0, 0, 0, 0, 0], [0, 0, 0, 0, 0], [0, 0, 0, 0, 0], [1, 0, 0, 0, 1]], None, 1)
    """

    labels: np.ndarray
    computed: np.ndarray
    table: pd.DataFrame | None
    levels: int


def lattice(n: int, stride: int) -> list:
    """Every `stride`-th index of 0..n-1, and n-1.

    >>> lattice(10, 4), lattice(9, 4)
    ([0, 4, 8, 9], [0, 4, 8])
    """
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


def refine(n: int, evaluate, numeric=(), coarse: int = 8, margin: int = 0, seeds=(),
           trace: bool = True) -> RefinedGrid:
    """Label an n x n grid adaptively (the module's steps 1-3).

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
        The coarse lattice's spacing, in cells (1: brute force); also the radius round an island of
        one cell within which every cell is run.
    margin : int
        How many blocks round a block must agree with it before it is filled (0: its corners only).
    seeds : sequence of int
        Cells (row-major indices) to run with the coarse lattice because they are known in advance
        to be special (a start inside an obstacle, say): a block holding a run cell whose label
        differs from its corners' is refined, so such islands are not filled over.
    trace : bool
        Trace the boundaries and the islands of one cell (step 3); False stops after step 2.

    >>> def evaluate(idx):        # one label, and a column linear in the cell: interpolated exactly
    ...     return np.full(len(idx), "a", dtype=object), pd.DataFrame({"v": idx.astype(float)})
    >>> grid = refine(5, evaluate, numeric=("v",), coarse=4)
    >>> int(grid.computed.sum()), grid.table["v"].tolist()[:7], grid.table.columns.tolist()
    (4, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0], ['v', 'computed'])
    >>> refine(5, evaluate, margin=3)
    Traceback (most recent call last):
    ...
    ValueError: margin must be 0, 1 or 2, got 3
    """
    n = positive_int("n", n)
    coarse = positive_int("coarse", coarse)
    flag("trace", trace)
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

    seeded = np.zeros(n * n, dtype=bool)
    seeded[_cells("seeds", seeds, n * n)] = True
    ys = xs = lattice(n, coarse)
    run([(i, j) for i in ys for j in xs] + [divmod(int(k), n) for k in np.flatnonzero(seeded)])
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
            # the block's corners are known (run, or taken from the ends of a side that agree)
            cells += [(i, j) for i in rows for j in cols
                      if not (i in (i0, i1) and j in (j0, j1))
                      and not _side_agrees(labels, known, computed, values, i, j, i0, i1, j0, j1)]
            active |= {(p, q) for p in range(pos_y[i0], pos_y[i1]) for q in range(pos_x[j0], pos_x[j1])}
        run(cells)
        # lattice points of the finer level that lie in filled blocks carry the fill's label already
        ys, xs = new_ys, new_xs
    if not known.all():   # every cell is a corner of some block or inside a filled one
        raise AssertionError("refine left cells unlabelled")
    islands = seeded.reshape(n, n).copy()    # islands already answered (seeds need no answer)
    while trace:
        suspects = _touching_another(labels) & ~computed
        if not suspects.any():
            found = _islands(labels) & computed & ~islands
            if not found.any():
                break
            islands |= found
            i, j = np.ogrid[0:n, 0:n]
            for a, b in zip(*np.nonzero(found)):
                suspects |= (i - a) ** 2 + (j - b) ** 2 <= coarse ** 2
            suspects &= ~computed
            if not suspects.any():
                continue
        levels += 1
        run(list(zip(*np.nonzero(suspects))))
    table = None
    if tables:
        table = pd.concat(tables).sort_index().reindex(range(n * n))
        for c in numeric:
            table[c] = values[c].ravel()
        table["computed"] = computed.ravel()
    return RefinedGrid(labels=labels, computed=computed, table=table, levels=levels)


def _side_agrees(labels, known, computed, values, i, j, i0, i1, j0, j1) -> bool:
    """For a new point (i, j) of the split block [i0, i1] x [j0, j1]: True if it lies on a side of
    the block whose two ends were run and agree; it then takes their label (unless it is known
    already) and its numeric columns are interpolated linearly between them."""
    if i in (i0, i1):
        ends, t = ((i, j0), (i, j1)), (j - j0) / (j1 - j0)
    elif j in (j0, j1):
        ends, t = ((i0, j), (i1, j)), (i - i0) / (i1 - i0)
    else:
        return False
    if not (computed[ends[0]] and computed[ends[1]] and labels[ends[0]] == labels[ends[1]]):
        return False
    if not known[i, j]:
        labels[i, j] = labels[ends[0]]
        for v in values.values():
            v[i, j] = (1 - t) * v[ends[0]] + t * v[ends[1]]
        known[i, j] = True
    return True


def _neighbour_slices(di: int, dj: int, n: int) -> tuple:
    """(cells, their neighbours at offset (di, dj)): the two slices of an n x n grid that pair them."""
    return ((slice(max(0, -di), n - max(0, di)), slice(max(0, -dj), n - max(0, dj))),
            (slice(max(0, di), n - max(0, -di)), slice(max(0, dj), n - max(0, -dj))))


def _touching_another(labels) -> np.ndarray:
    """The cells that share a side or a corner with a cell of another label."""
    out = np.zeros(labels.shape, dtype=bool)
    for di, dj in NEIGHBOURS:
        cell, other = _neighbour_slices(di, dj, labels.shape[0])
        out[cell] |= labels[other] != labels[cell]
    return out


def _islands(labels) -> np.ndarray:
    """The cells whose label differs from all of their neighbours' (islands of one cell)."""
    alike = np.zeros(labels.shape, dtype=bool)
    for di, dj in NEIGHBOURS:
        cell, other = _neighbour_slices(di, dj, labels.shape[0])
        alike[cell] |= labels[other] == labels[cell]
    return ~alike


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


def _cells(name: str, cells, size: int) -> np.ndarray:
    """Row-major cell indices, checked: whole numbers in [0, size), else a ValueError naming them."""
    out = np.asarray(list(cells), dtype=object)
    bad = [c for c in out if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or not 0 <= c < size]
    if bad:
        raise ValueError(f"{name} must be cell indices, whole numbers in [0, {size}), got {bad[:3]!r}")
    return out.astype(int)
