"""Adaptive maps (varp.studies.adaptive, varp.studies.maps): the refined grid is the brute-force grid
but for islands narrower than its lattice, at a fraction of the work."""

import numpy as np
import pandas as pd
import pytest

from varp.studies.adaptive import lattice, refine
from varp.studies.maps import agreement, outcome_map


def labeller(truth, numeric=None):
    calls = []

    def evaluate(idx):
        calls.append(len(idx))
        labels = truth.ravel()[idx].astype(object)
        if numeric is None:
            return labels, None
        return labels, pd.DataFrame({"value": numeric.ravel()[idx], "label": labels})
    return evaluate, calls


def test_lattice_holds_both_ends():
    assert lattice(10, 4) == [0, 4, 8, 9]
    assert lattice(9, 4) == [0, 4, 8]
    assert lattice(5, 1) == [0, 1, 2, 3, 4]


@pytest.mark.parametrize("margin", [0, 1])
def test_a_disc_is_found_exactly_and_cheaply(margin):
    n = 64
    i, j = np.mgrid[0:n, 0:n]
    truth = np.where((i - 30.3) ** 2 + (j - 20.7) ** 2 < 15.0 ** 2, "in", "out")
    evaluate, calls = labeller(truth)
    grid = refine(n, evaluate, coarse=8, margin=margin)
    assert (grid.labels == truth).all()
    assert grid.computed.sum() == sum(calls) < 0.5 * n * n     # each cell run at most once
    assert grid.computed[::8, ::8].all() and grid.computed[-1, -1]


def test_an_island_between_lattice_points_is_missed_only_when_small():
    n = 64
    truth = np.full((n, n), "sea", dtype=object)
    truth[3:6, 3:6] = "island"          # 3 x 3 cells, between the lattice points 0 and 8
    grid = refine(n, labeller(truth)[0], coarse=8, margin=0)
    assert (grid.labels == "island").sum() == 0 and np.mean(grid.labels == truth) > 0.997
    truth[2:9, 2:9] = "island"          # reaches the lattice point (8, 8): found, and all of it
    grid = refine(n, labeller(truth)[0], coarse=8, margin=0)
    assert (grid.labels == truth).all()


def test_coarse_one_is_brute_force():
    rng = np.random.default_rng(1)
    truth = rng.choice(["a", "b"], size=(20, 20)).astype(object)
    grid = refine(20, labeller(truth)[0], coarse=1)
    assert grid.computed.all() and (grid.labels == truth).all()


def test_numeric_columns_are_run_where_computed_and_bilinear_elsewhere():
    n = 33
    i, j = np.mgrid[0:n, 0:n]
    truth = np.where(i + j < 70, "a", "b").astype(object)     # uniform: every block is filled
    value = 2.0 * i - 0.5 * j + 3.0                             # bilinear interpolation is exact
    evaluate, _ = labeller(truth, value)
    grid = refine(n, evaluate, numeric=("value",), coarse=8)
    assert grid.computed.sum() == 25                           # the 5 x 5 lattice, nothing more
    table = grid.table
    np.testing.assert_allclose(table["value"].to_numpy().reshape(n, n), value, rtol=0, atol=1e-12)
    assert table["computed"].sum() == 25 and table.loc[~table["computed"], "label"].isna().all()


def test_a_thread_one_cell_wide_is_traced_from_where_it_touches_a_boundary():
    n = 64
    i, j = np.mgrid[0:n, 0:n]
    truth = np.where(j > 40, "b", "a").astype(object)
    thread = (i == j + 3) & (j <= 40)             # diagonal, one cell wide, through no lattice point
    truth[thread] = "b"                            # it touches the region j > 40 at its upper end
    assert not thread[::8, ::8].any()
    missed = refine(n, labeller(truth)[0], coarse=8, trace=False)
    assert (missed.labels[thread] == "a").sum() > 20                # crossed without being seen
    traced = refine(n, labeller(truth)[0], coarse=8)
    assert (traced.labels == truth).all() and traced.computed[thread].all()
    assert traced.computed.sum() < 0.4 * n * n


def test_every_boundary_runs_between_run_cells():
    n = 48
    i, j = np.mgrid[0:n, 0:n]
    truth = np.where((i - 20.5) ** 2 / 3 + (j - 25.2) ** 2 < 14.0 ** 2, "in", "out").astype(object)
    grid = refine(n, labeller(truth)[0], coarse=8)
    assert (grid.labels == truth).all()
    padded = np.pad(grid.labels, 1, mode="edge")
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            other = padded[1 + di:n + 1 + di, 1 + dj:n + 1 + dj]
            assert grid.computed[other != grid.labels].all()     # a cell touching another label was run


def test_an_island_of_one_cell_opens_the_lattice_round_it():
    n = 64
    truth = np.full((n, n), "sea", dtype=object)
    truth[16, 32] = "land"                  # an island of one cell on a lattice point: found
    truth[19, 29] = truth[12, 36] = "land"   # two more within a lattice spacing of it, on none
    grid = refine(n, labeller(truth)[0], coarse=8)
    assert (grid.labels == truth).all() and grid.computed.sum() < 81 + 3 * np.pi * 8 ** 2   # lattice, 3 discs
    unseen = truth.copy()
    unseen[16, 32] = "sea"                  # without the first, the other two are missed
    grid = refine(n, labeller(unseen)[0], coarse=8)
    assert grid.labels[19, 29] == grid.labels[12, 36] == "sea"


def test_a_side_whose_ends_agree_is_not_run():
    n = 17
    truth = np.full((n, n), "a", dtype=object)
    truth[16, 16] = "b"                   # one lattice point differs: the block (8-16, 8-16) is mixed
    grid = refine(n, labeller(truth)[0], coarse=8, trace=False)
    assert grid.computed[12, 12] and grid.computed[16, 12] and grid.computed[12, 16]   # centre, mixed sides
    assert not grid.computed[8, 12] and not grid.computed[12, 8]     # the sides from (8, 8): both ends a
    assert grid.labels[8, 12] == grid.labels[12, 8] == "a"


def test_refine_refuses_bad_settings():
    evaluate, _ = labeller(np.zeros((4, 4)))
    with pytest.raises(ValueError, match=r"coarse must be a whole number > 0, got 0"):
        refine(4, evaluate, coarse=0)
    with pytest.raises(ValueError, match=r"margin must be 0, 1 or 2, got 3"):
        refine(4, evaluate, margin=3)
    with pytest.raises(ValueError, match=r"trace must be True or False, got 'yes'"):
        refine(4, evaluate, trace="yes")
    for seeds in ([-1], [16], [2.5], [True]):
        with pytest.raises(ValueError, match=r"seeds must be cell indices, whole numbers in \[0, 16\)"):
            refine(4, evaluate, seeds=seeds)


# --- the report's maps against brute force at 48 x 48 ------------------------------------------------
# At 48 x 48 (benchmarks/maps.py --grid 48) the adaptive maps ran, of brute force's trajectory-steps:
# basin_fig08 41 %, basin_fig09 53 %, sphere_alpha_Ca 17 %, basin_fig08_corridor 25 %,
# basin_fig08_doorway 3 % (the quarter is at full size, 100 x 100, where boundaries are a
# smaller share of the map: benchmarks/maps.py). Two maps agree on less than 99.5 % of their cells:
MISSES = {
    "basin_fig09": "Fig 9's fan of interleaved outcomes holds islands of two and more cells, touching no "
                   "lattice point, boundary or one-cell island: 98.7 % agree (99.6 % at 100 x 100)",
    "basin_fig08_corridor": "the corridor's thread of reached starts, one cell wide, touches no boundary on "
                            "this grid (it does at 100 x 100): 99.4 % agree (99.98 % at 100 x 100)",
}
MAPS = [pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=MISSES[name])) if name in MISSES else name
        for name in ("basin_fig08", "basin_fig09", "sphere_alpha_Ca", "basin_fig08_corridor", "basin_fig08_doorway")]
_RUNS = {}


def adaptive_and_brute(name):
    """(the adaptive map, the brute-force map) of `name` at 48 x 48, each run once per session."""
    if name not in _RUNS:
        _RUNS[name] = (outcome_map(name, grid_n=48, progress=False),
                       outcome_map(name, grid_n=48, adaptive=False, progress=False))
    return _RUNS[name]


# Running each map twice at 48 x 48 takes half a minute: these two run in `make check`. In `make test`
# the rule is held by the synthetic grids above and by notebook 06, which compares its 24 x 24 maps
# with brute force cell by cell in output that nbval checks.
@pytest.mark.slow
@pytest.mark.parametrize("name", [getattr(p, "values", (p,))[0] for p in MAPS])
def test_adaptive_maps_run_cells_as_brute_force_does_at_a_fraction_of_its_work(name):
    m, brute = adaptive_and_brute(name)
    assert brute.computed.all() and m.computed.sum() < 0.5 * m.labels.size
    assert m.work <= 0.6 * brute.work
    run = m.computed.ravel()
    assert (m.table.loc[run, "outcome"].to_numpy() == brute.table.loc[run, "outcome"].to_numpy()).all()
    assert (m.labels[m.computed] == brute.labels[m.computed]).all()


@pytest.mark.slow
@pytest.mark.parametrize("name", MAPS)
def test_adaptive_maps_agree_with_brute_force_on_48_by_48(name):
    m, brute = adaptive_and_brute(name)
    assert agreement(m, brute)["cells agreeing with brute force"] >= 0.995
