"""The fleets of `data/fleet_experiments.csv` as ready-to-run set-ups (`varp.kelly.fleet`).

A row lists one value per robot for the starts and headings, one shared target or one per robot, the
obstacles, the pair potential each robot sees round every other one, and optionally an arena: a
rectangle "x0 x1 y0 y1" ringed by repulsive wall sources `wall_step` apart.

>>> setup = fleet_setup("fleet_swap")
>>> setup.n, len(setup.own_sources[0]), setup.pair
(4, 1, (0.0, 1.0, 1.0, 0.5))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kelly import fleet
from ..kelly.model import IDEAL_FANS, KELLY
from ..manifolds import Sphere, aimed_velocity, latlon_to_point
from ..mvarp import fleet as mvarp_fleet
from ..paths import DATA
from ..potentials import Source
from ..tables import pick, read_table, spread, with_overrides

FLEET_TABLE = DATA / "fleet_experiments.csv"
FLEET_SCHEMA = {
    "label": "str", "alpha": "float", "beta": "float", "psi": "float", "t_final": "float", "h": "float",
    "starts_x": "floats", "starts_y": "floats", "theta0_deg": "floats",
    "target_x": "floats", "target_y": "floats", "Ca_T": "float", "la_T": "float", "Cr_T": "float", "lr_T": "float",
    "obstacles_x": "floats", "obstacles_y": "floats", "Cr_O": "floats", "lr_O": "floats",
    "Ca_pair": "float", "la_pair": "float", "Cr_pair": "float", "lr_pair": "float",
    "arena": "floats", "wall_step": "float", "Cr_W": "float", "lr_W": "float", "fan_limit": "float",
}


@dataclass(frozen=True)
class FleetSetup:
    """A fleet ready to run: shared sources, each robot's own target, starts, headings, pair potential.

    >>> setup = fleet_setup("fleet_lone")
    >>> setup.starts, setup.targets[0].position, round(math.degrees(setup.theta0[0]), 6)
    (((0.0, 0.0),), (12.0, 12.0), 46.0)
    """

    experiment: str
    row: dict
    sources: tuple
    own_sources: tuple
    targets: tuple
    starts: tuple
    theta0: tuple
    alpha: float
    t_final: float
    h: float
    pair: tuple
    robot: object
    walls: tuple = ()
    fan_limits: tuple = IDEAL_FANS          # (F_min, F_max), N: `varp.kelly.fleet.simulate`'s (notebook 10)
    allocation: str = "clip"                 # `varp.kelly.model.ALLOCATIONS`

    @property
    def n(self) -> int:
        """How many robots.

        >>> fleet_setup("fleet_mill").n
        20
        """
        return len(self.starts)

    @property
    def obstacles(self) -> tuple:
        """The sources that repel: obstacles and walls (not the targets).

        >>> setup = fleet_setup("fleet_arena")
        >>> len(fleet_setup("fleet_barrier").obstacles), len(setup.obstacles), len(setup.walls)
        (4, 54, 54)
        """
        return tuple(s for s in self.sources if s.is_obstacle)

    def simulate(self, compiled_loop: bool = True):
        """The fleet's run (`varp.kelly.fleet.simulate`): one row per robot and step.

        >>> run = fleet_setup("fleet_swap", {"t_final": 0.1}).simulate(compiled_loop=False)
        >>> run.shape, np.round(run[["x", "y"]].to_numpy()[-1], 6).tolist()    # 4 robots x 11 steps
        ((44, 10), [-3.999826, 3.999832])
        """
        Ca, la, Cr, lr = self.pair
        return fleet.simulate(self.sources, self.starts, self.theta0, self.alpha, self.t_final, self.h,
                              Ca_pair=Ca, la_pair=la, Cr_pair=Cr, lr_pair=lr, robot=self.robot,
                              own_sources=self.own_sources if any(self.own_sources) else None,
                              compiled_loop=compiled_loop, fan_limits=self.fan_limits, allocation=self.allocation)


def fleet_rows(path=FLEET_TABLE) -> dict:
    """Every row of the fleet table, checked.

    >>> sorted(fleet_rows())[:3]
    ['fleet_arena', 'fleet_barrier', 'fleet_lone']
    """
    return read_table(path, FLEET_SCHEMA, descriptive=("label",))


def arena_walls(arena, step: float, Cr: float, lr: float) -> tuple:
    """Wall sources every `step` metres round the rectangle (x0, x1, y0, y1), corners included.

    >>> [w.position for w in arena_walls((0.0, 2.0, 0.0, 1.0), 1.0, Cr=1.0, lr=0.3)]
    [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (0.0, 1.0)]
    """
    x0, x1, y0, y1 = arena
    out = []
    for a, b in (((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))):
        k = max(1, int(round(math.hypot(b[0] - a[0], b[1] - a[1]) / step)))
        out += [(a[0] + (b[0] - a[0]) * i / k, a[1] + (b[1] - a[1]) * i / k) for i in range(k)]
    return tuple(Source(p, Cr=Cr, lr=lr) for p in out)


def fleet_setup(experiment: str, overrides: dict | None = None, path=FLEET_TABLE,
                rows: dict | None = None) -> FleetSetup:
    """Build one fleet row's set-up, every value checked (a bad one raises a ValueError naming it).

    >>> fleet_setup("fleet_lone", {"starts_y": "0 1"}, path="fleets.csv", rows=fleet_rows())
    Traceback (most recent call last):
    ...
    ValueError: fleets.csv (experiment fleet_lone): starts_x has 1 values but starts_y has 2
    """
    row = pick(fleet_rows(path) if rows is None else rows, experiment, path)
    row, _ = with_overrides(row, FLEET_SCHEMA, overrides or {}, experiment)
    where = f"{path} (experiment {experiment})"
    n = len(row["starts_x"])
    for col in ("starts_y", "theta0_deg"):
        if len(row[col]) != n:
            raise ValueError(f"{where}: starts_x has {n} values but {col} has {len(row[col])}")
    if len(row["target_x"]) != len(row["target_y"]) or len(row["target_x"]) not in (1, n):
        raise ValueError(f"{where}: target_x and target_y must hold one shared target or one per robot ({n})")
    targets = tuple(Source((x, y), Ca=row["Ca_T"], la=row["la_T"], Cr=row["Cr_T"], lr=row["lr_T"])
                    for x, y in zip(row["target_x"], row["target_y"]))
    k = len(row["obstacles_x"])
    if len(row["obstacles_y"]) != k:
        raise ValueError(f"{where}: obstacles_x has {k} values but obstacles_y has {len(row['obstacles_y'])}")
    Cr = spread(row["Cr_O"], k, "Cr_O", where) if k else ()
    lr = spread(row["lr_O"], k, "lr_O", where) if k else ()
    obstacles = tuple(Source((x, y), Cr=c, lr=length)
                      for x, y, c, length in zip(row["obstacles_x"], row["obstacles_y"], Cr, lr))
    walls = ()
    if row["arena"]:
        if len(row["arena"]) != 4 or row["wall_step"] <= 0:
            raise ValueError(f"{where}: arena must be 'x0 x1 y0 y1' with wall_step > 0, got "
                             f"{row['arena']!r}, {row['wall_step']!r}")
        walls = arena_walls(row["arena"], row["wall_step"], row["Cr_W"], row["lr_W"])
    shared = (targets[0],) if len(targets) == 1 else ()
    own = tuple(() for _ in range(n)) if len(targets) == 1 else tuple((t,) for t in targets)
    robot = KELLY.with_(mu=row["beta"], psi=row["psi"])
    setup = FleetSetup(experiment=experiment, row=row, sources=shared + obstacles + walls, own_sources=own,
                       targets=targets if len(targets) == n else targets * n,
                       starts=tuple(zip(row["starts_x"], row["starts_y"])),
                       theta0=tuple(math.radians(t) for t in row["theta0_deg"]), alpha=row["alpha"],
                       t_final=row["t_final"], h=row["h"],
                       pair=(row["Ca_pair"], row["la_pair"], row["Cr_pair"], row["lr_pair"]),
                       robot=robot, walls=walls)
    fleet.check_fleet(setup.sources, setup.starts, setup.theta0, setup.alpha, setup.t_final, setup.h,
                      *setup.pair, robot=robot, own_sources=own if len(targets) > 1 else None)
    return setup


def formation_overrides(row: dict, values: dict) -> dict:
    """Overrides that redraw a row's formation (data/unstated_priors.csv, model fleet): its spacing
    about its centroid scaled by start_scale and turned by formation_turn_deg, every heading offset by
    heading_offset_deg.

    >>> formation_overrides({"starts_x": (0.0, 2.0), "starts_y": (0.0, 0.0), "theta0_deg": (90.0, 90.0)},
    ...                     {"start_scale": 2.0, "heading_offset_deg": 10.0})
    {'starts_x': '-1.0 3.0', 'starts_y': '0.0 0.0', 'theta0_deg': '100.0 100.0'}
    """
    P = np.column_stack([row["starts_x"], row["starts_y"]])
    c = P.mean(axis=0)
    a = math.radians(values.get("formation_turn_deg", 0.0))
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    Q = c + values.get("start_scale", 1.0) * (P - c) @ R.T
    off = values.get("heading_offset_deg", 0.0)
    return {"starts_x": " ".join(repr(float(v)) for v in Q[:, 0]),
            "starts_y": " ".join(repr(float(v)) for v in Q[:, 1]),
            "theta0_deg": " ".join(repr(float(t) + off) for t in row["theta0_deg"])}


SPHERE_FLEET_TABLE = DATA / "sphere_fleet_experiments.csv"
SPHERE_FLEET_SCHEMA = {
    "label": "str", "alpha": "float", "mu": "float", "steps": "int", "h": "float",
    "starts_lat": "floats", "starts_lon": "floats", "aim_deg": "floats", "speed0": "float",
    "target_lat": "float", "target_lon": "float", "Ca_T": "float", "la_T": "float", "Cr_T": "float",
    "lr_T": "float", "Ca_pair": "float", "la_pair": "float", "Cr_pair": "float", "lr_pair": "float",
}


@dataclass(frozen=True)
class SphereFleetSetup:
    """A fleet on S^2 ready to run (`varp.mvarp.fleet`).

    >>> setup = sphere_fleet_setup("sphere_fleet")
    >>> setup.x0.shape, np.round(setup.x0[0], 6).tolist()     # six starts on S^2, the first at latitude -10
    ((6, 3), [0.984808, 0.0, -0.173648])
    """

    experiment: str
    row: dict
    target: Source
    x0: np.ndarray
    v0: np.ndarray

    @property
    def n(self) -> int:
        """How many agents.

        >>> sphere_fleet_setup("sphere_fleet").n
        6
        """
        return len(self.x0)

    def simulate(self):
        """The fleet's run (`varp.mvarp.fleet.simulate`: every agent per step at once).

        >>> run = sphere_fleet_setup("sphere_fleet", {"steps": 10}).simulate()
        >>> run.shape, sorted(set(run["agent"]))                     # 6 agents x 11 steps
        ((66, 9), [0, 1, 2, 3, 4, 5])
        """
        r = self.row
        return mvarp_fleet.simulate(Sphere(2), [self.target], self.x0, self.v0, r["alpha"], r["mu"], r["steps"],
                                    r["h"], Ca_pair=r["Ca_pair"], la_pair=r["la_pair"], Cr_pair=r["Cr_pair"],
                                    lr_pair=r["lr_pair"])


def sphere_fleet_rows(path=SPHERE_FLEET_TABLE) -> dict:
    """Every row of the S^2 fleet table, checked.

    >>> list(sphere_fleet_rows()), sphere_fleet_rows()["sphere_fleet"]["starts_lon"]
    (['sphere_fleet'], (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    """
    return read_table(path, SPHERE_FLEET_SCHEMA, descriptive=("label",))


def sphere_fleet_setup(experiment: str, overrides: dict | None = None, path=SPHERE_FLEET_TABLE,
                       rows: dict | None = None) -> SphereFleetSetup:
    """Build a row of data/sphere_fleet_experiments.csv: starts in degrees, each v0 aimed `aim_deg`
    off the direction of the target (as notebook 04's set-ups).

    >>> sphere_fleet_setup("sphere_fleet", {"aim_deg": "10 10"}, path="s2.csv", rows=sphere_fleet_rows())
    Traceback (most recent call last):
    ...
    ValueError: s2.csv (experiment sphere_fleet): starts_lat, starts_lon and aim_deg must hold one value per agent (6)
    """
    row = pick(sphere_fleet_rows(path) if rows is None else rows, experiment, path)
    row, _ = with_overrides(row, SPHERE_FLEET_SCHEMA, overrides or {}, experiment)
    n = len(row["starts_lat"])
    if len(row["starts_lon"]) != n or len(row["aim_deg"]) != n:
        raise ValueError(f"{path} (experiment {experiment}): starts_lat, starts_lon and aim_deg must "
                         f"hold one value per agent ({n})")
    S2 = Sphere(2)
    q = latlon_to_point(row["target_lat"], row["target_lon"])
    x0 = np.array([latlon_to_point(a, b) for a, b in zip(row["starts_lat"], row["starts_lon"])])
    v0 = np.array([aimed_velocity(S2, x, q, row["speed0"], aim) for x, aim in zip(x0, row["aim_deg"])])
    target = Source(tuple(q), Ca=row["Ca_T"], la=row["la_T"], Cr=row["Cr_T"], lr=row["lr_T"])
    setup = SphereFleetSetup(experiment, row, target, x0, v0)
    mvarp_fleet.check_fleet(S2, [target], x0, v0, row["alpha"], row["mu"], row["steps"], row["h"],
                            Ca_pair=row["Ca_pair"], la_pair=row["la_pair"], Cr_pair=row["Cr_pair"],
                            lr_pair=row["lr_pair"])
    return setup


def spacing_overrides(row: dict, values: dict) -> dict:
    """Overrides that redraw an S^2 fleet's unstated values (data/unstated_priors.csv, model
    sphere_fleet): the agents' spacing along their start meridian about its middle times
    start_spacing, every aim turned by aim_offset_deg, and mu.

    >>> spacing_overrides({"starts_lat": (-10.0, 0.0, 10.0), "aim_deg": (10.0, 10.0, 10.0)},
    ...                   {"start_spacing": 0.5, "aim_offset_deg": 5.0, "mu": 2.0})
    {'starts_lat': (-5.0, 0.0, 5.0), 'aim_deg': (15.0, 15.0, 15.0), 'mu': 2.0}
    """
    lats = row["starts_lat"]
    mid = sum(lats) / len(lats)
    return {"starts_lat": tuple(mid + values["start_spacing"] * (a - mid) for a in lats),
            "aim_deg": tuple(a + values["aim_offset_deg"] for a in row["aim_deg"]), "mu": values["mu"]}
