"""The Kelly experiments of Figures 2-14 as rows of `data/kelly_experiments.csv`, turned into
ready-to-run set-ups.

`kelly_setup("fig03")` reads row fig03, applies any overrides (papermill parameters that are not
None) and returns a `KellySetup` holding the sources, the initial state and the robot, with
`.simulate()` to run it (`varp.kelly.model.simulate`, eqs 29-32).

>>> setup = kelly_setup("fig03")
>>> setup.alpha, len(setup.obstacles)
(0.2, 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..checks import nonnegative
from ..paths import DATA
from ..potentials import OBSTACLE_COLUMNS, TARGET_COLUMNS, Source
from ..tables import pick, read_table, spread, with_overrides
from . import model, sensing

KELLY_TABLE = DATA / "kelly_experiments.csv"

KELLY_SCHEMA = {
    "figure": "str",        # which figure of the paper the row reproduces
    "label": "str",         # caption values, or what a variant changes
    "alpha": "float",       # self-propelling magnitude alpha (N)
    "beta": "float",        # VARP friction beta = plant friction mu (kg/s)
    "psi": "float",         # plant's angular friction (kg m^2/s); the law assumes 0
    "t_final": "float",     # simulated time t_f (s)
    "h": "float",           # forward-Euler step (s)
    "start_x": "float", "start_y": "float",  # z(0) (m)
    "theta0_deg": "float",  # theta(0) (degrees)
    "u0": "float", "v0": "float", "omega0": "float",  # initial velocities (m/s, m/s, rad/s)
    "target_x": "float", "target_y": "float",  # target position (m)
    "Ca_T": "float", "la_T": "float", "Cr_T": "float", "lr_T": "float",  # target's potential
    "obstacles_x": "floats", "obstacles_y": "floats",  # obstacle positions (m)
    "Cr_O": "floats", "lr_O": "floats",  # obstacles' repulsion, one value for all or one each
}


KELLY_DESCRIPTIVE = ("figure", "label")


@dataclass(frozen=True)
class KellySetup:
    """A Kelly-robot experiment ready to run: sources, initial state, robot, and its table row.

    >>> setup = kelly_setup("fig03")
    >>> setup.start, round(setup.theta0, 6), setup.t_final, setup.robot.mu, setup.robot.psi
    ((0.0, 0.0), 0.802851, 300.0, 4.5, 0.064)
    """

    experiment: str
    row: dict
    target: Source
    obstacles: tuple
    start: tuple
    theta0: float
    alpha: float
    t_final: float
    h: float
    u0: float
    v0: float
    omega0: float
    robot: model.Robot
    overrides: dict = field(default_factory=dict)
    method: str = "euler"
    fan_limits: tuple = model.IDEAL_FANS      # (F_min, F_max), N: `model.simulate`'s; ideal fans by default
    allocation: str = "clip"                  # how the fans meet a request they cannot: `model.ALLOCATIONS`
    camera: object = None                     # a `sensing.Camera` the law sees the robot through, or None

    @property
    def sources(self) -> tuple:
        """The target, then the obstacles.

        >>> [(s.position, s.is_obstacle) for s in kelly_setup("fig03").sources]
        [((12.0, 12.0), False), ((10.0, 8.0), True)]
        """
        return (self.target, *self.obstacles)

    def simulate(self):
        """Run `varp.kelly.model.simulate` on this set-up (forward Euler, eqs 29-32, unless `method`).

        >>> run = kelly_setup("fig03", {"t_final": 1.0}).simulate()
        >>> run.shape, round(float(run["x"].iloc[-1]), 6), round(float(run["y"].iloc[-1]), 6)
        ((101, 9), 0.011606, 0.012018)
        """
        if self.camera is not None:
            sensing.check_method(self.method)
            return sensing.simulate(self.sources, self.start, self.theta0, self.alpha, self.t_final, self.h,
                                    camera=self.camera, u0=self.u0, v0=self.v0, omega0=self.omega0, robot=self.robot,
                                    fan_limits=self.fan_limits, allocation=self.allocation)
        return model.simulate(self.sources, self.start, self.theta0, self.alpha, self.t_final, self.h,
                              u0=self.u0, v0=self.v0, omega0=self.omega0, robot=self.robot,
                              method=self.method, fan_limits=self.fan_limits, allocation=self.allocation)


def kelly_rows(path=KELLY_TABLE) -> dict:
    """All rows of the Kelly table, checked.

    >>> rows = kelly_rows()
    >>> len(rows), rows["fig03"]["label"], rows["fig03"]["obstacles_x"], rows["fig03"]["Cr_O"]
    (22, 'single obstacle and target', (10.0,), (3.0,))
    """
    return read_table(path, KELLY_SCHEMA, descriptive=KELLY_DESCRIPTIVE)


def kelly_setup(experiment: str, overrides: dict | None = None, path=KELLY_TABLE,
                method: str = "euler", rows: dict | None = None) -> KellySetup:
    """Build the set-up of one row of `data/kelly_experiments.csv`, with optional overrides.

    Every value is checked before anything runs: a bad override or cell raises a ValueError that
    names it. `rows` (the table as `kelly_rows` read it) spares re-reading the file in a batch of runs.

    >>> setup = kelly_setup("fig03", {"alpha": 0.5, "t_final": None})    # None: the table's value
    >>> setup.alpha, setup.t_final, setup.overrides
    (0.5, 300.0, {'alpha': 0.5})
    >>> kelly_setup("fig03", {"t_final": "x"})
    Traceback (most recent call last):
    ...
    ValueError: parameter t_final (experiment fig03): 'x' is not a number
    """
    row = pick(kelly_rows(path) if rows is None else rows, experiment, path)
    row, applied = with_overrides(row, KELLY_SCHEMA, overrides or {}, experiment)
    where = f"{path} (experiment {experiment})"
    # each Source checked under the names the user types (lr_O, not Source.lr)
    target = Source.named((row["target_x"], row["target_y"]), Ca=row["Ca_T"], la=row["la_T"], Cr=row["Cr_T"],
                          lr=row["lr_T"], names=TARGET_COLUMNS, where=f"{where}: ")
    n = len(row["obstacles_x"])
    if len(row["obstacles_y"]) != n:
        raise ValueError(f"{where}: obstacles_x has {n} values but obstacles_y has "
                         f"{len(row['obstacles_y'])}")
    Cr = spread(row["Cr_O"], n, "Cr_O", where) if n else ()
    lr = spread(row["lr_O"], n, "lr_O", where) if n else ()
    obstacles = tuple(Source.named((x, y), Cr=c, lr=length, names=OBSTACLE_COLUMNS, where=f"{where}: ")
                      for x, y, c, length in zip(row["obstacles_x"], row["obstacles_y"], Cr, lr))
    robot = model.KELLY.with_(mu=nonnegative("beta", row["beta"]), psi=nonnegative("psi", row["psi"]))
    setup = KellySetup(experiment=experiment, row=row, target=target, obstacles=obstacles,
                       start=(row["start_x"], row["start_y"]),
                       theta0=math.radians(row["theta0_deg"]), alpha=row["alpha"],
                       t_final=row["t_final"], h=row["h"], u0=row["u0"], v0=row["v0"],
                       omega0=row["omega0"], robot=robot, overrides=applied, method=method)
    if method not in model.METHODS:
        raise ValueError(f"method must be one of {model.METHODS}, got {method!r}")
    # Checks the initial state as simulate would, so a bad value fails here, before any work.
    model.check_start(setup.sources, setup.start)
    for name in ("alpha", "t_final", "h"):
        if getattr(setup, name) <= 0:
            raise ValueError(f"{name} must be > 0, got {getattr(setup, name)!r} ({where})")
    model.check_run(setup.t_final, setup.h, setup.robot, method)
    return setup


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def scene_overrides(row: dict, values: dict, experiment: str = "") -> dict:
    """Overrides that re-draw a row's unstated geometry (data/unstated_priors.csv) in its route's frame.

    `values` holds the drawn values that apply to this row (the others are absent): route_scale and
    target_bearing_deg move the target; heading_offset_deg or wall_heading_offset_deg set theta(0)
    relative to its bearing where theta(0) is unstated; initial_speed starts the robot moving along
    theta(0); obstacle_along / obstacle_lateral place a single obstacle, barrier_along /
    barrier_lateral / barrier_spacing a barrier, wall_lateral a wall. Lengths in metres; along-route
    shares of the route.

    >>> over = scene_overrides(kelly_rows()["fig02"], {"route_scale": 1.0, "target_bearing_deg": 90.0})
    >>> round(over["target_x"], 9), round(over["target_y"], 9)    # 12 sqrt(2) m due north
    (0.0, 16.970562748)
    """
    sx, sy = row["start_x"], row["start_y"]
    dx, dy = row["target_x"] - sx, row["target_y"] - sy
    D0 = math.hypot(dx, dy)
    if D0 == 0:
        raise ValueError(f"{experiment}: the start is the target; the route has no direction")
    ea0, en0 = (dx / D0, dy / D0), (-dy / D0, dx / D0)
    D = D0 * values.get("route_scale", 1.0)
    phi = math.radians(values["target_bearing_deg"]) if "target_bearing_deg" in values else math.atan2(dy, dx)
    ea, en = (math.cos(phi), math.sin(phi)), (-math.sin(phi), math.cos(phi))
    out = {"target_x": sx + D * ea[0], "target_y": sy + D * ea[1]}

    theta = math.radians(row["theta0_deg"])
    for name in ("heading_offset_deg", "wall_heading_offset_deg"):
        if name in values:
            theta = phi + math.radians(values[name])
            out["theta0_deg"] = math.degrees(theta)
    if "initial_speed" in values:
        out["u0"] = values["initial_speed"] * math.cos(theta)
        out["v0"] = values["initial_speed"] * math.sin(theta)

    P = [(x - sx, y - sy) for x, y in zip(row["obstacles_x"], row["obstacles_y"])]
    along = [p[0] * ea0[0] + p[1] * ea0[1] for p in P]
    lateral = [p[0] * en0[0] + p[1] * en0[1] for p in P]
    if P:
        if "obstacle_along" in values:
            along = [values["obstacle_along"] * D] * len(P)
            lateral = [values["obstacle_lateral"]] * len(P)
        elif "barrier_along" in values:
            ca, cn = sum(along) / len(P), sum(lateral) / len(P)
            k = values["barrier_spacing"]
            along = [values["barrier_along"] * D + k * (a - ca) for a in along]
            lateral = [values["barrier_lateral"] + k * (n - cn) for n in lateral]
        elif "wall_lateral" in values:
            cn = sum(lateral) / len(P)
            along = [a * D / D0 for a in along]
            lateral = [values["wall_lateral"] + (n - cn) for n in lateral]
        else:
            along = [a * D / D0 for a in along]
        out["obstacles_x"] = _fmt(sx + a * ea[0] + n * en[0] for a, n in zip(along, lateral))
        out["obstacles_y"] = _fmt(sy + a * ea[1] + n * en[1] for a, n in zip(along, lateral))
    return out
