"""The S^2 experiments of Figures 15-20 as rows of `data/sphere_experiments.csv` (one row per panel),
turned into ready-to-run set-ups.

`sphere_setup("fig15a")` reads row fig15a, applies any overrides and returns an `MvarpSetup`: the
manifold, the sources, the initial state x^0, v^0, with `.simulate()` to run it (eq 52). Positions are
given in degrees of latitude and longitude; v^0 by its speed and its angle from the direction of the
target (`varp.manifolds.aimed_velocity`).

>>> setup = sphere_setup("fig20a")
>>> setup.figure, len(setup.obstacles)
('fig20', 3)
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..manifolds import Sphere, aimed_velocity, latlon_to_point
from ..paths import DATA
from ..potentials import OBSTACLE_COLUMNS, TARGET_COLUMNS, Source
from ..tables import pick, read_table, spread, with_overrides
from . import model

SPHERE_TABLE = DATA / "sphere_experiments.csv"
SPHERE_SCHEMA = {
    "alpha": "float", "mu": "float",          # self-propulsion alpha and friction mu (eq 43)
    "steps": "int", "h": "float",             # number of steps and step size of eq 52
    "x0_lat": "float", "x0_lon": "float",     # start x^0 (degrees of latitude, longitude)
    "speed0": "float", "aim0": "float",       # |v^0| and its angle (degrees, counter-clockwise seen
                                              # from outside) from the direction of the target
    "target_lat": "float", "target_lon": "float",
    "Ca_T": "float", "la_T": "float", "Cr_T": "float", "lr_T": "float",
    "obstacle_lat": "floats", "obstacle_lon": "floats",
    "Ca_O": "floats", "Cr_O": "floats", "lr_O": "floats",  # one value for all obstacles, or one each
}


@dataclass(frozen=True)
class MvarpSetup:
    """An M-VARP experiment ready to run on any manifold (eqs 40, 42, 52): the S^2 panels of Figures
    15-20 (`sphere_setup`) and the attitude slews on SO(3) (`varp.attitude.attitude_setup`) alike.

    name: the row's id (`panel` on S^2, `experiment` on SO(3)); terms: potentials besides the
    point sources that the run feels (`varp.mvarp.model.ControlField`); scene: what the figures draw
    besides the sources (the attitude's keep-out cone, felt or not).

    >>> setup = sphere_setup("fig16")
    >>> setup.name, setup.panel, setup.figure, setup.manifold, len(setup.sources)
    ('fig16', 'fig16', 'fig16', Sphere(2), 1)
    """

    name: str
    row: dict
    manifold: object
    target: Source
    obstacles: tuple
    x0: tuple
    v0: tuple
    alpha: float
    mu: float
    steps: int
    h: float
    overrides: dict = field(default_factory=dict)
    method: str = "euler"
    terms: tuple = ()
    scene: dict = field(default_factory=dict)

    @property
    def sources(self) -> tuple:
        """The target, then the obstacles."""
        return (self.target, *self.obstacles)

    @property
    def panel(self) -> str:
        """The row's id in data/sphere_experiments.csv (its `panel` column)."""
        return self.name

    @property
    def experiment(self) -> str:
        """The row's id in data/attitude_experiments.csv (its `experiment` column)."""
        return self.name

    @property
    def figure(self) -> str:
        """The figure a panel belongs to: fig15a -> fig15."""
        return figure_of(self.name)

    def simulate(self, steps: int | None = None, h: float | None = None, method: str | None = None):
        """Run `varp.mvarp.model.simulate` (eq 52, or the set-up's `method`) on this set-up; `steps`,
        `h` and `method` replace the set-up's own for this run.

        >>> len(sphere_setup("fig16", {"steps": 5}).simulate())
        6
        """
        method = method or self.method
        kwargs = {} if method == "euler" else {"method": method}
        if self.terms:
            kwargs["terms"] = self.terms
        return model.simulate(self.manifold, self.sources, self.x0, self.v0, self.alpha, self.mu,
                              self.steps if steps is None else steps, self.h if h is None else h, **kwargs)


def figure_of(panel: str) -> str:
    """fig15a -> fig15, fig16 -> fig16."""
    return panel[:-1] if panel[-1].isalpha() and panel[-2].isdigit() else panel


def sphere_rows(path=SPHERE_TABLE) -> dict:
    """All rows of the sphere table, checked."""
    return read_table(path, SPHERE_SCHEMA, id_column="panel")


def sphere_setup(panel: str, overrides: dict | None = None, path=SPHERE_TABLE,
                 method: str = "euler", rows: dict | None = None) -> MvarpSetup:
    """Build the set-up of one row (one panel) of `data/sphere_experiments.csv`.

    Positions are given in degrees of latitude and longitude; v^0 by its speed and its angle from
    the direction of the target. Every value is checked before anything runs. `rows` (the table as
    `sphere_rows` read it) spares re-reading the file in a batch of runs.
    """
    row = pick(sphere_rows(path) if rows is None else rows, panel, path)
    row, applied = with_overrides(row, SPHERE_SCHEMA, overrides or {}, panel)
    where = f"{path} (panel {panel})"
    S2 = Sphere(2)
    q = latlon_to_point(row["target_lat"], row["target_lon"])
    # each Source checked under the names the user types (lr_O, not Source.lr)
    target = Source.named(tuple(q), Ca=row["Ca_T"], la=row["la_T"], Cr=row["Cr_T"], lr=row["lr_T"],
                          names=TARGET_COLUMNS, where=f"{where}: ")
    n = len(row["obstacle_lat"])
    if len(row["obstacle_lon"]) != n:
        raise ValueError(f"{where}: obstacle_lat has {n} values but obstacle_lon has "
                         f"{len(row['obstacle_lon'])}")
    Ca = spread(row["Ca_O"] or (0.0,), n, "Ca_O", where) if n else ()
    Cr = spread(row["Cr_O"], n, "Cr_O", where) if n else ()
    lr = spread(row["lr_O"], n, "lr_O", where) if n else ()
    obstacles = tuple(Source.named(tuple(latlon_to_point(a, b)), Ca=ca, la=1.0, Cr=c, lr=length,
                                   names=OBSTACLE_COLUMNS, where=f"{where}: ")
                      for a, b, ca, c, length in zip(row["obstacle_lat"], row["obstacle_lon"], Ca, Cr, lr))
    x0 = latlon_to_point(row["x0_lat"], row["x0_lon"])
    try:
        v0 = aimed_velocity(S2, x0, q, row["speed0"], row["aim0"])
    except ValueError as err:  # v(0) is aimed relative to the direction of the target
        raise ValueError(f"{where}: the target (target_lat, target_lon) = ({row['target_lat']!r}, "
                         f"{row['target_lon']!r}) is antipodal to the start (x0_lat, x0_lon) = "
                         f"({row['x0_lat']!r}, {row['x0_lon']!r}): {err}") from None
    setup = MvarpSetup(name=panel, row=row, manifold=S2, target=target, obstacles=obstacles,
                        x0=tuple(x0), v0=tuple(v0), alpha=row["alpha"], mu=row["mu"],
                        steps=row["steps"], h=row["h"], overrides=applied, method=method)
    # One step checks every value exactly as the full run will (points, tangency, antipodes, ...).
    model.check_run(setup.steps, setup.h, setup.mu, S2.ambient_dim)
    model.simulate(S2, setup.sources, setup.x0, setup.v0, setup.alpha, setup.mu, 1, setup.h)
    return setup


def scene_overrides(row: dict, values: dict, panel: str = "") -> dict:
    """Overrides that re-draw a row's unstated values (data/unstated_priors.csv) in its route's frame.

    The rows put the start at (0, 0) and the target on the equator, so longitude runs along the route
    and latitude across it: target_distance_deg moves the target (and the obstacles' longitudes in
    proportion), obstacle_along_shift_deg / obstacle_lateral_shift_deg move every obstacle,
    barrier_spacing spreads a barrier's latitudes about their mean; mu, aim0_deg and speed0 replace
    the row's; alpha_scale, steps_scale, la_T_scale, lr_T_scale, Cr_T_scale and lr_O_scale multiply
    the row's own value (those the paper leaves unstated for Figs 16-20). Every other rotation of the
    scene is a symmetry of the sphere and is not drawn.

    >>> scene_overrides(sphere_rows()["fig17"], {"target_distance_deg": 30.0, "mu": 3.0})
    {'target_lon': 30.0, 'mu': 3.0, 'obstacle_lat': '0.0', 'obstacle_lon': '15.0'}
    """
    if (row["x0_lat"], row["x0_lon"], row["target_lat"]) != (0.0, 0.0, 0.0) or row["target_lon"] <= 0:
        raise ValueError(f"{panel}: scene_overrides needs the start at (0, 0) and the target east on "
                         f"the equator, got start ({row['x0_lat']}, {row['x0_lon']}), target "
                         f"({row['target_lat']}, {row['target_lon']})")
    out = {}
    scale = 1.0
    if "target_distance_deg" in values:
        out["target_lon"] = values["target_distance_deg"]
        scale = values["target_distance_deg"] / row["target_lon"]
    for name, column in (("mu", "mu"), ("aim0_deg", "aim0"), ("speed0", "speed0")):
        if name in values:
            out[column] = values[name]
    # values the paper does not state for Figs 16-20, drawn as factors on the row's own
    for column in ("alpha", "la_T", "lr_T", "Cr_T"):
        if f"{column}_scale" in values:
            out[column] = row[column] * values[f"{column}_scale"]
    if "steps_scale" in values:
        out["steps"] = max(1, int(round(row["steps"] * values["steps_scale"])))
    if "lr_O_scale" in values and row["lr_O"]:
        out["lr_O"] = " ".join(repr(float(v) * values["lr_O_scale"]) for v in row["lr_O"])
    lats, lons = list(row["obstacle_lat"]), list(row["obstacle_lon"])
    if lats:
        if "barrier_spacing" in values:
            mean = sum(lats) / len(lats)
            lats = [mean + values["barrier_spacing"] * (a - mean) for a in lats]
        lats = [a + values.get("obstacle_lateral_shift_deg", 0.0) for a in lats]
        lons = [b * scale + values.get("obstacle_along_shift_deg", 0.0) for b in lons]
        out["obstacle_lat"] = " ".join(repr(float(a)) for a in lats)
        out["obstacle_lon"] = " ".join(repr(float(b)) for b in lons)
    return out
