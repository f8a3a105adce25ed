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


def test_refine_refuses_bad_settings():
    evaluate, _ = labeller(np.zeros((4, 4)))
    with pytest.raises(ValueError, match=r"coarse must be a whole number > 0, got 0"):
        refine(4, evaluate, coarse=0)
    with pytest.raises(ValueError, match=r"margin must be 0, 1 or 2, got 3"):
        refine(4, evaluate, margin=3)


@pytest.mark.parametrize("name", ["basin_fig08", "basin_fig09", "sphere_alpha_Ca"])
def test_adaptive_maps_agree_with_brute_force_on_48_by_48(name):
    brute = outcome_map(name, grid_n=48, adaptive=False, progress=False)
    m = outcome_map(name, grid_n=48, progress=False)
    a = agreement(m, brute)
    assert a["cells agreeing with brute force"] >= 0.995
    assert a["cells run"] < m.labels.size and m.work < brute.work
    run = m.computed.ravel()
    assert (m.table.loc[run, "outcome"].to_numpy() == brute.table.loc[run, "outcome"].to_numpy()).all()
    assert brute.computed.all()
