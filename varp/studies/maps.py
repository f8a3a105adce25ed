"""Maps instead of single runs (notebook 06): a grid of batches over two columns of an experiment
table, every cell classified by its outcome.

Each map is a row of `data/maps.csv`: the experiment it starts from, the two columns it varies, their
ranges, the grid size (full size for `make figures`, a smaller one in CI) and the radii that decide
an outcome, each with its reason. `outcome_map(name)` runs it on `varp.kelly.compiled.batch` or
`varp.mvarp.compiled.batch` and returns an `OutcomeMap`.

    Kelly maps (start points)      reached / trapped (timed out: never within the arrival radius) / collided
    S^2 maps (alpha, C_a, ...)     reaches / orbits / wanders / collided (`classify_sphere`)
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .. import claims as C
from ..checks import check_memory, choice, flag, folder, positive, positive_int
from ..batch import check_scheduler, dask_client  # noqa: F401 (dask_client: notebook 06 calls M.dask_client)
from ..kelly import compiled as kelly_compiled
from ..trajectory import lateral_deviation
from ..kelly.metrics import metrics as kelly_metrics
from ..kelly.setups import kelly_setup
from ..mvarp import compiled as sphere_compiled
from ..mvarp.setups import sphere_setup
from ..paths import DATA, SETTINGS
from ..tables import read_settings, read_table
from .adaptive import refine

MAPS_SCHEMA = {
    "model": "str",            # kelly (start points) or sphere (parameters)
    "experiment": "str",       # the row of the experiment table the map starts from
    "x_param": "str", "y_param": "str",   # the two varied columns (VARY of the compiled modules)
    "x_min": "float", "x_max": "float", "y_min": "float", "y_max": "float",   # the map's extent
    "grid_n": "int",           # cells per side for `make figures` (the full-size map)
    "ci_grid_n": "int",        # cells per side when the notebook runs in CI
    "aim_offset_deg": "floats",   # Kelly: theta(0) = bearing of the target from the start + this
    "steps": "floats",         # sphere: steps per run (empty: the experiment's)
    "arrival_radius": "float", # reached: within this distance of the target (m or rad)
    "collision_radius": "float",  # collided: within this distance of an obstacle (m or rad)
    "capture_radius": "floats",   # sphere: 'reaches' also needs to be held within this to the end
    "far_radius": "floats",    # sphere: 'wanders' if the median distance over the second half exceeds this
    "coarse_cells": "int",     # spacing of the coarse lattice the adaptive map starts from (cells)
    "margin": "int",           # blocks round a block that must share its outcome before it is filled
}
MAPS_DESCRIPTIVE = ("model", "experiment", "x_param", "y_param")
KELLY_CATEGORIES = ("reached", "trapped", "collided")
SPHERE_CATEGORIES = ("reaches", "orbits", "wanders", "collided")


def map_rows(path=None) -> dict:
    """The rows of `data/maps.csv`, checked (provenance included).

    >>> sorted(map_rows())[:3], map_rows()["basin_fig08"]["x_param"]
    (['basin_fig08', 'basin_fig08_corridor', 'basin_fig08_doorway'], 'start_x')
    """
    path = DATA / "maps.csv" if path is None else path
    rows = read_table(path, MAPS_SCHEMA, id_column="map", descriptive=MAPS_DESCRIPTIVE)
    for name, row in rows.items():
        where = f"{path} (map {name})"
        allowed = {"kelly": kelly_compiled.VARY, "sphere": sphere_compiled.VARY}.get(row["model"])
        if allowed is None:
            raise ValueError(f"{where}, column 'model': {row['model']!r} is not kelly or sphere")
        for axis in ("x_param", "y_param"):
            if row[axis] not in allowed:
                raise ValueError(f"{where}, column {axis!r}: {row[axis]!r} is not a column a "
                                 f"{row['model']} sweep can vary; known: {', '.join(allowed)}")
        for lo, hi in (("x_min", "x_max"), ("y_min", "y_max")):
            if not row[lo] < row[hi]:
                raise ValueError(f"{where}: {lo} = {row[lo]!r} must be below {hi} = {row[hi]!r}")
        for col in ("grid_n", "ci_grid_n"):
            positive_int(f"{where}, column {col!r}", row[col])
    return rows


def map_axes(row: dict, grid_n: int) -> tuple[np.ndarray, np.ndarray]:
    """The cell centres along x and y: grid_n equal cells spanning [x_min, x_max] x [y_min, y_max].

    >>> [a.tolist() for a in map_axes({"x_min": 0.0, "x_max": 1.0, "y_min": -1.0, "y_max": 1.0}, 4)]
    [[0.125, 0.375, 0.625, 0.875], [-0.75, -0.25, 0.25, 0.75]]
    """
    grid_n = positive_int("grid_n", grid_n)
    k = (np.arange(grid_n) + 0.5) / grid_n
    return (row["x_min"] + k * (row["x_max"] - row["x_min"]),
            row["y_min"] + k * (row["y_max"] - row["y_min"]))


def classify_kelly(table) -> np.ndarray:
    """reached / trapped (timed out: never within the arrival radius by t_final) / collided.

    >>> classify_kelly(pd.DataFrame({"outcome": ["reached", "timed_out", "collided"]})).tolist()
    ['reached', 'trapped', 'collided']
    """
    return np.where(table["outcome"] == "timed_out", "trapped", table["outcome"]).astype(object)


def classify_sphere(table, capture_radius: float, far_radius: float) -> np.ndarray:
    """The regimes of Figs 15-16 from batch summaries (as data/sphere_claims.csv reads them):

    reaches   came within the arrival radius and was then held within `capture_radius` to the end
    wanders   not that, and the median distance to the target over the second half > `far_radius`
    orbits    neither: stays round the target without being captured
    collided  came within the collision radius of an obstacle

    >>> table = pd.DataFrame({"arrival_step": [3, None, None, 5], "capture_step": [4, None, None, None],
    ...                       "median_distance_second_half": [0.01, 0.9, 0.1, 0.1],
    ...                       "outcome": ["reached", "timed_out", "timed_out", "collided"]})
    >>> classify_sphere(table, capture_radius=0.2, far_radius=0.5).tolist()
    ['reaches', 'wanders', 'orbits', 'collided']
    """
    reaches = (table["arrival_step"].notna() & table["capture_step"].notna()).to_numpy()
    far = (table["median_distance_second_half"] > far_radius).to_numpy()
    label = np.where(reaches, "reaches", np.where(far, "wanders", "orbits")).astype(object)
    label[(table["outcome"] == "collided").to_numpy()] = "collided"
    return label


class OutcomeMap:
    """A map of outcomes: `labels[iy, ix]` is the outcome of the batch at (x[ix], y[iy]).

    Attributes: name, row (of data/maps.csv), setup (the experiment), x, y (cell centres),
    x_param, y_param, labels, categories, table (one row per cell, row-major over (y, x): the
    batch's summary where the cell was run, its numeric columns interpolated where it was not),
    computed (cells run), work (trajectory-steps run).

    >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
    >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
    ...                labels, KELLY_CATEGORIES, None)
    >>> m.x_param, int(m.computed.sum()), m.label_at(0.0, 1.0)
    ('start_x', 6, 'collided')
    """

    def __init__(self, name, row, setup, x, y, labels, categories, table, computed=None, work=None):
        self.name, self.row, self.setup = name, row, setup
        self.x, self.y = x, y
        self.x_param, self.y_param = row["x_param"], row["y_param"]
        self.labels = labels
        self.categories = categories
        self.table = table
        self.computed = np.ones(labels.shape, dtype=bool) if computed is None else computed
        self.work = work

    @property
    def shape(self) -> tuple:
        """(cells along y, cells along x).

        >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
        >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
        ...                labels, KELLY_CATEGORIES, None)
        >>> m.shape
        (2, 3)
        """
        return self.labels.shape

    def figure_run(self):
        """The run of the map's own experiment from its figure's start (`varp.kelly.compiled.trajectory`),
        the path a basin figure draws over the map."""
        return kelly_compiled.trajectory(self.setup)

    def counts(self):
        """Cells and share of the map per category.

        >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
        >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
        ...                labels, KELLY_CATEGORIES, None)
        >>> m.counts().to_dict("list")
        {'outcome': ['reached', 'trapped', 'collided'], 'cells': [2, 3, 1], 'share': [0.333, 0.5, 0.167]}
        """
        n = self.labels.size
        cells = [int(np.count_nonzero(self.labels == c)) for c in self.categories]
        return pd.DataFrame({"outcome": self.categories, "cells": cells,
                             "share": [round(c / n, 3) for c in cells]})

    def codes(self) -> np.ndarray:
        """labels as integer codes (index in `categories`), for colouring.

        >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
        >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
        ...                labels, KELLY_CATEGORIES, None)
        >>> m.codes().tolist()
        [[0, 0, 1], [2, 1, 1]]
        """
        out = np.full(self.labels.shape, -1, dtype=int)
        for k, c in enumerate(self.categories):
            out[self.labels == c] = k
        return out

    def label_at(self, x: float, y: float) -> str:
        """The outcome of the cell holding (x, y) (the nearest cell centre).

        >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
        >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
        ...                labels, KELLY_CATEGORIES, None)
        >>> m.label_at(1.9, 0.2), m.label_at(-5.0, 9.0)
        ('trapped', 'collided')
        """
        ix = int(np.argmin(np.abs(self.x - x)))
        iy = int(np.argmin(np.abs(self.y - y)))
        return str(self.labels[iy, ix])

    def share_near(self, x: float, y: float, rx: float, ry: float | None = None) -> tuple[str, float, int]:
        """(outcome at (x, y), share of the cells within the ellipse of half-axes rx, ry round it that
        have the same outcome, how many cells that is): how typical the point's outcome is nearby.

        >>> labels = np.array([["reached", "reached", "trapped"], ["collided", "trapped", "trapped"]])
        >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, None, np.arange(3.0), np.arange(2.0),
        ...                labels, KELLY_CATEGORIES, None)
        >>> m.share_near(2.0, 1.0, 1.0), m.share_near(1.0, 0.0, 1.0)
        (('trapped', 1.0, 3), ('reached', 0.5, 4))
        """
        ry = rx if ry is None else ry
        X, Y = np.meshgrid(self.x, self.y)
        inside = ((X - x) / rx) ** 2 + ((Y - y) / ry) ** 2 <= 1.0
        label = self.label_at(x, y)
        n = int(inside.sum())
        return label, (float(np.mean(self.labels[inside] == label)) if n else float("nan")), n


def trajectory_steps(table: pd.DataFrame, h: float | None = None) -> np.ndarray:
    """The steps each trajectory of a batch ran: t_end / h + 1 (Kelly) or last_step + 1 (S^2).

    >>> trajectory_steps(pd.DataFrame({"t_end": [0.1, 0.05]}), h=0.01).tolist()
    [11.0, 6.0]
    >>> trajectory_steps(pd.DataFrame({"last_step": [9, 4]})).tolist()
    [10.0, 5.0]
    """
    if "last_step" in table:
        return table["last_step"].to_numpy(dtype=float) + 1.0
    return np.round(table["t_end"].to_numpy(dtype=float) / h) + 1.0


def agreement(m: OutcomeMap, brute: OutcomeMap) -> dict:
    """How an adaptive map compares with the brute-force map of the same grid.

    >>> labels = np.array([["reached", "trapped"], ["trapped", "trapped"]])
    >>> m = OutcomeMap("toy", {"x_param": "x", "y_param": "y"}, None, np.arange(2.0), np.arange(2.0), labels,
    ...                KELLY_CATEGORIES, None, computed=np.array([[True, False], [True, True]]), work=30.0)
    >>> brute = OutcomeMap("brute", m.row, None, m.x, m.y, np.full((2, 2), "trapped"), KELLY_CATEGORIES, None, work=40.0)
    >>> a = agreement(m, brute)
    >>> a["cells run"], a["share of brute-force steps"], a["cells agreeing with brute force"]
    (3, 0.75, 0.75)
    """
    return {"map": m.name, "cells": m.labels.size, "cells run": int(m.computed.sum()),
            "share of cells run": round(float(m.computed.mean()), 3),
            "trajectory-steps": int(m.work), "share of brute-force steps": round(m.work / brute.work, 3),
            "cells agreeing with brute force": round(float(np.mean(m.labels == brute.labels)), 4)}


def outcome_map(name: str, grid_n: int | None = None, full_size: bool = False, method: str | None = None,
                *, adaptive: bool = True, coarse: int | None = None, margin: int | None = None, client=None,
                workers: int = 2, chunk_size: int | None = None, progress: bool | None = None,
                path=None) -> OutcomeMap:
    """Run the map `name` of data/maps.csv: a grid_n x grid_n grid of runs, every cell classified.

    Parameters
    ----------
    name : str
        A row of data/maps.csv ("basin_fig08", "basin_fig09", "sphere_alpha_Ca").
    grid_n : int, optional
        Cells per side; default the row's ci_grid_n, or its grid_n when `full_size`.
    method : str, optional
        The integrator (default the experiment's: forward Euler; "rk4" or "heun" to compare).
    adaptive : bool
        Run a coarse lattice and refine only where outcomes differ (`varp.studies.adaptive.refine`);
        False runs every cell (brute force).
    coarse : int, optional
        The coarse lattice's spacing in cells (default: the row's coarse_cells).
    margin : int, optional
        Blocks round a block that must share its outcome before it is filled (see `refine`;
        default: the row's margin).
    client, workers, chunk_size, progress
        As in `varp.kelly.compiled.batch`.

    >>> outcome_map("basin_fig10")
    Traceback (most recent call last):
    ...
    ValueError: map 'basin_fig10' is not in data/maps.csv; known: basin_fig08, basin_fig09, sphere_alpha_Ca, basin_fig08_corridor, basin_fig08_doorway
    """
    rows = map_rows(path)
    if name not in rows:
        raise ValueError(f"map {name!r} is not in data/maps.csv; known: {', '.join(rows)}")
    row = rows[name]
    n = row["grid_n"] if full_size else row["ci_grid_n"]
    n = n if grid_n is None else positive_int("grid_n", grid_n)
    coarse = int(row["coarse_cells"]) if coarse is None else positive_int("coarse", coarse)
    margin = int(row["margin"]) if margin is None else margin
    check_memory("grid_n", n, n * n * 600 * 2, f"the {n} x {n} cells' runs and summary rows")
    xs, ys = map_axes(row, n)
    X, Y = np.meshgrid(xs, ys)
    vary = {row["x_param"]: X.ravel(), row["y_param"]: Y.ravel()}
    options = dict(client=client, workers=workers, chunk_size=chunk_size, progress=progress)
    if row["model"] == "kelly":
        setup = kelly_setup(row["experiment"], method=method or "euler")
        if row["aim_offset_deg"] and "theta0_deg" not in vary:
            tx = vary.get("target_x", setup.target.position[0])
            ty = vary.get("target_y", setup.target.position[1])
            sx = vary.get("start_x", setup.start[0])
            sy = vary.get("start_y", setup.start[1])
            bearing = np.degrees(np.arctan2(ty - sy, tx - sx))
            vary["theta0_deg"] = np.broadcast_to(bearing + row["aim_offset_deg"][0], X.size).copy()
        categories, numeric = KELLY_CATEGORIES, ("arrival_time",)
        seeds = _starts_in_obstacles(setup, row, vary) if row["x_param"] == "start_x" else ()

        def run(cells):
            table = kelly_compiled.batch(setup, {k: v[cells] for k, v in vary.items()},
                                         arrival_radius=row["arrival_radius"],
                                         collision_radius=row["collision_radius"], **options)
            return classify_kelly(table), table
    else:
        if not row["capture_radius"] or not row["far_radius"]:
            raise ValueError(f"data/maps.csv (map {name}): a sphere map needs capture_radius and far_radius")
        setup = sphere_setup(row["experiment"], method=method or "euler")
        steps = int(row["steps"][0]) if row["steps"] else None
        categories, numeric = SPHERE_CATEGORIES, ("median_distance_second_half",)
        seeds = ()

        def run(cells):
            table = sphere_compiled.batch(setup, {k: v[cells] for k, v in vary.items()},
                                          arrival_radius=row["arrival_radius"],
                                          capture_radius=row["capture_radius"][0],
                                          collision_radius=row["collision_radius"], steps=steps, **options)
            return classify_sphere(table, row["capture_radius"][0], row["far_radius"][0]), table
    grid = refine(n, run, numeric, coarse=coarse if adaptive else 1, margin=margin, seeds=seeds)
    labels = grid.labels.astype(object)
    if row["model"] == "sphere" and not (labels == "collided").any():
        categories = SPHERE_CATEGORIES[:3]
    work = float(trajectory_steps(grid.table[grid.table["computed"]], getattr(setup, "h", None)).sum())
    return OutcomeMap(name, row, setup, xs, ys, labels, categories, grid.table, grid.computed, work)


def _starts_in_obstacles(setup, row, vary) -> np.ndarray:
    """The cells of a map of start points that start within the collision radius of an obstacle:
    collided at step 0, known before any run, and islands too small for a coarse lattice to see."""
    x, y = vary["start_x"], vary.get("start_y", np.full(len(vary["start_x"]), setup.start[1]))
    inside = np.zeros(len(x), dtype=bool)
    for o in setup.obstacles:
        inside |= np.hypot(x - o.position[0], y - o.position[1]) <= row["collision_radius"]
    return np.flatnonzero(inside)


def behind_barrier(m: OutcomeMap) -> np.ndarray:
    """Mask of a Kelly map's starts on the figure's side of its barrier (the line through its end obstacles).

    >>> xy = np.array([0.0, 12.0])                 # Fig 8: start (0, 0), barrier between it and (12, 12)
    >>> m = OutcomeMap("toy", {"x_param": "start_x", "y_param": "start_y"}, kelly_setup("fig08"), xy, xy,
    ...                np.full((2, 2), "reached"), KELLY_CATEGORIES, None)
    >>> behind_barrier(m).tolist()
    [[True, True], [True, False]]
    """
    first, last = m.setup.obstacles[0].position, m.setup.obstacles[-1].position
    X, Y = np.meshgrid(m.x, m.y)
    side = np.sign(lateral_deviation(X, Y, first, last))
    own = np.sign(lateral_deviation(np.array([m.setup.start[0]]), np.array([m.setup.start[1]]), first, last))[0]
    return side == own


def typical(m: OutcomeMap, radius: float) -> dict:
    """How typical a Kelly figure's outcome is: its own run, its neighbourhood within `radius` (m),
    and the starts behind the barrier."""
    own = classify_kelly(kelly_compiled.batch(m.setup, arrival_radius=m.row["arrival_radius"],
                                              collision_radius=m.row["collision_radius"], workers=1))[0]
    label, share, n = m.share_near(*m.setup.start, radius)
    back = behind_barrier(m)
    return {"map": m.name, "the figure's run": own,
            f"starts within {radius:g} m with that outcome": f"{100 * share:.0f} % of {n}" if own == label else "-",
            "starts behind the barrier": int(back.sum()),
            "of which trapped": f"{100 * np.mean(m.labels[back] == 'trapped'):.0f} %",
            "of which reach": f"{100 * np.mean(m.labels[back] == 'reached'):.0f} %"}


def panel_regimes(m: OutcomeMap, other: OutcomeMap | None, other_name: str | None, panels, rows: dict,
                  near_fraction: float) -> pd.DataFrame:
    """For each S^2 panel: its cell's regime, how many cells within +-near_fraction of its (alpha, C_a)
    share it, and its regime under the other scheme's map.

    >>> m = OutcomeMap("s2", {"x_param": "alpha", "y_param": "Ca_T"}, None, np.array([1.0, 2.0]), np.array([1.0, 3.0]),
    ...                np.array([["reaches", "orbits"], ["orbits", "orbits"]]), SPHERE_CATEGORIES[:3], None)
    >>> table = panel_regimes(m, m, "heun", ["p"], {"p": {"alpha": 2.0, "Ca_T": 3.0}}, 1.0)
    >>> table.columns[-2:].tolist(), table.iloc[0, 3:].tolist()
    (['cells within 100 % alike', 'regime (heun)'], ['orbits', '75 % of 4', 'orbits'])
    """
    table = []
    for p in panels:
        a, c = rows[p]["alpha"], rows[p]["Ca_T"]
        label, share, n = m.share_near(a, c, near_fraction * a, near_fraction * c)
        entry = {"panel": p, "alpha": a, "C_a": c, "regime (eq 52)": label,
                 f"cells within {100 * near_fraction:.0f} % alike": f"{100 * share:.0f} % of {n}"}
        if other is not None:
            entry[f"regime ({other_name})"] = other.label_at(a, c)
        table.append(entry)
    return pd.DataFrame(table)


def check_parameters(*, figures_dir, full_size, grid_n, workers, scheduler, sphere_compare, near_radius,
                     near_fraction, adaptive, compare_brute_force, path=None) -> None:
    """Every parameter of notebook 06, checked: a ValueError naming the first bad one.

    >>> check_parameters(figures_dir=None, full_size=False, grid_n=None, workers=0, scheduler=None, sphere_compare=None,
    ...                  near_radius=1.0, near_fraction=0.1, adaptive=True, compare_brute_force=False)
    Traceback (most recent call last):
    ...
    ValueError: workers must be a whole number > 0, got 0
    """
    folder("figures_dir", figures_dir)
    flag("full_size", full_size)
    flag("adaptive", adaptive)
    flag("compare_brute_force", compare_brute_force)
    positive_int("workers", workers)
    check_scheduler(scheduler)
    if sphere_compare is not None:
        choice("sphere_compare", sphere_compare, sphere_compiled.METHODS)
    positive("near_radius", near_radius)
    positive("near_fraction", near_fraction)
    rows = map_rows(path)
    for name, row in rows.items():
        n = row["grid_n"] if full_size else row["ci_grid_n"]
        n = n if grid_n is None else positive_int("grid_n", grid_n)
        check_memory("grid_n", n, n * n * 600 * 2, f"the {n} x {n} cells' runs and summary rows")




def map_table(path=None) -> pd.DataFrame:
    """The rows of data/maps.csv in short: what each map varies, over what, at which sizes and radii.

    >>> map_table().loc["basin_fig08"].tolist()
    ['kelly', 'fig08', 'start_x', -4.0, 16.0, 'start_y', -4.0, 16.0, 100, 24, 0.5, 0.25]
    """
    return pd.DataFrame(map_rows(path)).T[["model", "experiment", "x_param", "x_min", "x_max", "y_param", "y_min",
                                           "y_max", "grid_n", "ci_grid_n", "arrival_radius", "collision_radius"]]


CORRIDOR_CLAIMS = DATA / "corridor_claims.csv"


def rescued_share(outcomes: OutcomeMap, reference: OutcomeMap) -> float:
    """Of the cells `reference` shows trapped, the share that reach the target on `outcomes` (same grid).

    >>> row, x, K = {"x_param": "start_x", "y_param": "start_y"}, np.arange(2.0), KELLY_CATEGORIES
    >>> ref = OutcomeMap("ref", row, None, x, x, np.array([["trapped", "trapped"], ["reached", "trapped"]]), K, None)
    >>> new = OutcomeMap("new", row, None, x, x, np.array([["reached", "trapped"], ["reached", "reached"]]), K, None)
    >>> round(rescued_share(new, ref), 6)        # 2 of the 3 trapped cells
    0.666667
    """
    if outcomes.shape != reference.shape:
        raise ValueError(f"maps {outcomes.name} {outcomes.shape} and {reference.name} {reference.shape} "
                         "are not on the same grid")
    trapped = reference.labels == "trapped"
    return float((outcomes.labels[trapped] == "reached").mean()) if trapped.any() else math.nan


def corridor_claims(maps: dict, reference: OutcomeMap) -> pd.DataFrame:
    """The claims of data/corridor_claims.csv judged: a map's by its rescued share against `reference`
    (Fig 8's basin), a single run's (Fig 8's start) by the Kelly metrics of its compiled trajectory."""
    claims = C.read_claims(CORRIDOR_CLAIMS, "kelly")
    settings = read_settings(SETTINGS, "kelly")
    values = {}
    for e in dict.fromkeys(c["experiment"] for c in claims):
        if e in maps:
            values[e] = {"rescued_share": rescued_share(maps[e], reference)}
        else:
            setup = kelly_setup(e)
            values[e] = kelly_metrics(kelly_compiled.trajectory(setup), setup, settings)
    return C.evaluate(claims, values)
